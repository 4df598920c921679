#pragma once
// The linear elastic response of a contact network at force balance, in the terms
// hessian.hpp and stress.hpp use: the affine (Born and prestress) part of the elastic
// constants, the force response Ξ to an affine strain, and the isotropic moduli.
//
// The constants are the stress-strain ("Birch") coefficients C_αβγδ = ∂σ_αβ/∂ε_γδ of the
// Cauchy stress σ (tension positive, σ = −P with P LAMMPS's pressure tensor) under a
// homogeneous symmetric strain ε of a periodic box with the particles relaxed to force
// balance [Wallace], [LM06]:
//
//   C = C^Born + C^prestress − (1/V) Ξᵀ H⁺ Ξ,
//   C^Born_αβγδ       = (1/V) Σ_c (k r² + f r) n_α n_β n_γ n_δ                 (the Lagrangian
//                       Born term, ∂²U/∂η∂η with η Lagrange's strain: r² U'' − r U', U' = −f)
//   C^prestress_αβγδ  = ½(σ_αγ δ_βδ + σ_βγ δ_αδ + σ_αδ δ_βγ + σ_βδ δ_αγ) − σ_αβ δ_γδ
//   Ξ_i,μ,γδ          = ∂F_iμ/∂ε_γδ = Σ_{j∈c(i)} (k r + f) n_μ n_γ n_δ            (n from i to j)
//
// over contacts c with force f(δ) and stiffness k = df/dδ (contact_law.hpp), centre distance
// r, and H the Hessian (hessian.hpp, stressed). The prestress term makes C the coefficient
// a finite strain measures ([Wallace]'s B; equal to the Lagrangian constants when
// σ = 0): under pressure p it adds p(δ_αβ δ_γδ − δ_αγ δ_βδ − δ_αδ δ_βγ). Ξ leaves out
// Σ_j f (ε n)_μ = ε_μν F_iν, which vanishes at force balance (the moduli are defined there).
// Ξ sums to zero over the particles (each contact enters its two particles with n → −n),
// so it is orthogonal to the translations and H u = Ξ ε is solvable on a periodic network.
//
// Voigt order: 2d xx, yy, xy; 3d xx, yy, zz, yz, xz, xy; shear strains are engineering
// strains (γ_xy = 2ε_xy), so C_IJ = C_αβγδ of the pairs I = (αβ), J = (γδ).

#include <Eigen/Core>

#include <array>
#include <utility>
#include <vector>

#include "jamvib/core/contacts/contact_graph.hpp"
#include "jamvib/core/contacts/contact_law.hpp"

