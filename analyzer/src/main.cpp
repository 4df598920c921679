// jamvib: the analyzer's command line. It parses arguments and calls the library;
// errors become one line on stderr and a non-zero exit.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "jamvib/analyzer/alpha_law.hpp"
#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/frames.hpp"
#include "jamvib/analyzer/jamming.hpp"
#include "jamvib/analyzer/mpi_gather.hpp"
#include "jamvib/analyzer/nonaffine.hpp"
#include "jamvib/analyzer/output.hpp"
#include "jamvib/analyzer/petsc_session.hpp"
#include "jamvib/analyzer/structure.hpp"
#include "jamvib/analyzer/vibrations.hpp"
#include "jamvib/core/structure_factor.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace {

// CLI11's PositiveNumber prints its range up to DBL_MAX in 310 digits; these say it plainly.
CLI::Validator finite_number(bool positive) {
  return CLI::Validator(
      [positive](std::string& text) {
        double value = 0.0;
        const bool ok = CLI::detail::lexical_cast(text, value) && std::isfinite(value) &&
                        (positive ? value > 0.0 : value >= 0.0);
        if (ok) return std::string();
        return std::string(positive ? "must be a positive finite number" : "must be a finite number >= 0") + ", got " +
               text;
      },
      positive ? "POSITIVE" : "NONNEGATIVE");
}
const CLI::Validator kPositive = finite_number(true), kNonNegative = finite_number(false);

// A type in both species lists would count its atoms twice.
void check_species(const std::vector<int>& large, const std::vector<int>& small) {
  for (int type : large)
    if (std::find(small.begin(), small.end(), type) != small.end())
      throw jamvib::UsageError("atom type " + std::to_string(type) +
                               " is in both --large-types and --small-types; a type belongs to one species");
}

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

struct StructureCommand {
  std::vector<std::string> dumps;
  std::string output;
  std::string summary;
  int dimension = 0;
  bool quiet = false;
  jamvib::StructureOptions options;
};

void add_structure(CLI::App& app, StructureCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "structure", "per frame: n_q, <Z_q>, rattlers, Q6 and partials, Z - Z_iso, pressure, elastic energy ([PGS] Fig. 1) as CSV");
  sub->add_option("dumps", command.dumps, "LAMMPS text dumps (plain or .gz, globs allowed), in timestep order")
      ->required();
  sub->add_option("-o,--output", command.output, "CSV table to write (one row per frame)")->required();
  sub->add_option("--summary", command.summary, "JSON summary to write (default: OUTPUT with .json)");
  sub->add_option("--dim", command.dimension, "2 or 3 (default: 2 when all z are equal)")->check(CLI::IsMember({0, 2, 3}));
  sub->add_option("--degree", command.options.degree, "order L of Q_L")->check(CLI::Range(1, 32));
  sub->add_option("--zmin", command.options.minimum_contacts, "rattlers have fewer contacts (default d + 1)")
      ->check(kNonNegative);
  sub->add_option("--contact-skin", command.options.contact_skin, "extra distance counted as contact")
      ->check(kNonNegative);
  sub->add_option("--kn", command.options.stiffness, "normal stiffness k_n of f = k_n delta")
      ->check(kPositive);
  sub->add_option("--large-types", command.options.large_types, "atom types of the large species (default 1)");
  sub->add_option("--small-types", command.options.small_types, "atom types of the small species (default 2)");
  sub->add_flag("--quiet", command.quiet, "no progress on stderr");
}

