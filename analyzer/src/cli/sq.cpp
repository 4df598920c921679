// jamvib sq: the partial structure factors of one frame ([PGS] Sec. III).

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/output.hpp"
#include "jamvib/analyzer/petsc_handles.hpp"
#include "jamvib/core/species.hpp"
#include "jamvib/core/structure_factor.hpp"
#include "subcommands.hpp"

namespace jamvib::cli {

namespace {

struct SqCommand {
  std::vector<std::string> dumps;
  std::string output;
  long long step = -1;
  double q_max = 0.0;      // 1/length; 0: 20 / r_L (r_L the largest radius of the frame)
  double bin_width = 0.0;  // 1/length; 0: 0.05 / r_L
  int dimension = 0;
  std::vector<int> large_types{1}, small_types{2};
  bool quiet = false, progress = false;
};

template <int Dim>
core::StructureFactor frame_structure_factor(const Frame& frame, const SqCommand& command) {
  std::vector<Eigen::Matrix<double, Dim, 1>> x(frame.size());
  std::vector<int> species(frame.size(), -1);
  const Eigen::Matrix<double, Dim, 1> length = frame.box_of_dimension<Dim>().length;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    for (int d = 0; d < Dim; ++d) x[i][d] = frame.positions[i][d] - frame.box.lo[d];
    species[i] = core::species_of(frame.types[i], command.large_types, command.small_types);
  }
  try {
    return core::structure_factor<Dim>(x, species, length, command.q_max, command.bin_width);
  } catch (const std::invalid_argument& error) {
    throw UsageError(frame.source + ", timestep " + std::to_string(frame.timestep) + ": " + error.what() + " (--qmax)");
  }
}

// The default q range's budget of multiply-adds (the hard limit is 1e11).
constexpr double kDefaultWork = 3e9;

template <int Dim>
double affordable_q_max(const Frame& frame, double wanted) {
  return core::affordable_q_max<Dim>(frame.size(), frame.box_of_dimension<Dim>().length, wanted, kDefaultWork);
}

// The table's columns: its header and the units in the JSON summary.
TableColumns structure_factor_columns() {
  const char* const wavenumber = "1/LAMMPS length (|q|)";
  const char* const normalised = "1 (normalised by 1/N)";
  return {{"q_lo", wavenumber}, {"q_hi", wavenumber},  {"q", "1/LAMMPS length (|q|, the bin's centre)"},
          {"wavevectors", "count (of q in the bin)"},   {"S_LL", normalised}, {"S_SS", normalised},
          {"S_mix", normalised},                        {"S", "1 (normalised by 1/N; S_LL + S_SS + 2 S_mix)"}};
}

std::string structure_factor_csv(const core::StructureFactor& s) {
  const TableColumns columns = structure_factor_columns();
  std::string csv = csv_header(columns);
  for (std::size_t b = 0; b < s.s_total.size(); ++b) {
    if (s.wavevectors[b] == 0) continue;
    csv += csv_row(columns, {csv_number(s.q_lo[b]), csv_number(s.q_hi[b]), csv_number(0.5 * (s.q_lo[b] + s.q_hi[b])),
                             std::to_string(s.wavevectors[b]), csv_number(s.s_ll[b]), csv_number(s.s_ss[b]),
                             csv_number(s.s_mix[b]), csv_number(s.s_total[b])});
  }
  return csv;
}

int run_sq(const PetscSession& session, const SqCommand& command) {
  check_species(command.large_types, command.small_types);
  const Stopwatch started;
  FrameStream stream(command.dumps, ReadOptions{command.dimension, {}});
  check_output_paths({command.output, with_extension(command.output, ".json")}, stream.files());
  const Frame frame = require_frame(stream, command.step, "frame");
  require_periodic(frame, "S(q) on the reciprocal lattice of the box");
  if (session.rank() != 0) return 0;
  // Defaults in units of the large radius, so that S(q) of a rescaled packing is the same
  // function of q r_L.
  SqCommand resolved = command;
  const double r_large = frame.radii.empty() ? 1.0 : *std::max_element(frame.radii.begin(), frame.radii.end());
  // The default range is lowered for a large frame, so that S(q) of any frame costs at most
  // kDefaultWork (about 3 times the paper's 3000-disc frame at 20/r_L, half a minute); a --qmax given is kept,
  // and refused if it costs more than the hard limit.
  double lowered_from = 0.0;
  if (resolved.q_max == 0.0) {
    resolved.q_max = 20.0 / r_large;
    const double affordable = frame.dimension == 2 ? affordable_q_max<2>(frame, resolved.q_max)
                                                   : affordable_q_max<3>(frame, resolved.q_max);
    if (affordable < resolved.q_max) {
      lowered_from = resolved.q_max;
      resolved.q_max = affordable;
      std::cerr << "jamvib: sq: q_max lowered from " << lowered_from << " to " << affordable << " (1/length) for "
                << frame.size() << " particles: the default range costs at most " << kDefaultWork
                << " multiply-adds; give --qmax for more\n";
    }
  }
  if (resolved.bin_width == 0.0) resolved.bin_width = 0.05 / r_large;
  const auto s =
      frame.dimension == 2 ? frame_structure_factor<2>(frame, resolved) : frame_structure_factor<3>(frame, resolved);
  write_file_atomically(command.output, structure_factor_csv(s));
  const nlohmann::json summary = {
      {"command", "sq"}, {"input", frame.source}, {"timestep", frame.timestep}, {"particles", frame.size()},
      {"phi", frame.packing_fraction()}, {"q_max", resolved.q_max},
      {"q_max_lowered_from", lowered_from > 0.0 ? nlohmann::json(lowered_from) : nlohmann::json(nullptr)},
      {"bin_width", resolved.bin_width},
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
  app->add_option("--qmax", command->q_max,
                  "largest |q| (1/length; default 20/r_L, r_L the largest radius, lowered for a large frame to what "
                  "3e9 multiply-adds allow)")
      ->check(kPositive);
  app->add_option("--dq", command->bin_width, "width of the |q| bins (1/length; default 0.05/r_L)")->check(kPositive);
  add_dimension_option(*app, command->dimension);
  add_species_options(*app, command->large_types, command->small_types);
  add_progress_options(*app, command->quiet, command->progress, /*none=*/true);
  return {app, [command](const PetscSession& session) { return run_sq(session, *command); }};
}

}  // namespace jamvib::cli
