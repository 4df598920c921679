/* ----------------------------------------------------------------------
   jamvib: compute nonaffine/atom. See compute_nonaffine_atom.h and
   doc/compute_nonaffine_atom.rst.

   One LAMMPS style, one file (as LAMMPS keeps fix_deform.cpp or
   fix_nonaffine_displacement.cpp whole): the reference store (stored,
   updated or read from a file, migrating with the atoms and surviving
   restarts), the per-atom fit and the exact count of lost reference
   neighbours share this style's members and lifecycle. The physics is not
   here: the neighbourhood rule, the fit and the totals are core/nonaffine.hpp.
------------------------------------------------------------------------- */

#include "compute_nonaffine_atom.h"
#include "lammps_compat.h"
#include "lammps_support.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <istream>
#include <limits>
#include <memory>

#include <Eigen/Dense>

#include "jamvib/core/contacts/contact_search.hpp"
#include "jamvib/core/dump/dump_frame.hpp"
#include "jamvib/core/nonaffine/nonaffine.hpp"
#include "jamvib/core/geometry/species.hpp"

using namespace LAMMPS_NS;
namespace core = jamvib::core;

namespace {
// Domain::h: the box lengths, then the tilts.
enum Shape { XPRD = 0, YPRD, ZPRD, YZ, XZ, XY, NSHAPE };
// Slots of the internal fixes; restart files hold them in this order, so it stays.
// Per atom: the reference position and the atom's id; a row without a reference holds
// NaN and id 0 (no atom has it).
enum AtomSlot { ATOM_X = 0, ATOM_ID = ATOM_X + 3, NATOMSLOTS };
// The reference box: whether one was stored, h, the step of the next update (reference
// update), boxlo, and the number of atoms then.
enum BoxSlot { BOX_SET = 0, BOX_H, NEXT_UPDATE = BOX_H + NSHAPE, BOX_LO, BOX_NATOMS = BOX_LO + 3, NBOXSLOTS };
// One row of the table count_lost gathers from every rank: the reference position, the
// radius and the current position.
enum TableSlot { TABLE_X = 0, TABLE_RADIUS = TABLE_X + 3, TABLE_NOW, TABLE_STRIDE = TABLE_NOW + 3 };
// A reference file's positions are kept in an array indexed by atom id (one lookup per
// atom and step, no hash). Ids with gaps (atoms deleted before the dump was written) are
// accepted up to this many slots per atom, plus a few for small systems with deletions;
// beyond that the array would be sized by the largest id, not the atom count (an id of
// 10^9 would take 24 GB).
constexpr bigint kIdSlotsPerAtom = 4;
constexpr bigint kIdSlotsSpare = 16;
// The search stays below this fraction of half the smallest periodic box length when it
// is set up, so that a box shrinking by up to 20% during the run never lets two periodic
// images of one atom into the list.
constexpr double kImageSafety = 0.8;

// The affine map A = H_now H_ref⁻¹ of the box since the reference, with
// H = [[xprd, xy, xz], [0, yprd, yz], [0, 0, zprd]] from h = (xprd, yprd, zprd, yz, xz, xy);
// in 2d z is left alone.
Eigen::Matrix3d affine_map(const double *then, const double *now, int dimension)
{
  auto box_matrix = [dimension](const double *h) {
    Eigen::Matrix3d m;
    m << h[XPRD], h[XY], h[XZ], 0.0, h[YPRD], h[YZ], 0.0, 0.0, h[ZPRD];
    if (dimension == 2) {
      m(2, 2) = 1.0;
      m(0, 2) = m(1, 2) = 0.0;
    }
    return m;
  };
  return box_matrix(now) * box_matrix(then).inverse();
}

double spectral_norm(const Eigen::Matrix3d &map)
{
  return Eigen::JacobiSVD<Eigen::Matrix3d>(map).singularValues()(0);
}

// A stored box h = (xprd, yprd, zprd, yz, xz, xy) as core's cell, whose minimum image is
// the one both products use.
template <int Dim> core::Box<Dim> image_cell(const double *h, const int *periodic)
{
  core::Box<Dim> cell;
  for (int d = 0; d < Dim; d++) {
    cell.length[d] = h[XPRD + d];
    cell.periodic[d] = periodic[d] != 0;
  }
  cell.tilt = {h[YZ], h[XZ], h[XY]};
  return cell;
}
}    // namespace

/* ----------------------------------------------------------------------
   compute ID group nonaffine/atom (cutoff C | radius F | contacts)
       reference (now | update N | file DUMPFILE) [neighbors reference|current]
       [normalize no|yes] [zmin Z] [species ...]
------------------------------------------------------------------------- */

