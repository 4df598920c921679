// Vibrations against closed forms, run on 1 and 2 MPI ranks: the triangular crystal's
// phonon dispersion (every eigenvalue with its multiplicity, by every method, for stiff,
// soft, barely touching and strongly overlapping contacts), a single contact, isolated
// rattlers, masses, no contacts, the α fit on exact power laws, and refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/parallel/petsc_session.hpp"
#include "jamvib/analyzer/vibrations/vibrations.hpp"
#include "petsc_environment.h"
#include "packings.h"

namespace {

// Phonons of the triangular lattice with nearest-neighbour contacts (spacing a, contact
// force f = k (2r − a)): D(q) = Σ_{δ ∈ 3 bonds} 2 (1 − cos q·δ) [k n n − (f/a)(I − n n)],
// the lattice sum of the blocks D_ij = −k n n + (f/a)(I − n n), D_ii = −Σ D_ij. On the
// periodic supercell of `cells` × 2`cells` sites the allowed q have q·a1 = 2π s1, q·a2 = 2π s2
// with s1 = j / cells, s2 = (l + j) / (2 cells).
std::vector<double> crystal_spectrum(int cells, double spacing, double radius, double k, bool stressed) {
  const double f_over_a = stressed ? k * (2.0 * radius - spacing) / spacing : 0.0;
  const double n[3][2] = {{1.0, 0.0}, {0.5, std::sqrt(3.0) / 2.0}, {-0.5, std::sqrt(3.0) / 2.0}};
  std::vector<double> values;
  for (int j = 0; j < cells; ++j)
    for (int l = 0; l < 2 * cells; ++l) {
      const double s1 = static_cast<double>(j) / cells, s2 = static_cast<double>(l + j) / (2.0 * cells);
      const double phase[3] = {2 * M_PI * s1, 2 * M_PI * s2, 2 * M_PI * (s2 - s1)};
      double m[2][2] = {{0, 0}, {0, 0}};
      for (int b = 0; b < 3; ++b) {
        const double w = 2.0 * (1.0 - std::cos(phase[b]));
        for (int x = 0; x < 2; ++x)
          for (int y = 0; y < 2; ++y)
            m[x][y] += w * (k * n[b][x] * n[b][y] - f_over_a * ((x == y ? 1.0 : 0.0) - n[b][x] * n[b][y]));
      }
      const double mean = 0.5 * (m[0][0] + m[1][1]);
      const double split = std::sqrt(0.25 * (m[0][0] - m[1][1]) * (m[0][0] - m[1][1]) + m[0][1] * m[0][1]);
      values.push_back(mean - split);
      values.push_back(mean + split);
    }
  std::sort(values.begin(), values.end());
  return values;
}

jamvib::ModesOptions options_for(jamvib::ModesMethod method, double stiffness) {
  jamvib::ModesOptions options;
  options.method = method;
  options.matrix.contacts.law = jamvib::core::ContactLaw::hooke(stiffness);
  options.settings.tolerance = 1e-12;
  options.bootstrap = 0;
  return options;
}

// Number of exact eigenvalues below x.
std::int64_t exact_below(const std::vector<double>& exact, double x) {
  return std::lower_bound(exact.begin(), exact.end(), x) - exact.begin();
}

}  // namespace

struct CrystalCase {
  double spacing;     // nearest-neighbour distance (radius 1)
  double stiffness;
};

class Crystal : public ::testing::TestWithParam<CrystalCase> {};

