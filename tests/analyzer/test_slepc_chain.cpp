// SLEPc through jamvib's solver on a problem with a known spectrum: the Laplacian of a
// periodic chain of n unit springs, eigenvalues 4 sin²(πk/n), k = 0..n-1 (doublets for
// k and n-k, a single zero mode). Rows are distributed over the ranks of the run.
#include <gtest/gtest.h>
#include <petscmat.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "jamvib/analyzer/eigensolver.hpp"
#include "jamvib/analyzer/petsc_session.hpp"

namespace {


Mat chain_laplacian(PetscInt n, double stiffness) {
  Mat matrix = nullptr;
  jamvib_petsc_check(MatCreateAIJ(PETSC_COMM_WORLD, PETSC_DECIDE, PETSC_DECIDE, n, n, 3, nullptr, 2, nullptr, &matrix));
  PetscInt first = 0, last = 0;
  jamvib_petsc_check(MatGetOwnershipRange(matrix, &first, &last));
  for (PetscInt row = first; row < last; ++row) {
    const PetscInt columns[3] = {(row + n - 1) % n, row, (row + 1) % n};
    const PetscScalar values[3] = {-stiffness, 2.0 * stiffness, -stiffness};
    jamvib_petsc_check(MatSetValues(matrix, 1, &row, 3, columns, values, INSERT_VALUES));
  }
  jamvib_petsc_check(MatAssemblyBegin(matrix, MAT_FINAL_ASSEMBLY));
  jamvib_petsc_check(MatAssemblyEnd(matrix, MAT_FINAL_ASSEMBLY));
  jamvib_petsc_check(MatSetOption(matrix, MAT_SYMMETRIC, PETSC_TRUE));
  return matrix;
}

std::vector<double> exact_lowest(PetscInt n, int count, double stiffness) {
  std::vector<double> all;
  for (PetscInt k = 0; k < n; ++k) all.push_back(4.0 * stiffness * std::pow(std::sin(M_PI * k / n), 2));
  std::sort(all.begin(), all.end());
  all.resize(static_cast<size_t>(count));
  return all;
}

}  // namespace

class SlepcChain : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    static int argc = 1;
    static char name[] = "test_analyzer_mpi";
    static char* argv_storage[] = {name, nullptr};
    static char** argv = argv_storage;
    session = new jamvib::PetscSession(&argc, &argv);
  }
  static void TearDownTestSuite() {
    delete session;
    session = nullptr;
  }
  static jamvib::PetscSession* session;
};
jamvib::PetscSession* SlepcChain::session = nullptr;

// Eigenvalues to 1e-10 relative to the spectrum's scale 4k, for any stiffness: the
// shift is scaled by ‖A‖, so the same request works from 1e-6 to 1e9.
TEST_F(SlepcChain, LowestEigenvaluesMatchClosedForm) {
  const PetscInt n = 60;
  const int count = 13;
  for (double stiffness : {1.0, 1e-6, 1e9}) {
    Mat matrix = chain_laplacian(n, stiffness);
    jamvib::LowestRequest request;
    request.count = count;
    request.tolerance = 1e-12;
    const jamvib::EigenSolution solution = jamvib::solve_lowest(matrix, request);
    MatDestroy(&matrix);
    ASSERT_GE(solution.converged, count);
    ASSERT_EQ(solution.eigenvalues.size(), static_cast<size_t>(count));
    const std::vector<double> exact = exact_lowest(n, count, stiffness);
    for (int i = 0; i < count; ++i)
      EXPECT_NEAR(solution.eigenvalues[i], exact[i], 1e-10 * 4.0 * stiffness) << "k = " << i << ", stiffness " << stiffness;
    EXPECT_LT(solution.max_relative_residual(), 1e-10);
    EXPECT_NEAR(solution.matrix_norm, 4.0 * stiffness, 1e-14 * 4.0 * stiffness);
    EXPECT_LT(solution.target, 0.0);
  }
}

TEST_F(SlepcChain, RejectsImpossibleRequest) {
  Mat matrix = chain_laplacian(8, 1.0);
  jamvib::LowestRequest request;
  request.count = 9;
  EXPECT_THROW(jamvib::solve_lowest(matrix, request), jamvib::UsageError);
  request.count = 0;
  EXPECT_THROW(jamvib::solve_lowest(matrix, request), jamvib::UsageError);
  MatDestroy(&matrix);
}
