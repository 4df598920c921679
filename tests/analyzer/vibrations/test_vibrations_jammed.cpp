// Vibrations of disordered packings at force balance (made by the host LAMMPS with FIRE,
// tests/analyzer/jammed_packing.lmp, before this suite runs), on 1 and 2 MPI ranks:
// every method agrees with the dense reference — counts exactly, eigenvalues to the
// solver tolerance — and the floppy state below jamming breaks nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "jamvib/analyzer/vibrations/dynamical_matrix.hpp"
#include "jamvib/analyzer/io/frames.hpp"
#include "jamvib/analyzer/vibrations/kpm.hpp"
#include "jamvib/analyzer/parallel/petsc_session.hpp"
#include "jamvib/analyzer/vibrations/vibrations.hpp"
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

// The dense spectrum of the jammed packing: the reference every method is held to,
// computed once (collectively: every rank runs the tests in the same order).
struct DenseReference {
  jamvib::Frame frame;
  jamvib::ModesResult dense;
};
const DenseReference& dense_reference() {
  static const DenseReference reference = [] {
    DenseReference r;
    r.frame = read_frame(JAMVIB_JAMMED_DUMP);
    r.dense = jamvib::analyse_modes(PETSC_COMM_WORLD, r.frame, options_for(jamvib::ModesMethod::Dense));
    return r;
  }();
  return reference;
}

class JammedVersusDense : public ::testing::Test {
 protected:
  const jamvib::Frame& frame = dense_reference().frame;
  const jamvib::ModesResult& dense = dense_reference().dense;
  const std::vector<double>& all = dense.solution.eigenvalues;
  const double norm = dense.matrix_norm;
};

TEST_F(JammedVersusDense, DenseIsAnEnergyMinimum) {
  ASSERT_GT(dense.dofs, 400);
  // Positive semi-definite, only the two translations are zero modes.
  EXPECT_EQ(dense.negative_modes, 0);
  EXPECT_EQ(dense.zero_modes, 2);
  EXPECT_TRUE(dense.warnings.empty()) << dense.warnings.front();
  EXPECT_EQ(dense.dos.above, 0);  // √‖D‖_∞ bounds every frequency (Gershgorin)
}

TEST_F(JammedVersusDense, InertiaCountsEqualDense) {
  const jamvib::ModesResult inertia = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options_for(jamvib::ModesMethod::Inertia));
  EXPECT_EQ(inertia.zero_modes, dense.zero_modes);
  EXPECT_EQ(inertia.negative_modes, dense.negative_modes);
  EXPECT_EQ(inertia.dos.counts, dense.dos.counts);
  EXPECT_EQ(inertia.dos.below, dense.dos.below);
  EXPECT_EQ(inertia.dos.above, 0);
}

TEST_F(JammedVersusDense, LowestModesEqualDense) {
  jamvib::ModesOptions lowest_options = options_for(jamvib::ModesMethod::Lowest);
  lowest_options.count = 60;
  const jamvib::ModesResult lowest = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, lowest_options);
  ASSERT_EQ(lowest.solution.eigenvalues.size(), 60u);
  EXPECT_TRUE(lowest.complete);
  for (int i = 0; i < 60; ++i) EXPECT_NEAR(lowest.solution.eigenvalues[i], all[i + 2], 1e-10 * norm) << i;
  EXPECT_LT(lowest.solution.max_relative_residual(), 1e-10);
  EXPECT_EQ(lowest.zero_modes, 2);
}

// The cumulative estimator from the same modes over a window both cover (below the 40th
// nonzero mode) is the same number.
TEST_F(JammedVersusDense, CumulativeAlphaFromLowestModesEqualsDense) {
  jamvib::ModesOptions window_fit = options_for(jamvib::ModesMethod::Dense);
  window_fit.alpha_estimator = jamvib::AlphaEstimator::Cumulative;
  window_fit.alpha_lower = 1e-3;
  window_fit.alpha_upper = std::sqrt(all[41]) / 1.3;  // in ω_0 = 1 (unit k and masses)
  const jamvib::ModesResult dense_fit = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, window_fit);
  window_fit.method = jamvib::ModesMethod::Lowest;
  window_fit.count = 60;
  const jamvib::ModesResult lowest_fit = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, window_fit);
  ASSERT_TRUE(dense_fit.alpha.valid) << dense_fit.alpha.note;
  ASSERT_TRUE(lowest_fit.alpha.valid) << lowest_fit.alpha.note;
  EXPECT_EQ(lowest_fit.alpha.source, "modes");
  EXPECT_EQ(lowest_fit.alpha.bins, dense_fit.alpha.bins);
  EXPECT_NEAR(lowest_fit.alpha.alpha, dense_fit.alpha.alpha, 1e-8);
}

