// InertiaCounter when MUMPS runs out of working space, on 1 and 2 ranks. The matrix is the
// periodic L × L lattice Laplacian D (diagonal 4, four −1 per row; eigenvalues
// 4 − 2 cos(2πa/L) − 2 cos(2πb/L)), counted at shifts σ = 4 ∓ ε. MUMPS analyses D, whose
// diagonal dominates, and plans 1×1 pivots; D − σI has a diagonal of ±ε against off-diagonal
// entries of 1, so threshold pivoting (CNTL(1) = 0.01) rejects those pivots, and the delayed
// ones make the fronts outgrow the estimated space: INFOG(1) = −9 (Debian's MUMPS 5.5.1, one
// rank: at ε = 0.01 for margins ICNTL(14) ≤ 5 %, at ε = 0.001 up to 80 %; on two ranks the
// space needed varies a little from run to run with MUMPS's dynamic scheduling, and the
// margins these tests force fail every time).
// Counts are exact integers, compared exactly: every shift lies ≥ 0.001 from the spectrum,
// 10⁻⁴ of ‖D‖ = 8, while LDLᵀ's backward error is O(n ε_mach ‖D‖) ≈ 10⁻¹³ ‖D‖.
#include <gtest/gtest.h>
#include <petscmat.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/parallel/petsc_session.hpp"
#include "jamvib/analyzer/vibrations/eigensolver.hpp"
#include "petsc_environment.h"

namespace {

constexpr PetscInt kSide = 20;  // 400 rows
constexpr PetscInt kRows = kSide * kSide;

class Lattice {
 public:
  explicit Lattice(PetscInt side) {
    const PetscInt rows = side * side;
    JAMVIB_PETSC_CALL(MatCreateAIJ(PETSC_COMM_WORLD, PETSC_DECIDE, PETSC_DECIDE, rows, rows, 5, nullptr, 4, nullptr, &matrix_));
    PetscInt first = 0, last = 0;
    JAMVIB_PETSC_CALL(MatGetOwnershipRange(matrix_, &first, &last));
    for (PetscInt row = first; row < last; ++row) {
      const PetscInt i = row / side, j = row % side;
      const PetscInt columns[5] = {row, ((i + 1) % side) * side + j, ((i + side - 1) % side) * side + j,
                                   i * side + (j + 1) % side, i * side + (j + side - 1) % side};
      const PetscScalar values[5] = {4.0, -1.0, -1.0, -1.0, -1.0};
      JAMVIB_PETSC_CALL(MatSetValues(matrix_, 1, &row, 5, columns, values, INSERT_VALUES));
    }
    JAMVIB_PETSC_CALL(MatAssemblyBegin(matrix_, MAT_FINAL_ASSEMBLY));
    JAMVIB_PETSC_CALL(MatAssemblyEnd(matrix_, MAT_FINAL_ASSEMBLY));
    JAMVIB_PETSC_CALL(MatSetOption(matrix_, MAT_SYMMETRIC, PETSC_TRUE));
  }
  ~Lattice() { MatDestroy(&matrix_); }
  Lattice(const Lattice&) = delete;
  Lattice& operator=(const Lattice&) = delete;
  Mat get() const { return matrix_; }

 private:
  Mat matrix_ = nullptr;
};

// The closed-form count of eigenvalues below `shift`, and the shift's distance to the
// spectrum (for the margin the exact comparison needs).
std::int64_t exact_below(PetscInt side, double shift, double* distance) {
  std::int64_t count = 0;
  *distance = HUGE_VAL;
  for (PetscInt a = 0; a < side; ++a)
    for (PetscInt b = 0; b < side; ++b) {
      const double value = 4.0 - 2.0 * std::cos(2.0 * M_PI * a / side) - 2.0 * std::cos(2.0 * M_PI * b / side);
      count += value < shift;
      *distance = std::min(*distance, std::abs(value - shift));
    }
  return count;
}

// Shifts on both sides of the diagonal, and away from it (where no pivot is delayed).
const std::vector<double> kShifts = {4.0 - 0.01, 4.0 + 0.01, 1.0, 4.0 - 0.001, 4.0 + 0.001, 6.5};

std::vector<std::int64_t> counts(jamvib::InertiaCounter& counter, const std::vector<double>& shifts) {
  std::vector<std::int64_t> result;
  for (double shift : shifts) result.push_back(counter.below(shift));
  return result;
}

// Every count against the closed form.
void expect_exact(const std::vector<std::int64_t>& found, const std::vector<double>& shifts) {
  ASSERT_EQ(found.size(), shifts.size());
  for (std::size_t k = 0; k < shifts.size(); ++k) {
    double distance = 0.0;
    EXPECT_EQ(found[k], exact_below(kSide, shifts[k], &distance)) << "shift " << shifts[k];
  }
}

// An option in PETSc's database for the length of one test, as a user would pass it.
class OptionScope {
 public:
  OptionScope(const char* name, const char* value) : name_(name) {
    JAMVIB_PETSC_CALL(PetscOptionsSetValue(nullptr, name, value));
  }
  ~OptionScope() { PetscOptionsClearValue(nullptr, name_.c_str()); }
  OptionScope(const OptionScope&) = delete;
  OptionScope& operator=(const OptionScope&) = delete;

 private:
  std::string name_;
};

std::string message_of(jamvib::InertiaCounter& counter, double shift) {
  try {
    counter.below(shift);
  } catch (const jamvib::NumericalError& error) {
    return error.what();
  }
  return "";
}

}  // namespace

