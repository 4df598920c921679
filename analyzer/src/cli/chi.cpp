// jamvib chi: the cumulative nonaffine parameter per frame against one reference frame
// ([PGS], Supplemental Sec. VI), frames spread over the ranks.

#include <cstdio>
#include <memory>

#include "jamvib/analyzer/frames_over_ranks.hpp"
#include "jamvib/analyzer/nonaffine.hpp"
#include "jamvib/analyzer/output.hpp"
#include "subcommands.hpp"

namespace jamvib::cli {

namespace {

struct ChiCommand {
  std::vector<std::string> dumps;
  std::string reference, output, per_atom;
  long long reference_step = -1;
  double cutoff = 0.0, radius_factor = 1.2;
  bool contacts = false, current = false, quiet = false;
  int dimension = 0;
  NonaffineOptions options;
};

// One row of the table.
struct ChiRow {
  long long step = 0;
  double phi = 0.0, total = 0.0, large = 0.0, small = 0.0, mean = 0.0;
  long long invalid = 0;
};

std::string per_atom_csv(const Frame& frame, const NonaffineResult& result) {
  std::string table = frame.dimension == 2 ? "id,type,x,y,chi\n" : "id,type,x,y,z,chi\n";
  char line[256];
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const auto& x = frame.positions[i];
    const long long id = static_cast<long long>(frame.ids[i]);
    if (frame.dimension == 2)
      std::snprintf(line, sizeof line, "%lld,%d,%.17g,%.17g,%.17g\n", id, frame.types[i], x[0], x[1], result.chi[i]);
    else
      std::snprintf(line, sizeof line, "%lld,%d,%.17g,%.17g,%.17g,%.17g\n", id, frame.types[i], x[0], x[1], x[2],
                    result.chi[i]);
    table += line;
  }
  return table;
}

int run_chi(const PetscSession& session, ChiCommand& command) {
  check_species(command.options.large_types, command.options.small_types);
  if (command.cutoff > 0.0) {
    command.options.region = NonaffineOptions::Region::Cutoff;
    command.options.value = command.cutoff;
  } else if (command.contacts) {
    command.options.region = NonaffineOptions::Region::Contacts;
  } else {
    command.options.region = NonaffineOptions::Region::Radius;
    command.options.value = command.radius_factor;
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
  check_output_paths({command.output}, inputs);
  std::vector<ChiRow> rows;
  const FrameDistribution distribution(session.comm(), FrameDistribution::Mode::OneRankPerFrame);
  const std::size_t frames = frames_over_ranks(stream, distribution, [&](std::size_t index, const Frame& frame) {
    const NonaffineResult r = analyse_nonaffine(reference, frame, command.options);
    if (!command.per_atom.empty())
      write_file_atomically(command.per_atom + "." + std::to_string(frame.timestep) + ".csv", per_atom_csv(frame, r));
    rows.resize(index + 1);
    rows[index] = {r.timestep, frame.packing_fraction(), r.total, r.large, r.small, r.mean, r.invalid};
  });
  rows.resize(frames);
  gather_frame_rows(distribution, rows, [](ChiRow& row, auto&& visit) {
    for (long long* integer : {&row.step, &row.invalid}) visit(*integer);
    for (double* real : {&row.phi, &row.total, &row.large, &row.small, &row.mean}) visit(*real);
  });
  if (session.rank() != 0) return 0;
  std::string csv = "step,phi,X,X_L,X_S,mean_chi,invalid\n";
  char line[512];
  for (const ChiRow& r : rows) {
    std::snprintf(line, sizeof line, "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%lld\n", r.step, r.phi, r.total, r.large,
                  r.small, r.mean, r.invalid);
    csv += line;
  }
  write_file_atomically(command.output, csv);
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
  app->add_option("-o,--output", command->output, "CSV table to write")->required();
  CLI::Option* cutoff =
      app->add_option("--cutoff", command->cutoff, "neighbourhood: closer than this distance")->check(kPositive);
  CLI::Option* radius =
      app->add_option("--radius", command->radius_factor, "neighbourhood: closer than F (r_i + r_j) (default 1.2)")
          ->check(kPositive);
  CLI::Option* contacts = app->add_flag("--contacts", command->contacts, "neighbourhood: the contacts");
  cutoff->excludes(radius)->excludes(contacts);
  radius->excludes(contacts);
  app->add_flag("--quiet", command->quiet, "no progress on stderr (chi prints none; accepted as by every subcommand)");
  app->add_option("--per-atom", command->per_atom, "also write chi per atom: PREFIX.<step>.csv (id, type, x, y, chi)");
  app->add_flag("--current", command->current, "choose neighbours in the current frame, not the reference");
  app->add_flag("--normalize", command->options.normalize, "divide chi by the number of neighbours");
  add_dimension_option(*app, command->dimension);
  add_species_options(*app, command->options.large_types, command->options.small_types);
  return {app, [command](const PetscSession& session) { return run_chi(session, *command); }};
}

}  // namespace jamvib::cli
