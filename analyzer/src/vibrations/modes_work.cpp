#include "modes_work.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "jamvib/analyzer/errors.hpp"

namespace jamvib::modes {

Classified classify(const std::vector<double>& eigenvalues, double threshold) {
  Classified c;
  for (double lambda : eigenvalues) {
    if (lambda < -threshold)
      ++c.negative;
    else if (lambda <= threshold)
      ++c.zero;
    else
      c.omega.push_back(std::sqrt(lambda));
  }
  std::sort(c.omega.begin(), c.omega.end());
  return c;
}

std::vector<double> bin_edges(int bins, bool logarithmic, double lower, double upper) {
  std::vector<double> edges(static_cast<std::size_t>(bins) + 1);
  for (int b = 0; b <= bins; ++b) {
    const double t = static_cast<double>(b) / bins;
    edges[b] = logarithmic ? lower * std::pow(upper / lower, t) : lower + (upper - lower) * t;
  }
  edges.back() = upper;
  return edges;
}

// Histogram of a sorted frequency list; bins above `covered` are incomplete.
void histogram_of_modes(const std::vector<double>& omega, double covered_lower, double covered_upper, DosHistogram& dos) {
  if (dos.edges.empty()) return;  // no DOS asked for
  const std::size_t bins = dos.edges.size() - 1;
  dos.counts.assign(bins, 0);
  dos.complete.assign(bins, 0);
  for (std::size_t b = 0; b < bins; ++b) {
    dos.complete[b] = dos.edges[b] >= covered_lower && dos.edges[b + 1] <= covered_upper;
    const auto first = std::lower_bound(omega.begin(), omega.end(), dos.edges[b]);
    const auto last = b + 1 == bins ? std::upper_bound(omega.begin(), omega.end(), dos.edges[b + 1])
                                    : std::lower_bound(omega.begin(), omega.end(), dos.edges[b + 1]);
    dos.counts[b] = last - first;
  }
  dos.below = std::lower_bound(omega.begin(), omega.end(), dos.edges.front()) - omega.begin();
  dos.above = omega.end() - std::upper_bound(omega.begin(), omega.end(), dos.edges.back());
}

// α over the grid window [k_lower, k_upper] by the chosen estimator.
AlphaFit estimate_alpha(ModeCounts& counts, const AlphaGrid& grid, AlphaWindow window, AlphaEstimator estimator,
                        int bootstrap) {
  counts.reset_sources();
  const double lower = grid.edge(window.k_lower), upper = grid.edge(window.k_upper);
  AlphaFit fit;
  if (estimator == AlphaEstimator::Cumulative && counts.modes_cover(lower, upper)) {
    const std::vector<double>& omega = *counts.modes();
    fit = fit_alpha_cumulative(omega, std::vector<std::int64_t>(omega.size(), 1), counts.base(), lower, upper, bootstrap);
    fit.source = "modes";
  } else {
    std::vector<double> edges;
    std::vector<std::int64_t> below;
    for (int k = window.k_lower; k <= window.k_upper; ++k) {
      edges.push_back(grid.edge(k));
      below.push_back(counts.below(edges.back()));
      // Counts mixed from a solver's modes and from inertia must not fall: if they do, a
      // mode at the edge of a slice was counted twice.
      if (below.size() > 1 && below.back() < below[below.size() - 2]) {
        fit.estimator = alpha_estimator_name(estimator);
        fit.omega_0 = grid.omega_0;
        fit.note = "not fitted: the mode counts fall between " + std::to_string(edges[edges.size() - 2]) + " and " +
                   std::to_string(edges.back()) + " (modes and inertia disagree)";
        return fit;
      }
    }
    if (estimator == AlphaEstimator::Bins) {
      std::vector<double> in_bin;
      for (std::size_t b = 0; b + 1 < below.size(); ++b) in_bin.push_back(static_cast<double>(below[b + 1] - below[b]));
      fit = fit_alpha_bins(edges, in_bin);
    } else {
      // The cumulative fit on the grid's edges when the modes do not cover the window.
      std::vector<std::int64_t> increments;
      for (std::size_t b = 0; b + 1 < below.size(); ++b) increments.push_back(below[b + 1] - below[b]);
      fit = fit_alpha_cumulative(std::vector<double>(edges.begin() + 1, edges.end()), increments, below.front(), lower,
                                 upper, bootstrap);
    }
    fit.source = counts.source();
  }
  fit.omega_0 = grid.omega_0;
  return fit;
}

namespace {

// Keeps the pairs at `indices` (ascending eigenvalue order preserved by the caller).
void keep_pairs(EigenSolution& solution, const std::vector<std::size_t>& indices) {
  std::vector<double> values, residuals;
  std::vector<std::vector<double>> vectors;
  for (std::size_t i : indices) {
    values.push_back(solution.eigenvalues[i]);
    if (i < solution.relative_residuals.size()) residuals.push_back(solution.relative_residuals[i]);
    if (i < solution.vectors.size()) vectors.push_back(std::move(solution.vectors[i]));
  }
  solution.eigenvalues = std::move(values);
  solution.relative_residuals = std::move(residuals);
  solution.vectors = std::move(vectors);
}

}  // namespace

// `counter` holds the factorisation the caller counted `negative` and `zero` with; the
// range check reuses it.
CheckedNear solve_near_checked(Mat matrix, NearRequest request, double threshold, double norm, InertiaCounter& counter,
                               std::int64_t negative, std::int64_t zero, bool from_bottom) {
  CheckedNear out;
  // With no eigenvalue below −τ‖D‖ and σ below that, A − σI is positive definite and the
  // faster LLᵀ factorisation serves the solve.
  request.positive_definite = request.target < -threshold && negative == 0;
  out.solution = solve_near(matrix, request);
  // Fewer pairs than asked (and than the spectrum holds) means the solver stopped early
  // (--max-it, a hard spectrum): never "complete".
  PetscInt size = 0;
  MatGetSize(matrix, &size, nullptr);
  const std::int64_t available = static_cast<std::int64_t>(size) - out.solution.deflated;
  const std::int64_t wanted = std::min<std::int64_t>(request.count, available);
  const std::int64_t converged = static_cast<std::int64_t>(out.solution.eigenvalues.size());
  if (converged < wanted) {
    out.complete = false;
    out.note = "the eigensolver converged " + std::to_string(converged) + " of the " + std::to_string(wanted) +
               " pairs asked for (raise --max-it or loosen --tol)";
  }
  if (out.solution.eigenvalues.empty()) return out;
  const double margin = std::max(threshold, 10.0 * request.settings.tolerance * norm);
  const bool known_lower = from_bottom && zero == out.solution.deflated && out.solution.eigenvalues.front() >= -threshold;
  const double lower = known_lower ? -threshold : out.solution.eigenvalues.front() - margin;
  const double upper = out.solution.eigenvalues.back() + margin;
  const double before = counter.seconds_numeric();
  out.counted = counter.below(upper) - (known_lower ? negative : counter.below(lower));
  out.seconds_counts = counter.seconds_numeric() - before;
  const bool holds_zero = lower < 0.0 && upper > 0.0;
  const std::int64_t deflated = holds_zero ? out.solution.deflated : 0;
  const std::int64_t returned = static_cast<std::int64_t>(out.solution.eigenvalues.size());
  if (out.counted == returned + deflated) return out;
  if (holds_zero && zero > out.solution.deflated) {
    // A floppy network: zero modes beyond the translations fill the range. Slicing
    // through a null space of that size would factorise on an eigenvalue; report instead.
    out.complete = false;
    out.note = std::to_string(zero) + " zero modes (a floppy network) crowd the " + std::to_string(returned) +
               " modes nearest the target; inertia counts " + std::to_string(out.counted) +
               " eigenvalues in their range. Use --method inertia or dense";
    return out;
  }
  out.note = "Krylov-Schur returned " + std::to_string(returned + deflated) + " of the " + std::to_string(out.counted) +
             " eigenvalues in [" + std::to_string(lower) + ", " + std::to_string(upper) +
             "] (part of a degenerate level); recomputed by spectrum slicing";
  // Slicing factorises at its endpoints: keep them off the returned eigenvalues (a shift
  // within rounding of an eigenvalue costs the solves their accuracy). The selection
  // below keeps the K nearest σ whatever else the wider interval holds.
  const double widen = 0.01 * (upper - lower) + 1e-6 * norm;
  EigenSolution sliced = solve_window(matrix, lower - widen, upper + widen, request.settings);
  std::vector<std::size_t> order(sliced.eigenvalues.size());
  std::iota(order.begin(), order.end(), 0);
  // The deflated translations are exact zeros: drop as many of the eigenvalues nearest 0.
  const std::size_t translations =
      lower - widen < 0.0 && upper + widen > 0.0 ? static_cast<std::size_t>(out.solution.deflated) : 0;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return std::abs(sliced.eigenvalues[a]) < std::abs(sliced.eigenvalues[b]); });
  order.erase(order.begin(), order.begin() + std::min(order.size(), translations));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::abs(sliced.eigenvalues[a] - request.target) < std::abs(sliced.eigenvalues[b] - request.target);
  });
  out.complete = static_cast<std::int64_t>(sliced.eigenvalues.size() - translations) >= out.counted - deflated;
  if (!out.complete) out.note += ", which still fell short";
  if (order.size() > static_cast<std::size_t>(request.count)) order.resize(static_cast<std::size_t>(request.count));
  std::sort(order.begin(), order.end());
  sliced.deflated = out.solution.deflated;
  sliced.target = request.target;
  sliced.seconds += out.solution.seconds;
  sliced.method = "near+slicing";
  keep_pairs(sliced, order);
  out.solution = std::move(sliced);
  return out;
}