TEST(MumpsWorkspace, TheShiftsAreWellPosed) {
  for (double shift : kShifts) {
    double distance = 0.0;
    exact_below(kSide, shift, &distance);
    EXPECT_GE(distance, 0.99e-3) << "shift " << shift;
  }
}

// A margin forced far too small at the start: the counter analyses again until the
// factorisations succeed, and every count equals the closed form and the counts of a
// counter with MUMPS's default margin.
TEST(MumpsWorkspace, TooSmallAMarginIsAnalysedAgainAndCountsExactly) {
  const Lattice lattice(kSide);
  const std::vector<double> shifts = {4.0 - 0.01, 4.0 + 0.01, 1.0, 6.5};
  // (On one rank the default 20 % suffices here; on two, MUMPS's dynamic scheduling makes
  // the space delayed pivots need vary from run to run, and it sometimes retries at 40 %.)
  jamvib::InertiaCounter standard(lattice.get());
  const std::vector<std::int64_t> reference = counts(standard, shifts);

  jamvib::InertiaSettings settings;
  settings.workspace_percent = 1;
  jamvib::InertiaCounter forced(lattice.get(), settings);
  const std::vector<std::int64_t> retried = counts(forced, shifts);
  EXPECT_GT(forced.reanalyses(), 0) << "a 1 % margin did not fail: the retry path did not run";
  EXPECT_GT(forced.workspace_percent(), 1);
  EXPECT_EQ(forced.factorisations(), static_cast<int>(shifts.size()));
  EXPECT_EQ(retried, reference);
  expect_exact(retried, shifts);
}

// Delayed pivots that outgrow even MUMPS's default margin (σ = 4 ∓ 0.001): the default
// counter recovers by itself, with the doubling (20, 40, 80, 160 %).
TEST(MumpsWorkspace, DelayedPivotsBeyondTheDefaultMarginAreRecovered) {
  const Lattice lattice(kSide);
  jamvib::InertiaCounter counter(lattice.get());
  expect_exact(counts(counter, kShifts), kShifts);
  EXPECT_GT(counter.reanalyses(), 0);
  EXPECT_GT(counter.workspace_percent(), 20);
}

// At the cap the failure is an error naming INFOG(1) and the option that gives more.
TEST(MumpsWorkspace, TheCapIsAClearError) {
  const Lattice lattice(kSide);
  jamvib::InertiaSettings settings;
  settings.max_workspace_percent = 40;
  jamvib::InertiaCounter counter(lattice.get(), settings);
  const std::string message = message_of(counter, 4.0 - 0.001);
  EXPECT_NE(message.find("INFOG(1) = -9"), std::string::npos) << message;
  EXPECT_NE(message.find("ICNTL(14) = 40 %"), std::string::npos) << message;
  EXPECT_NE(message.find("-mat_mumps_icntl_14"), std::string::npos) << message;
  EXPECT_EQ(counter.reanalyses(), 1);  // 20 %, then 40 %
}

// A margin the user gave (-mat_mumps_icntl_14) is the user's: kept as it is, and a
// factorisation that outgrows it is an error naming the option, after one attempt (not
// analyses that could not change it).
TEST(MumpsWorkspace, TheUsersMarginIsKeptAndNamed) {
  const Lattice lattice(kSide);
  {
    const OptionScope option("-mat_mumps_icntl_14", "5");
    jamvib::InertiaCounter counter(lattice.get());
    EXPECT_EQ(counter.workspace_percent(), 5);
    const std::string message = message_of(counter, 4.0 - 0.01);
    EXPECT_NE(message.find("INFOG(1) = -9"), std::string::npos) << message;
    EXPECT_NE(message.find("ICNTL(14) = 5 % given by -mat_mumps_icntl_14"), std::string::npos) << message;
    EXPECT_EQ(counter.reanalyses(), 0);
  }
  {
    const OptionScope option("-mat_mumps_icntl_14", "200");
    jamvib::InertiaCounter counter(lattice.get());
    expect_exact(counts(counter, kShifts), kShifts);
    EXPECT_EQ(counter.reanalyses(), 0);
    EXPECT_EQ(counter.workspace_percent(), 200);
  }
}

// The user's memory bound ICNTL(23), too small for the factorisation (1 MB for a 10⁴-row
// lattice, whose in-core factorisation needs INFOG(16) ≈ 7 MB): INFOG(1) = -19, named with
// the option, and not answered by doubling ICNTL(14) (with ICNTL(23) set, MUMPS shares out
// the bound, so a larger ICNTL(14) gives S no more room).
TEST(MumpsWorkspace, TheUsersMemoryBoundIsNamed) {
  const Lattice lattice(100);
  const OptionScope option("-mat_mumps_icntl_23", "1");
  jamvib::InertiaCounter counter(lattice.get());
  const std::string message = message_of(counter, 1.0);
  EXPECT_NE(message.find("INFOG(1) = -19"), std::string::npos) << message;
  EXPECT_NE(message.find("ICNTL(23) = 1 MB per process given by -mat_mumps_icntl_23"), std::string::npos) << message;
  EXPECT_EQ(counter.reanalyses(), 0);
}

TEST(MumpsWorkspace, RefusesANegativeMargin) {
  const Lattice lattice(4);
  jamvib::InertiaSettings settings;
  settings.workspace_percent = -1;
  EXPECT_THROW(jamvib::InertiaCounter(lattice.get(), settings), jamvib::UsageError);
}
