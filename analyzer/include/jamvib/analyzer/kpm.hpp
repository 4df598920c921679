#pragma once
// The kernel polynomial method (KPM; Weiße, Wellein, Alvermann & Fehske, Rev. Mod. Phys.
// 78, 275 (2006)): the eigenvalue density of a symmetric matrix from Chebyshev moments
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

struct KpmMoments {
  std::vector<double> mu;      // μ_n, n = 0 … M−1 (μ_0 = trace of the projector)
  std::vector<std::vector<double>> per_probe;  // each probe's own estimate of μ
  double lower = 0.0, upper = 0.0;  // spectral bounds [a, b] (Gershgorin), λ = c + h x
  std::int64_t dimension = 0;
  int probes = 0;
  int products = 0;            // sparse matrix–vector products done
  double seconds = 0.0;
  // Smallest λ-width the Jackson kernel resolves, π (b − a) / (2M).
  double resolution() const;
};

// Moments of `matrix` (every rank takes part).
KpmMoments kpm_moments(Mat matrix, const KpmRequest& request);

// Expected number of eigenvalues in [lambda_lo, lambda_hi] from the Jackson-damped
// expansion, integrated exactly (x = cos θ: ∫ T_n / (π√(1 − x²)) dx = sin nθ / (nπ)).
double kpm_count(const KpmMoments& moments, double lambda_lo, double lambda_hi);
// Its sampling error: the spread of the single-probe counts over √probes (0 for one probe).
double kpm_count_error(const KpmMoments& moments, double lambda_lo, double lambda_hi);

}  // namespace jamvib
