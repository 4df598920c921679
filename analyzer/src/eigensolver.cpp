#include "jamvib/analyzer/eigensolver.hpp"

#include <slepceps.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numeric>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/mpi_gather.hpp"
#include "jamvib/analyzer/output.hpp"
#include "jamvib/analyzer/petsc_session.hpp"

extern "C" void dsyevd_(const char* jobz, const char* uplo, const int* n, double* a, const int* lda, double* w,
                        double* work, const int* lwork, int* iwork, const int* liwork, int* info);

namespace jamvib {

namespace {

using clock_type = std::chrono::steady_clock;
double since(clock_type::time_point start) { return std::chrono::duration<double>(clock_type::now() - start).count(); }

// Destroys a PETSc object on scope exit, also when a check throws.
template <typename Handle, PetscErrorCode (*Destroy)(Handle*)>
struct Owned {
  Handle handle = nullptr;
  Owned() = default;
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  Owned(Owned&& other) noexcept : handle(other.handle) { other.handle = nullptr; }
  ~Owned() {
    if (handle) Destroy(&handle);
  }
};
using OwnedVec = Owned<Vec, VecDestroy>;

MPI_Comm communicator(Mat matrix) {
  MPI_Comm comm = MPI_COMM_NULL;
  JAMVIB_PETSC_CALL(PetscObjectGetComm(reinterpret_cast<PetscObject>(matrix), &comm));
  return comm;
}

PetscInt square_size(Mat matrix, const char* method) {
  PetscInt rows = 0, columns = 0;
  JAMVIB_PETSC_CALL(MatGetSize(matrix, &rows, &columns));
  if (rows != columns) throw UsageError(std::string(method) + ": the matrix is not square");
  return rows;
}

double infinity_norm(Mat matrix) {
  PetscReal norm = 0.0;
  JAMVIB_PETSC_CALL(MatNorm(matrix, NORM_INFINITY, &norm));
  return norm;
}

// ‖A v − λ v‖ / (‖A‖_∞ ‖v‖).
double relative_residual(Mat matrix, Vec vector, double value, double norm) {
  OwnedVec product;
  JAMVIB_PETSC_CALL(VecDuplicate(vector, &product.handle));
  JAMVIB_PETSC_CALL(MatMult(matrix, vector, product.handle));
  JAMVIB_PETSC_CALL(VecAXPY(product.handle, -value, vector));
  PetscReal residual = 0.0, length = 0.0;
  JAMVIB_PETSC_CALL(VecNorm(product.handle, NORM_2, &residual));
  JAMVIB_PETSC_CALL(VecNorm(vector, NORM_2, &length));
  return norm > 0.0 ? residual / (norm * length) : 0.0;
}

// The whole vector on rank 0 (empty elsewhere).
std::vector<double> gather_on_zero(Vec vector) {
  Owned<VecScatter, VecScatterDestroy> scatter;
  OwnedVec whole;
  JAMVIB_PETSC_CALL(VecScatterCreateToZero(vector, &scatter.handle, &whole.handle));
  JAMVIB_PETSC_CALL(VecScatterBegin(scatter.handle, vector, whole.handle, INSERT_VALUES, SCATTER_FORWARD));
  JAMVIB_PETSC_CALL(VecScatterEnd(scatter.handle, vector, whole.handle, INSERT_VALUES, SCATTER_FORWARD));
  PetscInt length = 0;
  JAMVIB_PETSC_CALL(VecGetLocalSize(whole.handle, &length));
  const PetscScalar* data = nullptr;
  JAMVIB_PETSC_CALL(VecGetArrayRead(whole.handle, &data));
  std::vector<double> result(data, data + length);
  JAMVIB_PETSC_CALL(VecRestoreArrayRead(whole.handle, &data));
  return result;
}

// Eigenpairs from an EPS, ascending, with true residuals, orthogonality and (if asked)
// the vectors gathered on rank 0.
void collect_pairs(EPS eps, Mat matrix, PetscInt wanted, bool keep_vectors, EigenSolution& solution) {
  PetscInt converged = 0, iterations = 0;
  JAMVIB_PETSC_CALL(EPSGetConverged(eps, &converged));
  JAMVIB_PETSC_CALL(EPSGetIterationNumber(eps, &iterations));
  solution.converged = static_cast<int>(converged);
  solution.iterations = static_cast<int>(iterations);
  const PetscInt kept = wanted > 0 ? std::min(converged, wanted) : converged;
  std::vector<OwnedVec> vectors(static_cast<std::size_t>(kept));
  std::vector<double> values(static_cast<std::size_t>(kept));
  for (PetscInt i = 0; i < kept; ++i) {
    JAMVIB_PETSC_CALL(MatCreateVecs(matrix, &vectors[i].handle, nullptr));
    PetscScalar value = 0.0;
    JAMVIB_PETSC_CALL(EPSGetEigenpair(eps, i, &value, nullptr, vectors[i].handle, nullptr));
    JAMVIB_PETSC_CALL(VecNormalize(vectors[i].handle, nullptr));
    values[i] = PetscRealPart(value);
  }
  std::vector<std::size_t> order(static_cast<std::size_t>(kept));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  solution.eigenvalues.clear();
  solution.relative_residuals.clear();
  solution.vectors.clear();
  std::vector<Vec> handles;
  for (std::size_t k : order) {
    solution.eigenvalues.push_back(values[k]);
    solution.relative_residuals.push_back(relative_residual(matrix, vectors[k].handle, values[k], solution.matrix_norm));
    handles.push_back(vectors[k].handle);
  }
  // max |VᵀV − I|: K dot products per vector, O(K² n).
  std::vector<PetscScalar> dots(handles.size());
  double loss = 0.0;
  for (std::size_t i = 0; i < handles.size(); ++i) {
    JAMVIB_PETSC_CALL(VecMDot(handles[i], static_cast<PetscInt>(i + 1), handles.data(), dots.data()));
    for (std::size_t j = 0; j <= i; ++j) loss = std::max(loss, std::abs(PetscRealPart(dots[j]) - (i == j ? 1.0 : 0.0)));
  }
  solution.orthogonality_loss = loss;
  if (keep_vectors) {
    int rank = 0;
    MPI_Comm_rank(communicator(matrix), &rank);
    for (Vec v : handles) {
      std::vector<double> whole = gather_on_zero(v);
      if (rank == 0) solution.vectors.push_back(std::move(whole));
    }
  }
}

// Shift-and-invert with a sparse direct factorisation: the solver behind near, lowest and
// window. MUMPS LDLᵀ (distributed, any inertia) unless CHOLMOD can serve (one rank, A − σI
// positive definite, PETSc built with SuiteSparse).
void configure_shift_invert(EPS eps, bool cholmod_allowed = false) {
  ST st = nullptr;
  KSP ksp = nullptr;
  PC pc = nullptr;
  JAMVIB_PETSC_CALL(EPSGetST(eps, &st));
  JAMVIB_PETSC_CALL(STSetType(st, STSINVERT));
  JAMVIB_PETSC_CALL(STGetKSP(st, &ksp));
  JAMVIB_PETSC_CALL(KSPSetType(ksp, KSPPREONLY));
  JAMVIB_PETSC_CALL(KSPGetPC(ksp, &pc));
  JAMVIB_PETSC_CALL(PCSetType(pc, PCCHOLESKY));
  const char* solver = MATSOLVERMUMPS;
  if (cholmod_allowed) {
    int ranks = 1;
    MPI_Comm_size(PetscObjectComm(reinterpret_cast<PetscObject>(eps)), &ranks);
    PetscBool type_found = PETSC_FALSE, solver_found = PETSC_FALSE;
    MatSolverFunction create = nullptr;
    JAMVIB_PETSC_CALL(
        MatSolverTypeGet(MATSOLVERCHOLMOD, MATSEQAIJ, MAT_FACTOR_CHOLESKY, &type_found, &solver_found, &create));
    if (ranks == 1 && solver_found && create) solver = MATSOLVERCHOLMOD;
  }
  JAMVIB_PETSC_CALL(PCFactorSetMatSolverType(pc, solver));
}

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

}  // namespace

double EigenSolution::max_relative_residual() const {
  return relative_residuals.empty() ? 0.0 : *std::max_element(relative_residuals.begin(), relative_residuals.end());
}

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
  const auto started = clock_type::now();
  const PetscInt n = square_size(matrix, "dense eigenvalues");
  EigenSolution solution;
  solution.method = "dense";
  solution.matrix_norm = infinity_norm(matrix);
  // Half the RAM of the smallest node: every rank must come to the same verdict.
  double limit = request.memory_limit_bytes > 0.0 ? request.memory_limit_bytes : 0.5 * physical_memory_bytes();
  MPI_Allreduce(MPI_IN_PLACE, &limit, 1, MPI_DOUBLE, MPI_MIN, communicator(matrix));
  const double needed = dense_memory_bytes(n, request.vectors);
  if (limit > 0.0 && needed > limit)
    throw UsageError("dense eigenvalues: " + std::to_string(n) + " degrees of freedom need " +
                     std::to_string(needed / (1 << 30)) + " GiB, above the limit of " + std::to_string(limit / (1 << 30)) +
                     " GiB (use --method inertia, lowest or window, or raise --memory-limit)");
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
  if (info != 0) throw UsageError("dense eigenvalues: LAPACK dsyevd failed with info = " + std::to_string(info));
  MPI_Bcast(solution.eigenvalues.data(), static_cast<int>(n), MPI_DOUBLE, 0, comm);
  int residual_count = static_cast<int>(solution.relative_residuals.size());
  MPI_Bcast(&residual_count, 1, MPI_INT, 0, comm);
  solution.relative_residuals.resize(static_cast<std::size_t>(residual_count));
  MPI_Bcast(solution.relative_residuals.data(), residual_count, MPI_DOUBLE, 0, comm);
  MPI_Bcast(&solution.orthogonality_loss, 1, MPI_DOUBLE, 0, comm);
  solution.error_bound = static_cast<double>(n) * std::numeric_limits<double>::epsilon();
  solution.converged = static_cast<int>(n);
  solution.seconds = since(started);
  return solution;
}