ComputeNonaffineAtom::ComputeNonaffineAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), neighbourhood{core::NeighbourRegion::Cutoff, 0.0}, reference_mode(Reference::Now),
    update_every(0), next_update(0), neighbors_in_reference(true), normalize(false),
    min_neighbors(core::default_minimum_neighbours(domain->dimension)), species(lmp), store(nullptr), box_store(nullptr), list(nullptr),
    list_cutoff(0.0), built_cutoff(0.0), init_radius(0.0), built_radius(0.0), nmax(0), output(nullptr),
    reference(nullptr), lost_atoms(0.0), warned_run(-1), warned_unreferenced(-1)
{
  const std::string style = "Compute nonaffine/atom";
  if (narg < 4) jamvib_compat::missing_cmd_args(FLERR, "compute nonaffine/atom", error);
  std::fill(file_box, file_box + NSHAPE, 0.0);
  std::fill(file_lo, file_lo + 3, 0.0);

  int iarg = 3;
  const std::string how = arg[iarg];
  if (how == "cutoff" || how == "radius") {
    if (iarg + 2 > narg) jamvib_compat::missing_cmd_args(FLERR, "compute nonaffine/atom " + how, error);
    neighbourhood.region = how == "cutoff" ? core::NeighbourRegion::Cutoff : core::NeighbourRegion::Radius;
    neighbourhood.value = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (!(neighbourhood.value > 0.0)) error->all(FLERR, "{}: {} must be > 0, got {}", style, how, arg[iarg + 1]);
    iarg += 2;
  } else if (how == "contacts") {
    neighbourhood.region = core::NeighbourRegion::Contacts;
    iarg += 1;
  } else {
    error->all(FLERR, "{}: the neighbourhood must be 'cutoff C', 'radius F' or 'contacts', got '{}'", style, how);
  }
  if (neighbourhood.uses_radii() && !atom->radius_flag)
    error->all(FLERR, "{}: '{}' needs per-atom radii (atom_style sphere)", style, how);

  std::string file;
  bool have_reference = false;
  while (iarg < narg) {
    const std::string word = arg[iarg];
    if (word == "species") {
      iarg += species.parse(style, iarg, narg, arg);
      continue;
    }
    if (iarg + 2 > narg) jamvib_compat::missing_cmd_args(FLERR, "compute nonaffine/atom " + word, error);
    const std::string value = arg[iarg + 1];
    if (word == "reference") {
      have_reference = true;
      if (value == "now") {
        reference_mode = Reference::Now;
        iarg += 2;
      } else if (value == "update") {
        if (iarg + 3 > narg) jamvib_compat::missing_cmd_args(FLERR, "compute nonaffine/atom reference update", error);
        reference_mode = Reference::Update;
        update_every = utils::bnumeric(FLERR, arg[iarg + 2], false, lmp);
        if (update_every <= 0) error->all(FLERR, "{}: reference update N needs N > 0, got {}", style, arg[iarg + 2]);
        iarg += 3;
      } else if (value == "file") {
        if (iarg + 3 > narg) jamvib_compat::missing_cmd_args(FLERR, "compute nonaffine/atom reference file", error);
        reference_mode = Reference::File;
        file = arg[iarg + 2];
        iarg += 3;
      } else {
        error->all(FLERR, "{}: reference must be 'now', 'update N' or 'file DUMPFILE', got '{}'", style, value);
      }
    } else if (word == "neighbors") {
      if (value != "reference" && value != "current")
        error->all(FLERR, "{}: neighbors must be 'reference' or 'current', got '{}'", style, value);
      neighbors_in_reference = value == "reference";
      iarg += 2;
    } else if (word == "normalize") {
      normalize = jamvib_compat::logical(FLERR, value, false, lmp) != 0;
      iarg += 2;
    } else if (word == "zmin") {
      min_neighbors = utils::inumeric(FLERR, value.c_str(), false, lmp);
      if (min_neighbors < core::default_minimum_neighbours(domain->dimension))
        error->all(FLERR, "{}: zmin must be at least the dimension {} (a strain needs d neighbours), got {}", style,
                   domain->dimension, value);
      iarg += 2;
    } else {
      error->all(FLERR, "{}: unknown keyword '{}' (expected reference, neighbors, normalize, zmin, species)", style,
                 word);
    }
  }
  if (!have_reference) error->all(FLERR, "{}: missing 'reference now|update N|file DUMPFILE'", style);

  const int dim = domain->dimension;
  tail = GRADIENT + dim * dim;
  peratom_flag = 1;
  size_peratom_cols = tail + NTAIL;
  vector_flag = 1;
  size_vector = NENTRIES;
  // Sums and counts over atoms are extensive (thermo_modify norm yes divides them by the
  // number of atoms), the mean is intensive.
  extvector = -1;
  extlist = new int[size_vector];
  std::fill(extlist, extlist + size_vector, 1);
  extlist[CHI_MEAN] = 0;
  comm_forward = 3;    // a ghost's reference position
  vector = new double[size_vector];
  std::fill(vector, vector + size_vector, 0.0);

  if (reference_mode == Reference::File) {
    read_reference_file(file);
  } else {
    // The reference migrates with the atoms and is written to restart files; after
    // read_restart, defining this compute again restores it instead of taking a new one.
    id_store = std::string(id) + "_NONAFFINE_REFERENCE";
    id_box = std::string(id) + "_NONAFFINE_BOX";
    if (!jamvib_compat::fix_by_id(modify, id_store))
      modify->add_fix(fmt::format("{} {} {}", id_store, group->names[igroup],
                                  jamvib_compat::per_atom_store_style(NATOMSLOTS)));
    if (!jamvib_compat::fix_by_id(modify, id_box))
      modify->add_fix(fmt::format("{} all {}", id_box, jamvib_compat::global_store_style(NBOXSLOTS)));
    // FixStoreAtom leaves the row a created atom takes as it was: after delete_atoms it can
    // hold the deleted atom's reference and id, and that id can be given out again
    // (create_atoms after deleting the largest id, or after reset_atoms id). LAMMPS calls
    // set_arrays() of computes with this flag for every atom it creates.
    create_attribute = 1;
    bind_stores();
    const bool restored = store->restart_reset && box_store->vstore[BOX_SET] != 0.0;
    store->restart_reset = 0;
    if (restored) {
      next_update = static_cast<bigint>(box_store->vstore[NEXT_UPDATE]);
    } else {
      store_reference();
    }
  }
}

