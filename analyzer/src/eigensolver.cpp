#include "jamvib/analyzer/eigensolver.hpp"

#include <slepceps.h>

#include <algorithm>
#include <chrono>
#include <numeric>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/petsc_session.hpp"

namespace jamvib {

namespace {

// Destroys a PETSc object on scope exit, also when a check throws.
template <typename Handle, PetscErrorCode (*Destroy)(Handle*)>
struct Owned {
  Handle handle = nullptr;
  ~Owned() {
    if (handle) Destroy(&handle);
  }
};

}  // namespace

double EigenSolution::max_relative_residual() const {
  return relative_residuals.empty() ? 0.0 : *std::max_element(relative_residuals.begin(), relative_residuals.end());
}

EigenSolution solve_lowest(Mat matrix, const LowestRequest& request) {
  const auto started = std::chrono::steady_clock::now();
  PetscInt rows = 0, columns = 0;
  jamvib_petsc_check(MatGetSize(matrix, &rows, &columns));
  if (rows != columns) throw UsageError("lowest eigenvalues: the matrix is not square");
  if (request.count < 1 || request.count > rows)
    throw UsageError("lowest eigenvalues: asked for " + std::to_string(request.count) + " eigenpairs of a " +
                     std::to_string(rows) + "x" + std::to_string(rows) + " matrix (need 1 <= count <= size)");
  if (!(request.tolerance > 0.0) || !(request.shift_fraction > 0.0))
    throw UsageError("lowest eigenvalues: tolerance and shift fraction must be positive");

  EigenSolution solution;
  solution.tolerance = request.tolerance;
  PetscReal norm = 0.0;
  jamvib_petsc_check(MatNorm(matrix, NORM_INFINITY, &norm));
  solution.matrix_norm = norm;
  if (norm == 0.0) {  // the zero matrix: every eigenvalue is 0, every vector exact
    solution.eigenvalues.assign(static_cast<size_t>(request.count), 0.0);
    solution.relative_residuals.assign(static_cast<size_t>(request.count), 0.0);
    solution.converged = request.count;
    return solution;
  }
  solution.target = -request.shift_fraction * norm;

  MPI_Comm comm = MPI_COMM_NULL;
  jamvib_petsc_check(PetscObjectGetComm(reinterpret_cast<PetscObject>(matrix), &comm));
  Owned<EPS, EPSDestroy> eps;
  jamvib_petsc_check(EPSCreate(comm, &eps.handle));
  jamvib_petsc_check(EPSSetOperators(eps.handle, matrix, nullptr));
  jamvib_petsc_check(EPSSetProblemType(eps.handle, EPS_HEP));
  jamvib_petsc_check(EPSSetWhichEigenpairs(eps.handle, EPS_TARGET_MAGNITUDE));
  jamvib_petsc_check(EPSSetTarget(eps.handle, solution.target));
  jamvib_petsc_check(EPSSetDimensions(eps.handle, request.count, PETSC_DEFAULT, PETSC_DEFAULT));
  jamvib_petsc_check(EPSSetTolerances(eps.handle, request.tolerance,
                                      request.max_iterations > 0 ? request.max_iterations : PETSC_DEFAULT));
  ST st = nullptr;
  KSP ksp = nullptr;
  PC pc = nullptr;
  jamvib_petsc_check(EPSGetST(eps.handle, &st));
  jamvib_petsc_check(STSetType(st, STSINVERT));
  jamvib_petsc_check(STGetKSP(st, &ksp));
  jamvib_petsc_check(KSPSetType(ksp, KSPPREONLY));
  jamvib_petsc_check(KSPGetPC(ksp, &pc));
  jamvib_petsc_check(PCSetType(pc, PCCHOLESKY));
  jamvib_petsc_check(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  if (!request.options_prefix.empty())
    jamvib_petsc_check(EPSSetOptionsPrefix(eps.handle, request.options_prefix.c_str()));
  jamvib_petsc_check(EPSSetFromOptions(eps.handle));
  jamvib_petsc_check(EPSSolve(eps.handle));

  PetscInt converged = 0, iterations = 0;
  jamvib_petsc_check(EPSGetConverged(eps.handle, &converged));
  jamvib_petsc_check(EPSGetIterationNumber(eps.handle, &iterations));
  solution.converged = static_cast<int>(converged);
  solution.iterations = static_cast<int>(iterations);

  Owned<Vec, VecDestroy> vector, product;
  jamvib_petsc_check(MatCreateVecs(matrix, &vector.handle, &product.handle));
  const PetscInt kept = std::min<PetscInt>(converged, request.count);
  std::vector<std::pair<double, double>> pairs;
  for (PetscInt i = 0; i < kept; ++i) {
    PetscScalar value = 0.0;
    jamvib_petsc_check(EPSGetEigenpair(eps.handle, i, &value, nullptr, vector.handle, nullptr));
    jamvib_petsc_check(MatMult(matrix, vector.handle, product.handle));
    jamvib_petsc_check(VecAXPY(product.handle, -value, vector.handle));
    PetscReal residual = 0.0, length = 0.0;
    jamvib_petsc_check(VecNorm(product.handle, NORM_2, &residual));
    jamvib_petsc_check(VecNorm(vector.handle, NORM_2, &length));
    pairs.emplace_back(PetscRealPart(value), residual / (norm * length));
  }
  std::sort(pairs.begin(), pairs.end());
  for (const auto& [value, residual] : pairs) {
    solution.eigenvalues.push_back(value);
    solution.relative_residuals.push_back(residual);
  }
  solution.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return solution;
}

}  // namespace jamvib
