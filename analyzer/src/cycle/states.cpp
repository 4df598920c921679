#include "jamvib/analyzer/cycle/states.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>
#include <numeric>
#include <vector>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/io/output.hpp"
#include "jamvib/core/cycle/branches.hpp"

namespace jamvib {

namespace {

std::string format(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

}  // namespace

bool rigid_network(double dofs, double zero_modes, int dimension) {
  return dofs > 0.0 && zero_modes == static_cast<double>(dimension);
}

int modes_dimension(const std::string& modes_csv) {
  const std::string path = with_extension(modes_csv, ".json");
  const nlohmann::json summary = read_json(path, "the `jamvib modes` summary beside " + modes_csv +
                                                     " (it holds the frames' dimension; or give it with --dim)");
  if (!summary.contains("frames") || !summary["frames"].is_array() || summary["frames"].empty())
    throw InputError(path, 0, "no frames[] in the `jamvib modes` summary");
  int dimension = 0;
  for (const nlohmann::json& frame : summary["frames"]) {
    if (!frame.contains("dimension") || !frame["dimension"].is_number_integer())
      throw InputError(path, 0, "a frame without an integer 'dimension' in the `jamvib modes` summary");
    const int d = frame["dimension"].get<int>();
    if (dimension != 0 && d != dimension)
      throw InputError(path, 0, "frames of dimension " + std::to_string(dimension) + " and " + std::to_string(d) +
                                    " in one `jamvib modes` summary");
    dimension = d;
  }
  return dimension;
}

CsvTable read_states_structure(const std::string& structure_csv) {
  return read_csv(structure_csv, {{"step", CsvField::Integer}, {"phi"}, {"branch", CsvField::Text}},
                  "a `jamvib structure` table");
}

CsvTable read_states_modes(const std::string& modes_csv) {
  return read_csv(modes_csv, {{"step", CsvField::Integer}, {"phi"}, {"dofs"}, {"zero_modes"}, {"alpha"}},
                  "a `jamvib modes` table");
}

ThreeStates choose_states(const CsvTable& structure, const CsvTable& modes, double phi_jamming, double phi_unjamming,
                          int dimension) {
  if (dimension != 2 && dimension != 3) throw OptionError("dimension", "the dimension of the frames", "must be 2 or 3");
  if (structure.empty()) throw InputError(structure.path, 2, "no frames in the `jamvib structure` table");
  // Rigid with an α, per step (a step listed twice: its last row, as a later run appends).
  const std::vector<long long>& modes_steps = modes.integers("step");
  const std::vector<double>&dofs = modes.numbers("dofs"), &zero_modes = modes.numbers("zero_modes"),
                          &alpha = modes.numbers("alpha");
  std::unordered_map<long long, bool> with_modes;
  with_modes.reserve(modes.size());
  for (std::size_t row = 0; row < modes.size(); ++row)
    with_modes[modes_steps[row]] = rigid_network(dofs[row], zero_modes[row], dimension) && !std::isnan(alpha[row]);
  const auto rigid = [&](long long step) {
    const auto found = with_modes.find(step);
    return found != with_modes.end() && found->second;
  };
  std::vector<double> phi(structure.size());
  for (std::size_t row = 0; row < structure.size(); ++row) phi[row] = structure.finite(row, "phi");
  const std::vector<long long>& steps = structure.integers("step");
  ThreeStates states;
  states.dimension = dimension;
  states.phi_jamming = phi_jamming;
  states.phi_unjamming = phi_unjamming;
  const std::size_t densest = core::densest_frame(phi.size(), [&](std::size_t k) { return phi[k]; });
  states.phi_max = {"phi_max", "", steps[densest], phi[densest], 0,
                    "the densest frame (phi " + format("%.4f", phi[densest]) + ")"};
  for (ChosenState* state : {&states.phi_J, &states.phi_uJ}) {
    const bool jamming = state == &states.phi_J;
    const std::string key = jamming ? "phi_J" : "phi_uJ", branch = core::branch_name(jamming ? core::Branch::Compression : core::Branch::Decompression);
    const double density = jamming ? phi_jamming : phi_unjamming;
    if (std::isnan(density)) throw UsageError("no " + key + " was found on the " + branch + " branch");
    std::vector<std::size_t> pool;
    for (std::size_t row = 0; row < structure.size(); ++row)
      if (phi[row] >= density && structure.text(row, "branch") == branch) pool.push_back(row);
    std::stable_sort(pool.begin(), pool.end(), [&](std::size_t a, std::size_t b) { return phi[a] < phi[b]; });
    const auto pick = std::find_if(pool.begin(), pool.end(), [&](std::size_t row) { return rigid(steps[row]); });
    const std::string at = key + " = " + format("%.4f", density);
    if (pick == pool.end())
      throw UsageError("no " + branch + " frame at or above " + at + " has a rigid network with modes");
    state->key = key;
    state->branch = branch;
    state->step = steps[*pick];
    state->phi = phi[*pick];
    state->skipped = static_cast<std::size_t>(pick - pool.begin());
    state->reason = "the least dense " + branch + " frame with phi >= " + at + " whose network is rigid (" +
                    std::to_string(dimension) + " zero modes after rattler removal, alpha fitted): phi " +
                    format("%.4f", state->phi) + ", " + std::to_string(state->skipped) +
                    " denser-side frame(s) before it skipped as floppy or without modes";
  }
  // The drawn frames: the `modes` rows with degrees of freedom, split at their densest.
  std::vector<std::pair<long long, double>> vibrating;  // step, phi
  for (std::size_t row = 0; row < modes.size(); ++row)
    if (dofs[row] > 0.0) vibrating.emplace_back(modes_steps[row], modes.finite(row, "phi"));
  if (!vibrating.empty()) {
    const std::size_t top = core::densest_frame(vibrating.size(), [&](std::size_t k) { return vibrating[k].second; });
    const auto draw = [&](std::size_t first, std::size_t last, std::vector<long long>& into) {
      const std::size_t count = last - first, stride = std::max<std::size_t>(1, count / 4);
      for (std::size_t k = 0; k < 4 && k * stride < count; ++k) {
        const long long step = vibrating[first + k * stride].first;
        if (step != states.phi_J.step && step != states.phi_max.step && step != states.phi_uJ.step)
          into.push_back(step);
      }
    };
    draw(0, top, states.drawn_compression);
    draw(top + 1, vibrating.size(), states.drawn_decompression);
  }
  return states;
}

std::vector<long long> ThreeStates::dos_steps() const {
  std::vector<long long> steps{phi_J.step, phi_max.step, phi_uJ.step};
  steps.insert(steps.end(), drawn_compression.begin(), drawn_compression.end());
  steps.insert(steps.end(), drawn_decompression.begin(), drawn_decompression.end());
  return steps;
}

ThreeStates choose_states(const std::string& structure_csv, const std::string& modes_csv,
                          const std::string& jamming_json, int dimension) {
  const nlohmann::json jam = read_json(jamming_json, "a `jamvib jamming` summary");
  double density[2];
  for (int k = 0; k < 2; ++k) {
    const char* key = k == 0 ? "phi_J" : "phi_uJ";
    if (!jam.contains(key) || !jam[key].is_object() || !jam[key].contains("phi"))
      throw InputError(jamming_json, 0, std::string("no ") + key + ".phi (is it a `jamvib jamming` summary?)");
    const nlohmann::json& phi = jam[key]["phi"];
    if (!phi.is_null() && !phi.is_number())
      throw InputError(jamming_json, 0, std::string(key) + ".phi must be a number or null");
    // Not found (null): choose_states says so, in the order it takes the branches.
    density[k] = phi.is_null() ? std::nan("") : phi.get<double>();
  }
  const CsvTable structure = read_states_structure(structure_csv);
  const CsvTable modes = read_states_modes(modes_csv);
  return choose_states(structure, modes, density[0], density[1], dimension == 0 ? modes_dimension(modes_csv) : dimension);
}

}  // namespace jamvib
