#include "jamvib/analyzer/vibrations/kpm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/parallel/interruption.hpp"
#include "jamvib/analyzer/parallel/petsc_handles.hpp"

namespace jamvib {

namespace {

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// A sign from (seed, probe, global index): the same probe vector on any number of ranks;
// (seed, probe) is hashed first, so no two probes share a vector.
double rademacher(unsigned seed, int probe, PetscInt index) {
  const std::uint64_t stream = splitmix64((static_cast<std::uint64_t>(seed) << 32) | static_cast<std::uint32_t>(probe));
  return (splitmix64(stream + static_cast<std::uint64_t>(index)) & 1u) ? 1.0 : -1.0;
}

// Gershgorin bounds of the spectrum over every rank's rows.
void gershgorin(Mat matrix, double& lower, double& upper) {
  PetscInt first = 0, last = 0;
  JAMVIB_PETSC_CALL(MatGetOwnershipRange(matrix, &first, &last));
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (PetscInt row = first; row < last; ++row) {
    PetscInt count = 0;
    const PetscInt* columns = nullptr;
    const PetscScalar* values = nullptr;
    JAMVIB_PETSC_CALL(MatGetRow(matrix, row, &count, &columns, &values));
    double diagonal = 0.0, off = 0.0;
    for (PetscInt k = 0; k < count; ++k)
      if (columns[k] == row) diagonal = PetscRealPart(values[k]);
      else off += std::abs(values[k]);
    JAMVIB_PETSC_CALL(MatRestoreRow(matrix, row, &count, &columns, &values));
    low = std::min(low, diagonal - off);
    high = std::max(high, diagonal + off);
  }
  MPI_Comm comm = PetscObjectComm(reinterpret_cast<PetscObject>(matrix));
  MPI_Allreduce(&low, &lower, 1, MPI_DOUBLE, MPI_MIN, comm);
  MPI_Allreduce(&high, &upper, 1, MPI_DOUBLE, MPI_MAX, comm);
}

// Jackson kernel g_n, n = 0 … M−1, for M moments ([WWAF] Eq. (71)).
std::vector<double> jackson(int moments) {
  const double q = M_PI / (moments + 1);
  std::vector<double> g(moments);
  for (int n = 0; n < moments; ++n)
    g[n] = ((moments - n + 1) * std::cos(q * n) + std::sin(q * n) / std::tan(q)) / (moments + 1);
  return g;
}

}  // namespace

double KpmMoments::resolution() const {
  return mu.empty() ? 0.0 : M_PI * (upper - lower) / (2.0 * static_cast<double>(mu.size()));
}

void check_kpm_request(int moments, int probes) {
  if (moments < 2 || moments % 2 != 0 || moments > (1 << 20))
    throw OptionError("kpm_moments", "the number of Chebyshev moments",
                      "must be even, from 2 to 1048576 (got " + std::to_string(moments) + ")");
  if (probes < 1 || probes > (1 << 16))
    throw OptionError("kpm_probes", "the number of KPM probe vectors",
                      "must be from 1 to 65536 (got " + std::to_string(probes) + ")");
}

KpmMoments kpm_moments(Mat matrix, const KpmRequest& request) {
  check_kpm_request(request.moments, request.probes);
  const LogStageScope stage(LogStage::Kpm);
  KpmMoments result;
  gershgorin(matrix, result.lower, result.upper);
  // A margin keeps round-off of the bounds from putting an eigenvalue outside [−1, 1],
  // where T_n grows exponentially.
  const double margin = 1e-3 * std::max(result.upper - result.lower, std::abs(result.upper));
  result.lower -= margin;
  result.upper += margin;
  const double centre = 0.5 * (result.upper + result.lower), half = 0.5 * (result.upper - result.lower);
  result.mu.assign(request.moments, 0.0);

  VecHandle previous, current, next;
  JAMVIB_PETSC_CALL(MatCreateVecs(matrix, current.out(), nullptr));
  JAMVIB_PETSC_CALL(VecDuplicate(current, previous.out()));
  JAMVIB_PETSC_CALL(VecDuplicate(current, next.out()));
  // next = (A x − c x) / h, the scaled operator Ã.
  auto apply = [&](Vec x, Vec y) {
    JAMVIB_PETSC_CALL(MatMult(matrix, x, y));
    JAMVIB_PETSC_CALL(VecAXPBY(y, -centre / half, 1.0 / half, x));
    ++result.products;
  };
  PetscInt first = 0, last = 0;
  JAMVIB_PETSC_CALL(VecGetOwnershipRange(current, &first, &last));
  const int half_moments = request.moments / 2;
  for (int probe = 0; probe < request.probes; ++probe) {
    throw_if_interrupted(PetscObjectComm(reinterpret_cast<PetscObject>(matrix)), "before a KPM probe");
    PetscScalar* values = nullptr;
    JAMVIB_PETSC_CALL(VecGetArray(previous, &values));
    for (PetscInt i = first; i < last; ++i) values[i - first] = rademacher(request.seed, probe, i);
    JAMVIB_PETSC_CALL(VecRestoreArray(previous, &values));
    // Null vectors are exact eigenvectors of A, so projecting the start vector removes them
    // from every T_n(Ã) v.
    for (Vec null_vector : request.deflation) {
      PetscScalar overlap = 0.0;
      JAMVIB_PETSC_CALL(VecDot(previous, null_vector, &overlap));
      JAMVIB_PETSC_CALL(VecAXPY(previous, -overlap, null_vector));
    }
    // α_0 = v, α_1 = Ã v; μ_{2n} = 2⟨α_n, α_n⟩ − μ_0, μ_{2n+1} = 2⟨α_{n+1}, α_n⟩ − μ_1
    // ([WWAF] Eq. (35)): M moments from M/2 products.
    std::vector<double> mu(request.moments, 0.0);
    PetscScalar mu0 = 0.0, mu1 = 0.0;
    apply(previous, current);
    JAMVIB_PETSC_CALL(VecDot(previous, previous, &mu0));
    JAMVIB_PETSC_CALL(VecDot(current, previous, &mu1));
    mu[0] = mu0;
    mu[1] = mu1;
    for (int n = 1; n < half_moments; ++n) {
      apply(current, next);  // α_{n+1} = 2 Ã α_n − α_{n−1}
      JAMVIB_PETSC_CALL(VecAXPBY(next, -1.0, 2.0, previous));
      PetscScalar square = 0.0, cross = 0.0;
      JAMVIB_PETSC_CALL(VecDot(current, current, &square));
      JAMVIB_PETSC_CALL(VecDot(next, current, &cross));
      mu[2 * n] = 2.0 * square - mu0;
      mu[2 * n + 1] = 2.0 * cross - mu1;
      std::swap(previous, current);  // previous ← α_n, current ← α_{n+1}
      std::swap(current, next);
    }
    for (int n = 0; n < request.moments; ++n) result.mu[n] += mu[n] / request.probes;
    result.per_probe.push_back(std::move(mu));
  }
  return result;
}

namespace {

// Cumulative counts from the lower bound up to each λ, for every moment set given: with
// x = cos θ, N(λ) = [g_0 μ_0 (π − θ) − 2 Σ_n g_n μ_n sin(nθ) / n] / π.
std::vector<std::vector<double>> cumulative(const KpmMoments& moments, const std::vector<const std::vector<double>*>& sets,
                                            const std::vector<double>& lambdas) {
  std::vector<std::vector<double>> out(sets.size(), std::vector<double>(lambdas.size(), 0.0));
  if (moments.mu.empty()) return out;
  const int count = static_cast<int>(moments.mu.size());
  const std::vector<double> g = jackson(count);
  const double centre = 0.5 * (moments.upper + moments.lower), half = 0.5 * (moments.upper - moments.lower);
  std::vector<double> weight(count);
  for (std::size_t e = 0; e < lambdas.size(); ++e) {
    const double theta = std::acos(std::clamp((lambdas[e] - centre) / half, -1.0, 1.0));
    weight[0] = g[0] * (M_PI - theta);
    for (int n = 1; n < count; ++n) weight[n] = -2.0 * g[n] * std::sin(n * theta) / n;
    for (std::size_t s = 0; s < sets.size(); ++s) {
      double sum = 0.0;
      for (int n = 0; n < count; ++n) sum += weight[n] * (*sets[s])[n];
      out[s][e] = sum / M_PI;
    }
  }
  return out;
}

}  // namespace

double kpm_count(const KpmMoments& moments, double lambda_lo, double lambda_hi) {
  if (!(lambda_hi > lambda_lo)) return 0.0;
  const std::vector<double> at = cumulative(moments, {&moments.mu}, {lambda_lo, lambda_hi})[0];
  return at[1] - at[0];
}

KpmHistogram kpm_histogram(const KpmMoments& moments, const std::vector<double>& lambda_edges) {
  std::vector<const std::vector<double>*> sets{&moments.mu};
  for (const auto& mu : moments.per_probe) sets.push_back(&mu);
  std::vector<double> at = lambda_edges;
  at.push_back(moments.upper);
  const std::vector<std::vector<double>> counts = cumulative(moments, sets, at);
  KpmHistogram histogram;
  if (lambda_edges.empty()) return histogram;
  const std::size_t bins = lambda_edges.size() - 1;
  const std::vector<double>& mean = counts[0];
  histogram.below = mean[0];
  histogram.above = mean[bins + 1] - mean[bins];
  const std::size_t probes = moments.per_probe.size();
  for (std::size_t b = 0; b < bins; ++b) {
    histogram.counts.push_back(mean[b + 1] - mean[b]);
    if (probes < 2) {
      histogram.errors.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    double sum = 0.0, square = 0.0;
    for (std::size_t p = 1; p <= probes; ++p) {
      const double c = counts[p][b + 1] - counts[p][b];
      sum += c;
      square += c * c;
    }
    const double average = sum / probes;
    const double variance = std::max(0.0, (square - probes * average * average) / (probes - 1));
    histogram.errors.push_back(std::sqrt(variance / probes));
  }
  return histogram;
}

}  // namespace jamvib
