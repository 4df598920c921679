/* -*- c++ -*- ----------------------------------------------------------
   jamvib: what the jamvib computes need from LAMMPS beyond its style interface —
   ghost atoms consistent with the current box, the ghost cutoff a run will have, and
   reading a (possibly compressed) file the way LAMMPS's own readers do.
------------------------------------------------------------------------- */

#ifndef JAMVIB_LAMMPS_SUPPORT_H
#define JAMVIB_LAMMPS_SUPPORT_H

#include <cstdio>
#include <streambuf>
#include <string>

namespace LAMMPS_NS {

class LAMMPS;

namespace jamvib_support {

// A box-changing fix (fix deform, deform/cosine, npt, press/berendsen, ...) remaps the box
// and the owned atoms at end_of_step, after this step's communication: until the next
// step, ghost atoms keep the positions and periodic shifts of the old box. Computes
// invoked at output (thermo, dumps, fix ave/*) then see owned and ghost atoms of two
// different boxes. This forwards the owned positions to their ghosts again, with the
// current box's periodic shifts, whenever a fix may change the box; it is what the next
// step's Comm::forward_comm() would do, so it changes nothing else.
void refresh_ghosts_if_box_changes(LAMMPS *lmp);

// The communication cutoff the next run will have, valid inside Compute::init(): there
// Neighbor::init() has not yet run (it follows Modify::init()), so
// Comm::get_comm_cutoff() still reports the previous run's value (0 before the first).
// Same rule as Neighbor::init() and Comm::get_comm_cutoff(): the largest pair cutoff plus
// the skin, or comm_modify cutoff if larger (bond-length heuristics aside).
double ghost_cutoff_at_init(LAMMPS *lmp);

// Reads a text file, or one compressed with gzip, bzip2, xz, zstd or lzma (by its
// extension), through LAMMPS's platform::compressed_read as read_dump and read_data do.
class InputFile : public std::streambuf {
 public:
  explicit InputFile(const std::string &path);
  ~InputFile() override;
  InputFile(const InputFile &) = delete;
  InputFile &operator=(const InputFile &) = delete;
  bool is_open() const { return file != nullptr; }
  bool compressed() const { return piped; }
  // Reads to the end and closes: false when the decompressor exited with an error (a
  // truncated or corrupt compressed file), true for plain files.
  bool finish();

 protected:
  int_type underflow() override;

 private:
  FILE *file;
  bool piped;
  char buffer[1 << 16];
};

}    // namespace jamvib_support
}    // namespace LAMMPS_NS

#endif
