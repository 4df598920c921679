// The contact law against its own definitions, by central finite differences in the
// centre distance r (δ = r_i + r_j − r): k = −df/dr = df/dδ and f = −dU/dr.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "jamvib/core/contacts/contact_law.hpp"

using namespace jamvib::core;

namespace {
// Binary fractions: r ± h and δ = (r_i + r_j) − (r ± h) are exact, so the only errors are
// the law's own roundings of f and U.
constexpr double kRadiusI = 0.5, kRadiusJ = 0.375;

ContactResponse at_distance(const ContactLaw& law, double distance) {
  return law.at(kRadiusI + kRadiusJ - distance, kRadiusI, kRadiusJ);
}
}  // namespace

// A central difference has truncation error (h²/6) g''' for g = f and g = U; it vanishes for
// the linear law (f linear, U quadratic in δ). What remains is rounding: f(r ± h) and
// U(r ± h) carry relative errors of ε and 2ε, which the difference divides by 2h, so
//   |k_fd − k| ≤ ε δ k_n / h,   |f_fd − f| ≤ ε δ² k_n / h = (ε δ / h) k_n δ,
// relative to the scales k_n and k_n δ. With h = δ/1024 that is ~2e-13; the tolerance is
// four times the bound.
TEST(HookeLaw, StiffnessAndForceAreTheDerivativesOfForceAndEnergy) {
  const double epsilon = std::numeric_limits<double>::epsilon();
  for (double stiffness : {1e-6, 1.0, 2.5, 1e9}) {
    const ContactLaw law = ContactLaw::hooke(stiffness);
    for (double overlap : {std::ldexp(1.0, -20), std::ldexp(1.0, -10), std::ldexp(1.0, -4)}) {
      const double distance = kRadiusI + kRadiusJ - overlap, step = overlap / 1024.0;
      const ContactResponse here = at_distance(law, distance), nearer = at_distance(law, distance - step),
                            farther = at_distance(law, distance + step);
      const double stiffness_fd = -(farther.force - nearer.force) / (2.0 * step);
      const double force_fd = -(farther.energy - nearer.energy) / (2.0 * step);
      const double relative_bound = 4.0 * epsilon * overlap / step;
      EXPECT_NEAR(here.stiffness, stiffness_fd, relative_bound * stiffness) << "k_n " << stiffness << ", δ " << overlap;
      EXPECT_NEAR(here.force, force_fd, relative_bound * stiffness * overlap) << "k_n " << stiffness << ", δ " << overlap;
      EXPECT_GT(here.force, 0.0);
    }
  }
}

// Apart (δ < 0, a contact within a skin) and at first touch (δ = 0) a contact carries
// nothing: the energy starts from 0 where the force does.
TEST(HookeLaw, NothingWithoutOverlap) {
  const ContactLaw law = ContactLaw::hooke(3.0);
  for (double overlap : {0.0, -1e-3, -0.5}) {
    const ContactResponse response = law.at(overlap, kRadiusI, kRadiusJ);
    EXPECT_EQ(response.force, 0.0) << overlap;
    EXPECT_EQ(response.stiffness, 0.0) << overlap;
    EXPECT_EQ(response.energy, 0.0) << overlap;
  }
}

// The Hertzian law's stiffness and force against central differences of its force and
// energy. Truncation (h²/6) g''' relative to g' is (h/δ)²/24 for g = f ∝ δ^{3/2} and
// (h/δ)²/8 for g = U ∝ δ^{5/2}: ≈ 1.2e-7 for h = δ/1024, far above rounding (ε δ / h ≈
// 2e-13); the tolerance is 1e-6, relative.
TEST(HertzLaw, StiffnessAndForceAreTheDerivativesOfForceAndEnergy) {
  for (double stiffness : {1e-6, 1.0, 4000.0, 1e9}) {
    const ContactLaw law = ContactLaw::hertz(stiffness);
    for (double overlap : {std::ldexp(1.0, -20), std::ldexp(1.0, -10), std::ldexp(1.0, -4)}) {
      const double distance = kRadiusI + kRadiusJ - overlap, step = overlap / 1024.0;
      const ContactResponse here = at_distance(law, distance), nearer = at_distance(law, distance - step),
                            farther = at_distance(law, distance + step);
      EXPECT_NEAR(here.stiffness, -(farther.force - nearer.force) / (2.0 * step), 1e-6 * here.stiffness);
      EXPECT_NEAR(here.force, -(farther.energy - nearer.energy) / (2.0 * step), 1e-6 * here.force);
    }
  }
}

// LAMMPS's definitions, evaluated independently: gran/hertz/history's
// f = k_n δ √(δ r_i r_j / (r_i + r_j)) (polyhertz); a flat wall (fix wall/gran, radius 0 in
// LAMMPS, ∞ here) gives R_eff = r_i; hertz/material's k = (4/3)/((1−ν²)/E + (1−ν²)/E).
// To a few ulps: the expressions differ only in their order of operations.
TEST(HertzLaw, MatchesLammpsConventions) {
  const double kn = 4000.0, overlap = 0.01;
  const double polyhertz = std::sqrt(overlap * kRadiusI * kRadiusJ / (kRadiusI + kRadiusJ));
  EXPECT_NEAR(ContactLaw::hertz(kn).at(overlap, kRadiusI, kRadiusJ).force, kn * overlap * polyhertz,
              1e-15 * kn * overlap * polyhertz);
  const double wall = std::sqrt(overlap * kRadiusI);
  EXPECT_NEAR(ContactLaw::hertz(kn).at(overlap, kRadiusI, std::numeric_limits<double>::infinity()).force,
              kn * overlap * wall, 1e-15 * kn * overlap * wall);
  const double youngs = 1e5, poisson = 0.3;
  const double mixed = (4.0 / 3.0) / ((1 - poisson * poisson) / youngs + (1 - poisson * poisson) / youngs);
  EXPECT_NEAR(ContactLaw::hertz_material(youngs, poisson).normal_stiffness(), mixed, 1e-15 * mixed);
  EXPECT_EQ(ContactLaw::hertz(kn).exponent(), 1.5);
  EXPECT_EQ(ContactLaw::hooke(kn).exponent(), 1.0);
  // f ∝ δ^{3/2}: doubling the overlap multiplies the force by 2√2 and the stiffness by √2.
  const ContactResponse once = ContactLaw::hertz(kn).at(overlap, kRadiusI, kRadiusJ),
                        twice = ContactLaw::hertz(kn).at(2 * overlap, kRadiusI, kRadiusJ);
  EXPECT_NEAR(twice.force / once.force, 2.0 * std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(twice.stiffness / once.stiffness, std::sqrt(2.0), 1e-14);
  EXPECT_EQ(ContactLaw::hertz(kn).at(0.0, kRadiusI, kRadiusJ).force, 0.0);
  EXPECT_EQ(ContactLaw::hertz(kn).at(-1e-3, kRadiusI, kRadiusJ).stiffness, 0.0);
}

TEST(ContactLaw, RefusesParametersOutsideItsDomain) {
  for (double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(ContactLaw::hooke(bad), std::invalid_argument) << bad;
    EXPECT_THROW(ContactLaw::hertz(bad), std::invalid_argument) << bad;
    EXPECT_THROW(ContactLaw::hertz_material(bad, 0.3), std::invalid_argument) << bad;
  }
  for (double poisson : {0.5, -1.0, 0.7, std::nan("")})
    EXPECT_THROW(ContactLaw::hertz_material(1.0, poisson), std::invalid_argument) << poisson;
}
