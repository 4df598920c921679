/* -*- c++ -*- ----------------------------------------------------------
   jamvib: the large/small species of [PGS] as chosen in a compute's
   arguments: `species types LTYPES STYPES` or `species radius R` (default: core's
   SpeciesTypes). Shared by the jamvib computes.
------------------------------------------------------------------------- */

#ifndef JAMVIB_SPECIES_SELECTOR_H
#define JAMVIB_SPECIES_SELECTOR_H

#include <string>
#include <vector>

#include "jamvib/core/geometry/species.hpp"

namespace LAMMPS_NS {

class LAMMPS;

class SpeciesSelector {
 public:
  explicit SpeciesSelector(LAMMPS *lmp);
  // Parses `species ...` at arg[iarg] (arg[iarg] == "species"); returns the arguments used.
  int parse(const std::string &style, int iarg, int narg, char **arg);
  // 0 = large, 1 = small, -1 = neither, for atom index i (local or ghost).
  int of(int i) const;

 private:
  LAMMPS *lmp;
  bool by_radius;
  double radius_split;
  std::vector<int> of_type;    // per type (1-based)
  void tabulate(const jamvib::core::SpeciesTypes &types);
};

}    // namespace LAMMPS_NS

#endif
