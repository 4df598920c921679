// Registers every jamvib style with LAMMPS on `plugin load jamvibplugin.so`
// (or automatically from a directory in LAMMPS_PLUGIN_PATH).

#include "error.h"
#include "lammps.h"
#include "lammpsplugin.h"
#include "library.h"
#include "lmptype.h"
#include "version.h"

#include <cstdio>
#include <cstring>
#include <string>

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

constexpr const char *kMonths[12] = {"Jan", "Feb", "Mar", "Apr", "May", "Jun",
                                     "Jul", "Aug", "Sep", "Oct", "Nov", "Dec"};

// A release date as LAMMPS numbers it (lammps_version(): 20250204 for "4 Feb 2025"), 0 when
// the text is not "D Mon YYYY".
int release_number(const char *text)
{
  int day = 0, year = 0;
  char month[4] = {0};
  if (std::sscanf(text, "%d %3s %d", &day, month, &year) != 3) return 0;
  for (int m = 0; m < 12; m++)
    if (std::strcmp(month, kMonths[m]) == 0) return year * 10000 + (m + 1) * 100 + day;
  return 0;
}

// 20250204 -> "4Feb2025", as LAMMPS names its releases.
std::string release_name(int number)
{
  const int month = number / 100 % 100;
  if (month < 1 || month > 12) return std::to_string(number);
  return std::to_string(number % 100) + kMonths[month - 1] + std::to_string(number / 10000);
}
}    // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto register_plugin = (lammpsplugin_regfunc) regfunc;

  // A plugin compiled against another release's headers, or with other integer sizes,
  // would run with other class layouts (members were added to Fix, Compute and others;
  // LAMMPS_SIZES changes tagint and imageint): undefined behaviour, which LAMMPS itself
  // only logs. Refuse before registering anything. Only what every release has in the same
  // place is used: lammps_version() and lammps_extract_setting() of the library interface,
  // and LAMMPS::error (its second member since before 29Sep2021) with Error::all() on a
  // message, which throws (or ends the run) as any error of an input command. Stable
  // updates and development snapshots carry the date of their release and pass unchecked.
  const int built_for = release_number(LAMMPS_VERSION);
  const int loaded_into = lammps_version(lmp);
  std::string mismatch;
  if (built_for != loaded_into)
    mismatch = "compiled against LAMMPS " + release_name(built_for) + " but loaded into LAMMPS " +
        release_name(loaded_into) + "; a plugin only works in the release whose headers it was compiled with";
  const int sizes[3] = {lammps_extract_setting(lmp, "bigint"), lammps_extract_setting(lmp, "tagint"),
                        lammps_extract_setting(lmp, "imageint")};
  const int ours[3] = {static_cast<int>(sizeof(bigint)), static_cast<int>(sizeof(tagint)),
                       static_cast<int>(sizeof(imageint))};
  if (mismatch.empty() && (sizes[0] != ours[0] || sizes[1] != ours[1] || sizes[2] != ours[2]))
    mismatch = "compiled with integer sizes bigint/tagint/imageint of " + std::to_string(ours[0]) + "/" +
        std::to_string(ours[1]) + "/" + std::to_string(ours[2]) + " bytes, but this LAMMPS has " +
        std::to_string(sizes[0]) + "/" + std::to_string(sizes[1]) + "/" + std::to_string(sizes[2]) +
        " (its LAMMPS_SIZES differs)";
  if (!mismatch.empty())
    static_cast<LAMMPS *>(lmp)->error->all(
        FLERR, "jamvib plugin: " + mismatch + ". Rebuild it against this LAMMPS: cmake -S <jamvib> -B <build> "
               "-DLAMMPS_SOURCE_DIR=<this lammps>/src -DLAMMPS_SIZES=<its sizes> -DLAMMPS_LIBRARY=<its "
               "liblammps.so> && cmake --build <build> --target jamvibplugin");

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
