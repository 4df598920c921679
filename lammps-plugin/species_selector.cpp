#include "species_selector.h"

#include "atom.h"
#include "error.h"
#include "lammps.h"
#include "utils.h"

#include <algorithm>

#include "jamvib/core/species.hpp"

using namespace LAMMPS_NS;

SpeciesSelector::SpeciesSelector(LAMMPS *lmp) : lmp(lmp), by_radius(false), radius_split(0.0)
{
  of_type.assign(lmp->atom->ntypes + 1, -1);
  of_type[1] = jamvib::core::kLarge;
  if (lmp->atom->ntypes >= 2) of_type[2] = jamvib::core::kSmall;
}

int SpeciesSelector::parse(const std::string &style, int iarg, int narg, char **arg)
{
  Error *error = lmp->error;
  if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, style + " species", error);
  const std::string how = arg[iarg + 1];
  if (how == "radius") {
    if (!lmp->atom->radius_flag) error->all(FLERR, "{}: species radius needs per-atom radii", style);
    by_radius = true;
    radius_split = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
    return 3;
  }
  if (how != "types")
    error->all(FLERR, "{}: species must be 'types LTYPES STYPES' or 'radius R', got '{}'", style, how);
  if (iarg + 4 > narg) utils::missing_cmd_args(FLERR, style + " species types", error);
  by_radius = false;
  std::fill(of_type.begin(), of_type.end(), -1);
  for (int which : {jamvib::core::kLarge, jamvib::core::kSmall}) {
    int lo = 0, hi = 0;
    utils::bounds(FLERR, arg[iarg + 2 + which], 1, lmp->atom->ntypes, lo, hi, error);
    for (int t = lo; t <= hi; t++) {
      if (of_type[t] >= 0 && of_type[t] != which) error->all(FLERR, "{}: type {} is in both species", style, t);
      of_type[t] = which;
    }
  }
  return 4;
}

int SpeciesSelector::of(int i) const
{
  if (by_radius) return lmp->atom->radius[i] > radius_split ? jamvib::core::kLarge : jamvib::core::kSmall;
  return of_type[lmp->atom->type[i]];
}
