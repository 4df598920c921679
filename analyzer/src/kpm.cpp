#include "jamvib/analyzer/kpm.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/petsc_session.hpp"

namespace jamvib {

namespace {

// A sign from (seed, probe, global index) by splitmix64: the same probe vector on any
// number of ranks.
double rademacher(unsigned seed, int probe, PetscInt index) {
  std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32) ^ (static_cast<std::uint64_t>(probe) << 48) ^
                    static_cast<std::uint64_t>(index);
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return (z & 1u) ? 1.0 : -1.0;
}

// Gershgorin bounds of the spectrum over every rank's rows.
void gershgorin(Mat matrix, double& lower, double& upper) {
  PetscInt first = 0, last = 0;
  jamvib_petsc_check(MatGetOwnershipRange(matrix, &first, &last));
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (PetscInt row = first; row < last; ++row) {
    PetscInt count = 0;
    const PetscInt* columns = nullptr;
    const PetscScalar* values = nullptr;
    jamvib_petsc_check(MatGetRow(matrix, row, &count, &columns, &values));
    double diagonal = 0.0, off = 0.0;
    for (PetscInt k = 0; k < count; ++k)
      if (columns[k] == row) diagonal = PetscRealPart(values[k]);
      else off += std::abs(values[k]);
    jamvib_petsc_check(MatRestoreRow(matrix, row, &count, &columns, &values));
    low = std::min(low, diagonal - off);
    high = std::max(high, diagonal + off);
  }
  MPI_Comm comm = PetscObjectComm(reinterpret_cast<PetscObject>(matrix));
  MPI_Allreduce(&low, &lower, 1, MPI_DOUBLE, MPI_MIN, comm);
  MPI_Allreduce(&high, &upper, 1, MPI_DOUBLE, MPI_MAX, comm);
}

// Jackson kernel g_n for M moments (Weiße et al. Eq. (71)).
double jackson(int n, int moments) {
  const double q = M_PI / (moments + 1);
  return ((moments - n + 1) * std::cos(q * n) + std::sin(q * n) / std::tan(q)) / (moments + 1);
}

}  // namespace

double KpmMoments::resolution() const {
  return mu.empty() ? 0.0 : M_PI * (upper - lower) / (2.0 * static_cast<double>(mu.size()));
}