EigenSolution solve_near(Mat matrix, const NearRequest& request) {
  const auto started = clock_type::now();
  const PetscInt rows = square_size(matrix, "eigenvalues near a target");
  const PetscInt deflated = static_cast<PetscInt>(request.deflation.size());
  if (request.count < 1 || request.count > rows - deflated)
    throw UsageError("eigenvalues near a target: asked for " + std::to_string(request.count) + " eigenpairs of a " +
                     std::to_string(rows) + "x" + std::to_string(rows) + " matrix with " + std::to_string(deflated) +
                     " deflated vectors (need 1 <= count <= " + std::to_string(rows - deflated) + ")");
  if (!(request.settings.tolerance > 0.0)) throw UsageError("eigenvalues: the tolerance must be positive");
  if (!std::isfinite(request.target)) throw UsageError("eigenvalues near a target: the target is not finite");

  EigenSolution solution;
  solution.method = "near";
  solution.tolerance = request.settings.tolerance;
  solution.target = request.target;
  solution.deflated = static_cast<int>(deflated);
  solution.matrix_norm = infinity_norm(matrix);
  if (solution.matrix_norm == 0.0) {  // the zero matrix: every eigenvalue is 0, every vector exact
    solution.eigenvalues.assign(static_cast<std::size_t>(request.count), 0.0);
    solution.relative_residuals.assign(static_cast<std::size_t>(request.count), 0.0);
    solution.converged = request.count;
    solution.seconds = since(started);
    return solution;
  }

  Owned<EPS, EPSDestroy> eps;
  JAMVIB_PETSC_CALL(EPSCreate(communicator(matrix), &eps.handle));
  JAMVIB_PETSC_CALL(EPSSetOperators(eps.handle, matrix, nullptr));
  JAMVIB_PETSC_CALL(EPSSetProblemType(eps.handle, EPS_HEP));
  JAMVIB_PETSC_CALL(EPSSetWhichEigenpairs(eps.handle, EPS_TARGET_MAGNITUDE));
  JAMVIB_PETSC_CALL(EPSSetTarget(eps.handle, request.target));
  JAMVIB_PETSC_CALL(EPSSetDimensions(eps.handle, request.count, PETSC_DEFAULT, PETSC_DEFAULT));
  JAMVIB_PETSC_CALL(EPSSetTolerances(eps.handle, request.settings.tolerance,
                                      request.settings.max_iterations > 0 ? request.settings.max_iterations : PETSC_DEFAULT));
  if (deflated > 0) {
    std::vector<Vec> space = request.deflation;
    JAMVIB_PETSC_CALL(EPSSetDeflationSpace(eps.handle, deflated, space.data()));
  }
  configure_shift_invert(eps.handle, request.positive_definite);
  if (!request.settings.options_prefix.empty())
    JAMVIB_PETSC_CALL(EPSSetOptionsPrefix(eps.handle, request.settings.options_prefix.c_str()));
  JAMVIB_PETSC_CALL(EPSSetFromOptions(eps.handle));
  JAMVIB_PETSC_CALL(EPSSolve(eps.handle));
  collect_pairs(eps.handle, matrix, request.count, request.settings.vectors, solution);
  solution.seconds = since(started);
  return solution;
}

