/* -*- c++ -*- ----------------------------------------------------------
   jamvib: what differs between the LAMMPS releases the plugin builds against, from
   29Sep2021 to 4Jul2026, in one place, so that the styles are written once.

   Headers are detected here with __has_include; functions and members by CMake's
   feature checks against the LAMMPS_SOURCE_DIR the plugin is compiled with
   (cmake/JamvibLammps.cmake defines JAMVIB_LAMMPS_HAS_* to 0 or 1; a build without them
   assumes the newest API). Each shim names the release that made it necessary; each
   behaves as the newer API does, so the styles give the same results on every release.
------------------------------------------------------------------------- */

#ifndef JAMVIB_LAMMPS_COMPAT_H
#define JAMVIB_LAMMPS_COMPAT_H

#include "comm.h"
#include "compute.h"
#include "error.h"
#include "fix_deform.h"
#include "force.h"
#include "kspace.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "npair.h"
#include "utils.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <unistd.h>

// The per-atom and global stores (15Sep2022 split fix STORE into STORE/GLOBAL and
// STORE/PERATOM; 28Mar2023 renamed STORE/PERATOM to STORE/ATOM with new arguments).
#if __has_include("fix_store_atom.h")
#include "fix_store_atom.h"
#include "fix_store_global.h"
#define JAMVIB_LAMMPS_STORE_ERA 3
#elif __has_include("fix_store_peratom.h")
#include "fix_store_global.h"
#include "fix_store_peratom.h"
#define JAMVIB_LAMMPS_STORE_ERA 2
#else
#include "fix_store.h"
#define JAMVIB_LAMMPS_STORE_ERA 1
#endif

#if __has_include("platform.h")
#include "platform.h"
#define JAMVIB_LAMMPS_HAS_PLATFORM 1
#else
#define JAMVIB_LAMMPS_HAS_PLATFORM 0
#endif

#ifndef JAMVIB_LAMMPS_HAS_MISSING_CMD_ARGS
#define JAMVIB_LAMMPS_HAS_MISSING_CMD_ARGS 1
#endif
#ifndef JAMVIB_LAMMPS_HAS_UTILS_LOGICAL
#define JAMVIB_LAMMPS_HAS_UTILS_LOGICAL 1
#endif
#ifndef JAMVIB_LAMMPS_HAS_GET_FIX_BY_ID
#define JAMVIB_LAMMPS_HAS_GET_FIX_BY_ID 1
#endif
#ifndef JAMVIB_LAMMPS_HAS_GET_COMPUTE_BY_ID
#define JAMVIB_LAMMPS_HAS_GET_COMPUTE_BY_ID 1
#endif
#ifndef JAMVIB_LAMMPS_HAS_ADD_REQUEST
#define JAMVIB_LAMMPS_HAS_ADD_REQUEST 1
#endif
#ifndef JAMVIB_LAMMPS_HAS_FORWARD_COMM_COMPUTE
#define JAMVIB_LAMMPS_HAS_FORWARD_COMM_COMPUTE 1
#endif
#ifndef JAMVIB_LAMMPS_HAS_UPDATE_DOMAIN
#define JAMVIB_LAMMPS_HAS_UPDATE_DOMAIN 1
#endif

