#pragma once
// The two species of [PGS]'s bidisperse packings, large (L) and small (S), as every
// kernel and both products index them: 0 = large, 1 = small, -1 = in neither set. Per-species
// sums are arrays of two indexed by kLarge and kSmall.

#include <algorithm>
#include <vector>

namespace jamvib::core {

inline constexpr int kLarge = 0;
inline constexpr int kSmall = 1;

// Species of an atom type from the lists of large and small types: kLarge, kSmall, or -1.
inline int species_of(int type, const std::vector<int>& large_types, const std::vector<int>& small_types) {
  if (std::find(large_types.begin(), large_types.end(), type) != large_types.end()) return kLarge;
  if (std::find(small_types.begin(), small_types.end(), type) != small_types.end()) return kSmall;
  return -1;
}

}  // namespace jamvib::core
