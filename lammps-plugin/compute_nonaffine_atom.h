/* -*- c++ -*- ----------------------------------------------------------
   jamvib: compute nonaffine/atom — per-atom nonaffine parameter χ (seed, Supplemental
   Sec. VI) against a stored, updated or file-read reference; works with rerun.
   Doc: lammps-plugin/doc/compute_nonaffine_atom.rst
------------------------------------------------------------------------- */

#ifndef JAMVIB_COMPUTE_NONAFFINE_ATOM_H
#define JAMVIB_COMPUTE_NONAFFINE_ATOM_H

#include "compute.h"
#include "species_selector.h"

#include <string>
#include <vector>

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
  double memory_usage() override;

 private:
  enum class Region { Cutoff, Radius, Contacts };
  enum class Reference { Now, Update, File };
  Region region;
  double region_value;            // cutoff length, or the factor F of F (r_i + r_j)
  Reference reference_mode;
  bigint update_every, next_update;
  bool neighbors_in_reference;
  bool normalize;
  int min_neighbors;
  SpeciesSelector species;

  std::string id_store;           // per-atom reference positions (now/update)
  std::string id_box;             // reference box, global (now/update)
  class FixStoreAtom *store;
  class FixStoreGlobal *box_store;
  std::vector<double> file_positions;    // by atom id (file)
  std::vector<char> file_present;
  double file_box[6];

  class NeighList *list;
  double list_cutoff;             // asked for at init()
  double built_cutoff;            // of the list actually set up (init_list)
  int nmax;
  double **output;
  double **reference;             // reference positions of local + ghost atoms
  double totals[5];               // local sums of the last pass

  const double *reference_box() const;
  void store_reference();
  void load_reference();
  double reach() const;
  double box_stretch() const;
  template <int Dim> void compute_dimension();
  void read_reference_file(const std::string &path);
};

}    // namespace LAMMPS_NS

#endif
