// jamvib jamming: φ_J and φ_uJ from a `jamvib structure` table.

#include <cmath>
#include <iostream>
#include <memory>

#include "jamvib/analyzer/cycle/jamming.hpp"
#include "jamvib/analyzer/io/output.hpp"
#include "subcommands.hpp"

namespace jamvib::cli {

namespace {

struct JammingCommand {
  std::string table, on = "rigid", output;
  double bin_width = kDefaultJammingBinWidth;
};

nlohmann::json density_json(const BranchDensity& density) {
  auto point = [](const JammingPoint& p) {
    return p.found ? nlohmann::json{{"phi", p.phi}, {"peak_slope", p.peak_slope}, {"grid_spacing", p.grid_spacing}}
                   : nlohmann::json(nullptr);
  };
  return {{"phi", density.found ? nlohmann::json(density.phi) : nlohmann::json(nullptr)},
          {"uncertainty", density.uncertainty},
          {"half_rise_phi", std::isfinite(density.midpoint) ? nlohmann::json(density.midpoint) : nlohmann::json(nullptr)},
          {"large", point(density.large)},
          {"small", point(density.small)}};
}

const char* detected_on(const std::string& on) {
  return on == "rigid"     ? "rigid (non-rattler) fraction"
         : on == "contact" ? "fraction with a contact"
                           : "pressure of quenched frames, extrapolated to 0";
}

int run_jamming(const PetscSession& session, const JammingCommand& command) {
  if (!command.output.empty()) check_output_paths({command.output}, {command.table});
  const JammingReport report = jamming_from_table(command.table, command.on, command.bin_width);
  const nlohmann::json out = {{"table", command.table},
                              {"on", report.on},
                              {"detected_on", detected_on(report.on)},
                              {"bin_width", report.bin_width},
                              {"phi_J", density_json(report.jamming)},
                              {"phi_uJ", density_json(report.unjamming)}};
  if (session.rank() != 0) return 0;
  std::cout << out.dump(2) << '\n';
  if (!command.output.empty()) write_file_atomically(command.output, out.dump(2) + "\n");
  return 0;
}

}  // namespace

Subcommand register_jamming(CLI::App& parent) {
  auto command = std::make_shared<JammingCommand>();
  CLI::App* app = parent.add_subcommand(
      "jamming", "phi_J and phi_uJ from a `jamvib structure` table: peak of dn/dphi by the five-point stencil");
  app->add_option("table", command->table, "CSV written by `jamvib structure`")->required();
  app->add_option("--on", command->on,
                  "rigid (non-rattler fractions, default), contact (n_q) or pressure (quenched frames: the "
                  "pressure extrapolated to zero)");
  app->add_option("-o,--output", command->output, "JSON file to write (default: stdout only)");
  app->add_option("--bin-width", command->bin_width,
                  "average frames in phi bins of this width first (default " + default_text(kDefaultJammingBinWidth) +
                      "; 0: none)")
      ->check(kNonNegative);
  return {app, [command](const PetscSession& session) { return run_jamming(session, *command); }};
}

}  // namespace jamvib::cli
