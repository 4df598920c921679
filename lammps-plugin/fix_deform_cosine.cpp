/* ----------------------------------------------------------------------
   jamvib: fix deform/cosine. See fix_deform_cosine.h and doc/fix_deform_cosine.rst.
------------------------------------------------------------------------- */

#include "fix_deform_cosine.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstdlib>
#include <cstddef>
#include <cstring>

#include "jamvib/core/geometry/geometry.hpp"

using namespace LAMMPS_NS;

namespace {
constexpr int kRestartVersion = 2;

// What a restart file keeps of the fix: the profile's origin and the measured phi0
// (version 1), and the simulation time it was written at (version 2).
struct RestartRecord {
  int version;
  int dimension;
  int mode;
  double start_time;
  double phi_initial;
  double length_initial[3];
  double center[3];
  double written_time;
};
}    // namespace

/* ----------------------------------------------------------------------
   fix ID group deform/cosine N (phi PHI_MAX | scale S) period T [start T0] [cycles C]
                                [remap x|v|none]
   translated for FixDeform into: ID group deform/cosine N x scale 1 y scale 1 [z scale 1]
                                  remap R units box
------------------------------------------------------------------------- */

jamvib_detail::ParentArguments::ParentArguments(LAMMPS *lmp, int narg, char **arg)
{
  // Checked before FixDeform parses the words, which would only say "Expected integer
  // parameter instead of 'phi'" when N is missing.
  if (narg < 4 || !utils::is_integer(arg[3]))
    lmp->error->all(FLERR,
                    "Fix deform/cosine: the first argument after the style must be N, the box update interval in "
                    "steps (fix ID group deform/cosine N phi PHI_MAX period T ...), got '{}'",
                    narg < 4 ? "" : arg[3]);
  // strtoll, not utils::inumeric: its out-of-range error would not name N.
  const long long interval = std::strtoll(arg[3], nullptr, 10);
  if (interval < 1 || interval > MAXSMALLINT)
    lmp->error->all(FLERR, "Fix deform/cosine: N (the box update interval) must be in [1, {}] steps, got {}",
                    MAXSMALLINT, arg[3]);
  if (narg < 6) jamvib_compat::missing_cmd_args(FLERR, "fix deform/cosine", lmp->error);
  const int dimension = lmp->domain->dimension;
  for (int i = 0; i < 4 && i < narg; i++) words.emplace_back(arg[i]);
  static const char *names[3] = {"x", "y", "z"};
  for (int i = 0; i < dimension; i++) {
    words.emplace_back(names[i]);
    words.emplace_back("scale");
    words.emplace_back("1.0");
  }
  std::string remap = "x";
  for (int i = 4; i + 1 < narg; i++)
    if (strcmp(arg[i], "remap") == 0) remap = arg[i + 1];
  // Checked here: FixDeform's own message does not name the keyword in every release.
  if (remap != "x" && remap != "v" && remap != "none")
    lmp->error->all(FLERR, "Fix deform/cosine: remap must be x, v or none, got '{}'", remap);
  words.insert(words.end(), {"remap", remap, "units", "box"});
  for (auto &word : words) pointers.push_back(word.data());
}

