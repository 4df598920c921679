#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/parallel/mpi_gather.hpp"
#include "subcommands.hpp"

namespace jamvib::cli {

namespace {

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

}  // namespace

const CLI::Validator kPositive = finite_number(true);
const CLI::Validator kNonNegative = finite_number(false);

void add_dimension_option(CLI::App& app, int& dimension) {
  app.add_option("--dim", dimension, "2 or 3 (default: 2 when all z are equal)")->check(CLI::IsMember({0, 2, 3}));
}

void add_species_options(CLI::App& app, core::SpeciesTypes& species) {
  const auto listed = [](const std::vector<int>& types) {
    std::string text;
    for (int type : types) text += (text.empty() ? "" : " ") + std::to_string(type);
    return text;
  };
  const core::SpeciesTypes defaults;
  app.add_option("--large-types", species.large,
                 "atom types of the large species (default " + listed(defaults.large) + ")");
  app.add_option("--small-types", species.small,
                 "atom types of the small species (default " + listed(defaults.small) + ")");
}

std::string default_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

void check_species(const core::SpeciesTypes& species) {
  if (const int type = species.type_in_both())
    throw UsageError("atom type " + std::to_string(type) +
                     " is in both --large-types and --small-types; a type belongs to one species");
}

void add_contact_options(CLI::App& app, ContactOptions& options) {
  app.add_option("--law", options.law,
                 "contact law: hooke (f = kn delta, default), hertz (f = kn sqrt(R_eff delta) delta: pair "
                 "gran/hertz/history kn, pair granular hertz k) or hertz/material (pair granular hertz/material E nu: "
                 "kn = 4/3 E / (2 (1 - nu^2)))")
      ->check(CLI::IsMember(contact_law_names()));
  options.kn_given = app.add_option("--kn", options.kn, "normal stiffness kn of hooke or hertz (default 1)")
                         ->check(kPositive);
  options.youngs_given =
      app.add_option("--youngs-modulus", options.youngs_modulus, "hertz/material: Young's modulus E")->check(kPositive);
  options.poisson_given = app.add_option("--poisson-ratio", options.poisson_ratio, "hertz/material: Poisson's ratio nu");
  app.add_option("--wall", options.walls,
                 "a flat wall at a box bound (xlo, xhi, ylo, yhi, zlo, zhi) or at AXIS=POSITION (e.g. z=0), along a "
                 "non-periodic axis; repeatable");
  app.add_option("--wall-fix", options.wall_fixes,
                 "ID of a fix wall/gran[/region] ... contacts whose columns f_ID[1] f_ID[5] f_ID[6] f_ID[7] the dump "
                 "holds: its wall contacts; repeatable");
}

ContactModel contact_model(const ContactOptions& options) {
  ContactModel model;
  ContactLawRequest request;
  request.name = options.law;
  if (options.kn_given && options.kn_given->count() > 0) request.kn = options.kn;
  if (options.youngs_given && options.youngs_given->count() > 0) request.youngs_modulus = options.youngs_modulus;
  if (options.poisson_given && options.poisson_given->count() > 0) request.poisson_ratio = options.poisson_ratio;
  model.law = contact_law(request, flag_of);
  for (const std::string& wall : options.walls) model.walls.push_back(WallPlane::parse(wall));
  model.wall_fixes = options.wall_fixes;
  for (std::size_t f = 0; f < options.wall_fixes.size(); ++f) {
    const std::string& fix = options.wall_fixes[f];
    if (fix.empty() || fix.find_first_of(" \t[]") != std::string::npos)
      throw UsageError("--wall-fix '" + fix + "' is not a LAMMPS fix ID");
    if (std::find(options.wall_fixes.begin(), options.wall_fixes.begin() + f, fix) != options.wall_fixes.begin() + f)
      throw UsageError("--wall-fix " + fix + " is given twice (its contacts would count twice)");
  }
  return model;
}

nlohmann::json contact_model_json(const ContactOptions& options, const ContactModel& model) {
  nlohmann::json law = {{"name", options.law}, {"kn", model.law.normal_stiffness()}, {"exponent", model.law.exponent()}};
  if (options.law == "hertz/material") {
    law["youngs_modulus"] = options.youngs_modulus;
    law["poisson_ratio"] = options.poisson_ratio;
  }
  nlohmann::json walls = nlohmann::json::array();
  for (const WallPlane& wall : model.walls) walls.push_back(wall.text());
  return {{"law", law}, {"walls", walls}, {"wall_fixes", options.wall_fixes}};
}

Frame require_frame(FrameStream& stream, long long step, const std::string& what) {
  Frame frame;
  if (!find_frame(stream, step, frame))
    throw UsageError("no " + what + " with timestep " + std::to_string(step) + " in the dumps");
  return frame;
}

std::string flag_of(const std::string& option) {
  // Library option names (the fields of the options structs) that the CLI spells otherwise.
  static const std::map<std::string, std::string> spelled{
      {"alpha_window", "--alpha-window"},   {"bin_width", "--bin-width"},
      {"bins_per_decade", "--bins-per-decade"}, {"count", "--nev"}, {"dimension", "--dim"},
      {"kpm_moments", "--kpm-moments"},     {"kpm_probes", "--kpm-probes"},
      {"memory_limit", "--memory-limit"},   {"poisson_ratio", "--poisson-ratio"},
      {"minimum_contacts", "--zmin"},       {"omega_min", "--omega-min"},
      {"omega_range", "the DOS range (--omega-min, --omega-max)"},
      {"target_omega", "--target-omega"},   {"wall", "--wall"},
      {"youngs_modulus", "--youngs-modulus"}, {"zero_tolerance", "--zero-tol"}};
  const auto found = spelled.find(option);
  return found != spelled.end() ? found->second : "--" + option;
}

void add_resume_option(CLI::App& app, bool& resume) {
  app.add_flag("--resume", resume,
               "go on from the frames an interrupted run with the same options wrote (OUTPUT.checkpoint/; without "
               "--resume a run starts afresh)");
}

nlohmann::json versions_json(bool with_blas) {
  const StackVersions versions = stack_versions();
  nlohmann::json out = {{"jamvib", JAMVIB_VERSION}, {"petsc", versions.petsc}, {"slepc", versions.slepc}};
  if (with_blas) out["blas"] = versions.blas;
  return out;
}

nlohmann::json warnings_json(const FrameStream& stream) {
  return stream.precision_warning().empty() ? nlohmann::json::array()
                                            : nlohmann::json::array({stream.precision_warning()});
}

void print_stream_warning(const FrameStream& stream) {
  if (!stream.precision_warning().empty()) std::cerr << "jamvib: warning: " << stream.precision_warning() << '\n';
}

Progress::Progress(bool quiet, bool asked, bool active)
    : terminal_(isatty(fileno(stderr)) != 0) {
  enabled_ = active && !quiet && (asked || terminal_);
}

void Progress::update(const std::string& text) {
  if (!enabled_) return;
  if (!terminal_) {
    std::cerr << text << '\n';
    return;
  }
  // Blanks over what a longer previous state left on the line.
  std::cerr << '\r' << text << std::string(open_ > text.size() ? open_ - text.size() : 0, ' ') << std::flush;
  open_ = std::max<std::size_t>(text.size(), 1);
}

void Progress::line(const std::string& text) {
  if (!enabled_) return;
  if (open_ > 0) std::cerr << '\r' << std::string(open_, ' ') << '\r';
  open_ = 0;
  std::cerr << text << '\n';
}

void add_progress_options(CLI::App& app, bool& quiet, bool& progress, bool none) {
  const std::string prints = none ? " (" + app.get_name() + " prints none; accepted as by every subcommand)" : "";
  app.add_flag("--quiet", quiet, "no progress on stderr" + prints);
  app.add_flag("--progress", progress,
               "progress on stderr even when it is not a terminal, as whole lines (default: only on a terminal)" +
                   prints);
}

// The records of every rank on rank 0, in frame order. They travel as CBOR, which keeps
// every double exactly.
std::vector<FrameRecord> gather_records(MPI_Comm comm, const std::vector<FrameRecord>& mine) {
  nlohmann::json packed = nlohmann::json::array();
  for (const FrameRecord& record : mine) packed.push_back({record.index, record.row, record.summary});
  const std::vector<std::uint8_t> bytes = nlohmann::json::to_cbor(packed);
  std::vector<int> lengths;
  const std::vector<char> all = gather_on_zero(comm, std::vector<char>(bytes.begin(), bytes.end()), &lengths);
  std::vector<FrameRecord> records;
  std::size_t offset = 0;
  for (int length : lengths) {
    const auto first = reinterpret_cast<const std::uint8_t*>(all.data() + offset);
    for (const auto& entry : nlohmann::json::from_cbor(first, first + length))
      records.push_back({entry[0].get<std::size_t>(), entry[1].get<std::string>(), entry[2]});
    offset += static_cast<std::size_t>(length);
  }
  std::sort(records.begin(), records.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  return records;
}


bool step_selected(const std::vector<long long>& steps, const Frame& frame) {
  return steps.empty() || std::find(steps.begin(), steps.end(), static_cast<long long>(frame.timestep)) != steps.end();
}

void add_distribute_option(CLI::App& app, std::string& distribute) {
  app.add_option("--distribute", distribute,
                 "matrix: every frame over all ranks (default); frames: one frame per rank at a time")
      ->check(CLI::IsMember({"matrix", "frames"}));
}

void add_dump_style_option(CLI::App& app, CLI::Option* dump, std::string& style) {
  app.add_option("--dump-style", style,
                 "names in the --dump: ovito (OVITO's names: radius, Coordination, ...; ITEM: TIME when the input "
                 "had a time; default) or portable (c_ before every column beyond id type x y z, no ITEM: TIME: for "
                 "ASE, which keeps every column, and MDAnalysis, which reads ids, types, positions, box; "
                 "docs/outputs.md)")
      ->check(CLI::IsMember({"ovito", "portable"}))
      ->needs(dump);
}

DumpStyle dump_style(const std::string& style) { return style == "portable" ? DumpStyle::Portable : DumpStyle::Ovito; }

SolveLayout solve_layout(const PetscSession& session, const std::string& distribute) {
  const bool by_frames = distribute == "frames" && session.size() > 1;
  // With frames over ranks each rank solves alone until the gather; otherwise every solve
  // is collective and only the writes are rank 0's own, agreed on per frame.
  return {by_frames,
          FrameDistribution(session.comm(), by_frames ? FrameDistribution::Mode::OneRankPerFrame
                                                      : FrameDistribution::Mode::AllRanksPerFrame),
          by_frames ? PETSC_COMM_SELF : session.comm(), by_frames || session.rank() == 0};
}

}  // namespace jamvib::cli