// Every eigenvalue with its multiplicity, relative to the largest, to 1e-10 — dense; exact
// counts in every bin — inertia (bin edges between distinct levels); the lowest levels and
// a window around a degenerate level — Krylov–Schur.
TEST_P(Crystal, EveryMethodGivesTheDispersionWithMultiplicities) {
  const CrystalCase c = GetParam();
  const int cells = 6;
  const jamvib::Frame frame = jamvib::testing::triangular_crystal(cells, c.spacing, 1.0);
  const std::vector<double> exact = crystal_spectrum(cells, c.spacing, 1.0, c.stiffness, true);
  const double scale = std::max(exact.back(), -exact.front());
  const double zero = 1e-10 * 12.0 * c.stiffness;  // zero-mode threshold: τ ‖D‖_∞ with ‖D‖_∞ ≤ 12 k here
  const std::int64_t negatives = exact_below(exact, -zero);
  const std::int64_t zeros = exact_below(exact, zero) - negatives;

  const jamvib::ModesResult dense = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options_for(jamvib::ModesMethod::Dense, c.stiffness));
  ASSERT_EQ(dense.solution.eigenvalues.size(), exact.size());
  for (std::size_t i = 0; i < exact.size(); ++i)
    EXPECT_NEAR(dense.solution.eigenvalues[i], exact[i], 1e-10 * scale) << "eigenvalue " << i;
  EXPECT_EQ(dense.zero_modes, zeros);
  EXPECT_EQ(dense.negative_modes, negatives);
  EXPECT_EQ(dense.rattlers, 0u);

  // Distinct positive levels; bin edges halfway between neighbouring levels.
  std::vector<double> levels;
  for (double v : exact)
    if (v > zero && (levels.empty() || v - levels.back() > 1e-8 * scale)) levels.push_back(v);
  ASSERT_GT(levels.size(), 8u);
  auto between = [&](int l) { return 0.5 * (levels[l] + levels[l + 1]); };
  jamvib::ModesOptions counting = options_for(jamvib::ModesMethod::Inertia, c.stiffness);
  counting.log_bins = false;
  counting.omega_min = std::sqrt(between(1));
  counting.omega_max = std::sqrt(between(7));
  counting.bins = 1;
  const jamvib::ModesResult inertia = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, counting);
  EXPECT_EQ(inertia.zero_modes, zeros);
  EXPECT_EQ(inertia.negative_modes, negatives);
  EXPECT_EQ(inertia.dos.below, exact_below(exact, between(1)) - negatives - zeros);
  EXPECT_EQ(inertia.dos.counts[0], exact_below(exact, between(7)) - exact_below(exact, between(1)));
  EXPECT_EQ(inertia.dos.nonzero_modes, static_cast<std::int64_t>(exact.size()) - zeros - negatives);

  // Lowest: the K eigenvalues nearest σ = −1e-3 ‖D‖_∞ once the two translations are
  // deflated — with every member of each degenerate level (K ends inside a level).
  std::vector<double> deflated = exact;
  for (int t = 0; t < 2; ++t)
    deflated.erase(std::min_element(deflated.begin(), deflated.end(),
                                    [](double x, double y) { return std::abs(x) < std::abs(y); }));
  jamvib::ModesOptions lowest_options = options_for(jamvib::ModesMethod::Lowest, c.stiffness);
  lowest_options.count = static_cast<int>(exact_below(deflated, between(3))) + 2;
  const jamvib::ModesResult lowest = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, lowest_options);
  const double sigma = -1e-3 * lowest.matrix_norm;
  std::vector<double> nearest = deflated;
  std::stable_sort(nearest.begin(), nearest.end(),
                   [&](double x, double y) { return std::abs(x - sigma) < std::abs(y - sigma); });
  nearest.resize(static_cast<std::size_t>(lowest_options.count));
  std::sort(nearest.begin(), nearest.end());
  ASSERT_EQ(lowest.solution.eigenvalues.size(), nearest.size());
  EXPECT_TRUE(lowest.complete) << (lowest.warnings.empty() ? "" : lowest.warnings.front());
  for (std::size_t i = 0; i < nearest.size(); ++i)
    EXPECT_NEAR(lowest.solution.eigenvalues[i], nearest[i], 1e-9 * scale) << "lowest " << i;
  EXPECT_LT(lowest.solution.max_relative_residual(), 1e-10);
  EXPECT_LT(lowest.solution.orthogonality_loss, 1e-10);

  // Window around positive levels 3..6: every member of each degenerate level.
  jamvib::ModesOptions window_options = options_for(jamvib::ModesMethod::Window, c.stiffness);
  window_options.window_lower = std::sqrt(between(2));
  window_options.window_upper = std::sqrt(between(6));
  const jamvib::ModesResult window = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, window_options);
  const std::int64_t first = exact_below(exact, between(2));
  ASSERT_EQ(static_cast<std::int64_t>(window.solution.eigenvalues.size()), exact_below(exact, between(6)) - first);
  for (std::size_t i = 0; i < window.solution.eigenvalues.size(); ++i)
    EXPECT_NEAR(window.solution.eigenvalues[i], exact[first + i], 1e-9 * scale) << "window " << i;
  EXPECT_LT(window.solution.max_relative_residual(), 1e-10);
}

