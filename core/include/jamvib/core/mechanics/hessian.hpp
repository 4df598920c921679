#pragma once
// Blocks of the dynamical matrix (Hessian of the contact energy U = Σ_contacts U(δ),
// δ = r_i + r_j − r_ij) from the contact graph ([PGS], Supplemental Sec. IV, Eq. for D_ij):
//
//   D_ij = −k_ij n⊗n + (f_ij / r_ij)(I − n⊗n),   D_ii = −Σ_j D_ij,
//
// n the unit vector between the centres, f_ij and k_ij = df/dδ the force and stiffness the
// contact law gives at δ_ij (contact_law.hpp; [PGS]'s linear law: f = k_n δ, k = k_n). The
// second ("stress") term is dropped for the unstressed matrix. A contact with a flat wall
// (walls.hpp) is a spring to a fixed body: it adds −D = k n⊗n to its particle's diagonal
// block and has no column; its normal does not turn as the particle slides along the wall,
// so it has no stress term.

#include <Eigen/Core>

#include <array>
#include <vector>

#include "jamvib/core/contacts/contact_graph.hpp"
#include "jamvib/core/contacts/contact_law.hpp"
#include "jamvib/core/contacts/walls.hpp"

namespace jamvib::core {

template <int Dim>
using Block = Eigen::Matrix<double, Dim, Dim>;

template <int Dim>
Block<Dim> contact_block(const typename ContactGraph<Dim>::Contact& contact, const ContactResponse& response,
                         bool stressed) {
  if (response.force == 0.0 && response.stiffness == 0.0) return Block<Dim>::Zero();  // no load, no spring
  const Block<Dim> nn = contact.normal * contact.normal.transpose();
  Block<Dim> block = -response.stiffness * nn;
  if (stressed) block += (response.force / contact.distance) * (Block<Dim>::Identity() - nn);
  return block;
}

// The blocks of particle i's row: visit(j, D_ij) for every contact (a neighbour touching
// through two periodic images gives two calls, to be added), skipping neighbours flagged in
// `excluded` (empty: none); returns D_ii = −Σ_j D_ij − Σ_walls D_iw. `radii` covers every
// index the graph refers to, for the law; `walls` (null: none) are i's wall contacts.
template <int Dim, typename Visit>
Block<Dim> row_blocks(const ContactGraph<Dim>& graph, const ContactGraph<Dim>* walls, const ContactLaw& law,
                      const std::vector<double>& radii, bool stressed, const std::vector<char>& excluded, int i,
                      Visit&& visit) {
  Block<Dim> diagonal = Block<Dim>::Zero();
  for (auto c = graph.begin(i); c != graph.end(i); ++c) {
    if (!excluded.empty() && excluded[c->neighbor]) continue;
    const Block<Dim> block = contact_block<Dim>(*c, law.at(c->overlap, radii[i], radii[c->neighbor]), stressed);
    diagonal -= block;
    visit(c->neighbor, block);
  }
  if (walls)
    for (auto c = walls->begin(i); c != walls->end(i); ++c)
      diagonal -= contact_block<Dim>(*c, law.at(c->overlap, radii[i], kWallRadius), false);
  return diagonal;
}

// Calls visit(i, j, D_ij) for every off-diagonal block of every owned particle i not
// flagged in `excluded` (row_blocks), and visit(i, i, D_ii) once per such i.
template <int Dim, typename Visit>
void for_each_block(const ContactGraph<Dim>& graph, const ContactGraph<Dim>* walls, const ContactLaw& law,
                    const std::vector<double>& radii, bool stressed, const std::vector<char>& excluded, Visit&& visit) {
  for (int i = 0; i < graph.owned_count(); ++i) {
    if (!excluded.empty() && excluded[i]) continue;
    const Block<Dim> diagonal = row_blocks(graph, walls, law, radii, stressed, excluded, i,
                                           [&](int j, const Block<Dim>& block) { visit(i, j, block); });
    visit(i, i, diagonal);
  }
}

// The axes along which the network with its walls can translate freely: a wall contact
// carrying stiffness with a normal component along an axis pins that axis (a floor pins
// only the vertical). Particles flagged in `excluded` are not part of the network.
template <int Dim>
std::array<bool, Dim> free_translations(const ContactGraph<Dim>* walls, const ContactLaw& law,
                                        const std::vector<double>& radii, const std::vector<char>& excluded) {
  std::array<bool, Dim> free;
  free.fill(true);
  if (!walls) return free;
  for (int i = 0; i < walls->owned_count(); ++i) {
    if (!excluded.empty() && excluded[i]) continue;
    for (auto c = walls->begin(i); c != walls->end(i); ++c)
      if (law.at(c->overlap, radii[i], kWallRadius).stiffness > 0.0)
        for (int d = 0; d < Dim; ++d) free[d] = free[d] && c->normal[d] == 0.0;
  }
  return free;
}

}  // namespace jamvib::core