KpmMoments kpm_moments(Mat matrix, const KpmRequest& request) {
  if (request.moments < 2 || request.moments % 2 != 0) throw UsageError("--kpm-moments must be even and at least 2");
  if (request.probes < 1) throw UsageError("--kpm-probes must be at least 1");
  const auto started = std::chrono::steady_clock::now();
  KpmMoments result;
  PetscInt size = 0;
  jamvib_petsc_check(MatGetSize(matrix, &size, nullptr));
  result.dimension = size;
  gershgorin(matrix, result.lower, result.upper);
  // A margin keeps round-off of the bounds from putting an eigenvalue outside [−1, 1],
  // where T_n grows exponentially.
  const double margin = 1e-3 * std::max(result.upper - result.lower, std::abs(result.upper));
  result.lower -= margin;
  result.upper += margin;
  const double centre = 0.5 * (result.upper + result.lower), half = 0.5 * (result.upper - result.lower);
  result.probes = request.probes;
  result.mu.assign(request.moments, 0.0);

  Vec previous = nullptr, current = nullptr, next = nullptr;
  jamvib_petsc_check(MatCreateVecs(matrix, &current, nullptr));
  jamvib_petsc_check(VecDuplicate(current, &previous));
  jamvib_petsc_check(VecDuplicate(current, &next));
  // next = (A x − c x) / h, the scaled operator Ã.
  auto apply = [&](Vec x, Vec y) {
    jamvib_petsc_check(MatMult(matrix, x, y));
    jamvib_petsc_check(VecAXPBY(y, -centre / half, 1.0 / half, x));
    ++result.products;
  };
  PetscInt first = 0, last = 0;
  jamvib_petsc_check(VecGetOwnershipRange(current, &first, &last));
  const int half_moments = request.moments / 2;
  for (int probe = 0; probe < request.probes; ++probe) {
    PetscScalar* values = nullptr;
    jamvib_petsc_check(VecGetArray(previous, &values));
    for (PetscInt i = first; i < last; ++i) values[i - first] = rademacher(request.seed, probe, i);
    jamvib_petsc_check(VecRestoreArray(previous, &values));
    // Null vectors are exact eigenvectors of A, so projecting the start vector removes them
    // from every T_n(Ã) v.
    for (Vec null_vector : request.deflation) {
      PetscScalar overlap = 0.0;
      jamvib_petsc_check(VecDot(previous, null_vector, &overlap));
      jamvib_petsc_check(VecAXPY(previous, -overlap, null_vector));
    }
    // α_0 = v, α_1 = Ã v; μ_{2n} = 2⟨α_n, α_n⟩ − μ_0, μ_{2n+1} = 2⟨α_{n+1}, α_n⟩ − μ_1
    // (Weiße et al. Eq. (35)): M moments from M/2 products.
    std::vector<double> mu(request.moments, 0.0);
    PetscScalar mu0 = 0.0, mu1 = 0.0;
    apply(previous, current);
    jamvib_petsc_check(VecDot(previous, previous, &mu0));
    jamvib_petsc_check(VecDot(current, previous, &mu1));
    mu[0] = mu0;
    mu[1] = mu1;
    for (int n = 1; n < half_moments; ++n) {
      apply(current, next);  // α_{n+1} = 2 Ã α_n − α_{n−1}
      jamvib_petsc_check(VecAXPBY(next, -1.0, 2.0, previous));
      PetscScalar square = 0.0, cross = 0.0;
      jamvib_petsc_check(VecDot(current, current, &square));
      jamvib_petsc_check(VecDot(next, current, &cross));
      mu[2 * n] = 2.0 * square - mu0;
      mu[2 * n + 1] = 2.0 * cross - mu1;
      std::swap(previous, current);  // previous ← α_n, current ← α_{n+1}
      std::swap(current, next);
    }
    for (int n = 0; n < request.moments; ++n) result.mu[n] += mu[n] / request.probes;
    result.per_probe.push_back(std::move(mu));
  }
  jamvib_petsc_check(VecDestroy(&previous));
  jamvib_petsc_check(VecDestroy(&current));
  jamvib_petsc_check(VecDestroy(&next));
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

namespace {
double count_with(const std::vector<double>& mu, double lower, double upper, double lambda_lo, double lambda_hi) {
  if (mu.empty() || !(lambda_hi > lambda_lo)) return 0.0;
  const double centre = 0.5 * (upper + lower), half = 0.5 * (upper - lower);
  auto angle = [&](double lambda) { return std::acos(std::clamp((lambda - centre) / half, -1.0, 1.0)); };
  const double theta_lo = angle(lambda_lo), theta_hi = angle(lambda_hi);  // θ_lo ≥ θ_hi
  const int count = static_cast<int>(mu.size());
  double sum = jackson(0, count) * mu[0] * (theta_lo - theta_hi);
  for (int n = 1; n < count; ++n)
    sum += 2.0 * jackson(n, count) * mu[n] * (std::sin(n * theta_lo) - std::sin(n * theta_hi)) / n;
  return sum / M_PI;
}
}  // namespace

double kpm_count(const KpmMoments& moments, double lambda_lo, double lambda_hi) {
  return count_with(moments.mu, moments.lower, moments.upper, lambda_lo, lambda_hi);
}

double kpm_count_error(const KpmMoments& moments, double lambda_lo, double lambda_hi) {
  const std::size_t probes = moments.per_probe.size();
  if (probes < 2) return 0.0;
  double sum = 0.0, square = 0.0;
  for (const auto& mu : moments.per_probe) {
    const double c = count_with(mu, moments.lower, moments.upper, lambda_lo, lambda_hi);
    sum += c;
    square += c * c;
  }
  const double mean = sum / probes, variance = std::max(0.0, (square - probes * mean * mean) / (probes - 1));
  return std::sqrt(variance / probes);
}

}  // namespace jamvib
