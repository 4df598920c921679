// The dense reference solver (LAPACK dsyevd on rank 0) and the gathering of a
// distributed matrix it needs, also for the Matrix Market export.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "jamvib/analyzer/parallel/petsc_handles.hpp"
#include "jamvib/analyzer/vibrations/eigensolver.hpp"
#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/parallel/mpi_gather.hpp"
#include "jamvib/analyzer/io/output.hpp"
#include "matrix_queries.hpp"

extern "C" void dsyevd_(const char* jobz, const char* uplo, const int* n, double* a, const int* lda, double* w,
                        double* work, const int* lwork, int* iwork, const int* liwork, int* info);

namespace jamvib {

using detail::communicator;
using detail::infinity_norm;
using detail::square_size;

namespace {

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

}  // namespace

double dense_memory_bytes(std::int64_t n, bool vectors) {
  const double m = static_cast<double>(n);
  // The matrix (overwritten by the vectors), dsyevd's work array (1 + 6n + 2n² with
  // vectors, 2n + 1 without), its integer work, and with vectors the copy handed back.
  return 8.0 * (m * m + (vectors ? 1.0 + 6.0 * m + 3.0 * m * m : 2.0 * m + 1.0)) + 4.0 * (vectors ? 3.0 + 5.0 * m : 1.0);
}

GatheredMatrix gather_matrix(Mat matrix) {
  GatheredMatrix out;
  out.size = square_size(matrix, "gathering a matrix");
  const MPI_Comm comm = communicator(matrix);
  PetscInt first = 0, last = 0;
  JAMVIB_PETSC_CALL(MatGetOwnershipRange(matrix, &first, &last));
  std::vector<long long> rows, columns;
  std::vector<double> values;
  for (PetscInt row = first; row < last; ++row) {
    PetscInt count = 0;
    const PetscInt* cols = nullptr;
    const PetscScalar* entries = nullptr;
    JAMVIB_PETSC_CALL(MatGetRow(matrix, row, &count, &cols, &entries));
    for (PetscInt k = 0; k < count; ++k) {
      rows.push_back(row);
      columns.push_back(cols[k]);
      values.push_back(PetscRealPart(entries[k]));
    }
    JAMVIB_PETSC_CALL(MatRestoreRow(matrix, row, &count, &cols, &entries));
  }
  out.values = gather_on_zero(comm, values);
  out.rows = gather_on_zero(comm, rows);
  out.columns = gather_on_zero(comm, columns);
  return out;
}

void write_matrix_market(Mat matrix, const std::string& path) {
  const GatheredMatrix gathered = gather_matrix(matrix);
  int rank = 0;
  MPI_Comm_rank(communicator(matrix), &rank);
  // Only rank 0 writes, the others go on to the collective solve: its failure is agreed on
  // here, or they would wait for it there.
  RankFailure failure;
  if (rank == 0)
    failure.run([&] {
      std::string text = "%%MatrixMarket matrix coordinate real general\n% jamvib dynamical matrix\n";
      char line[96];
      std::snprintf(line, sizeof line, "%lld %lld %zu\n", static_cast<long long>(gathered.size),
                    static_cast<long long>(gathered.size), gathered.values.size());
      text += line;
      for (std::size_t k = 0; k < gathered.values.size(); ++k) {
        std::snprintf(line, sizeof line, "%lld %lld %.17g\n", gathered.rows[k] + 1, gathered.columns[k] + 1,
                      gathered.values[k]);
        text += line;
      }
      write_file_atomically(path, text);
    });
  failure.agree(communicator(matrix));
}

EigenSolution solve_dense(Mat matrix, const DenseRequest& request) {
  const Stopwatch started;
  const PetscInt n = square_size(matrix, "dense eigenvalues");
  EigenSolution solution;
  solution.method = "dense";
  solution.matrix_norm = infinity_norm(matrix);
  // Half the RAM of the smallest node: every rank must come to the same verdict.
  double limit = request.memory_limit_bytes > 0.0 ? request.memory_limit_bytes : 0.5 * physical_memory_bytes();
  MPI_Allreduce(MPI_IN_PLACE, &limit, 1, MPI_DOUBLE, MPI_MIN, communicator(matrix));
  const double needed = dense_memory_bytes(n, request.vectors);
  if (limit > 0.0 && needed > limit)
    throw OptionError("memory_limit", "the dense solver's memory limit",
                      std::to_string(limit / (1 << 30)) + " GiB is below the " + std::to_string(needed / (1 << 30)) +
                          " GiB that the dense eigenvalues of " + std::to_string(n) +
                          " degrees of freedom need (count by inertia, solve only the lowest modes or a window, or "
                          "raise the limit)");
  if (n > std::numeric_limits<int>::max()) throw UsageError("dense eigenvalues: the matrix is too large for LAPACK");
  const MPI_Comm comm = communicator(matrix);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);

