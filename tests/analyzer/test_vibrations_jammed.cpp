// Vibrations of disordered packings at force balance (made by the host LAMMPS with FIRE,
// tests/analyzer/jammed_packing.lmp, before this suite runs), on 1 and 2 MPI ranks:
// every method agrees with the dense reference — counts exactly, eigenvalues to the
// solver tolerance — and the floppy state below jamming breaks nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "jamvib/analyzer/dynamical_matrix.hpp"
#include "jamvib/analyzer/frames.hpp"
#include "jamvib/analyzer/kpm.hpp"
#include "jamvib/analyzer/petsc_session.hpp"
#include "jamvib/analyzer/vibrations.hpp"
#include "petsc_environment.h"

namespace {

jamvib::Frame read_frame(const std::string& path) {
  jamvib::FrameStream stream({path});
  jamvib::Frame frame;
  if (!stream.next(frame)) throw std::runtime_error("no frame in " + path);
  return frame;
}

jamvib::ModesOptions options_for(jamvib::ModesMethod method) {
  jamvib::ModesOptions options;
  options.method = method;
  options.settings.tolerance = 1e-12;
  options.bootstrap = 20;
  return options;
}

}  // namespace

TEST(JammedPacking, EveryMethodAgreesWithDense) {
  const jamvib::Frame frame = read_frame(JAMVIB_JAMMED_DUMP);
  const jamvib::ModesResult dense = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options_for(jamvib::ModesMethod::Dense));
  ASSERT_GT(dense.dofs, 400);
  const double norm = dense.matrix_norm;
  // An energy minimum: positive semi-definite, only the two translations are zero modes.
  EXPECT_EQ(dense.negative_modes, 0);
  EXPECT_EQ(dense.zero_modes, 2);
  EXPECT_TRUE(dense.warnings.empty()) << dense.warnings.front();
  const std::vector<double>& all = dense.solution.eigenvalues;

  const jamvib::ModesResult inertia = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options_for(jamvib::ModesMethod::Inertia));
  EXPECT_EQ(inertia.zero_modes, dense.zero_modes);
  EXPECT_EQ(inertia.negative_modes, dense.negative_modes);
  EXPECT_EQ(inertia.dos.counts, dense.dos.counts);
  EXPECT_EQ(inertia.dos.below, dense.dos.below);
  EXPECT_EQ(inertia.dos.above, 0);
  EXPECT_EQ(dense.dos.above, 0);  // √‖D‖_∞ bounds every frequency (Gershgorin)

  jamvib::ModesOptions lowest_options = options_for(jamvib::ModesMethod::Lowest);
  lowest_options.count = 60;
  const jamvib::ModesResult lowest = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, lowest_options);
  ASSERT_EQ(lowest.solution.eigenvalues.size(), 60u);
  EXPECT_TRUE(lowest.complete);
  for (int i = 0; i < 60; ++i) EXPECT_NEAR(lowest.solution.eigenvalues[i], all[i + 2], 1e-10 * norm) << i;
  EXPECT_LT(lowest.solution.max_relative_residual(), 1e-10);
  EXPECT_EQ(lowest.zero_modes, 2);
  // α from the same modes over a window both cover (up to halfway between the 40th and
  // 41st nonzero modes) is the same number.
  jamvib::ModesOptions window_fit = options_for(jamvib::ModesMethod::Dense);
  window_fit.alpha_upper = std::sqrt(0.5 * (all[41] + all[42]));
  const jamvib::ModesResult dense_fit = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, window_fit);
  window_fit.method = jamvib::ModesMethod::Lowest;
  window_fit.count = 60;
  const jamvib::ModesResult lowest_fit = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, window_fit);
  ASSERT_TRUE(dense_fit.alpha.valid);
  ASSERT_TRUE(lowest_fit.alpha.valid);
  EXPECT_EQ(lowest_fit.alpha.points, dense_fit.alpha.points);
  EXPECT_NEAR(lowest_fit.alpha.alpha, dense_fit.alpha.alpha, 1e-8);

  // A window in the bulk of the spectrum: the same eigenvalues as dense.
  jamvib::ModesOptions window_options = options_for(jamvib::ModesMethod::Window);
  const double a = std::sqrt(0.5 * (all[100] + all[101])), b = std::sqrt(0.5 * (all[160] + all[161]));
  window_options.window_lower = a;
  window_options.window_upper = b;
  const jamvib::ModesResult window = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, window_options);
  ASSERT_EQ(window.solution.eigenvalues.size(), 60u);
  for (int i = 0; i < 60; ++i) EXPECT_NEAR(window.solution.eigenvalues[i], all[101 + i], 1e-10 * norm) << i;

  // The modes nearest ω = 0.5 (inside the spectrum: an indefinite factorisation).
  jamvib::ModesOptions target_options = options_for(jamvib::ModesMethod::Target);
  target_options.target_omega = 0.5;
  target_options.count = 8;
  target_options.settings.vectors = true;
  const jamvib::ModesResult target = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, target_options);
  std::vector<double> nearest = all;
  std::sort(nearest.begin(), nearest.end(), [](double x, double y) { return std::abs(x - 0.25) < std::abs(y - 0.25); });
  nearest.resize(8);
  std::sort(nearest.begin(), nearest.end());
  ASSERT_EQ(target.solution.eigenvalues.size(), 8u);
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(target.solution.eigenvalues[i], nearest[i], 1e-10 * norm) << i;
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0) {
    ASSERT_EQ(target.solution.vectors.size(), 8u);
    for (const auto& v : target.solution.vectors) {
      const double pr = jamvib::participation_ratio(v, 2);
      EXPECT_GT(pr, 0.0);
      EXPECT_LE(pr, 1.0 + 1e-12);
    }
  }

  // auto on a "large" system: exact counts plus the lowest modes.
  jamvib::ModesOptions automatic = options_for(jamvib::ModesMethod::Auto);
  automatic.auto_dense_dofs = 100;
  automatic.count = 30;
  const jamvib::ModesResult chosen = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, automatic);
  EXPECT_EQ(chosen.method, "inertia+lowest");
  EXPECT_EQ(chosen.dos.counts, dense.dos.counts);
  EXPECT_EQ(chosen.solution.eigenvalues.size(), 30u);
  EXPECT_TRUE(chosen.complete);
}