namespace LAMMPS_NS::jamvib_compat {

// The internal fixes that keep a per-atom array (migrating with the atoms, in restart
// files) and a global vector (in restart files).
#if JAMVIB_LAMMPS_STORE_ERA == 3
using PerAtomStore = FixStoreAtom;
using GlobalStore = FixStoreGlobal;
inline std::string per_atom_store_style(int columns)
{
  return fmt::format("STORE/ATOM {} 0 0 1", columns);    // n1 n2 gflag rflag
}
inline std::string global_store_style(int rows)
{
  return fmt::format("STORE/GLOBAL {} 1", rows);
}
#elif JAMVIB_LAMMPS_STORE_ERA == 2
using PerAtomStore = FixStorePeratom;
using GlobalStore = FixStoreGlobal;
inline std::string per_atom_store_style(int columns)
{
  return fmt::format("STORE/PERATOM 1 {}", columns);    // rflag n2 (an array when n2 > 1)
}
inline std::string global_store_style(int rows)
{
  return fmt::format("STORE/GLOBAL {} 1", rows);
}
#else
using PerAtomStore = FixStore;
using GlobalStore = FixStore;
inline std::string per_atom_store_style(int columns)
{
  return fmt::format("STORE peratom 1 {}", columns);    // rflag nvalues
}
inline std::string global_store_style(int rows)
{
  return fmt::format("STORE global {} 1", rows);
}
#endif

// utils::missing_cmd_args: not in 29Sep2021 (present by 23Jun2022); same message.
inline void missing_cmd_args(const std::string &file, int line, const std::string &cmd, Error *error)
{
#if JAMVIB_LAMMPS_HAS_MISSING_CMD_ARGS
  utils::missing_cmd_args(file, line, cmd, error);
#else
  if (error) error->all(file, line, fmt::format("Illegal {} command: missing argument(s)", cmd));
#endif
}

// utils::logical: not in 29Sep2021 (present by 23Jun2022); same words and message.
inline int logical(const char *file, int line, const std::string &word, bool do_abort, LAMMPS *lmp)
{
#if JAMVIB_LAMMPS_HAS_UTILS_LOGICAL
  return utils::logical(file, line, word, do_abort, lmp);
#else
  if (word == "yes" || word == "on" || word == "true" || word == "1") return 1;
  if (word == "no" || word == "off" || word == "false" || word == "0") return 0;
  const std::string message = word.empty()
      ? std::string("Expected boolean parameter instead of NULL or empty string in input script or data file")
      : "Expected boolean parameter instead of '" + word + "' in input script or data file";
  if (do_abort) lmp->error->one(file, line, message);
  lmp->error->all(file, line, message);
#endif
}

// Modify::get_fix_by_id: not in 29Sep2021 (present by 23Jun2022).
inline Fix *fix_by_id(Modify *modify, const std::string &id)
{
#if JAMVIB_LAMMPS_HAS_GET_FIX_BY_ID
  return modify->get_fix_by_id(id);
#else
  const int index = modify->find_fix(id);
  return index < 0 ? nullptr : modify->fix[index];
#endif
}

// Modify::get_compute_by_id: not in 29Sep2021 (present by 23Jun2022).
inline Compute *compute_by_id(Modify *modify, const std::string &id)
{
#if JAMVIB_LAMMPS_HAS_GET_COMPUTE_BY_ID
  return modify->get_compute_by_id(id);
#else
  const int index = modify->find_compute(id);
  return index < 0 ? nullptr : modify->compute[index];
#endif
}

// Neighbor::add_request with NeighConst flags and Comm::forward_comm(Compute *): 24Mar2022
// (before: requests filled in field by field, Comm::forward_comm_compute).
struct NeighborListRequest {
  bool full = false;          // full list (default: half)
  bool size = false;          // cutoff from the particle radii
  bool newton_off = false;    // every owned-ghost pair on both ranks
  double cutoff = 0.0;        // > 0: a cutoff of its own
};
// `instance` is the compute's instance_me (protected in Compute).
inline void request_occasional_list(Neighbor *neighbor, Compute *compute, int instance,
                                    const NeighborListRequest &wanted)
{
#if JAMVIB_LAMMPS_HAS_ADD_REQUEST
  int flags = NeighConst::REQ_OCCASIONAL;
  if (wanted.full) flags |= NeighConst::REQ_FULL;
  if (wanted.size) flags |= NeighConst::REQ_SIZE;
  if (wanted.newton_off) flags |= NeighConst::REQ_NEWTON_OFF;
  (void) instance;
  NeighRequest *request = neighbor->add_request(compute, flags);
  if (wanted.cutoff > 0.0) request->set_cutoff(wanted.cutoff);
#else
  const int index = neighbor->request(compute, instance);
  NeighRequest *request = neighbor->requests[index];
  request->pair = 0;
  request->compute = 1;
  request->occasional = 1;
  if (wanted.full) {
    request->half = 0;
    request->full = 1;
  }
  if (wanted.size) request->size = 1;
  if (wanted.newton_off) request->newton = 2;
  if (wanted.cutoff > 0.0) {
    request->cut = 1;
    request->cutoff = wanted.cutoff;
  }
#endif
}
// An occasional list of the current configuration. 29Sep2021's Neighbor::build_one() keeps
// a list built on the very step of a later reneighbouring, whose ghost indices that
// reneighbouring renumbered (a run starting where the last invocation was); later
// releases reset occasional lists at every reneighbouring. The computes need a fresh list
// at each invocation anyway, so the rebuild is forced in every release.
inline void build_occasional_list(Neighbor *neighbor, NeighList *list)
{
  if (list->np) list->np->last_build = -1;
  neighbor->build_one(list);
}

inline void forward_comm(Comm *comm, Compute *compute)
{
#if JAMVIB_LAMMPS_HAS_FORWARD_COMM_COMPUTE
  comm->forward_comm(compute);
#else
  comm->forward_comm_compute(compute);
#endif
}

// Reading a file compressed by extension through the external decompressor, as LAMMPS's
// readers do: platform::compressed_read, not in 29Sep2021 (present by 23Jun2022).
// Before it, the same commands and quoting as platform::compressed_read of 4Feb2025.
#if JAMVIB_LAMMPS_HAS_PLATFORM
inline bool has_compress_extension(const std::string &path)
{
  return platform::has_compress_extension(path);
}
inline FILE *compressed_read(const std::string &path)
{
  return platform::compressed_read(path);
}
inline int compressed_close(FILE *file)
{
  return platform::pclose(file);
}
inline bool file_is_readable(const std::string &path)
{
  return platform::file_is_readable(path);
}
#else
namespace detail {
inline const char *decompress_command(const std::string &path)
{
  const std::string::size_type dot = path.find_last_of('.');
  if (dot == std::string::npos) return nullptr;
  const std::string extension = path.substr(dot + 1);
  if (extension == "gz") return "gzip -cdf ";
  if (extension == "bz2") return "bzip2 -cdf ";
  if (extension == "zst") return "zstd -cdf ";
  if (extension == "xz") return "xz -cdf ";
  if (extension == "lzma") return "xz --format=lzma -cdf ";
  if (extension == "lz4") return "lz4 -cdf ";
  return nullptr;
}
// Whether the decompressor (the command's first word) is an executable in PATH, as
// platform::compressed_read checks before it opens the pipe.
inline bool on_path(const std::string &command)
{
  const std::string name = command.substr(0, command.find(' '));
  const char *path = std::getenv("PATH");
  std::string folders = path ? path : "";
  for (std::string::size_type start = 0; start <= folders.size();) {
    const std::string::size_type end = std::min(folders.find(':', start), folders.size());
    const std::string candidate = folders.substr(start, end - start) + "/" + name;
    if (end > start && access(candidate.c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}
}    // namespace detail
inline bool has_compress_extension(const std::string &path)
{
  return detail::decompress_command(path) != nullptr;
}
inline FILE *compressed_read(const std::string &path)
{
  const char *command = detail::decompress_command(path);
  if (!command || !detail::on_path(command)) return nullptr;
  return popen((command + ("\"" + path + "\"")).c_str(), "r");
}
inline int compressed_close(FILE *file)
{
  return pclose(file);
}
inline bool file_is_readable(const std::string &path)
{
  return utils::file_is_readable(path);
}
#endif

// The box update of a fix deform child from the targets it set in set[].lo/hi_target
// (with the atoms, rigid bodies and KSpace brought along): FixDeform::update_domain(),
// added in 17Apr2024. Before it FixDeform::end_of_step() computed the targets of
// 'scale' dimensions as lo_start + delta * (lo_stop - lo_start) and then updated the box:
// with start = stop = target, that is the target exactly, and the rest is the same update.
class FixDeformChild : public FixDeform {
 public:
  using FixDeform::FixDeform;

 protected:
  // The box dimensions 0 .. ndeformed-1 are 'scale' dimensions with their targets set.
  // (Not named update_box: 4Jul2026's FixDeform has a virtual of that name.)
  void apply_targets(int ndeformed)
  {
#if JAMVIB_LAMMPS_HAS_UPDATE_DOMAIN
    (void) ndeformed;
    update_domain();
    if (kspace_flag) force->kspace->setup();
#else
    for (int i = 0; i < ndeformed; i++) {
      set[i].lo_start = set[i].lo_stop = set[i].lo_target;
      set[i].hi_start = set[i].hi_stop = set[i].hi_target;
    }
    FixDeform::end_of_step();
#endif
  }
};

}    // namespace LAMMPS_NS::jamvib_compat

#endif