ComputeNonaffineAtom::~ComputeNonaffineAtom()
{
  // At LAMMPS teardown Modify deletes the fixes before the computes: only delete ours
  // when they still exist (uncompute, clear).
  if (modify && !id_store.empty()) {
    if (jamvib_compat::fix_by_id(modify, id_store)) modify->delete_fix(id_store);
    if (jamvib_compat::fix_by_id(modify, id_box)) modify->delete_fix(id_box);
  }
  memory->destroy(output);
  memory->destroy(reference);
  delete[] vector;
  delete[] extlist;
}

// The internal fixes by id, every time they are used: `unfix` of either leaves a clear
// error instead of a dangling pointer.
void ComputeNonaffineAtom::bind_stores()
{
  if (reference_mode == Reference::File) return;
  store = dynamic_cast<jamvib_compat::PerAtomStore *>(jamvib_compat::fix_by_id(modify, id_store));
  box_store = dynamic_cast<jamvib_compat::GlobalStore *>(jamvib_compat::fix_by_id(modify, id_box));
  if (!store || !box_store)
    error->all(FLERR,
               "Compute nonaffine/atom {}: its reference is kept in the internal fixes {} and {}, and {} was "
               "removed (unfix); define the compute again to take a new reference",
               id, id_store, id_box, store ? id_box : id_store);
  if (atom->nmax > 0 && store->astore == nullptr)    // none on a rank that never held an atom
    error->all(FLERR, "Compute nonaffine/atom {}: the internal fix {} holds no per-atom array (a store style of "
               "another LAMMPS release?)", id, id_store);
  if (box_store->nrow < NBOXSLOTS)
    error->all(FLERR,
               "Compute nonaffine/atom {}: the reference box restored from the restart file has {} entries, not {} "
               "(written by an older jamvib); define the compute with another ID to take a new reference",
               id, box_store->nrow, static_cast<int>(NBOXSLOTS));
}

/* ---------------------------------------------------------------------- */

// Rank 0 parses the dump's first frame; every rank keeps positions by atom id.
void ComputeNonaffineAtom::read_reference_file(const std::string &path)
{
  const std::string style = "Compute nonaffine/atom";
  core::DumpFrame frame;
  int status = 0;
  std::string message;
  if (comm->me == 0) {
    const std::string broken = "reference file " + path + ": the decompressor reports a corrupt or truncated file";
    // Readable first: a compressed file is read through a pipe, which opens anyway.
    const bool readable = jamvib_compat::file_is_readable(path);
    jamvib_support::InputFile file(readable ? path : std::string());
    if (!readable || !file.is_open()) {
      status = 1;
      message = "cannot open reference file " + path;
    } else {
      try {
        std::istream in(&file);
        core::DumpFrameReader reader(in);
        if (!reader.next(frame)) {
          status = 1;
          message = "reference file " + path + " holds no frame" +
                    (file.compressed() ? " (is it a complete compressed file?)" : "");
        } else if (!file.finish()) {    // a cut or corrupt stream can still end in a parsable frame
          status = 1;
          message = broken;
        }
      } catch (const core::DumpFormatError &failure) {
        status = 1;
        // Text cut by a broken compressed stream reads as malformed: name the real cause.
        message = file.compressed() && !file.finish() ? broken : "reference file " + path + ":" + failure.what();
      } catch (const std::exception &failure) {    // never leave rank 0 alone with the others in MPI_Bcast
        status = 1;
        message = "reference file " + path + ": " + failure.what();
      }
    }
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, world);
  if (status) {
    int length = static_cast<int>(message.size());
    MPI_Bcast(&length, 1, MPI_INT, 0, world);
    message.resize(length);
    MPI_Bcast(message.data(), length, MPI_CHAR, 0, world);
    error->all(FLERR, "{}: {}", style, message);
  }
  bigint count = static_cast<bigint>(frame.ids.size());
  int has_z = frame.has_z ? 1 : 0;
  MPI_Bcast(&count, 1, MPI_LMP_BIGINT, 0, world);
  MPI_Bcast(&has_z, 1, MPI_INT, 0, world);
  if (count != atom->natoms)
    error->all(FLERR, "{}: reference file {} has {} atoms, the system has {}", style, path, count, atom->natoms);
  if (domain->dimension == 3 && !has_z)
    error->all(FLERR, "{}: reference file {} has no z column, but the system is 3d", style, path);
  frame.ids.resize(count);
  frame.positions.resize(count);
  MPI_Bcast(frame.ids.data(), static_cast<int>(count), MPI_INT64_T, 0, world);
  MPI_Bcast(frame.positions.data(), static_cast<int>(3 * count), MPI_DOUBLE, 0, world);
  // A dump's box is orthogonal: h has no tilts.
  for (int d = 0; d < 3; d++) {
    file_box[XPRD + d] = frame.hi[d] - frame.lo[d];
    file_lo[d] = frame.lo[d];
  }
  MPI_Bcast(file_box, NSHAPE, MPI_DOUBLE, 0, world);
  MPI_Bcast(file_lo, 3, MPI_DOUBLE, 0, world);

  std::int64_t max_id = 0;
  for (auto tag : frame.ids) max_id = std::max(max_id, tag);
  if (max_id > kIdSlotsPerAtom * atom->natoms + kIdSlotsSpare)
    error->all(FLERR, "{}: reference file {} has atom id {} for {} atoms (ids must be dense)", style, path, max_id,
               atom->natoms);
  file_positions.assign(3 * (max_id + 1), 0.0);
  file_present.assign(max_id + 1, 0);
  for (bigint k = 0; k < count; k++) {
    const auto tag = frame.ids[k];
    if (tag < 1) error->all(FLERR, "{}: reference file {} has atom id {} (< 1)", style, path, tag);
    if (file_present[tag]) error->all(FLERR, "{}: reference file {} lists atom id {} twice", style, path, tag);
    file_present[tag] = 1;
    for (int d = 0; d < 3; d++) file_positions[3 * tag + d] = frame.positions[k][d];
  }
  bigint missing = 0, total_missing = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->tag[i] > max_id || !file_present[atom->tag[i]]) missing++;
  MPI_Allreduce(&missing, &total_missing, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (total_missing)
    error->all(FLERR, "{}: {} atom ids of the system are absent from reference file {}", style, total_missing, path);
}