// Below jamming (φ = 0.80, short of force balance), rattlers kept, unstressed: a huge null
// space — each contact adds one to the rank, so at least dofs − contacts zero modes.
// Dense and inertia count the same zero modes and the same bins, and nothing breaks.
TEST(FloppyPacking, ZeroModesCountedExactly) {
  const jamvib::Frame frame = read_frame(JAMVIB_FLOPPY_DUMP);
  jamvib::ModesOptions dense_options = options_for(jamvib::ModesMethod::Dense);
  dense_options.matrix.remove_rattlers = false;
  dense_options.matrix.stressed = false;
  const jamvib::ModesResult dense = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, dense_options);
  jamvib::ModesOptions inertia_options = dense_options;
  inertia_options.method = jamvib::ModesMethod::Inertia;
  const jamvib::ModesResult inertia = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, inertia_options);
  EXPECT_GE(dense.zero_modes, dense.dofs - static_cast<std::int64_t>(dense.contacts));
  EXPECT_GT(dense.zero_modes, 100);
  EXPECT_EQ(dense.negative_modes, 0);
  EXPECT_EQ(inertia.zero_modes, dense.zero_modes);
  EXPECT_EQ(inertia.negative_modes, dense.negative_modes);
  EXPECT_EQ(inertia.dos.counts, dense.dos.counts);
  const jamvib::ModesResult removed = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options_for(jamvib::ModesMethod::Auto));
  EXPECT_LT(removed.dofs, dense.dofs);
}

