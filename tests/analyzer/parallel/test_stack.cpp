// The numerical stack this build links: LAPACK must be OpenBLAS (Debian's default
// alternative may be the reference BLAS, several times slower), through PETSc's link.
#include <gtest/gtest.h>

#include <string>

#include "jamvib/analyzer/parallel/petsc_session.hpp"

TEST(Stack, LapackIsOpenBlas) {
  const jamvib::StackVersions versions = jamvib::stack_versions();
  ASSERT_FALSE(versions.blas.empty()) << "no LAPACK (dsyev_) is loaded in this process";
  EXPECT_NE(versions.blas.find("openblas"), std::string::npos) << "LAPACK resolves to " << versions.blas;
  EXPECT_NE(versions.blas.find("OpenBLAS"), std::string::npos) << "openblas_get_config not found: " << versions.blas;
}

TEST(Stack, VersionsAreReported) {
  const jamvib::StackVersions versions = jamvib::stack_versions();
  EXPECT_NE(versions.petsc.find("Petsc Release Version"), std::string::npos) << versions.petsc;
  EXPECT_NE(versions.slepc.find("SLEPc Release Version"), std::string::npos) << versions.slepc;
}
