// The nonaffine fit against exact affine maps and closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "jamvib/core/geometry/geometry.hpp"
#include "jamvib/core/nonaffine/nonaffine.hpp"

using namespace jamvib::core;

namespace {
template <int Dim>
Eigen::Matrix<double, Dim, 1> random_vector(std::mt19937& rng, double scale) {
  std::normal_distribution<double> gauss(0.0, scale);
  Eigen::Matrix<double, Dim, 1> v;
  for (int d = 0; d < Dim; ++d) v[d] = gauss(rng);
  return v;
}

// Any affine map d = F r leaves χ at round-off: the residuals are O(ε |Δ|), so
// χ = O(n ε² |Δ|²), far below 1e-20 |Δ|². The fitted gradient is F − I.
template <int Dim>
void check_affine(std::mt19937& rng) {
  for (int trial = 0; trial < 50; ++trial) {
    const double length = std::pow(10.0, -6 + trial % 13);  // box sizes 1e-6 .. 1e6
    Eigen::Matrix<double, Dim, Dim> gradient;
    for (int a = 0; a < Dim; ++a)
      for (int b = 0; b < Dim; ++b) gradient(a, b) = random_vector<1>(rng, 0.05)[0];
    const Eigen::Matrix<double, Dim, Dim> map = Eigen::Matrix<double, Dim, Dim>::Identity() + gradient;
    NonaffineFitter<Dim> fitter;
    double displacement_scale = 0.0;
    for (int k = 0; k < 4 + trial % 9; ++k) {
      const auto r = random_vector<Dim>(rng, length);
      fitter.add(r, map * r);
      displacement_scale = std::max(displacement_scale, (gradient * r).squaredNorm());
    }
    const NonaffineFit<Dim> fit = fitter.fit();
    ASSERT_TRUE(fit.valid);
    EXPECT_LE(fit.chi, 1e-20 * displacement_scale) << "trial " << trial;
    EXPECT_LT((fit.gradient - gradient).norm(), 1e-12) << "trial " << trial;
  }
}
}  // namespace

TEST(Nonaffine, AffineMapsHaveZeroChi2d) {
  std::mt19937 rng(1);
  check_affine<2>(rng);
}

TEST(Nonaffine, AffineMapsHaveZeroChi3d) {
  std::mt19937 rng(2);
  check_affine<3>(rng);
}

// Triangular lattice, one neighbour moved by u. For the centre: X = (n a²/2) I, so
// χ = |u|²(1 − r_k X⁻¹ r_k) = |u|²(1 − 2/n). For the moved particle itself every
// neighbour moves by −u relative to it and Σ r = 0, so J = 0 and χ = n |u|².
TEST(Nonaffine, SingleDisplacedNeighbourClosedForm) {
  const double a = 1.7;
  const Eigen::Vector2d u(0.013, -0.021);
  NonaffineFitter<2> centre, moved;
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector2d r(a * std::cos(pi * k / 3), a * std::sin(pi * k / 3));
    centre.add(r, k == 2 ? Eigen::Vector2d(r + u) : r);
    moved.add(r, r - u);
  }
  EXPECT_NEAR(centre.fit().chi, u.squaredNorm() * (1.0 - 2.0 / 6.0), 1e-15);
  EXPECT_NEAR(moved.fit().chi, 6.0 * u.squaredNorm(), 1e-15);
  EXPECT_NEAR(moved.fit().gradient.norm(), 0.0, 1e-14);
}

TEST(Nonaffine, StrainInvariants) {
  NonaffineFit<2> fit;
  fit.gradient << 0.02, 0.0, 0.0, 0.02;  // isotropic: no shear
  EXPECT_NEAR(fit.volumetric(), 0.04, 1e-16);
  EXPECT_NEAR(fit.deviatoric(), 0.0, 1e-16);
  fit.gradient << 0.0, 0.03, 0.0, 0.0;  // simple shear γ = 0.03: sym part has ε_xy = 0.015
  EXPECT_NEAR(fit.volumetric(), 0.0, 1e-16);
  EXPECT_NEAR(fit.deviatoric(), 0.015, 1e-16);
}

