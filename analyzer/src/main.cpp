// jamvib: the analyzer's command line. It parses arguments and calls the library;
// errors become one line on stderr and a non-zero exit.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/petsc_session.hpp"

namespace {

int run_info(const jamvib::PetscSession& session) {
  const jamvib::StackVersions versions = jamvib::stack_versions();
  if (session.rank() == 0) {
    nlohmann::json info = {{"jamvib", JAMVIB_VERSION},
                           {"petsc", versions.petsc},
                           {"slepc", versions.slepc},
                           {"mpi", versions.mpi},
                           {"mpi_ranks", session.size()},
                           {"blas_lapack", versions.blas}};
    std::cout << info.dump(2) << '\n';
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const jamvib::SplitCommandLine split = jamvib::split_petsc_options(argc, argv);

  CLI::App app{"jamvib: jamming, contact networks and vibrations of soft-disc packings from LAMMPS dumps.\n"
               "PETSc/SLEPc options (-eps_*, -st_*, -ksp_*, -log_view) pass straight through."};
  app.name("jamvib");
  app.set_version_flag("--version", std::string("jamvib ") + JAMVIB_VERSION);
  app.require_subcommand(1);
  CLI::App* info = app.add_subcommand("info", "print the versions of jamvib, PETSc, SLEPc, MPI and BLAS/LAPACK as JSON");

  std::vector<std::string> own_args(split.own.rbegin(), split.own.rend() - 1);
  try {
    app.parse(own_args);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  }

  std::vector<std::string> petsc_storage = split.petsc;
  std::vector<char*> petsc_argv;
  for (std::string& token : petsc_storage) petsc_argv.push_back(token.data());
  petsc_argv.push_back(nullptr);
  int petsc_argc = static_cast<int>(petsc_storage.size());
  char** petsc_argv_data = petsc_argv.data();
  try {
    jamvib::PetscSession session(&petsc_argc, &petsc_argv_data);
    if (*info) return run_info(session);
  } catch (const std::exception& error) {
    std::cerr << "jamvib: " << error.what() << '\n';
    return 1;
  }
  return 0;
}
