// The jamming detector: exact stencil weights, and recovery of a known φ_J from noisy
// synthetic fractions on even and uneven grids.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/cycle/jamming.hpp"

// Five-point weights differentiate quartics exactly on any nodes; on an even grid they
// are the textbook (1, -8, 0, 8, -1)/(12 h).
TEST(Jamming, StencilIsExactForQuartics) {
  const std::vector<double> even = {0.0, 0.1, 0.2, 0.3, 0.4};
  const auto w = jamvib::derivative_weights(0.2, even);
  const double expected[5] = {1.0 / 1.2, -8.0 / 1.2, 0.0, 8.0 / 1.2, -1.0 / 1.2};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(w[k], expected[k], 1e-12);
  const std::vector<double> uneven = {0.8, 0.803, 0.811, 0.812, 0.83};
  auto f = [](double x) { return 3 * x * x * x * x - 2 * x * x * x + x - 5; };
  auto df = [](double x) { return 12 * x * x * x - 6 * x * x + 1; };
  for (double x0 : {0.8, 0.811, 0.83}) {
    const auto v = jamvib::derivative_weights(x0, uneven);
    double d = 0;
    for (int k = 0; k < 5; ++k) d += v[k] * f(uneven[k]);
    EXPECT_NEAR(d, df(x0), 1e-7);
  }
}

// n(φ) = 1/(1 + exp(−(φ − φ_J)/w)) sampled every Δφ (even, or jittered by up to 40%),
// noise 1e-3: the detected φ_J lies within one grid step of the true one, and the
// reported uncertainty stays below 1.5 steps.
TEST(Jamming, RecoversAKnownJammingDensity) {
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 1e-3);
  std::uniform_real_distribution<double> jitter(-0.4, 0.4);
  for (bool uneven : {false, true}) {
    for (double phi_j : {0.8312, 0.8467}) {
      std::vector<double> phi, n_large, n_small;
      for (double x = 0.80; x <= 0.95; x += 0.002) {
        const double at = x + (uneven ? jitter(rng) * 0.002 : 0.0);
        phi.push_back(at);
        n_large.push_back(1.0 / (1.0 + std::exp(-(at - phi_j) / 0.002)) + noise(rng));
        n_small.push_back(1.0 / (1.0 + std::exp(-(at - phi_j - 0.001) / 0.002)) + noise(rng));
      }
      const jamvib::BranchDensity density = jamvib::branch_density(phi, n_large, n_small);
      ASSERT_TRUE(density.large.found && density.small.found);
      // Within the grid step (0.002) of the two species' mean transition.
      EXPECT_NEAR(density.phi, phi_j + 0.0005, 0.002) << "uneven " << uneven;
      EXPECT_LT(density.uncertainty, 0.003);
      EXPECT_GT(density.large.peak_slope, 0.0);
    }
  }
}

TEST(Jamming, FlatOrShortBranchesFindNothing) {
  EXPECT_FALSE(jamvib::locate_jamming({0.8, 0.81, 0.82}, {0, 0, 1}).found);
  EXPECT_FALSE(jamvib::locate_jamming({0.8, 0.81, 0.82, 0.83, 0.84, 0.85}, {0, 0, 0, 0, 0, 0}).found);
  EXPECT_EQ(jamvib::branch_density({0.8, 0.81}, {}, {}).phi, 0.0);
}

// A cosine branch dumped evenly in time is crowded at its start (steps of 1e-4 in φ); there
// one frame-to-frame jump of 0.13 in n (an avalanche) outweighs, per unit φ, a genuine
// transition of width 0.005 at φ = 0.83. Averaged in bins of 0.002 the transition wins.
TEST(Jamming, BinningKeepsAnEarlyJumpFromPosingAsTheTransition) {
  std::vector<double> phi, n;
  for (double x = 0.80; x < 0.806; x += 1e-4) phi.push_back(x);
  for (double x = 0.806; x <= 0.88; x += 0.002) phi.push_back(x);
  for (double x : phi) n.push_back((x >= 0.8062 ? 0.13 : 0.0) + 0.87 / (1.0 + std::exp(-(x - 0.83) / 0.005)));
  const jamvib::JammingPoint raw = jamvib::locate_jamming(phi, n);
  ASSERT_TRUE(raw.found);
  EXPECT_LT(raw.phi, 0.81);  // the artefact the binning is for
  const jamvib::JammingPoint binned = jamvib::locate_jamming(phi, n, 0.002);
  ASSERT_TRUE(binned.found);
  EXPECT_NEAR(binned.phi, 0.83, 0.002);
}

// The half-rise marker is where the species-mean fraction first reaches half its top value.
TEST(Jamming, HalfRiseMarkerInterpolatesTheCrossing) {
  std::vector<double> phi, large, small;
  for (int k = 0; k <= 40; ++k) {
    const double x = 0.80 + 0.002 * k;
    phi.push_back(x);
    large.push_back(std::min(1.0, std::max(0.0, (x - 0.82) / 0.02)));  // 0 → 1 over [0.82, 0.84]
    small.push_back(std::min(1.0, std::max(0.0, (x - 0.83) / 0.02)));  // 0 → 1 over [0.83, 0.85]
  }
  // Mean reaches 0.5 at φ = 0.835 (large 0.75, small 0.25).
  EXPECT_NEAR(jamvib::branch_density(phi, large, small).midpoint, 0.835, 1e-12);
  // Without small discs (all zero) only the large fraction counts: 0.83.
  EXPECT_NEAR(jamvib::branch_density(phi, large, std::vector<double>(phi.size(), 0.0)).midpoint, 0.83, 1e-12);
}