// Stores the current positions and box as the reference (now / update).
void ComputeNonaffineAtom::store_reference()
{
  double **x = atom->x;
  for (int i = 0; i < atom->nlocal; i++) {
    for (int d = 0; d < 3; d++) store->astore[i][ATOM_X + d] = x[i][d];
    store->astore[i][ATOM_ID] = static_cast<double>(atom->tag[i]);
  }
  double *slots = box_store->vstore;
  slots[BOX_SET] = 1.0;
  for (int k = 0; k < NSHAPE; k++) slots[BOX_H + k] = domain->h[k];
  if (reference_mode == Reference::Update)
    next_update = (update->ntimestep / update_every + 1) * update_every;
  slots[NEXT_UPDATE] = static_cast<double>(next_update);
  for (int d = 0; d < 3; d++) slots[BOX_LO + d] = domain->boxlo[d];
  slots[BOX_NATOMS] = static_cast<double>(atom->natoms);
}

const double *ComputeNonaffineAtom::reference_box() const
{
  return reference_mode == Reference::File ? file_box : box_store->vstore + BOX_H;
}

const double *ComputeNonaffineAtom::reference_lo() const
{
  return reference_mode == Reference::File ? file_lo : box_store->vstore + BOX_LO;
}

// Reference positions of local atoms from the store or the file; ghosts from their owners.
void ComputeNonaffineAtom::load_reference()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  if (reference_mode == Reference::File) {
    int missing = 0, any = 0;
    for (int i = 0; i < nall; i++) {
      const auto tag = static_cast<std::size_t>(atom->tag[i]);
      if (tag >= file_present.size() || !file_present[tag]) {
        missing = 1;
        continue;
      }
      for (int d = 0; d < 3; d++) reference[i][d] = file_positions[3 * tag + d];
    }
    MPI_Allreduce(&missing, &any, 1, MPI_INT, MPI_MAX, world);
    if (any) error->all(FLERR, "Compute nonaffine/atom: atoms were added that the reference file does not have");
    return;
  }
  // A row whose id slot is not the atom's id belongs to an atom the reference does not know:
  // its reference is NaN ("none"), which the fit and the lost-neighbour count leave out.
  bigint missing = 0, any = 0;
  for (int i = 0; i < nlocal; i++) {
    const bool known = store->astore[i][ATOM_ID] == static_cast<double>(atom->tag[i]);
    for (int d = 0; d < 3; d++) reference[i][d] = known ? store->astore[i][ATOM_X + d] : std::nan("");
    if (!known) missing++;
  }
  MPI_Allreduce(&missing, &any, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (any && reference_mode == Reference::Update) {
    // Atoms inserted (fix pour, create_atoms) or renumbered since the last update get a
    // reference at the next one; until then they are invalid.
    if (comm->me == 0 && warned_unreferenced != update->firststep)
      error->warning(FLERR,
                     "Compute nonaffine/atom {}: {} atoms have no reference yet (inserted, or ids renumbered, since "
                     "the reference was taken); they are invalid until the reference is next updated (step {}). "
                     "Reported once per run",
                     id, any, next_update);
    warned_unreferenced = update->firststep;
  } else if (any) {
    const bigint then = static_cast<bigint>(box_store->vstore[BOX_NATOMS]);
    if (atom->natoms > then)
      error->all(FLERR,
                 "Compute nonaffine/atom: atoms were added after the reference was taken ({} atoms then, {} now); "
                 "they have no reference position (take a new reference after adding atoms)",
                 then, atom->natoms);
    error->all(FLERR,
               "Compute nonaffine/atom: atom ids changed after the reference was taken (renumbered by "
               "delete_atoms ... compress yes or reset_atoms id, or atoms replaced); the reference is stored by id, "
               "so keep ids (compress no) or take a new reference");
  }
  jamvib_compat::forward_comm(comm, this);
}

