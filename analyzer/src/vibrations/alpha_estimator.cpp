#include "jamvib/analyzer/vibrations/alpha_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "jamvib/analyzer/errors.hpp"

namespace jamvib {

AlphaEstimator parse_alpha_estimator(const std::string& name) {
  if (name == "bins") return AlphaEstimator::Bins;
  if (name == "cumulative") return AlphaEstimator::Cumulative;
  if (name == "none") return AlphaEstimator::None;
  throw UsageError("unknown alpha estimator '" + name + "' (expected bins, cumulative or none)");
}

const char* alpha_estimator_name(AlphaEstimator estimator) {
  switch (estimator) {
    case AlphaEstimator::Bins: return "bins";
    case AlphaEstimator::Cumulative: return "cumulative";
    case AlphaEstimator::None: return "none";
  }
  return "?";
}

// Half a bin off the decades: ω² = ω_0² 10^{(2k+1)/B} is irrational for B = 10, so no
// eigenvalue with a rational ratio to k_n/m (λ = k_n/m, 2 k_n/m, ... which small clusters
// and crystals have exactly) can sit on an edge, where counts would hang on rounding.
double AlphaGrid::edge(int k) const { return omega_0 * std::pow(10.0, (k + 0.5) / per_decade); }

int AlphaGrid::index_below(double omega) const {
  int k = static_cast<int>(std::floor(per_decade * std::log10(omega / omega_0) - 0.5 + 1e-9));
  while (edge(k) > omega) --k;
  while (edge(k + 1) <= omega) ++k;
  return k;
}

int AlphaGrid::index_above(double omega) const {
  int k = static_cast<int>(std::ceil(per_decade * std::log10(omega / omega_0) - 0.5 - 1e-9));
  while (edge(k) < omega) ++k;
  while (edge(k - 1) >= omega) --k;
  return k;
}

int AlphaGrid::nearest(double omega_in_units) const {
  return static_cast<int>(std::floor(per_decade * std::log10(omega_in_units)));
}

namespace {

// For a bin [e, e r] with L = log r and t = (α + 1) L:
//   log ∫ ω^α dω = (α + 1) log e + log L + log(expm1(t)/t),
//   d/dα of it    = log e + L ψ(t),  ψ(t) = d/dt log(expm1(t)/t) = 1/(1 − e^{−t}) − 1/t.
double log_expm1_over(double t) {
  if (std::abs(t) < 1e-8) return 0.5 * t;
  if (t > 30.0) return t + std::log1p(-std::exp(-t)) - std::log(t);
  return std::log(std::expm1(t) / t);
}
double psi(double t) {
  if (std::abs(t) < 1e-3) return 0.5 + t / 12.0 - t * t * t / 720.0;
  return -1.0 / std::expm1(-t) - 1.0 / t;
}

struct Binned {
  std::vector<double> log_lower, width;  // log e_b, L_b
  std::vector<double> n;
  double total = 0.0;

  // log I_b(α) for every bin.
  std::vector<double> log_integrals(double alpha) const {
    std::vector<double> out(n.size());
    for (std::size_t b = 0; b < n.size(); ++b) {
      const double t = (alpha + 1.0) * width[b];
      out[b] = (alpha + 1.0) * log_lower[b] + std::log(width[b]) + log_expm1_over(t);
    }
    return out;
  }
  // Weights w_b = I_b / Σ I (the multinomial probabilities of the profiled likelihood).
  std::vector<double> weights(double alpha) const {
    std::vector<double> w = log_integrals(alpha);
    const double top = *std::max_element(w.begin(), w.end());
    double sum = 0.0;
    for (double& x : w) sum += (x = std::exp(x - top));
    for (double& x : w) x /= sum;
    return w;
  }
  // The score dℓ/dα of ℓ(α) = Σ n_b log w_b(α): Σ n_b s_b − n Σ w_b s_b.
  double score(double alpha) const {
    const std::vector<double> w = weights(alpha);
    double observed = 0.0, expected = 0.0;
    for (std::size_t b = 0; b < n.size(); ++b) {
      const double s = log_lower[b] + width[b] * psi((alpha + 1.0) * width[b]);
      observed += n[b] * s;
      expected += w[b] * s;
    }
    return observed - total * expected;
  }
};

}  // namespace

AlphaFit fit_alpha_bins(const std::vector<double>& edges, const std::vector<double>& counts) {
  AlphaFit fit;
  fit.estimator = "bins";
  if (edges.size() != counts.size() + 1 || edges.size() < 2)
    throw std::invalid_argument("fit_alpha_bins: needs one more edge than counts");
  fit.lower = edges.front();
  fit.upper = edges.back();
  fit.bins = static_cast<int>(counts.size());
  fit.edges = edges;
  fit.counts = counts;
  Binned data;
  int occupied = 0;
  for (std::size_t b = 0; b < counts.size(); ++b) {
    if (!(edges[b] > 0.0 && edges[b + 1] > edges[b]) || !(counts[b] >= 0.0) || !std::isfinite(counts[b]))
      throw std::invalid_argument("fit_alpha_bins: edges must be positive and ascending, counts finite and >= 0");
    data.log_lower.push_back(std::log(edges[b]));
    data.width.push_back(std::log(edges[b + 1] / edges[b]));
    data.n.push_back(counts[b]);
    data.total += counts[b];
    occupied += counts[b] > 0.0;
  }
  fit.modes = std::llround(data.total);
  if (occupied < 3) {
    fit.note = "modes in " + std::to_string(occupied) + " of the " + std::to_string(counts.size()) +
               " bins of the window; the fit needs at least 3";
    return fit;
  }
  // ℓ is concave in α (an exponential family in the log-uniform case): the score falls
  // monotonically, and bisection finds its root to rounding.
  double low = -10.0, high = 10.0;
  if (data.score(low) <= 0.0 || data.score(high) >= 0.0) {
    fit.note = "the maximum-likelihood alpha lies outside [-10, 10]";
    return fit;
  }
  for (int it = 0; it < 200 && high - low > 1e-14; ++it) {
    const double mid = 0.5 * (low + high);
    (data.score(mid) > 0.0 ? low : high) = mid;
  }
  fit.alpha = 0.5 * (low + high);
  // Observed information −ℓ'' by a central difference of the analytic score.
  const double h = 1e-5;
  const double information = -(data.score(fit.alpha + h) - data.score(fit.alpha - h)) / (2.0 * h);
  if (!(information > 0.0)) {
    fit.note = "the likelihood is flat in alpha (no information in the window)";
    return fit;
  }
  fit.poisson_error = 1.0 / std::sqrt(information);
  const std::vector<double> w = data.weights(fit.alpha);
  for (std::size_t b = 0; b < data.n.size(); ++b)
    if (data.n[b] > 0.0) fit.deviance += 2.0 * data.n[b] * std::log(data.n[b] / (data.total * w[b]));
  fit.dof = fit.bins - 2;
  const double dispersion = fit.dof > 0 ? fit.deviance / fit.dof : 1.0;
  fit.error = fit.poisson_error * std::sqrt(std::max(1.0, dispersion));
  fit.valid = true;
  return fit;
}

namespace {

// Slope of least squares y = a + s x; NaN with fewer than 2 distinct x.
double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 2) return std::nan("");
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    mx += x[k];
    my += y[k];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  return sxx > 0.0 ? sxy / sxx : std::nan("");
}

