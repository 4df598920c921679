// jamvib structure: [PGS] Fig. 1's quantities per frame, frames spread over the ranks.

#include <iostream>
#include <memory>

#include "jamvib/analyzer/io/checkpoint.hpp"
#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/io/frames_over_ranks.hpp"
#include "jamvib/analyzer/io/output.hpp"
#include "jamvib/analyzer/io/tables.hpp"
#include "jamvib/analyzer/io/per_atom_dump.hpp"
#include "jamvib/analyzer/parallel/petsc_handles.hpp"
#include "jamvib/analyzer/structure/structure.hpp"
#include "subcommands.hpp"

namespace jamvib::cli {

namespace {

struct StructureCommand {
  std::vector<std::string> dumps;
  std::string output;
  std::string summary;
  std::string dump;  // per-atom results as a LAMMPS dump (per_atom_dump.hpp)
  std::string dump_style = "ovito";
  int dimension = 0;
  ContactOptions contacts;
  bool quiet = false, progress = false, resume = false;
  StructureOptions options;
};

// Every number of a row, in one order, for the exchange between ranks.
template <typename Visit>
void row_fields(StructureResult& row, Visit&& visit) {
  visit(row.timestep);
  visit(row.time);
  visit(row.dimension);
  visit(row.particles);
  visit(row.phi);
  auto& s = row.summary;
  for (double* field : {&s.q, &s.q_ll, &s.q_ss, &s.q_ls, &s.q_sl, &s.z_mean, &s.z_large, &s.z_small, &s.n_large,
                        &s.n_small, &s.rigid_large, &s.rigid_small, &s.z_rigid, &s.contacts, &s.wall_contacts})
    visit(*field);
  visit(row.isostatic_excess);
  visit(row.pressure);
  for (double& component : row.pressure_tensor) visit(component);
  visit(row.energy);
  visit(row.kinetic_energy);
}

// A row as the checkpoint keeps it: its numbers in row_fields' order (CBOR keeps every
// double, NaN included, and every integer exactly).
nlohmann::json saved_row(StructureResult row) {
  nlohmann::json fields = nlohmann::json::array();
  row_fields(row, [&](auto& value) { fields.push_back(value); });
  return fields;
}

StructureResult restored_row(const nlohmann::json& fields, const std::string& folder, std::size_t index) {
  StructureResult row;
  std::size_t next = 0;
  try {
    row_fields(row, [&](auto& value) { value = fields.at(next++).get<std::decay_t<decltype(value)>>(); });
  } catch (const nlohmann::json::exception&) {
    throw InputError(folder, 0, "the saved row of frame " + std::to_string(index + 1) +
                                    " is not what jamvib writes; run without --resume");
  }
  return row;
}

nlohmann::json options_json(const StructureCommand& command) {
  return {{"degree", command.options.degree},
          {"zmin", command.options.minimum_contacts},
          {"contact_skin", command.options.contact_skin},
          {"contacts", contact_model_json(command.contacts, command.options.contacts)},
          {"large_types", command.options.species.large},
          {"small_types", command.options.species.small},
          {"dim", command.dimension}};
}

int run_structure(const PetscSession& session, StructureCommand& command) {
  check_species(command.options.species);
  command.options.contacts = contact_model(command.contacts);
  const Stopwatch started;
  FrameStream stream(command.dumps, ReadOptions{command.dimension, command.options.contacts.columns()});
  const std::string summary_path = command.summary.empty() ? with_extension(command.output, ".json") : command.summary;
  check_output_paths({command.output, summary_path}, stream.files());
  std::unique_ptr<PerAtomDumpWriter> dump;
  if (!command.dump.empty())
    dump = std::make_unique<PerAtomDumpWriter>(session.comm(), command.dump, stream.files(),
                                               std::vector<std::string>{command.output, summary_path},
                                               dump_style(command.dump_style));
  if (command.resume && !command.dump.empty())
    throw UsageError("--resume cannot go on with --dump: the per-atom dump is written from every frame's atoms in "
                     "one pass, and a resumed frame's are not kept");
  const FrameCheckpoint checkpoint(session.comm(), command.output,
                                   {{"command", "structure"},
                                    {"options", options_json(command)},
                                    {"inputs", stream.files()},
                                    {"versions", versions_json()}},
                                   command.resume);
  std::vector<StructureResult> rows;
  double analysis_seconds = 0.0;
  const FrameDistribution distribution(session.comm(), FrameDistribution::Mode::OneRankPerFrame);
  Progress progress(command.quiet, command.progress, session.rank() == 0);
  const std::size_t frames = frames_over_ranks(
      stream, distribution, [](const Frame&) { return true; },
      [&](std::size_t index, const Frame& frame) {
        rows.resize(index + 1);
        if (checkpoint.done(index)) {  // finished by an earlier run
          rows[index] = restored_row(checkpoint.resume(index, frame), checkpoint.folder(), index);
          return;
        }
        const Stopwatch analysis;
        StructurePerAtom per_atom;
        rows[index] = analyse_structure(frame, command.options, dump ? &per_atom : nullptr);
        checkpoint.save(index, frame, saved_row(rows[index]));
        if (dump) dump->write(index, frame, structure_dump_columns(frame, per_atom, command.options.degree));
        analysis_seconds += analysis.seconds();
      },
      [&](std::size_t index, const Frame&) {
        if (distribution.mine(index)) progress.update("structure: frame " + std::to_string(index + 1));
      });
  progress.line("structure: " + std::to_string(frames) + " frames");
  if (dump) dump->finish(frames);
  rows.resize(frames);
  gather_frame_rows(distribution, rows, [](StructureResult& row, auto&& visit) { row_fields(row, visit); });
  if (session.rank() != 0) return 0;
  print_stream_warning(stream);
  write_file_atomically(command.output, structure_csv(rows));
  nlohmann::json summary = {
      {"command", "structure"},
      {"inputs", stream.files()},
      {"frames", rows.size()},
      {"resumed_frames", checkpoint.resumed()},
      {"options", options_json(command)},
      {"versions", versions_json()},
      {"mpi_ranks", session.size()},
      {"seconds", {{"total", started.seconds()}, {"analysis_rank0", analysis_seconds}}},
      {"warnings", warnings_json(stream)}};
  // Units of every column, from the lists the tables' headers are made of.
  const int dimension = rows.empty() ? 2 : rows.front().dimension;
  summary["units"] = csv_units(structure_columns(dimension));
  if (dump)
    summary["tables"]["per_atom_dump"] = {{"files", command.dump},
                                          {"style", command.dump_style},
                                          {"units", csv_units(structure_dump_layout(dimension, command.options.degree))}};
  write_file_atomically(summary_path, summary.dump(2) + "\n");
  checkpoint.finish();
  return 0;
}

}  // namespace

Subcommand register_structure(CLI::App& parent) {
  auto command = std::make_shared<StructureCommand>();
  CLI::App* app = parent.add_subcommand(
      "structure",
      "per frame: n_q, <Z_q>, rattlers, Q6 and partials, Z - Z_iso, pressure, elastic energy ([PGS] Fig. 1) as CSV");
  app->add_option("dumps", command->dumps, "LAMMPS text dumps (plain or .gz, globs allowed), in timestep order")
      ->required();
  app->add_option("-o,--output", command->output, "CSV table to write (one row per frame)")->required();
  app->add_option("--summary", command->summary, "JSON summary to write (default: OUTPUT with .json)");
  add_dimension_option(*app, command->dimension);
  app->add_option("--degree", command->options.degree, "order L of Q_L")->check(CLI::Range(1, 32));
  app->add_option("--zmin", command->options.minimum_contacts, "rattlers have fewer contacts (default d + 1)")
      ->check(kNonNegative);
  app->add_option("--contact-skin", command->options.contact_skin, "extra distance counted as contact")
      ->check(kNonNegative);
  add_contact_options(*app, command->contacts);
  CLI::Option* dump = app->add_option("--dump", command->dump,
                  "also write per atom, as a LAMMPS text dump (OVITO, read_dump, rerun): id type x y z radius "
                  "Coordination rattler Q<L> Q<L>_same Q<L>_other c_stress[k] (LAMMPS's stress/atom: 1 2 4 in 2d, "
                  "1-6 in 3d); PATH with * for one file per frame (* = timestep), else every frame in one file; .gz "
                  "compresses; --dump-style portable: c_ before every name beyond id type x y z");
  add_dump_style_option(*app, dump, command->dump_style);
  add_species_options(*app, command->options.species);
  add_resume_option(*app, command->resume);
  add_progress_options(*app, command->quiet, command->progress);
  return {app, [command](const PetscSession& session) { return run_structure(session, *command); }};
}

}  // namespace jamvib::cli
