// jamvib chi: the cumulative nonaffine parameter per frame against one reference frame
// ([PGS], Supplemental Sec. VI), frames spread over the ranks.

#include <cstdio>
#include <memory>

#include "jamvib/analyzer/io/frames_over_ranks.hpp"
#include "jamvib/analyzer/structure/nonaffine.hpp"
#include "jamvib/analyzer/io/output.hpp"
#include "jamvib/analyzer/io/tables.hpp"
#include "jamvib/analyzer/io/per_atom_dump.hpp"
#include "jamvib/analyzer/parallel/petsc_handles.hpp"
#include "subcommands.hpp"

namespace jamvib::cli {

namespace {

struct ChiCommand {
  std::vector<std::string> dumps;
  std::string reference, output, per_atom, dump, dump_style = "ovito";
  long long reference_step = -1;
  double cutoff = 0.0, radius_factor = core::kDefaultRadiusFactor;
  bool contacts = false, current = false, quiet = false, progress = false;
  int dimension = 0;
  NonaffineOptions options;
};

// One row of the table.
struct ChiRow {
  long long step = 0;
  double phi = 0.0, total = 0.0, large = 0.0, small = 0.0, mean = 0.0;
  long long invalid = 0;
};

// χ is Σ_j |Δ_j − J r_j|² (core/nonaffine.hpp), a squared length, with --normalize too
// (then per neighbour).
const char* const kChiUnit = "LAMMPS length²";

// The columns of the tables: their headers, and the units in the JSON summary.
TableColumns chi_columns() {
  return {{"step", "LAMMPS timestep"},
          {"phi", "1 (packing fraction)"},
          {"X", std::string(kChiUnit) + " (Σ_i χ_i)"},
          {"X_L", std::string(kChiUnit) + " (Σ χ_i over the large species)"},
          {"X_S", std::string(kChiUnit) + " (Σ χ_i over the small species)"},
          {"mean_chi", std::string(kChiUnit) + " (mean χ_i over the valid atoms)"},
          {"invalid", "count (atoms with too few neighbours for a fit)"}};
}
TableColumns per_atom_columns(int dimension) {
  TableColumns columns{{"id", "LAMMPS atom ID"}, {"type", "LAMMPS atom type"}, {"x", "LAMMPS length"},
                       {"y", "LAMMPS length"}};
  if (dimension == 3) columns.push_back({"z", "LAMMPS length"});
  columns.push_back({"chi", std::string(kChiUnit) + " (0 when invalid)"});
  return columns;
}

std::string per_atom_csv(const Frame& frame, const NonaffineResult& result) {
  const TableColumns columns = per_atom_columns(frame.dimension);
  std::string table = csv_header(columns);
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const auto& x = frame.positions[i];
    std::vector<std::string> fields{std::to_string(static_cast<long long>(frame.ids[i])), std::to_string(frame.types[i])};
    for (int d = 0; d < frame.dimension; ++d) fields.push_back(csv_number(x[d]));
    fields.push_back(csv_number(result.chi[i]));
    table += csv_row(columns, fields);
  }
  return table;
}

int run_chi(const PetscSession& session, ChiCommand& command) {
  check_species(command.options.species);
  if (command.cutoff > 0.0) {
    command.options.neighbourhood.region = core::NeighbourRegion::Cutoff;
    command.options.neighbourhood.value = command.cutoff;
  } else if (command.contacts) {
    command.options.neighbourhood.region = core::NeighbourRegion::Contacts;
  } else {
    command.options.neighbourhood.region = core::NeighbourRegion::Radius;
    command.options.neighbourhood.value = command.radius_factor;
  }
  command.options.neighbors_in_reference = !command.current;
  std::vector<std::string> inputs;
  const Frame reference = [&] {
    FrameStream reference_stream({command.reference}, ReadOptions{command.dimension, {}});
    inputs = reference_stream.files();
    return require_frame(reference_stream, command.reference_step, "reference frame");
  }();
  FrameStream stream(command.dumps, ReadOptions{command.dimension, {}});
  inputs.insert(inputs.end(), stream.files().begin(), stream.files().end());
  const Stopwatch started;
  const std::string summary_path = with_extension(command.output, ".json");
  check_output_paths({command.output, summary_path}, inputs);
  std::unique_ptr<PerAtomDumpWriter> dump;
  if (!command.dump.empty())
    dump = std::make_unique<PerAtomDumpWriter>(session.comm(), command.dump, inputs,
                                               std::vector<std::string>{command.output, summary_path},
                                               dump_style(command.dump_style));
  std::vector<ChiRow> rows;
  const FrameDistribution distribution(session.comm(), FrameDistribution::Mode::OneRankPerFrame);
  Progress progress(command.quiet, command.progress, session.rank() == 0);
  const std::size_t frames = frames_over_ranks(
      stream, distribution, [](const Frame&) { return true; },
      [&](std::size_t index, const Frame& frame) {
        const NonaffineResult r = analyse_nonaffine(reference, frame, command.options);
        if (!command.per_atom.empty())
          write_file_atomically(command.per_atom + "." + std::to_string(frame.timestep) + ".csv",
                                per_atom_csv(frame, r));
        if (dump) dump->write(index, frame, {{"chi", r.chi}});
        rows.resize(index + 1);
        rows[index] = {r.timestep, frame.packing_fraction(), r.total, r.large, r.small, r.mean, r.invalid};
      },
      [&](std::size_t index, const Frame&) {
        if (distribution.mine(index)) progress.update("chi: frame " + std::to_string(index + 1));
      });
  progress.line("chi: " + std::to_string(frames) + " frames");
  if (dump) dump->finish(frames);
  rows.resize(frames);
  gather_frame_rows(distribution, rows, [](ChiRow& row, auto&& visit) {
    for (long long* integer : {&row.step, &row.invalid}) visit(*integer);
    for (double* real : {&row.phi, &row.total, &row.large, &row.small, &row.mean}) visit(*real);
  });
  if (session.rank() != 0) return 0;
  const TableColumns columns = chi_columns();
  std::string csv = csv_header(columns);
  for (const ChiRow& r : rows)
    csv += csv_row(columns, {std::to_string(r.step), csv_number(r.phi), csv_number(r.total), csv_number(r.large),
                             csv_number(r.small), csv_number(r.mean), std::to_string(r.invalid)});
  write_file_atomically(command.output, csv);
  const char* const region = command.options.neighbourhood.region == core::NeighbourRegion::Cutoff     ? "cutoff"
                             : command.options.neighbourhood.region == core::NeighbourRegion::Contacts ? "contacts"
                                                                                            : "radius";
  nlohmann::json summary = {
      {"command", "chi"},
      {"inputs", inputs},
      {"reference", {{"file", command.reference}, {"timestep", reference.timestep}}},
      {"frames", rows.size()},
      {"options",
       {{"neighbourhood", region},
        {"cutoff", command.options.neighbourhood.region == core::NeighbourRegion::Cutoff ? nlohmann::json(command.options.neighbourhood.value)
                                                                               : nlohmann::json(nullptr)},
        {"radius_factor", command.options.neighbourhood.region == core::NeighbourRegion::Radius
                              ? nlohmann::json(command.options.neighbourhood.value)
                              : nlohmann::json(nullptr)},
        {"neighbours_in", command.current ? "current frame" : "reference frame"},
        {"normalize", command.options.normalize},
        {"large_types", command.options.species.large},
        {"small_types", command.options.species.small},
        {"dim", command.dimension}}},
      {"versions", versions_json()},
      {"mpi_ranks", session.size()},
      {"seconds", {{"total", started.seconds()}}},
      {"units", csv_units(columns)}};
  if (!command.per_atom.empty())
    summary["tables"]["per_atom"] = {{"files", command.per_atom + ".<step>.csv"},
                                     {"units", csv_units(per_atom_columns(reference.dimension))}};
  if (dump)
    summary["tables"]["per_atom_dump"] = {
        {"files", command.dump},
        {"style", command.dump_style},
        {"units", {{"chi", std::string(kChiUnit) + " (0 when invalid)"}}}};
  write_file_atomically(summary_path, summary.dump(2) + "\n");
  return 0;
}

}  // namespace

