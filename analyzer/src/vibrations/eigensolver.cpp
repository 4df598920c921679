#include "jamvib/analyzer/vibrations/eigensolver.hpp"

// The sparse solvers: shift-and-invert Krylov–Schur (near, lowest), spectrum slicing
// (window) and inertia counts, all on MUMPS (or CHOLMOD) factorisations.

#include <slepceps.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <string>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/parallel/interruption.hpp"
#include "jamvib/analyzer/parallel/petsc_handles.hpp"
#include "matrix_queries.hpp"

namespace jamvib {

using detail::communicator;
using detail::infinity_norm;
using detail::square_size;

namespace {

// ‖A v − λ v‖ / (‖A‖_∞ ‖v‖).
double relative_residual(Mat matrix, Vec vector, double value, double norm) {
  VecHandle product;
  JAMVIB_PETSC_CALL(VecDuplicate(vector, product.out()));
  JAMVIB_PETSC_CALL(MatMult(matrix, vector, product.get()));
  JAMVIB_PETSC_CALL(VecAXPY(product.get(), -value, vector));
  PetscReal residual = 0.0, length = 0.0;
  JAMVIB_PETSC_CALL(VecNorm(product.get(), NORM_2, &residual));
  JAMVIB_PETSC_CALL(VecNorm(vector, NORM_2, &length));
  return norm > 0.0 ? residual / (norm * length) : 0.0;
}

// The whole vector on rank 0 (empty elsewhere).
std::vector<double> gather_on_zero(Vec vector) {
  ScatterHandle scatter;
  VecHandle whole;
  JAMVIB_PETSC_CALL(VecScatterCreateToZero(vector, scatter.out(), whole.out()));
  JAMVIB_PETSC_CALL(VecScatterBegin(scatter.get(), vector, whole.get(), INSERT_VALUES, SCATTER_FORWARD));
  JAMVIB_PETSC_CALL(VecScatterEnd(scatter.get(), vector, whole.get(), INSERT_VALUES, SCATTER_FORWARD));
  PetscInt length = 0;
  JAMVIB_PETSC_CALL(VecGetLocalSize(whole.get(), &length));
  const PetscScalar* data = nullptr;
  JAMVIB_PETSC_CALL(VecGetArrayRead(whole.get(), &data));
  std::vector<double> result(data, data + length);
  JAMVIB_PETSC_CALL(VecRestoreArrayRead(whole.get(), &data));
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
  std::vector<VecHandle> vectors(static_cast<std::size_t>(kept));
  std::vector<double> values(static_cast<std::size_t>(kept));
  for (PetscInt i = 0; i < kept; ++i) {
    JAMVIB_PETSC_CALL(MatCreateVecs(matrix, vectors[i].out(), nullptr));
    PetscScalar value = 0.0;
    JAMVIB_PETSC_CALL(EPSGetEigenpair(eps, i, &value, nullptr, vectors[i].get(), nullptr));
    JAMVIB_PETSC_CALL(VecNormalize(vectors[i].get(), nullptr));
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
    solution.relative_residuals.push_back(relative_residual(matrix, vectors[k].get(), values[k], solution.matrix_norm));
    handles.push_back(vectors[k].get());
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

}  // namespace

double EigenSolution::max_relative_residual() const {
  return relative_residuals.empty() ? 0.0 : *std::max_element(relative_residuals.begin(), relative_residuals.end());
}

EigenSolution solve_near(Mat matrix, const NearRequest& request) {
  const Stopwatch started;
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
    solution.seconds = started.seconds();
    return solution;
  }

  EpsHandle eps;
  JAMVIB_PETSC_CALL(EPSCreate(communicator(matrix), eps.out()));
  JAMVIB_PETSC_CALL(EPSSetOperators(eps.get(), matrix, nullptr));
  JAMVIB_PETSC_CALL(EPSSetProblemType(eps.get(), EPS_HEP));
  JAMVIB_PETSC_CALL(EPSSetWhichEigenpairs(eps.get(), EPS_TARGET_MAGNITUDE));
  JAMVIB_PETSC_CALL(EPSSetTarget(eps.get(), request.target));
  JAMVIB_PETSC_CALL(EPSSetDimensions(eps.get(), request.count, PETSC_DEFAULT, PETSC_DEFAULT));
  JAMVIB_PETSC_CALL(EPSSetTolerances(eps.get(), request.settings.tolerance,
                                      request.settings.max_iterations > 0 ? request.settings.max_iterations : PETSC_DEFAULT));
  if (deflated > 0) {
    std::vector<Vec> space = request.deflation;
    JAMVIB_PETSC_CALL(EPSSetDeflationSpace(eps.get(), deflated, space.data()));
  }
  configure_shift_invert(eps.get(), request.positive_definite);
  if (!request.settings.options_prefix.empty())
    JAMVIB_PETSC_CALL(EPSSetOptionsPrefix(eps.get(), request.settings.options_prefix.c_str()));
  JAMVIB_PETSC_CALL(EPSSetFromOptions(eps.get()));
  {
    const LogStageScope stage(LogStage::Eigensolve);
    const LogEventScope event(LogEvent::EpsSolve);
    solve_interruptibly(eps.get());
  }
  collect_pairs(eps.get(), matrix, request.count, request.settings.vectors, solution);
  solution.seconds = started.seconds();
  return solution;
}

EigenSolution solve_lowest(Mat matrix, const LowestRequest& request) {
  if (!(request.shift_fraction > 0.0)) throw UsageError("lowest eigenvalues: the shift fraction must be positive");
  NearRequest near;
  near.count = request.count;
  near.target = lowest_shift(infinity_norm(matrix), request.shift_fraction);
  near.deflation = request.deflation;
  near.settings = request.settings;
  EigenSolution solution = solve_near(matrix, near);
  solution.method = "lowest";
  return solution;
}

EigenSolution solve_window(Mat matrix, double lower, double upper, const SolverSettings& settings) {
  const Stopwatch started;
  square_size(matrix, "eigenvalues in a window");
  if (!(lower < upper) || !std::isfinite(lower) || !std::isfinite(upper))
    throw UsageError("eigenvalues in a window: need a finite window with lower < upper");
  if (!(settings.tolerance > 0.0)) throw UsageError("eigenvalues: the tolerance must be positive");
  EigenSolution solution;
  solution.method = "window";
  solution.tolerance = settings.tolerance;
  solution.matrix_norm = infinity_norm(matrix);

  EpsHandle eps;
  JAMVIB_PETSC_CALL(EPSCreate(communicator(matrix), eps.out()));
  JAMVIB_PETSC_CALL(EPSSetOperators(eps.get(), matrix, nullptr));
  JAMVIB_PETSC_CALL(EPSSetProblemType(eps.get(), EPS_HEP));
  JAMVIB_PETSC_CALL(EPSSetType(eps.get(), EPSKRYLOVSCHUR));
  JAMVIB_PETSC_CALL(EPSSetWhichEigenpairs(eps.get(), EPS_ALL));
  JAMVIB_PETSC_CALL(EPSSetInterval(eps.get(), lower, upper));
  JAMVIB_PETSC_CALL(EPSSetTolerances(eps.get(), settings.tolerance,
                                      settings.max_iterations > 0 ? settings.max_iterations : PETSC_DEFAULT));
  configure_shift_invert(eps.get());
  if (!settings.options_prefix.empty())
    JAMVIB_PETSC_CALL(EPSSetOptionsPrefix(eps.get(), settings.options_prefix.c_str()));
  // Slicing counts eigenvalues by MUMPS inertia: over several ranks that needs ICNTL(13) = 1
  // (no ScaLAPACK on the root front). SLEPc 3.18 creates that factor inside EPSSetUp, in a
  // child EPS of the slicing run, so MatMumpsSetIcntl has no factor to reach beforehand
  // (EPSKrylovSchurGetKSP + PCFactorGetMatrix as in ex25 makes EPSSolve fail with "Invalid
  // argument" on 2 ranks); it goes through the options database under the solver's prefix,
  // unless the user set it. InertiaCounter, which owns its factor, sets it through the API.
  // (Null-pivot detection, ICNTL(24), is left off: it perturbs the factor and costs
  // accuracy, and a shift landing on an eigenvalue to rounding has probability zero.)
  const std::string icntl_13 = "-" + settings.options_prefix + "st_mat_mumps_icntl_13";
  PetscBool set = PETSC_FALSE;
  JAMVIB_PETSC_CALL(PetscOptionsHasName(nullptr, nullptr, icntl_13.c_str(), &set));
  if (!set) JAMVIB_PETSC_CALL(PetscOptionsSetValue(nullptr, icntl_13.c_str(), "1"));
  JAMVIB_PETSC_CALL(EPSSetFromOptions(eps.get()));
  {
    const LogStageScope stage(LogStage::Eigensolve);
    const LogEventScope event(LogEvent::EpsSolve);
    solve_interruptibly(eps.get());
  }
  collect_pairs(eps.get(), matrix, 0, settings.vectors, solution);
  solution.seconds = started.seconds();
  return solution;
}

struct InertiaCounter::Factor {
  MatHandle shifted, factor;
  MatFactorInfo info;
};

InertiaCounter::InertiaCounter(Mat matrix, const InertiaSettings& settings)
    : matrix_(matrix), factor_(std::make_unique<Factor>()), settings_(settings),
      requested_percent_(settings.workspace_percent) {
  square_size(matrix, "eigenvalue counts");
  if (settings.workspace_percent < 0 || settings.max_workspace_percent < 1)
    throw UsageError("eigenvalue counts: the MUMPS working space margin (ICNTL(14), percent) must be >= 0 and its cap >= 1, got " +
                     std::to_string(settings.workspace_percent) + " and " + std::to_string(settings.max_workspace_percent));
  JAMVIB_PETSC_CALL(MatDuplicate(matrix, MAT_COPY_VALUES, factor_->shifted.out()));
  analyse();
}

// MUMPS's analysis (the ordering and the symbolic factor) of a fresh factor, with the
// working space margin `requested_percent_` (ICNTL(14)); then what MUMPS took, since the
// options database overrides values set through the API.
void InertiaCounter::analyse() {
  const Stopwatch started;
  const LogStageScope stage(LogStage::Counts);
  const LogEventScope event(LogEvent::MumpsAnalysis);
  factor_->factor.reset();
  IsHandle row_order, column_order;
  JAMVIB_PETSC_CALL(MatGetFactor(factor_->shifted.get(), MATSOLVERMUMPS, MAT_FACTOR_CHOLESKY, factor_->factor.out()));
  const char* prefix = nullptr;
  JAMVIB_PETSC_CALL(MatGetOptionsPrefix(factor_->factor.get(), &prefix));
  options_prefix_ = prefix ? prefix : "";
  PetscBool margin_given = PETSC_FALSE;
  JAMVIB_PETSC_CALL(PetscOptionsHasName(nullptr, prefix, "-mat_mumps_icntl_14", &margin_given));
  // The inertia of a factorisation spread over ranks is only exact without ScaLAPACK on
  // the root front (MUMPS ICNTL(13) = 1).
  JAMVIB_PETSC_CALL(MatMumpsSetIcntl(factor_->factor.get(), 13, 1));
  if (requested_percent_ > 0) JAMVIB_PETSC_CALL(MatMumpsSetIcntl(factor_->factor.get(), 14, requested_percent_));
  JAMVIB_PETSC_CALL(MatFactorInfoInitialize(&factor_->info));
  JAMVIB_PETSC_CALL(MatGetOrdering(factor_->shifted.get(), MATORDERINGNATURAL, row_order.out(), column_order.out()));
  JAMVIB_PETSC_CALL(
      MatCholeskyFactorSymbolic(factor_->factor.get(), factor_->shifted.get(), row_order.get(), &factor_->info));
  PetscInt margin = 0, memory = 0;
  JAMVIB_PETSC_CALL(MatMumpsGetIcntl(factor_->factor.get(), 14, &margin));
  JAMVIB_PETSC_CALL(MatMumpsGetIcntl(factor_->factor.get(), 23, &memory));
  margin_ = static_cast<int>(margin);
  memory_megabytes_ = static_cast<int>(memory);
  margin_from_options_ = margin_given || (requested_percent_ > 0 && margin_ != requested_percent_);
  seconds_symbolic_ += started.seconds();
}

std::string InertiaCounter::option(int icntl) const {
  return "-" + options_prefix_ + "mat_mumps_icntl_" + std::to_string(icntl);
}

InertiaCounter::~InertiaCounter() = default;

std::int64_t InertiaCounter::below(double shift) {
  if (!std::isfinite(shift)) throw UsageError("eigenvalue counts: a shift is not finite");
  throw_if_interrupted(communicator(matrix_), "before a factorisation of the eigenvalue counts");
  const Stopwatch started;
  const LogStageScope stage(LogStage::Counts);
  JAMVIB_PETSC_CALL(MatCopy(matrix_, factor_->shifted.get(), SAME_NONZERO_PATTERN));
  JAMVIB_PETSC_CALL(MatShift(factor_->shifted.get(), -shift));
  // A failed MUMPS factorisation is not a PETSc error: PETSc records it on the factor, and
  // its inertia would be the previous shift's (MUMPS skips every later factorisation of a
  // factor whose INFOG(1) < 0). Out of working space (InertiaSettings) the analysis is
  // redone with twice the margin; with the user's margin, or under the user's memory bound
  // ICNTL(23) (-19, or -9 which the MUMPS guide then says to answer with a larger ICNTL(23)),
  // and at the cap, it is a NumericalError naming INFOG(1) and the option; any other failure
  // is a NumericalError naming MUMPS's code.
  for (;;) {
    {
      const LogEventScope event(LogEvent::MumpsFactorisation);
      JAMVIB_PETSC_CALL(MatCholeskyFactorNumeric(factor_->factor.get(), factor_->shifted.get(), &factor_->info));
    }
    MatFactorError failed = MAT_FACTOR_NOERROR;
    JAMVIB_PETSC_CALL(MatFactorGetError(factor_->factor.get(), &failed));
    if (failed == MAT_FACTOR_NOERROR) break;
    PetscInt code = 0, detail = 0;
    JAMVIB_PETSC_CALL(MatMumpsGetInfog(factor_->factor.get(), 1, &code));
    JAMVIB_PETSC_CALL(MatMumpsGetInfog(factor_->factor.get(), 2, &detail));
    const std::string failure = "eigenvalue counts: the MUMPS factorisation of D - sigma I at sigma = " +
                                std::to_string(shift) + " failed (INFOG(1) = " + std::to_string(code) +
                                ", INFOG(2) = " + std::to_string(detail) + ")";
    const std::string margin = "ICNTL(14) = " + std::to_string(margin_) + " %";
    const bool workspace = code == -8 || code == -9 || code == -14 || code == -15 || code == -17 || code == -20;
    if (code == -19 || (workspace && memory_megabytes_ > 0))
      throw NumericalError(failure + ": out of the working memory ICNTL(23) = " + std::to_string(memory_megabytes_) +
                           " MB per process given by " + option(23) + "; raise it, or leave it unset");
    if (!workspace) throw NumericalError(failure + " with the working space margin " + margin);
    if (margin_from_options_)
      throw NumericalError(failure + ": out of working space with the margin " + margin + " given by " + option(14) +
                           "; raise it, or leave it unset for jamvib to double it as needed up to " +
                           std::to_string(settings_.max_workspace_percent) + " %");
    if (margin_ >= settings_.max_workspace_percent)
      throw NumericalError(failure + ": out of working space at the largest margin tried, " + margin + "; " +
                           option(14) + " PERCENT gives a larger one");
    requested_percent_ = std::min(std::max(2 * margin_, 1), settings_.max_workspace_percent);
    ++reanalyses_;
    analyse();
  }
  // Only the negative pivots: zero pivots would need MUMPS's null-pivot detection
  // (ICNTL(24)), which perturbs the factorisation; a shift is never an eigenvalue here.
  PetscInt negative = 0;
  {
    const LogEventScope event(LogEvent::Inertia);
    JAMVIB_PETSC_CALL(MatGetInertia(factor_->factor.get(), &negative, nullptr, nullptr));
  }
  seconds_numeric_ += started.seconds();
  ++factorisations_;
  return static_cast<std::int64_t>(negative);
}

}  // namespace jamvib
