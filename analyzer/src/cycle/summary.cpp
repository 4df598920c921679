#include "jamvib/analyzer/cycle/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unordered_map>
#include <numeric>
#include <utility>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/core/cycle/branches.hpp"
#include "jamvib/analyzer/io/tables.hpp"
#include "jamvib/analyzer/cycle/jamming.hpp"
#include "jamvib/analyzer/cycle/states.hpp"

namespace jamvib {

namespace {

nlohmann::json value_json(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr); }

// object[key][field] (or object[key] when field is empty) as a number; NaN when absent or null.
double number_in(const nlohmann::json& object, const std::string& key, const std::string& field = std::string()) {
  if (!object.is_object() || !object.contains(key)) return std::nan("");
  const nlohmann::json& value = field.empty() ? object[key]
                                : object[key].is_object() && object[key].contains(field) ? object[key][field]
                                                                                          : nlohmann::json(nullptr);
  return value.is_number() ? value.get<double>() : std::nan("");
}

std::string join(const std::string& folder, const std::string& name) {
  return folder.empty() || folder.back() == '/' ? folder + name : folder + "/" + name;
}

// The columns near() may ask for beside those the summary reads: a column the table lacks
// has no median.
CsvTable structure_table(const std::string& folder) {
  return read_csv(join(folder, "structure.csv"),
                  {{"step", CsvField::Integer}, {"phi"}, {"branch", CsvField::Text}, {"ke_pe"}, {"Z_rigid", CsvField::Number, false}},
                  "a `jamvib structure` table");
}

std::string format(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

}  // namespace

double median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const std::size_t half = values.size() / 2;
  return values.size() % 2 ? values[half] : 0.5 * (values[half - 1] + values[half]);
}

Estimate mean_and_spread(const std::vector<double>& values, const std::vector<double>& own_errors) {
  Estimate estimate;
  double sum = 0.0, own_error = 0.0;
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!std::isnan(values[k])) {
      ++estimate.count;
      sum += values[k];
      own_error = k < own_errors.size() ? own_errors[k] : std::nan("");
    }
  if (estimate.count == 0) return {0, std::nan(""), std::nan("")};
  estimate.mean = sum / static_cast<double>(estimate.count);
  if (estimate.count == 1) {
    estimate.spread = own_error;
    return estimate;
  }
  double squares = 0.0;
  for (double value : values)
    if (!std::isnan(value)) squares += (value - estimate.mean) * (value - estimate.mean);
  estimate.spread = std::sqrt(squares / static_cast<double>(estimate.count - 1));
  return estimate;
}

const std::vector<SummaryQuantity>& summary_quantities() {
  static const std::vector<SummaryQuantity> quantities{
      {"phi_J", "phi_J_error"},           {"phi_uJ", "phi_uJ_error"},
      {"nu_compression", "nu_compression_error"}, {"nu_decompression", "nu_decompression_error"},
      {"phi_J_half_rise", ""},            {"phi_uJ_half_rise", ""},
      {"ke_pe_near_phi_J", ""},           {"ke_pe_near_phi_uJ", ""},
      {"alpha_near_phi_J", ""},           {"alpha_near_phi_uJ", ""},
      {"alpha_at_phi_max", ""},           {"z_rigid_near_phi_J", ""},
      {"quenched/phi_J", ""},             {"quenched/phi_uJ", ""},
      {"quenched/nu_compression", ""},    {"quenched/nu_decompression", ""},
      {"quenched/alpha_near_phi_J", ""},  {"quenched/z_rigid_near_phi_J", ""},
      {"quenched/G_exponent_compression", "quenched/G_exponent_compression_error"},
      {"quenched/G_exponent_decompression", "quenched/G_exponent_decompression_error"},
      {"quenched/B_exponent_compression", "quenched/B_exponent_compression_error"},
      {"quenched/B_exponent_decompression", "quenched/B_exponent_decompression_error"}};
  return quantities;
}