// Soft and stiff contacts (eigenvalues scale with k: nothing absolute), barely touching
// (overlap 2e-14 of the radius: the stress term vanishes) and strongly overlapping
// (spacing 1.2, close to the 2/√3 where second neighbours would touch: the contact forces
// f/a = 2/3 k exceed what nearest-neighbour springs resist, and the crystal has negative
// modes — counted exactly, as the closed form has them).
INSTANTIATE_TEST_SUITE_P(Stiffness, Crystal,
                         ::testing::Values(CrystalCase{1.96, 1.0}, CrystalCase{1.96, 1e-6}, CrystalCase{1.96, 1e9},
                                           CrystalCase{2.0 - 2e-14, 1.0}, CrystalCase{1.2, 1.0}));

// The spectrum for k_n = 1e9 and 1e-6 is exactly k_n times the one for k_n = 1, by every
// method, and the counts are identical integers.
class EveryMethod : public ::testing::TestWithParam<jamvib::ModesMethod> {};
std::string method_label(const ::testing::TestParamInfo<jamvib::ModesMethod>& info) {
  return jamvib::method_name(info.param);
}

TEST_P(EveryMethod, SpectrumScalesWithStiffness) {
  const jamvib::ModesMethod method = GetParam();
  const jamvib::Frame frame = jamvib::testing::triangular_crystal(6, 1.96, 1.0, 0.02, 7);
  jamvib::ModesOptions unit = options_for(method, 1.0);
  unit.count = 20;
  unit.omega_min = 0.05;
  unit.omega_max = 3.0;
  const jamvib::ModesResult reference = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, unit);
  for (double k : {1e-6, 1e9}) {
    jamvib::ModesOptions scaled = unit;
    scaled.matrix.contacts.law = jamvib::core::ContactLaw::hooke(k);
    scaled.omega_min = unit.omega_min * std::sqrt(k);
    scaled.omega_max = unit.omega_max * std::sqrt(k);
    const jamvib::ModesResult result = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, scaled);
    EXPECT_EQ(result.zero_modes, reference.zero_modes);
    EXPECT_EQ(result.negative_modes, reference.negative_modes);
    EXPECT_EQ(result.dos.counts, reference.dos.counts) << " k = " << k;
    ASSERT_EQ(result.solution.eigenvalues.size(), reference.solution.eigenvalues.size());
    const double scale = reference.matrix_norm;
    for (std::size_t i = 0; i < result.solution.eigenvalues.size(); ++i)
      EXPECT_NEAR(result.solution.eigenvalues[i] / k, reference.solution.eigenvalues[i], 1e-10 * scale)
          << " k = " << k << " eigenvalue " << i;
  }
}
INSTANTIATE_TEST_SUITE_P(Stiffness, EveryMethod,
                         ::testing::Values(jamvib::ModesMethod::Dense, jamvib::ModesMethod::Lowest,
                                           jamvib::ModesMethod::Inertia),
                         method_label);

