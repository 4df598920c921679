/* ----------------------------------------------------------------------
   jamvib: compute nonaffine/atom. See compute_nonaffine_atom.h and
   doc/compute_nonaffine_atom.rst.
------------------------------------------------------------------------- */

#include "compute_nonaffine_atom.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_store_atom.h"
#include "fix_store_global.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "jamvib/core/contact_order.hpp"
#include "jamvib/core/dump_frame.hpp"
#include "jamvib/core/nonaffine.hpp"

using namespace LAMMPS_NS;
namespace core = jamvib::core;

namespace {
constexpr double kSearchMargin = 1.2;    // neighbour search reach over the strict one
enum Total { X_ALL = 0, X_LARGE, X_SMALL, VALID, INVALID };

// Minimum image of a separation in a (possibly triclinic) periodic box
// h = (xprd, yprd, zprd, yz, xz, xy), as Domain::minimum_image but for any stored box.
void minimum_image(const double *h, const int *periodic, double *dx)
{
  if (periodic[2]) {
    const double n = std::round(dx[2] / h[2]);
    dx[2] -= n * h[2];
    dx[1] -= n * h[3];
    dx[0] -= n * h[4];
  }
  if (periodic[1]) {
    const double n = std::round(dx[1] / h[1]);
    dx[1] -= n * h[1];
    dx[0] -= n * h[5];
  }
  if (periodic[0]) dx[0] -= std::round(dx[0] / h[0]) * h[0];
}
}    // namespace

/* ----------------------------------------------------------------------
   compute ID group nonaffine/atom (cutoff C | radius F | contacts)
       reference (now | update N | file DUMPFILE) [neighbors reference|current]
       [normalize no|yes] [zmin Z] [species ...]
------------------------------------------------------------------------- */