std::vector<std::string> realisation_inputs(const std::string& folder) {
  std::vector<std::string> files;
  for (const std::string& base : {folder, join(folder, "quenched")}) {
    if (base != folder && !std::filesystem::exists(join(base, "alpha.json"))) break;
    for (const char* name : {"jamming.json", "alpha.json", "structure.csv", "modes.csv", "modes.json"})
      files.push_back(join(base, name));
    if (base != folder && std::filesystem::exists(join(base, "moduli.json"))) files.push_back(join(base, "moduli.json"));
  }
  return files;
}

namespace {

// A realisation's frames, dynamic or quenched: its jamming densities, structure and modes
// tables, and the medians over the frames near a transition.
struct RealisationFrames {
  JammingDensities jam;
  CsvTable structure, modes;
  std::unordered_map<long long, std::size_t> modes_row;  // a step listed twice: its last row
  std::vector<double> phi;

  explicit RealisationFrames(const std::string& folder)
      : jam(read_jamming_densities(join(folder, "jamming.json"))),
        structure(structure_table(folder)),
        modes(read_csv(join(folder, "modes.csv"), {{"step", CsvField::Integer}, {"alpha"}}, "a `jamvib modes` table")) {
    if (structure.empty()) throw InputError(structure.path, 2, "no frames in the `jamvib structure` table");
    const std::vector<long long>& steps = modes.integers("step");
    for (std::size_t row = 0; row < steps.size(); ++row) modes_row[steps[row]] = row;
    phi.resize(structure.size());
    for (std::size_t row = 0; row < phi.size(); ++row) phi[row] = structure.finite(row, "phi");
  }

  // Median over the frames near the transition (kNearTransitionLower/Upper). A column the
  // table lacks has no median.
  double near(double density, const char* branch, const char* column, bool from_modes) const {
    const CsvTable& source = from_modes ? modes : structure;
    if (std::isnan(density) || !source.has(column)) return std::nan("");
    std::vector<double> values;
    for (std::size_t row = 0; row < phi.size(); ++row) {
      if (structure.text(row, "branch") != branch || !(kNearTransitionLower <= phi[row] - density && phi[row] - density <= kNearTransitionUpper)) continue;
      double value = std::nan("");
      if (!from_modes) {
        value = structure.number(row, column);
      } else {
        const auto found = modes_row.find(structure.integer(row, "step"));
        if (found != modes_row.end()) value = modes.number(found->second, column);
      }
      if (!std::isnan(value)) values.push_back(value);
    }
    return median(values);
  }
};

}  // namespace

