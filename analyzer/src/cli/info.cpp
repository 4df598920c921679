// jamvib info: the versions of the numerical stack in this process.

#include <iostream>

#include "subcommands.hpp"

namespace jamvib::cli {

namespace {

int run_info(const PetscSession& session) {
  const StackVersions versions = stack_versions();
  if (session.rank() == 0) {
    const nlohmann::json info = {{"jamvib", JAMVIB_VERSION},   {"petsc", versions.petsc},
                                 {"slepc", versions.slepc},    {"mpi", versions.mpi},
                                 {"mpi_ranks", session.size()}, {"blas_lapack", versions.blas}};
    std::cout << info.dump(2) << '\n';
  }
  return 0;
}

}  // namespace

Subcommand register_info(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand("info", "print the versions of jamvib, PETSc, SLEPc, MPI and BLAS/LAPACK as JSON");
  return {app, run_info};
}

}  // namespace jamvib::cli
