/* -*- c++ -*- ----------------------------------------------------------
   jamvib: fix deform/cosine — isotropic compression–decompression of a periodic box on
   the cosine profile of [PGS] (Supplemental Sec. I, Eq. (1)), driven by
   packing fraction. Doc: lammps-plugin/doc/fix_deform_cosine.rst
------------------------------------------------------------------------- */

#ifndef JAMVIB_FIX_DEFORM_COSINE_H
#define JAMVIB_FIX_DEFORM_COSINE_H

#include "lammps_compat.h"

#include <string>
#include <vector>

#include "jamvib/core/cycle/cosine_profile.hpp"

namespace LAMMPS_NS {

namespace jamvib_detail {
// Holds the argument list handed to FixDeform's constructor. A base class, so it is
// built before FixDeform (base-from-member idiom).
struct ParentArguments {
  ParentArguments(class LAMMPS *lmp, int narg, char **arg);
  std::vector<std::string> words;
  std::vector<char *> pointers;
};
}    // namespace jamvib_detail

// Derives from FixDeform because Domain::init() treats every fix named deform* as one
// (it reads remapflag for velocity remapping across periodic images), other box-changing
// fixes check FixDeform::dimflag for conflicts, and FixDeform's box update already remaps
// atoms and rigid bodies correctly (reached through jamvib_compat::FixDeformChild::apply_targets).
class FixDeformCosine : private jamvib_detail::ParentArguments, public jamvib_compat::FixDeformChild {
 public:
  FixDeformCosine(class LAMMPS *, int, char **);
  void init() override;
  void end_of_step() override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  double compute_scalar() override;
  double compute_vector(int) override;

 private:
  enum class Mode { PackingFraction, Scale };
  Mode mode;
  double phi_target;        // phi at maximum compression (Mode::PackingFraction)
  double scale_target;      // L_f / L_0 as given (Mode::Scale)
  double period, cycles;
  double start_time;        // t0: profile origin in absolute simulation time
  double definition_time;   // when the fix command was given
  double phi_initial;       // phi at t0, measured over all atoms (0 without radii)
  double time_offset;       // simulation time the host lost at read_restart (see current_time)
  double written_time;      // the time the restart record was written at
  double length_initial[3]; // L_0 per dimension
  double center[3];         // the box shrinks about its centre
  int ndeformed;            // periodic dimensions driven: d (x, y in 2d; x, y, z in 3d)
  bool restored;            // the origin came from a restart file
  bool clock_pending;       // time_offset is still to be set (at the next init)

  double final_scale() const;
  jamvib::core::CosineProfile profile() const;
  void check_target() const;
  double current_time() const;
  double measure_phi() const;
  void set_targets(double time);
  void check_step_size();
};

}    // namespace LAMMPS_NS

#endif
