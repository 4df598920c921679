#pragma once
// The mechanical state of a contact network under its contact law (contact_law.hpp): the
// contact virial, pressure tensor and elastic energy, from the same ContactGraph as the
// Hessian (hessian.hpp).
//
// Particle i's share of the virial is W_i = ½ Σ_j f_ij r_ij n_ij⊗n_ij over its particle
// contacts, so that P = (1/V) Σ_i W_i is the contact part of the pressure tensor (positive in
// compression) and p = tr P / d. This is LAMMPS's convention: compute pressure's virial
// part is P, and compute stress/atom's pair part is −W_i (stress × volume). Wall contacts
// are left out of W, as LAMMPS's fix wall/gran adds no virial; their energy is in U (the
// energy whose Hessian hessian.hpp gives).

#include <Eigen/Core>

#include "jamvib/core/contacts/contact_graph.hpp"
#include "jamvib/core/contacts/contact_law.hpp"
#include "jamvib/core/contacts/walls.hpp"

namespace jamvib::core {

template <int Dim>
struct ParticleMechanics {
  Eigen::Matrix<double, Dim, Dim> virial = Eigen::Matrix<double, Dim, Dim>::Zero();  // W_i
  double energy = 0.0;  // ½ Σ_j U(δ_ij) + Σ_walls U(δ_iw)
};

// `radii` covers every index the graph refers to; `walls` (null: none) are i's wall contacts.
template <int Dim>
ParticleMechanics<Dim> particle_mechanics(const ContactGraph<Dim>& graph, const ContactGraph<Dim>* walls,
                                          const ContactLaw& law, const std::vector<double>& radii, int i) {
  ParticleMechanics<Dim> out;
  for (auto c = graph.begin(i); c != graph.end(i); ++c) {
    const ContactResponse response = law.at(c->overlap, radii[i], radii[c->neighbor]);
    out.virial += (0.5 * response.force * c->distance) * (c->normal * c->normal.transpose());
    out.energy += 0.5 * response.energy;
  }
  if (walls)
    for (auto c = walls->begin(i); c != walls->end(i); ++c) out.energy += law.at(c->overlap, radii[i], kWallRadius).energy;
  return out;
}

}  // namespace jamvib::core
