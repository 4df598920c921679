#include "species_selector.h"

#include "lammps_compat.h"

#include "atom.h"
#include "error.h"
#include "lammps.h"
#include "utils.h"

namespace core = jamvib::core;
using namespace LAMMPS_NS;

SpeciesSelector::SpeciesSelector(LAMMPS *lmp) : lmp(lmp), by_radius(false), radius_split(0.0)
{
  tabulate(core::SpeciesTypes{});
}

// The per-type lookup of the compute's inner loops, filled from the one species rule.
void SpeciesSelector::tabulate(const core::SpeciesTypes &types)
{
  of_type.assign(lmp->atom->ntypes + 1, -1);
  for (int t = 1; t <= lmp->atom->ntypes; t++) of_type[t] = types.of(t);
}

int SpeciesSelector::parse(const std::string &style, int iarg, int narg, char **arg)
{
  Error *error = lmp->error;
  if (iarg + 3 > narg) jamvib_compat::missing_cmd_args(FLERR, style + " species", error);
  const std::string how = arg[iarg + 1];
  if (how == "radius") {
    if (!lmp->atom->radius_flag) error->all(FLERR, "{}: species radius needs per-atom radii", style);
    by_radius = true;
    radius_split = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
    return 3;
  }
  if (how != "types")
    error->all(FLERR, "{}: species must be 'types LTYPES STYPES' or 'radius R', got '{}'", style, how);
  if (iarg + 4 > narg) jamvib_compat::missing_cmd_args(FLERR, style + " species types", error);
  by_radius = false;
  core::SpeciesTypes types;
  for (std::vector<int> *listed : {&types.large, &types.small}) {
    int lo = 0, hi = 0;
    utils::bounds(FLERR, arg[iarg + 2 + (listed == &types.large ? 0 : 1)], 1, lmp->atom->ntypes, lo, hi, error);
    listed->clear();
    for (int t = lo; t <= hi; t++) listed->push_back(t);
  }
  if (const int type = types.type_in_both()) error->all(FLERR, "{}: type {} is in both species", style, type);
  tabulate(types);
  return 4;
}

int SpeciesSelector::of(int i) const
{
  if (by_radius) return core::species_by_radius(lmp->atom->radius[i], radius_split);
  return of_type[lmp->atom->type[i]];
}