// The cumulative estimator with modes of a window that covers the α window from above a
// (so that the count below a enters every point): the same as dense's.
TEST_F(JammedVersusDense, CumulativeAlphaFromWindowModesEqualsDense) {
  jamvib::ModesOptions cumulative_window = options_for(jamvib::ModesMethod::Window);
  cumulative_window.alpha_estimator = jamvib::AlphaEstimator::Cumulative;
  cumulative_window.window_lower = 0.01;
  cumulative_window.window_upper = 1.5;
  jamvib::ModesOptions cumulative_dense = options_for(jamvib::ModesMethod::Dense);
  cumulative_dense.alpha_estimator = jamvib::AlphaEstimator::Cumulative;
  const jamvib::ModesResult cw = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, cumulative_window);
  const jamvib::ModesResult cd = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, cumulative_dense);
  ASSERT_TRUE(cw.alpha.valid && cd.alpha.valid);
  EXPECT_EQ(cw.alpha.source, "modes");
  EXPECT_NEAR(cw.alpha.alpha, cd.alpha.alpha, 1e-10);
}

// A window in the bulk of the spectrum: the same eigenvalues as dense.
TEST_F(JammedVersusDense, WindowInTheBulkEqualsDense) {
  jamvib::ModesOptions window_options = options_for(jamvib::ModesMethod::Window);
  const double a = std::sqrt(0.5 * (all[100] + all[101])), b = std::sqrt(0.5 * (all[160] + all[161]));
  window_options.window_lower = a;
  window_options.window_upper = b;
  const jamvib::ModesResult window = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, window_options);
  ASSERT_EQ(window.solution.eigenvalues.size(), 60u);
  for (int i = 0; i < 60; ++i) EXPECT_NEAR(window.solution.eigenvalues[i], all[101 + i], 1e-10 * norm) << i;
}

// The modes nearest ω = 0.5 (inside the spectrum: an indefinite factorisation).
TEST_F(JammedVersusDense, TargetModesEqualDense) {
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
}

// auto on a "large" system: exact counts, and the lowest modes only when asked for.
TEST_F(JammedVersusDense, AutoCountsExactlyAndSolvesLowestModesWhenAsked) {
  jamvib::ModesOptions automatic = options_for(jamvib::ModesMethod::Auto);
  automatic.auto_dense_dofs = 100;
  const jamvib::ModesResult counts_only = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, automatic);
  EXPECT_EQ(counts_only.method, "inertia");
  EXPECT_TRUE(counts_only.solution.eigenvalues.empty());
  automatic.auto_lowest = 30;
  const jamvib::ModesResult chosen = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, automatic);
  EXPECT_EQ(chosen.method, "inertia+lowest");
  EXPECT_EQ(chosen.dos.counts, dense.dos.counts);
  EXPECT_EQ(chosen.solution.eigenvalues.size(), 30u);
  EXPECT_TRUE(chosen.complete);
}

// α is a property of the spectrum, not of the solver: dense (every mode), lowest (60
// modes, the rest of the window counted by inertia), window (the modes of a band inside
// the α window, inertia outside it), inertia (counts only) and auto give the same α —
// the same integers in the same bins, so the same maximum-likelihood fit to rounding —
// for the window and for both shifted windows.
TEST_F(JammedVersusDense, DenseAlphaIsAMeasurement) {
  ASSERT_TRUE(dense.alpha.valid) << dense.alpha.note;
  ASSERT_TRUE(dense.alpha_shifted_down.valid && dense.alpha_shifted_up.valid);
  EXPECT_EQ(dense.alpha.source, "modes");
  EXPECT_GT(dense.alpha.modes, 50);
  EXPECT_GT(dense.alpha.error, 0.0);
  EXPECT_LT(dense.alpha.error, 0.5);
}

class JammedAlpha : public JammedVersusDense, public ::testing::WithParamInterface<jamvib::ModesOptions> {};