  const GatheredMatrix gathered = gather_matrix(matrix);
  const std::size_t total = gathered.values.size();
  solution.eigenvalues.assign(static_cast<std::size_t>(n), 0.0);
  int info = 0;
  RankFailure failure;  // rank 0 works alone (an allocation may fail there only)
  if (rank == 0 && n > 0) failure.run([&] {
    const LogStageScope stage(LogStage::Dense);
    const int size = static_cast<int>(n);
    std::vector<double> a(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0.0);
    for (std::size_t k = 0; k < total; ++k)
      a[static_cast<std::size_t>(gathered.columns[k]) * n + static_cast<std::size_t>(gathered.rows[k])] += gathered.values[k];
    const char job = request.vectors ? 'V' : 'N', uplo = 'U';
    int lwork = -1, liwork = -1, iwork_query = 0;
    double work_query = 0.0;
    dsyevd_(&job, &uplo, &size, a.data(), &size, solution.eigenvalues.data(), &work_query, &lwork, &iwork_query, &liwork,
            &info);
    if (info == 0) {
      lwork = static_cast<int>(work_query);
      liwork = iwork_query;
      std::vector<double> work(static_cast<std::size_t>(std::max(lwork, 1)));
      std::vector<int> iwork(static_cast<std::size_t>(std::max(liwork, 1)));
      dsyevd_(&job, &uplo, &size, a.data(), &size, solution.eigenvalues.data(), work.data(), &lwork, iwork.data(),
              &liwork, &info);
    }
    if (info == 0 && request.vectors) {
      // True residuals with the sparse matrix (O(n · nnz)) and orthogonality of every vector
      // against a sample of 32 evenly spaced ones (the full VᵀV is another O(n³)).
      solution.vectors.resize(static_cast<std::size_t>(n));
      for (PetscInt j = 0; j < n; ++j) solution.vectors[j].assign(a.begin() + j * n, a.begin() + (j + 1) * n);
      std::vector<double> product(static_cast<std::size_t>(n));
      for (PetscInt j = 0; j < n; ++j) {
        const std::vector<double>& v = solution.vectors[j];
        for (PetscInt i = 0; i < n; ++i) product[i] = -solution.eigenvalues[j] * v[i];
        for (std::size_t k = 0; k < total; ++k) product[gathered.rows[k]] += gathered.values[k] * v[gathered.columns[k]];
        double residual = 0.0;
        for (double p : product) residual += p * p;
        solution.relative_residuals.push_back(solution.matrix_norm > 0.0 ? std::sqrt(residual) / solution.matrix_norm : 0.0);
      }
      const PetscInt stride = std::max<PetscInt>(1, n / 32);
      for (PetscInt s = 0; s < n; s += stride)
        for (PetscInt j = 0; j < n; ++j) {
          double dot = 0.0;
          for (PetscInt i = 0; i < n; ++i) dot += solution.vectors[s][i] * solution.vectors[j][i];
          solution.orthogonality_loss = std::max(solution.orthogonality_loss, std::abs(dot - (s == j ? 1.0 : 0.0)));
        }
    }
  });
  failure.agree(comm);
  MPI_Bcast(&info, 1, MPI_INT, 0, comm);
  if (info != 0) throw NumericalError("dense eigenvalues: LAPACK dsyevd failed with info = " + std::to_string(info));
  MPI_Bcast(solution.eigenvalues.data(), static_cast<int>(n), MPI_DOUBLE, 0, comm);
  int residual_count = static_cast<int>(solution.relative_residuals.size());
  MPI_Bcast(&residual_count, 1, MPI_INT, 0, comm);
  solution.relative_residuals.resize(static_cast<std::size_t>(residual_count));
  MPI_Bcast(solution.relative_residuals.data(), residual_count, MPI_DOUBLE, 0, comm);
  MPI_Bcast(&solution.orthogonality_loss, 1, MPI_DOUBLE, 0, comm);
  solution.error_bound = static_cast<double>(n) * std::numeric_limits<double>::epsilon();
  solution.converged = static_cast<int>(n);
  solution.seconds = started.seconds();
  return solution;
}

}  // namespace jamvib
