#pragma once
// The low-frequency exponent α of g(ω) ~ ω^α ([PGS] Sec. IV, Figs. 3-4) of one spectrum.
//
// α is a property of the spectrum, so it is defined on what every method can give exactly:
// the number of nonzero modes below a frequency, N(ω). The default estimator ("bins") reads
// N at the edges of logarithmic bins fixed in units of ω_0 = √(k̄/m_L) (k̄ = k_n for the
// linear law: the same edges for every frame, every method and every scale; for the
// Hertzian law the frame's mean contact stiffness) — and fits g ∝ ω^α to the bin counts
// inside a fixed window [ω_lo, ω_hi] by Poisson maximum likelihood:
//
//   n_b ~ Poisson(μ_b),  μ_b = A ∫_{e_b}^{e_{b+1}} ω^α dω,
//
// with A profiled out (so only the shape inside the window matters: modes below or above
// it, a soft mode at 10⁻³ ω_0 included, cannot move α). This is the weighted least-squares
// slope of log g against log ω with each bin weighted by its expected count (the inverse
// variance of a Poisson log-count), exact also for bins with few or no modes, which a
// plain log-log fit must drop. Its error is the Fisher error, scaled by √(deviance/dof)
// when the counts scatter more than Poisson's (the DOS is not an exact power law over the
// window). Defaults, in units of ω_0: window [0.02, 1] (the lowest plane wave of a
// 3000-disc box sits near 0.07, the DOS peak of a jammed disc packing near 1.5-2; below
// 0.02 only a handful of quasi-localised modes remain at N ≲ 10⁴), 10 bins per decade.
//
// The per-mode cumulative fit ("cumulative": least squares of log N(ω) against log ω at
// every mode in the window, g ~ ω^α from N ~ ω^{α+1}) is kept under its own name. It needs
// the modes themselves, weights every mode equally and reads the degenerate shells of a
// finite crystal as steps, so it is not the default.

#include <cstdint>
#include <string>
#include <vector>

namespace jamvib {

// The defaults above, the one place they are set: the grid's bins per decade B and the
// window in units of ω_0 (each end snapped to the nearest grid edge).
inline constexpr int kAlphaBinsPerDecade = 10;
inline constexpr double kAlphaWindowLower = 0.02;
inline constexpr double kAlphaWindowUpper = 1.0;

// None: no α (and no counts for it) — a scene that needs only the DOS.
enum class AlphaEstimator { Bins, Cumulative, None };
AlphaEstimator parse_alpha_estimator(const std::string& name);
const char* alpha_estimator_name(AlphaEstimator estimator);

// The bin grid ω_0 10^{(k+½)/B}: one function, so that every edge a caller asks for is
// the same double wherever it is computed.
struct AlphaGrid {
  double omega_0 = 1.0;       // √(k̄/m_L)
  int per_decade = kAlphaBinsPerDecade;  // B
  double edge(int k) const;   // ω_0 10^{(k+½)/B}
  int index_below(double omega) const;  // largest k with edge(k) <= omega (to rounding)
  int index_above(double omega) const;  // smallest k with edge(k) >= omega (to rounding)
  // The k whose edge is nearest ω = omega_in_units ω_0 in log (edges sit half a bin off it).
  int nearest(double omega_in_units) const;
};

// A window of the grid: bins k_lower .. k_upper − 1.
struct AlphaWindow {
  int k_lower = 0, k_upper = 0;
};

struct AlphaFit {
  bool valid = false;
  std::string estimator;      // "bins" or "cumulative"
  double alpha = 0.0;
  double error = 0.0;         // bins: Fisher error × max(1, √(deviance/dof)); cumulative: bootstrap
  double poisson_error = 0.0; // bins: the Fisher error alone
  double deviance = 0.0;      // bins: Poisson deviance of the fit, with `dof` degrees of freedom
  int dof = 0;
  double omega_0 = 0.0;
  double lower = 0.0, upper = 0.0;  // the window, in ω
  int bins = 0;               // bins: bins in the window; cumulative: points
  std::int64_t modes = 0;     // nonzero modes inside the window
  std::vector<double> edges;  // bins: the window's edges and counts (for the JSON)
  std::vector<double> counts;
  std::string source;         // where the counts came from: "modes", "inertia", "modes+inertia"
  std::string note;           // why it is invalid, or what it rests on
};

// The bins estimator on counts of nonzero modes per bin (edges ascending, counts.size() =
// edges.size() − 1; counts may be real-valued expectations). Needs modes in at least 3 bins.
AlphaFit fit_alpha_bins(const std::vector<double>& edges, const std::vector<double>& counts);

// The cumulative estimator on points (ω_k ascending, increment_k) with `base` modes below
// the first point: N_k = base + Σ_{j ≤ k} increment_j, least squares of log N against log ω
// over [lower, upper]; the error is the standard deviation over Poisson-bootstrap replicates.
AlphaFit fit_alpha_cumulative(const std::vector<double>& omega, const std::vector<std::int64_t>& increments,
                              std::int64_t base, double lower, double upper, int bootstrap,
                              unsigned seed = 20250204u);

}  // namespace jamvib
