#pragma once
// The jamvib command line: one file per subcommand (register_X adds its options to the
// parser and returns how to run it), and what they share. The CLI parses arguments and
// calls the analyzer library; it holds no analysis of its own.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

#include "jamvib/analyzer/structure/contact_network.hpp"
#include "jamvib/analyzer/io/frames.hpp"
#include "jamvib/analyzer/io/frames_over_ranks.hpp"
#include "jamvib/analyzer/io/per_atom_dump.hpp"
#include "jamvib/analyzer/parallel/petsc_session.hpp"
#include "jamvib/core/geometry/species.hpp"

namespace jamvib::cli {

// A registered subcommand: CLI11 fills its options; `run` executes it after parsing.
struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int(const PetscSession&)> run;
};

Subcommand register_info(CLI::App& parent);
Subcommand register_structure(CLI::App& parent);
Subcommand register_chi(CLI::App& parent);
Subcommand register_sq(CLI::App& parent);
Subcommand register_modes(CLI::App& parent);
Subcommand register_moduli(CLI::App& parent);
Subcommand register_alpha(CLI::App& parent);
Subcommand register_jamming(CLI::App& parent);
Subcommand register_states(CLI::App& parent);
Subcommand register_summary(CLI::App& parent);

// Validators with plain messages (CLI11's PositiveNumber prints its range up to DBL_MAX
// in 310 digits).
extern const CLI::Validator kPositive;
extern const CLI::Validator kNonNegative;

// --resume, as the multi-frame subcommands that save their frames have it (checkpoint.hpp).
void add_resume_option(CLI::App& app, bool& resume);
// --dim, --large-types and --small-types, as every frame-reading subcommand has them.
void add_dimension_option(CLI::App& app, int& dimension);
void add_species_options(CLI::App& app, core::SpeciesTypes& species);
// The contact law and the walls (--law, --kn, --youngs-modulus, --poisson-ratio, --wall,
// --wall-fix), as structure and modes take them: contact_model() checks them together.
struct ContactOptions {
  std::string law = "hooke";
  double kn = 1.0, youngs_modulus = 0.0, poisson_ratio = 0.0;
  std::vector<std::string> walls, wall_fixes;
  CLI::Option *kn_given = nullptr, *youngs_given = nullptr, *poisson_given = nullptr;
};
void add_contact_options(CLI::App& app, ContactOptions& options);
ContactModel contact_model(const ContactOptions& options);
// The law with its parameters as given, and the walls, for a JSON summary.
nlohmann::json contact_model_json(const ContactOptions& options, const ContactModel& model);

// A type in both species lists would count its atoms twice.
void check_species(const core::SpeciesTypes& species);
// A default value as the help text shows it (%g: 1.2, 0.02, 1e-06), from the rule that holds it.
std::string default_text(double value);

// --distribute as modes and moduli take it ("matrix": every frame solved over all ranks;
// "frames": one frame per rank, each solved alone), and what it makes of the session: the
// distribution of the frames, the communicator of each solve, and whether this rank writes
// its frames' results (every rank with frames over ranks; otherwise rank 0).
void add_distribute_option(CLI::App& app, std::string& distribute);
struct SolveLayout {
  bool by_frames;
  FrameDistribution distribution;
  MPI_Comm solve_comm;
  bool writer;
};
SolveLayout solve_layout(const PetscSession& session, const std::string& distribute);

// --dump-style as every subcommand with a per-atom --dump has it (per_atom_dump.hpp): ovito
// (default) or portable; it needs --dump (CLI11 refuses it alone). dump_style() reads it.
void add_dump_style_option(CLI::App& app, CLI::Option* dump, std::string& style);
DumpStyle dump_style(const std::string& style);

// --step as modes and moduli take it: whether the frame is among the steps (all when none).
bool step_selected(const std::vector<long long>& steps, const Frame& frame);

// The frame with this timestep (the first when step < 0), or a UsageError naming `what`.
Frame require_frame(FrameStream& stream, long long step, const std::string& what);

// The command-line flag of a library option (OptionError::option()), e.g. "--bins".
std::string flag_of(const std::string& option);

// Versions of jamvib, PETSc and SLEPc (and BLAS when asked) for a JSON summary.
nlohmann::json versions_json(bool with_blas = false);
// The stream's precision warning as a JSON list (empty when none).
nlohmann::json warnings_json(const FrameStream& stream);
// Prints the stream's precision warning on stderr, if any.
void print_stream_warning(const FrameStream& stream);

// Progress on stderr ("structure: frame 12"). Shown when stderr is a terminal or when
// --progress is given, never with --quiet (which wins), and only where `active` (rank 0).
// On a terminal an update redraws its line in place (\r); anywhere else (a log file, a
// pipe) every update is a whole line ending in \n, so that a log holds no \r.
class Progress {
 public:
  Progress(bool quiet, bool asked, bool active = true);
  bool enabled() const { return enabled_; }
  void update(const std::string& text);  // a passing state: redrawn in place on a terminal
  void line(const std::string& text);    // a line to keep (one frame's result)
 private:
  bool enabled_ = false, terminal_ = false;
  std::size_t open_ = 0;  // length of the line a terminal update left open (0: none)
};
// --quiet and --progress, as every subcommand that reads frames has them; `none` says
// that the subcommand prints no progress (the flags are accepted all the same).
void add_progress_options(CLI::App& app, bool& quiet, bool& progress, bool none = false);

// One frame's result as a multi-frame subcommand keeps it until the end: its row of the
// table and its entry of the JSON summary.
struct FrameRecord {
  std::size_t index = 0;
  std::string row;
  nlohmann::json summary;
};
// The records of every rank on rank 0, in frame order (as CBOR, which keeps every double).
std::vector<FrameRecord> gather_records(MPI_Comm comm, const std::vector<FrameRecord>& mine);

}  // namespace jamvib::cli
