// The contact law against its own definitions, by central finite differences in the
// centre distance r (δ = r_i + r_j − r): k = −df/dr = df/dδ and f = −dU/dr.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "jamvib/core/contact_law.hpp"

using namespace jamvib::core;

namespace {
// Binary fractions: r ± h and δ = (r_i + r_j) − (r ± h) are exact, so the only errors are
// the law's own roundings of f and U.
constexpr double kRadiusI = 0.5, kRadiusJ = 0.375;

ContactResponse at_distance(const HookeLaw& law, double distance) {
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
    const HookeLaw law{stiffness};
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
  const HookeLaw law{3.0};
  for (double overlap : {0.0, -1e-3, -0.5}) {
    const ContactResponse response = law.at(overlap, kRadiusI, kRadiusJ);
    EXPECT_EQ(response.force, 0.0) << overlap;
    EXPECT_EQ(response.stiffness, 0.0) << overlap;
    EXPECT_EQ(response.energy, 0.0) << overlap;
  }
}