// Frames are independent: rank r analyses frames r, r + size, ...; rank 0 writes.
int run_structure(const jamvib::PetscSession& session, StructureCommand& command) {
  check_species(command.options.large_types, command.options.small_types);
  using clock = std::chrono::steady_clock;
  const auto started = clock::now();
  jamvib::FrameStream stream(command.dumps, jamvib::ReadOptions{command.dimension});
  const std::string summary_path =
      command.summary.empty() ? jamvib::with_extension(command.output, ".json") : command.summary;
  jamvib::check_output_paths({command.output, summary_path}, stream.files());
  std::vector<jamvib::StructureResult> rows;
  jamvib::Frame frame;
  jamvib::RankFailure failure;
  double analysis_seconds = 0.0;
  for (std::size_t k = 0; stream.next(frame); ++k) {
    rows.emplace_back();
    if (static_cast<int>(k % session.size()) != session.rank()) continue;
    failure.run([&] {
      const auto begin = clock::now();
      rows.back() = jamvib::analyse_structure(frame, command.options);
      analysis_seconds += std::chrono::duration<double>(clock::now() - begin).count();
    });
    if (!command.quiet && session.rank() == 0) std::cerr << "\rstructure: frame " << k + 1 << std::flush;
  }
  if (!command.quiet && session.rank() == 0) std::cerr << "\rstructure: " << rows.size() << " frames\n";
  failure.agree(session.comm());
  // Each rank filled its own rows; the others are zero, so a sum gathers them.
  const int width = 5 + static_cast<int>(jamvib::core::ContactSummary::kSize) + 4;
  std::vector<double> packed(rows.size() * width, 0.0), gathered(packed.size(), 0.0);
  std::vector<long long> steps(rows.size(), 0), all_steps(rows.size(), 0);  // integers, not doubles: 2^53 + 1 survives
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (static_cast<int>(k % session.size()) != session.rank()) continue;
    const auto& r = rows[k];
    double* row = &packed[k * width];
    steps[k] = r.timestep;
    row[1] = r.dimension;
    row[2] = static_cast<double>(r.particles);
    row[3] = r.phi;
    row[4] = r.time;
    const auto summary = r.summary.as_array();
    std::copy(summary.begin(), summary.end(), row + 5);
    row[width - 4] = r.isostatic_excess;
    row[width - 3] = r.pressure;
    row[width - 2] = r.energy;
    row[width - 1] = r.kinetic_energy;
  }
  MPI_Allreduce(packed.data(), gathered.data(), static_cast<int>(packed.size()), MPI_DOUBLE, MPI_SUM, session.comm());
  MPI_Allreduce(steps.data(), all_steps.data(), static_cast<int>(steps.size()), MPI_LONG_LONG, MPI_SUM, session.comm());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double* row = &gathered[k * width];
    auto& r = rows[k];
    r.timestep = all_steps[k];
    r.dimension = static_cast<int>(row[1]);
    r.particles = static_cast<std::size_t>(row[2]);
    r.phi = row[3];
    r.time = row[4];
    auto& s = r.summary;
    double* fields[] = {&s.q, &s.q_ll, &s.q_ss, &s.q_ls, &s.q_sl, &s.z_mean, &s.z_large, &s.z_small, &s.n_large,
                        &s.n_small, &s.rigid_large, &s.rigid_small, &s.z_rigid, &s.contacts};
    for (std::size_t f = 0; f < jamvib::core::ContactSummary::kSize; ++f) *fields[f] = row[5 + f];
    r.isostatic_excess = row[width - 4];
    r.pressure = row[width - 3];
    r.energy = row[width - 2];
    r.kinetic_energy = row[width - 1];
  }
  if (session.rank() != 0) return 0;
  if (!stream.precision_warning().empty()) std::cerr << "jamvib: warning: " << stream.precision_warning() << '\n';
  jamvib::write_file_atomically(command.output, jamvib::structure_csv(rows));
  const jamvib::StackVersions versions = jamvib::stack_versions();
  nlohmann::json summary = {
      {"command", "structure"},
      {"inputs", stream.files()},
      {"frames", rows.size()},
      {"options",
       {{"degree", command.options.degree},
        {"zmin", command.options.minimum_contacts},
        {"contact_skin", command.options.contact_skin},
        {"kn", command.options.stiffness},
        {"large_types", command.options.large_types},
        {"small_types", command.options.small_types},
        {"dim", command.dimension}}},
      {"versions", {{"jamvib", JAMVIB_VERSION}, {"petsc", versions.petsc}, {"slepc", versions.slepc}}},
      {"mpi_ranks", session.size()},
      {"seconds",
       {{"total", std::chrono::duration<double>(clock::now() - started).count()}, {"analysis_rank0", analysis_seconds}}},
      {"warnings", stream.precision_warning().empty() ? nlohmann::json::array()
                                                      : nlohmann::json::array({stream.precision_warning()})}};
  jamvib::write_file_atomically(summary_path, summary.dump(2) + "\n");
  return 0;
}

struct SqCommand {
  std::vector<std::string> dumps;
  std::string output;
  long long step = -1;
  double q_max = 0.0;      // 1/length; 0: 20 / r_L (r_L the largest radius of the frame)
  double bin_width = 0.0;  // 1/length; 0: 0.05 / r_L
  int dimension = 0;
  std::vector<int> large_types{1}, small_types{2};
  bool quiet = false;
};

template <int Dim>
jamvib::core::StructureFactor frame_structure_factor(const jamvib::Frame& frame, const SqCommand& command) {
  std::vector<Eigen::Matrix<double, Dim, 1>> x(frame.size());
  std::vector<int> species(frame.size(), -1);
  Eigen::Matrix<double, Dim, 1> length;
  for (int d = 0; d < Dim; ++d) length[d] = frame.box.length[d];
  for (std::size_t i = 0; i < frame.size(); ++i) {
    for (int d = 0; d < Dim; ++d) x[i][d] = frame.positions[i][d] - frame.box.lo[d];
    species[i] = jamvib::core::species_of(frame.types[i], command.large_types, command.small_types);
  }
  try {
    return jamvib::core::structure_factor<Dim>(x, species, length, command.q_max, command.bin_width);
  } catch (const std::invalid_argument& error) {
    throw jamvib::UsageError(frame.source + ", timestep " + std::to_string(frame.timestep) + ": " + error.what() +
                             " (--qmax)");
  }
}

int run_sq(const jamvib::PetscSession& session, const SqCommand& command) {
  check_species(command.large_types, command.small_types);
  const auto started = std::chrono::steady_clock::now();
  jamvib::FrameStream stream(command.dumps, jamvib::ReadOptions{command.dimension});
  jamvib::check_output_paths({command.output, jamvib::with_extension(command.output, ".json")}, stream.files());
  jamvib::Frame frame;
  bool found = false;
  while (stream.next(frame))
    if (command.step < 0 || frame.timestep == command.step) {
      found = true;
      break;
    }
  if (!found) throw jamvib::UsageError("no frame with timestep " + std::to_string(command.step) + " in the dumps");
  if (session.rank() != 0) return 0;
  // Defaults in units of the large radius, so that S(q) of a rescaled packing is the same
  // function of q r_L.
  SqCommand resolved = command;
  const double r_large = frame.radii.empty() ? 1.0 : *std::max_element(frame.radii.begin(), frame.radii.end());
  if (resolved.q_max == 0.0) resolved.q_max = 20.0 / r_large;
  if (resolved.bin_width == 0.0) resolved.bin_width = 0.05 / r_large;
  const auto s = frame.dimension == 2 ? frame_structure_factor<2>(frame, resolved) : frame_structure_factor<3>(frame, resolved);
  std::string csv = "q_lo,q_hi,q,wavevectors,S_LL,S_SS,S_mix,S\n";
  char line[512];
  for (std::size_t b = 0; b < s.s_total.size(); ++b) {
    if (s.wavevectors[b] == 0) continue;
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%ld,%.17g,%.17g,%.17g,%.17g\n", s.q_lo[b], s.q_hi[b],
                  0.5 * (s.q_lo[b] + s.q_hi[b]), s.wavevectors[b], s.s_ll[b], s.s_ss[b], s.s_mix[b], s.s_total[b]);
    csv += line;
  }
  jamvib::write_file_atomically(command.output, csv);
  const nlohmann::json summary = {
      {"command", "sq"}, {"input", frame.source}, {"timestep", frame.timestep}, {"particles", frame.size()},
      {"phi", frame.packing_fraction()}, {"q_max", resolved.q_max}, {"bin_width", resolved.bin_width},
      {"normalisation", "1/N; S = S_LL + S_SS + 2 S_mix"},
      {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()}};
  jamvib::write_file_atomically(jamvib::with_extension(command.output, ".json"), summary.dump(2) + "\n");
  return 0;
}