// Largest radius over all atoms (0 without radii or atoms).
double ComputeNonaffineAtom::largest_radius() const
{
  if (!atom->radius_flag) return 0.0;
  double local_max = 0.0, global_max = 0.0;
  for (int i = 0; i < atom->nlocal; i++) local_max = std::max(local_max, atom->radius[i]);
  MPI_Allreduce(&local_max, &global_max, 1, MPI_DOUBLE, MPI_MAX, world);
  return global_max;
}

// Radius of atom i (local or ghost) for the neighbourhood rule; 0 without per-atom radii,
// which only the cutoff neighbourhood allows and which ignores them.
double ComputeNonaffineAtom::radius_of(int i) const
{
  return atom->radius_flag ? atom->radius[i] : 0.0;
}

// ‖A‖₂ of the affine map A = H_now H_ref⁻¹ of the box since the reference: the most a
// reference separation r can grow by the box change alone, |A r| <= ‖A‖ |r|.
double ComputeNonaffineAtom::stretch() const
{
  return spectral_norm(affine_map(reference_box(), domain->h, domain->dimension));
}

void ComputeNonaffineAtom::init()
{
  bind_stores();
  // The neighbourhood is searched for among the current atoms: in the reference
  // configuration's choice it can have been stretched by the box (‖A‖), and each
  // nonaffine move takes some reference neighbours farther. The search reaches as far as
  // the ghost atoms guarantee, so raising comm_modify cutoff finds more of them; a
  // reference neighbour beyond it is counted as lost (see count_lost), never dropped.
  init_radius = largest_radius();
  const double need = neighbourhood.reach(init_radius) * (neighbors_in_reference ? stretch() : 1.0);
  // Ghosts are chosen when atoms are last exchanged; pairs have come closer by up to the
  // skin since (the reneighbouring criterion), so an occasional list is complete only to
  // the ghost cutoff minus the skin (as compute rdf requires cutoff + skin <= ghost cutoff).
  const double ghost = jamvib_support::ghost_cutoff_at_init(lmp) - neighbor->skin;
  const double slack = 1e-12 * std::max(1.0, ghost);    // the stretch's SVD rounding
  double half = std::numeric_limits<double>::infinity();
  for (int d = 0; d < domain->dimension; d++)
    if (domain->periodicity[d]) half = std::min(half, 0.5 * domain->prd[d]);
  if (need >= half)
    error->all(FLERR,
               "Compute nonaffine/atom: the neighbourhood reaches {:.6g}, at least half the box length {:.6g}; "
               "periodic images would be counted twice (use a smaller neighbourhood or a larger box)",
               need, 2.0 * half);
  if (need > ghost + slack)
    error->all(FLERR,
               "Compute nonaffine/atom: the neighbourhood needs a neighbor search to {:.6g}{} but ghost atoms will "
               "reach only {:.6g} (the largest pair cutoff + neighbor skin, or comm_modify cutoff) and a search is "
               "complete to that minus the skin {:.6g}; set comm_modify cutoff {:.6g} or more",
               need, neighbors_in_reference ? fmt::format(" (reach {:.6g} stretched by the box by {:.6g})",
                                                          neighbourhood.reach(init_radius), stretch())
                                            : "",
               ghost + neighbor->skin, neighbor->skin, need + neighbor->skin);
  list_cutoff = std::max(std::min(need, ghost), std::min(ghost, kImageSafety * half));
  // Atoms are binned when they are exchanged, and have moved by up to half the skin since
  // (the reneighbouring criterion): a list requested to list_cutoff + skin holds every
  // pair now within list_cutoff, as a perpetual list does. Requested to list_cutoff only,
  // pairs near it are missed (29Sep2021, whose custom cutoffs below the pair cutoff + skin
  // are kept; later releases then use the pair list's larger cutoff instead).
  jamvib_compat::NeighborListRequest request;
  request.full = true;
  request.cutoff = list_cutoff + neighbor->skin;
  jamvib_compat::request_occasional_list(neighbor, this, instance_me, request);
}

void ComputeNonaffineAtom::init_list(int, NeighList *ptr)
{
  list = ptr;
  built_cutoff = list_cutoff;
  built_radius = init_radius;
}

void ComputeNonaffineAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  bind_stores();
  if (atom->nmax > nmax) {
    memory->destroy(output);
    memory->destroy(reference);
    nmax = atom->nmax;
    memory->create(output, nmax, size_peratom_cols, "nonaffine/atom:output");
    memory->create(reference, nmax, 3, "nonaffine/atom:reference");
    array_atom = output;
  }
  // The list is set up once per run (rerun: once per rerun command), the neighbourhood
  // may have grown since: atoms inserted (fix pour) or grown, or the box stretched.
  const double radius_now = largest_radius();
  const double box_factor = neighbors_in_reference ? stretch() : 1.0;
  const double need = neighbourhood.reach(radius_now) * box_factor;
  if (need > built_cutoff * (1.0 + 1e-12)) {
    const std::string cause = neighbourhood.uses_radii() && radius_now > built_radius
        ? fmt::format("the largest radius is {:.6g} now, {:.6g} when the run began (atoms inserted or grown)",
                      radius_now, built_radius)
        : fmt::format("the box has stretched by {:.6g} relative to the reference", box_factor);
    error->all(FLERR,
               "Compute nonaffine/atom: the neighbourhood now reaches {:.6g} ({}), beyond the neighbor search of "
               "{:.6g} set up when the run (or rerun) began; set comm_modify cutoff {:.6g} or more",
               need, cause, built_cutoff, need + neighbor->skin);
  }
  for (int d = 0; d < domain->dimension; d++)
    if (domain->periodicity[d] && built_cutoff >= 0.5 * domain->prd[d])
      error->all(FLERR,
                 "Compute nonaffine/atom: the box has shrunk to {:.6g} along {}, and the neighbor search of {:.6g} "
                 "set up when the run began reaches half of it (periodic images would be counted twice); split the "
                 "run into shorter ones",
                 domain->prd[d], "xyz"[d], built_cutoff);
  jamvib_support::refresh_ghosts_if_box_changes(lmp);
  load_reference();
  jamvib_compat::build_occasional_list(neighbor, list);
  if (domain->dimension == 2)
    compute_dimension<2>(radius_now);
  else
    compute_dimension<3>(radius_now);
  if (reference_mode == Reference::Update && update->ntimestep >= next_update) store_reference();
}

template <int Dim> void ComputeNonaffineAtom::compute_dimension(double radius_max)
{
  double **x = atom->x;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double *box = reference_box();
  int periodic[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
  if (Dim == 2) periodic[2] = 0;
  const core::Box<Dim> reference_cell = image_cell<Dim>(box, periodic);
  totals = core::NonaffineTotals{};
  lost_atoms = 0.0;

  core::NonaffineFitter<Dim> fitter;
  const int columns = size_peratom_cols;
  const double search_squared = built_cutoff * built_cutoff;
  for (int i = 0; i < nlocal; i++) std::fill(output[i], output[i] + columns, 0.0);
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    double *row = output[i];
    if (!(mask[i] & groupbit)) continue;
    if (std::isnan(reference[i][0])) continue;    // no reference yet (reference update): invalid
    fitter.clear();
    const int *neighbors = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = neighbors[jj] & NEIGHMASK;
      if (!(mask[j] & groupbit) || std::isnan(reference[j][0])) continue;
      double r[3], d[3];
      for (int k = 0; k < 3; k++) {
        r[k] = reference[j][k] - reference[i][k];
        d[k] = x[j][k] - x[i][k];
      }
      if (Dim == 2) r[2] = d[2] = 0.0;
      reference_cell.wrap(r);
      // The list may hold pairs beyond the search (LAMMPS widens a short custom cutoff to
      // the pair list's); only those within it are there on every rank and after any
      // history of exchanges, so only those count as found.
      if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > search_squared) continue;
      const double *chosen = neighbors_in_reference ? r : d;
      const double distance_squared = chosen[0] * chosen[0] + chosen[1] * chosen[1] + chosen[2] * chosen[2];
      if (!neighbourhood.is_neighbour(distance_squared, radius_of(i), radius_of(j))) continue;
      fitter.add(Eigen::Map<const Eigen::Matrix<double, Dim, 1>>(r), Eigen::Map<const Eigen::Matrix<double, Dim, 1>>(d));
    }
    const core::NonaffineFit<Dim> fit = fitter.fit();
    row[tail + NEIGHBORS] = fit.neighbors;
    if (!fit.valid || fit.neighbors < min_neighbors) continue;
    row[CHI] = fit.reported_chi(normalize);
    for (int a = 0; a < Dim; a++)
      for (int b = 0; b < Dim; b++) row[GRADIENT + a * Dim + b] = fit.gradient(a, b);
    row[tail + VOLUMETRIC] = fit.volumetric();
    row[tail + DEVIATORIC] = fit.deviatoric();
    row[tail + VALID] = 1.0;
  }
  if (neighbors_in_reference) count_lost<Dim>(built_cutoff, radius_max);

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double *row = output[i];
    if (row[tail + LOST] > 0.0) {    // a neighbourhood with members missing: no χ at all
      std::fill(row, row + tail + NEIGHBORS, 0.0);
      row[tail + VALID] = 0.0;
      lost_atoms += 1;
    }
    if (row[tail + VALID] == 0.0) {
      totals.add_invalid();
      continue;
    }
    totals.add_valid(species.of(i), row[CHI]);
  }
}

