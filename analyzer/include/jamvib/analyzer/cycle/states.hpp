#pragma once
// The three states of [PGS] Figs. 3 and 5 — φ_max, and the frames just above φ_J on the
// compression and φ_uJ on the decompression branch — chosen from the tables the
// analyzer wrote (`jamvib structure`, `jamvib modes`, `jamvib jamming`).

#include <cstddef>
#include <string>
#include <vector>

#include "jamvib/analyzer/io/tables.hpp"

namespace jamvib {

// A frame's network, after rattler removal, is rigid when it has degrees of freedom and
// its only zero modes are the d rigid translations of a periodic packing.
bool rigid_network(double dofs, double zero_modes, int dimension);

// The dimension d of the frames of a `jamvib modes` table, from the JSON summary that
// `jamvib modes -o PREFIX` writes beside PREFIX.csv (PREFIX.json, frames[].dimension):
// the table itself does not hold it. Frames of different dimensions, or no frames, are
// an InputError.
int modes_dimension(const std::string& modes_csv);

struct ChosenState {
  std::string key;           // "phi_J", "phi_max" or "phi_uJ"
  std::string branch;        // "compression", "decompression" (empty for phi_max)
  long long step = 0;
  double phi = 0.0;
  std::size_t skipped = 0;   // frames of the pool before it that were floppy or had no modes
  std::string reason;
};

struct ThreeStates {
  int dimension = 2;
  double phi_jamming = 0.0, phi_unjamming = 0.0;
  ChosenState phi_J, phi_max, phi_uJ;
  // Frames whose DOS Fig. 3 draws beside the three states: on each branch (before and
  // after the densest of the `modes` frames with degrees of freedom, in table order) up to
  // 4 frames evenly spaced in that order, none of them a state.
  std::vector<long long> drawn_compression, drawn_decompression;
  // The three states, then the drawn frames: every frame that needs a DOS.
  std::vector<long long> dos_steps() const;
};

// The rule: φ_max is the densest frame (the first of equal ones). On each branch the pool is
// the frames with φ ≥ φ_J (compression) or φ ≥ φ_uJ (decompression), by φ; the state is
// the least dense of them whose network is rigid (rigid_network, zero_modes == d) and has
// an α fitted in `modes` (a frame missing from `modes` is not). A density that is NaN
// (not found) and a pool without such a frame are UsageErrors saying which.
ThreeStates choose_states(const CsvTable& structure, const CsvTable& modes, double phi_jamming, double phi_unjamming,
                          int dimension);
// The two tables with the columns the rule reads (step, phi, branch; step, phi, dofs,
// zero_modes, alpha).
CsvTable read_states_structure(const std::string& structure_csv);
CsvTable read_states_modes(const std::string& modes_csv);

// The same from the files: `jamvib structure` table, `jamvib modes` table and `jamvib
// jamming` summary; dimension 0 takes it from the modes JSON beside the table
// (modes_dimension).
ThreeStates choose_states(const std::string& structure_csv, const std::string& modes_csv,
                          const std::string& jamming_json, int dimension = 0);

}  // namespace jamvib
