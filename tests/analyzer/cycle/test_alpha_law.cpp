// Fits of α(Δφ) ([PGS] Fig. 4): exact laws are recovered to rounding; on noisy data the
// reported errors are honest — the pulls (fit − truth)/error over many noise draws have
// unit spread.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <stdexcept>
#include <vector>

#include "jamvib/analyzer/cycle/alpha_law.hpp"
#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/io/tables.hpp"

namespace {
std::vector<double> grid() {
  std::vector<double> x;
  for (int k = 0; k < 30; ++k) x.push_back(0.002 * std::pow(60.0, k / 29.0));  // Δφ from 0.002 to 0.12
  return x;
}
}  // namespace

TEST(AlphaLaw, ExactLawsAreRecovered) {
  const std::vector<double> x = grid();
  std::vector<double> power, offset, sigma(x.size(), 0.05);
  for (double v : x) {
    power.push_back(2.1 * std::pow(v, 0.62));
    offset.push_back(0.2 + 3.0 * std::pow(v, 0.6));
  }
  const jamvib::AlphaLawFit p = jamvib::fit_alpha_law(x, power, sigma, jamvib::AlphaLaw::Power);
  ASSERT_TRUE(p.valid) << p.note;
  EXPECT_NEAR(p.alpha0, 2.1, 1e-8);
  EXPECT_NEAR(p.nu, 0.62, 1e-8);
  EXPECT_LT(p.chi2_reduced, 1e-12);
  const jamvib::AlphaLawFit o = jamvib::fit_alpha_law(x, offset, sigma, jamvib::AlphaLaw::Offset);
  ASSERT_TRUE(o.valid) << o.note;
  EXPECT_NEAR(o.alpha0, 0.2, 1e-7);
  EXPECT_NEAR(o.amplitude, 3.0, 1e-7);
  EXPECT_NEAR(o.nu, 0.6, 1e-7);
}

TEST(AlphaLaw, ErrorsMatchTheScatterOfRepeatedFits) {
  const std::vector<double> x = grid();
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> pulls;
  for (int draw = 0; draw < 300; ++draw) {
    std::vector<double> y, s;
    for (double v : x) {
      const double sd = 0.03;
      y.push_back(2.0 * std::pow(v, 0.65) + sd * noise(rng));
      s.push_back(sd);
    }
    const jamvib::AlphaLawFit fit = jamvib::fit_alpha_law(x, y, s, jamvib::AlphaLaw::Power);
    ASSERT_TRUE(fit.valid);
    pulls.push_back((fit.nu - 0.65) / fit.nu_error);
  }
  double mean = 0.0, square = 0.0;
  for (double p : pulls) mean += p;
  mean /= pulls.size();
  for (double p : pulls) square += (p - mean) * (p - mean);
  const double spread = std::sqrt(square / (pulls.size() - 1));
  // 300 draws: the spread of a unit normal is known to ±~4% (1 sigma); allow ±20%.
  EXPECT_NEAR(spread, 1.0, 0.2);
  EXPECT_NEAR(mean, 0.0, 0.25);
}

TEST(AlphaLaw, TooFewPointsIsInvalidNotACrash) {
  const jamvib::AlphaLawFit fit = jamvib::fit_alpha_law({0.01, -0.02, 0.03}, {0.5, 0.4, 0.7}, {0.1, 0.1, 0.1},
                                                        jamvib::AlphaLaw::Offset);
  EXPECT_FALSE(fit.valid);
  EXPECT_FALSE(fit.note.empty());
}

// Branches split at the densest frame of a modes table; Δφ from each branch's density.
TEST(AlphaLaw, BranchesFromAModesTable) {
  const char* path = "alpha_law_modes.csv";
  {
    std::ofstream out(path);
    out.precision(17);
    out << "step,phi,alpha,alpha_error,other\n";
    const double phis[] = {0.84, 0.86, 0.88, 0.90, 0.92, 0.95, 0.93, 0.91, 0.89, 0.87, 0.85};
    for (int k = 0; k < 11; ++k) {
      const bool compression = k <= 5;
      const double dphi = phis[k] - (compression ? 0.83 : 0.84);
      out << k << "," << phis[k] << "," << 1.5 * std::pow(dphi, compression ? 0.5 : 0.7) << ",0.01,x\n";
    }
    out << "99,0.80,,,x\n";        // no α below jamming, as older tables say it
    out << "98,0.79,nan,nan,x\n";  // and as jamvib writes it
  }
  const jamvib::AlphaBranches b = jamvib::fit_alpha_branches(path, 0.83, 0.84, jamvib::AlphaLaw::Power);
  ASSERT_TRUE(b.compression.valid);
  ASSERT_TRUE(b.decompression.valid);
  EXPECT_NEAR(b.compression.nu, 0.5, 1e-8);
  EXPECT_NEAR(b.decompression.nu, 0.7, 1e-8);
  EXPECT_EQ(b.compression.points, 6);
  EXPECT_EQ(b.decompression.points, 5);
  std::remove(path);
  EXPECT_THROW(jamvib::fit_alpha_branches("no-such-table.csv", 0.83, 0.84, jamvib::AlphaLaw::Power), jamvib::InputError);
}

// The sensitivity of ν: for every window column the table has and every choice of
// densities, the same fit. A table whose shifted windows follow exact laws with ν = 0.5,
// 0.6 and 0.4 (compression) gives those three back for the true densities, and a choice
// of φ_J off by 0.005 moves ν away from them.
TEST(AlphaLaw, SensitivityCoversWindowsAndDensities) {
  const char* path = "alpha_sensitivity_modes.csv";
  {
    std::ofstream out(path);
    out.precision(17);
    out << "step,phi,alpha,alpha_error,alpha_down,alpha_down_error,alpha_up,alpha_up_error\n";
    const double phis[] = {0.84, 0.86, 0.88, 0.90, 0.92, 0.95, 0.93, 0.91, 0.89, 0.87, 0.85};
    for (int k = 0; k < 11; ++k) {
      const double dphi = phis[k] - (k <= 5 ? 0.83 : 0.84);
      out << k << "," << phis[k];
      for (double nu : {0.5, 0.6, 0.4}) out << "," << 1.5 * std::pow(dphi, nu) << ",0.01";
      out << "\n";
    }
  }
  const std::vector<jamvib::JammingChoice> choices{{"true", 0.83, 0.84}, {"shifted", 0.825, 0.835}};
  const auto rows = jamvib::alpha_sensitivity(jamvib::read_modes_table(path), choices, jamvib::AlphaLaw::Power);
  ASSERT_EQ(rows.size(), 6u);
  const double expected[] = {0.5, 0.6, 0.4};
  for (int w = 0; w < 3; ++w) {
    ASSERT_TRUE(rows[w].compression.valid && rows[w].decompression.valid);
    EXPECT_EQ(rows[w].densities, "true");
    EXPECT_NEAR(rows[w].compression.nu, expected[w], 1e-8) << rows[w].column;
    EXPECT_NEAR(rows[w].decompression.nu, expected[w], 1e-8) << rows[w].column;
    EXPECT_GT(std::abs(rows[3 + w].compression.nu - expected[w]), 0.02) << rows[3 + w].column;
  }
  std::remove(path);
}
