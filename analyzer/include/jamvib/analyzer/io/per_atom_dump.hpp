#pragma once
// Per-atom results as LAMMPS text dumps, which OVITO opens and LAMMPS reads back
// (read_dump, rerun): each frame exactly as `dump custom` lays it out,
//
//   ITEM: TIME            (only when the frame has a time: dump_modify time yes)
//   ITEM: TIMESTEP
//   ITEM: NUMBER OF ATOMS
//   ITEM: BOX BOUNDS pp pp pp   (LAMMPS's boundary letters: see below)
//   lo hi (x, y, z; in 2d the z bounds as the input dump had them)
//   ITEM: ATOMS id type x y z radius <columns...>
//
// one row per atom in frame order, every real number with %.17g, so that positions, radii
// and bounds round-trip bit for bit; NaN is written `nan`, as LAMMPS writes it.
//
// The boundary letters are the input dump's (Frame::boundary: p, f, s, m per side); a frame
// whose letters are missing or disagree with its periodicity gets pp or ff. The bounds are
// the input's either way (LAMMPS's read_dump does not read the letters).
//
// Column names follow OVITO's LAMMPS dump reader (LAMMPSTextDumpImporter), which matches
// them case-insensitively: id → Particle Identifier, type → Particle Type, x y z →
// Position, radius → Radius, Coordination → Coordination, c_stress[1..6] → Stress Tensor
// (LAMMPS's order xx yy zz xy xz yz); any other name becomes a property of that name. So a
// contact number column is `Coordination`, never `Z`, which OVITO would take for the z
// coordinate.
//
// Two styles (DumpStyle, the CLI's --dump-style; docs/outputs.md says who reads what):
//   - ovito (the default): the layout above, OVITO's names, ITEM: TIME when the frame had
//     a time;
//   - portable: for readers that know fewer names. Every column beyond id type x y z gets
//     LAMMPS's compute prefix c_ unless it has one of c_ f_ v_ already (radius ->
//     c_radius, Coordination -> c_Coordination, c_stress[1] stays): ASE's lammps-dump-text
//     reader keeps only c_/f_/v_ columns besides its own names (and drops radius). No ITEM:
//     TIME: MDAnalysis's LAMMPSDUMP reader takes every frame for TIMESTEP, NUMBER OF ATOMS,
//     BOX BOUNDS and ATOMS alone. LAMMPS (read_dump, rerun: x y z) and jamvib (c_radius is
//     a radius) read it as they read the ovito style; the time is lost.
//
// Where frames go: a path with `*` gives one file per frame, the first `*` replaced by the
// timestep (as LAMMPS's dump does); any other path gets every frame of the run, in frame
// order. A name ending in .gz is gzip-compressed.

#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "jamvib/analyzer/io/frames.hpp"

namespace jamvib {

enum class DumpStyle { Ovito, Portable };

// A named per-atom column, one value per atom in frame order.
struct DumpColumn {
  std::string name;
  std::vector<double> values;
};

// One frame's text. A column that is not one value per atom, or a name that is empty or
// holds a blank, is a std::invalid_argument (a caller's bug).
std::string per_atom_dump_text(const Frame& frame, const std::vector<DumpColumn>& columns,
                               DumpStyle style = DumpStyle::Ovito);

// gzip (RFC 1952, zlib's default level, no name or time in the header: the same text
// gives the same bytes) of a whole text.
std::string gzip_text(const std::string& text);

// Writes the frames of a run to `path` under MPI, each frame by the rank that owns its
// result, never half-written:
//   - one file per frame (`*`): the owner writes it (temporary + rename), checked against
//     the inputs and the other outputs first;
//   - one file: frames come out in frame order whatever rank made them. Rank 0 appends
//     the frames it can (the next in order) to a temporary beside the target; any other
//     frame goes to a part file beside it, which rank 0 appends in order in finish()
//     before renaming the temporary over the target. Memory stays one frame per rank.
// A file per frame is written beside its place and renamed into it by finish(). Temporaries
// left by a run that failed are removed by the destructor: a refused run leaves no file.
class PerAtomDumpWriter {
 public:
  // Collective over `comm`. Refuses (UsageError, on every rank alike) a one-file path that
  // check_output_paths refuses against `inputs` and `other_outputs` (a directory, a device,
  // an input), or a path that names a folder ("dir/"). Every frame is written in `style`.
  PerAtomDumpWriter(MPI_Comm comm, std::string path, std::vector<std::string> inputs,
                    std::vector<std::string> other_outputs, DumpStyle style = DumpStyle::Ovito);
  ~PerAtomDumpWriter();
  PerAtomDumpWriter(const PerAtomDumpWriter&) = delete;
  PerAtomDumpWriter& operator=(const PerAtomDumpWriter&) = delete;

  const std::string& path() const { return path_; }
  // The file a frame with this timestep goes to.
  std::string file_of(std::int64_t timestep) const;

  // The frame with this index (its place among the run's frames, 0, 1, ...): called once
  // per index, by one rank, the one that owns its result.
  void write(std::size_t index, const Frame& frame, const std::vector<DumpColumn>& columns);

  // Collective, after every write of the `frames` frames on every rank (and after their
  // failures were agreed): assembles the one file. Every rank throws the same
  // CollectiveError when rank 0 could not.
  void finish(std::size_t frames);

 private:
  struct Output;
  std::string part_of(std::size_t index) const;
  void append(const std::string& text);

  MPI_Comm comm_;
  int rank_ = 0;
  std::string path_;
  std::vector<std::string> inputs_, other_outputs_;
  bool per_frame_ = false, gzip_ = false;
  DumpStyle style_ = DumpStyle::Ovito;
  std::string token_;                   // rank 0's process id: names the temporaries
  std::size_t next_ = 0;                // rank 0: the next frame the one file needs
  std::unique_ptr<Output> output_;      // rank 0: the open temporary of the one file
  std::vector<std::string> my_parts_;   // part files this rank wrote and rank 0 has not taken
  // per frame: the temporaries this rank wrote and their places, renamed in finish()
  std::vector<std::pair<std::string, std::string>> my_frames_;
};

}  // namespace jamvib