TEST_P(JammedAlpha, DoesNotDependOnTheMethod) {
  const jamvib::ModesOptions& options = GetParam();
  const jamvib::ModesResult other = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options);
  const std::string name = jamvib::method_name(options.method);
  ASSERT_TRUE(dense.alpha.valid) << dense.alpha.note;
  ASSERT_TRUE(dense.alpha_shifted_down.valid && dense.alpha_shifted_up.valid);
  ASSERT_TRUE(other.alpha.valid) << name << ": " << other.alpha.note;
  EXPECT_EQ(other.alpha.counts, dense.alpha.counts) << name;
  EXPECT_NEAR(other.alpha.alpha, dense.alpha.alpha, 1e-10) << name;
  EXPECT_NEAR(other.alpha.error, dense.alpha.error, 1e-10) << name;
  EXPECT_NEAR(other.alpha_shifted_down.alpha, dense.alpha_shifted_down.alpha, 1e-10) << name;
  EXPECT_NEAR(other.alpha_shifted_up.alpha, dense.alpha_shifted_up.alpha, 1e-10) << name;
}

jamvib::ModesOptions lowest_60() {
  jamvib::ModesOptions options = options_for(jamvib::ModesMethod::Lowest);
  options.count = 60;
  return options;
}
jamvib::ModesOptions window_inside_alpha() {
  jamvib::ModesOptions options = options_for(jamvib::ModesMethod::Window);
  options.window_lower = 0.1;
  options.window_upper = 0.4;
  return options;
}
jamvib::ModesOptions auto_beyond_dense() {
  jamvib::ModesOptions options = options_for(jamvib::ModesMethod::Auto);
  options.auto_dense_dofs = 100;
  return options;
}
INSTANTIATE_TEST_SUITE_P(Methods, JammedAlpha,
                         ::testing::Values(lowest_60(), window_inside_alpha(), options_for(jamvib::ModesMethod::Inertia),
                                           auto_beyond_dense()),
                         [](const ::testing::TestParamInfo<jamvib::ModesOptions>& info) {
                           return std::string(jamvib::method_name(info.param.method));
                         });

// The same packing at lengths 1e-6 and 1e6 with k_n = 1e-6 and 1e9 (ω scales with
// √(k_n/m_L), lengths drop out): the same α from the same counts.
TEST(JammedPacking, AlphaIsScaleInvariant) {
  const jamvib::Frame frame = read_frame(JAMVIB_JAMMED_DUMP);
  const jamvib::ModesResult reference =
      jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options_for(jamvib::ModesMethod::Inertia));
  ASSERT_TRUE(reference.alpha.valid);
  for (double length : {1e-6, 1e6}) {
    for (double stiffness : {1e-6, 1e9}) {
      jamvib::Frame scaled = frame;
      for (auto& x : scaled.positions)
        for (double& c : x) c *= length;
      for (double& r : scaled.radii) r *= length;
      for (int d = 0; d < 3; ++d) {
        scaled.box.lo[d] *= length;
        scaled.box.length[d] *= length;
      }
      jamvib::ModesOptions options = options_for(jamvib::ModesMethod::Inertia);
      options.matrix.contacts.law = jamvib::core::ContactLaw::hooke(stiffness);
      const jamvib::ModesResult result = jamvib::analyse_modes(PETSC_COMM_WORLD, scaled, options);
      ASSERT_TRUE(result.alpha.valid) << length << " " << stiffness;
      EXPECT_EQ(result.alpha.counts, reference.alpha.counts) << length << " " << stiffness;
      EXPECT_NEAR(result.alpha.alpha, reference.alpha.alpha, 1e-10) << length << " " << stiffness;
      EXPECT_NEAR(result.alpha.error, reference.alpha.error, 1e-10) << length << " " << stiffness;
      EXPECT_NEAR(result.alpha.lower, reference.alpha.lower * std::sqrt(stiffness), 1e-12 * result.alpha.lower);
    }
  }
}