namespace jamvib::core {

template <int Dim>
inline constexpr int kVoigtSize = Dim * (Dim + 1) / 2;

template <int Dim>
using VoigtMatrix = Eigen::Matrix<double, kVoigtSize<Dim>, kVoigtSize<Dim>>;
// One particle's force response: column J is ∂F_i/∂ε_J.
template <int Dim>
using StrainForce = Eigen::Matrix<double, Dim, kVoigtSize<Dim>>;

// The Cartesian pair (α, β) of Voigt index I.
template <int Dim>
constexpr std::pair<int, int> voigt_pair(int index) {
  if constexpr (Dim == 2) {
    constexpr std::array<std::pair<int, int>, 3> pairs{{{0, 0}, {1, 1}, {0, 1}}};
    return pairs[index];
  } else {
    constexpr std::array<std::pair<int, int>, 6> pairs{{{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}}};
    return pairs[index];
  }
}

// A contact's Born term V C^Born (all Voigt entries).
template <int Dim>
VoigtMatrix<Dim> contact_born(const typename ContactGraph<Dim>::Contact& contact, const ContactResponse& response) {
  const double weight = response.stiffness * contact.distance * contact.distance + response.force * contact.distance;
  Eigen::Matrix<double, kVoigtSize<Dim>, 1> nn;
  for (int index = 0; index < kVoigtSize<Dim>; ++index) {
    const auto [a, b] = voigt_pair<Dim>(index);
    nn[index] = contact.normal[a] * contact.normal[b];
  }
  return weight * nn * nn.transpose();
}

// A contact's part of Ξ_i (n from i towards the neighbour).
template <int Dim>
StrainForce<Dim> contact_strain_force(const typename ContactGraph<Dim>::Contact& contact,
                                      const ContactResponse& response) {
  const double weight = response.stiffness * contact.distance + response.force;
  StrainForce<Dim> out;
  for (int index = 0; index < kVoigtSize<Dim>; ++index) {
    const auto [a, b] = voigt_pair<Dim>(index);
    out.col(index) = (weight * contact.normal[a] * contact.normal[b]) * contact.normal;
  }
  return out;
}

// C^prestress of the Cauchy stress σ.
template <int Dim>
VoigtMatrix<Dim> prestress_moduli(const Eigen::Matrix<double, Dim, Dim>& stress) {
  VoigtMatrix<Dim> out;
  auto delta = [](int a, int b) { return a == b ? 1.0 : 0.0; };
  for (int row = 0; row < kVoigtSize<Dim>; ++row)
    for (int column = 0; column < kVoigtSize<Dim>; ++column) {
      const auto [a, b] = voigt_pair<Dim>(row);
      const auto [c, d] = voigt_pair<Dim>(column);
      out(row, column) = 0.5 * (stress(a, c) * delta(b, d) + stress(b, c) * delta(a, d) + stress(a, d) * delta(b, c) +
                                stress(b, d) * delta(a, c)) -
                         stress(a, b) * delta(c, d);
    }
  return out;
}

// What the contacts between the particles not flagged in `excluded` (empty: none) carry for
// the affine response: V C^Born and the contact virial W = Σ_c f r n⊗n (stress.hpp's P V,
// so σ = −W/V), each contact once. `radii` covers every index the graph refers to.
template <int Dim>
struct AffineSums {
  VoigtMatrix<Dim> born = VoigtMatrix<Dim>::Zero();
  Eigen::Matrix<double, Dim, Dim> virial = Eigen::Matrix<double, Dim, Dim>::Zero();
};

template <int Dim>
AffineSums<Dim> affine_sums(const ContactGraph<Dim>& graph, const ContactLaw& law, const std::vector<double>& radii,
                            const std::vector<char>& excluded) {
  AffineSums<Dim> out;
  for (int i = 0; i < graph.owned_count(); ++i) {
    if (!excluded.empty() && excluded[i]) continue;
    for (auto c = graph.begin(i); c != graph.end(i); ++c) {
      if (!excluded.empty() && excluded[c->neighbor]) continue;
      const ContactResponse response = law.at(c->overlap, radii[i], radii[c->neighbor]);
      // Each pair is seen from both sides: half of it here.
      out.born += 0.5 * contact_born<Dim>(*c, response);
      out.virial += (0.5 * response.force * c->distance) * (c->normal * c->normal.transpose());
    }
  }
  return out;
}

// Ξ_i of particle i over its contacts with particles not flagged in `excluded`.
template <int Dim>
StrainForce<Dim> strain_force(const ContactGraph<Dim>& graph, const ContactLaw& law, const std::vector<double>& radii,
                              const std::vector<char>& excluded, int i) {
  StrainForce<Dim> out = StrainForce<Dim>::Zero();
  for (auto c = graph.begin(i); c != graph.end(i); ++c) {
    if (!excluded.empty() && excluded[c->neighbor]) continue;
    out += contact_strain_force<Dim>(*c, law.at(c->overlap, radii[i], radii[c->neighbor]));
  }
  return out;
}

// The net contact force on particle i from the same contacts (zero at force balance).
template <int Dim>
Vector<Dim> net_force(const ContactGraph<Dim>& graph, const ContactLaw& law, const std::vector<double>& radii,
                      const std::vector<char>& excluded, int i) {
  Vector<Dim> out = Vector<Dim>::Zero();
  for (auto c = graph.begin(i); c != graph.end(i); ++c) {
    if (!excluded.empty() && excluded[c->neighbor]) continue;
    out -= law.at(c->overlap, radii[i], radii[c->neighbor]).force * c->normal;
  }
  return out;
}

// The isotropic moduli of a tensor. B = (1/d²) Σ_αβ C_ααββ, the response of the mean stress
// to a volume strain (−V dp/dV). Shear moduli are responses to traceless strains, quadratic
// forms of the tensor, so they read its symmetric part S = (C + Cᵀ)/2 (C itself is not
// symmetric under an anisotropic prestress: C12 − C21 = σ_yy − σ_xx): in 2d the two
// independent responses, G_xy = S_33 (simple shear) and G_pure = (S_11 + S_22 − 2 S_12)/4
// (pure shear along the axes), and their mean, which is the average of the shear modulus
// over the directions of shear; in 3d the Voigt average
// G = [Σ_{i≤3} S_ii − Σ_{i<j≤3} S_ij + 3 Σ_{i≥4} S_ii]/15 [Hill52].
struct IsotropicModuli {
  double bulk = 0.0;
  double shear = 0.0;
  double shear_simple = 0.0;  // 2d: C_33
  double shear_pure = 0.0;    // 2d: (C_11 + C_22 − 2 C_12)/4
};

template <int Dim>
IsotropicModuli isotropic_moduli(const VoigtMatrix<Dim>& tensor) {
  const VoigtMatrix<Dim> moduli = 0.5 * (tensor + tensor.transpose());
  IsotropicModuli out;
  double normal = 0.0;
  for (int a = 0; a < Dim; ++a)
    for (int b = 0; b < Dim; ++b) normal += moduli(a, b);
  out.bulk = normal / (Dim * Dim);
  if constexpr (Dim == 2) {
    out.shear_simple = moduli(2, 2);
    out.shear_pure = 0.25 * (moduli(0, 0) + moduli(1, 1) - 2.0 * moduli(0, 1));
    out.shear = 0.5 * (out.shear_simple + out.shear_pure);
  } else {
    const double diagonal = moduli(0, 0) + moduli(1, 1) + moduli(2, 2);
    const double off = moduli(0, 1) + moduli(0, 2) + moduli(1, 2);
    const double shear = moduli(3, 3) + moduli(4, 4) + moduli(5, 5);
    out.shear = (diagonal - off + 3.0 * shear) / 15.0;
    out.shear_simple = out.shear_pure = out.shear;
  }
  return out;
}

}  // namespace jamvib::core