// Too few, collinear or coplanar neighbours: no strain can be fitted; flagged, χ = 0.
TEST(Nonaffine, DegenerateNeighbourhoodsAreFlagged) {
  NonaffineFitter<2> one, collinear, nearly;
  one.add(Eigen::Vector2d(1, 0), Eigen::Vector2d(1.1, 0));
  for (int k = 1; k <= 4; ++k) {
    collinear.add(Eigen::Vector2d(k, 2 * k), Eigen::Vector2d(1.1 * k, 2 * k));
    nearly.add(Eigen::Vector2d(k, 2 * k + 1e-6 * k * k), Eigen::Vector2d(1.1 * k, 2 * k));
  }
  for (const auto* fitter : {&one, &collinear, &nearly}) {
    const auto fit = fitter->fit();
    EXPECT_FALSE(fit.valid);
    EXPECT_EQ(fit.chi, 0.0);
    EXPECT_FALSE(std::isnan(fit.gradient.sum()));
  }
  NonaffineFitter<3> coplanar;
  for (int k = 0; k < 6; ++k)
    coplanar.add(Eigen::Vector3d(std::cos(k), std::sin(k), 0), Eigen::Vector3d(std::cos(k), std::sin(k), 0.1));
  EXPECT_FALSE(coplanar.fit().valid);
  EXPECT_FALSE(NonaffineFitter<3>().fit().valid);
}

// Ω_i for radii 0.5 and 0.73 (sum 1.23): strictly closer than C, F (r_i + r_j) or r_i + r_j.
TEST(NeighbourRule, EachRegionsLimit) {
  const NeighbourRule cutoff{NeighbourRegion::Cutoff, 2.5}, radius{NeighbourRegion::Radius, 1.2},
      contacts{NeighbourRegion::Contacts, 0.0};
  EXPECT_EQ(cutoff.limit(0.5, 0.73), 2.5);
  EXPECT_EQ(radius.limit(0.5, 0.73), 1.2 * (0.5 + 0.73));
  EXPECT_EQ(contacts.limit(0.5, 0.73), 0.5 + 0.73);
  EXPECT_FALSE(cutoff.uses_radii());
  EXPECT_TRUE(radius.uses_radii() && contacts.uses_radii());
  for (const NeighbourRule* rule : {&cutoff, &radius, &contacts}) {
    const double limit = rule->limit(0.5, 0.73);
    EXPECT_TRUE(rule->is_neighbour(std::pow(0.999 * limit, 2), 0.5, 0.73));
    EXPECT_FALSE(rule->is_neighbour(limit * limit, 0.5, 0.73));  // touching the limit is outside
    EXPECT_EQ(rule->reach(0.73), rule->limit(0.73, 0.73));
  }
}

// X sums every valid particle, X_L and X_S their species; the mean is over the valid ones.
TEST(NonaffineTotals, SumsPerSpeciesAndMean) {
  NonaffineTotals totals;
  EXPECT_EQ(totals.mean(), 0.0);
  totals.add_valid(kLarge, 1.0);
  totals.add_valid(kSmall, 2.0);
  totals.add_valid(-1, 4.0);
  totals.add_invalid();
  EXPECT_EQ(totals.chi, 7.0);
  EXPECT_EQ(totals.chi_species[kLarge], 1.0);
  EXPECT_EQ(totals.chi_species[kSmall], 2.0);
  EXPECT_EQ(totals.valid, 3.0);
  EXPECT_EQ(totals.invalid, 1.0);
  EXPECT_EQ(totals.mean(), 7.0 / 3.0);
  const NonaffineTotals copy = NonaffineTotals::unpacked(totals.packed());
  EXPECT_EQ(copy.packed(), totals.packed());
}