Subcommand register_chi(CLI::App& parent) {
  auto command = std::make_shared<ChiCommand>();
  CLI::App* app =
      parent.add_subcommand("chi", "cumulative nonaffine parameter X, X_L, X_S per frame against a reference frame");
  app->add_option("dumps", command->dumps, "frames to analyse (plain or .gz, globs allowed)")->required();
  app->add_option("--reference", command->reference, "dump holding the reference frame (e.g. phi_max)")->required();
  app->add_option("--reference-step", command->reference_step, "timestep of the reference frame (default: its first)");
  app->add_option("-o,--output", command->output, "CSV table to write; its JSON summary goes beside it (.json)")
      ->required();
  CLI::Option* cutoff =
      app->add_option("--cutoff", command->cutoff, "neighbourhood: closer than this distance")->check(kPositive);
  CLI::Option* radius =
      app->add_option("--radius", command->radius_factor,
                      "neighbourhood: closer than F (r_i + r_j) (default " + default_text(core::kDefaultRadiusFactor) + ")")
          ->check(kPositive);
  CLI::Option* contacts = app->add_flag("--contacts", command->contacts, "neighbourhood: the contacts");
  cutoff->excludes(radius)->excludes(contacts);
  radius->excludes(contacts);
  add_progress_options(*app, command->quiet, command->progress);
  app->add_option("--per-atom", command->per_atom, "also write chi per atom: PREFIX.<step>.csv (id, type, x, y, chi)");
  CLI::Option* dump = app->add_option(
      "--dump", command->dump,
      "also write chi per atom as a LAMMPS text dump (OVITO, read_dump, rerun): id type x y z radius chi (--dump-style "
      "portable: c_radius c_chi); PATH with * for one file per frame (* = timestep), else every frame in one file; .gz "
      "compresses");
  add_dump_style_option(*app, dump, command->dump_style);
  app->add_flag("--current", command->current, "choose neighbours in the current frame, not the reference");
  app->add_flag("--normalize", command->options.normalize, "divide chi by the number of neighbours");
  add_dimension_option(*app, command->dimension);
  add_species_options(*app, command->options.species);
  return {app, [command](const PetscSession& session) { return run_chi(session, *command); }};
}

}  // namespace jamvib::cli
