#pragma once
// Contacts of particles with fixed bodies (walls): a ContactGraph whose neighbour index is
// the wall's, its normal the unit vector from the particle's centre towards the wall (the
// wall's normal at the contact), its distance that from the centre to the wall and its
// overlap r_i − distance (a wall is a body of infinite radius: contact_law.hpp's R_eff = r_i).
// A wall contact is a spring to a body that never moves: it enters Z and the rattler peel
// (contact_order.hpp, as `fixed` contacts) and the diagonal block of its particle
// (hessian.hpp), not Q_L, whose bonds are between particles.

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "jamvib/core/contacts/contact_graph.hpp"

namespace jamvib::core {

// The radius a wall has in the contact law (ContactLaw::at's r_j): flat.
inline constexpr double kWallRadius = std::numeric_limits<double>::infinity();

// A flat wall x_axis = position, facing the particles on either side of it (LAMMPS's fix
// wall/gran xplane/yplane/zplane and flat wall/region faces).
struct FlatWall {
  int axis = 0;
  double position = 0.0;
};

// Records the contact of owned particle `owner` with wall `wall` when the wall point
// nearest its centre lies at `separation` (point − centre) within r + skin; false otherwise.
template <int Dim>
bool add_wall_contact(ContactGraph<Dim>& walls, int owner, int wall, const Vector<Dim>& separation, double radius,
                      double skin) {
  double distance = 0.0, overlap = 0.0;
  if (!in_contact<Dim>(separation, radius, 0.0, skin, &distance, &overlap)) return false;
  walls.add(owner, wall, separation, distance, overlap);
  return true;
}

// Records owned particle `owner`'s contacts (within r + skin) with the flat walls, the wall
// index being its place in `flat`. A centre on a wall plane has no side to be pushed to:
// refused.
template <int Dim>
void add_flat_wall_contacts(ContactGraph<Dim>& walls, int owner, const Vector<Dim>& position, double radius,
                            const std::vector<FlatWall>& flat, double skin) {
  for (std::size_t w = 0; w < flat.size(); ++w) {
    Vector<Dim> separation = Vector<Dim>::Zero();
    separation[flat[w].axis] = flat[w].position - position[flat[w].axis];
    if (separation[flat[w].axis] == 0.0)
      throw std::invalid_argument("wall: a particle centre lies on the wall " + std::string(1, "xyz"[flat[w].axis]) +
                                  " = " + std::to_string(flat[w].position));
    add_wall_contact(walls, owner, static_cast<int>(w), separation, radius, skin);
  }
}

// Each owned particle's number of wall contacts, as RattlerPeeler's `fixed` counts.
template <int Dim>
std::vector<int> wall_contact_counts(const ContactGraph<Dim>& walls) {
  std::vector<int> counts(static_cast<std::size_t>(walls.owned_count()));
  for (int i = 0; i < walls.owned_count(); ++i) counts[i] = walls.degree(i);
  return counts;
}

}  // namespace jamvib::core
