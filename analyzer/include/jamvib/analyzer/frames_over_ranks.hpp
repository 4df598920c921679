#pragma once
// Frames over MPI ranks: the one loop behind every multi-frame subcommand.
//
// Every rank reads every frame, so an input error arises on all ranks alike and needs no
// agreement. A frame is analysed either by one rank (frame k by rank k mod size: frames
// are independent, each rank solves alone) or by all ranks together (one collective solve
// per frame). Work done by one rank alone may fail there only: failures are agreed before
// any collective call (RankFailure), so no rank waits for one that left.

#include <mpi.h>

#include <cstddef>

#include "jamvib/analyzer/frames.hpp"
#include "jamvib/analyzer/mpi_gather.hpp"

namespace jamvib {

class FrameDistribution {
 public:
  enum class Mode { OneRankPerFrame, AllRanksPerFrame };
  FrameDistribution(MPI_Comm comm, Mode mode) : comm_(comm), mode_(mode) {
    MPI_Comm_rank(comm, &rank_);
    MPI_Comm_size(comm, &size_);
  }
  MPI_Comm comm() const { return comm_; }
  bool collective() const { return mode_ == Mode::AllRanksPerFrame; }
  // Whether this rank analyses the frame with this index (in the order of selection).
  bool mine(std::size_t index) const {
    return collective() || static_cast<int>(index % static_cast<std::size_t>(size_)) == rank_;
  }
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  MPI_Comm comm_;
  Mode mode_;
  int rank_ = 0, size_ = 1;
};

// Reads the stream; for each frame that `select(frame)` accepts, with its index among the
// accepted ones, runs `analyse(index, frame)` where the distribution says, then
// `after(index, frame)` on every rank (progress). Returns the number of accepted frames.
// Throws CollectiveError on every rank when the analysis of any frame failed.
template <typename Select, typename Analyse, typename After>
std::size_t frames_over_ranks(FrameStream& stream, const FrameDistribution& distribution, Select&& select,
                              Analyse&& analyse, After&& after) {
  RankFailure failure;
  Frame frame;
  std::size_t count = 0;
  while (stream.next(frame)) {
    if (!select(static_cast<const Frame&>(frame))) continue;
    const std::size_t index = count++;
    if (distribution.mine(index)) failure.run([&] { analyse(index, static_cast<const Frame&>(frame)); });
    // A collective solve may only start when the previous one succeeded everywhere.
    if (distribution.collective()) failure.agree(distribution.comm());
    after(index, static_cast<const Frame&>(frame));
  }
  failure.agree(distribution.comm());
  return count;
}

template <typename Analyse>
std::size_t frames_over_ranks(FrameStream& stream, const FrameDistribution& distribution, Analyse&& analyse) {
  return frames_over_ranks(
      stream, distribution, [](const Frame&) { return true; }, analyse, [](std::size_t, const Frame&) {});
}

}  // namespace jamvib