// Quenched frames: p = 0 below φ_J and p = c (φ − φ_J) above (linear contacts); the onset
// extrapolated from the jammed frames is φ_J to rounding, also with the frames in any
// order and a curvature c₂ (φ − φ_J)² that the 0.02 span keeps small (a line through
// c₂ x² on [0, s] sits c₂ s²/6 low at x = 0: the intercept moves by about c₂ s²/(6c) =
// 1.9e-4; allowed 5e-4, a fifth of the grid step); no jammed frame, or fewer than 3, is
// no density.
TEST(Jamming, PressureOnsetExtrapolatesTheQuenchedPressure) {
  std::vector<double> phi, linear, curved;
  for (int k = 0; k < 60; ++k) {
    const double x = 0.80 + 0.0025 * ((k * 37) % 60);  // shuffled grid
    phi.push_back(x);
    const double dphi = std::max(0.0, x - 0.8412);
    linear.push_back(0.7 * dphi);
    curved.push_back(0.7 * dphi + 2.0 * dphi * dphi);
  }
  const jamvib::BranchDensity exact = jamvib::pressure_onset(phi, linear);
  ASSERT_TRUE(exact.found);
  EXPECT_NEAR(exact.phi, 0.8412, 1e-12);
  EXPECT_NEAR(exact.uncertainty, 0.5 * 0.0025, 1e-12);  // half the step below the first jammed frame
  const jamvib::BranchDensity bent = jamvib::pressure_onset(phi, curved);
  ASSERT_TRUE(bent.found);
  EXPECT_NEAR(bent.phi, 0.8412, 5e-4);
  EXPECT_FALSE(jamvib::pressure_onset(phi, std::vector<double>(phi.size(), 0.0)).found);
  EXPECT_FALSE(jamvib::pressure_onset({0.8, 0.9, 0.95}, {0.0, 0.01, 0.02}).found);
}

// A φ that is not a number once made the binning loop forever. In the library such points
// are left out (the transition is found from the rest); in a `jamvib structure` table,
// which never has them, an empty or NaN φ or fraction is an InputError at its line.
TEST(Jamming, NonFiniteDensitiesNeitherHangNorPass) {
  std::vector<double> phi, n;
  for (int k = 0; k <= 80; ++k) {
    phi.push_back(0.80 + 0.001 * k);
    n.push_back(1.0 / (1.0 + std::exp(-(phi.back() - 0.84) / 0.003)));
  }
  std::vector<double> holed_phi = phi, holed_n = n;
  holed_phi[10] = std::nan("");
  holed_n[50] = std::nan("");
  const jamvib::JammingPoint clean = jamvib::locate_jamming(phi, n, 0.002);
  const jamvib::JammingPoint holed = jamvib::locate_jamming(holed_phi, holed_n, 0.002);
  ASSERT_TRUE(clean.found && holed.found);
  EXPECT_NEAR(holed.phi, clean.phi, 0.002);
  for (const char* field : {"", "nan", "inf"}) {
    const std::string path = std::string("jamming_nonfinite_") + (*field ? field : "empty") + ".csv";
    {
      std::ofstream out(path);
      out << "step,phi,branch,rigid_L,rigid_S,pressure\n";
      for (int k = 0; k < 20; ++k)
        out << k << "," << (k == 7 ? std::string(field) : std::to_string(0.80 + 0.002 * k)) << ",compression,0.5,0.5,0.1\n";
    }
    for (const char* on : {"rigid", "pressure"}) {
      try {
        jamvib::jamming_from_table(path, on, 0.002);
        ADD_FAILURE() << "a table with phi '" << field << "' was accepted (--on " << on << ")";
      } catch (const jamvib::InputError& error) {
        const std::string what = error.what();
        EXPECT_NE(what.find(path), std::string::npos) << what;
        EXPECT_NE(what.find("phi"), std::string::npos) << what;
        EXPECT_NE(what.find("9"), std::string::npos) << what;  // the file line of that row
      }
    }
    std::remove(path.c_str());
  }
}

// What `jamvib jamming` writes, the other commands read back (jamming_densities, the one
// reader alpha, moduli and summary share): each transition's phi, uncertainty and half-rise
// exactly; a transition not found (null in the JSON), a missing key, or a file that is not
// JSON: NaN, or an InputError naming the file.
TEST(Jamming, DensitiesReadBackWhatTheReportWrote) {
  jamvib::JammingReport report;
  report.on = "rigid";
  report.bin_width = 0.002;
  report.jamming.found = true;
  report.jamming.phi = 0.8137;
  report.jamming.uncertainty = 0.0012;
  report.jamming.midpoint = 0.8121;
  report.unjamming.found = false;
  report.unjamming.midpoint = std::nan("");
  const jamvib::JammingDensities read = jamvib::jamming_densities(jamvib::jamming_json(report));
  EXPECT_EQ(read.jamming.phi, 0.8137);
  EXPECT_EQ(read.jamming.uncertainty, 0.0012);
  EXPECT_EQ(read.jamming.half_rise_phi, 0.8121);
  EXPECT_TRUE(std::isnan(read.unjamming.phi));
  EXPECT_TRUE(std::isnan(read.unjamming.half_rise_phi));
  const jamvib::JammingDensities empty = jamvib::jamming_densities(nlohmann::json::object());
  EXPECT_TRUE(std::isnan(empty.jamming.phi) && std::isnan(empty.unjamming.uncertainty));
  const std::string path = "jamming_densities_not_json.json";
  std::ofstream(path) << "{\"phi_J\": ";
  try {
    jamvib::read_jamming_densities(path);
    ADD_FAILURE() << "a cut JSON was read";
  } catch (const jamvib::InputError& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
  }
  std::remove(path.c_str());
}
