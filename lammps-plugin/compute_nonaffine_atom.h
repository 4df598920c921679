/* -*- c++ -*- ----------------------------------------------------------
   jamvib: compute nonaffine/atom — per-atom nonaffine parameter χ ([PGS], Supplemental
   Sec. VI) against a stored, updated or file-read reference; works with rerun.
   Doc: lammps-plugin/doc/compute_nonaffine_atom.rst
------------------------------------------------------------------------- */

#ifndef JAMVIB_COMPUTE_NONAFFINE_ATOM_H
#define JAMVIB_COMPUTE_NONAFFINE_ATOM_H

#include "compute.h"
#include "lammps_compat.h"
#include "species_selector.h"

#include <string>
#include <vector>

#include "jamvib/core/nonaffine/nonaffine.hpp"

namespace LAMMPS_NS {

class ComputeNonaffineAtom : public Compute {
 public:
  ComputeNonaffineAtom(class LAMMPS *, int, char **);
  ~ComputeNonaffineAtom() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void compute_peratom() override;
  void compute_vector() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  void set_arrays(int) override;
  double memory_usage() override;

 private:
  enum class Reference { Now, Update, File };
  jamvib::core::NeighbourRule neighbourhood;
  Reference reference_mode;
  bigint update_every, next_update;
  bool neighbors_in_reference;
  bool normalize;
  int min_neighbors;
  SpeciesSelector species;

  // Per-atom columns: χ, the d×d gradient J row by row (J_ab at GRADIENT + a d + b), then
  // the Tail columns.
  enum Head { CHI = 0, GRADIENT };
  enum Tail { VOLUMETRIC = 0, DEVIATORIC, NEIGHBORS, VALID, LOST, NTAIL };
  int tail;                       // index of the first Tail column: GRADIENT + d²
  // Global vector entries (the doc's Output info).
  enum Entry { X_TOTAL = 0, X_LARGE, X_SMALL, CHI_MEAN, INVALID_ATOMS, LOST_ATOMS, NENTRIES };

  // now/update: the reference lives in two internal fixes, looked up by id whenever it is
  // used (a user may unfix them); their slots are AtomSlot and BoxSlot in the .cpp.
  std::string id_store;           // per-atom reference positions and ids
  std::string id_box;             // reference box
  jamvib_compat::PerAtomStore *store;
  jamvib_compat::GlobalStore *box_store;
  std::vector<double> file_positions;    // by atom id (file)
  std::vector<char> file_present;
  double file_box[6];             // h of the file's box
  double file_lo[3];

  class NeighList *list;
  double list_cutoff;             // asked for at init()
  double built_cutoff;            // of the list actually set up (init_list)
  double init_radius;             // the largest radius at init()
  double built_radius;            // ... when the list actually set up was asked for
  int nmax;
  double **output;
  double **reference;             // reference positions of local + ghost atoms
  // Sums over local atoms of the last pass.
  jamvib::core::NonaffineTotals totals;
  double lost_atoms;              // atoms invalid because reference neighbours were lost (also in totals.invalid)
  bigint warned_run;              // update->firststep of the run lost neighbours were reported in
  bigint warned_unreferenced;     // ... atoms without a reference (reference update) were

  void bind_stores();
  const double *reference_box() const;
  const double *reference_lo() const;
  void store_reference();
  void load_reference();
  double largest_radius() const;
  double radius_of(int i) const;
  double stretch() const;
  template <int Dim> void compute_dimension(double radius_max);
  template <int Dim> void count_lost(double search, double radius_max);
  void read_reference_file(const std::string &path);
};

}    // namespace LAMMPS_NS

#endif
