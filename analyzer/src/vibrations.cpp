#include "jamvib/analyzer/vibrations.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <map>
#include <stdexcept>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/kpm.hpp"
#include "jamvib/analyzer/petsc_session.hpp"

namespace jamvib {

namespace {

using clock_type = std::chrono::steady_clock;

double since(clock_type::time_point start) { return std::chrono::duration<double>(clock_type::now() - start).count(); }

// Nonzero frequencies (ascending) of a list of eigenvalues, with the zero and negative counts.
struct Classified {
  std::vector<double> omega;
  std::int64_t zero = 0, negative = 0;
};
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

// N(ω), the number of nonzero modes below ω, from whichever source a method has: the
// computed modes where they are complete (all of them below ω_K for `lowest`, every mode
// in [a, b] for `window`, the whole spectrum for `dense`), an inertia count elsewhere.
// Counts are remembered, so an α edge that is also a DOS edge costs nothing twice.
class ModeCounts {
 public:
  explicit ModeCounts(double threshold) : threshold_(threshold) {}
  // Nonzero frequencies (ascending) complete over [lower, upper], with `base` below lower.
  void set_modes(const std::vector<double>* omega, double lower, double upper, std::int64_t base) {
    modes_ = omega;
    lower_ = lower;
    upper_ = upper;
    base_ = base;
  }
  // The caller's factorisation, with the eigenvalue count at or below the zero threshold.
  void set_counter(InertiaCounter* counter, std::int64_t nonpositive) {
    counter_ = counter;
    nonpositive_ = nonpositive;
  }

  std::int64_t below(double omega) {
    if (omega * omega <= threshold_) return 0;
    if (modes_ && omega >= lower_ && omega <= upper_) {
      from_modes_ = true;
      return base_ + (std::lower_bound(modes_->begin(), modes_->end(), omega) - modes_->begin());
    }
    const auto found = known_.find(omega);
    if (found != known_.end()) return found->second;
    // Every method that leaves ω uncovered by its modes has a factorisation to count with.
    if (!counter_) throw std::logic_error("ModeCounts: no modes cover omega and no factorisation counts it");
    from_inertia_ = true;
    return known_[omega] = counter_->below(omega * omega) - nonpositive_;
  }
  // Whether every point in [lower, upper] is covered by the modes.
  bool modes_cover(double lower, double upper) const { return modes_ && lower >= lower_ && upper <= upper_; }
  const std::vector<double>* modes() const { return modes_; }
  std::int64_t base() const { return base_; }
  std::string source() const {
    return from_modes_ && from_inertia_ ? "modes+inertia" : from_inertia_ ? "inertia" : "modes";
  }
  void reset_sources() { from_modes_ = from_inertia_ = false; }

