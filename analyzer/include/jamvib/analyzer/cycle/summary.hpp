#pragma once
// The main job's headline numbers (inputs/main.sh): per realisation folder — where
// `jamvib structure`, `jamming`, `modes` and `alpha` wrote structure.csv, jamming.json,
// modes.csv/.json and alpha.json, and for --quench the same under quenched/ — φ_J, φ_uJ,
// ν, KE/PE and α near the transitions, α at φ_max; per system their mean and spread over
// the realisations. Every table is read by column name.

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace jamvib {

// The frames that speak for a transition at φ_x: 0.002 ≤ φ − φ_x ≤ 0.01 on its branch,
// close enough to the transition, far enough for a fit of α to exist. summary.json records
// the window ("near_transition_window") for the scripts that label it.
inline constexpr double kNearTransitionLower = 0.002;
inline constexpr double kNearTransitionUpper = 0.01;

// Median of the values (the mean of the middle two for an even count); NaN when empty.
double median(std::vector<double> values);

// Mean and spread of one quantity over realisations. NaN values (missing in that
// realisation) are left out. The spread is the sample standard deviation (n − 1) of the
// values present when there are two or more; with one, that value's own uncertainty
// (own_errors at its index; NaN: unknown). own_errors may be empty: then the spread of
// one value is unknown (NaN, null in the JSON), never a fake 0.
struct Estimate {
  std::size_t count = 0;
  double mean = 0.0, spread = 0.0;
};
Estimate mean_and_spread(const std::vector<double>& values, const std::vector<double>& own_errors = {});

// The quantities averaged over realisations, and the key of each one's own uncertainty in a
// realisation's summary (empty: none, a spread of 0 with one realisation). A key with a
// slash is nested: "quenched/phi_J" is run["quenched"]["phi_J"], and so in the system's entry.
struct SummaryQuantity {
  std::string key, error_key;
};
const std::vector<SummaryQuantity>& summary_quantities();

// The files summarise_realisation reads from a folder (the quenched ones when the folder
// has quenched/alpha.json).
std::vector<std::string> realisation_inputs(const std::string& folder);

// One realisation: φ_J, φ_uJ (and uncertainty, half-rise), ν per branch (and error, range),
// the frame φ_max; medians of KE/PE (structure.csv) and α (modes.csv) over the frames
// near the transition (kNearTransitionLower..Upper above the branch's density), and so the rigid network's contact
// number Z_rigid near φ_J (isostatic: 2d); α at the densest frame; with
// quenched/alpha.json, the quenched densities, ν, α and Z_rigid near φ_J, and the count of
// rigid frames with negative modes. Missing values are null. `label` names the folder in the result ("folder").
nlohmann::json summarise_realisation(const std::string& folder, const std::string& label);

// A system's folder and its realisations: the folder itself, then realisation1,
// realisation2, ... — with count > 0 exactly count folders, else every realisationK
// subfolder there is, in order of K.
std::vector<std::string> realisation_folders(const std::string& system_folder, int count = 0);

// A system's entry from its realisations' summaries: {"realisations": runs} and, for every
// summary_quantities() key with a value in some run, {"mean", "spread", "n"} (spread null
// when unknown).
// A system none of whose runs has φ_J or φ_uJ is a UsageError naming it (`name`).
nlohmann::json summarise_system(const nlohmann::json& runs, const std::string& name = std::string());

// One line for a system's entry: "NAME: phi_J 0.8312 +- 0.002, phi_uJ ..., nu ... / ...;
// alpha near phi_J ..., at phi_max ...; KE/PE near phi_J ..., near phi_uJ ...".
std::string summary_line(const std::string& name, const nlohmann::json& entry);

}  // namespace jamvib