// α = slope − 1 of log N against log ω over the window; NaN when under 3 usable points.
double cumulative_alpha(const std::vector<double>& omega, const std::vector<std::int64_t>& increments,
                        std::int64_t base, double lower, double upper, int* points) {
  std::vector<double> x, y;
  std::int64_t cumulative = base;
  for (std::size_t k = 0; k < omega.size(); ++k) {
    cumulative += increments[k];
    if (omega[k] < lower || omega[k] > upper || cumulative <= 0 || !(omega[k] > 0.0)) continue;
    if (!x.empty() && std::log(omega[k]) == x.back()) {  // equal frequencies: keep the upper corner
      y.back() = std::log(static_cast<double>(cumulative));
      continue;
    }
    x.push_back(std::log(omega[k]));
    y.push_back(std::log(static_cast<double>(cumulative)));
  }
  if (points) *points = static_cast<int>(x.size());
  if (x.size() < 3) return std::nan("");
  return least_squares_slope(x, y) - 1.0;
}

}  // namespace

AlphaFit fit_alpha_cumulative(const std::vector<double>& omega, const std::vector<std::int64_t>& increments,
                              std::int64_t base, double lower, double upper, int bootstrap, unsigned seed) {
  AlphaFit fit;
  fit.estimator = "cumulative";
  fit.lower = lower;
  fit.upper = upper;
  for (std::size_t k = 0; k < omega.size(); ++k)
    if (omega[k] >= lower && omega[k] <= upper) fit.modes += increments[k];
  fit.alpha = cumulative_alpha(omega, increments, base, lower, upper, &fit.bins);
  if (!std::isfinite(fit.alpha)) {
    fit.note = "fewer than 3 frequencies with modes below them in [" + std::to_string(lower) + ", " +
               std::to_string(upper) + "]";
    fit.alpha = 0.0;
    return fit;
  }
  fit.valid = true;
  // Poisson bootstrap: every count (a mode, a bin, the modes below the window) redrawn as
  // Poisson of itself, which for single modes is the usual resampling with replacement.
  std::mt19937_64 rng(seed);
  std::vector<double> replicas;
  std::vector<std::int64_t> drawn(increments.size());
  for (int r = 0; r < bootstrap; ++r) {
    for (std::size_t k = 0; k < increments.size(); ++k)
      drawn[k] = increments[k] > 0 ? std::poisson_distribution<std::int64_t>(static_cast<double>(increments[k]))(rng) : 0;
    const std::int64_t drawn_base = base > 0 ? std::poisson_distribution<std::int64_t>(static_cast<double>(base))(rng) : 0;
    const double a = cumulative_alpha(omega, drawn, drawn_base, lower, upper, nullptr);
    if (std::isfinite(a)) replicas.push_back(a);
  }
  if (replicas.size() >= 2) {
    double mean = 0.0, square = 0.0;
    for (double a : replicas) mean += a;
    mean /= static_cast<double>(replicas.size());
    for (double a : replicas) square += (a - mean) * (a - mean);
    fit.error = std::sqrt(square / static_cast<double>(replicas.size() - 1));
  }
  return fit;
}

}  // namespace jamvib
