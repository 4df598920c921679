/* ----------------------------------------------------------------------
   jamvib: see lammps_support.h.
------------------------------------------------------------------------- */

#include "lammps_support.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "force.h"
#include "lammps.h"
#include "neighbor.h"
#include "pair.h"
#include "lammps_compat.h"

#include <algorithm>
#include <cmath>

namespace LAMMPS_NS::jamvib_support {

void refresh_ghosts_if_box_changes(LAMMPS *lmp)
{
  if (lmp->domain->box_change) lmp->comm->forward_comm();
}

double ghost_cutoff_at_init(LAMMPS *lmp)
{
  double pair_cutoff = 0.0;
  Pair *pair = lmp->force->pair;
  if (pair && pair->cutsq) {
    // Pair::init() (Force::init(), before Modify::init()) has filled cutsq for all types.
    const int ntypes = lmp->atom->ntypes;
    for (int i = 1; i <= ntypes; i++)
      for (int j = 1; j <= ntypes; j++) pair_cutoff = std::max(pair_cutoff, std::sqrt(pair->cutsq[i][j]));
  }
  const double neighbor_cutoff = pair_cutoff > 0.0 ? pair_cutoff + lmp->neighbor->skin : 0.0;
  return std::max(lmp->comm->cutghostuser, neighbor_cutoff);
}

InputFile::InputFile(const std::string &path) :
    file(nullptr), piped(jamvib_compat::has_compress_extension(path))
{
  file = piped ? jamvib_compat::compressed_read(path) : fopen(path.c_str(), "r");
}

InputFile::~InputFile()
{
  if (!file) return;
  if (piped)
    jamvib_compat::compressed_close(file);
  else
    fclose(file);
}

bool InputFile::finish()
{
  if (!file) return true;
  while (fread(buffer, 1, sizeof buffer, file) > 0) {
  }
  const int status = piped ? jamvib_compat::compressed_close(file) : fclose(file);
  file = nullptr;
  return status == 0;
}

InputFile::int_type InputFile::underflow()
{
  if (!file) return traits_type::eof();
  const size_t count = fread(buffer, 1, sizeof buffer, file);
  if (count == 0) return traits_type::eof();
  setg(buffer, buffer, buffer + count);
  return traits_type::to_int_type(buffer[0]);
}

}    // namespace LAMMPS_NS::jamvib_support
