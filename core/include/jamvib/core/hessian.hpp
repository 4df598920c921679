#pragma once
// Blocks of the dynamical matrix (Hessian of the contact energy U = Σ_contacts U(δ),
// δ = r_i + r_j − r_ij) from the contact graph ([PGS], Supplemental Sec. IV, Eq. for D_ij):
//
//   D_ij = −k_ij n⊗n + (f_ij / r_ij)(I − n⊗n),   D_ii = −Σ_j D_ij,
//
// n the unit vector between the centres, f_ij and k_ij = df/dδ the force and stiffness the
// contact law gives at δ_ij (contact_law.hpp; [PGS]'s linear law: f = k_n δ, k = k_n). The
// second ("stress") term is dropped for the unstressed matrix.

#include <Eigen/Core>

#include <vector>

#include "jamvib/core/contact_graph.hpp"
#include "jamvib/core/contact_law.hpp"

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
// `excluded` (empty: none); returns D_ii = −Σ_j D_ij. `radii` covers every index the graph
// refers to, for the law.
template <int Dim, typename Law, typename Visit>
Block<Dim> row_blocks(const ContactGraph<Dim>& graph, const Law& law, const std::vector<double>& radii, bool stressed,
                      const std::vector<char>& excluded, int i, Visit&& visit) {
  Block<Dim> diagonal = Block<Dim>::Zero();
  for (auto c = graph.begin(i); c != graph.end(i); ++c) {
    if (!excluded.empty() && excluded[c->neighbor]) continue;
    const Block<Dim> block = contact_block<Dim>(*c, law.at(c->overlap, radii[i], radii[c->neighbor]), stressed);
    diagonal -= block;
    visit(c->neighbor, block);
  }
  return diagonal;
}

// Calls visit(i, j, D_ij) for every off-diagonal block of every owned particle i not
// flagged in `excluded` (row_blocks), and visit(i, i, D_ii) once per such i.
template <int Dim, typename Law, typename Visit>
void for_each_block(const ContactGraph<Dim>& graph, const Law& law, const std::vector<double>& radii, bool stressed,
                    const std::vector<char>& excluded, Visit&& visit) {
  for (int i = 0; i < graph.owned_count(); ++i) {
    if (!excluded.empty() && excluded[i]) continue;
    const Block<Dim> diagonal =
        row_blocks(graph, law, radii, stressed, excluded, i, [&](int j, const Block<Dim>& block) { visit(i, j, block); });
    visit(i, i, diagonal);
  }
}

}  // namespace jamvib::core
