/* ----------------------------------------------------------------------
   jamvib: compute contactorder/atom. See compute_contactorder_atom.h and
   doc/compute_contactorder_atom.rst.
------------------------------------------------------------------------- */

#include "compute_contactorder_atom.h"
#include "lammps_compat.h"
#include "lammps_support.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;
namespace core = jamvib::core;

/* ----------------------------------------------------------------------
   compute ID group contactorder/atom [degree L] [zmin Z] [contact/skin EPS]
                                      [species types LTYPES STYPES | species radius R]
                                      [rattlers yes|no] [partials yes|no]
                                      [walls FIX-ID [FIX-ID ...]]
------------------------------------------------------------------------- */

namespace {
// The keywords; a walls list of fix IDs runs until the next of them or the end.
bool is_keyword(const std::string &word)
{
  for (const char *keyword : {"degree", "zmin", "contact/skin", "species", "rattlers", "partials", "walls"})
    if (word == keyword) return true;
  return false;
}

// Q, Z and the partials of one atom (zeros outside the group) into its row of the per-atom
// array; the columns not asked for NaN. Inline in the per-atom loops.
inline void write_row(double *row, bool partials, bool rattlers, const core::ParticleOrder &order)
{
  const double undefined = std::numeric_limits<double>::quiet_NaN();
  row[ComputeContactOrderAtom::ORDER] = order.all;
  row[ComputeContactOrderAtom::CONTACTS] = order.contacts;
  row[ComputeContactOrderAtom::ORDER_SAME] = partials ? order.same : undefined;
  row[ComputeContactOrderAtom::ORDER_OTHER] = partials ? order.other : undefined;
  row[ComputeContactOrderAtom::RATTLER] = rattlers ? 0.0 : undefined;
}
}    // namespace

ComputeContactOrderAtom::ComputeContactOrderAtom(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), degree(6), minimum_contacts(core::default_minimum_contacts(domain->dimension)), contact_skin(0.0),
    find_rattlers(true), species_partials(true), species(lmp), list(nullptr), nmax(0), output(nullptr),
    orders2(6, true), orders3(6, true)
{
  if (!atom->radius_flag)
    error->all(FLERR, "Compute contactorder/atom needs per-atom radii (atom_style sphere)");

  int iarg = 3;
  while (iarg < narg) {
    const std::string word = arg[iarg];
    if (word == "degree") {
      if (iarg + 2 > narg) jamvib_compat::missing_cmd_args(FLERR, "compute contactorder/atom degree", error);
      degree = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (degree < 1 || degree > 32)
        error->all(FLERR, "Compute contactorder/atom: degree must be in 1..32, got {}", arg[iarg + 1]);
      iarg += 2;
    } else if (word == "zmin") {
      if (iarg + 2 > narg) jamvib_compat::missing_cmd_args(FLERR, "compute contactorder/atom zmin", error);
      minimum_contacts = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (minimum_contacts < 0)
        error->all(FLERR, "Compute contactorder/atom: zmin must be >= 0, got {}", arg[iarg + 1]);
      iarg += 2;
    } else if (word == "contact/skin") {
      if (iarg + 2 > narg) jamvib_compat::missing_cmd_args(FLERR, "compute contactorder/atom contact/skin", error);
      contact_skin = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (contact_skin < 0.0)
        error->all(FLERR, "Compute contactorder/atom: contact/skin must be >= 0, got {}", arg[iarg + 1]);
      iarg += 2;
    } else if (word == "species") {
      iarg += species.parse("Compute contactorder/atom", iarg, narg, arg);
    } else if (word == "rattlers" || word == "partials") {
      if (iarg + 2 > narg) jamvib_compat::missing_cmd_args(FLERR, "compute contactorder/atom " + word, error);
      const std::string value = arg[iarg + 1];
      if (value != "yes" && value != "no")
        error->all(FLERR, "Compute contactorder/atom: {} must be yes or no, got '{}'", word, value);
      (word == "rattlers" ? find_rattlers : species_partials) = value == "yes";
      iarg += 2;
    } else if (word == "walls") {
      const int first = ++iarg;
      for (; iarg < narg && !is_keyword(arg[iarg]); iarg++) {
        if (std::find(wall_ids.begin(), wall_ids.end(), arg[iarg]) != wall_ids.end())
          error->all(FLERR, "Compute contactorder/atom: walls lists fix {} twice (its contacts would count twice)",
                     arg[iarg]);
        wall_ids.emplace_back(arg[iarg]);
      }
      if (iarg == first) jamvib_compat::missing_cmd_args(FLERR, "compute contactorder/atom walls (one or more fix IDs)", error);
    } else {
      error->all(FLERR,
                 "Compute contactorder/atom: unknown keyword '{}' (expected degree, zmin, contact/skin, species, "
                 "rattlers, partials, walls)",
                 word);
    }
  }

  orders2 = core::PairwiseContactOrders<2>(degree, species_partials);
  orders3 = core::PairwiseContactOrders<3>(degree, species_partials);
  peratom_flag = 1;
  size_peratom_cols = NCOLUMNS;
  vector_flag = 1;
  size_vector = core::ContactSummary::kSize;
  // Entries 1-13 are means and fractions (intensive); entries 14 and 15, the numbers of
  // contacts and of wall contacts, are extensive: thermo_modify norm yes divides them by
  // the number of atoms.
  static_assert(core::ContactSummary::kSize == 15, "the extensive entries below are the last two");
  extvector = -1;
  extlist = new int[size_vector];
  std::fill(extlist, extlist + size_vector, 0);
  extlist[13] = extlist[14] = 1;
  comm_forward = 1;
  vector = new double[size_vector];
  std::fill(vector, vector + size_vector, 0.0);
}

