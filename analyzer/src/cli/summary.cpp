// jamvib summary: the main job's headline numbers per system, mean and spread over its
// realisations (inputs/main.sh's last stage).

#include <cmath>
#include <iostream>
#include <memory>
#include <set>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/io/output.hpp"
#include "jamvib/analyzer/cycle/summary.hpp"
#include "subcommands.hpp"

namespace jamvib::cli {

namespace {

struct SummaryCommand {
  std::vector<std::string> systems;
  std::string output;
  int realisations = 0;
  long long particles = 0;
  double md_seconds = std::nan(""), analysis_seconds = std::nan(""), wall_seconds = std::nan("");
  int jobs = 0;
  bool quiet = false;
};

// A count of seconds as main.sh keeps it (whole seconds) stays an integer in the JSON.
nlohmann::json seconds_json(double seconds) {
  if (std::isnan(seconds)) return nullptr;
  if (seconds == std::floor(seconds) && std::fabs(seconds) < 1e15) return static_cast<long long>(seconds);
  return seconds;
}

// The system's name: the folder's last component (results/bidisperse/ -> bidisperse).
std::string system_name(std::string folder) {
  while (folder.size() > 1 && folder.back() == '/') folder.pop_back();
  const auto slash = folder.rfind('/');
  return slash == std::string::npos ? folder : folder.substr(slash + 1);
}

int run_summary(const PetscSession& session, const SummaryCommand& command) {
  std::vector<std::string> inputs;
  std::vector<std::vector<std::string>> folders;
  std::set<std::string> names;
  for (const std::string& system : command.systems) {
    if (!names.insert(system_name(system)).second)
      throw UsageError("two system folders named '" + system_name(system) + "'; a system is named by its folder");
    folders.push_back(realisation_folders(system, command.realisations));
    for (const std::string& folder : folders.back())
      for (const std::string& file : realisation_inputs(folder)) inputs.push_back(file);
  }
  check_output_paths({command.output}, inputs);
  nlohmann::json systems = nlohmann::json::object();
  std::size_t most = 0;
  for (std::size_t s = 0; s < command.systems.size(); ++s) {
    const std::string name = system_name(command.systems[s]);
    nlohmann::json runs = nlohmann::json::array();
    for (std::size_t r = 0; r < folders[s].size(); ++r)
      runs.push_back(summarise_realisation(folders[s][r], r == 0 ? name : name + "/" + system_name(folders[s][r])));
    most = std::max(most, folders[s].size());
    systems[name] = summarise_system(runs, name);
  }
  if (session.rank() != 0) return 0;
  const nlohmann::json out = {
      {"command", "summary"},
      {"inputs", command.systems},
      {"N", command.particles > 0 ? nlohmann::json(command.particles) : nlohmann::json(nullptr)},
      {"realisations", command.realisations > 0 ? static_cast<std::size_t>(command.realisations) : most},
      {"seconds",
       {{"md", seconds_json(command.md_seconds)},
        {"analysis", seconds_json(command.analysis_seconds)},
        {"wall", seconds_json(command.wall_seconds)},
        {"jobs", command.jobs > 0 ? nlohmann::json(command.jobs) : nlohmann::json(nullptr)}}},
      {"systems", systems},
      {"near_transition_window", {kNearTransitionLower, kNearTransitionUpper}},
      {"versions", versions_json()}};
  if (!command.output.empty()) write_file_atomically(command.output, out.dump(2) + "\n");
  if (!command.quiet)
    for (const std::string& system : command.systems)
      std::cerr << "summary: " << summary_line(system_name(system), systems[system_name(system)]) << '\n';
  if (command.output.empty()) std::cout << out.dump(2) << '\n';
  return 0;
}

}  // namespace

Subcommand register_summary(CLI::App& parent) {
  auto command = std::make_shared<SummaryCommand>();
  CLI::App* app = parent.add_subcommand(
      "summary", "the main job's headline numbers (phi_J, phi_uJ, nu, KE/PE and alpha near the transitions, alpha at "
                 "phi_max, quenched values): mean and spread over each system's realisations");
  app->add_option("systems", command->systems,
                  "a system's folder (named by its last component) holding the tables of inputs/main.sh's analyses "
                  "(structure.csv, jamming.json, modes.csv/.json, alpha.json, optionally quenched/), its further "
                  "realisations in realisation1, realisation2, ...")
      ->required();
  app->add_option("--realisations", command->realisations,
                  "exactly this many realisations per system: the folder and realisation1 .. realisation(R-1) "
                  "(default: every realisationK subfolder there is)")
      ->check(kPositive);
  app->add_option("--n", command->particles, "the particle count N, recorded in the JSON")->check(kPositive);
  app->add_option("--md-seconds", command->md_seconds, "seconds of MD, recorded in the JSON")->check(kNonNegative);
  app->add_option("--analysis-seconds", command->analysis_seconds, "seconds of analysis, recorded in the JSON")
      ->check(kNonNegative);
  app->add_option("--wall-seconds", command->wall_seconds,
                  "elapsed seconds of the whole job (MD and analysis of realisations running side by side), recorded "
                  "in the JSON")
      ->check(kNonNegative);
  app->add_option("--jobs", command->jobs, "how many realisations ran side by side, recorded in the JSON")
      ->check(kPositive);
  app->add_option("-o,--output", command->output, "JSON to write (default: stdout)");
  app->add_flag("--quiet", command->quiet, "no line per system on stderr");
  return {app, [command](const PetscSession& session) { return run_summary(session, *command); }};
}

}  // namespace jamvib::cli