EigenSolution solve_lowest(Mat matrix, const LowestRequest& request) {
  if (!(request.shift_fraction > 0.0)) throw UsageError("lowest eigenvalues: the shift fraction must be positive");
  NearRequest near;
  near.count = request.count;
  near.target = -request.shift_fraction * infinity_norm(matrix);
  near.deflation = request.deflation;
  near.settings = request.settings;
  EigenSolution solution = solve_near(matrix, near);
  solution.method = "lowest";
  return solution;
}

EigenSolution solve_window(Mat matrix, double lower, double upper, const SolverSettings& settings) {
  const auto started = clock_type::now();
  square_size(matrix, "eigenvalues in a window");
  if (!(lower < upper) || !std::isfinite(lower) || !std::isfinite(upper))
    throw UsageError("eigenvalues in a window: need a finite window with lower < upper");
  if (!(settings.tolerance > 0.0)) throw UsageError("eigenvalues: the tolerance must be positive");
  EigenSolution solution;
  solution.method = "window";
  solution.tolerance = settings.tolerance;
  solution.matrix_norm = infinity_norm(matrix);

  Owned<EPS, EPSDestroy> eps;
  JAMVIB_PETSC_CALL(EPSCreate(communicator(matrix), &eps.handle));
  JAMVIB_PETSC_CALL(EPSSetOperators(eps.handle, matrix, nullptr));
  JAMVIB_PETSC_CALL(EPSSetProblemType(eps.handle, EPS_HEP));
  JAMVIB_PETSC_CALL(EPSSetType(eps.handle, EPSKRYLOVSCHUR));
  JAMVIB_PETSC_CALL(EPSSetWhichEigenpairs(eps.handle, EPS_ALL));
  JAMVIB_PETSC_CALL(EPSSetInterval(eps.handle, lower, upper));
  JAMVIB_PETSC_CALL(EPSSetTolerances(eps.handle, settings.tolerance,
                                      settings.max_iterations > 0 ? settings.max_iterations : PETSC_DEFAULT));
  configure_shift_invert(eps.handle);
  if (!settings.options_prefix.empty())
    JAMVIB_PETSC_CALL(EPSSetOptionsPrefix(eps.handle, settings.options_prefix.c_str()));
  // Slicing counts eigenvalues by MUMPS inertia: over several ranks that needs ICNTL(13) = 1
  // (no ScaLAPACK on the root front). SLEPc creates the factor inside EPSSetUp, so it goes
  // through the options database under the solver's prefix, unless the user set it.
  // (Null-pivot detection, ICNTL(24), is left off: it perturbs the factor and costs
  // accuracy, and a shift landing on an eigenvalue to rounding has probability zero.)
  const std::string st_prefix = settings.options_prefix + "st_";
  for (const char* key : {"mat_mumps_icntl_13"}) {
    const std::string name = "-" + st_prefix + key;
    PetscBool set = PETSC_FALSE;
    JAMVIB_PETSC_CALL(PetscOptionsHasName(nullptr, nullptr, name.c_str(), &set));
    if (!set) JAMVIB_PETSC_CALL(PetscOptionsSetValue(nullptr, name.c_str(), "1"));
  }
  JAMVIB_PETSC_CALL(EPSSetFromOptions(eps.handle));
  JAMVIB_PETSC_CALL(EPSSolve(eps.handle));
  collect_pairs(eps.handle, matrix, 0, settings.vectors, solution);
  solution.seconds = since(started);
  return solution;
}