ComputeContactOrderAtom::~ComputeContactOrderAtom()
{
  memory->destroy(output);
  delete[] vector;
  delete[] extlist;
}

void ComputeContactOrderAtom::init()
{
  if (force->pair == nullptr)
    error->all(FLERR, "Compute contactorder/atom needs a pair style (it uses the neighbor lists)");
  if (contact_skin > neighbor->skin)
    error->all(FLERR, "Compute contactorder/atom: contact/skin {} exceeds the neighbor skin {}", contact_skin,
               neighbor->skin);
  for (const std::string &id : wall_ids) wall_fix(id);    // exists, right style, has contacts
  // A half list with newton off, holding every pair closer than r_i + r_j + neighbor skin
  // once per rank that owns one of them: each contact is tested and its harmonics made
  // once, for both of its atoms.
  jamvib_compat::NeighborListRequest request;
  request.size = true;
  request.newton_off = true;
  jamvib_compat::request_occasional_list(neighbor, this, instance_me, request);
}

void ComputeContactOrderAtom::init_list(int, NeighList *ptr)
{
  list = ptr;
}

// The walls fix of that ID, checked: a wall/gran style with per-atom contacts (column 1 =
// 1 for an atom touching the wall at the fix's last post_force).
Fix *ComputeContactOrderAtom::wall_fix(const std::string &id) const
{
  Fix *fix = jamvib_compat::fix_by_id(modify, id);
  if (fix == nullptr) error->all(FLERR, "Compute contactorder/atom: walls fix ID {} does not exist", id);
  if (!utils::strmatch(fix->style, "^wall/gran"))
    error->all(FLERR, "Compute contactorder/atom: walls fix {} has style {}, not wall/gran or wall/gran/region", id,
               fix->style);
  if (!fix->peratom_flag || fix->size_peratom_cols < 8)
    error->all(FLERR,
               "Compute contactorder/atom: fix {} has no per-atom contacts: add the 'contacts' keyword to fix "
               "wall/gran",
               id);
  return fix;
}

// wall_contacts[i] = number of the listed walls owned atom i of the group touches now.
void ComputeContactOrderAtom::count_wall_contacts()
{
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  wall_contacts.assign(nlocal, 0);
  for (const std::string &id : wall_ids) {
    Fix *fix = wall_fix(id);
    if (update->ntimestep % fix->peratom_freq)
      error->all(FLERR,
                 "Compute contactorder/atom: fix {} has per-atom contacts only every {} steps, not at step {}", id,
                 fix->peratom_freq, update->ntimestep);
    double **flags = fix->array_atom;
    for (int i = 0; i < nlocal; i++)
      if ((mask[i] & groupbit) && flags[i][0] != 0.0) wall_contacts[i]++;
  }
}