struct ChiCommand {
  std::vector<std::string> dumps;
  std::string reference, output, per_atom;
  long long reference_step = -1;
  double cutoff = 0.0, radius_factor = 1.2;
  bool contacts = false, current = false, quiet = false;
  int dimension = 0;
  jamvib::NonaffineOptions options;
};

// X_q per frame against one reference frame (e.g. the phi_max frame): frames over ranks.
int run_chi(const jamvib::PetscSession& session, ChiCommand& command) {
  check_species(command.options.large_types, command.options.small_types);
  if (command.cutoff > 0.0) {
    command.options.region = jamvib::NonaffineOptions::Region::Cutoff;
    command.options.value = command.cutoff;
  } else if (command.contacts) {
    command.options.region = jamvib::NonaffineOptions::Region::Contacts;
  } else {
    command.options.region = jamvib::NonaffineOptions::Region::Radius;
    command.options.value = command.radius_factor;
  }
  command.options.neighbors_in_reference = !command.current;
  jamvib::Frame reference;
  std::vector<std::string> inputs;
  {
    jamvib::FrameStream stream({command.reference}, jamvib::ReadOptions{command.dimension});
    inputs = stream.files();
    bool found = false;
    while (stream.next(reference))
      if (command.reference_step < 0 || reference.timestep == command.reference_step) {
        found = true;
        break;
      }
    if (!found) throw jamvib::UsageError("no reference frame with timestep " + std::to_string(command.reference_step));
  }
  jamvib::FrameStream stream(command.dumps, jamvib::ReadOptions{command.dimension});
  inputs.insert(inputs.end(), stream.files().begin(), stream.files().end());
  jamvib::check_output_paths({command.output}, inputs);
  std::vector<std::array<double, 7>> rows;
  std::vector<long long> steps;
  jamvib::Frame frame;
  jamvib::RankFailure failure;
  for (std::size_t k = 0; stream.next(frame); ++k) {
    rows.push_back({});
    steps.push_back(0);
    if (static_cast<int>(k % session.size()) != session.rank()) continue;
    failure.run([&] {
      const jamvib::NonaffineResult r = jamvib::analyse_nonaffine(reference, frame, command.options);
      if (!command.per_atom.empty()) {
        std::string table = frame.dimension == 2 ? "id,type,x,y,chi\n" : "id,type,x,y,z,chi\n";
        char line[256];
        for (std::size_t i = 0; i < frame.size(); ++i) {
          const auto& x = frame.positions[i];
          if (frame.dimension == 2)
            std::snprintf(line, sizeof line, "%lld,%d,%.17g,%.17g,%.17g\n", static_cast<long long>(frame.ids[i]), frame.types[i],
                          x[0], x[1], r.chi[i]);
          else
            std::snprintf(line, sizeof line, "%lld,%d,%.17g,%.17g,%.17g,%.17g\n", static_cast<long long>(frame.ids[i]),
                          frame.types[i], x[0], x[1], x[2], r.chi[i]);
          table += line;
        }
        jamvib::write_file_atomically(command.per_atom + "." + std::to_string(frame.timestep) + ".csv", table);
      }
      rows.back() = {0.0, frame.packing_fraction(), r.total, r.large, r.small, r.mean, static_cast<double>(r.invalid)};
      steps.back() = r.timestep;
    });
  }
  failure.agree(session.comm());
  std::vector<double> packed(rows.size() * 7), gathered(rows.size() * 7);
  std::vector<long long> all_steps(steps.size());
  for (std::size_t k = 0; k < rows.size(); ++k) std::copy(rows[k].begin(), rows[k].end(), packed.begin() + 7 * k);
  MPI_Allreduce(packed.data(), gathered.data(), static_cast<int>(packed.size()), MPI_DOUBLE, MPI_SUM, session.comm());
  MPI_Allreduce(steps.data(), all_steps.data(), static_cast<int>(steps.size()), MPI_LONG_LONG, MPI_SUM, session.comm());
  if (session.rank() != 0) return 0;
  std::string csv = "step,phi,X,X_L,X_S,mean_chi,invalid\n";
  char line[512];
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double* r = &gathered[7 * k];
    std::snprintf(line, sizeof line, "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%lld\n", all_steps[k], r[1],
                  r[2], r[3], r[4], r[5], static_cast<long long>(r[6]));
    csv += line;
  }
  jamvib::write_file_atomically(command.output, csv);
  return 0;
}

