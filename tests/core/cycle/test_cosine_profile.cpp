// The cosine profile against its closed form ([PGS], Supplemental Eq. (1)) and calculus.
#include <gtest/gtest.h>

#include <cmath>

#include "jamvib/core/cycle/cosine_profile.hpp"
#include "jamvib/core/geometry/geometry.hpp"

using jamvib::core::CosineProfile;
using jamvib::core::pi;

TEST(CosineProfile, EndpointsAndExtremum) {
  const double s_f = 0.9, period = 250.0, t0 = 3.5;
  const CosineProfile profile(s_f, period, t0, 1.0);
  EXPECT_DOUBLE_EQ(profile.scale(t0), 1.0);
  EXPECT_NEAR(profile.scale(t0 + 0.5 * period), s_f, 1e-15);
  EXPECT_NEAR(profile.scale(t0 + period), 1.0, 1e-15);
  // At rest before the start and after the end; zero rate at both ends (no shocks).
  EXPECT_DOUBLE_EQ(profile.scale(t0 - 10.0), 1.0);
  EXPECT_NEAR(profile.scale(t0 + 3.0 * period), 1.0, 1e-15);
  EXPECT_EQ(profile.scale_rate(t0 - 1.0), 0.0);
  EXPECT_NEAR(profile.scale_rate(t0 + 1e-9 * period), 0.0, 1e-10);
  EXPECT_EQ(profile.scale_rate(t0 + 2.0 * period), 0.0);
}

TEST(CosineProfile, MatchesClosedFormLength) {
  const double L0 = 41.3, s_f = 0.87, period = 100.0, t0 = -2.0;
  const CosineProfile profile(s_f, period, t0, 1.0);
  const double Lf = s_f * L0;
  for (int k = 0; k <= 64; ++k) {
    const double t = t0 + period * k / 64.0;
    const double expected = Lf + 0.5 * (L0 - Lf) * (1.0 + std::cos(2.0 * pi * (t - t0) / period));
    EXPECT_NEAR(L0 * profile.scale(t), expected, 1e-13 * L0) << "t = " << t;
  }
}

TEST(CosineProfile, HalfCycleStaysCompressed) {
  const CosineProfile profile(0.8, 10.0, 0.0, 0.5);
  EXPECT_NEAR(profile.scale(5.0), 0.8, 1e-15);
  EXPECT_NEAR(profile.scale(7.0), 0.8, 1e-15);
  EXPECT_EQ(profile.scale_rate(7.0), 0.0);
}

// ds/dt against a central difference: error O(h² s''') with s''' ~ (1-s_f)(2π/T)³.
TEST(CosineProfile, RateIsTheDerivative) {
  const double s_f = 0.7, period = 20.0;
  const CosineProfile profile(s_f, period, 0.0, 1.0);
  const double h = 1e-4 * period;
  const double bound = (1.0 - s_f) * std::pow(2.0 * pi / period, 3) * h * h + 1e-12;
  for (double t : {0.3, 2.9, 5.0, 11.1, 17.7}) {
    const double numeric = (profile.scale(t + h) - profile.scale(t - h)) / (2.0 * h);
    EXPECT_NEAR(profile.scale_rate(t), numeric, bound) << "t = " << t;
    for (int dim : {2, 3}) {
      const double strain_numeric =
          (std::pow(profile.scale(t - h), dim) - std::pow(profile.scale(t + h), dim)) / (2.0 * h);
      EXPECT_NEAR(profile.volumetric_strain_rate(dim, t), strain_numeric, 10 * dim * bound);
    }
  }
}

TEST(CosineProfile, PackingFractionScaling) {
  for (int dim : {2, 3}) {
    const double phi0 = 0.8, phi_max = 0.95;
    const double s_f = CosineProfile::scale_for_packing_fraction(dim, phi0, phi_max);
    // phi ∝ V^-1 = L^-d, so phi at maximum compression is phi0 / s_f^d.
    EXPECT_NEAR(phi0 / std::pow(s_f, dim), phi_max, 1e-15);
  }
}

// The mean |ε̇_v| over the compression half equals |Δε_v|/(T/2): midpoint rule, error O(n⁻²).
TEST(CosineProfile, PeriodFromMeanStrainRate) {
  const int dim = 2;
  const double s_f = CosineProfile::scale_for_packing_fraction(dim, 0.8, 0.95);
  const double period = CosineProfile::period_for_mean_strain_rate(dim, s_f, 1e-4);
  const CosineProfile profile(s_f, period, 0.0, 1.0);
  const int n = 20000;
  double integral = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t = (k + 0.5) * 0.5 * period / n;
    integral += std::abs(profile.volumetric_strain_rate(dim, t)) * 0.5 * period / n;
  }
  EXPECT_NEAR(integral / (0.5 * period), 1e-4, 1e-4 * 1e-7);
}

TEST(CosineProfile, RejectsBadParameters) {
  EXPECT_THROW(CosineProfile(0.0, 1.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(CosineProfile(-0.5, 1.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(CosineProfile(0.9, 0.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(CosineProfile(0.9, 1.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(CosineProfile(0.9, NAN, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(CosineProfile::scale_for_packing_fraction(2, 0.8, 0.0), std::invalid_argument);
  EXPECT_THROW(CosineProfile::period_for_mean_strain_rate(2, 0.9, 0.0), std::invalid_argument);
}

TEST(Geometry, ParticleMeasure) {
  EXPECT_DOUBLE_EQ(jamvib::core::particle_measure<2>(2.0), 4.0 * pi);
  EXPECT_DOUBLE_EQ(jamvib::core::particle_measure<3>(2.0), 32.0 / 3.0 * pi);
  EXPECT_DOUBLE_EQ(jamvib::core::particle_measure(3, 0.5), jamvib::core::particle_measure<3>(0.5));
}