// Lengths drop out of D (k n n and k δ/r are scale-free): a packing scaled to box sizes of
// 1e-6 and 1e6 has the same spectrum and the same counts.
TEST(Vibrations, SpectrumDoesNotDependOnTheLengthUnit) {
  jamvib::ModesOptions options = options_for(jamvib::ModesMethod::Dense, 1.0);
  const jamvib::ModesResult reference =
      jamvib::analyse_modes(PETSC_COMM_WORLD, jamvib::testing::triangular_crystal(5, 1.9, 1.0, 0.02, 11), options);
  for (double scale : {1e-6, 1e6}) {
    jamvib::Frame frame = jamvib::testing::triangular_crystal(5, 1.9, 1.0, 0.02, 11);
    for (auto& x : frame.positions)
      for (double& c : x) c *= scale;
    for (double& r : frame.radii) r *= scale;
    for (int d = 0; d < 3; ++d) frame.box.length[d] *= scale;
    for (auto method : {jamvib::ModesMethod::Dense, jamvib::ModesMethod::Inertia}) {
      options.method = method;
      const jamvib::ModesResult result = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options);
      EXPECT_EQ(result.zero_modes, 2);
      EXPECT_EQ(result.negative_modes, 0);
      if (method == jamvib::ModesMethod::Inertia) {
        EXPECT_EQ(result.dos.counts, reference.dos.counts) << "scale " << scale;
        continue;
      }
      ASSERT_EQ(result.solution.eigenvalues.size(), reference.solution.eigenvalues.size());
      for (std::size_t i = 0; i < result.solution.eigenvalues.size(); ++i)
        EXPECT_NEAR(result.solution.eigenvalues[i], reference.solution.eigenvalues[i], 1e-10 * reference.matrix_norm)
            << "scale " << scale << " eigenvalue " << i;
    }
  }
}

// Two discs touching once along x: D = [[K, −K], [−K, K]], K = k n n − (f/r)(I − n n), so
// the eigenvalues are 2k, 0, 0 and −2f/r (a compressed pair buckles sideways); without
// the stress term 2k and three zeros.
TEST(Vibrations, SingleContactHasTheClosedFormSpectrum) {
  jamvib::Frame frame = jamvib::testing::empty_box(50.0);
  const double radius = 1.0, distance = 1.9, k = 3.0;
  jamvib::testing::add_disc(frame, 10.0, 10.0, radius, 1);
  jamvib::testing::add_disc(frame, 10.0 + distance, 10.0, radius, 1);
  jamvib::ModesOptions options = options_for(jamvib::ModesMethod::Dense, k);
  options.matrix.remove_rattlers = false;
  const jamvib::ModesResult stressed = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options);
  const double f_over_r = k * (2.0 * radius - distance) / distance;
  const std::vector<double> expected{-2.0 * f_over_r, 0.0, 0.0, 2.0 * k};
  ASSERT_EQ(stressed.solution.eigenvalues.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(stressed.solution.eigenvalues[i], expected[i], 1e-14 * 2.0 * k);
  EXPECT_EQ(stressed.negative_modes, 1);
  EXPECT_EQ(stressed.zero_modes, 2);
  options.matrix.stressed = false;
  options.method = jamvib::ModesMethod::Inertia;
  const jamvib::ModesResult unstressed = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options);
  EXPECT_EQ(unstressed.zero_modes, 3);
  EXPECT_EQ(unstressed.negative_modes, 0);
  EXPECT_EQ(unstressed.dos.nonzero_modes, 1);
  // Rattler removal (fewer than d + 1 contacts) leaves nothing to vibrate: a clean result.
  options.matrix.remove_rattlers = true;
  const jamvib::ModesResult removed = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options);
  EXPECT_EQ(removed.dofs, 0);
  EXPECT_EQ(removed.method, "none");
  EXPECT_FALSE(removed.message.empty());
}

// Discs that touch nothing: no modes after rattler removal; all zero modes when kept.
TEST(Vibrations, NoContactsIsACleanResult) {
  jamvib::Frame frame = jamvib::testing::empty_box(20.0);
  jamvib::testing::add_disc(frame, 2.0, 2.0, 1.0);
  jamvib::testing::add_disc(frame, 12.0, 12.0, 1.0);
  for (auto method : {jamvib::ModesMethod::Auto, jamvib::ModesMethod::Dense, jamvib::ModesMethod::Lowest,
                      jamvib::ModesMethod::Inertia, jamvib::ModesMethod::Target}) {
    jamvib::ModesOptions options = options_for(method, 1.0);
    const jamvib::ModesResult removed = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options);
    EXPECT_EQ(removed.dofs, 0);
    EXPECT_NE(removed.message.find("no vibrational modes"), std::string::npos);
    options.matrix.remove_rattlers = false;
    const jamvib::ModesResult kept = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options);
    EXPECT_EQ(kept.dofs, 4);
    EXPECT_EQ(kept.zero_modes, 4);
  }
}

