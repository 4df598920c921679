#pragma once
// What every rank holds, concatenated on rank 0 in rank order: the gather of the lengths,
// their offsets and the MPI_Gatherv, in one place.

#include <mpi.h>

#include <string>
#include <vector>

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

// One string per rank, on rank 0, in rank order (empty elsewhere).
inline std::vector<std::string> gather_strings_on_zero(MPI_Comm comm, const std::string& mine) {
  std::vector<int> lengths;
  const std::vector<char> all = gather_on_zero(comm, std::vector<char>(mine.begin(), mine.end()), &lengths);
  std::vector<std::string> parts;
  std::size_t offset = 0;
  for (int length : lengths) {
    parts.emplace_back(all.begin() + offset, all.begin() + offset + length);
    offset += length;
  }
  return parts;
}

}  // namespace jamvib
