#pragma once
// One PETSc/SLEPc session for a whole MPI test executable (the MPI main initialises MPI;
// PETSc must not be initialised twice), opened before the first test and closed after the
// last. Include in exactly one file of the executable.
#include <gtest/gtest.h>

#include "jamvib/analyzer/parallel/petsc_session.hpp"

namespace jamvib::testing {

class PetscEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    static int argc = 1;
    static char name[] = "jamvib-test";
    static char* argv_storage[] = {name, nullptr};
    static char** argv = argv_storage;
    session_ = new PetscSession(&argc, &argv);
  }
  void TearDown() override { delete session_; }

 private:
  PetscSession* session_ = nullptr;
};

inline ::testing::Environment* const petsc_environment = ::testing::AddGlobalTestEnvironment(new PetscEnvironment);

}  // namespace jamvib::testing