// Isolated rattlers (small discs in the crystal's triangular holes, touching nothing) add
// d zero modes each when kept; removed, only the d translations remain.
TEST(Vibrations, IsolatedRattlersAddTheirZeroModes) {
  const double a = 1.96, h = a * std::sqrt(3.0) / 2.0;
  jamvib::Frame frame = jamvib::testing::triangular_crystal(6, a, 1.0);
  const int rattlers = 3;
  for (int r = 0; r < rattlers; ++r) jamvib::testing::add_disc(frame, a * (2 * r + 0.5), h / 3.0, 0.1);
  for (auto method : {jamvib::ModesMethod::Dense, jamvib::ModesMethod::Inertia}) {
    jamvib::ModesOptions options = options_for(method, 1.0);
    const jamvib::ModesResult removed = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options);
    EXPECT_EQ(removed.rattlers, static_cast<std::size_t>(rattlers));
    EXPECT_EQ(removed.zero_modes, 2);
    EXPECT_TRUE(removed.warnings.empty());
    options.matrix.remove_rattlers = false;
    const jamvib::ModesResult kept = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options);
    EXPECT_EQ(kept.zero_modes, 2 + 2 * rattlers) << jamvib::method_name(method);
  }
}

// Equal discs of mass m = ρ π r²: the spectrum of M^{-1/2} H M^{-1/2} is H's divided by m.
TEST(Vibrations, MassesDivideTheSpectrum) {
  const jamvib::Frame frame = jamvib::testing::triangular_crystal(5, 1.9, 1.0, 0.02, 3);
  jamvib::ModesOptions unit = options_for(jamvib::ModesMethod::Dense, 1.0);
  jamvib::ModesOptions heavy = unit;
  heavy.matrix.masses = jamvib::DynamicalMatrixOptions::Masses::Density;
  heavy.matrix.density = 2.5;
  const double mass = 2.5 * M_PI;
  const jamvib::ModesResult a = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, unit);
  const jamvib::ModesResult b = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, heavy);
  ASSERT_EQ(a.solution.eigenvalues.size(), b.solution.eigenvalues.size());
  for (std::size_t i = 0; i < a.solution.eigenvalues.size(); ++i)
    EXPECT_NEAR(b.solution.eigenvalues[i] * mass, a.solution.eigenvalues[i], 1e-12 * a.matrix_norm);
  jamvib::ModesOptions from_dump = unit;
  from_dump.matrix.masses = jamvib::DynamicalMatrixOptions::Masses::Dump;
  EXPECT_THROW(jamvib::analyse_modes(PETSC_COMM_WORLD, frame, from_dump), jamvib::InputError);
}

// Requests that cannot be served are refused with a reason, before any solve.
TEST(Vibrations, RefusesImpossibleRequests) {
  const jamvib::Frame frame = jamvib::testing::triangular_crystal(5, 1.9, 1.0);
  jamvib::ModesOptions dense = options_for(jamvib::ModesMethod::Dense, 1.0);
  dense.memory_limit_bytes = 1e4;
  try {
    jamvib::analyse_modes(PETSC_COMM_WORLD, frame, dense);
    ADD_FAILURE() << "a dense solve above the memory limit ran";
  } catch (const jamvib::UsageError& error) {
    EXPECT_NE(std::string(error.what()).find("GiB"), std::string::npos) << error.what();
  }
  jamvib::ModesOptions target = options_for(jamvib::ModesMethod::Target, 1.0);
  target.target_omega = -0.1;
  EXPECT_THROW(jamvib::analyse_modes(PETSC_COMM_WORLD, frame, target), jamvib::UsageError);
  jamvib::ModesOptions window = options_for(jamvib::ModesMethod::Window, 1.0);
  window.window_lower = 0.5;
  window.window_upper = 0.2;
  EXPECT_THROW(jamvib::analyse_modes(PETSC_COMM_WORLD, frame, window), jamvib::UsageError);
  EXPECT_THROW(jamvib::core::ContactLaw::hooke(-1.0), std::invalid_argument);
}