struct ModesCommand {
  std::vector<std::string> dumps;
  std::string output;
  std::string method = "auto";
  std::string masses = "unit";
  std::string alpha_estimator = "bins";
  std::vector<long long> steps;
  std::vector<double> window, alpha_window;
  double memory_limit_gib = 0.0;
  bool linear = false, unstressed = false, keep_rattlers = false, quiet = false, vectors = false;
  std::string distribute = "matrix";
  std::string export_matrix;
  int dimension = 0;
  CLI::Option* nev_given = nullptr;
  CLI::Option* target_given = nullptr;
  jamvib::ModesOptions options;
};

void add_modes(CLI::App& app, ModesCommand& command) {
  CLI::App* sub = app.add_subcommand(
      "modes", "dynamical matrix spectrum per frame: DOS g(omega), zero/negative modes, low-omega exponent alpha, "
               "eigenvectors near a target omega ([PGS] Figs. 3-5)");
  auto& o = command.options;
  sub->add_option("dumps", command.dumps, "LAMMPS text dumps (plain or .gz, globs allowed)")->required();
  sub->add_option("-o,--output", command.output,
                  "output prefix: PREFIX.csv (one row per frame), PREFIX.json, PREFIX.<step>.{dos,eigenvalues,modes}.csv")
      ->required();
  sub->add_option("--method", command.method, "auto, dense, lowest, window, inertia, target or kpm (default auto)")
      ->check(CLI::IsMember({"auto", "dense", "lowest", "window", "inertia", "target", "kpm"}));
  CLI::Option* nev = sub->add_option("--nev", o.count,
                                     "lowest/target: number of modes K (default 100); auto: also the K lowest modes "
                                     "beside the counts (default none)")
                          ->check(kNonNegative);
  command.nev_given = nev;
  command.target_given =
      sub->add_option("--target-omega", o.target_omega, "target: frequency the modes are nearest to (default 0.05)");
  sub->add_option("--window", command.window, "window: omega_a omega_b")->expected(2);
  sub->add_option("--bins", o.bins,
                  "DOS bins spread evenly over [--omega-min, --omega-max] (default: log bins on the alpha grid, "
                  "--bins-per-decade per decade; 40 with --linear)")
      ->check(kPositive);
  sub->add_option("--bins-per-decade", o.bins_per_decade,
                  "log bins per decade of the grid omega_0 10^((k+1/2)/B) that alpha and the default DOS use (default 10)")
      ->check(CLI::Range(1, 1000));
  sub->add_option("--kpm-moments", o.kpm_moments, "kpm: Chebyshev moments, even (default 1024)")
      ->check(kPositive);
  sub->add_option("--kpm-probes", o.kpm_probes, "kpm: random probe vectors (default 8)")->check(kPositive);
  sub->add_flag("--linear", command.linear, "linear DOS bins (default logarithmic)");
  sub->add_option("--omega-min", o.omega_min, "lowest DOS edge (default 1e-3 omega_max, 0 with --linear)");
  sub->add_option("--omega-max", o.omega_max, "highest DOS edge (default sqrt(||D||_inf): above every mode)");
  sub->add_option("--zero-tol", o.zero_tolerance, "|lambda| <= tol ||D||_inf is a zero mode (default 1e-10)");
  sub->add_option("--alpha-window", command.alpha_window,
                  "alpha's window in units of omega_0 = sqrt(k_n/m_L), snapped to the grid (default 0.02 1)")
      ->expected(2);
  sub->add_option("--alpha-estimator", command.alpha_estimator,
                  "bins (Poisson likelihood on the grid's bin counts, default), cumulative (log N against log omega "
                  "at every mode) or none (the DOS only: no counts for alpha)")
      ->check(CLI::IsMember({"bins", "cumulative", "none"}));
  sub->add_option("--bootstrap", o.bootstrap, "cumulative: bootstrap replicates for alpha's error (default 200)")
      ->check(kNonNegative);
  sub->add_option("--tol", o.settings.tolerance, "eigensolver relative tolerance (default 1e-10)")
      ->check(kPositive);
  sub->add_option("--max-it", o.settings.max_iterations, "eigensolver iteration limit (default SLEPc's)")
      ->check(kNonNegative);
  sub->add_flag("--vectors", command.vectors, "write eigenvectors per atom (the --nev modes nearest --target-omega)");
  sub->add_option("--kn", o.matrix.stiffness, "normal stiffness k_n (default 1)")->check(kPositive);
  sub->add_flag("--unstressed", command.unstressed, "drop the (f/r)(I - nn) stress term");
  sub->add_flag("--keep-rattlers", command.keep_rattlers, "keep rattlers in the matrix (their zero modes included)");
  sub->add_option("--zmin", o.matrix.minimum_contacts, "rattlers have fewer contacts (default d + 1)")
      ->check(kNonNegative);
  sub->add_option("--masses", command.masses, "unit (the paper's choice, default), dump (mass column) or density")
      ->check(CLI::IsMember({"unit", "dump", "density"}));
  sub->add_option("--density", o.matrix.density, "with --masses density: m = rho * area (volume in 3d)")
      ->check(kPositive);
  sub->add_option("--memory-limit", command.memory_limit_gib, "dense: refuse above this many GiB (default half the RAM)")
      ->check(kNonNegative);
  sub->add_option("--auto-dense-dofs", o.auto_dense_dofs, "auto: dense up to this many degrees of freedom (default 2000)")
      ->check(kNonNegative);
  sub->add_option("--step", command.steps, "analyse only these timesteps (repeatable)");
  sub->add_option("--export-matrix", command.export_matrix,
                  "also write each frame's dynamical matrix as Matrix Market: PREFIX.<step>.mtx (give the PREFIX)");
  sub->add_option("--distribute", command.distribute,
                  "matrix: every frame over all ranks (default); frames: one frame per rank at a time")
      ->check(CLI::IsMember({"matrix", "frames"}));
  sub->add_option("--dim", command.dimension, "2 or 3 (default: 2 when all z are equal)")->check(CLI::IsMember({0, 2, 3}));
  sub->add_flag("--quiet", command.quiet, "no progress on stderr");
}

