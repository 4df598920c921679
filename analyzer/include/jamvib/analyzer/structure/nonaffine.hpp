#pragma once
// χ of every atom of a frame against a reference frame (matched by atom id), with the
// same kernel and options as the plugin's compute nonaffine/atom; the cumulative
// X = Σ χ per species ([PGS], Supplemental Sec. VI).

#include <vector>

#include "jamvib/analyzer/io/frames.hpp"
#include "jamvib/core/geometry/species.hpp"
#include "jamvib/core/nonaffine/nonaffine.hpp"

namespace jamvib {

struct NonaffineOptions {
  core::NeighbourRule neighbourhood;
  bool neighbors_in_reference = true;
  bool normalize = false;
  int minimum_neighbors = 0;       // 0: core::default_minimum_neighbours
  core::SpeciesTypes species;
};

struct NonaffineResult {
  std::int64_t timestep = 0;
  double total = 0.0, large = 0.0, small = 0.0, mean = 0.0;
  long invalid = 0;
  std::vector<double> chi;         // per atom in the frame's order (0 when invalid)
};

NonaffineResult analyse_nonaffine(const Frame& reference, const Frame& frame, const NonaffineOptions& options);

}  // namespace jamvib