// Contacts reach 2 r_max + skin: neighbor lists and ghost atoms must reach that far, or
// contacts across processor and periodic boundaries would be lost silently.
void ComputeContactOrderAtom::check_reach()
{
  double local_max = 0.0, global_max = 0.0;
  for (int i = 0; i < atom->nlocal; i++) local_max = std::max(local_max, atom->radius[i]);
  MPI_Allreduce(&local_max, &global_max, 1, MPI_DOUBLE, MPI_MAX, world);
  const double reach = 2.0 * global_max + contact_skin;
  const double ghost = comm->get_comm_cutoff();
  // Pairs have come closer by up to the skin since ghosts were chosen: ghosts must reach
  // the contacts plus the skin (with contact/skin 0 a granular pair cutoff does exactly).
  const double slack = 1e-12 * std::max(1.0, ghost);
  if (reach > neighbor->cutneighmax + slack || reach + neighbor->skin > ghost + slack)
    error->all(FLERR,
               "Compute contactorder/atom: contacts reach 2 r_max + contact/skin = {:.6g}, but neighbor lists "
               "reach {:.6g} (pair cutoff + skin) and ghost atoms {:.6g}, which must cover the contacts plus the "
               "skin {:.6g}; raise the pair cutoff or set comm_modify cutoff {:.6g}",
               reach, neighbor->cutneighmax, ghost, neighbor->skin, reach + neighbor->skin);
}

void ComputeContactOrderAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    memory->destroy(output);
    nmax = atom->nmax;
    memory->create(output, nmax, NCOLUMNS, "contactorder/atom:output");
    array_atom = output;
  }
  jamvib_support::refresh_ghosts_if_box_changes(lmp);
  check_reach();
  jamvib_compat::build_occasional_list(neighbor, list);
  if (!wall_ids.empty()) count_wall_contacts();
  if (domain->dimension == 2)
    compute_dimension(orders2);
  else
    compute_dimension(orders3);
}

// Calls visit(i, j, separation, squared distance) once for every contact of two atoms of
// the group, i owned, j owned or a ghost, in half-neighbour-list order: the one contact
// test of this style. The list has newton off, so a contact of an owned
// atom with a ghost is visited on both ranks, each adding it to its own atom.
template <int Dim, typename Visit> void ComputeContactOrderAtom::for_each_contact(Visit &&visit)
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const bool every_atom = groupbit == 1;    // group all: no mask to read
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    if (!(mask[i] & groupbit)) continue;
    const int *neighbors = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = neighbors[jj] & NEIGHMASK;
      if (!every_atom && !(mask[j] & groupbit)) continue;
      // Scalars first: the test reads no vector just written element by element (a stall
      // of store forwarding on every pair).
      double s[Dim], squared = 0.0;
      for (int d = 0; d < Dim; d++) {
        s[d] = x[j][d] - x[i][d];
        squared += s[d] * s[d];
      }
      if (!core::touching(squared, radius[i], radius[j], contact_skin)) continue;
      core::Vector<Dim> separation;
      if constexpr (Dim == 2)
        separation << s[0], s[1];
      else
        separation << s[0], s[1], s[2];
      visit(i, j, separation, squared);
    }
  }
}

// Q, Z and the partials from each contact straight into the orders of its two atoms; with
// rattlers also the contact adjacency the peel in compute_dimension() reads.
template <int Dim>
void ComputeContactOrderAtom::orders(core::PairwiseContactOrders<Dim> &orders, core::ContactAdjacency *adjacency)
{
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  const auto species_of = [&](int k) { return species_partials ? species_index[k] : -1; };
  orders.reset(nlocal);
  if (adjacency) adjacency->reset(nlocal);
  for_each_contact<Dim>([&](int i, int j, const core::Vector<Dim> &separation, double squared) {
    orders.add(i, j < nlocal ? j : -1, separation, squared, species_of(i), species_of(j));
    if (adjacency) adjacency->add(i, j);
  });
  if (adjacency) adjacency->finalize();
  for (int i = 0; i < nlocal; i++)
    write_row(output[i], species_partials, find_rattlers, (mask[i] & groupbit) ? orders.order(i) : core::ParticleOrder{});
}