std::int64_t ModesWork::deflatable() const {
  return std::max<std::int64_t>(0, result.dofs - static_cast<std::int64_t>(dynamical.translations().size()));
}

void ModesWork::near_modes(InertiaCounter& counter, int count, double target, const char* name, bool from_bottom) {
  NearRequest request;
  request.settings = options.settings;
  request.count = static_cast<int>(std::min<std::int64_t>(count, deflatable()));
  request.target = target;
  request.deflation = dynamical.translations();
  if (request.count < 1) throw UsageError(std::string(name) + ": the matrix has only its rigid translation modes");
  CheckedNear near =
      solve_near_checked(matrix, request, threshold, norm, counter, result.negative_modes, result.zero_modes, from_bottom);
  result.solution = std::move(near.solution);
  result.counted_in_range = near.counted;
  result.complete = near.complete;
  if (near.complete && !near.note.empty()) result.method_reason += (result.method_reason.empty() ? "" : "; ") + near.note;
  if (!near.complete) result.warnings.push_back("eigenpairs incomplete: " + near.note);
}

void ModesWork::lowest_modes(InertiaCounter& counter, int count) {
  near_modes(counter, count, lowest_shift(norm), "lowest", true);
  modes = classify(result.solution.eigenvalues, threshold);
  // Every nonzero mode below the largest returned is known, if the solve was complete.
  if (result.complete && !modes.omega.empty()) mode_counts.set_modes(&modes.omega, 0.0, modes.omega.back(), 0);
}

void ModesWork::fit_alphas() {
  if (options.alpha_estimator == AlphaEstimator::None) {
    result.alpha.note = "not asked for (--alpha-estimator none)";
    return;
  }
  result.alpha = estimate_alpha(mode_counts, grid, window, options.alpha_estimator, options.bootstrap);
  result.alpha_shifted_down = estimate_alpha(mode_counts, grid, {window.k_lower - octave, window.k_upper - octave},
                                             options.alpha_estimator, options.bootstrap);
  result.alpha_shifted_up = estimate_alpha(mode_counts, grid, {window.k_lower + octave, window.k_upper + octave},
                                           options.alpha_estimator, options.bootstrap);
}

}  // namespace jamvib::modes