// One isolated soft mode added below the window (ω = 5·10⁻⁴ ω_0, the kind a nearly
// floppy frame has, which once gave α = −0.39 beside neighbours at 0.5-1.6): α and its
// error do not move, because the window starts at a fixed frequency, not at the lowest
// mode, and the amplitude is profiled out; the same spectrum through alpha_of_modes is
// what analyse_modes reported. The per-mode cumulative fit from the lowest mode (the old
// default) is thrown by that one mode by more than α's error.
TEST(JammedPacking, OneSoftModeBelowTheWindowDoesNotMoveAlpha) {
  const jamvib::Frame frame = read_frame(JAMVIB_JAMMED_DUMP);
  const jamvib::ModesOptions options = options_for(jamvib::ModesMethod::Dense);
  const jamvib::ModesResult dense = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options);
  std::vector<double> omega;
  for (double lambda : dense.solution.eigenvalues)
    if (lambda > dense.zero_threshold) omega.push_back(std::sqrt(lambda));
  const jamvib::AlphaFit plain = jamvib::alpha_of_modes(omega, dense.omega_0, options);
  ASSERT_TRUE(plain.valid && dense.alpha.valid);
  EXPECT_EQ(plain.alpha, dense.alpha.alpha);
  EXPECT_EQ(plain.counts, dense.alpha.counts);
  std::vector<double> with_soft = omega;
  with_soft.insert(with_soft.begin(), 5e-4 * dense.omega_0);
  const jamvib::AlphaFit soft = jamvib::alpha_of_modes(with_soft, dense.omega_0, options);
  ASSERT_TRUE(soft.valid);
  EXPECT_LT(std::abs(soft.alpha - plain.alpha), plain.error);
  EXPECT_LT(std::abs(soft.error - plain.error), 0.5 * plain.error);
  // The old estimator: cumulative from the lowest mode to the same upper edge.
  jamvib::ModesOptions old = options;
  old.alpha_estimator = jamvib::AlphaEstimator::Cumulative;
  old.alpha_lower = 1e-6;
  old.bootstrap = 0;
  const double shift = jamvib::alpha_of_modes(with_soft, dense.omega_0, old).alpha -
                       jamvib::alpha_of_modes(omega, dense.omega_0, old).alpha;
  EXPECT_GT(std::abs(shift), plain.error);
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
// lies within 5 of those. (2) With exact moments, the Jackson kernel smears each
// eigenvalue over a width w = 6π/M (in x; it is narrower near the ends): an eigenvalue
// farther than w below λ adds between 1 − t and 1 to the cumulative count at λ, one
// farther above adds between 0 and t, where t is the kernel's largest mass beyond w,
// measured here on single-eigenvalue moments. So the count at λ lies between the exact
// counts at λ ∓ w, widened by N t. (3) End to end, each DOS bin differs from the dense
// one by at most the eigenvalues within w of its edges, N t and 5 sampling errors.
TEST(JammedPacking, KernelPolynomialMethodIsUnbiasedAndResolvesWhatItClaims) {
  const jamvib::Frame frame = read_frame(JAMVIB_JAMMED_DUMP);
  const jamvib::ModesResult dense = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options_for(jamvib::ModesMethod::Dense));
  const std::vector<double>& all = dense.solution.eigenvalues;
  ASSERT_EQ(dense.zero_modes, 2);
  const std::vector<double> nonzero(all.begin() + 2, all.end());
  const double modes = static_cast<double>(nonzero.size());
  const jamvib::DynamicalMatrix dynamical(PETSC_COMM_WORLD, frame, jamvib::DynamicalMatrixOptions{});
  jamvib::KpmRequest request;
  request.moments = 2048;
  request.probes = 32;
  request.deflation = dynamical.translations();
  const jamvib::KpmMoments moments = jamvib::kpm_moments(dynamical.matrix(), request);
  ASSERT_EQ(moments.products, request.probes * request.moments / 2);
  // Gershgorin really bounds the spectrum.
  EXPECT_LT(moments.lower, all.front());
  EXPECT_GT(moments.upper, all.back());
  const double centre = 0.5 * (moments.upper + moments.lower), half = 0.5 * (moments.upper - moments.lower);
  auto chebyshev = [&](const std::vector<double>& lambdas) {
    jamvib::KpmMoments exact = moments;
    exact.per_probe.clear();
    for (int n = 0; n < request.moments; ++n) {
      exact.mu[n] = 0.0;
      for (double lambda : lambdas) exact.mu[n] += std::cos(n * std::acos((lambda - centre) / half));
    }
    return exact;
  };
  const jamvib::KpmMoments exact = chebyshev(nonzero);
  const double bound = 5.0 * std::sqrt(2.0 * modes / request.probes);
  for (int n = 0; n < request.moments; ++n) EXPECT_NEAR(moments.mu[n], exact.mu[n], bound) << "moment " << n;

  const double width = 6.0 * M_PI / request.moments * half;  // w in λ
  // The kernel's mass beyond w, over eigenvalue positions across the spectrum.
  double tail = 0.0;
  for (int k = 1; k < 50; ++k) {
    const double lambda = moments.lower + (moments.upper - moments.lower) * k / 50.0;
    const jamvib::KpmMoments single = chebyshev({lambda});
    tail = std::max({tail, std::abs(jamvib::kpm_count(single, moments.lower, lambda - width)),
                     std::abs(jamvib::kpm_count(single, lambda + width, moments.upper))});
  }
  EXPECT_LT(tail, 1e-3);  // the kernel is concentrated: else w is not its width
  const double slack = modes * tail + 1e-9 * modes;
  auto exact_below = [&](double lambda) {
    return static_cast<double>(std::lower_bound(nonzero.begin(), nonzero.end(), lambda) - nonzero.begin());
  };
  for (int k = 1; k < 40; ++k) {
    const double lambda = moments.lower + (moments.upper - moments.lower) * k / 40.0;
    const double smoothed = jamvib::kpm_count(exact, moments.lower, lambda);
    EXPECT_GE(smoothed, exact_below(lambda - width) - slack) << "lambda " << lambda;
    EXPECT_LE(smoothed, exact_below(lambda + width) + slack) << "lambda " << lambda;
  }

  // End to end on 10 linear bins: every bin within the bound.
  jamvib::ModesOptions options = options_for(jamvib::ModesMethod::Kpm);
  options.kpm_moments = request.moments;
  options.kpm_probes = request.probes;
  options.log_bins = false;
  options.bins = 10;
  jamvib::ModesOptions dense_bins = options;
  dense_bins.method = jamvib::ModesMethod::Dense;
  const jamvib::ModesResult exact_bins = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, dense_bins);
  const jamvib::ModesResult kpm = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options);
  EXPECT_EQ(kpm.method, "kpm");
  EXPECT_EQ(kpm.zero_modes, -1);
  EXPECT_FALSE(kpm.alpha.valid);
  EXPECT_EQ(kpm.dos.nonzero_modes, static_cast<std::int64_t>(nonzero.size()));
  EXPECT_NEAR(kpm.kpm_omega_resolution, std::sqrt(moments.resolution()), 1e-12);
  ASSERT_EQ(kpm.dos.expected.size(), exact_bins.dos.counts.size());
  double total = kpm.dos.below + kpm.dos.above;
  int tight = 0;
  for (std::size_t b = 0; b < kpm.dos.expected.size(); ++b) {
    const double lo = kpm.dos.edges[b] * kpm.dos.edges[b], hi = kpm.dos.edges[b + 1] * kpm.dos.edges[b + 1];
    const double spill = exact_below(lo + width) - exact_below(lo - width) + exact_below(hi + width) - exact_below(hi - width);
    // A bin's count is the trace of f(Ã) with 0 ≤ f ≤ 1 (a positive kernel smoothing an
    // indicator), so its Hutchinson variance is at most 2 Σ_k f(λ_k)² / R ≤ 2 (count + spill) / R.
    const double sampling = 5.0 * std::sqrt(2.0 * (exact_bins.dos.counts[b] + spill + 1.0) / options.kpm_probes);
    const double allowed = spill + 2.0 * slack + sampling;
    EXPECT_NEAR(kpm.dos.expected[b], static_cast<double>(exact_bins.dos.counts[b]), allowed) << "bin " << b;
    EXPECT_GT(kpm.dos.expected_error[b], 0.0) << "bin " << b;
    EXPECT_LT(kpm.dos.expected_error[b], sampling) << "bin " << b;
    if (allowed < exact_bins.dos.counts[b]) ++tight;
    total += kpm.dos.expected[b];
  }
  // The bound lies below the count itself in most occupied bins: a histogram off by its
  // own size (wrong edges, scaling or normalisation) fails.
  EXPECT_GE(tight, 5);
  // Bins and tails add up to every nonzero mode (μ_0 estimates the projector's trace).
  EXPECT_NEAR(total, modes, 2.0 + 5.0 * std::sqrt(2.0 * modes / request.probes));
}
