#pragma once
// The two branches of [PGS]'s compression–decompression cycle, split at its densest frame:
// the frames in time order up to and including the first frame of largest φ are the
// compression branch (where φ_J is found), the rest the decompression branch (φ_uJ). The
// structure table's `branch` column, the α fits per branch and the states of Figs. 3 and 5
// all split here.

#include <cstddef>

namespace jamvib::core {

enum class Branch { Compression = 0, Decompression = 1 };

inline const char* branch_name(Branch branch) {
  return branch == Branch::Compression ? "compression" : "decompression";
}

// Index of the first frame of largest φ among `count` frames in time order (0 when there
// are none); phi_of(k) gives frame k's φ.
template <typename PhiOf>
std::size_t densest_frame(std::size_t count, PhiOf phi_of) {
  std::size_t densest = 0;
  for (std::size_t k = 1; k < count; ++k)
    if (phi_of(k) > phi_of(densest)) densest = k;
  return densest;
}

inline Branch branch_of(std::size_t frame, std::size_t densest) {
  return frame <= densest ? Branch::Compression : Branch::Decompression;
}

}  // namespace jamvib::core
