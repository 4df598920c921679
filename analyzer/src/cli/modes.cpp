// jamvib modes: the dynamical matrix's spectrum per frame ([PGS] Figs. 3-5) — the DOS,
// zero and negative modes, α and eigenvectors — every frame over all ranks (one
// distributed solve) or one frame per rank.

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <memory>
#include <sstream>

#include "jamvib/analyzer/io/checkpoint.hpp"
#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/io/frames_over_ranks.hpp"
#include "jamvib/analyzer/parallel/mpi_gather.hpp"
#include "jamvib/analyzer/io/output.hpp"
#include "jamvib/analyzer/io/tables.hpp"
#include "jamvib/analyzer/io/per_atom_dump.hpp"
#include "jamvib/analyzer/parallel/petsc_handles.hpp"
#include "jamvib/analyzer/vibrations/vibrations.hpp"
#include "subcommands.hpp"

namespace jamvib::cli {

namespace {

struct ModesCommand {
  std::vector<std::string> dumps;
  std::string output;
  std::string method = "auto";
  std::string masses = "unit";
  std::string alpha_estimator = "bins";
  std::vector<long long> steps;
  std::vector<double> window, alpha_window;
  double memory_limit_gib = 0.0;
  bool linear = false, unstressed = false, keep_rattlers = false, quiet = false, progress = false, vectors = false;
  bool resume = false;
  std::string distribute = "matrix";
  std::string export_matrix;
  std::string dump;  // eigenvectors per atom as a LAMMPS dump (per_atom_dump.hpp)
  std::string dump_style = "ovito";
  int dimension = 0;
  ContactOptions contacts;
  CLI::Option* nev_given = nullptr;
  CLI::Option* target_given = nullptr;
  CLI::Option* no_dos = nullptr;
  ModesOptions options;
};

// The library's options from the command line, with the checks that concern flags given
// together.
ModesOptions resolve_options(ModesCommand& command) {
  ModesOptions o = command.options;
  o.method = parse_modes_method(command.method);
  o.log_bins = !command.linear;
  o.dos = !(command.no_dos && command.no_dos->count() > 0);
  if (!o.dos && o.method == ModesMethod::Kpm)
    throw UsageError("--no-dos leaves --method kpm nothing to compute (it estimates a DOS only)");
  if (!o.dos && (command.linear || o.bins > 0 || o.omega_min > 0.0 || o.omega_max > 0.0))
    throw UsageError("--no-dos computes no DOS: --bins, --linear, --omega-min and --omega-max do not apply");
  o.matrix.stressed = !command.unstressed;
  o.matrix.contacts = contact_model(command.contacts);
  o.matrix.remove_rattlers = !command.keep_rattlers;
  o.matrix.masses = command.masses == "dump"      ? DynamicalMatrixOptions::Masses::Dump
                    : command.masses == "density" ? DynamicalMatrixOptions::Masses::Density
                                                  : DynamicalMatrixOptions::Masses::Unit;
  o.memory_limit_bytes = command.memory_limit_gib * 1073741824.0;
  o.settings.vectors = command.vectors || o.method == ModesMethod::Target;
  if (!command.window.empty()) {
    if (o.method != ModesMethod::Window)
      throw UsageError("--window applies to --method window only (the method is " + command.method + ")");
    o.window_lower = command.window[0];
    o.window_upper = command.window[1];
  } else if (o.method == ModesMethod::Window) {
    throw UsageError("--method window needs --window omega_a omega_b");
  }
  if (command.target_given && command.target_given->count() > 0 && !o.settings.vectors)  // target implies vectors
    throw UsageError("--target-omega applies to --method target (or --vectors) only");
  if (!command.dump.empty() && !o.settings.vectors)
    throw UsageError("--dump writes eigenvectors per atom: give --vectors (or --method target)");
  if (!command.alpha_window.empty()) {
    o.alpha_lower = command.alpha_window[0];
    o.alpha_upper = command.alpha_window[1];
  }
  o.alpha_estimator = parse_alpha_estimator(command.alpha_estimator);
  if (o.method == ModesMethod::Auto && command.nev_given && command.nev_given->count() > 0) o.auto_lowest = o.count;
  // The library refuses this pair too (OptionError "remove_rattlers"); said here in flags.
  if (o.method == ModesMethod::Kpm && command.keep_rattlers)
    throw UsageError("--method kpm cannot count the rattlers' zero modes (a smoothed density does not separate "
                     "them from the lowest bins): drop --keep-rattlers, or use inertia or dense");
  if ((o.method == ModesMethod::Lowest || o.method == ModesMethod::Target) && o.count < 1)
    throw UsageError("--method " + command.method + " needs --nev >= 1");
  check_modes_options(o);
  return o;
}

// What one frame leaves for the summary: its table row and its JSON, by frame index.
// A frame's own tables (DOS, eigenvalues and, when asked, eigenvectors), staged in the
// checkpoint until the run is complete.
void write_frame_files(const ModesCommand& command, const ModesOptions& o, const Frame& frame,
                       const ModesResult& result, const FrameCheckpoint& checkpoint) {
  const std::string stem = command.output + "." + std::to_string(frame.timestep);
  if (!result.dos.edges.empty()) write_file_atomically(checkpoint.staged(stem + ".dos.csv"), dos_csv(result));
  if (!result.solution.eigenvalues.empty())
    write_file_atomically(checkpoint.staged(stem + ".eigenvalues.csv"), eigenvalues_csv(result));
  if (o.settings.vectors && !result.solution.vectors.empty())
    write_file_atomically(checkpoint.staged(stem + ".modes.csv"),
                          mode_vectors_csv(result, frame, modes_near(result, o.target_omega, o.count)));
}

// The frame's progress line (when shown: Progress), then its warnings (unless --quiet).
void report_frame(Progress& progress, const Frame& frame, const ModesResult& result, double seconds) {
  std::ostringstream line;
  line << "modes: step " << frame.timestep << ": " << result.method << ", " << result.dofs << " dofs, "
       << result.zero_modes << " zero modes";
  if (result.alpha.valid) line << ", alpha = " << result.alpha.alpha << " +- " << result.alpha.error;
  line << " (" << seconds << " s)";
  progress.line(line.str());
  for (const std::string& warning : result.warnings)
    std::cerr << "jamvib: warning: step " << frame.timestep << ": " << warning << '\n';
  if (!result.message.empty()) std::cerr << "jamvib: step " << frame.timestep << ": " << result.message << '\n';
}

nlohmann::json options_json(const ModesCommand& command, const ModesOptions& o, bool by_frames) {
  return {{"method", command.method},
          {"nev", o.count},
          {"target_omega", o.target_omega},
          {"window", command.window},
          {"dos", o.dos},
          {"bins", o.bins},
          {"log_bins", o.log_bins},
          {"omega_min", o.omega_min},
          {"omega_max", o.omega_max},
          {"zero_tolerance", o.zero_tolerance},
          {"bins_per_decade", o.bins_per_decade},
          {"alpha_estimator", command.alpha_estimator},
          {"alpha_window_in_omega_0", {o.alpha_lower, o.alpha_upper}},
          {"tolerance", o.settings.tolerance},
          {"contacts", contact_model_json(command.contacts, o.matrix.contacts)},
          {"stressed", o.matrix.stressed},
          {"rattlers_removed", o.matrix.remove_rattlers},
          {"masses", command.masses},
          {"density", o.matrix.density},
          {"zmin", o.matrix.minimum_contacts},
          {"vectors", o.settings.vectors},
          {"max_iterations", o.settings.max_iterations},
          {"bootstrap", o.bootstrap},
          {"kpm_moments", o.kpm_moments},
          {"kpm_probes", o.kpm_probes},
          {"auto_dense_dofs", o.auto_dense_dofs},
          {"auto_lowest", o.auto_lowest},
          {"dim", command.dimension},
          {"distribute", by_frames ? "frames" : "matrix"}};
}

// The PETSc/SLEPc options passed through (-eps_*, -mat_mumps_*: they can change a result).
std::string petsc_options() {
  char* all = nullptr;
  if (PetscOptionsGetAll(nullptr, &all) != 0 || all == nullptr) return {};
  std::string text(all);
  PetscFree(all);
  return text;
}

// What a resumed run must share with the one it resumes (FrameCheckpoint): every option
// that changes a frame's result, the PETSc options passed through, the frames asked for
// and the inputs. Not the ranks, nor how frames are spread over them: the counts are exact
// and the rest agree to rounding.
nlohmann::json checkpoint_run(const ModesCommand& command, const ModesOptions& o, const FrameStream& stream) {
  nlohmann::json options = options_json(command, o, false);
  options.erase("distribute");
  return {{"command", "modes"},
          {"options", options},
          {"petsc_options", petsc_options()},
          {"steps", command.steps},
          {"export_matrix", command.export_matrix},
          {"inputs", stream.files()},
          {"versions", versions_json(true)}};
}

// The frames' own tables that this run wrote (write_frame_files), with their units.
nlohmann::json frame_tables_json(const ModesCommand& command, const ModesOptions& o, const nlohmann::json& frames) {
  bool dos = false, eigenvalues = false;
  int dimension = 2;
  for (const nlohmann::json& frame : frames) {
    dos = dos || frame.contains("dos");
    eigenvalues = eigenvalues || frame["accuracy"]["eigenvalues"].get<std::size_t>() > 0;
    dimension = frame["dimension"].get<int>();
  }
  auto table = [&](const std::string& kind, const TableColumns& columns) {
    return nlohmann::json{{"files", command.output + ".<step>." + kind + ".csv"}, {"units", csv_units(columns)}};
  };
  nlohmann::json tables = nlohmann::json::object();
  if (dos) tables["dos"] = table("dos", dos_columns());
  if (eigenvalues) tables["eigenvalues"] = table("eigenvalues", eigenvalues_columns());
  if (eigenvalues && o.settings.vectors) tables["modes"] = table("modes", mode_vectors_columns(dimension));
  return tables;
}

int run_modes(const PetscSession& session, ModesCommand& command) {
  const Stopwatch started;
  const ModesOptions o = resolve_options(command);
  const SolveLayout layout = solve_layout(session, command.distribute);
  const bool by_frames = layout.by_frames, writer = layout.writer;
  const FrameDistribution& distribution = layout.distribution;
  const MPI_Comm solve_comm = layout.solve_comm;
  FrameStream stream(command.dumps, ReadOptions{command.dimension, o.matrix.contacts.columns()});
  check_output_paths({command.output + ".csv", command.output + ".json"}, stream.files());
  if (command.resume && !command.dump.empty())
    throw UsageError("--resume cannot go on with --dump: the per-atom dump is written from every frame's vectors in "
                     "one pass, and a resumed frame's are not kept");
  std::unique_ptr<PerAtomDumpWriter> dump;
  if (!command.dump.empty())
    dump = std::make_unique<PerAtomDumpWriter>(session.comm(), command.dump, stream.files(),
                                               std::vector<std::string>{command.output + ".csv", command.output + ".json"},
                                               dump_style(command.dump_style));
  const FrameCheckpoint checkpoint(session.comm(), command.output, checkpoint_run(command, o, stream), command.resume);
  std::vector<FrameRecord> mine;
  Progress progress(command.quiet, command.progress, writer);
  auto selected = [&](const Frame& frame) { return step_selected(command.steps, frame); };
  auto analyse = [&](std::size_t index, const Frame& frame) {
    if (checkpoint.done(index)) {  // finished by an earlier run: its files are written
      const nlohmann::json& saved = checkpoint.resume(index, frame);
      if (!writer) return;
      if (!saved.is_object() || !saved.contains("row") || !saved["row"].is_string() || !saved.contains("summary"))
        throw InputError(checkpoint.folder(), 0, "the saved result of frame " + std::to_string(index + 1) +
                                                     " is not what jamvib writes; run without --resume");
      mine.push_back({index, saved["row"].get<std::string>(), saved["summary"]});
      if (!command.quiet) progress.line("modes: step " + std::to_string(frame.timestep) + ": from " + checkpoint.folder());
      return;
    }
    const Stopwatch frame_clock;
    ModesOptions frame_options = o;
    if (!command.export_matrix.empty())
      frame_options.matrix_market = command.export_matrix + "." + std::to_string(frame.timestep) + ".mtx";
    const ModesResult result = analyse_modes(solve_comm, frame, frame_options);
    if (!writer) return;
    write_frame_files(command, o, frame, result, checkpoint);
    // The modes of PREFIX.<step>.modes.csv; a frame without vectors still gets its frame.
    if (dump) dump->write(index, frame, mode_vector_columns(result, frame, modes_near(result, o.target_omega, o.count)));
    mine.push_back({index, modes_table_row(result), modes_json(result)});
    checkpoint.save(index, frame, {{"row", mine.back().row}, {"summary", mine.back().summary}});
    if (!command.quiet) report_frame(progress, frame, result, frame_clock.seconds());
  };
  const std::size_t frames =
      frames_over_ranks(stream, distribution, selected, analyse, [](std::size_t, const Frame&) {});
  if (frames == 0) throw UsageError("no frame to analyse (check the dumps and --step)");
  if (dump) dump->finish(frames);
  const std::vector<FrameRecord> records = gather_records(session.comm(), mine);
  if (session.rank() != 0) return 0;
  checkpoint.publish();
  std::string table = modes_table_header();
  nlohmann::json frames_json = nlohmann::json::array();
  for (const FrameRecord& record : records) {
    table += record.row;
    frames_json.push_back(record.summary);
  }
  write_file_atomically(command.output + ".csv", table);
  nlohmann::json summary = {{"command", "modes"},
                                  {"inputs", stream.files()},
                                  {"options", options_json(command, o, by_frames)},
                                  {"versions", versions_json(true)},
                                  {"mpi_ranks", session.size()},
                                  {"frames", frames_json},
                                  {"resumed_frames", checkpoint.resumed()},
                                  {"seconds_total", started.seconds()},
                                  {"warnings", warnings_json(stream)}};
  summary["units"] = csv_units(modes_table_columns());
  summary["tables"] = frame_tables_json(command, o, frames_json);
  if (dump)
    summary["tables"]["per_atom_dump"] = {
        {"files", command.dump},
        {"style", command.dump_style},
        {"columns", "per mode k (the mode column of PREFIX.<step>.modes.csv): e<k>_x e<k>_y [e<k>_z] (1: the eigenvector's "
                    "components on the atom, as in modes.csv) and e<k>_2 = |e|^2 (1); then rattler (flag: 1 for a rattler, "
                    "whose e = 0)"}};
  write_file_atomically(command.output + ".json", summary.dump(2) + "\n");
  checkpoint.finish();
  print_stream_warning(stream);
  return 0;
}

}  // namespace

Subcommand register_modes(CLI::App& parent) {
  auto command = std::make_shared<ModesCommand>();
  CLI::App* sub = parent.add_subcommand(
      "modes", "dynamical matrix spectrum per frame: DOS g(omega), zero/negative modes, low-omega exponent alpha, "
               "eigenvectors near a target omega ([PGS] Figs. 3-5)");
  auto& o = command->options;
  sub->add_option("dumps", command->dumps, "LAMMPS text dumps (plain or .gz, globs allowed)")->required();
  sub->add_option("-o,--output", command->output,
                  "output prefix: PREFIX.csv (one row per frame), PREFIX.json, PREFIX.<step>.{dos,eigenvalues,modes}.csv")
      ->required();
  sub->add_option("--method", command->method, modes_method_list() + " (default auto)")
      ->check(CLI::IsMember(modes_method_names()));
  command->nev_given = sub->add_option("--nev", o.count,
                                       "lowest/target: number of modes K (default 100); auto: also the K lowest modes "
                                       "beside the counts (default none)")
                           ->check(kNonNegative);
  command->target_given =
      sub->add_option("--target-omega", o.target_omega, "target: frequency the modes are nearest to (default 0.05)");
  sub->add_option("--window", command->window, "window: omega_a omega_b")->expected(2);
  sub->add_option("--bins", o.bins,
                  "DOS bins spread evenly over [--omega-min, --omega-max] (default: log bins on the alpha grid, "
                  "--bins-per-decade per decade; 40 with --linear)")
      ->check(kPositive);
  command->no_dos = sub->add_flag("--no-dos",
                                  "no DOS: only what alpha and the zero/negative counts need (inertia factorises at "
                                  "alpha's grid edges only); no per-frame .dos.csv");
  sub->add_option("--bins-per-decade", o.bins_per_decade,
                  "log bins per decade of the grid omega_0 10^((k+1/2)/B) that alpha and the default DOS use (default " +
                      std::to_string(kAlphaBinsPerDecade) + ")")
      ->check(CLI::Range(1, 1000));
  sub->add_option("--kpm-moments", o.kpm_moments, "kpm: Chebyshev moments, even (default 1024)")->check(kPositive);
  sub->add_option("--kpm-probes", o.kpm_probes, "kpm: random probe vectors (default 8)")->check(kPositive);
  sub->add_flag("--linear", command->linear, "linear DOS bins (default logarithmic)");
  sub->add_option("--omega-min", o.omega_min, "lowest DOS edge (default 1e-3 omega_max, 0 with --linear)");
  sub->add_option("--omega-max", o.omega_max, "highest DOS edge (default sqrt(||D||_inf): above every mode)");
  sub->add_option("--zero-tol", o.zero_tolerance, "|lambda| <= tol ||D||_inf is a zero mode (default " + default_text(kZeroModeTolerance) + ")");
  sub->add_option("--alpha-window", command->alpha_window,
                  "alpha's window in units of omega_0 = sqrt(k/m_L) (k: k_n for hooke, the mean contact stiffness for hertz), snapped to the grid (default " +
                      default_text(kAlphaWindowLower) + " " + default_text(kAlphaWindowUpper) + ")")
      ->expected(2);
  sub->add_option("--alpha-estimator", command->alpha_estimator,
                  "bins (Poisson likelihood on the grid's bin counts, default), cumulative (log N against log omega "
                  "at every mode) or none (the DOS only: no counts for alpha)")
      ->check(CLI::IsMember({"bins", "cumulative", "none"}));
  sub->add_option("--bootstrap", o.bootstrap, "cumulative: bootstrap replicates for alpha's error (default 200)")
      ->check(kNonNegative);
  sub->add_option("--tol", o.settings.tolerance, "eigensolver relative tolerance (default 1e-10)")->check(kPositive);
  sub->add_option("--max-it", o.settings.max_iterations, "eigensolver iteration limit (default SLEPc's)")
      ->check(kNonNegative);
  sub->add_flag("--vectors", command->vectors, "write eigenvectors per atom (the --nev modes nearest --target-omega)");
  CLI::Option* dump = sub->add_option("--dump", command->dump,
                  "with --vectors or --method target: also write those eigenvectors as a LAMMPS text dump (OVITO, "
                  "read_dump, rerun): id type x y z radius, per mode k e<k>_x e<k>_y [e<k>_z] e<k>_2, rattler; PATH "
                  "with * for one file per frame (* = timestep), else every frame in one file; .gz compresses; "
                  "--dump-style portable: c_ before every name beyond id type x y z");
  add_dump_style_option(*sub, dump, command->dump_style);
  add_contact_options(*sub, command->contacts);
  sub->add_flag("--unstressed", command->unstressed, "drop the (f/r)(I - nn) stress term");
  sub->add_flag("--keep-rattlers", command->keep_rattlers, "keep rattlers in the matrix (their zero modes included)");
  sub->add_option("--zmin", o.matrix.minimum_contacts, "rattlers have fewer contacts (default d + 1)")
      ->check(kNonNegative);
  sub->add_option("--masses", command->masses, "unit (the paper's choice, default), dump (mass column) or density")
      ->check(CLI::IsMember({"unit", "dump", "density"}));
  sub->add_option("--density", o.matrix.density, "with --masses density: m = rho * area (volume in 3d)")
      ->check(kPositive);
  sub->add_option("--memory-limit", command->memory_limit_gib, "dense: refuse above this many GiB (default half the RAM)")
      ->check(kNonNegative);
  sub->add_option("--auto-dense-dofs", o.auto_dense_dofs, "auto: dense up to this many degrees of freedom (default 2000)")
      ->check(kNonNegative);
  sub->add_option("--step", command->steps, "analyse only these timesteps (repeatable)");
  sub->add_option("--export-matrix", command->export_matrix,
                  "also write each frame's dynamical matrix as Matrix Market: PREFIX.<step>.mtx (give the PREFIX)");
  add_distribute_option(*sub, command->distribute);
  add_dimension_option(*sub, command->dimension);
  add_resume_option(*sub, command->resume);
  add_progress_options(*sub, command->quiet, command->progress);
  return {sub, [command](const PetscSession& session) { return run_modes(session, *command); }};
}

}  // namespace jamvib::cli