// The kernel polynomial method against the dense spectrum. (1) Its stochastic moments are
// unbiased trace estimates: with R Rademacher probes, μ̂_n − μ_n has standard deviation
// at most √(2 ‖P T_n P‖_F² / R) ≤ √(2 (dofs − d) / R) (Hutchinson), so every moment
// lies within 5 of those. (2) With exact moments, the Jackson kernel (positive, of width
// σ ≈ π/M in x) smears each eigenvalue by a few σ only: the cumulative count at λ lies
// between the exact counts at λ ∓ 6σ, up to the kernel's Gaussian tail. (3) End to end,
// the DOS bins above the resolution follow the dense ones within those bounds.
TEST(JammedPacking, KernelPolynomialMethodIsUnbiasedAndResolvesWhatItClaims) {
  const jamvib::Frame frame = read_frame(JAMVIB_JAMMED_DUMP);
  const jamvib::ModesResult dense = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options_for(jamvib::ModesMethod::Dense));
  const std::vector<double>& all = dense.solution.eigenvalues;
  ASSERT_EQ(dense.zero_modes, 2);
  const std::vector<double> nonzero(all.begin() + 2, all.end());
  const jamvib::DynamicalMatrix dynamical(PETSC_COMM_WORLD, frame, jamvib::DynamicalMatrixOptions{});
  jamvib::KpmRequest request;
  request.moments = 256;
  request.probes = 16;
  request.deflation = dynamical.translations();
  const jamvib::KpmMoments moments = jamvib::kpm_moments(dynamical.matrix(), request);
  ASSERT_EQ(moments.products, request.probes * request.moments / 2);
  // Gershgorin really bounds the spectrum.
  EXPECT_LT(moments.lower, all.front());
  EXPECT_GT(moments.upper, all.back());
  const double centre = 0.5 * (moments.upper + moments.lower), half = 0.5 * (moments.upper - moments.lower);
  jamvib::KpmMoments exact = moments;
  const double bound = 5.0 * std::sqrt(2.0 * static_cast<double>(nonzero.size()) / request.probes);
  for (int n = 0; n < request.moments; ++n) {
    double mu = 0.0;
    for (double lambda : nonzero) mu += std::cos(n * std::acos((lambda - centre) / half));
    exact.mu[n] = mu;
    EXPECT_NEAR(moments.mu[n], mu, bound) << "moment " << n;
  }
  // Every nonzero mode is counted once over the whole range.
  EXPECT_NEAR(jamvib::kpm_count(exact, moments.lower, moments.upper), static_cast<double>(nonzero.size()),
              1e-9 * nonzero.size());
  auto exact_below = [&](double lambda) {
    return static_cast<double>(std::lower_bound(nonzero.begin(), nonzero.end(), lambda) - nonzero.begin());
  };
  const double width = 6.0 * M_PI / request.moments * half;  // 6σ in λ
  for (int k = 1; k < 40; ++k) {
    const double lambda = moments.lower + (moments.upper - moments.lower) * k / 40.0;
    const double smoothed = jamvib::kpm_count(exact, moments.lower, lambda);
    EXPECT_GE(smoothed, exact_below(lambda - width) - 0.05) << "lambda " << lambda;
    EXPECT_LE(smoothed, exact_below(lambda + width) + 0.05) << "lambda " << lambda;
  }

  // End to end: `kpm` bins within the smoothing bounds widened by 5 sampling errors.
  jamvib::ModesOptions options = options_for(jamvib::ModesMethod::Kpm);
  options.kpm_moments = 256;
  options.kpm_probes = 16;
  const jamvib::ModesResult kpm = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options);
  EXPECT_EQ(kpm.method, "kpm");
  EXPECT_EQ(kpm.zero_modes, -1);
  EXPECT_FALSE(kpm.alpha.valid);
  EXPECT_EQ(kpm.dos.nonzero_modes, static_cast<std::int64_t>(nonzero.size()));
  EXPECT_NEAR(kpm.kpm_omega_resolution, std::sqrt(moments.resolution()), 1e-12);
  ASSERT_EQ(kpm.dos.expected.size(), dense.dos.counts.size());
  double checked = 0;
  for (std::size_t b = 0; b < kpm.dos.expected.size(); ++b) {
    const double lo = kpm.dos.edges[b] * kpm.dos.edges[b], hi = kpm.dos.edges[b + 1] * kpm.dos.edges[b + 1];
    // The bin's count is a trace of f(Ã) with 0 ≤ f ≤ 1 (a positive kernel smoothing an
    // indicator), so its Hutchinson variance is at most 2 Σ_k f(x_k)² / R ≤ 2 (widest count) / R.
    const double widest = exact_below(hi + width) - exact_below(lo - width);
    const double sampling = 5.0 * std::sqrt(2.0 * (widest + 1.0) / options.kpm_probes);
    EXPECT_GE(kpm.dos.expected[b], exact_below(hi - width) - exact_below(lo + width) - sampling) << "bin " << b;
    EXPECT_LE(kpm.dos.expected[b], widest + sampling) << "bin " << b;
    EXPECT_GE(kpm.dos.expected_error[b], 0.0);
    checked += dense.dos.counts[b];
  }
  EXPECT_GT(checked, 0.9 * nonzero.size());
}
