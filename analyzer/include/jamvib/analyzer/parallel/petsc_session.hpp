#pragma once
// Lifetime of MPI + PETSc + SLEPc for one process, and the error check for PETSc calls.
//
// Library code never prints: the session installs PETSc's "return" error handler, so a
// failing PETSc call hands its code back and JAMVIB_PETSC_CALL throws PetscFailure with
// PETSc's message. All solver knobs stay reachable through PETSc's options database
// (-eps_*, -st_*, -ksp_*, -log_view), which the session fills from the command line.

#include <petscsys.h>

#include <string>
#include <vector>

#include "jamvib/analyzer/parallel/petsc_handles.hpp"

namespace jamvib {

class PetscSession {
 public:
  // argc/argv may hold PETSc options; they are read into the options database.
  PetscSession(int* argc, char*** argv);
  ~PetscSession();
  PetscSession(const PetscSession&) = delete;
  PetscSession& operator=(const PetscSession&) = delete;

  MPI_Comm comm() const { return PETSC_COMM_WORLD; }
  int rank() const;
  int size() const;
};

// Versions of the numerical stack in this process, for JSON summaries.
struct StackVersions {
  std::string petsc;
  std::string slepc;
  std::string mpi;
  std::string blas;  // the shared object that provides LAPACK's dsyev_, and OpenBLAS's config
};
StackVersions stack_versions();

// Splits a command line into jamvib's own arguments and PETSc/SLEPc options database
// entries. A PETSc option is a single dash, a letter and at least one more character
// (-eps_tol, -st_type, -log_view); its value is the next token unless that token is
// itself an option (a negative number such as -0.5 is a value). argv[0] goes to both.
struct SplitCommandLine {
  std::vector<std::string> own;
  std::vector<std::string> petsc;
};
SplitCommandLine split_petsc_options(int argc, const char* const* argv);

}  // namespace jamvib