// On an exact power law N(ω) = C ω^{α+1} the cumulative fit returns α to rounding, from
// single modes (ω_k = (k / C)^{1/(α+1)}) and from bin counts; points outside the window
// are ignored.
TEST(Vibrations, CumulativeAlphaFitRecoversExactPowerLaws) {
  for (double alpha : {0.0, 0.8, 1.0, 2.5}) {
    const double c = 1e4;
    std::vector<double> omega;
    for (int k = 1; k <= 400; ++k) omega.push_back(std::pow(k / c, 1.0 / (alpha + 1.0)));
    const jamvib::AlphaFit modes = jamvib::fit_alpha_cumulative(omega, std::vector<std::int64_t>(omega.size(), 1), 0,
                                                                0.0, omega[299], 50);
    ASSERT_TRUE(modes.valid);
    EXPECT_NEAR(modes.alpha, alpha, 1e-10);
    EXPECT_EQ(modes.bins, 300);
    EXPECT_GT(modes.error, 0.0);
    // Bin counts of N(ω) = C ω^{α+1} at edges where it is an integer, 7 modes below.
    std::vector<double> edges;
    std::vector<std::int64_t> counts;
    std::int64_t previous = 7;
    for (std::int64_t n = 14; n <= 7 * 1024; n *= 2) {
      edges.push_back(std::pow(n / c, 1.0 / (alpha + 1.0)));
      counts.push_back(n - previous);
      previous = n;
    }
    const jamvib::AlphaFit bins = jamvib::fit_alpha_cumulative(edges, counts, 7, 0.0, 1e300, 50);
    ASSERT_TRUE(bins.valid);
    EXPECT_NEAR(bins.alpha, alpha, 1e-10);
  }
  const jamvib::AlphaFit none = jamvib::fit_alpha_cumulative({0.1, 0.2}, {1, 1}, 0, 0.0, 1.0, 10);
  EXPECT_FALSE(none.valid);
  EXPECT_FALSE(none.note.empty());
}