nlohmann::json summarise_realisation(const std::string& folder, const std::string& label) {
  const RealisationFrames frames(folder);
  const JammingDensities& jam = frames.jam;
  const nlohmann::json alpha = read_json(join(folder, "alpha.json"), "a `jamvib alpha` summary");
  const std::vector<double>& phi = frames.phi;
  const std::size_t densest = core::densest_frame(phi.size(), [&](std::size_t k) { return phi[k]; });
  const auto at_densest = frames.modes_row.find(frames.structure.integer(densest, "step"));
  const double alpha_at_phi_max =
      at_densest != frames.modes_row.end() ? frames.modes.number(at_densest->second, "alpha") : std::nan("");

  nlohmann::json run = {
      {"folder", label},
      {"phi_J", value_json(jam.jamming.phi)},
      {"phi_J_error", value_json(jam.jamming.uncertainty)},
      {"phi_uJ", value_json(jam.unjamming.phi)},
      {"phi_uJ_error", value_json(jam.unjamming.uncertainty)},
      {"phi_max_frame", phi[densest]},
      {"phi_J_half_rise", value_json(jam.jamming.half_rise_phi)},
      {"phi_uJ_half_rise", value_json(jam.unjamming.half_rise_phi)},
      {"nu_compression", value_json(number_in(alpha, "compression", "nu"))},
      {"nu_compression_error", value_json(number_in(alpha, "compression", "nu_error"))},
      {"nu_decompression", value_json(number_in(alpha, "decompression", "nu"))},
      {"nu_decompression_error", value_json(number_in(alpha, "decompression", "nu_error"))},
      {"nu_range", alpha.is_object() && alpha.contains("nu_range") ? alpha["nu_range"] : nlohmann::json(nullptr)},
      {"ke_pe_near_phi_J", value_json(frames.near(jam.jamming.phi, "compression", "ke_pe", false))},
      {"ke_pe_near_phi_uJ", value_json(frames.near(jam.unjamming.phi, "decompression", "ke_pe", false))},
      {"alpha_near_phi_J", value_json(frames.near(jam.jamming.phi, "compression", "alpha", true))},
      {"alpha_near_phi_uJ", value_json(frames.near(jam.unjamming.phi, "decompression", "alpha", true))},
      {"alpha_at_phi_max", value_json(alpha_at_phi_max)},
      {"z_rigid_near_phi_J", value_json(frames.near(jam.jamming.phi, "compression", "Z_rigid", false))}};

  const std::string quenched = join(folder, "quenched");
  if (std::filesystem::exists(join(quenched, "alpha.json"))) {
    const RealisationFrames qframes(quenched);
    const JammingDensities& qjam = qframes.jam;
    const nlohmann::json qalpha = read_json(join(quenched, "alpha.json"), "a `jamvib alpha` summary");
    const std::string qmodes_path = join(quenched, "modes.csv");
    const CsvTable qmodes =
        read_csv(qmodes_path, {{"step", CsvField::Integer}, {"dofs"}, {"zero_modes"}, {"negative_modes"}},
                 "a `jamvib modes` table");
    const int dimension = modes_dimension(qmodes_path);
    long long unstable = 0;
    for (std::size_t row = 0; row < qmodes.size(); ++row)
      if (rigid_network(qmodes.number(row, "dofs"), qmodes.number(row, "zero_modes"), dimension) &&
          qmodes.number(row, "negative_modes") > 0.0)
        ++unstable;
    run["quenched"] = {{"phi_J", value_json(qjam.jamming.phi)},
                       {"phi_uJ", value_json(qjam.unjamming.phi)},
                       {"nu_compression", value_json(number_in(qalpha, "compression", "nu"))},
                       {"nu_decompression", value_json(number_in(qalpha, "decompression", "nu"))},
                       {"alpha_near_phi_J", value_json(qframes.near(qjam.jamming.phi, "compression", "alpha", true))},
                       {"z_rigid_near_phi_J", value_json(qframes.near(qjam.jamming.phi, "compression", "Z_rigid", false))},
                       {"rigid_frames_with_negative_modes", unstable}};
    // The elastic moduli's fits (`jamvib moduli --jamming`) of the quenched frames (at force
    // balance), when main.sh made them.
    const std::string moduli_path = join(quenched, "moduli.json");
    if (std::filesystem::exists(moduli_path)) {
      const nlohmann::json moduli = read_json(moduli_path, "a `jamvib moduli` summary");
      if (!moduli.contains("scaling"))
        throw InputError(moduli_path, 0, "no \"scaling\": the table was made without --jamming");
      const nlohmann::json& scaling = moduli["scaling"];
      nlohmann::json& q = run["quenched"];
      for (const char* branch : {"compression", "decompression"})
        for (const char* modulus : {"B", "G"}) {
          const std::string key = std::string(modulus) + "_exponent_" + branch;
          const nlohmann::json& fit = scaling.contains(branch) ? scaling[branch] : nlohmann::json::object();
          q[key] = value_json(number_in(fit, modulus, "exponent"));
          q[key + "_error"] = value_json(number_in(fit, modulus, "exponent_error"));
        }
      q["moduli"] = scaling;
    }
  }
  return run;
}

