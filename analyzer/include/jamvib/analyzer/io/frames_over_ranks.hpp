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
#include <type_traits>
#include <vector>

#include "jamvib/analyzer/io/frames.hpp"
#include "jamvib/analyzer/parallel/mpi_gather.hpp"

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

// The rows of frames analysed one per rank, made whole on every rank: each rank contributes
// its own rows and zeros for the others, so one sum over the ranks gathers them.
// `fields(row, f)` calls f on every number of a row, in one order; integers travel as long
// long (a timestep of 2^53 + 1 survives), the rest as double.
template <typename Row, typename Fields>
void gather_frame_rows(const FrameDistribution& distribution, std::vector<Row>& rows, Fields&& fields) {
  std::vector<double> reals;
  std::vector<long long> integers;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const bool mine = distribution.mine(k);
    fields(rows[k], [&](auto& value) {
      if constexpr (std::is_integral_v<std::decay_t<decltype(value)>>)
        integers.push_back(mine ? static_cast<long long>(value) : 0);
      else
        reals.push_back(mine ? static_cast<double>(value) : 0.0);
    });
  }
  MPI_Allreduce(MPI_IN_PLACE, reals.data(), static_cast<int>(reals.size()), MPI_DOUBLE, MPI_SUM, distribution.comm());
  MPI_Allreduce(MPI_IN_PLACE, integers.data(), static_cast<int>(integers.size()), MPI_LONG_LONG, MPI_SUM,
                distribution.comm());
  std::size_t next_real = 0, next_integer = 0;
  for (Row& row : rows)
    fields(row, [&](auto& value) {
      using Value = std::decay_t<decltype(value)>;
      if constexpr (std::is_integral_v<Value>)
        value = static_cast<Value>(integers[next_integer++]);
      else
        value = static_cast<Value>(reals[next_real++]);
    });
}

template <typename Analyse>
std::size_t frames_over_ranks(FrameStream& stream, const FrameDistribution& distribution, Analyse&& analyse) {
  return frames_over_ranks(
      stream, distribution, [](const Frame&) { return true; }, analyse, [](std::size_t, const Frame&) {});
}

}  // namespace jamvib
