#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>

#include "jamvib/analyzer/errors.hpp"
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

void add_species_options(CLI::App& app, std::vector<int>& large_types, std::vector<int>& small_types) {
  app.add_option("--large-types", large_types, "atom types of the large species (default 1)");
  app.add_option("--small-types", small_types, "atom types of the small species (default 2)");
}

void check_species(const std::vector<int>& large, const std::vector<int>& small) {
  for (int type : large)
    if (std::find(small.begin(), small.end(), type) != small.end())
      throw UsageError("atom type " + std::to_string(type) +
                       " is in both --large-types and --small-types; a type belongs to one species");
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
      {"bins_per_decade", "--bins-per-decade"}, {"dimension", "--dim"},
      {"kpm_moments", "--kpm-moments"},     {"kpm_probes", "--kpm-probes"},
      {"memory_limit", "--memory-limit"},
      {"minimum_contacts", "--zmin"},       {"omega_min", "--omega-min"},
      {"omega_range", "the DOS range (--omega-min, --omega-max)"},
      {"stiffness", "--kn"},                {"target_omega", "--target-omega"},
      {"zero_tolerance", "--zero-tol"}};
  const auto found = spelled.find(option);
  return found != spelled.end() ? found->second : "--" + option;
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

}  // namespace jamvib::cli