// The bins estimator. (1) Counts equal to the integrals of A ω^a over the bins (real
// valued) are the likelihood's fixed point: a comes back to rounding, the deviance is 0,
// on the grid's log bins and on uneven bins, for a from −0.5 to 3. (2) Spectra drawn
// from g ∝ ω^a on [10⁻³, 3] (20 000 modes at the quantiles (k + ½)/n of the law, so the
// only error is the rounding of counts to integers): a = 0, 0.5, 1 within 5e-3, with
// Fisher errors (what a random draw would scatter by) below 0.05. (3) Empty bins are data, not
// failures; fewer than three occupied bins is no fit.
TEST(Vibrations, BinsAlphaRecoversPowerLaws) {
  const jamvib::AlphaGrid grid{1.0, 10};
  for (double a : {-0.5, 0.0, 0.5, 1.0, 3.0}) {
    auto integral = [a](double lo, double hi) { return (std::pow(hi, a + 1.0) - std::pow(lo, a + 1.0)) / (a + 1.0); };
    for (bool uneven : {false, true}) {
      std::vector<double> edges, counts;
      for (int k = -17; k <= 0; ++k) edges.push_back(uneven ? grid.edge(k) * (1.0 + 0.1 * (k % 3 == 0)) : grid.edge(k));
      for (std::size_t b = 0; b + 1 < edges.size(); ++b) counts.push_back(1e4 * integral(edges[b], edges[b + 1]));
      const jamvib::AlphaFit fit = jamvib::fit_alpha_bins(edges, counts);
      ASSERT_TRUE(fit.valid) << fit.note;
      EXPECT_NEAR(fit.alpha, a, 1e-10) << a << (uneven ? " uneven" : "");
      EXPECT_NEAR(fit.deviance, 0.0, 1e-9 * fit.modes);
      EXPECT_GT(fit.poisson_error, 0.0);
    }
  }
  for (double a : {0.0, 0.5, 1.0}) {
    const int n = 20000;
    const double lo = 1e-3, hi = 3.0;
    std::vector<double> omega;
    for (int k = 0; k < n; ++k) {
      const double u = (k + 0.5) / n;  // inverse of the cumulative law on [lo, hi]
      omega.push_back(std::pow(std::pow(lo, a + 1.0) + u * (std::pow(hi, a + 1.0) - std::pow(lo, a + 1.0)), 1.0 / (a + 1.0)));
    }
    std::vector<double> edges, counts;
    for (int k = -17; k <= 0; ++k) edges.push_back(grid.edge(k));
    for (std::size_t b = 0; b + 1 < edges.size(); ++b)
      counts.push_back(static_cast<double>(std::lower_bound(omega.begin(), omega.end(), edges[b + 1]) -
                                           std::lower_bound(omega.begin(), omega.end(), edges[b])));
    const jamvib::AlphaFit fit = jamvib::fit_alpha_bins(edges, counts);
    ASSERT_TRUE(fit.valid) << fit.note;
    EXPECT_LT(fit.error, 0.05) << a;
    // Quantile placement leaves only the rounding of counts to integers (< 1 per bin of
    // hundreds): a bias far below the Poisson error of a random draw.
    EXPECT_NEAR(fit.alpha, a, 5e-3) << a;
  }
  const jamvib::AlphaFit sparse = jamvib::fit_alpha_bins({1, 2, 3, 4, 5, 6}, {0, 3, 0, 1, 4});
  EXPECT_TRUE(sparse.valid) << sparse.note;
  const jamvib::AlphaFit two = jamvib::fit_alpha_bins({1, 2, 3, 4}, {5, 0, 4});
  EXPECT_FALSE(two.valid);
  EXPECT_FALSE(two.note.empty());
}

// A perfect crystal, whose degenerate shells a per-mode fit reads as steps: every method
// puts the same counts in the same bins, so α agrees to rounding.
class CrystalAlpha : public ::testing::TestWithParam<jamvib::ModesMethod> {};

TEST_P(CrystalAlpha, DoesNotDependOnTheMethod) {
  const jamvib::Frame frame = jamvib::testing::triangular_crystal(16, 1.96, 1.0);
  jamvib::ModesOptions options;
  options.method = jamvib::ModesMethod::Dense;
  options.settings.tolerance = 1e-12;
  const jamvib::ModesResult dense = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, options);
  ASSERT_TRUE(dense.alpha.valid) << dense.alpha.note;
  jamvib::ModesOptions other = options;
  other.method = GetParam();
  other.count = 40;
  other.auto_dense_dofs = 10;
  const jamvib::ModesResult result = jamvib::analyse_modes(PETSC_COMM_WORLD, frame, other);
  ASSERT_TRUE(result.alpha.valid) << result.alpha.note;
  EXPECT_EQ(result.alpha.counts, dense.alpha.counts);
  EXPECT_NEAR(result.alpha.alpha, dense.alpha.alpha, 1e-10);
}
INSTANTIATE_TEST_SUITE_P(Methods, CrystalAlpha,
                         ::testing::Values(jamvib::ModesMethod::Inertia, jamvib::ModesMethod::Lowest,
                                           jamvib::ModesMethod::Auto),
                         method_label);

// Participation ratio: 1 for a mode spread evenly over all particles, 1/N on one particle.
TEST(Vibrations, ParticipationRatioLimits) {
  std::vector<double> even(20, std::sqrt(1.0 / 20.0)), single(20, 0.0);
  single[6] = 1.0;
  EXPECT_NEAR(jamvib::participation_ratio(even, 2), 1.0, 1e-14);
  EXPECT_NEAR(jamvib::participation_ratio(single, 2), 0.1, 1e-14);
}