ComputeNonaffineAtom::ComputeNonaffineAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), region(Region::Cutoff), region_value(0.0), reference_mode(Reference::Now),
    update_every(0), next_update(0), neighbors_in_reference(true), normalize(false),
    min_neighbors(domain->dimension), species(lmp), store(nullptr), box_store(nullptr), list(nullptr),
    list_cutoff(0.0), built_cutoff(0.0), nmax(0), output(nullptr), reference(nullptr)
{
  const std::string style = "Compute nonaffine/atom";
  if (narg < 4) utils::missing_cmd_args(FLERR, "compute nonaffine/atom", error);
  std::fill(file_box, file_box + 6, 0.0);
  std::fill(totals, totals + 5, 0.0);

  int iarg = 3;
  const std::string how = arg[iarg];
  if (how == "cutoff" || how == "radius") {
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "compute nonaffine/atom " + how, error);
    region = how == "cutoff" ? Region::Cutoff : Region::Radius;
    region_value = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (!(region_value > 0.0)) error->all(FLERR, "{}: {} must be > 0, got {}", style, how, arg[iarg + 1]);
    iarg += 2;
  } else if (how == "contacts") {
    region = Region::Contacts;
    iarg += 1;
  } else {
    error->all(FLERR, "{}: the neighbourhood must be 'cutoff C', 'radius F' or 'contacts', got '{}'", style, how);
  }
  if ((region != Region::Cutoff) && !atom->radius_flag)
    error->all(FLERR, "{}: '{}' needs per-atom radii (atom_style sphere)", style, how);

  std::string file;
  bool have_reference = false;
  while (iarg < narg) {
    const std::string word = arg[iarg];
    if (word == "species") {
      iarg += species.parse(style, iarg, narg, arg);
      continue;
    }
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "compute nonaffine/atom " + word, error);
    const std::string value = arg[iarg + 1];
    if (word == "reference") {
      have_reference = true;
      if (value == "now") {
        reference_mode = Reference::Now;
        iarg += 2;
      } else if (value == "update") {
        if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, "compute nonaffine/atom reference update", error);
        reference_mode = Reference::Update;
        update_every = utils::bnumeric(FLERR, arg[iarg + 2], false, lmp);
        if (update_every <= 0) error->all(FLERR, "{}: reference update N needs N > 0, got {}", style, arg[iarg + 2]);
        iarg += 3;
      } else if (value == "file") {
        if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, "compute nonaffine/atom reference file", error);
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
      normalize = utils::logical(FLERR, value, false, lmp) != 0;
      iarg += 2;
    } else if (word == "zmin") {
      min_neighbors = utils::inumeric(FLERR, value, false, lmp);
      if (min_neighbors < domain->dimension)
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
  peratom_flag = 1;
  size_peratom_cols = 1 + dim * dim + 4;
  vector_flag = 1;
  size_vector = 5;
  extvector = 0;
  comm_forward = 3;
  vector = new double[size_vector];
  std::fill(vector, vector + size_vector, 0.0);

  if (reference_mode == Reference::File) {
    read_reference_file(file);
  } else {
    // The reference migrates with the atoms and is written to restart files; after
    // read_restart, defining this compute again restores it instead of taking a new one.
    id_store = std::string(id) + "_NONAFFINE_REFERENCE";
    id_box = std::string(id) + "_NONAFFINE_BOX";
    store = dynamic_cast<FixStoreAtom *>(modify->get_fix_by_id(id_store));
    if (!store)
      store = dynamic_cast<FixStoreAtom *>(
          modify->add_fix(fmt::format("{} {} STORE/ATOM 4 0 0 1", id_store, group->names[igroup])));
    box_store = dynamic_cast<FixStoreGlobal *>(modify->get_fix_by_id(id_box));
    if (!box_store)
      box_store = dynamic_cast<FixStoreGlobal *>(modify->add_fix(fmt::format("{} all STORE/GLOBAL 8 1", id_box)));
    const bool restored = store->restart_reset && box_store->vstore[0] != 0.0;
    store->restart_reset = 0;
    if (restored) {
      next_update = static_cast<bigint>(box_store->vstore[7]);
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
    if (modify->get_fix_by_id(id_store)) modify->delete_fix(id_store);
    if (modify->get_fix_by_id(id_box)) modify->delete_fix(id_box);
  }
  memory->destroy(output);
  memory->destroy(reference);
  delete[] vector;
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
    std::ifstream in(path);
    if (!in) {
      status = 1;
      message = "cannot open reference file " + path;
    } else {
      try {
        core::DumpFrameReader reader(in);
        if (!reader.next(frame)) status = 1, message = "reference file " + path + " holds no frame";
      } catch (const core::DumpFormatError &failure) {
        status = 1;
        message = "reference file " + path + ":" + failure.what();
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
  double box[6] = {frame.hi[0] - frame.lo[0], frame.hi[1] - frame.lo[1], frame.hi[2] - frame.lo[2], 0, 0, 0};
  MPI_Bcast(box, 6, MPI_DOUBLE, 0, world);
  std::copy(box, box + 6, file_box);

  std::int64_t max_id = 0;
  for (auto tag : frame.ids) max_id = std::max(max_id, tag);
  if (max_id > 4 * atom->natoms + 16)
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
  // The 4th slot holds the atom's id: rows of atoms added later hold anything else.
  double **x = atom->x;
  for (int i = 0; i < atom->nlocal; i++) {
    for (int d = 0; d < 3; d++) store->astore[i][d] = x[i][d];
    store->astore[i][3] = static_cast<double>(atom->tag[i]);
  }
  box_store->vstore[0] = 1.0;
  for (int k = 0; k < 6; k++) box_store->vstore[1 + k] = domain->h[k];
  if (reference_mode == Reference::Update)
    next_update = (update->ntimestep / update_every + 1) * update_every;
  box_store->vstore[7] = static_cast<double>(next_update);
}

const double *ComputeNonaffineAtom::reference_box() const
{
  return reference_mode == Reference::File ? file_box : box_store->vstore + 1;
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
  int missing = 0, any = 0;
  for (int i = 0; i < nlocal; i++) {
    for (int d = 0; d < 3; d++) reference[i][d] = store->astore[i][d];
    if (store->astore[i][3] != static_cast<double>(atom->tag[i])) missing = 1;
  }
  MPI_Allreduce(&missing, &any, 1, MPI_INT, MPI_MAX, world);
  if (any)
    error->all(FLERR, "Compute nonaffine/atom: atoms were added after the reference was taken; they have none");
  comm->forward_comm(this);
}

double ComputeNonaffineAtom::reach() const
{
  if (region == Region::Cutoff) return region_value;
  double local_max = 0.0, global_max = 0.0;
  for (int i = 0; i < atom->nlocal; i++) local_max = std::max(local_max, atom->radius[i]);
  MPI_Allreduce(&local_max, &global_max, 1, MPI_DOUBLE, MPI_MAX, world);
  return (region == Region::Radius ? region_value : 1.0) * 2.0 * global_max;
}

// How much farther apart reference neighbours can be now: the largest L_now / L_ref.
double ComputeNonaffineAtom::box_stretch() const
{
  const double *h = reference_box();
  double stretch = 1.0;
  for (int d = 0; d < domain->dimension; d++) stretch = std::max(stretch, domain->h[d] / h[d]);
  return stretch;
}

void ComputeNonaffineAtom::init()
{
  // Neighbours chosen in the reference are searched for among the current ones, within
  // the strict reach stretched by the box change and a 20% margin for nonaffine motion.
  list_cutoff = reach() * (neighbors_in_reference ? kSearchMargin * box_stretch() : 1.0);
  const double ghost = comm->get_comm_cutoff();
  // rerun calls init() per frame but builds the list once: search as far as the ghosts
  // allow, up to 1.5 times the need, so later frames of a growing box stay covered.
  if (neighbors_in_reference) list_cutoff = std::max(list_cutoff, std::min(ghost, 1.5 * list_cutoff));
  for (int d = 0; d < domain->dimension; d++)
    if (domain->periodicity[d] && list_cutoff >= 0.5 * domain->prd[d])
      error->all(FLERR,
                 "Compute nonaffine/atom: the neighbor search reaches {:.6g}, at least half the box length {:.6g}; "
                 "periodic images would be counted twice (use a smaller neighbourhood or a larger box)",
                 list_cutoff, domain->prd[d]);
  if (list_cutoff > ghost)
    error->all(FLERR,
               "Compute nonaffine/atom: the neighbourhood needs a neighbor search to {:.6g} but ghost atoms reach "
               "only {:.6g}; set comm_modify cutoff {:.6g} or more",
               list_cutoff, ghost, list_cutoff);
  neighbor->add_request(this, NeighConst::REQ_FULL | NeighConst::REQ_OCCASIONAL)->set_cutoff(list_cutoff);
}

void ComputeNonaffineAtom::init_list(int, NeighList *ptr)
{
  list = ptr;
  built_cutoff = list_cutoff;
}

void ComputeNonaffineAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    memory->destroy(output);
    memory->destroy(reference);
    nmax = atom->nmax;
    memory->create(output, nmax, size_peratom_cols, "nonaffine/atom:output");
    memory->create(reference, nmax, 3, "nonaffine/atom:reference");
    array_atom = output;
  }
  if (neighbors_in_reference && reach() * kSearchMargin * box_stretch() > built_cutoff)
    error->all(FLERR,
               "Compute nonaffine/atom: the box has grown by {:.3g} relative to the reference, beyond the neighbor "
               "search of {:.6g} set up when the run (or rerun) began; raise comm_modify cutoff to at least {:.6g}",
               box_stretch(), built_cutoff, reach() * kSearchMargin * box_stretch());
  load_reference();
  neighbor->build_one(list);
  if (domain->dimension == 2)
    compute_dimension<2>();
  else
    compute_dimension<3>();
  if (reference_mode == Reference::Update && update->ntimestep >= next_update) store_reference();
}

template <int Dim> void ComputeNonaffineAtom::compute_dimension()
{
  double **x = atom->x;
  const int *mask = atom->mask;
  const double *radius = atom->radius;
  const double *box = reference_box();
  int periodic[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
  if (Dim == 2) periodic[2] = 0;
  std::fill(totals, totals + 5, 0.0);

  core::NonaffineFitter<Dim> fitter;
  const int columns = size_peratom_cols;
  for (int i = 0; i < atom->nlocal; i++) std::fill(output[i], output[i] + columns, 0.0);
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    double *row = output[i];
    if (!(mask[i] & groupbit)) continue;
    fitter.clear();
    const int *neighbors = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = neighbors[jj] & NEIGHMASK;
      if (!(mask[j] & groupbit)) continue;
      double r[3], d[3];
      for (int k = 0; k < 3; k++) {
        r[k] = reference[j][k] - reference[i][k];
        d[k] = x[j][k] - x[i][k];
      }
      if (Dim == 2) r[2] = d[2] = 0.0;
      minimum_image(box, periodic, r);
      const double *chosen = neighbors_in_reference ? r : d;
      const double distance_squared = chosen[0] * chosen[0] + chosen[1] * chosen[1] + chosen[2] * chosen[2];
      double limit = region_value;
      if (region == Region::Radius) limit = region_value * (radius[i] + radius[j]);
      if (region == Region::Contacts) limit = radius[i] + radius[j];
      if (distance_squared >= limit * limit) continue;
      fitter.add(Eigen::Map<const Eigen::Matrix<double, Dim, 1>>(r), Eigen::Map<const Eigen::Matrix<double, Dim, 1>>(d));
    }
    core::NonaffineFit<Dim> fit = fitter.fit();
    if (fit.neighbors < min_neighbors) fit.valid = false;
    const int species_of = species.of(i);
    if (!fit.valid) {
      row[columns - 2] = fit.neighbors;
      totals[INVALID] += 1;
      continue;
    }
    const double chi = normalize ? fit.chi / fit.neighbors : fit.chi;
    row[0] = chi;
    for (int a = 0; a < Dim; a++)
      for (int b = 0; b < Dim; b++) row[1 + a * Dim + b] = fit.gradient(a, b);
    row[columns - 4] = fit.volumetric();
    row[columns - 3] = fit.deviatoric();
    row[columns - 2] = fit.neighbors;
    row[columns - 1] = 1.0;
    totals[X_ALL] += chi;
    if (species_of == core::kLarge) totals[X_LARGE] += chi;
    if (species_of == core::kSmall) totals[X_SMALL] += chi;
    totals[VALID] += 1;
  }
}

// [X = Σ χ, X_L, X_S, mean χ over valid atoms, number of invalid atoms]
void ComputeNonaffineAtom::compute_vector()
{
  invoked_vector = update->ntimestep;
  if (invoked_peratom != update->ntimestep) compute_peratom();
  double global[5];
  MPI_Allreduce(totals, global, 5, MPI_DOUBLE, MPI_SUM, world);
  vector[0] = global[X_ALL];
  vector[1] = global[X_LARGE];
  vector[2] = global[X_SMALL];
  vector[3] = global[VALID] > 0 ? global[X_ALL] / global[VALID] : 0.0;
  vector[4] = global[INVALID];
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

double ComputeNonaffineAtom::memory_usage()
{
  return static_cast<double>(nmax) * (size_peratom_cols + 3) * sizeof(double) +
         static_cast<double>(file_positions.size()) * sizeof(double);
}
