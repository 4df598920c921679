// S(q) against exact properties: Bragg peaks of a perfect lattice, the ideal gas, the
// partial-sum identity, and a direct trigonometric evaluation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "jamvib/core/structure/structure_factor.hpp"

using namespace jamvib::core;

// Square lattice a = 1 in an L = 12 box: S(q) = N at the reciprocal vectors 2π(h, k) and
// 0 at every other q of the box's reciprocal lattice. With bins narrower than the spacing
// of |q| values, the bin holding |q| = 2π has S = N·(4 Bragg vectors)/(vectors in bin).
TEST(StructureFactor, SquareLatticeBraggPeaks) {
  std::vector<Eigen::Vector2d> x;
  std::vector<int> species;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) {
      x.emplace_back(i + 0.1, j + 0.3);
      species.push_back(kLarge);
    }
  const auto s = structure_factor<2>(x, species, Eigen::Vector2d(12, 12), 7.0, 0.02);
  double total = 0.0;
  for (std::size_t b = 0; b < s.s_total.size(); ++b) {
    if (s.wavevectors[b] == 0) continue;
    const bool bragg = s.q_lo[b] <= 2 * pi && 2 * pi < s.q_hi[b];
    if (bragg) {
      EXPECT_NEAR(s.s_total[b], 144.0 * 4.0 / s.wavevectors[b], 1e-8);
    } else {
      EXPECT_NEAR(s.s_total[b], 0.0, 1e-8) << "q in [" << s.q_lo[b] << ", " << s.q_hi[b] << ")";
    }
    total += s.s_total[b];
  }
  EXPECT_GT(total, 1.0);
}

// Ideal gas: every |ρ(q)|²/N is exponentially distributed with mean 1; averaged over all
// q up to q_max the mean is 1 within 3/sqrt(number of independent q).
TEST(StructureFactor, IdealGasIsOne) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 30.0);
  std::vector<Eigen::Vector2d> x(2000);
  std::vector<int> species(2000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = Eigen::Vector2d(u(rng), u(rng));
    species[i] = i % 2;
  }
  const auto s = structure_factor<2>(x, species, Eigen::Vector2d(30, 30), 10.0, 10.0);
  ASSERT_EQ(s.s_total.size(), 1u);
  const double independent = s.wavevectors[0] / 2.0;
  EXPECT_NEAR(s.s_total[0], 1.0, 3.0 / std::sqrt(independent));
  // The partials add up: S = S_LL + S_SS + 2 S_mix, an identity.
  EXPECT_NEAR(s.s_ll[0] + s.s_ss[0] + 2.0 * s.s_mix[0], s.s_total[0], 1e-10);
  EXPECT_NEAR(s.s_ll[0], 0.5, 3.0 / std::sqrt(independent));  // half the particles
}

// Against Σ cos cos + sin sin evaluated with trigonometry, for a small 3d system.
TEST(StructureFactor, MatchesDirectTrigonometricSum3d) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d L(5.0, 6.0, 7.0);
  std::vector<Eigen::Vector3d> x(40);
  std::vector<int> species(40);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = Eigen::Vector3d(L[0] * u(rng), L[1] * u(rng), L[2] * u(rng));
    species[i] = i < 25 ? kLarge : kSmall;
  }
  const double q_max = 4.0, width = 0.5;
  const auto s = structure_factor<3>(x, species, L, q_max, width);
  std::vector<double> ll(s.s_ll.size(), 0.0), mix(s.s_ll.size(), 0.0);
  std::vector<long> count(s.s_ll.size(), 0);
  const int nx = 3, ny = 3, nz = 4;
  for (int a = -nx; a <= nx; ++a)
    for (int b = -ny; b <= ny; ++b)
      for (int c = -nz; c <= nz; ++c) {
        const Eigen::Vector3d q(2 * pi * a / L[0], 2 * pi * b / L[1], 2 * pi * c / L[2]);
        const double norm = q.norm();
        if (norm == 0.0 || norm >= q_max) continue;
        double cl = 0, sl = 0, cs = 0, ss = 0;
        for (std::size_t i = 0; i < x.size(); ++i) {
          const double phase = q.dot(x[i]);
          (species[i] == kLarge ? cl : cs) += std::cos(phase);
          (species[i] == kLarge ? sl : ss) += std::sin(phase);
        }
        const int bin = static_cast<int>(norm / width);
        ll[bin] += (cl * cl + sl * sl) / x.size();
        mix[bin] += (cl * cs + sl * ss) / x.size();
        ++count[bin];
      }
  for (std::size_t b = 0; b < ll.size(); ++b) {
    ASSERT_EQ(s.wavevectors[b], count[b]) << "bin " << b;
    if (count[b] == 0) continue;
    EXPECT_NEAR(s.s_ll[b], ll[b] / count[b], 1e-10);
    EXPECT_NEAR(s.s_mix[b], mix[b] / count[b], 1e-10);
  }
}

// A q range whose grid could not be stored (here 1e6 box lengths per 1/q) is a clear
// refusal naming q_max, not an allocation failure.
TEST(StructureFactor, RefusesAGridTooLargeToStore) {
  const std::vector<Eigen::Vector2d> x = {Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(2.0, 3.0)};
  const std::vector<int> species = {kLarge, kSmall};
  try {
    structure_factor<2>(x, species, Eigen::Vector2d(5e7, 5e7), 20.0, 0.05);
    FAIL() << "no refusal";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("lower q_max"), std::string::npos) << error.what();
  }
}

// The largest affordable q_max: the cost (wavevectors (2⌊qL/2π⌋ + 1)^d times N) counted
// by hand for a 2d box, the bound found is within budget and anything 2e-9 of the wanted
// q_max above it is not; an affordable q_max is returned as it is.
TEST(StructureFactor, AffordableQMaxIsTheLargestWithinTheBudget) {
  const Eigen::Vector2d box(500.0, 400.0);
  const std::size_t n = 100000;
  const StructureFactorCost cost = structure_factor_cost<2>(n, box, 20.0);
  const double mx = std::floor(20.0 * 500.0 / (2 * pi)), my = std::floor(20.0 * 400.0 / (2 * pi));
  EXPECT_EQ(cost.wavevectors, (2 * mx + 1) * (2 * my + 1));
  EXPECT_EQ(cost.work, cost.wavevectors * n);
  for (double budget : {3e9, 1e10, 1e11}) {
    const double q = affordable_q_max<2>(n, box, 20.0, budget);
    ASSERT_GT(q, 0.0);
    EXPECT_TRUE(structure_factor_cost<2>(n, box, q).affordable(budget)) << budget;
    EXPECT_FALSE(structure_factor_cost<2>(n, box, q + 2e-9 * 20.0).affordable(budget)) << budget;
  }
  EXPECT_EQ(affordable_q_max<2>(3000, Eigen::Vector2d(80.0, 80.0), 20.0, 3e9), 20.0);
  const Eigen::Vector3d cube(60.0, 60.0, 60.0);
  const double q3 = affordable_q_max<3>(50000, cube, 20.0, 3e9);
  EXPECT_TRUE(structure_factor_cost<3>(50000, cube, q3).affordable(3e9));
  EXPECT_FALSE(structure_factor_cost<3>(50000, cube, q3 + 4e-8).affordable(3e9));
}
