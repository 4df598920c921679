// One function per spectral method behind analyse_modes. Each fills the counts (zero,
// negative, nonzero modes), the DOS histogram and α from what its solve gives, and its
// own timings; analyse_modes has built the matrix, the α grid and the DOS edges before.

#include <algorithm>
#include <cmath>

#include "jamvib/analyzer/vibrations/kpm.hpp"
#include "modes_work.hpp"

namespace jamvib::modes {

namespace {

// Zero and negative counts from a factorisation; the nonzero modes are the rest.
std::int64_t count_nonpositive(ModesWork& work, InertiaCounter& counter) {
  ModesResult& result = work.result;
  result.negative_modes = counter.below(-work.threshold);
  const std::int64_t nonpositive = counter.below(work.threshold);
  result.zero_modes = nonpositive - result.negative_modes;
  result.dos.nonzero_modes = result.dofs - nonpositive;
  return nonpositive;
}

// The timings of a method that counted with `counter`: its factorisations apart.
void record_counting_time(ModesWork& work, const InertiaCounter& counter, bool solve_includes_counts) {
  work.result.seconds_counts = counter.seconds_symbolic() + counter.seconds_numeric();
  work.result.factorisations = counter.factorisations();
  if (counter.reanalyses() > 0)
    work.result.warnings.push_back("MUMPS ran out of its estimated working space (delayed pivots of an indefinite "
                                   "matrix): analysed again " + std::to_string(counter.reanalyses()) +
                                   " time(s) with a larger margin (ICNTL(14) = " + std::to_string(counter.workspace_percent()) +
                                   " %); the counts are those of complete factorisations");
  if (solve_includes_counts) work.result.seconds_solve = work.solve_clock.seconds() - work.result.seconds_counts;
}

}  // namespace

void by_dense(ModesWork& work) {
  ModesResult& result = work.result;
  DenseRequest request;
  request.vectors = work.options.settings.vectors;
  request.memory_limit_bytes = work.options.memory_limit_bytes;
  result.solution = solve_dense(work.matrix, request);
  result.seconds_solve = work.solve_clock.seconds();
  work.modes = classify(result.solution.eigenvalues, work.threshold);
  result.zero_modes = work.modes.zero;
  result.negative_modes = work.modes.negative;
  result.dos.nonzero_modes = static_cast<std::int64_t>(work.modes.omega.size());
  histogram_of_modes(work.modes.omega, 0.0, HUGE_VAL, result.dos);
  work.mode_counts.set_modes(&work.modes.omega, 0.0, HUGE_VAL, 0);
  work.fit_alphas();
}

void by_lowest(ModesWork& work) {
  ModesResult& result = work.result;
  InertiaCounter counter(work.matrix);
  const std::int64_t nonpositive = count_nonpositive(work, counter);
  work.lowest_modes(counter, work.options.count);
  const double covered = work.modes.omega.empty() ? 0.0 : work.modes.omega.back();
  histogram_of_modes(work.modes.omega, 0.0, covered, result.dos);
  result.dos.above = -1;
  // α's edges beyond the modes are counted with the same factorisation.
  work.mode_counts.set_counter(&counter, nonpositive);
  work.fit_alphas();
  work.mode_counts.set_counter(nullptr, 0);  // the counter ends here
  record_counting_time(work, counter, true);
}

void by_target(ModesWork& work) {
  InertiaCounter counter(work.matrix);
  count_nonpositive(work, counter);
  work.near_modes(counter, work.options.count, work.options.target_omega * work.options.target_omega, "target");
  work.result.alpha.note = "not fitted: --method target computes modes near a frequency, not the counts alpha needs";
  record_counting_time(work, counter, true);
}

void by_window(ModesWork& work) {
  ModesResult& result = work.result;
  const ModesOptions& options = work.options;
  const double lower = options.window_lower > 0.0 ? options.window_lower * options.window_lower : -work.threshold;
  result.solution = solve_window(work.matrix, lower, options.window_upper * options.window_upper, options.settings);
  result.seconds_solve = work.solve_clock.seconds();
  InertiaCounter counter(work.matrix);
  const std::int64_t nonpositive = count_nonpositive(work, counter);
  work.modes = classify(result.solution.eigenvalues, work.threshold);
  const std::int64_t base = options.window_lower > 0.0 ? counter.below(lower) - nonpositive : 0;
  histogram_of_modes(work.modes.omega, options.window_lower, options.window_upper, result.dos);
  result.dos.below = -1;
  result.dos.above = -1;
  work.mode_counts.set_modes(&work.modes.omega, options.window_lower, options.window_upper, base);
  work.mode_counts.set_counter(&counter, nonpositive);
  work.fit_alphas();
  work.mode_counts.set_counter(nullptr, 0);  // the counter ends here
  record_counting_time(work, counter, false);
}

void by_inertia(ModesWork& work) {
  ModesResult& result = work.result;
  DosHistogram& dos = result.dos;
  InertiaCounter counter(work.matrix);
  const std::int64_t nonpositive = count_nonpositive(work, counter);
  work.mode_counts.set_counter(&counter, nonpositive);
  const std::size_t bins = dos.edges.empty() ? 0 : dos.edges.size() - 1;  // no DOS: α's counts only
  if (bins > 0) {
    std::vector<std::int64_t> below_edge(bins + 1);
    for (std::size_t b = 0; b <= bins; ++b) below_edge[b] = work.mode_counts.below(dos.edges[b]);
    dos.counts.resize(bins);
    dos.complete.assign(bins, 1);
    for (std::size_t b = 0; b < bins; ++b) dos.counts[b] = below_edge[b + 1] - below_edge[b];
    dos.below = below_edge[0];
    dos.above = dos.nonzero_modes - below_edge[bins];
  }
  work.fit_alphas();
  work.mode_counts.set_counter(nullptr, 0);  // the counter ends here
  if (work.add_lowest) work.lowest_modes(counter, work.options.auto_lowest);
  record_counting_time(work, counter, true);
}

void by_kpm(ModesWork& work) {
  ModesResult& result = work.result;
  DosHistogram& dos = result.dos;
  KpmRequest request;
  request.moments = work.options.kpm_moments;
  request.probes = work.options.kpm_probes;
  request.deflation = work.dynamical.translations();
  const KpmMoments moments = kpm_moments(work.matrix, request);
  result.kpm_moments = request.moments;
  result.kpm_probes = request.probes;
  result.kpm_products = moments.products;
  result.kpm_lower = moments.lower;
  result.kpm_upper = moments.upper;
  result.kpm_omega_resolution = std::sqrt(moments.resolution());
  result.zero_modes = -1;
  result.negative_modes = -1;
  // The translations are projected out; every other mode counts as nonzero.
  dos.nonzero_modes = result.dofs - static_cast<std::int64_t>(request.deflation.size());
  std::vector<double> lambda_edges;
  for (double omega : dos.edges) lambda_edges.push_back(omega * omega);
  KpmHistogram histogram = kpm_histogram(moments, lambda_edges);
  result.seconds_solve = work.solve_clock.seconds();
  dos.expected = std::move(histogram.counts);
  dos.expected_error = std::move(histogram.errors);
  dos.counts.clear();
  for (double count : dos.expected) dos.counts.push_back(std::llround(count));
  dos.complete.assign(dos.counts.size(), 1);
  dos.below = std::llround(histogram.below);
  dos.above = std::llround(histogram.above);
  result.method_reason = "kernel polynomial method, " + std::to_string(request.moments) + " moments, " +
                         std::to_string(request.probes) + " probes: an estimate, resolving omega above " +
                         std::to_string(result.kpm_omega_resolution);
  result.alpha.note = "not fitted: the KPM density is smoothed below omega " +
                      std::to_string(result.kpm_omega_resolution) + ", where alpha lives";
}

}  // namespace jamvib::modes
