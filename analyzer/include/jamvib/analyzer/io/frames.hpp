#pragma once
// LAMMPS dump frames for the analyzer: many files (globs), plain or gzip, one or many
// frames each, streamed in timestep order (memory O(N) whatever the file size), checked
// for what the analysis relies on.

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "jamvib/core/contacts/contact_search.hpp"
#include "jamvib/core/dump/dump_frame.hpp"

namespace jamvib {

// A frame as the analyses see it: d = 2 when every z is equal (or forced), else 3.
struct Frame {
  std::string source;        // file it came from
  std::int64_t timestep = 0;
  double time = 0.0;         // NaN unless the dump carries ITEM: TIME
  int dimension = 2;
  core::Box<3> box;          // lo, length, periodic (z unused in 2d)
  // The upper bounds as the dump wrote them: lo + length need not round back to them, and
  // a dump written from this frame (per_atom_dump.hpp) must give them bit for bit. NaN
  // when the frame was not read from a dump.
  std::array<double, 3> box_hi{std::nan(""), std::nan(""), std::nan("")};
  std::array<std::string, 3> boundary{"pp", "pp", "pp"};  // LAMMPS's letters (core::DumpFrame)
  std::vector<std::int64_t> ids;
  std::vector<int> types;
  std::vector<std::array<double, 3>> positions;
  std::vector<double> radii;
  std::vector<double> masses;  // empty unless the dump has a mass column
  std::vector<std::array<double, 3>> velocities;  // empty unless the dump has vx, vy
  std::vector<std::vector<double>> columns;  // ReadOptions::columns, in that order
  int least_digits = 99;

  std::size_t size() const { return ids.size(); }
  double packing_fraction() const;

  // The box and the positions in the d-dimensional form the core kernels take.
  template <int Dim>
  core::Box<Dim> box_of_dimension() const {
    core::Box<Dim> result;
    for (int d = 0; d < Dim; ++d) {
      result.lo[d] = box.lo[d];
      result.length[d] = box.length[d];
      result.periodic[d] = box.periodic[d];
    }
    return result;
  }
  template <int Dim>
  std::vector<core::Vector<Dim>> positions_of_dimension() const {
    std::vector<core::Vector<Dim>> result(size());
    for (std::size_t i = 0; i < size(); ++i)
      for (int d = 0; d < Dim; ++d) result[i][d] = positions[i][d];
    return result;
  }
};

struct ReadOptions {
  int dimension = 0;         // 0: detect (2 when all z are equal), else 2 or 3
  std::vector<std::string> columns;  // further per-atom columns every frame must have, by header name
};

// What every analysis relies on, for a frame however it was made (a dump, arrays from
// Python): one entry per atom in each array, unique ids >= 0, positive finite radii (and
// masses), finite coordinates no more than a box length outside a box of positive finite
// lengths. Throws InputError naming frame.source. FrameStream::next calls it on every frame.
void check_frame(const Frame& frame);

// Refuses a frame whose box is not periodic along each of its d axes, for an analysis
// (named in the message) defined only there.
void require_periodic(const Frame& frame, const std::string& analysis);

class FrameStream {
 public:
  // Patterns are paths or globs; files are ordered by their first timestep. Timesteps must
  // increase strictly through the stream: within a file and from file to file (no two
  // files share one, a file's frames do not run past the next file's first).
  FrameStream(const std::vector<std::string>& patterns, ReadOptions options = {});
  ~FrameStream();
  FrameStream(const FrameStream&) = delete;
  FrameStream& operator=(const FrameStream&) = delete;

  // The next frame; false after the last. Throws InputError naming file and line.
  bool next(Frame& frame);
  const std::vector<std::string>& files() const { return files_; }
  // One warning per stream, "" if none: coordinates with too few digits for overlaps.
  const std::string& precision_warning() const { return precision_warning_; }

  struct Open;  // an open dump file and its reader (frames.cpp)

 private:
  std::vector<std::string> files_;
  std::size_t current_ = 0;
  std::unique_ptr<Open> open_;
  ReadOptions options_;
  std::string precision_warning_;
  int dimension_ = 0;        // of the first frame: all must match
  std::int64_t last_timestep_ = 0;  // of the previous frame, read at last_place_
  std::string last_place_;          // "" before the first frame
};

// The first frame with this timestep (the first frame of all when step < 0) into `frame`;
// false when the stream has none.
bool find_frame(FrameStream& stream, long long step, Frame& frame);

}  // namespace jamvib
