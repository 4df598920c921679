// jamvib moduli: the linear elastic constants of every frame (mechanics/moduli.hpp) —
// the Voigt tensor, B and G with their affine and nonaffine parts — every frame over all
// ranks (one distributed factorisation) or one frame per rank.

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include "jamvib/analyzer/cycle/jamming.hpp"
#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/io/frames_over_ranks.hpp"
#include "jamvib/analyzer/io/output.hpp"
#include "jamvib/analyzer/io/tables.hpp"
#include "jamvib/analyzer/mechanics/moduli.hpp"
#include "jamvib/analyzer/parallel/petsc_handles.hpp"
#include "subcommands.hpp"

namespace jamvib::cli {

namespace {

struct ModuliCommand {
  std::vector<std::string> dumps;
  std::string output;
  std::string summary;
  std::vector<long long> steps;
  std::string distribute = "matrix";
  std::string jamming;  // a `jamvib jamming` summary: fit B, G against the distance from its densities
  int dimension = 0;
  ContactOptions contacts;
  bool quiet = false, progress = false;
  ModuliOptions options;
};

int run_moduli(const PetscSession& session, ModuliCommand& command) {
  const Stopwatch started;
  command.options.contacts = contact_model(command.contacts);
  check_moduli_options(command.options);
  const SolveLayout layout = solve_layout(session, command.distribute);
  const bool by_frames = layout.by_frames, writer = layout.writer;
  const FrameDistribution& distribution = layout.distribution;
  const MPI_Comm solve_comm = layout.solve_comm;
  FrameStream stream(command.dumps, ReadOptions{command.dimension, command.options.contacts.columns()});
  const std::string summary_path = command.summary.empty() ? with_extension(command.output, ".json") : command.summary;
  std::vector<std::string> inputs = stream.files();
  double phi_jamming = std::nan(""), phi_unjamming = std::nan("");
  if (!command.jamming.empty()) {
    const JammingDensities jam = read_jamming_densities(command.jamming);
    phi_jamming = jam.jamming.phi;
    phi_unjamming = jam.unjamming.phi;
    inputs.push_back(command.jamming);
  }
  check_output_paths({command.output, summary_path}, inputs);
  std::vector<FrameRecord> mine;
  int dimension = 0;
  Progress progress(command.quiet, command.progress, writer);
  auto selected = [&](const Frame& frame) { return step_selected(command.steps, frame); };
  auto analyse = [&](std::size_t index, const Frame& frame) {
    const Stopwatch frame_clock;
    const ModuliResult result = elastic_moduli(solve_comm, frame, command.options);
    dimension = result.dimension;
    if (!writer) return;
    mine.push_back({index, moduli_row(frame, result), moduli_json(frame, result)});
    std::ostringstream line;
    line << "moduli: step " << frame.timestep << ": " << status_name(result.status);
    if (result.status == ModuliResult::Status::Stable)
      line << ", B = " << result.total_moduli.bulk << ", G = " << result.total_moduli.shear << ", residual "
           << *std::max_element(result.relative_residuals.begin(), result.relative_residuals.end());
    line << " (" << frame_clock.seconds() << " s)";
    progress.line(line.str());
    if (!result.reason.empty() && !command.quiet)
      std::cerr << "jamvib: step " << frame.timestep << ": " << result.reason << '\n';
  };
  const std::size_t frames =
      frames_over_ranks(stream, distribution, selected, analyse, [](std::size_t, const Frame&) {});
  if (frames == 0) throw UsageError("no frame to analyse (check the dumps and --step)");
  const std::vector<FrameRecord> records = gather_records(session.comm(), mine);
  MPI_Allreduce(MPI_IN_PLACE, &dimension, 1, MPI_INT, MPI_MAX, session.comm());
  if (session.rank() != 0) return 0;
  print_stream_warning(stream);
  std::string table = csv_header(moduli_columns(dimension));
  nlohmann::json frames_json = nlohmann::json::array();
  for (const FrameRecord& record : records) {
    table += record.row;
    frames_json.push_back(record.summary);
  }
  write_file_atomically(command.output, table);
  nlohmann::json summary = {
      {"command", "moduli"},
      {"inputs", stream.files()},
      {"definition",
       "C_IJ = d sigma_I / d epsilon_J (Voigt, engineering shear strain; Cauchy stress, tension positive): the "
       "stress-strain (Birch) coefficients of the periodic box with the particles relaxed; C = affine (Born + "
       "prestress) + nonaffine (-Xi^T H^+ Xi / V)"},
      {"options",
       {{"contacts", contact_model_json(command.contacts, command.options.contacts)},
        {"zmin", command.options.minimum_contacts},
        {"zero_tolerance", command.options.zero_tolerance},
        {"distribute", by_frames ? "frames" : "matrix"},
        {"dim", command.dimension}}},
      {"versions", versions_json()},
      {"mpi_ranks", session.size()},
      {"frames", frames_json},
      {"seconds", {{"total", started.seconds()}}},
      {"units", csv_units(moduli_columns(dimension))},
      {"warnings", warnings_json(stream)}};
  if (!command.jamming.empty())
    summary["scaling"] = moduli_scaling_json(fit_moduli_scaling(command.output, phi_jamming, phi_unjamming),
                                             command.options.contacts.law.exponent(), phi_jamming, phi_unjamming);
  write_file_atomically(summary_path, summary.dump(2) + "\n");
  return 0;
}

}  // namespace

Subcommand register_moduli(CLI::App& parent) {
  auto command = std::make_shared<ModuliCommand>();
  CLI::App* app = parent.add_subcommand(
      "moduli",
      "per frame: the elastic constants C_IJ (Voigt), bulk and shear moduli and their affine and nonaffine parts "
      "(periodic boxes, no walls; one factorisation of the Hessian serves every strain, after an inertia check) as "
      "CSV");
  app->add_option("dumps", command->dumps, "LAMMPS dumps (text, .gz or binary; globs allowed), in timestep order")
      ->required();
  app->add_option("-o,--output", command->output, "CSV table to write (one row per frame)")->required();
  app->add_option("--summary", command->summary, "JSON summary to write (default: OUTPUT with .json)");
  add_dimension_option(*app, command->dimension);
  add_contact_options(*app, command->contacts);
  app->add_option("--zmin", command->options.minimum_contacts, "rattlers have fewer contacts (default d + 1)")
      ->check(kNonNegative);
  app->add_option("--zero-tol", command->options.zero_tolerance,
                  "in (0, 1): more than d eigenvalues of the Hessian below tol ||H||_inf make the frame floppy, as "
                  "for modes' zero modes (default " + default_text(ModuliOptions{}.zero_tolerance) + ")");
  app->add_option("--jamming", command->jamming,
                  "a `jamvib jamming` JSON: also fit B and G ~ dphi^x per branch (dphi from its phi_J, phi_uJ) into "
                  "the JSON's \"scaling\"");
  app->add_option("--step", command->steps, "analyse only these timesteps (repeatable)");
  add_distribute_option(*app, command->distribute);
  add_progress_options(*app, command->quiet, command->progress);
  return {app, [command](const PetscSession& session) { return run_moduli(session, *command); }};
}

}  // namespace jamvib::cli
