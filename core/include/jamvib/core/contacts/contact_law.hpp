#pragma once
// The contact law: what one contact of overlap δ = r_i + r_j − r_ij carries. The Hessian
// blocks (hessian.hpp), the pressure, stress and elastic energy (stress.hpp) read a
// contact only through ContactLaw::at, so the law is written here and nowhere else.
//
// The normal laws, in LAMMPS's own conventions (src/GRANULAR, 4Feb2025):
//   hooke          f = k_n δ                        pair gran/hooke[/history] k_n, pair granular
//                                                   `hooke k`; [PGS]'s linear law
//   hertz          f = k_n √(R_eff δ) δ             pair gran/hertz/history k_n (divided by
//                                                   force->nktv2p, 1 in lj and si units), pair
//                                                   granular `hertz k` (k = k_n)
//   hertz/material the hertz law with k_n = (4/3) E_eff, E_eff = E / (2 (1 − ν²)): pair granular
//                                                   `hertz/material E damping ν` for one material
//                                                   (GranSubMod::mix_stiffnessE; a flat wall of the
//                                                   same material, mix_stiffnessE_wall, gives the same)
// with R_eff = r_i r_j / (r_i + r_j), written 1/(1/r_i + 1/r_j) so that a flat wall (r_j = ∞,
// LAMMPS's wall radius 0) gives R_eff = r_i as fix wall/gran does. Damping and tangential
// (frictional) forces are not part of the static law: at rest they vanish, and a sliding
// contact carries no tangential stiffness.

#include <cmath>
#include <stdexcept>
#include <string>

namespace jamvib::core {

// One contact's response at its overlap δ.
struct ContactResponse {
  double force = 0.0;      // f(δ): the repulsion along the normal
  double stiffness = 0.0;  // k(δ) = df/dδ
  double energy = 0.0;     // U(δ), with dU/dδ = f and U = 0 at first touch
};

class ContactLaw {
 public:
  enum class Kind { Hooke, Hertz };

  ContactLaw() = default;  // hooke, k_n = 1

  static ContactLaw hooke(double normal_stiffness) { return {Kind::Hooke, checked(normal_stiffness, "k_n")}; }
  static ContactLaw hertz(double normal_stiffness) { return {Kind::Hertz, checked(normal_stiffness, "k_n")}; }
  static ContactLaw hertz_material(double youngs_modulus, double poisson_ratio) {
    checked(youngs_modulus, "Young's modulus E");
    if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5))
      throw std::invalid_argument("contact law: Poisson's ratio must be in (-1, 0.5), got " +
                                  std::to_string(poisson_ratio));
    return {Kind::Hertz, (4.0 / 3.0) * youngs_modulus / (2.0 * (1.0 - poisson_ratio * poisson_ratio))};
  }

  // The same law with k_n = 1: every force, stiffness and energy of a contact is k_n times
  // its value (the law is linear in k_n), so this law's response bounds the k_n a frame holds.
  ContactLaw unit() const { return {kind_, 1.0}; }

  Kind kind() const { return kind_; }
  // k_n of the table above (for hertz/material the (4/3) E_eff it stands for).
  double normal_stiffness() const { return normal_stiffness_; }
  // f ∝ δ^exponent.
  double exponent() const { return kind_ == Kind::Hooke ? 1.0 : 1.5; }

  // A contact within a skin (δ ≤ 0) carries nothing.
  ContactResponse at(double overlap, double radius_i, double radius_j) const {
    if (!(overlap > 0.0)) return {};
    const double k = normal_stiffness_;
    if (kind_ == Kind::Hooke) return {k * overlap, k, 0.5 * k * overlap * overlap};
    // a = √(R_eff δ), LAMMPS's contact radius: f = k a δ, df/dδ = (3/2) k a, U = (2/5) k a δ².
    const double reduced_radius = 1.0 / (1.0 / radius_i + 1.0 / radius_j);
    const double contact_radius = std::sqrt(reduced_radius * overlap);
    return {k * contact_radius * overlap, 1.5 * k * contact_radius, 0.4 * k * contact_radius * overlap * overlap};
  }

 private:
  ContactLaw(Kind kind, double normal_stiffness) : kind_(kind), normal_stiffness_(normal_stiffness) {}
  static double checked(double value, const char* what) {
    if (!(value > 0.0) || !std::isfinite(value))
      throw std::invalid_argument(std::string("contact law: ") + what + " must be positive and finite, got " +
                                  std::to_string(value));
    return value;
  }

  Kind kind_ = Kind::Hooke;
  double normal_stiffness_ = 1.0;
};

}  // namespace jamvib::core
