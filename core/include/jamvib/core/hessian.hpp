#pragma once
// Blocks of the dynamical matrix (Hessian of the harmonic contact energy
// U = Σ_contacts ½ k δ², δ = r_i + r_j − r_ij > 0) from the contact graph ([PGS],
// Supplemental Sec. IV, Eq. for D_ij):
//
//   D_ij = −k n⊗n + (f_ij / r_ij)(I − n⊗n),   f_ij = k δ_ij,   D_ii = −Σ_j D_ij,
//
// n the unit vector between the centres. The second ("stress") term is dropped for the
// unstressed matrix. Contacts within a skin (δ ≤ 0) carry no force and no stiffness.

#include <Eigen/Core>

#include "jamvib/core/contact_graph.hpp"

namespace jamvib::core {

template <int Dim>
using Block = Eigen::Matrix<double, Dim, Dim>;

template <int Dim>
Block<Dim> contact_block(const typename ContactGraph<Dim>::Contact& contact, double stiffness, bool stressed) {
  if (!(contact.overlap > 0.0)) return Block<Dim>::Zero();
  const Block<Dim> nn = contact.normal * contact.normal.transpose();
  Block<Dim> block = -stiffness * nn;
  if (stressed) block += (stiffness * contact.overlap / contact.distance) * (Block<Dim>::Identity() - nn);
  return block;
}

// Calls visit(i, j, D_ij) for every off-diagonal block of owned particle i (one per contact;
// a neighbour touching through two periodic images gives two calls to be added) and
// visit(i, i, D_ii) once, skipping particles and neighbours flagged in `excluded`.
template <int Dim, typename Visit>
void for_each_block(const ContactGraph<Dim>& graph, double stiffness, bool stressed,
                    const std::vector<char>& excluded, Visit&& visit) {
  for (int i = 0; i < graph.owned_count(); ++i) {
    if (!excluded.empty() && excluded[i]) continue;
    Block<Dim> diagonal = Block<Dim>::Zero();
    for (auto c = graph.begin(i); c != graph.end(i); ++c) {
      if (!excluded.empty() && excluded[c->neighbor]) continue;
      const Block<Dim> block = contact_block<Dim>(*c, stiffness, stressed);
      diagonal -= block;
      visit(i, c->neighbor, block);
    }
    visit(i, i, diagonal);
  }
}

}  // namespace jamvib::core
