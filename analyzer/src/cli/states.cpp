// jamvib states: the three states of [PGS] Figs. 3 and 5 (φ_max, and the first rigid frames
// at or above φ_J and φ_uJ), with the reason for each.

#include <iostream>
#include <memory>

#include "jamvib/analyzer/io/output.hpp"
#include "jamvib/analyzer/cycle/states.hpp"
#include "subcommands.hpp"

namespace jamvib::cli {

namespace {

struct StatesCommand {
  std::string structure, modes, jamming, output;
  int dimension = 0;
  bool print_steps = false, print_dos_steps = false, quiet = false;
};

int run_states(const PetscSession& session, const StatesCommand& command) {
  const std::string modes_json = with_extension(command.modes, ".json");
  check_output_paths({command.output}, {command.structure, command.modes, modes_json, command.jamming});
  const ThreeStates states = choose_states(command.structure, command.modes, command.jamming, command.dimension);
  if (session.rank() != 0) return 0;
  const ChosenState* chosen[] = {&states.phi_J, &states.phi_max, &states.phi_uJ};
  // The steps as strings, as the tables spell them (figures.py looks them up in modes.csv).
  nlohmann::json out = {{"command", "states"},
                        {"inputs", {{"structure", command.structure}, {"modes", command.modes},
                                    {"jamming", command.jamming}}},
                        {"dimension", states.dimension},
                        {"densities", {{"phi_J", states.phi_jamming}, {"phi_uJ", states.phi_unjamming}}},
                        {"rule", "phi_max: the densest frame; phi_J, phi_uJ: on the compression, decompression branch "
                                 "the least dense frame at or above that density whose network is rigid (dofs > 0, "
                                 "zero_modes == dimension after rattler removal) and has an alpha"},
                        {"reasons", nlohmann::json::object()},
                        {"frames", nlohmann::json::object()},
                        {"versions", versions_json()}};
  for (const ChosenState* state : chosen) {
    out[state->key] = std::to_string(state->step);
    out["reasons"][state->key] = state->reason;
    out["frames"][state->key] = {{"step", state->step}, {"phi", state->phi}, {"skipped", state->skipped}};
    if (!state->branch.empty()) out["frames"][state->key]["branch"] = state->branch;
  }
  out["drawn"] = {{"compression", states.drawn_compression}, {"decompression", states.drawn_decompression}};
  out["dos_steps"] = states.dos_steps();
  if (!command.output.empty()) write_file_atomically(command.output, out.dump(2) + "\n");
  if (!command.quiet)
    for (const ChosenState* state : chosen)
      std::cerr << "states: " << state->key << ": step " << state->step << ", " << state->reason << '\n';
  if (command.print_steps)
    for (const ChosenState* state : chosen) std::cout << state->step << '\n';
  else if (command.print_dos_steps)
    for (long long step : states.dos_steps()) std::cout << step << '\n';
  else if (command.output.empty())
    std::cout << out.dump(2) << '\n';
  return 0;
}

}  // namespace

Subcommand register_states(CLI::App& parent) {
  auto command = std::make_shared<StatesCommand>();
  CLI::App* app = parent.add_subcommand(
      "states", "the three states of [PGS] Figs. 3 and 5: phi_max, and on each branch the least dense rigid frame "
                "(d zero modes, an alpha) at or above phi_J / phi_uJ");
  app->add_option("structure", command->structure, "CSV written by `jamvib structure`")->required();
  app->add_option("modes", command->modes,
                  "CSV written by `jamvib modes -o PREFIX` (PREFIX.csv; PREFIX.json beside it gives the dimension)")
      ->required();
  app->add_option("--jamming", command->jamming, "JSON written by `jamvib jamming` (phi_J, phi_uJ)")->required();
  app->add_option("-o,--output", command->output, "JSON to write: the three steps, the reasons (default: stdout)");
  add_dimension_option(*app, command->dimension);
  app->get_option("--dim")->description("2 or 3: the rigid translations, the zero modes of a rigid network "
                                        "(default: the frames' dimension in the modes JSON)");
  app->add_flag("--print-steps", command->print_steps,
                "print the three steps on stdout, one a line: phi_J, phi_max, phi_uJ (instead of the JSON)");
  app->add_flag("--print-dos-steps", command->print_dos_steps,
                "print every step whose DOS Fig. 3 draws, one a line: the three states, then up to 4 frames of each "
                "branch (instead of the JSON)")
      ->excludes("--print-steps");
  app->add_flag("--quiet", command->quiet, "no line per state on stderr");
  return {app, [command](const PetscSession& session) { return run_states(session, *command); }};
}

}  // namespace jamvib::cli
