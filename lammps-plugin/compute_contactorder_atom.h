/* -*- c++ -*- ----------------------------------------------------------
   jamvib: compute contactorder/atom — contact numbers, rattlers and the contact-based
   orientational order Q_L with species partials ([PGS], Supplemental Sec. V).
   Doc: lammps-plugin/doc/compute_contactorder_atom.rst
------------------------------------------------------------------------- */

#ifndef JAMVIB_COMPUTE_CONTACTORDER_ATOM_H
#define JAMVIB_COMPUTE_CONTACTORDER_ATOM_H

#include "compute.h"
#include "species_selector.h"

#include <string>
#include <vector>

#include "jamvib/core/contacts/contact_graph.hpp"
#include "jamvib/core/structure/contact_order.hpp"

namespace LAMMPS_NS {

class ComputeContactOrderAtom : public Compute {
 public:
  ComputeContactOrderAtom(class LAMMPS *, int, char **);
  ~ComputeContactOrderAtom() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void compute_peratom() override;
  void compute_vector() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  double memory_usage() override;

  enum Column { ORDER = 0, CONTACTS, ORDER_SAME, ORDER_OTHER, RATTLER, NCOLUMNS };

 private:
  int degree;
  int minimum_contacts;
  double contact_skin;
  // What the script asked for (keywords rattlers, partials): without rattlers there is no
  // contact graph, no k-core peel and no MPI rounds; without partials no species lookups
  // for ghosts and no same/other-species sums. Skipped outputs are NaN.
  bool find_rattlers;
  bool species_partials;
  SpeciesSelector species;
  // Keyword walls: IDs of fix wall/gran or wall/gran/region (with their contacts keyword)
  // whose per-atom contact flags add to Z and hold atoms in the rigid network. Looked up
  // by ID at init and at every invocation (a fix may be defined after the compute, or
  // deleted and redefined between runs); never a stored pointer.
  std::vector<std::string> wall_ids;
  std::vector<int> wall_contacts;      // local: contacts of each owned atom with the walls
  class NeighList *list;
  int nmax;
  double **output;
  std::vector<char> rattler;           // local + ghost
  std::vector<int> species_index;      // local + ghost, for the partials: 0 = L, 1 = S, -1 = neither
  std::vector<double> totals;          // ContactTotals of the last per-atom pass (local sums),
                                       // summed when the vector is first read
  // Rebuilt at every invocation (the adjacency only for rattlers); kept as members so their
  // buffers are reused. The orders are made for the parsed degree and partials.
  jamvib::core::ContactAdjacency adjacency;
  jamvib::core::RattlerPeeler peel;
  jamvib::core::PairwiseContactOrders<2> orders2;
  jamvib::core::PairwiseContactOrders<3> orders3;

  int computed_local = 0;               // owned atoms of the last per-atom pass
  bigint totals_step = -1;              // step whose totals are summed (-1: not yet)
  template <int Dim> void compute_dimension(jamvib::core::PairwiseContactOrders<Dim> &sums);
  template <int Dim, typename Visit> void for_each_contact(Visit &&visit);
  template <int Dim>
  void orders(jamvib::core::PairwiseContactOrders<Dim> &orders, jamvib::core::ContactAdjacency *adjacency);
  void sum_totals();
  void check_reach();
  class Fix *wall_fix(const std::string &id) const;
  void count_wall_contacts();
};

}    // namespace LAMMPS_NS

#endif
