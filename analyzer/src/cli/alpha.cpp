// jamvib alpha: fits of α(Δφ) per branch ([PGS] Fig. 4), and ν's sensitivity to the α
// window and to the choice of φ_J, φ_uJ.

#include <cmath>
#include <iostream>
#include <memory>

#include "jamvib/analyzer/cycle/alpha_law.hpp"
#include "jamvib/analyzer/cycle/jamming.hpp"
#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/io/output.hpp"
#include "jamvib/analyzer/io/tables.hpp"
#include "subcommands.hpp"

namespace jamvib::cli {

namespace {

struct AlphaCommand {
  std::string table, jamming, quenched, law = "power", output;
};

// The choices of (φ_J, φ_uJ) to fit against: the peak of dn/dφ (required), its half-rise
// (when found) and the quenched pressure onset (when given).
std::vector<JammingChoice> jamming_choices(const AlphaCommand& command) {
  const JammingDensities jam = read_jamming_densities(command.jamming);
  const double phi_j = jam.jamming.phi, phi_uj = jam.unjamming.phi;
  if (!std::isfinite(phi_j) || !std::isfinite(phi_uj))
    throw InputError(command.jamming, 0, "no phi_J.phi or phi_uJ.phi (was the density found?)");
  std::vector<JammingChoice> choices{{"peak of dn/dphi", phi_j, phi_uj}};
  const double half_j = jam.jamming.half_rise_phi, half_uj = jam.unjamming.half_rise_phi;
  if (std::isfinite(half_j) && std::isfinite(half_uj)) choices.push_back({"half-rise", half_j, half_uj});
  if (!command.quenched.empty()) {
    const JammingDensities quenched = read_jamming_densities(command.quenched);
    const double q_j = quenched.jamming.phi, q_uj = quenched.unjamming.phi;
    if (!std::isfinite(q_j) || !std::isfinite(q_uj)) throw InputError(command.quenched, 0, "no phi_J.phi or phi_uJ.phi");
    choices.push_back({"quenched pressure -> 0", q_j, q_uj});
  }
  return choices;
}

nlohmann::json law_json(const AlphaLawFit& fit) {
  if (!fit.valid) return {{"valid", false}, {"points", fit.points}, {"note", fit.note}};
  nlohmann::json out = {{"valid", true},
                        {"law", fit.law == AlphaLaw::Offset ? "alpha0 + A dphi^nu" : "alpha0 dphi^nu"},
                        {"alpha0", fit.alpha0},
                        {"alpha0_error", fit.alpha0_error},
                        {"nu", fit.nu},
                        {"nu_error", fit.nu_error},
                        {"chi2_reduced", fit.chi2_reduced},
                        {"points", fit.points},
                        {"note", fit.note}};
  if (fit.law == AlphaLaw::Offset) {
    out["A"] = fit.amplitude;
    out["A_error"] = fit.amplitude_error;
  }
  return out;
}

// Per branch, the range of ν over every valid fit of the sensitivity scan (null when none).
nlohmann::json nu_range(const std::vector<AlphaSensitivity>& sensitivity) {
  nlohmann::json range = nlohmann::json::object();
  for (const char* branch : {"compression", "decompression"}) {
    double low = HUGE_VAL, high = -HUGE_VAL;
    for (const auto& row : sensitivity) {
      const AlphaLawFit& fit = std::string(branch) == "compression" ? row.compression : row.decompression;
      if (fit.valid) low = std::min(low, fit.nu), high = std::max(high, fit.nu);
    }
    range[branch] = low <= high ? nlohmann::json({low, high}) : nlohmann::json(nullptr);
  }
  return range;
}

int run_alpha(const PetscSession& session, const AlphaCommand& command) {
  std::vector<std::string> inputs{command.table, command.jamming};
  if (!command.quenched.empty()) inputs.push_back(command.quenched);
  check_output_paths({command.output, with_extension(command.output, ".csv")}, inputs);
  const std::vector<JammingChoice> choices = jamming_choices(command);
  const double phi_j = choices.front().phi_jamming, phi_uj = choices.front().phi_unjamming;
  const AlphaLaw law = command.law == "offset" ? AlphaLaw::Offset : AlphaLaw::Power;
  const CsvTable modes_table = read_modes_table(command.table);
  const AlphaBranches fits = fit_alpha_branches(modes_table, phi_j, phi_uj, law);
  const std::vector<AlphaSensitivity> sensitivity = alpha_sensitivity(modes_table, choices, law, &fits);
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : sensitivity)
    rows.push_back({{"alpha_column", row.column}, {"window", row.window}, {"densities", row.densities},
                    {"phi_J", row.phi_jamming}, {"phi_uJ", row.phi_unjamming},
                    {"compression", law_json(row.compression)}, {"decompression", law_json(row.decompression)}});
  if (session.rank() != 0) return 0;
  const nlohmann::json out = {{"table", command.table},
                              {"phi_J", phi_j},
                              {"phi_uJ", phi_uj},
                              {"compression", law_json(fits.compression)},
                              {"decompression", law_json(fits.decompression)},
                              {"nu_range", nu_range(sensitivity)},
                              {"sensitivity", rows},
                              {"units", csv_units(alpha_branch_columns())}};
  write_file_atomically(with_extension(command.output, ".csv"), fits.csv);
  write_file_atomically(command.output, out.dump(2) + "\n");
  std::cout << out.dump(2) << '\n';
  return 0;
}

}  // namespace

Subcommand register_alpha(CLI::App& parent) {
  auto command = std::make_shared<AlphaCommand>();
  CLI::App* app = parent.add_subcommand(
      "alpha", "fits of alpha(dphi) per branch ([PGS] Fig. 4): alpha0 dphi^nu (power) or alpha0 + A dphi^nu (offset)");
  app->add_option("table", command->table, "CSV written by `jamvib modes` (frames in cycle order)")->required();
  app->add_option("--jamming", command->jamming, "JSON written by `jamvib jamming` (phi_J, phi_uJ)")->required();
  app->add_option("--quenched-jamming", command->quenched,
                  "JSON of `jamvib jamming --on pressure` on quenched frames: a third choice of (phi_J, phi_uJ) "
                  "for the sensitivity of nu");
  app->add_option("--law", command->law, "power (bidisperse, default) or offset (monodisperse)")
      ->check(CLI::IsMember({"power", "offset"}));
  app->add_option("-o,--output", command->output, "JSON to write; the per-frame dphi table goes beside it as CSV")
      ->required();
  return {app, [command](const PetscSession& session) { return run_alpha(session, *command); }};
}

}  // namespace jamvib::cli