FixDeformCosine::FixDeformCosine(LAMMPS *lmp, int narg, char **arg) :
    jamvib_detail::ParentArguments(lmp, narg, arg),
    FixDeformChild(lmp, static_cast<int>(pointers.size()), pointers.data()), mode(Mode::PackingFraction),
    phi_target(0.0), scale_target(0.0), period(0.0), cycles(1.0), start_time(0.0), definition_time(0.0),
    phi_initial(0.0), time_offset(0.0), written_time(0.0), ndeformed(domain->dimension), restored(false),
    clock_pending(false)
{
  if (domain->triclinic)
    error->all(FLERR, "Fix deform/cosine: triclinic boxes are not supported (isotropic scaling of an orthogonal box only)");
  for (int i = 0; i < ndeformed; i++) {
    if (!domain->periodicity[i])
      error->all(FLERR, "Fix deform/cosine: the {} dimension must be periodic (boundary p)", "xyz"[i]);
  }

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 6;
  global_freq = 1;
  extscalar = 0;
  extvector = 0;

  // Every number must be finite and in its range; the messages name the keyword and the
  // range. utils::numeric would refuse 'inf', 'nan' and 1e400 too, but without saying
  // which keyword.
  const auto number_in = [&](const std::string &word, const char *value, const char *range, auto &&allowed) {
    const double number = utils::is_double(value) ? std::strtod(value, nullptr) : std::nan("");
    if (!std::isfinite(number) || !allowed(number))
      error->all(FLERR, "Fix deform/cosine: {} must be a finite number in {}, got '{}'", word, range, value);
    return number;
  };
  bool have_target = false, have_period = false, have_start = false;
  int iarg = 4;
  while (iarg < narg) {
    const std::string word = arg[iarg];
    if (iarg + 2 > narg) jamvib_compat::missing_cmd_args(FLERR, "fix deform/cosine " + word, error);
    const char *value = arg[iarg + 1];
    if (word == "phi" || word == "scale") {
      if (have_target) error->all(FLERR, "Fix deform/cosine: give exactly one of 'phi' or 'scale'");
      have_target = true;
      if (word == "phi") {
        // phi = Σ a_i / V is below 1 for any packing of particles that do not overlap,
        // whatever their sizes (polydisperse packings get arbitrarily close to 1); the
        // densest equal discs or spheres are no bound for mixtures. Soft particles get to
        // phi >= 1 only by overlapping, where Σ a_i counts shared area twice.
        phi_target = number_in(word, value,
                               "(0, 1) (a packing fraction; 1 bounds packings of non-overlapping particles "
                               "of any size distribution)",
                               [](double x) { return x > 0.0 && x < 1.0; });
        mode = Mode::PackingFraction;
      } else {
        scale_target = number_in(word, value, "(0, inf) (L_f/L_0)", [](double x) { return x > 0.0; });
        mode = Mode::Scale;
      }
    } else if (word == "period") {
      period = number_in(word, value, "(0, inf) (time units)", [](double x) { return x > 0.0; });
      have_period = true;
    } else if (word == "start") {
      start_time = number_in(word, value, "(-inf, inf) (absolute simulation time)", [](double) { return true; });
      have_start = true;
    } else if (word == "cycles") {
      cycles = number_in(word, value, "(0, inf) (0.5 = compression only)", [](double x) { return x > 0.0; });
    } else if (word == "remap") {
      // already handed to FixDeform, which validated it
    } else {
      error->all(FLERR, "Fix deform/cosine: unknown keyword '{}' (expected phi, scale, period, start, cycles, remap)",
                 word);
    }
    iarg += 2;
  }
  if (!have_target) error->all(FLERR, "Fix deform/cosine: missing 'phi PHI_MAX' or 'scale S'");
  if (!have_period) error->all(FLERR, "Fix deform/cosine: missing 'period T'");

  definition_time = current_time();
  if (!have_start) start_time = definition_time;
  if (!std::isfinite(start_time + cycles * period))
    error->all(FLERR,
               "Fix deform/cosine: the profile ends at start + cycles * period = {} + {} * {}, beyond the range of a "
               "double; use fewer cycles or a shorter period",
               start_time, cycles, period);

  for (int i = 0; i < 3; i++) {
    length_initial[i] = domain->boxhi[i] - domain->boxlo[i];
    center[i] = 0.5 * (domain->boxlo[i] + domain->boxhi[i]);
  }
  if (mode == Mode::PackingFraction) {
    if (!atom->radius_flag)
      error->all(FLERR, "Fix deform/cosine: 'phi' needs per-atom radii (atom_style sphere); use 'scale' otherwise");
    phi_initial = measure_phi();
    if (!(phi_initial > 0.0))
      error->all(FLERR, "Fix deform/cosine: the packing fraction is zero (no atoms or zero radii); cannot reach phi {}",
                 phi_target);
  } else if (atom->radius_flag) {
    phi_initial = measure_phi();
  }
  check_target();
  // Documented, not an error: a phi below phi0 expands the box first.
  if (mode == Mode::PackingFraction && phi_target < phi_initial && comm->me == 0)
    utils::logmesg(lmp,
                   "Fix deform/cosine: phi {} is below the packing fraction {:.6g} now: the first half of the period "
                   "is an expansion (L_f/L_0 = {:.6g})\n",
                   phi_target, phi_initial, final_scale());
}

/* ---------------------------------------------------------------------- */