std::vector<std::string> realisation_folders(const std::string& system_folder, int count) {
  std::vector<std::string> folders{system_folder};
  if (count > 0) {
    for (int k = 1; k < count; ++k) folders.push_back(join(system_folder, "realisation" + std::to_string(k)));
    return folders;
  }
  std::vector<std::pair<long long, std::string>> found;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(system_folder, error)) {
    const std::string name = entry.path().filename().string();
    const std::string prefix = "realisation";
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0 || !entry.is_directory()) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    found.emplace_back(std::stoll(digits), join(system_folder, name));
  }
  if (error) throw InputError(system_folder, 0, "cannot list the folder: " + error.message());
  std::sort(found.begin(), found.end());
  for (const auto& [number, folder] : found) folders.push_back(folder);
  return folders;
}

nlohmann::json summarise_system(const nlohmann::json& runs, const std::string& name) {
  nlohmann::json entry = {{"realisations", runs}};
  for (const SummaryQuantity& quantity : summary_quantities()) {
    std::vector<double> values, errors;
    const nlohmann::json::json_pointer where("/" + quantity.key);
    for (const nlohmann::json& run : runs) {
      values.push_back(run.contains(where) && run[where].is_number() ? run[where].get<double>() : std::nan(""));
      const nlohmann::json::json_pointer error_at("/" + quantity.error_key);
      errors.push_back(quantity.error_key.empty()                                     ? std::nan("")
                       : run.contains(error_at) && run[error_at].is_number() ? run[error_at].get<double>()
                                                                              : std::nan(""));
    }
    const Estimate estimate = mean_and_spread(values, errors);
    if (estimate.count > 0)
      entry[where] = {{"mean", estimate.mean}, {"spread", value_json(estimate.spread)}, {"n", estimate.count}};
  }
  // The headline densities: a system none of whose realisations has one has nothing to
  // summarise (a realisation without it is left out of the mean, as any missing value).
  for (const char* key : {"phi_J", "phi_uJ"})
    if (!entry.contains(key))
      throw UsageError("summary: no realisation of " + (name.empty() ? std::string("the system") : name) + " has " +
                       key + ": `jamvib jamming` found no transition on the " +
                       core::branch_name(std::string(key) == "phi_J" ? core::Branch::Compression
                                                                     : core::Branch::Decompression) +
                       " branch of any of them (see each realisation's jamming.json)");
  return entry;
}

std::string summary_line(const std::string& name, const nlohmann::json& entry) {
  const auto show_at = [&](const char* pointer) -> std::string {
    const nlohmann::json::json_pointer where(pointer);
    if (!entry.contains(where)) return "n/a";
    const double mean = number_in(entry[where], "mean"), spread = number_in(entry[where], "spread");
    return format("%.3g", mean) + (std::isnan(spread) ? std::string() : " +- " + format("%.2g", spread));
  };
  const auto show = [&](const char* key) -> std::string {
    if (!entry.contains(key)) return "n/a";
    const double mean = number_in(entry, key, "mean"), spread = number_in(entry, key, "spread");
    return format("%.4g", mean) + (std::isnan(spread) ? std::string() : " +- " + format("%.2g", spread));
  };
  return name + ": phi_J " + show("phi_J") + ", phi_uJ " + show("phi_uJ") + ", nu " + show("nu_compression") + " / " +
         show("nu_decompression") + "; alpha near phi_J " + show("alpha_near_phi_J") + ", at phi_max " +
         show("alpha_at_phi_max") + "; KE/PE near phi_J " + show("ke_pe_near_phi_J") + ", near phi_uJ " +
         show("ke_pe_near_phi_uJ") +
         (entry.contains(nlohmann::json::json_pointer("/quenched/G_exponent_compression"))
              ? "; quenched G ~ dphi^" + show_at("/quenched/G_exponent_compression") + " / " +
                    show_at("/quenched/G_exponent_decompression") + ", B ~ dphi^" +
                    show_at("/quenched/B_exponent_compression") + " / " + show_at("/quenched/B_exponent_decompression")
              : std::string());
}

}  // namespace jamvib
