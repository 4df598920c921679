// jamvib: the analyzer's command line. main() only wires the subcommands (src/cli/), starts
// MPI/PETSc/SLEPc and turns an error into one line on stderr and a non-zero exit.

#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "cli/subcommands.hpp"
#include "jamvib/analyzer/errors.hpp"

namespace {

// PETSc's own failure on a missing -options_file is a traceback from PetscInitialize:
// check the file first.
bool petsc_options_files_readable(const std::vector<std::string>& petsc) {
  for (std::size_t k = 0; k + 1 < petsc.size(); ++k)
    if (petsc[k] == "-options_file" && !std::ifstream(petsc[k + 1])) {
      std::cerr << "jamvib: -options_file " << petsc[k + 1] << ": cannot open the PETSc options file\n";
      return false;
    }
  return true;
}

// One line for an error. A library option out of range is said with the command line's
// flag; agreed errors and errors of the input or the options arise on every rank alike
// (every rank reads every frame): said once, by rank 0. Anything else is said where it arose.
bool arises_everywhere(const std::exception& error) {
  return dynamic_cast<const jamvib::CollectiveError*>(&error) || dynamic_cast<const jamvib::InputError*>(&error) ||
         dynamic_cast<const jamvib::UsageError*>(&error);
}

void report(const std::exception& error, int rank) {
  if (rank != 0 && arises_everywhere(error)) return;
  const auto* option = dynamic_cast<const jamvib::OptionError*>(&error);
  const auto* agreed = dynamic_cast<const jamvib::CollectiveError*>(&error);
  if (option)
    std::cerr << "jamvib: " << jamvib::cli::flag_of(option->option()) << ' ' << option->problem() << '\n';
  else if (agreed && !agreed->option().empty())
    std::cerr << "jamvib: " << agreed->prefix() << jamvib::cli::flag_of(agreed->option()) << ' ' << agreed->problem()
              << '\n';
  else
    std::cerr << "jamvib: " << error.what() << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  const jamvib::SplitCommandLine split = jamvib::split_petsc_options(argc, argv);

  CLI::App app{"jamvib: jamming, contact networks and vibrations of soft-disc packings from LAMMPS dumps.\n"
               "PETSc/SLEPc options (-eps_*, -st_*, -ksp_*, -log_view) pass straight through."};
  app.name("jamvib");
  app.set_version_flag("--version", std::string("jamvib ") + JAMVIB_VERSION);
  app.require_subcommand(1);
  const std::vector<jamvib::cli::Subcommand> subcommands{
      jamvib::cli::register_info(app), jamvib::cli::register_structure(app), jamvib::cli::register_chi(app),
      jamvib::cli::register_sq(app),   jamvib::cli::register_modes(app),     jamvib::cli::register_moduli(app),
      jamvib::cli::register_alpha(app), jamvib::cli::register_jamming(app), jamvib::cli::register_states(app),
      jamvib::cli::register_summary(app)};

  std::vector<std::string> own_args(split.own.rbegin(), split.own.rend() - 1);
  try {
    app.parse(own_args);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  }
  if (!petsc_options_files_readable(split.petsc)) return 1;

  std::vector<std::string> petsc_storage = split.petsc;
  std::vector<char*> petsc_argv;
  for (std::string& token : petsc_storage) petsc_argv.push_back(token.data());
  petsc_argv.push_back(nullptr);
  int petsc_argc = static_cast<int>(petsc_storage.size());
  char** petsc_argv_data = petsc_argv.data();
  int rank = 0;  // kept outside the session: MPI is finalized by the time an error is caught
  try {
    jamvib::PetscSession session(&petsc_argc, &petsc_argv_data);
    rank = session.rank();
    try {
      for (const auto& subcommand : subcommands)
        if (subcommand.app->parsed()) return subcommand.run(session);
    } catch (const std::exception& error) {
      // An error every rank has is said by rank 0 before any rank exits: a rank leaving
      // first with status 1 makes mpiexec kill the others, rank 0's line unwritten.
      report(error, rank);
      if (arises_everywhere(error)) {
        std::cerr.flush();
        MPI_Barrier(session.comm());
      }
      return 1;
    }
  } catch (const std::exception& error) {
    report(error, rank);
    return 1;
  }
  return 0;
}
