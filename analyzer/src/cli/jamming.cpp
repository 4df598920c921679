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
  std::string table, on = kDefaultJammingOn, output;
  double bin_width = kDefaultJammingBinWidth;
};

int run_jamming(const PetscSession& session, const JammingCommand& command) {
  if (!command.output.empty()) check_output_paths({command.output}, {command.table});
  const JammingReport report = jamming_from_table(command.table, command.on, command.bin_width);
  nlohmann::json out = jamming_json(report);
  out["table"] = command.table;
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
