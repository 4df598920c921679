#pragma once
// `jamvib sq`: the partial structure factors S_LL, S_SS, S_mix and S(q) of one frame
// ([PGS] Supplemental Sec. III; the kernel is core/structure/structure_factor.hpp), with
// the default q range and its cost budget, and the table they are written as.

#include <string>

#include "jamvib/analyzer/io/frames.hpp"
#include "jamvib/analyzer/io/tables.hpp"
#include "jamvib/core/geometry/species.hpp"
#include "jamvib/core/structure/structure_factor.hpp"

namespace jamvib {

// Defaults in units of the largest radius r_L, so that S(q) of a rescaled packing is the
// same function of q r_L: up to q = 20/r_L in bins of 0.05/r_L.
inline constexpr double kDefaultQMaxTimesRadius = 20.0;
inline constexpr double kDefaultBinWidthTimesRadius = 0.05;
// The default range is lowered for a large frame so that S(q) costs at most this many
// multiply-adds (about 3 times the paper's 3000-disc frame at 20/r_L, half a minute); a
// q_max given is kept, and refused above the kernel's hard limit.
inline constexpr double kDefaultStructureFactorWork = 3e9;

struct StructureFactorOptions {
  double q_max = 0.0;      // 1/length; 0: the default range
  double bin_width = 0.0;  // 1/length; 0: the default bins
  core::SpeciesTypes species;
};

struct StructureFactorResult {
  core::StructureFactor bins;
  double q_max = 0.0, bin_width = 0.0;  // as used
  double q_max_lowered_from = 0.0;      // the default q_max before the cost budget lowered it (0: not lowered)
};

// S(q) of a periodic frame. An unaffordable q_max is a UsageError naming the frame.
StructureFactorResult analyse_structure_factor(const Frame& frame, const StructureFactorOptions& options);

TableColumns structure_factor_columns();
// One row per |q| bin that holds wavevectors.
std::string structure_factor_csv(const core::StructureFactor& s);

}  // namespace jamvib