int run_modes(const jamvib::PetscSession& session, ModesCommand& command) {
  using clock = std::chrono::steady_clock;
  const auto started = clock::now();
  auto& o = command.options;
  o.method = jamvib::parse_modes_method(command.method);
  o.log_bins = !command.linear;
  o.matrix.stressed = !command.unstressed;
  o.matrix.remove_rattlers = !command.keep_rattlers;
  o.matrix.masses = command.masses == "dump"      ? jamvib::DynamicalMatrixOptions::Masses::Dump
                    : command.masses == "density" ? jamvib::DynamicalMatrixOptions::Masses::Density
                                                  : jamvib::DynamicalMatrixOptions::Masses::Unit;
  o.memory_limit_bytes = command.memory_limit_gib * 1073741824.0;
  o.settings.vectors = command.vectors || o.method == jamvib::ModesMethod::Target;
  if (!command.window.empty()) {
    if (o.method != jamvib::ModesMethod::Window)
      throw jamvib::UsageError("--window applies to --method window only (the method is " + command.method + ")");
    o.window_lower = command.window[0];
    o.window_upper = command.window[1];
  } else if (o.method == jamvib::ModesMethod::Window) {
    throw jamvib::UsageError("--method window needs --window omega_a omega_b");
  }
  if (command.target_given && command.target_given->count() > 0 && !o.settings.vectors)  // target implies vectors
    throw jamvib::UsageError("--target-omega applies to --method target (or --vectors) only");
  if (!command.alpha_window.empty()) {
    o.alpha_lower = command.alpha_window[0];
    o.alpha_upper = command.alpha_window[1];
  }
  o.alpha_estimator = jamvib::parse_alpha_estimator(command.alpha_estimator);
  if (o.method == jamvib::ModesMethod::Auto && command.nev_given && command.nev_given->count() > 0) o.auto_lowest = o.count;
  if ((o.method == jamvib::ModesMethod::Lowest || o.method == jamvib::ModesMethod::Target) && o.count < 1)
    throw jamvib::UsageError("--method " + command.method + " needs --nev >= 1");
  jamvib::check_modes_options(o);

  const bool by_frames = command.distribute == "frames" && session.size() > 1;
  const MPI_Comm solve_comm = by_frames ? PETSC_COMM_SELF : session.comm();
  jamvib::FrameStream stream(command.dumps, jamvib::ReadOptions{command.dimension});
  jamvib::check_output_paths({command.output + ".csv", command.output + ".json"}, stream.files());
  std::string my_rows, my_json;
  std::size_t frames = 0;
  jamvib::Frame frame;
  jamvib::RankFailure failure;
  for (std::size_t k = 0; stream.next(frame);) {
    if (!command.steps.empty() &&
        std::find(command.steps.begin(), command.steps.end(), static_cast<long long>(frame.timestep)) == command.steps.end())
      continue;
    const std::size_t index = k++;
    ++frames;
    if (by_frames && static_cast<int>(index % session.size()) != session.rank()) continue;
    // With frames over ranks this rank works alone until the gather below; otherwise the
    // solve is collective and only the writes are rank 0's own, agreed on per frame.
    failure.run([&] {
      const auto begin = clock::now();
      jamvib::ModesOptions frame_options = o;
      if (!command.export_matrix.empty())
        frame_options.matrix_market = command.export_matrix + "." + std::to_string(frame.timestep) + ".mtx";
      const jamvib::ModesResult result = jamvib::analyse_modes(solve_comm, frame, frame_options);
      const bool writer = by_frames || session.rank() == 0;
      if (writer) {
        const std::string stem = command.output + "." + std::to_string(frame.timestep);
        if (!result.dos.edges.empty()) jamvib::write_file_atomically(stem + ".dos.csv", jamvib::dos_csv(result));
        if (!result.solution.eigenvalues.empty())
          jamvib::write_file_atomically(stem + ".eigenvalues.csv", jamvib::eigenvalues_csv(result));
        if (o.settings.vectors && !result.solution.vectors.empty())
          jamvib::write_file_atomically(
              stem + ".modes.csv",
              jamvib::mode_vectors_csv(result, frame, jamvib::modes_near(result, o.target_omega, o.count)));
        my_rows += std::to_string(index) + " " + jamvib::modes_table_row(result);
        my_json += jamvib::modes_json(result) + "\n\x1e";
        if (!command.quiet) {
          std::cerr << "modes: step " << frame.timestep << ": " << result.method << ", " << result.dofs << " dofs, "
                    << result.zero_modes << " zero modes";
          if (result.alpha.valid) std::cerr << ", alpha = " << result.alpha.alpha << " +- " << result.alpha.error;
          std::cerr << " (" << std::chrono::duration<double>(clock::now() - begin).count() << " s)\n";
          for (const std::string& warning : result.warnings) std::cerr << "jamvib: warning: step " << frame.timestep << ": " << warning << '\n';
          if (!result.message.empty()) std::cerr << "jamvib: step " << frame.timestep << ": " << result.message << '\n';
        }
      }
    });
    if (!by_frames) failure.agree(session.comm());
  }
  failure.agree(session.comm());
  if (frames == 0) throw jamvib::UsageError("no frame to analyse (check the dumps and --step)");
  // Rows come back as "index row"; order them by frame index.
  std::vector<std::string> row_parts = jamvib::gather_strings_on_zero(session.comm(), by_frames || session.rank() == 0 ? my_rows : "");
  std::vector<std::string> json_parts = jamvib::gather_strings_on_zero(session.comm(), by_frames || session.rank() == 0 ? my_json : "");
  if (session.rank() != 0) return 0;
  std::vector<std::pair<std::size_t, std::string>> rows;
  std::vector<std::pair<std::size_t, nlohmann::json>> per_frame;
  for (std::size_t r = 0; r < row_parts.size(); ++r) {
    std::size_t position = 0;
    std::vector<std::size_t> indices;
    while (position < row_parts[r].size()) {
      const std::size_t end = row_parts[r].find('\n', position);
      const std::string line = row_parts[r].substr(position, end - position + 1);
      const std::size_t space = line.find(' ');
      indices.push_back(std::stoul(line.substr(0, space)));
      rows.emplace_back(indices.back(), line.substr(space + 1));
      position = end + 1;
    }
    std::size_t begin = 0, n = 0;
    for (std::size_t end; (end = json_parts[r].find('\x1e', begin)) != std::string::npos; begin = end + 1)
      per_frame.emplace_back(indices.at(n++), nlohmann::json::parse(json_parts[r].substr(begin, end - begin)));
  }
  std::sort(rows.begin(), rows.end());
  std::sort(per_frame.begin(), per_frame.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::string table = jamvib::modes_table_header();
  for (const auto& row : rows) table += row.second;
  jamvib::write_file_atomically(command.output + ".csv", table);
  nlohmann::json frames_json = nlohmann::json::array();
  for (auto& entry : per_frame) frames_json.push_back(std::move(entry.second));
  const jamvib::StackVersions versions = jamvib::stack_versions();
  const nlohmann::json summary = {
      {"command", "modes"},
      {"inputs", stream.files()},
      {"options",
       {{"method", command.method},
        {"nev", o.count},
        {"target_omega", o.target_omega},
        {"window", command.window},
        {"bins", o.bins},
        {"log_bins", o.log_bins},
        {"omega_min", o.omega_min},
        {"omega_max", o.omega_max},
        {"zero_tolerance", o.zero_tolerance},
        {"bins_per_decade", o.bins_per_decade},
        {"alpha_estimator", command.alpha_estimator},
        {"alpha_window_in_omega_0", {o.alpha_lower, o.alpha_upper}},
        {"tolerance", o.settings.tolerance},
        {"kn", o.matrix.stiffness},
        {"stressed", o.matrix.stressed},
        {"rattlers_removed", o.matrix.remove_rattlers},
        {"masses", command.masses},
        {"distribute", by_frames ? "frames" : "matrix"}}},
      {"versions", {{"jamvib", JAMVIB_VERSION}, {"petsc", versions.petsc}, {"slepc", versions.slepc}, {"blas", versions.blas}}},
      {"mpi_ranks", session.size()},
      {"frames", frames_json},
      {"seconds_total", std::chrono::duration<double>(clock::now() - started).count()},
      {"warnings", stream.precision_warning().empty() ? nlohmann::json::array()
                                                      : nlohmann::json::array({stream.precision_warning()})}};
  jamvib::write_file_atomically(command.output + ".json", summary.dump(2) + "\n");
  if (!stream.precision_warning().empty()) std::cerr << "jamvib: warning: " << stream.precision_warning() << '\n';
  return 0;
}

nlohmann::json law_json(const jamvib::AlphaLawFit& fit) {
  if (!fit.valid) return {{"valid", false}, {"points", fit.points}, {"note", fit.note}};
  nlohmann::json out = {{"valid", true},
                        {"law", fit.law == jamvib::AlphaLaw::Offset ? "alpha0 + A dphi^nu" : "alpha0 dphi^nu"},
                        {"alpha0", fit.alpha0},
                        {"alpha0_error", fit.alpha0_error},
                        {"nu", fit.nu},
                        {"nu_error", fit.nu_error},
                        {"chi2_reduced", fit.chi2_reduced},
                        {"points", fit.points},
                        {"note", fit.note}};
  if (fit.law == jamvib::AlphaLaw::Offset) {
    out["A"] = fit.amplitude;
    out["A_error"] = fit.amplitude_error;
  }
  return out;
}

nlohmann::json density_json(const jamvib::BranchDensity& density) {
  auto point = [](const jamvib::JammingPoint& p) {
    return p.found ? nlohmann::json{{"phi", p.phi}, {"peak_slope", p.peak_slope}, {"grid_spacing", p.grid_spacing}}
                   : nlohmann::json(nullptr);
  };
  const bool found = density.found;
  return {{"phi", found ? nlohmann::json(density.phi) : nlohmann::json(nullptr)},
          {"uncertainty", density.uncertainty},
          {"half_rise_phi", std::isfinite(density.midpoint) ? nlohmann::json(density.midpoint) : nlohmann::json(nullptr)},
          {"large", point(density.large)},
          {"small", point(density.small)}};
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
  StructureCommand structure;
  add_structure(app, structure);
  ChiCommand chi;
  CLI::App* chi_app = app.add_subcommand("chi", "cumulative nonaffine parameter X, X_L, X_S per frame against a reference frame");
  chi_app->add_option("dumps", chi.dumps, "frames to analyse (plain or .gz, globs allowed)")->required();
  chi_app->add_option("--reference", chi.reference, "dump holding the reference frame (e.g. phi_max)")->required();
  chi_app->add_option("--reference-step", chi.reference_step, "timestep of the reference frame (default: its first)");
  chi_app->add_option("-o,--output", chi.output, "CSV table to write")->required();
  CLI::Option* chi_cutoff =
      chi_app->add_option("--cutoff", chi.cutoff, "neighbourhood: closer than this distance")->check(kPositive);
  CLI::Option* chi_radius =
      chi_app->add_option("--radius", chi.radius_factor, "neighbourhood: closer than F (r_i + r_j) (default 1.2)")
          ->check(kPositive);
  CLI::Option* chi_contacts = chi_app->add_flag("--contacts", chi.contacts, "neighbourhood: the contacts");
  chi_cutoff->excludes(chi_radius)->excludes(chi_contacts);
  chi_radius->excludes(chi_contacts);
  chi_app->add_flag("--quiet", chi.quiet, "no progress on stderr (chi prints none; accepted as by every subcommand)");
  chi_app->add_option("--per-atom", chi.per_atom, "also write chi per atom: PREFIX.<step>.csv (id, type, x, y, chi)");
  chi_app->add_flag("--current", chi.current, "choose neighbours in the current frame, not the reference");
  chi_app->add_flag("--normalize", chi.options.normalize, "divide chi by the number of neighbours");
  chi_app->add_option("--dim", chi.dimension, "2 or 3 (default: 2 when all z are equal)")->check(CLI::IsMember({0, 2, 3}));
  chi_app->add_option("--large-types", chi.options.large_types, "atom types of the large species (default 1)");
  chi_app->add_option("--small-types", chi.options.small_types, "atom types of the small species (default 2)");
  SqCommand sq;
  CLI::App* sq_app = app.add_subcommand("sq", "partial structure factors S_LL, S_SS, S_mix and S(q) of one frame ([PGS] Sec. III)");
  sq_app->add_option("dumps", sq.dumps, "LAMMPS text dumps (plain or .gz, globs allowed)")->required();
  sq_app->add_option("-o,--output", sq.output, "CSV table to write (one row per |q| bin)")->required();
  sq_app->add_option("--step", sq.step, "timestep of the frame (default: the first)");
  sq_app->add_option("--qmax", sq.q_max, "largest |q| (1/length; default 20/r_L, r_L the largest radius)")->check(kPositive);
  sq_app->add_option("--dq", sq.bin_width, "width of the |q| bins (1/length; default 0.05/r_L)")->check(kPositive);
  sq_app->add_option("--dim", sq.dimension, "2 or 3 (default: 2 when all z are equal)")->check(CLI::IsMember({0, 2, 3}));
  sq_app->add_option("--large-types", sq.large_types, "atom types of the large species (default 1)");
  sq_app->add_option("--small-types", sq.small_types, "atom types of the small species (default 2)");
  sq_app->add_flag("--quiet", sq.quiet, "no progress on stderr (sq prints none; accepted as by every subcommand)");
  ModesCommand modes;
  add_modes(app, modes);
  std::string alpha_table, alpha_jamming, alpha_quenched, alpha_law = "power", alpha_output;
  CLI::App* alpha_app = app.add_subcommand(
      "alpha", "fits of alpha(dphi) per branch ([PGS] Fig. 4): alpha0 dphi^nu (power) or alpha0 + A dphi^nu (offset)");
  alpha_app->add_option("table", alpha_table, "CSV written by `jamvib modes` (frames in cycle order)")->required();
  alpha_app->add_option("--jamming", alpha_jamming, "JSON written by `jamvib jamming` (phi_J, phi_uJ)")->required();
  alpha_app->add_option("--quenched-jamming", alpha_quenched,
                        "JSON of `jamvib jamming --on pressure` on quenched frames: a third choice of (phi_J, phi_uJ) "
                        "for the sensitivity of nu");
  alpha_app->add_option("--law", alpha_law, "power (bidisperse, default) or offset (monodisperse)")
      ->check(CLI::IsMember({"power", "offset"}));
  alpha_app->add_option("-o,--output", alpha_output, "JSON to write; the per-frame dphi table goes beside it as CSV")
      ->required();
  std::string jamming_table, jamming_on = "rigid", jamming_output;
  double jamming_bin = 0.002;
  CLI::App* jamming = app.add_subcommand(
      "jamming", "phi_J and phi_uJ from a `jamvib structure` table: peak of dn/dphi by the five-point stencil");
  jamming->add_option("table", jamming_table, "CSV written by `jamvib structure`")->required();
  jamming->add_option("--on", jamming_on,
                      "rigid (non-rattler fractions, default), contact (n_q) or pressure (quenched frames: the "
                      "pressure extrapolated to zero)");
  jamming->add_option("-o,--output", jamming_output, "JSON file to write (default: stdout only)");
  jamming->add_option("--bin-width", jamming_bin, "average frames in phi bins of this width first (default 0.002; 0: none)")
      ->check(kNonNegative);

  std::vector<std::string> own_args(split.own.rbegin(), split.own.rend() - 1);
  try {
    app.parse(own_args);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  }

  // PETSc's own failure here is a traceback from PetscInitialize: check the file first.
  for (std::size_t k = 0; k + 1 < split.petsc.size(); ++k)
    if (split.petsc[k] == "-options_file" && !std::ifstream(split.petsc[k + 1])) {
      std::cerr << "jamvib: -options_file " << split.petsc[k + 1] << ": cannot open the PETSc options file\n";
      return 1;
    }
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
    if (*info) return run_info(session);
    if (app.got_subcommand("structure")) return run_structure(session, structure);
    if (*sq_app) return run_sq(session, sq);
    if (*chi_app) return run_chi(session, chi);
    if (app.got_subcommand("modes")) return run_modes(session, modes);
    if (*alpha_app) {
      std::vector<std::string> alpha_inputs{alpha_table, alpha_jamming};
      if (!alpha_quenched.empty()) alpha_inputs.push_back(alpha_quenched);
      jamvib::check_output_paths({alpha_output, jamvib::with_extension(alpha_output, ".csv")}, alpha_inputs);
      auto read_json = [](const std::string& path) {
        std::ifstream in(path);
        if (!in) throw jamvib::InputError(path, 0, "cannot open the jamming summary");
        try {
          return nlohmann::json::parse(in);
        } catch (const nlohmann::json::exception& error) {
          throw jamvib::InputError(path, 0, std::string("not JSON: ") + error.what());
        }
      };
      // The density of one branch under `field` ("phi" or "half_rise_phi"); NaN when absent.
      auto density = [](const nlohmann::json& jam, const char* key, const char* field) {
        return jam.contains(key) && jam[key].contains(field) && jam[key][field].is_number() ? jam[key][field].get<double>()
                                                                                            : std::nan("");
      };
      const nlohmann::json jam = read_json(alpha_jamming);
      const double phi_j = density(jam, "phi_J", "phi"), phi_uj = density(jam, "phi_uJ", "phi");
      if (!std::isfinite(phi_j) || !std::isfinite(phi_uj))
        throw jamvib::InputError(alpha_jamming, 0, "no phi_J.phi or phi_uJ.phi (was the density found?)");
      std::vector<jamvib::JammingChoice> choices{{"peak of dn/dphi", phi_j, phi_uj}};
      const double half_j = density(jam, "phi_J", "half_rise_phi"), half_uj = density(jam, "phi_uJ", "half_rise_phi");
      if (std::isfinite(half_j) && std::isfinite(half_uj)) choices.push_back({"half-rise", half_j, half_uj});
      if (!alpha_quenched.empty()) {
        const nlohmann::json quenched = read_json(alpha_quenched);
        const double q_j = density(quenched, "phi_J", "phi"), q_uj = density(quenched, "phi_uJ", "phi");
        if (!std::isfinite(q_j) || !std::isfinite(q_uj))
          throw jamvib::InputError(alpha_quenched, 0, "no phi_J.phi or phi_uJ.phi");
        choices.push_back({"quenched pressure -> 0", q_j, q_uj});
      }
      const jamvib::AlphaLaw law = alpha_law == "offset" ? jamvib::AlphaLaw::Offset : jamvib::AlphaLaw::Power;
      const jamvib::CsvTable modes_table = jamvib::read_modes_table(alpha_table);
      const jamvib::AlphaBranches fits = jamvib::fit_alpha_branches(modes_table, phi_j, phi_uj, law);
      const std::vector<jamvib::AlphaSensitivity> sensitivity = jamvib::alpha_sensitivity(modes_table, choices, law);
      nlohmann::json rows = nlohmann::json::array(), range = nlohmann::json::object();
      for (const char* branch : {"compression", "decompression"}) {
        double low = HUGE_VAL, high = -HUGE_VAL;
        for (const auto& row : sensitivity) {
          const jamvib::AlphaLawFit& fit = std::string(branch) == "compression" ? row.compression : row.decompression;
          if (fit.valid) low = std::min(low, fit.nu), high = std::max(high, fit.nu);
        }
        range[branch] = low <= high ? nlohmann::json({low, high}) : nlohmann::json(nullptr);
      }
      for (const auto& row : sensitivity)
        rows.push_back({{"alpha_column", row.column}, {"window", row.window}, {"densities", row.densities},
                        {"phi_J", row.phi_jamming}, {"phi_uJ", row.phi_unjamming},
                        {"compression", law_json(row.compression)}, {"decompression", law_json(row.decompression)}});
      if (session.rank() == 0) {
        const nlohmann::json out = {{"table", alpha_table}, {"phi_J", phi_j}, {"phi_uJ", phi_uj},
                                    {"compression", law_json(fits.compression)},
                                    {"decompression", law_json(fits.decompression)},
                                    {"nu_range", range},
                                    {"sensitivity", rows}};
        jamvib::write_file_atomically(jamvib::with_extension(alpha_output, ".csv"), fits.csv);
        jamvib::write_file_atomically(alpha_output, out.dump(2) + "\n");
        std::cout << out.dump(2) << '\n';
      }
      return 0;
    }
    if (*jamming) {
      if (!jamming_output.empty()) jamvib::check_output_paths({jamming_output}, {jamming_table});
      const jamvib::JammingReport report = jamvib::jamming_from_table(jamming_table, jamming_on, jamming_bin);
      const nlohmann::json out = {{"table", jamming_table},
                                  {"on", report.on},
                                  {"detected_on", report.on == "rigid"     ? "rigid (non-rattler) fraction"
                                                  : report.on == "contact" ? "fraction with a contact"
                                                                           : "pressure of quenched frames, extrapolated to 0"},
                                  {"bin_width", report.bin_width},
                                  {"phi_J", density_json(report.jamming)},
                                  {"phi_uJ", density_json(report.unjamming)}};
      if (session.rank() == 0) {
        std::cout << out.dump(2) << '\n';
        if (!jamming_output.empty()) jamvib::write_file_atomically(jamming_output, out.dump(2) + "\n");
      }
      return 0;
    }
  } catch (const std::exception& error) {
    // Agreed errors and errors of the input or the options arise on every rank alike (every
    // rank reads every frame): said once, by rank 0. Anything else is said where it arose.
    const bool everywhere = dynamic_cast<const jamvib::CollectiveError*>(&error) ||
                            dynamic_cast<const jamvib::InputError*>(&error) ||
                            dynamic_cast<const jamvib::UsageError*>(&error);
    if (rank == 0 || !everywhere) std::cerr << "jamvib: " << error.what() << '\n';
    return 1;
  }
  return 0;
}
