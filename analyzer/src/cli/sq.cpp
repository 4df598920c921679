// jamvib sq: the partial structure factors of one frame ([PGS] Sec. III).

#include <iostream>
#include <memory>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/io/output.hpp"
#include "jamvib/analyzer/io/tables.hpp"
#include "jamvib/analyzer/parallel/petsc_handles.hpp"
#include "jamvib/analyzer/structure/structure_factor.hpp"
#include "subcommands.hpp"

namespace jamvib::cli {

namespace {

struct SqCommand {
  std::vector<std::string> dumps;
  std::string output;
  long long step = -1;
  int dimension = 0;
  StructureFactorOptions options;
  bool quiet = false, progress = false;
};

int run_sq(const PetscSession& session, const SqCommand& command) {
  check_species(command.options.species);
  const Stopwatch started;
  FrameStream stream(command.dumps, ReadOptions{command.dimension, {}});
  check_output_paths({command.output, with_extension(command.output, ".json")}, stream.files());
  const Frame frame = require_frame(stream, command.step, "frame");
  require_periodic(frame, "S(q) on the reciprocal lattice of the box");
  if (session.rank() != 0) return 0;
  const StructureFactorResult s = analyse_structure_factor(frame, command.options);
  if (s.q_max_lowered_from > 0.0)
    std::cerr << "jamvib: sq: q_max lowered from " << s.q_max_lowered_from << " to " << s.q_max << " (1/length) for "
              << frame.size() << " particles: the default range costs at most " << kDefaultStructureFactorWork
              << " multiply-adds; give --qmax for more\n";
  write_file_atomically(command.output, structure_factor_csv(s.bins));
  const nlohmann::json summary = {
      {"command", "sq"}, {"input", frame.source}, {"timestep", frame.timestep}, {"particles", frame.size()},
      {"phi", frame.packing_fraction()}, {"q_max", s.q_max},
      {"q_max_lowered_from", s.q_max_lowered_from > 0.0 ? nlohmann::json(s.q_max_lowered_from) : nlohmann::json(nullptr)},
      {"bin_width", s.bin_width},
      {"normalisation", "1/N; S = S_LL + S_SS + 2 S_mix"}, {"seconds", started.seconds()},
      {"units", csv_units(structure_factor_columns())}};
  write_file_atomically(with_extension(command.output, ".json"), summary.dump(2) + "\n");
  return 0;
}

}  // namespace

Subcommand register_sq(CLI::App& parent) {
  auto command = std::make_shared<SqCommand>();
  CLI::App* app =
      parent.add_subcommand("sq", "partial structure factors S_LL, S_SS, S_mix and S(q) of one frame ([PGS] Sec. III)");
  app->add_option("dumps", command->dumps, "LAMMPS text dumps (plain or .gz, globs allowed)")->required();
  app->add_option("-o,--output", command->output, "CSV table to write (one row per |q| bin)")->required();
  app->add_option("--step", command->step, "timestep of the frame (default: the first)");
  app->add_option("--qmax", command->options.q_max,
                  "largest |q| (1/length; default " + default_text(kDefaultQMaxTimesRadius) +
                      "/r_L, r_L the largest radius, lowered for a large frame to what " +
                      default_text(kDefaultStructureFactorWork) + " multiply-adds allow)")
      ->check(kPositive);
  app->add_option("--dq", command->options.bin_width,
                  "width of the |q| bins (1/length; default " + default_text(kDefaultBinWidthTimesRadius) + "/r_L)")
      ->check(kPositive);
  add_dimension_option(*app, command->dimension);
  add_species_options(*app, command->options.species);
  add_progress_options(*app, command->quiet, command->progress, /*none=*/true);
  return {app, [command](const PetscSession& session) { return run_sq(session, *command); }};
}

}  // namespace jamvib::cli