template <int Dim> void ComputeContactOrderAtom::compute_dimension(core::PairwiseContactOrders<Dim> &sums)
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const int *mask = atom->mask;

  // Species only where something reads them: the partials (owned atoms and ghosts).
  species_index.resize(species_partials ? nall : 0);
  for (int i = 0; i < static_cast<int>(species_index.size()); i++) species_index[i] = species.of(i);

  orders(sums, find_rattlers ? &adjacency : nullptr);
  if (find_rattlers) {
    // Rattler removal: peel locally, let ghosts learn their owners' flags, repeat until no
    // rank flags anything (cascades that cross rank boundaries take one round per crossing).
    // Wall contacts count in every round and are never lost.
    const std::vector<int> *fixed = wall_ids.empty() ? nullptr : &wall_contacts;
    rattler.assign(nall, 0);
    for (int i = 0; i < nall; i++)
      if (!(mask[i] & groupbit)) rattler[i] = 1;
    for (int round = 0;; round++) {
      const int flagged =
          round == 0 ? peel(adjacency, rattler, minimum_contacts, fixed) : peel.resume(adjacency, rattler, minimum_contacts);
      int any = 0;
      MPI_Allreduce(&flagged, &any, 1, MPI_INT, MPI_SUM, world);
      if (any == 0) break;
      jamvib_compat::forward_comm(comm, this);
    }
    for (int i = 0; i < nlocal; i++)
      if (rattler[i] && (mask[i] & groupbit)) output[i][RATTLER] = 1.0;
  }
  // The order's contacts are the particle contacts (as Q); Z adds the walls.
  if (!wall_ids.empty())
    for (int i = 0; i < nlocal; i++)
      if (mask[i] & groupbit) output[i][CONTACTS] += wall_contacts[i];
  computed_local = nlocal;
  totals_step = -1;
}

// The local sums of the vector, from what the last per-atom pass left (its rows, rattler
// flags, adjacency and wall contacts, all indexed as they were then): only when the
// vector is read.
void ComputeContactOrderAtom::sum_totals()
{
  const int *mask = atom->mask;
  core::ContactTotals sums;
  for (int i = 0; i < computed_local; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double *row = output[i];
    const bool is_rattler = find_rattlers && rattler[i] != 0;
    const int walls = wall_ids.empty() ? 0 : wall_contacts[i];
    const core::ParticleOrder order{row[ORDER], row[ORDER_SAME], row[ORDER_OTHER],
                                    static_cast<int>(row[CONTACTS]) - walls};
    sums.add_particle(species.of(i), order, is_rattler, find_rattlers ? core::live_contacts(adjacency, rattler, i) : 0,
                      walls);
  }
  const auto packed = sums.packed();
  totals.assign(packed.begin(), packed.end());
  totals_step = invoked_peratom;
}

void ComputeContactOrderAtom::compute_vector()
{
  invoked_vector = update->ntimestep;
  if (invoked_peratom != update->ntimestep) compute_peratom();
  if (totals_step != invoked_peratom) sum_totals();
  std::array<double, core::ContactTotals::kSize> global{};
  MPI_Allreduce(totals.data(), global.data(), static_cast<int>(global.size()), MPI_DOUBLE, MPI_SUM, world);
  auto summary = core::summarize(core::ContactTotals::unpacked(global));
  // Entries whose inputs were not computed are undefined, not 0 (which would look like data).
  const double undefined = std::numeric_limits<double>::quiet_NaN();
  if (!species_partials) summary.q_ll = summary.q_ss = summary.q_ls = summary.q_sl = undefined;
  if (!find_rattlers) summary.rigid_large = summary.rigid_small = summary.z_rigid = undefined;
  const auto values = summary.as_array();
  std::copy(values.begin(), values.end(), vector);
}

int ComputeContactOrderAtom::pack_forward_comm(int n, int *indices, double *buf, int, int *)
{
  for (int k = 0; k < n; k++) buf[k] = rattler[indices[k]];
  return n;
}

void ComputeContactOrderAtom::unpack_forward_comm(int n, int first, double *buf)
{
  for (int k = 0; k < n; k++) rattler[first + k] = buf[k] != 0.0 ? 1 : 0;
}

double ComputeContactOrderAtom::memory_usage()
{
  return static_cast<double>(nmax) * NCOLUMNS * sizeof(double) + static_cast<double>(rattler.capacity()) * sizeof(char) +
         static_cast<double>(species_index.capacity()) * sizeof(int) +
         static_cast<double>(wall_contacts.capacity()) * sizeof(int);
}
