// SLEPc through jamvib's solver on a problem with a known spectrum: the Laplacian of a
// periodic chain of n unit springs, eigenvalues 4 sin²(πk/n), k = 0..n-1 (doublets for
// k and n-k, a single zero mode). Rows are distributed over the ranks of the run.
#include <gtest/gtest.h>
#include <petscmat.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "jamvib/analyzer/vibrations/eigensolver.hpp"
#include "jamvib/analyzer/parallel/petsc_session.hpp"

namespace {


Mat chain_laplacian(PetscInt n, double stiffness) {
  Mat matrix = nullptr;
  JAMVIB_PETSC_CALL(MatCreateAIJ(PETSC_COMM_WORLD, PETSC_DECIDE, PETSC_DECIDE, n, n, 3, nullptr, 2, nullptr, &matrix));
  PetscInt first = 0, last = 0;
  JAMVIB_PETSC_CALL(MatGetOwnershipRange(matrix, &first, &last));
  for (PetscInt row = first; row < last; ++row) {
    const PetscInt columns[3] = {(row + n - 1) % n, row, (row + 1) % n};
    const PetscScalar values[3] = {-stiffness, 2.0 * stiffness, -stiffness};
    JAMVIB_PETSC_CALL(MatSetValues(matrix, 1, &row, 3, columns, values, INSERT_VALUES));
  }
  JAMVIB_PETSC_CALL(MatAssemblyBegin(matrix, MAT_FINAL_ASSEMBLY));
  JAMVIB_PETSC_CALL(MatAssemblyEnd(matrix, MAT_FINAL_ASSEMBLY));
  JAMVIB_PETSC_CALL(MatSetOption(matrix, MAT_SYMMETRIC, PETSC_TRUE));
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
    request.settings.tolerance = 1e-12;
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

#include <Eigen/Dense>

#include <random>

#include "jamvib/analyzer/vibrations/dynamical_matrix.hpp"
#include "jamvib/core/structure/contact_order.hpp"
#include "jamvib/core/contacts/contact_search.hpp"
#include "jamvib/core/mechanics/hessian.hpp"
#include "packings.h"


// The distributed PETSc assembly has the spectrum of the dense matrix built from the same
// core blocks (rattler removal included). The unstressed matrix is positive semi-definite,
// so the lowest eigenvalues are well posed.
TEST_F(SlepcChain, DynamicalMatrixMatchesDenseAssembly) {
  // Spacing 1.96, radius 1, every coordinate moved by up to 1% of the spacing: rigid, with
  // only the two translations as zero modes.
  const jamvib::Frame frame = jamvib::testing::triangular_crystal(8, 1.96, 1.0, 0.0196, 21);
  jamvib::DynamicalMatrixOptions options;
  options.stressed = false;
  const jamvib::DynamicalMatrix dynamical(PETSC_COMM_WORLD, frame, options);

  // Dense reference from the core kernels alone.
  std::vector<jamvib::core::Vector<2>> x;
  for (const auto& p : frame.positions) x.emplace_back(p[0], p[1]);
  jamvib::core::Box<2> box;
  box.length = jamvib::core::Vector<2>(frame.box.length[0], frame.box.length[1]);
  box.periodic = {true, true};
  jamvib::core::ContactGraph<2> graph;
  jamvib::core::find_contacts(x, frame.radii, box, 0.0, graph);
  const std::vector<char> rattler = jamvib::core::rattler_mask(graph, 3);
  std::vector<int> row(frame.size(), -1);
  int rows = 0;
  for (std::size_t i = 0; i < frame.size(); ++i)
    if (!rattler[i]) row[i] = rows++;
  ASSERT_EQ(static_cast<int>(dynamical.particles().size()), rows);
  ASSERT_GT(rows, 20);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(2 * rows, 2 * rows);
  jamvib::core::for_each_block(graph, static_cast<const jamvib::core::ContactGraph<2>*>(nullptr), jamvib::core::ContactLaw::hooke(1.0), frame.radii, false, rattler,
                               [&](int i, int j, const jamvib::core::Block<2>& b) {
                                 dense.block<2, 2>(2 * row[i], 2 * row[j]) += b;
                               });
  PetscReal frobenius = 0.0;
  JAMVIB_PETSC_CALL(MatNorm(dynamical.matrix(), NORM_FROBENIUS, &frobenius));
  EXPECT_NEAR(frobenius, dense.norm(), 1e-12 * dense.norm());

  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(dense);
  jamvib::LowestRequest request;
  request.count = 12;
  request.settings.tolerance = 1e-12;
  const jamvib::EigenSolution solution = jamvib::solve_lowest(dynamical.matrix(), request);
  ASSERT_EQ(solution.eigenvalues.size(), 12u);
  const double scale = eigen.eigenvalues().maxCoeff();
  for (int k = 0; k < 12; ++k) EXPECT_NEAR(solution.eigenvalues[k], eigen.eigenvalues()[k], 1e-9 * scale) << "k = " << k;
  EXPECT_LT(solution.max_relative_residual(), 1e-10);
  // Two translations are exact zero modes of any periodic contact network.
  EXPECT_NEAR(solution.eigenvalues[0], 0.0, 1e-9 * scale);
  EXPECT_NEAR(solution.eigenvalues[1], 0.0, 1e-9 * scale);
}