// Reference neighbours the list cannot hold: j is a reference neighbour of i when
// |r_ij| < limit in the reference configuration; it is in i's list only when it is within
// the search now. With u_i the displacement of i relative to the affine map of the box
// (x_i - lo - A (X_i - lo_ref), minimum image), |d_ij| <= ‖A‖ limit + u_i + u_j, so when
// ‖A‖ limit_i + u_i + max_j u_j is below the search every reference neighbour of i is in
// its list. Atoms without that guarantee (none in a quasi-static deformation; many in a
// flow) have their reference neighbours counted exactly: the reference positions and radii
// of the group are gathered on every rank and searched with a cell list. The difference to
// the neighbours the fit found is the `lost` column.
template <int Dim> void ComputeNonaffineAtom::count_lost(double search, double radius_max)
{
  const int nlocal = atom->nlocal;
  double **x = atom->x;
  const int *mask = atom->mask;
  const double *box = reference_box(), *lo_ref = reference_lo();
  int periodic[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
  if (Dim == 2) periodic[2] = 0;
  const core::Box<Dim> reference_cell = image_cell<Dim>(box, periodic), current_cell = image_cell<Dim>(domain->h, periodic);

  const Eigen::Matrix3d map = affine_map(box, domain->h, Dim);
  const double norm = spectral_norm(map);
  double scale = 0.0;    // positions' magnitude, for the round-off allowance
  for (int d = 0; d < Dim; d++)
    scale = std::max({scale, std::fabs(domain->boxlo[d]), std::fabs(domain->boxhi[d]), std::fabs(lo_ref[d]) + box[d]});
  const double allowance = 64.0 * std::numeric_limits<double>::epsilon() * scale;

  std::vector<double> drift(nlocal, 0.0);
  double drift_local = 0.0, drift_max = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit) || std::isnan(reference[i][0])) continue;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    for (int d = 0; d < Dim; d++) offset[d] = reference[i][d] - lo_ref[d];
    const Eigen::Vector3d affine = map * offset;
    double u[3] = {0.0, 0.0, 0.0};
    for (int d = 0; d < Dim; d++) u[d] = x[i][d] - domain->boxlo[d] - affine[d];
    current_cell.wrap(u);
    drift[i] = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    drift_local = std::max(drift_local, drift[i]);
  }
  MPI_Allreduce(&drift_local, &drift_max, 1, MPI_DOUBLE, MPI_MAX, world);

  std::vector<int> at_risk;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit) || std::isnan(reference[i][0])) continue;
    const double limit = neighbourhood.limit(radius_of(i), radius_max);
    if (norm * limit + drift[i] + drift_max + allowance >= search) at_risk.push_back(i);
  }
  int risky = at_risk.empty() ? 0 : 1, any = 0;
  MPI_Allreduce(&risky, &any, 1, MPI_INT, MPI_MAX, world);
  if (!any) return;

  // The group's reference positions, radii and current positions on every rank.
  std::vector<double> mine;
  std::vector<int> table_index(nlocal, -1);
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit) || std::isnan(reference[i][0])) continue;    // not in anyone's reference neighbourhood
    table_index[i] = static_cast<int>(mine.size() / TABLE_STRIDE);
    for (int d = 0; d < 3; d++) mine.push_back(reference[i][d]);
    mine.push_back(radius_of(i));
    for (int d = 0; d < 3; d++) mine.push_back(x[i][d]);
  }
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(comm->nprocs), offsets(comm->nprocs, 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < comm->nprocs; p++) offsets[p] = offsets[p - 1] + counts[p - 1];
  std::vector<double> table(offsets.back() + counts.back());
  MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, table.data(), counts.data(), offsets.data(), MPI_DOUBLE, world);
  const std::size_t n = table.size() / TABLE_STRIDE, first = offsets[comm->me] / TABLE_STRIDE;

  const bool triclinic = box[YZ] != 0.0 || box[XZ] != 0.0 || box[XY] != 0.0;
  std::vector<core::Vector<Dim>> positions(n);
  for (std::size_t k = 0; k < n; k++)
    for (int d = 0; d < Dim; d++) positions[k][d] = table[TABLE_STRIDE * k + TABLE_X + d];
  core::Box<Dim> cell_box = reference_cell;
  for (int d = 0; d < Dim; d++) cell_box.lo[d] = lo_ref[d];
  const double limit_max = neighbourhood.reach(radius_max);
  double farthest = 0.0;
  const auto visit = [&](std::size_t self, std::size_t j, int &expected) {
    double r[3] = {0.0, 0.0, 0.0}, d[3] = {0.0, 0.0, 0.0};
    const double *mine_row = &table[TABLE_STRIDE * self], *their_row = &table[TABLE_STRIDE * j];
    for (int k = 0; k < Dim; k++) {
      r[k] = their_row[TABLE_X + k] - mine_row[TABLE_X + k];
      d[k] = their_row[TABLE_NOW + k] - mine_row[TABLE_NOW + k];
    }
    reference_cell.wrap(r);
    if (!neighbourhood.is_neighbour(r[0] * r[0] + r[1] * r[1] + r[2] * r[2], mine_row[TABLE_RADIUS],
                                    their_row[TABLE_RADIUS]))
      return;
    expected++;
    current_cell.wrap(d);
    const double distance = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (distance >= search) farthest = std::max(farthest, distance);
  };
  std::unique_ptr<core::CellList<Dim>> cells;
  if (!triclinic && limit_max > 0.0)
    cells = std::make_unique<core::CellList<Dim>>(positions, cell_box, limit_max * (1.0 + 1e-9));
  for (const int i : at_risk) {
    const std::size_t self = first + static_cast<std::size_t>(table_index[i]);
    int expected = 0;
    if (cells) {
      cells->for_each_near(self, [&](std::size_t j, const core::Vector<Dim> &) { visit(self, j, expected); });
    } else {
      for (std::size_t j = 0; j < n; j++)
        if (j != self) visit(self, j, expected);
    }
    output[i][tail + LOST] = std::max(0.0, expected - output[i][tail + NEIGHBORS]);
  }

  double lost_local = 0.0, lost_total = 0.0, farthest_all = 0.0;
  for (const int i : at_risk) lost_local += output[i][tail + LOST] > 0.0 ? 1.0 : 0.0;
  MPI_Allreduce(&lost_local, &lost_total, 1, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(&farthest, &farthest_all, 1, MPI_DOUBLE, MPI_MAX, world);
  if (lost_total > 0.0 && warned_run != update->firststep) {
    warned_run = update->firststep;
    double half = std::numeric_limits<double>::infinity();
    for (int d = 0; d < Dim; d++)
      if (periodic[d]) half = std::min(half, 0.5 * domain->prd[d]);
    const std::string remedy = farthest_all < kImageSafety * half
        ? fmt::format("comm_modify cutoff {:.6g} would find them all", farthest_all * (1.0 + 1e-6) + neighbor->skin)
        : std::string("some are farther than half the box: take a more recent reference");
    if (comm->me == 0)
      error->warning(FLERR,
                     "Compute nonaffine/atom {}: at step {}, {} atoms have reference neighbours that moved beyond the "
                     "neighbor search of {:.6g} (up to {:.6g} away now); they are marked invalid (per-atom column {}, "
                     "vector entry {}); {}. Reported once per run",
                     id, update->ntimestep, static_cast<bigint>(lost_total), search, farthest_all, tail + LOST + 1,
                     LOST_ATOMS + 1, remedy);
  }
}