// L_f/L_0: given (scale), or (phi0/phi_max)^(1/d) (phi).
double FixDeformCosine::final_scale() const
{
  return mode == Mode::PackingFraction
      ? jamvib::core::CosineProfile::scale_for_packing_fraction(ndeformed, phi_initial, phi_target)
      : scale_target;
}

jamvib::core::CosineProfile FixDeformCosine::profile() const
{
  return {final_scale(), period, start_time, cycles};
}

// What the keywords allow one by one can still be impossible together with the box and
// phi0 (measured now, or restored from a restart file): a box length or edge rate beyond
// the range of a double. 'scale' is not bounded by phi: it is the geometric mode, also
// where the radii do not make a packing (a touching crystal squeezed past phi = 1 as an
// affine map).
void FixDeformCosine::check_target() const
{
  const char *keyword = mode == Mode::PackingFraction ? "phi" : "scale";
  const double target = mode == Mode::PackingFraction ? phi_target : scale_target;
  const double scale = final_scale();
  // In the order CosineProfile::scale_rate() multiplies, so that this overflows when it does.
  const double max_scale_rate = std::fabs(1.0 - scale) * jamvib::core::pi / period;
  for (int i = 0; i < ndeformed; i++) {
    const double length = length_initial[i] * scale;
    if (!std::isfinite(length) || !(length > 0.0))
      error->all(FLERR,
                 "Fix deform/cosine: {} {} takes the {} box length from {} to {} (L_f/L_0 = {}), which a double "
                 "cannot hold",
                 keyword, target, "xyz"[i], length_initial[i], length, scale);
    const double edge_rate = length_initial[i] * max_scale_rate;
    if (!std::isfinite(edge_rate))
      error->all(FLERR,
                 "Fix deform/cosine: period {} with {} {} moves the box edges at up to {} length/time, beyond the "
                 "range of a double; use a longer period",
                 period, keyword, target, edge_rate);
  }
}

// Absolute simulation time now, continuous across runs and restarts: thermo's 'time',
// plus what the host lost of it at read_restart (29Sep2021 does not keep the time in
// restart files and starts it again at 0 when the next run begins; later releases keep
// it, and the offset is 0).
double FixDeformCosine::current_time() const
{
  return update->atime + static_cast<double>(update->ntimestep - update->atimestep) * update->dt + time_offset;
}

// Sum of particle areas (2d) or volumes (3d) of all atoms over the box area or volume.
double FixDeformCosine::measure_phi() const
{
  const double local = jamvib::core::solid_measure(domain->dimension, atom->radius, atom->nlocal);
  double total = 0.0;
  MPI_Allreduce(&local, &total, 1, MPI_DOUBLE, MPI_SUM, world);
  const double lengths[3] = {domain->boxhi[0] - domain->boxlo[0], domain->boxhi[1] - domain->boxlo[1],
                             domain->boxhi[2] - domain->boxlo[2]};
  return jamvib::core::packing_fraction(domain->dimension, total, lengths);
}

/* ---------------------------------------------------------------------- */

void FixDeformCosine::init()
{
  // Checked here, not in the constructor: after read_restart, restart() has replaced the
  // start time by the stored one before the first run.
  if (!restored && start_time < definition_time - 1e-12 * std::max(1.0, std::fabs(definition_time)))
    error->all(FLERR,
               "Fix deform/cosine: start {} lies before the time {} the fix was defined at; a profile is "
               "continued across runs by keeping the fix defined, or across restarts by write_restart/read_restart",
               start_time, definition_time);
  if (restored) check_target();    // against the restored L0 and phi0
  // The offset from the restored record is taken again at every init until a dynamics run
  // begins: in 29Sep2021 the host's clock is settled only there (Integrate::init() starts
  // it again at 0), and commands before the run (write_data, balance, minimize, ...) also
  // call init(). Each time it makes the fix's clock equal the written time now.
  if (clock_pending) {
    time_offset = 0.0;
    time_offset = written_time - current_time();
    if (update->whichflag == 1) clock_pending = false;
  }
  FixDeform::init();    // one-deform-fix check, kspace flag, rigid bodies, h_rate pointers
  set_targets(current_time());
  check_step_size();
}

