#pragma once
// What every rank holds, concatenated on rank 0 in rank order: the gather of the lengths,
// their offsets and the MPI_Gatherv, in one place. And RankFailure: errors of work done by
// one rank alone, agreed on by all ranks before the next collective call.

#include <mpi.h>

#include <exception>
#include <string>
#include <vector>

#include "jamvib/analyzer/errors.hpp"

namespace jamvib {

template <typename T>
MPI_Datatype mpi_datatype();
template <>
inline MPI_Datatype mpi_datatype<double>() { return MPI_DOUBLE; }
template <>
inline MPI_Datatype mpi_datatype<long long>() { return MPI_LONG_LONG; }
template <>
inline MPI_Datatype mpi_datatype<char>() { return MPI_CHAR; }

// The concatenation on rank 0 (empty on the others); `lengths`, if given, receives each
// rank's length on rank 0.
template <typename T>
std::vector<T> gather_on_zero(MPI_Comm comm, const std::vector<T>& mine, std::vector<int>* lengths = nullptr) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &ranks);
  const int length = static_cast<int>(mine.size());
  std::vector<int> counts(ranks), offsets(ranks, 0);
  MPI_Gather(&length, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  int total = 0;
  for (int r = 0; r < ranks; ++r) {
    offsets[r] = total;
    total += counts[r];
  }
  std::vector<T> all(rank == 0 ? total : 0);
  MPI_Gatherv(mine.data(), length, mpi_datatype<T>(), all.data(), counts.data(), offsets.data(), mpi_datatype<T>(), 0,
              comm);
  if (lengths) *lengths = rank == 0 ? counts : std::vector<int>();
  return all;
}

// Work that one rank does alone (its share of the frames) may fail there only; were that
// rank to leave, the others would wait in their next collective call for ever. run()
// keeps the first error of this rank and skips later work; agree(), called by every rank
// before the next collective, makes every rank throw the same CollectiveError (the message
// of the lowest failing rank) when any rank failed.
class RankFailure {
 public:
  template <typename Work>
  void run(Work&& work) {
    if (failed_) return;
    try {
      work();
    } catch (const CollectiveError& error) {  // agreed by a nested group: keep where it arose
      failed_ = true;
      message_ = error.message();
      prefix_ = error.prefix();
      option_ = error.option();
      problem_ = error.problem();
    } catch (const OptionError& error) {
      failed_ = true;
      message_ = error.what();
      option_ = error.option();
      problem_ = error.problem();
    } catch (const std::exception& error) {
      failed_ = true;
      message_ = error.what();
    }
  }
  bool failed() const { return failed_; }

  void agree(MPI_Comm comm) const {
    int rank = 0, ranks = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &ranks);
    const int mine = failed_ ? rank : ranks;
    int first = ranks;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
    if (first == ranks) return;
    std::string message = message_, prefix = prefix_, option = option_, problem = problem_;
    for (std::string* text : {&message, &prefix, &option, &problem}) broadcast(comm, first, *text);
    if (prefix.empty() && ranks > 1) prefix = "rank " + std::to_string(first) + ": ";
    throw CollectiveError(message, prefix, option, problem);
  }

 private:
  static void broadcast(MPI_Comm comm, int root, std::string& text) {
    int length = static_cast<int>(text.size());
    MPI_Bcast(&length, 1, MPI_INT, root, comm);
    text.resize(static_cast<std::size_t>(length));
    MPI_Bcast(text.data(), length, MPI_CHAR, root, comm);
  }

  bool failed_ = false;
  std::string message_, prefix_, option_, problem_;
};

}  // namespace jamvib
