#pragma once
// The two species of [PGS]'s bidisperse packings, large (L) and small (S), as every
// kernel and both products index them: 0 = large, 1 = small, -1 = in neither set. Per-species
// sums are arrays of two indexed by kLarge and kSmall. Which atoms are which is decided
// here for the plugin's computes and every analyzer subcommand.

#include <algorithm>
#include <vector>

namespace jamvib::core {

inline constexpr int kLarge = 0;
inline constexpr int kSmall = 1;

// Species by atom type. The default is [PGS]'s protocol (inputs/protocol.lmp): the large
// discs are type 1, the small ones type 2.
struct SpeciesTypes {
  std::vector<int> large{1};
  std::vector<int> small{2};

  // kLarge, kSmall, or -1 for a type in neither list.
  int of(int type) const {
    if (std::find(large.begin(), large.end(), type) != large.end()) return kLarge;
    if (std::find(small.begin(), small.end(), type) != small.end()) return kSmall;
    return -1;
  }
  // The first type listed in both species (a type belongs to one), or 0 when there is none.
  int type_in_both() const {
    for (int type : large)
      if (std::find(small.begin(), small.end(), type) != small.end()) return type;
    return 0;
  }
};

// Species by radius: larger than the split is large.
inline int species_by_radius(double radius, double split) { return radius > split ? kLarge : kSmall; }

}  // namespace jamvib::core