// [X = Σ χ, X_L, X_S, mean χ over valid atoms, invalid atoms, atoms that lost neighbours]
void ComputeNonaffineAtom::compute_vector()
{
  invoked_vector = update->ntimestep;
  if (invoked_peratom != update->ntimestep) compute_peratom();
  // The core's totals and the lost count in one reduction.
  constexpr std::size_t kTotals = core::NonaffineTotals::kSize;
  std::array<double, kTotals + 1> local{}, global{};
  const std::array<double, kTotals> packed = totals.packed();
  std::copy(packed.begin(), packed.end(), local.begin());
  local[kTotals] = lost_atoms;
  MPI_Allreduce(local.data(), global.data(), static_cast<int>(global.size()), MPI_DOUBLE, MPI_SUM, world);
  std::array<double, kTotals> summed{};
  std::copy(global.begin(), global.begin() + kTotals, summed.begin());
  const core::NonaffineTotals all = core::NonaffineTotals::unpacked(summed);
  vector[X_TOTAL] = all.chi;
  vector[X_LARGE] = all.chi_species[core::kLarge];
  vector[X_SMALL] = all.chi_species[core::kSmall];
  vector[CHI_MEAN] = all.mean();
  vector[INVALID_ATOMS] = all.invalid;
  vector[LOST_ATOMS] = global[kTotals];
}

int ComputeNonaffineAtom::pack_forward_comm(int n, int *indices, double *buf, int, int *)
{
  int m = 0;
  for (int k = 0; k < n; k++)
    for (int d = 0; d < 3; d++) buf[m++] = reference[indices[k]][d];
  return m;
}

void ComputeNonaffineAtom::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int k = 0; k < n; k++)
    for (int d = 0; d < 3; d++) reference[first + k][d] = buf[m++];
}

// A created atom has no reference, whatever id it was given (see create_attribute in the
// constructor); reference update gives it one at the next update.
void ComputeNonaffineAtom::set_arrays(int i)
{
  auto *reference_store = dynamic_cast<jamvib_compat::PerAtomStore *>(jamvib_compat::fix_by_id(modify, id_store));
  if (!reference_store) return;    // unfixed: compute_peratom() reports it
  for (int d = 0; d < 3; d++) reference_store->astore[i][ATOM_X + d] = std::nan("");
  reference_store->astore[i][ATOM_ID] = 0.0;
}

double ComputeNonaffineAtom::memory_usage()
{
  return static_cast<double>(nmax) * (size_peratom_cols + 3) * sizeof(double) +
         static_cast<double>(file_positions.size()) * sizeof(double);
}