// Box targets and edge rates from the closed-form profile at absolute time t.
void FixDeformCosine::set_targets(double time)
{
  const jamvib::core::CosineProfile shape = profile();
  const double scale = shape.scale(time);
  const double scale_rate = shape.scale_rate(time);
  for (int i = 0; i < ndeformed; i++) {
    const double length = length_initial[i] * scale;
    set[i].lo_target = center[i] - 0.5 * length;
    set[i].hi_target = center[i] + 0.5 * length;
    h_rate[i] = length_initial[i] * scale_rate;
    h_ratelo[i] = -0.5 * h_rate[i];
  }
}

// Huge rates lose atoms silently: warn when one box update moves a box face by more
// than half the neighbour skin, or strains the box by more than 1e-3.
void FixDeformCosine::check_step_size()
{
  const double max_scale_rate = std::fabs(1.0 - final_scale()) * jamvib::core::pi / period;
  const double strain_step = max_scale_rate * update->dt * nevery;
  double max_length = 0.0;
  for (int i = 0; i < ndeformed; i++) max_length = std::max(max_length, length_initial[i]);
  const double face_step = 0.5 * max_length * strain_step;
  if (comm->me == 0 && (face_step > 0.5 * neighbor->skin || strain_step > 1e-3))
    error->warning(FLERR,
                   "Fix deform/cosine: one box update (every {} steps) strains the box by up to {:.3g} and moves a "
                   "face by {:.3g} (neighbor skin {:.3g}); lengthen the period or shorten the timestep",
                   nevery, strain_step, face_step, neighbor->skin);
}

void FixDeformCosine::end_of_step()
{
  set_targets(current_time());
  apply_targets(ndeformed);
}

/* ---------------------------------------------------------------------- */

double FixDeformCosine::compute_scalar()
{
  return compute_vector(0);
}

// [phi, eps_v = 1 - V/V0, d eps_v/dt, Lx, Ly, Lz]
double FixDeformCosine::compute_vector(int n)
{
  double volume = 1.0, volume_initial = 1.0;
  for (int i = 0; i < ndeformed; i++) {
    volume *= domain->boxhi[i] - domain->boxlo[i];
    volume_initial *= length_initial[i];
  }
  switch (n) {
    case 0:
      return phi_initial * volume_initial / volume;
    case 1:
      return 1.0 - volume / volume_initial;
    case 2:
      return profile().volumetric_strain_rate(ndeformed, current_time());
    case 3:
    case 4:
    case 5:
      return domain->boxhi[n - 3] - domain->boxlo[n - 3];
    default:
      return 0.0;
  }
}

/* ---------------------------------------------------------------------- */

void FixDeformCosine::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  RestartRecord record{};
  record.version = kRestartVersion;
  record.dimension = domain->dimension;
  record.mode = static_cast<int>(mode);
  record.start_time = start_time;
  record.phi_initial = phi_initial;
  for (int i = 0; i < 3; i++) {
    record.length_initial[i] = length_initial[i];
    record.center[i] = center[i];
  }
  record.written_time = current_time();
  const int size = sizeof(RestartRecord);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(&record, sizeof(RestartRecord), 1, fp);
}

// The profile's origin (L0, centre, t0, phi0) comes from the restart file; the shape
// (phi or scale, period, cycles, remap) from the fix command given after read_restart.
void FixDeformCosine::restart(char *buf)
{
  RestartRecord record{};
  memcpy(&record.version, buf, sizeof(int));
  if (record.version != 1 && record.version != kRestartVersion)
    error->all(FLERR, "Fix deform/cosine: restart record version {} is not 1 or {} (written by another jamvib version)",
               record.version, kRestartVersion);
  memcpy(&record, buf, record.version == 1 ? offsetof(RestartRecord, written_time) : sizeof(RestartRecord));
  if (record.dimension != domain->dimension)
    error->all(FLERR, "Fix deform/cosine: restart was written in {}d, this run is {}d", record.dimension,
               domain->dimension);
  if (record.mode != static_cast<int>(mode))
    error->all(FLERR, "Fix deform/cosine: restart used '{}', the fix command now uses '{}'",
               record.mode == static_cast<int>(Mode::Scale) ? "scale" : "phi",
               mode == Mode::Scale ? "scale" : "phi");
  start_time = record.start_time;
  phi_initial = record.phi_initial;
  restored = true;
  // The clock continues from where the record was written: set in init() (see there).
  time_offset = 0.0;
  clock_pending = record.version >= 2;
  written_time = record.written_time;
  for (int i = 0; i < 3; i++) {
    length_initial[i] = record.length_initial[i];
    center[i] = record.center[i];
  }
}
