#pragma once
// The contact law: what one contact of overlap δ = r_i + r_j − r_ij carries. The Hessian
// blocks (hessian.hpp), the pressure and the elastic energy (analyzer structure) read a
// contact only through a law's ContactResponse, so another f(δ) — a Hertzian law, whose
// effective radius needs r_i and r_j — replaces the law and none of its users.
//
// A law is a type with `ContactResponse at(double overlap, double radius_i, double radius_j) const`.

namespace jamvib::core {

// One contact's response at its overlap δ.
struct ContactResponse {
  double force = 0.0;      // f(δ): the repulsion along the normal
  double stiffness = 0.0;  // k(δ) = df/dδ
  double energy = 0.0;     // U(δ), with dU/dδ = f and U = 0 at first touch
};

// The static part of [PGS]'s linear spring-dashpot normal law (Supplemental Sec. I;
// LAMMPS pair gran/hooke without damping): f = k_n δ, k = k_n, U = ½ k_n δ² for δ > 0.
// A contact within a skin (δ ≤ 0) carries nothing.
struct HookeLaw {
  double normal_stiffness = 1.0;  // k_n

  // The linear law needs no radii.
  ContactResponse at(double overlap) const {
    if (!(overlap > 0.0)) return {};
    return {normal_stiffness * overlap, normal_stiffness, 0.5 * normal_stiffness * overlap * overlap};
  }
  ContactResponse at(double overlap, double /*radius_i*/, double /*radius_j*/) const { return at(overlap); }
};

}  // namespace jamvib::core
