#pragma once
// The kernel polynomial method (KPM; [WWAF]):
// the eigenvalue density of a symmetric matrix from Chebyshev moments
// μ_n = Tr T_n(Ã), estimated with random ±1 probe vectors, damped by the Jackson kernel.
// Only products A·v are needed, so its cost is (moments × probes) sparse products and
// its memory three vectors: the one DOS estimate that scales to any size.
//
// It is approximate in two known ways, both reported:
//   - resolution: the Jackson kernel smears λ by about π (b − a) / (2M) (M moments, [a, b]
//     the spectral bounds), so in ω = √λ nothing below ω ≈ √(π (b − a) / (2M)) is
//     resolved and the low-ω DOS (where α lives) is biased;
//   - sampling: the trace estimate has a relative error ~ 1 / √(probes · dofs).
// Known null vectors (the rigid translations) are projected out of every probe, so their
// d exact zero modes do not smear into the lowest bins.

#include <petscmat.h>

#include <cstdint>
#include <vector>

namespace jamvib {

struct KpmRequest {
  int moments = 512;           // M, Chebyshev moments (even; computed from M/2 products)
  int probes = 8;              // random ±1 vectors
  unsigned seed = 20250204u;
  std::vector<Vec> deflation;  // orthonormal null vectors to project out (optional)
};

// Throws UsageError unless 2 ≤ moments ≤ 2^20 is even and 1 ≤ probes ≤ 2^16 (beyond
// those the stored per-probe moments, not the physics, would decide the outcome).
void check_kpm_request(int moments, int probes);

struct KpmMoments {
  std::vector<double> mu;      // μ_n, n = 0 … M−1 (μ_0 = trace of the projector)
  std::vector<std::vector<double>> per_probe;  // each probe's own estimate of μ
  double lower = 0.0, upper = 0.0;  // spectral bounds [a, b] (Gershgorin), λ = c + h x
  std::int64_t products = 0;   // sparse matrix–vector products done
  // Smallest λ-width the Jackson kernel resolves, π (b − a) / (2M).
  double resolution() const;
};

// Moments of `matrix` (every rank takes part).
KpmMoments kpm_moments(Mat matrix, const KpmRequest& request);

// Expected number of eigenvalues in [lambda_lo, lambda_hi] from the Jackson-damped
// expansion, integrated exactly (x = cos θ: ∫ T_n / (π√(1 − x²)) dx = sin nθ / (nπ)).
double kpm_count(const KpmMoments& moments, double lambda_lo, double lambda_hi);

// A histogram over ascending λ edges from the cumulative counts at the edges: bin counts,
// their sampling errors (standard error over the probes; NaN for a single probe, which
// gives no estimate of its own spread) and the counts below the first and above the last
// edge. Bins and tails add up to μ_0.
struct KpmHistogram {
  std::vector<double> counts, errors;
  double below = 0.0, above = 0.0;
};
KpmHistogram kpm_histogram(const KpmMoments& moments, const std::vector<double>& lambda_edges);

}  // namespace jamvib