 private:
  double threshold_;
  const std::vector<double>* modes_ = nullptr;
  double lower_ = 0.0, upper_ = -1.0;
  std::int64_t base_ = 0;
  InertiaCounter* counter_ = nullptr;
  std::int64_t nonpositive_ = 0;
  std::map<double, std::int64_t> known_;
  bool from_modes_ = false, from_inertia_ = false;
};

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

// The K eigenpairs nearest σ, checked by inertia: every eigenvalue between the smallest
// and the largest returned must be among them. Krylov–Schur can return only part of a
// degenerate level (a perfect crystal's 6- and 12-fold shells); then the interval is
// solved again by spectrum slicing, which counts by inertia and so returns every member.
struct CheckedNear {
  EigenSolution solution;
  std::int64_t counted = -1;  // eigenvalues in the returned range, by inertia
  bool complete = true;
  std::string note;
  double seconds_counts = 0.0;
};
// `counter` holds the factorisation the caller counted `negative` and `zero` with; the
// range check reuses it.
CheckedNear solve_near_checked(Mat matrix, NearRequest request, double threshold, double norm, InertiaCounter& counter,
                               std::int64_t negative, std::int64_t zero) {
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
  const double lower = out.solution.eigenvalues.front() - margin, upper = out.solution.eigenvalues.back() + margin;
  const double before = counter.seconds_numeric();
  out.counted = counter.below(upper) - counter.below(lower);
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

}  // namespace

ModesMethod parse_modes_method(const std::string& name) {
  if (name == "auto") return ModesMethod::Auto;
  if (name == "dense") return ModesMethod::Dense;
  if (name == "lowest") return ModesMethod::Lowest;
  if (name == "window") return ModesMethod::Window;
  if (name == "inertia") return ModesMethod::Inertia;
  if (name == "kpm") return ModesMethod::Kpm;
  if (name == "target") return ModesMethod::Target;
  throw UsageError("unknown method '" + name + "' (expected auto, dense, lowest, window, inertia, target or kpm)");
}

const char* method_name(ModesMethod method) {
  switch (method) {
    case ModesMethod::Auto: return "auto";
    case ModesMethod::Dense: return "dense";
    case ModesMethod::Lowest: return "lowest";
    case ModesMethod::Window: return "window";
    case ModesMethod::Inertia: return "inertia";
    case ModesMethod::Kpm: return "kpm";
    case ModesMethod::Target: return "target";
  }
  return "?";
}

double DosHistogram::density(std::size_t bin) const {
  const double width = edges[bin + 1] - edges[bin];
  const double count = expected.empty() ? static_cast<double>(counts[bin]) : expected[bin];
  return nonzero_modes > 0 && width > 0.0 ? count / (static_cast<double>(nonzero_modes) * width) : 0.0;
}

double participation_ratio(const std::vector<double>& vector, int dimension) {
  const std::size_t n = vector.size() / static_cast<std::size_t>(dimension);
  double second = 0.0, fourth = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double e2 = 0.0;
    for (int a = 0; a < dimension; ++a) e2 += vector[i * dimension + a] * vector[i * dimension + a];
    second += e2;
    fourth += e2 * e2;
  }
  return fourth > 0.0 ? second * second / (static_cast<double>(n) * fourth) : 0.0;
}

void check_modes_options(const ModesOptions& options) {
  // Bounds from what an answer needs: a DOS of a million bins resolves any spectrum this
  // tool can solve (at most a few million modes); counting by inertia costs one sparse
  // LDLᵀ factorisation per bin edge; the bootstrap's error settles long before 10⁵ refits.
  constexpr int kMostBins = 1000000, kMostInertiaBins = 10000, kMostBootstrap = 100000;
  if (options.bins < 0) throw UsageError("--bins must be at least 1");
  if (options.bins > kMostBins)
    throw UsageError("--bins " + std::to_string(options.bins) + " exceeds " + std::to_string(kMostBins) +
                     " (the histogram alone would take " + std::to_string(options.bins / 1000 * 24) + " kB per frame)");
  if (options.bins > kMostInertiaBins &&
      (options.method == ModesMethod::Inertia || options.method == ModesMethod::Auto))
    throw UsageError("--bins " + std::to_string(options.bins) + " by inertia needs one sparse LDL^T factorisation per "
                     "bin edge; at most " + std::to_string(kMostInertiaBins) + " (use --method dense for finer bins)");
  if (options.bootstrap > kMostBootstrap)
    throw UsageError("--bootstrap " + std::to_string(options.bootstrap) + " exceeds " + std::to_string(kMostBootstrap) +
                     " replicates (each refits alpha; the error settles within a few hundred)");
  if (options.bins_per_decade < 1 || options.bins_per_decade > 1000)
    throw UsageError("--bins-per-decade must lie in [1, 1000]");
  if (!(options.alpha_lower > 0.0 && options.alpha_upper > options.alpha_lower && std::isfinite(options.alpha_upper)))
    throw UsageError("--alpha-window needs 0 < omega_a < omega_b (in units of omega_0 = sqrt(k_n/m_L))");
  if (options.bootstrap < 0)
    throw UsageError("--bootstrap must be >= 0");
  const AlphaGrid unit_grid{1.0, options.bins_per_decade};
  if (unit_grid.nearest(options.alpha_upper) <= unit_grid.nearest(options.alpha_lower))
    throw UsageError("the alpha window [" + std::to_string(options.alpha_lower) + ", " +
                     std::to_string(options.alpha_upper) + "] omega_0 holds no bin of the grid (" +
                     std::to_string(options.bins_per_decade) + " per decade): widen it");
  if (!(options.zero_tolerance > 0.0 && options.zero_tolerance < 1e-2))
    throw UsageError("--zero-tol must lie in (0, 1e-2) (a fraction of ||D||)");
  if (options.method == ModesMethod::Target && !(options.target_omega >= 0.0 && std::isfinite(options.target_omega)))
    throw UsageError("--target-omega must be a finite frequency >= 0 (omega = sqrt(lambda) cannot be negative)");
  if (options.method == ModesMethod::Window &&
      !(options.window_lower >= 0.0 && options.window_upper > options.window_lower && std::isfinite(options.window_upper)))
    throw UsageError("--window needs 0 <= omega_a < omega_b");
  if (!(options.omega_min >= 0.0) || !(options.omega_max >= 0.0) ||
      (options.omega_max > 0.0 && !(options.omega_max > options.omega_min)))
    throw UsageError("the DOS range needs 0 <= --omega-min < --omega-max");
  if (options.method == ModesMethod::Kpm) {
    check_kpm_request(options.kpm_moments, options.kpm_probes);
    if (!options.matrix.remove_rattlers)
      throw UsageError("--method kpm cannot count the rattlers' zero modes (a smoothed density does not separate "
                       "them from the lowest bins): drop --keep-rattlers, or use inertia or dense");
  }
}

AlphaFit alpha_of_modes(std::vector<double> omega, double omega_0, const ModesOptions& options) {
  std::sort(omega.begin(), omega.end());
  ModeCounts counts(0.0);
  counts.set_modes(&omega, 0.0, HUGE_VAL, 0);
  const AlphaGrid grid{omega_0, options.bins_per_decade};
  const AlphaWindow window{grid.nearest(options.alpha_lower), grid.nearest(options.alpha_upper)};
  return estimate_alpha(counts, grid, window, options.alpha_estimator, options.bootstrap);
}

ModesResult analyse_modes(MPI_Comm comm, const Frame& frame, const ModesOptions& options) {
  check_modes_options(options);

  ModesResult result;
  result.timestep = frame.timestep;
  result.phi = frame.packing_fraction();
  result.dimension = frame.dimension;
  result.particles = frame.size();
  const int d = frame.dimension;

  auto started = clock_type::now();
  const DynamicalMatrix dynamical(comm, frame, options.matrix);
  result.seconds_assembly = since(started);
  result.rows_particle = dynamical.particles();
  result.rattlers = options.matrix.remove_rattlers ? frame.size() - dynamical.particles().size() : 0;
  result.contacts = dynamical.contacts();
  result.dofs = static_cast<std::int64_t>(dynamical.particles().size()) * d;
  Mat matrix = dynamical.matrix();
  if (!options.matrix_market.empty()) write_matrix_market(matrix, options.matrix_market);
  if (result.dofs == 0) {
    result.method = "none";
    result.message = "no vibrational modes: every particle is a rattler (no rigid contact network)";
    return result;
  }
  PetscReal norm = 0.0;
  JAMVIB_PETSC_CALL(MatNorm(matrix, NORM_INFINITY, &norm));
  result.matrix_norm = norm;
  if (norm == 0.0) {
    result.method = "none";
    result.zero_modes = result.dofs;
    result.message = "no contact carries stiffness: all " + std::to_string(result.dofs) + " modes are zero modes";
    return result;
  }
  const double threshold = options.zero_tolerance * norm;
  result.zero_threshold = threshold;

  ModesMethod method = options.method;
  const bool add_lowest = options.method == ModesMethod::Auto && options.auto_lowest > 0;
  if (method == ModesMethod::Auto) {
    const bool fits = options.memory_limit_bytes <= 0.0 ||
                      dense_memory_bytes(result.dofs, options.settings.vectors) <= options.memory_limit_bytes;
    if (result.dofs <= options.auto_dense_dofs && fits) {
      method = ModesMethod::Dense;
      result.method_reason = std::to_string(result.dofs) + " degrees of freedom <= " +
                             std::to_string(options.auto_dense_dofs) + ": the whole spectrum by LAPACK";
    } else {
      method = ModesMethod::Inertia;
      result.method_reason = std::to_string(result.dofs) + " degrees of freedom > " +
                             std::to_string(options.auto_dense_dofs) + ": exact DOS counts by inertia" +
                             (add_lowest ? ", and the lowest " + std::to_string(options.auto_lowest) +
                                               " modes by shift-and-invert"
                                         : std::string());
    }
  }
  result.method = method_name(method);
  if (add_lowest && method == ModesMethod::Inertia) result.method += "+lowest";

  // The α grid, in units of ω_0 = √(k_n/m_L): the same bins for every frame and method.
  // m_L is the median mass of the largest particles in the matrix (1 for unit masses), so
  // that one odd mass cannot move the grid.
  double largest_radius = 0.0;
  for (int p : dynamical.particles()) largest_radius = std::max(largest_radius, frame.radii[p]);
  std::vector<double> large_masses;
  for (std::size_t row = 0; row < dynamical.particles().size(); ++row)
    if (frame.radii[dynamical.particles()[row]] >= largest_radius * (1.0 - 1e-9))
      large_masses.push_back(dynamical.masses()[row]);
  std::nth_element(large_masses.begin(), large_masses.begin() + large_masses.size() / 2, large_masses.end());
  const double mass_large = large_masses[large_masses.size() / 2];
  const AlphaGrid grid{std::sqrt(options.matrix.stiffness / mass_large), options.bins_per_decade};
  result.omega_0 = grid.omega_0;
  const int octave = std::max(1, static_cast<int>(std::lround(options.bins_per_decade * std::log10(2.0))));
  const AlphaWindow window{grid.nearest(options.alpha_lower), grid.nearest(options.alpha_upper)};

  DosHistogram& dos = result.dos;
  const double omega_max = options.omega_max > 0.0 ? options.omega_max : std::sqrt(norm);
  const double omega_min = options.omega_min > 0.0 ? options.omega_min : (options.log_bins ? 1e-3 * omega_max : 0.0);
  if (options.log_bins && !(omega_min > 0.0)) throw UsageError("logarithmic DOS bins need --omega-min > 0");
  if (!(omega_max > omega_min))
    throw UsageError("--omega-min " + std::to_string(omega_min) + " is above the DOS's upper edge " +
                     std::to_string(omega_max) + " (sqrt(||D||_inf) unless --omega-max is given)");
  if (method != ModesMethod::Target) {
    if (options.log_bins && options.bins == 0) {
      for (int k = grid.index_below(omega_min); k <= grid.index_above(omega_max); ++k) dos.edges.push_back(grid.edge(k));
    } else {
      dos.edges = bin_edges(options.bins > 0 ? options.bins : 40, options.log_bins, omega_min, omega_max);
    }
  }
  const std::int64_t deflatable = std::max<std::int64_t>(0, result.dofs - d);
  ModeCounts mode_counts(threshold);
  Classified modes;  // the computed nonzero frequencies, for the counts

  // The checked near solve's pairs and verdict into the result.
  auto take_near = [&result](CheckedNear near) {
    result.solution = std::move(near.solution);
    result.counted_in_range = near.counted;
    result.complete = near.complete;
    if (near.complete && !near.note.empty())
      result.method_reason += (result.method_reason.empty() ? "" : "; ") + near.note;
    if (!near.complete) result.warnings.push_back("eigenpairs incomplete: " + near.note);
  };
  // The K modes nearest σ, translations deflated (never the modes asked for), checked.
  auto near_modes = [&](InertiaCounter& counter, int count, double target, const char* name) {
    NearRequest request;
    request.settings = options.settings;
    request.count = static_cast<int>(std::min<std::int64_t>(count, deflatable));
    request.target = target;
    request.deflation = dynamical.translations();
    if (request.count < 1) throw UsageError(std::string(name) + ": the matrix has only the d translation modes");
    take_near(solve_near_checked(matrix, request, threshold, norm, counter, result.negative_modes, result.zero_modes));
  };
  // The K lowest modes, and their counts.
  auto lowest_modes = [&](InertiaCounter& counter, int count) {
    near_modes(counter, count, -kLowestShiftFraction * norm, "lowest");
    modes = classify(result.solution.eigenvalues, threshold);
    // Every nonzero mode below the largest returned is known, if the solve was complete.
    if (result.complete && !modes.omega.empty()) mode_counts.set_modes(&modes.omega, 0.0, modes.omega.back(), 0);
  };

  // α over the window and the two shifted windows, from the counts the method has.
  auto fit_alphas = [&]() {
    if (options.alpha_estimator == AlphaEstimator::None) {
      result.alpha.note = "not asked for (--alpha-estimator none)";
      return;
    }
    result.alpha = estimate_alpha(mode_counts, grid, window, options.alpha_estimator, options.bootstrap);
    result.alpha_shifted_down = estimate_alpha(mode_counts, grid, {window.k_lower - octave, window.k_upper - octave},
                                               options.alpha_estimator, options.bootstrap);
    result.alpha_shifted_up = estimate_alpha(mode_counts, grid, {window.k_lower + octave, window.k_upper + octave},
                                             options.alpha_estimator, options.bootstrap);
  };

  started = clock_type::now();
  switch (method) {
    case ModesMethod::Dense: {
      DenseRequest request;
      request.vectors = options.settings.vectors;
      request.memory_limit_bytes = options.memory_limit_bytes;
      result.solution = solve_dense(matrix, request);
      result.seconds_solve = since(started);
      modes = classify(result.solution.eigenvalues, threshold);
      result.zero_modes = modes.zero;
      result.negative_modes = modes.negative;
      dos.nonzero_modes = static_cast<std::int64_t>(modes.omega.size());
      histogram_of_modes(modes.omega, 0.0, HUGE_VAL, dos);
      mode_counts.set_modes(&modes.omega, 0.0, HUGE_VAL, 0);
      fit_alphas();
      break;
    }
    case ModesMethod::Lowest:
    case ModesMethod::Target: {
      InertiaCounter counter(matrix);
      result.negative_modes = counter.below(-threshold);
      result.zero_modes = counter.below(threshold) - result.negative_modes;
      dos.nonzero_modes = result.dofs - result.negative_modes - result.zero_modes;
      if (method == ModesMethod::Lowest) {
        lowest_modes(counter, options.count);
        const double covered = modes.omega.empty() ? 0.0 : modes.omega.back();
        histogram_of_modes(modes.omega, 0.0, covered, dos);
        dos.above = -1;
        // α's edges beyond the modes are counted with the same factorisation.
        mode_counts.set_counter(&counter, result.negative_modes + result.zero_modes);
        fit_alphas();
        mode_counts.set_counter(nullptr, 0);  // the counter ends with this case
      } else {
        near_modes(counter, options.count, options.target_omega * options.target_omega, "target");
        result.alpha.note = "not fitted: --method target computes modes near a frequency, not the counts alpha needs";
      }
      result.seconds_counts = counter.seconds_symbolic() + counter.seconds_numeric();
      result.seconds_solve = since(started) - result.seconds_counts;
      break;
    }
    case ModesMethod::Window: {
      const double lower = options.window_lower > 0.0 ? options.window_lower * options.window_lower : -threshold;
      result.solution = solve_window(matrix, lower, options.window_upper * options.window_upper, options.settings);
      result.seconds_solve = since(started);
      InertiaCounter counter(matrix);
      result.negative_modes = counter.below(-threshold);
      const std::int64_t nonpositive = counter.below(threshold);
      result.zero_modes = nonpositive - result.negative_modes;
      dos.nonzero_modes = result.dofs - nonpositive;
      modes = classify(result.solution.eigenvalues, threshold);
      const std::int64_t base = options.window_lower > 0.0 ? counter.below(lower) - nonpositive : 0;
      histogram_of_modes(modes.omega, options.window_lower, options.window_upper, dos);
      dos.below = -1;
      dos.above = -1;
      mode_counts.set_modes(&modes.omega, options.window_lower, options.window_upper, base);
      mode_counts.set_counter(&counter, nonpositive);
      fit_alphas();
      mode_counts.set_counter(nullptr, 0);  // the counter ends with this case
      result.seconds_counts = counter.seconds_symbolic() + counter.seconds_numeric();
      break;
    }
    case ModesMethod::Inertia: {
      InertiaCounter counter(matrix);
      result.negative_modes = counter.below(-threshold);
      const std::int64_t nonpositive = counter.below(threshold);
      result.zero_modes = nonpositive - result.negative_modes;
      dos.nonzero_modes = result.dofs - nonpositive;
      mode_counts.set_counter(&counter, nonpositive);
      const std::size_t bins = dos.edges.size() - 1;
      std::vector<std::int64_t> below_edge(bins + 1);
      for (std::size_t b = 0; b <= bins; ++b) below_edge[b] = mode_counts.below(dos.edges[b]);
      dos.counts.resize(bins);
      dos.complete.assign(bins, 1);
      for (std::size_t b = 0; b < bins; ++b) dos.counts[b] = below_edge[b + 1] - below_edge[b];
      dos.below = below_edge[0];
      dos.above = dos.nonzero_modes - below_edge[bins];
      fit_alphas();
      mode_counts.set_counter(nullptr, 0);  // the counter ends with this case
      if (add_lowest) lowest_modes(counter, options.auto_lowest);
      result.seconds_counts = counter.seconds_symbolic() + counter.seconds_numeric();
      result.seconds_solve = since(started) - result.seconds_counts;
      break;
    }
    case ModesMethod::Kpm: {
      KpmRequest request;
      request.moments = options.kpm_moments;
      request.probes = options.kpm_probes;
      request.deflation = dynamical.translations();
      const KpmMoments moments = kpm_moments(matrix, request);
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
      result.seconds_solve = since(started);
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
      break;
    }
    case ModesMethod::Auto: break;  // resolved above
  }

  if (options.matrix.remove_rattlers && result.zero_modes >= 0 && result.zero_modes != d)
    result.warnings.push_back(std::to_string(result.zero_modes) + " zero modes after rattler removal, expected " +
                              std::to_string(d) + " (the rigid translations): the contact network is floppy");
  if (result.negative_modes > 0)
    result.warnings.push_back(std::to_string(result.negative_modes) +
                              " negative eigenvalues: the packing is not at force balance (or not at an energy minimum)");
  const double tolerance = method == ModesMethod::Dense ? 1e3 * result.solution.error_bound : 100.0 * options.settings.tolerance;
  if (result.solution.max_relative_residual() > tolerance)
    result.warnings.push_back("largest relative residual " + std::to_string(result.solution.max_relative_residual()) +
                              " exceeds " + std::to_string(tolerance));
  return result;
}

}  // namespace jamvib