struct InertiaCounter::Factor {
  Owned<Mat, MatDestroy> shifted, factor;
  MatFactorInfo info;
};

InertiaCounter::InertiaCounter(Mat matrix) : matrix_(matrix), factor_(std::make_unique<Factor>()) {
  const auto started = clock_type::now();
  square_size(matrix, "eigenvalue counts");
  Owned<IS, ISDestroy> row_order, column_order;
  JAMVIB_PETSC_CALL(MatDuplicate(matrix, MAT_COPY_VALUES, &factor_->shifted.handle));
  JAMVIB_PETSC_CALL(MatGetFactor(factor_->shifted.handle, MATSOLVERMUMPS, MAT_FACTOR_CHOLESKY, &factor_->factor.handle));
  // The inertia of a factorisation spread over ranks is only exact without ScaLAPACK on
  // the root front (MUMPS ICNTL(13) = 1).
  JAMVIB_PETSC_CALL(MatMumpsSetIcntl(factor_->factor.handle, 13, 1));
  JAMVIB_PETSC_CALL(MatFactorInfoInitialize(&factor_->info));
  JAMVIB_PETSC_CALL(MatGetOrdering(factor_->shifted.handle, MATORDERINGNATURAL, &row_order.handle, &column_order.handle));
  JAMVIB_PETSC_CALL(
      MatCholeskyFactorSymbolic(factor_->factor.handle, factor_->shifted.handle, row_order.handle, &factor_->info));
  seconds_symbolic_ = since(started);
}

InertiaCounter::~InertiaCounter() = default;

std::int64_t InertiaCounter::below(double shift) {
  if (!std::isfinite(shift)) throw UsageError("eigenvalue counts: a shift is not finite");
  const auto started = clock_type::now();
  JAMVIB_PETSC_CALL(MatCopy(matrix_, factor_->shifted.handle, SAME_NONZERO_PATTERN));
  JAMVIB_PETSC_CALL(MatShift(factor_->shifted.handle, -shift));
  JAMVIB_PETSC_CALL(MatCholeskyFactorNumeric(factor_->factor.handle, factor_->shifted.handle, &factor_->info));
  // Only the negative pivots: zero pivots would need MUMPS's null-pivot detection
  // (ICNTL(24)), which perturbs the factorisation; a shift is never an eigenvalue here.
  PetscInt negative = 0;
  JAMVIB_PETSC_CALL(MatGetInertia(factor_->factor.handle, &negative, nullptr, nullptr));
  seconds_numeric_ += since(started);
  ++factorisations_;
  return static_cast<std::int64_t>(negative);
}

}  // namespace jamvib
