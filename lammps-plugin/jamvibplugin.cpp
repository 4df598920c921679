// Registers every jamvib style with LAMMPS on `plugin load jamvibplugin.so`
// (or automatically from a directory in LAMMPS_PLUGIN_PATH).

#include "lammpsplugin.h"
#include "version.h"

#include "compute_contactorder_atom.h"
#include "compute_nonaffine_atom.h"
#include "fix_deform_cosine.h"

using namespace LAMMPS_NS;

namespace {
Fix *deform_cosine_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixDeformCosine(lmp, argc, argv);
}

Compute *contactorder_atom_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new ComputeContactOrderAtom(lmp, argc, argv);
}

Compute *nonaffine_atom_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new ComputeNonaffineAtom(lmp, argc, argv);
}
}    // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto register_plugin = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t plugin;

  plugin.version = LAMMPS_VERSION;
  plugin.author = "jamvib developers";
  plugin.handle = handle;

  plugin.style = "fix";
  plugin.name = "deform/cosine";
  plugin.info = "jamvib: isotropic cosine compression-decompression driven by packing fraction";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &deform_cosine_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "compute";
  plugin.name = "contactorder/atom";
  plugin.info = "jamvib: contact numbers, rattlers and contact orientational order Q_L with species partials";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &contactorder_atom_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.style = "compute";
  plugin.name = "nonaffine/atom";
  plugin.info = "jamvib: nonaffine parameter chi against a stored, updated or file-read reference";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &nonaffine_atom_creator;
  (*register_plugin)(&plugin, lmp);
}
