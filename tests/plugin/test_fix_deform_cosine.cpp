// fix deform/cosine against the closed-form profile, stock fix deform, and itself
// across runs and restarts; on 1 and 2 MPI ranks (the ctest entries .np1, .np2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "atom.h"
#include "domain.h"

#include "jamvib/core/cycle/cosine_profile.hpp"
#include "jamvib/core/geometry/geometry.hpp"
#include "lammps_fixture.h"

using jamvib::core::CosineProfile;
using jamvib_test::error_of;
using jamvib_test::LammpsInstance;

namespace {

// A 2d (or 3d) periodic granular packing of frictionless Hookean discs with viscous
// damping, bidisperse (r_L = 1, r_S = 0.73) or monodisperse, at packing fraction phi.
void granular_packing(LammpsInstance& lammps, int dim, bool bidisperse, double phi, int natoms,
                      const std::string& extra_atom_style = "sphere") {
  const double r_large = 1.0, r_small = bidisperse ? 0.73 : 1.0;
  const int n_small = bidisperse ? natoms / 2 : 0;
  const int n_large = natoms - n_small;
  double solid = n_large * jamvib::core::particle_measure(dim, r_large) +
                 n_small * jamvib::core::particle_measure(dim, r_small);
  const double length = std::pow(solid / phi, 1.0 / dim);
  lammps.commands({"units lj", "dimension " + std::to_string(dim), "atom_style " + extra_atom_style,
                   "atom_modify map array", "boundary p p p", "comm_modify vel yes"});
  lammps.command("region box block 0 " + std::to_string(length) + " 0 " + std::to_string(length) +
                 (dim == 2 ? " -0.5 0.5" : " 0 " + std::to_string(length)));
  lammps.commands({"create_box 2 box", "create_atoms 1 random " + std::to_string(n_large) + " 4821 NULL"});
  if (n_small > 0) lammps.command("create_atoms 2 random " + std::to_string(n_small) + " 9137 NULL");
  if (extra_atom_style == "sphere") {
    lammps.commands({"set type 1 diameter " + std::to_string(2 * r_large),
                     "set type 2 diameter " + std::to_string(2 * r_small), "set group all density 1.0"});
    lammps.commands({"pair_style gran/hooke 1.0 NULL 0.5 NULL 0.0 0", "pair_coeff * *",
                     "fix integrate all nve/sphere", "fix damp all viscous 0.1",
                     "timestep 0.02", "neighbor 0.3 bin", "neigh_modify every 1 delay 0 check yes"});
  } else {
    lammps.commands({"mass * 1.0", "pair_style zero 2.0", "pair_coeff * *", "timestep 0.02"});
  }
  if (dim == 2) lammps.command("fix flat all enforce2d");
  lammps.command("velocity all create 0.01 5551 dist gaussian");
}

// A triangular crystal of touching discs (overlap 1% of the radius) with a faint thermal
// motion: not chaotic, so round-off differences do not grow and trajectories can be
// compared to 1e-12. Atom sorting is off so every run keeps the same summation order.
void granular_crystal(LammpsInstance& lammps) {
  const double spacing = 1.98, density = 2.0 / (std::sqrt(3.0) * spacing * spacing);
  lammps.commands({"units lj", "dimension 2", "atom_style sphere", "atom_modify map array sort 0 0.0",
                   "boundary p p p", "comm_modify vel yes", "lattice hex " + std::to_string(density),
                   "region box block 0 12 0 7 -0.5 0.5", "create_box 1 box", "create_atoms 1 box",
                   "set type 1 diameter 2.0", "set group all density 1.0",
                   "pair_style gran/hooke 1.0 NULL 0.5 NULL 0.0 0", "pair_coeff * *",
                   "fix integrate all nve/sphere", "fix damp all viscous 0.1", "fix flat all enforce2d",
                   "timestep 0.02", "neighbor 0.3 bin", "neigh_modify every 1 delay 0 check yes",
                   "velocity all create 1e-4 5551 dist gaussian"});
}

double solid_measure(LammpsInstance& lammps, int dim) {
  double total = 0.0;
  for (double r : lammps.gather("radius", 1)) total += jamvib::core::particle_measure(dim, r);
  return total;
}

double box_measure(LammpsInstance& lammps, int dim) {
  double measure = 1.0;
  for (int i = 0; i < dim; ++i) measure *= lammps.box_length(i);
  return measure;
}

struct BoxRecord {
  std::vector<double> time, lx, ly;
};

BoxRecord read_box_record(const std::string& path) {
  BoxRecord record;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double t, x, y;
    if (fields >> t >> x >> y) {
      record.time.push_back(t);
      record.lx.push_back(x);
      record.ly.push_back(y);
    }
  }
  return record;
}

// What a finished run leaves behind, kept after its LAMMPS instance is gone: LAMMPS's
// plugin registry is process-wide and the first instance destroyed unloads every plugin,
// so instances that use the plugin must not overlap in time.
struct Snapshot {
  double box[3];
  std::vector<double> x;
  double phi = 0.0;
};

Snapshot snapshot(LammpsInstance& lammps, const std::string& fix_id = "") {
  Snapshot shot;
  for (int d = 0; d < 3; ++d) shot.box[d] = lammps.box_length(d);
  shot.x = lammps.gather("x", 3);
  if (!fix_id.empty()) shot.phi = lammps.fix_scalar(fix_id);
  return shot;
}

void expect_same_trajectory(const Snapshot& a, const Snapshot& b, int dim, bool bitwise_box, double tolerance) {
  for (int d = 0; d < dim; ++d) {
    if (bitwise_box) {
      EXPECT_EQ(a.box[d], b.box[d]) << "dim " << d;
    } else {
      EXPECT_NEAR(a.box[d], b.box[d], tolerance * a.box[0]) << "dim " << d;
    }
  }
  ASSERT_EQ(a.x.size(), b.x.size());
  double worst = 0.0;
  for (size_t i = 0; i < a.x.size(); ++i) {
    const double length = a.box[i % 3], difference = a.x[i] - b.x[i];  // minimum image: wrapping may differ
    worst = std::max(worst, std::fabs(difference - length * std::round(difference / length)));
  }
  EXPECT_LT(worst, tolerance * a.box[0]);
}

}  // namespace

// Box lengths at every step equal L(t) = L_f + (L_0 - L_f)/2 (1 + cos 2π(t - t0)/T).
TEST(FixDeformCosine, BoxFollowsClosedFormEveryStep) {
  LammpsInstance lammps;
  lammps.load_plugin();
  granular_packing(lammps, 2, true, 0.75, 300);
  const double L0 = lammps.box_length(0);
  const std::string record = jamvib_test::scratch_file("box.txt");
  const double period = 40.0, t0 = 0.3;
  lammps.commands({"run 15",  // the profile starts in the future: the box rests until t0
                   "fix squeeze all deform/cosine 1 scale 0.9 period 40 start 0.3 remap x",
                   "fix record all print 1 \"$(time:%.17g) $(lx:%.17g) $(ly:%.17g)\" file " + record +
                       " screen no",
                   "run 2500", "unfix record"});
  jamvib_test::barrier();
  const CosineProfile profile(0.9, period, t0, 1.0);
  const BoxRecord box = read_box_record(record);
  ASSERT_EQ(box.time.size(), 2501u);  // the setup line and 2500 steps
  for (size_t k = 0; k < box.time.size(); ++k) {
    const double expected = L0 * profile.scale(box.time[k]);
    ASSERT_NEAR(box.lx[k], expected, 1e-12 * L0) << "t = " << box.time[k];
    ASSERT_NEAR(box.ly[k], expected, 1e-12 * L0) << "t = " << box.time[k];
  }
  jamvib_test::remove_scratch(record);
}

// The same trajectory as stock `fix deform ... variable` given L(t) and dL/dt by hand.
TEST(FixDeformCosine, MatchesStockFixDeformVariable) {
  const int steps = 1000;
  const double period = 30.0, scale = 0.92;
  Snapshot ours_end;
  {
    LammpsInstance ours;
    ours.load_plugin();
    granular_packing(ours, 2, true, 0.78, 300);
    ours.commands({"fix squeeze all deform/cosine 1 scale 0.92 period 30 remap x", "run " + std::to_string(steps)});
    ours_end = snapshot(ours);
  }
  LammpsInstance stock;
  granular_packing(stock, 2, true, 0.78, 300);
  const double L0 = stock.box_length(0);
  char buffer[512];
  std::snprintf(buffer, sizeof buffer,
                "variable dL equal \"%.17g*((%.17g + 0.5*(1-%.17g)*(1+cos(2*PI*time/%.17g))) - 1)\"", L0, scale,
                scale, period);
  stock.command(buffer);
  std::snprintf(buffer, sizeof buffer, "variable Ldot equal \"-%.17g*(1-%.17g)*PI/%.17g*sin(2*PI*time/%.17g)\"", L0,
                scale, period, period);
  stock.command(buffer);
  stock.commands({"fix squeeze all deform 1 x variable v_dL v_Ldot y variable v_dL v_Ldot remap x",
                  "run " + std::to_string(steps)});
  EXPECT_LT(std::fabs(ours_end.box[0] - L0), 0.5 * (1 - scale) * L0 * 2.0);  // it did deform
  EXPECT_GT(std::fabs(ours_end.box[0] - L0), 1e-3 * L0);
  expect_same_trajectory(ours_end, snapshot(stock), 2, false, 1e-10);
}

// phi reported by the fix equals Σ particle measure / box measure at φ0, φ_max and the end.
TEST(FixDeformCosine, PackingFractionAtStartMaximumAndEnd) {
  struct Case {
    int dim;
    bool bidisperse;
  };
  for (const Case c : {Case{2, true}, Case{2, false}, Case{3, true}, Case{3, false}}) {
    LammpsInstance lammps;
    lammps.load_plugin();
    granular_packing(lammps, c.dim, c.bidisperse, c.dim == 2 ? 0.5 : 0.3, c.dim == 2 ? 200 : 150);
    const double phi_max = c.dim == 2 ? 0.6 : 0.36;
    lammps.command("fix squeeze all deform/cosine 1 phi " + std::to_string(phi_max) + " period 20");
    const double solid = solid_measure(lammps, c.dim);
    const std::string label = std::to_string(c.dim) + "d " + (c.bidisperse ? "bidisperse" : "monodisperse");
    lammps.command("run 0");
    EXPECT_NEAR(lammps.fix_scalar("squeeze"), solid / box_measure(lammps, c.dim), 1e-12) << label;
    lammps.command("run 500");  // t = 10 = T/2: maximum compression
    EXPECT_NEAR(lammps.fix_scalar("squeeze"), solid / box_measure(lammps, c.dim), 1e-12) << label;
    EXPECT_NEAR(lammps.fix_scalar("squeeze"), phi_max, 1e-12) << label;
    EXPECT_NEAR(lammps.fix_vector("squeeze", 2), 0.0, 1e-12) << label;  // zero rate at the turning point
    lammps.command("run 500");  // t = T: back at φ0
    EXPECT_NEAR(lammps.fix_scalar("squeeze"), solid / box_measure(lammps, c.dim), 1e-12) << label;
    EXPECT_NEAR(lammps.fix_vector("squeeze", 1), 0.0, 1e-12) << label;
  }
}

// Global vector: strain and strain rate agree with the box and the closed form.
TEST(FixDeformCosine, GlobalVectorEntries) {
  LammpsInstance lammps;
  lammps.load_plugin();
  granular_packing(lammps, 2, true, 0.7, 200);
  const double L0 = lammps.box_length(0);
  lammps.commands({"fix squeeze all deform/cosine 1 scale 0.95 period 50", "run 300"});  // t = 6
  const CosineProfile profile(0.95, 50.0, 0.0, 1.0);
  const double lx = lammps.box_length(0), ly = lammps.box_length(1);
  EXPECT_NEAR(lammps.fix_vector("squeeze", 1), 1.0 - lx * ly / (L0 * L0), 1e-14);
  EXPECT_NEAR(lammps.fix_vector("squeeze", 2), profile.volumetric_strain_rate(2, 6.0), 1e-12);
  EXPECT_DOUBLE_EQ(lammps.fix_vector("squeeze", 3), lx);
  EXPECT_DOUBLE_EQ(lammps.fix_vector("squeeze", 4), ly);
  EXPECT_DOUBLE_EQ(lammps.fix_vector("squeeze", 5), lammps.box_length(2));  // z untouched in 2d
  EXPECT_DOUBLE_EQ(lammps.box_length(2), 1.0);
}

// Continuity across runs and restarts. The box is a closed form of absolute time, so it
// must agree bit for bit. Positions cannot: every LAMMPS `run` starts by
// recomputing forces at the positions fix deform just remapped, where a single run
// integrates with the forces from before the remap (stock fix deform behaves the same).
// That kicks velocities by at most Δv = k_n (strain per step)(contact distance 2r) dt/m,
// and viscous damping γ limits the drift it causes to Δv m/γ.
double remap_split_bound(double phi0, double phi_max, double period) {
  const double kn = 1.0, dt = 0.02, radius = 1.0, gamma = 0.1, mass = 4.0 / 3.0 * jamvib::core::pi;  // density 1
  const double s_f = CosineProfile::scale_for_packing_fraction(2, phi0, phi_max);
  const double strain_step = (1.0 - s_f) * jamvib::core::pi / period * dt;
  const double kick = kn * strain_step * 2.0 * radius * dt / mass;
  return kick * mass / gamma;
}

double crystal_phi() { return jamvib::core::pi / (2.0 * std::sqrt(3.0) * 0.99 * 0.99); }

// The crystal squeezed towards phi 0.95 over a period of 25, through the given runs.
Snapshot squeezed_crystal(const std::vector<std::string>& runs) {
  LammpsInstance lammps;
  lammps.load_plugin();
  granular_crystal(lammps);
  lammps.command("fix squeeze all deform/cosine 1 phi 0.95 period 25 start 0 remap x");
  lammps.commands(runs);
  return snapshot(lammps, "squeeze");
}

TEST(FixDeformCosine, ContinuousAcrossRuns) {
  const Snapshot one = squeezed_crystal({"run 800"});
  const Snapshot two = squeezed_crystal({"run 400", "run 400"});
  EXPECT_NEAR(one.phi, 0.95, 0.05);  // 16 of 25 time units in: well into the cycle
  expect_same_trajectory(one, two, 3, true, remap_split_bound(crystal_phi(), 0.95, 25.0) / one.box[0]);
}

// A write_restart / read_restart split continues the profile from the stored origin.
TEST(FixDeformCosine, ContinuousAcrossRestart) {
  const std::string restart = jamvib_test::scratch_file("deform.restart");
  const Snapshot whole = squeezed_crystal({"run 800"});
  squeezed_crystal({"run 400", "write_restart " + restart});
  Snapshot resumed;
  {
    LammpsInstance second;
    second.load_plugin();
    second.commands({"read_restart " + restart, "atom_modify sort 0 0.0", "comm_modify vel yes", "neighbor 0.3 bin",
                     "neigh_modify every 1 delay 0 check yes", "timestep 0.02",
                     "pair_style gran/hooke 1.0 NULL 0.5 NULL 0.0 0", "pair_coeff * *",
                     "fix integrate all nve/sphere", "fix damp all viscous 0.1", "fix flat all enforce2d",
                     // the original command again, start included: the stored origin is used
                     "fix squeeze all deform/cosine 1 phi 0.95 period 25 start 0 remap x", "run 400"});
    resumed = snapshot(second, "squeeze");
  }
  expect_same_trajectory(whole, resumed, 2, true, remap_split_bound(crystal_phi(), 0.95, 25.0) / whole.box[0]);
  EXPECT_NEAR(whole.phi, resumed.phi, 1e-14);
  jamvib_test::remove_scratch(restart);
}

// remap x scales atom positions affinely about the box centre; remap v and none leave
// them alone. No forces and no integrator: positions move only by the remap.
TEST(FixDeformCosine, RemapModesMoveAtomsAsSpecified) {
  for (const std::string remap : {"x", "v", "none"}) {
    LammpsInstance lammps;
    lammps.load_plugin();
    granular_packing(lammps, 2, false, 0.2, 100, "atomic");
    lammps.command("velocity all set 0 0 0");
    const std::vector<double> before = lammps.gather("x", 3);
    const double L0 = lammps.box_length(0), center = 0.5 * L0;
    lammps.commands({"fix squeeze all deform/cosine 1 scale 0.8 period 10 remap " + remap, "run 250"});
    const double s = lammps.box_length(0) / L0;
    EXPECT_NEAR(s, 0.8, 1e-14);
    const std::vector<double> after = lammps.gather("x", 3);
    for (size_t i = 0; i < before.size(); ++i) {
      if (i % 3 == 2) continue;
      const double expected = remap == "x" ? center + s * (before[i] - center) : before[i];
      ASSERT_NEAR(after[i], expected, 1e-12 * L0) << "remap " << remap << ", coordinate " << i;
    }
  }
}

// With remap v, a ghost image across a periodic boundary carries the box edge velocity:
// v_image = v_owner + n·dL/dt for an image shifted by n box lengths.
TEST(FixDeformCosine, RemapVelocityShiftsGhostImages) {
  for (const std::string remap : {"v", "x"}) {
    LammpsInstance lammps;
    lammps.load_plugin();
    granular_packing(lammps, 2, true, 0.7, 300);
    // run 0 re-sends ghosts with this instant's edge velocity; during a run the ghosts
    // keep the half-step velocities of the last communication.
    lammps.commands({"fix squeeze all deform/cosine 1 scale 0.9 period 20 remap " + remap, "run 100", "run 0"});
    auto* atom = lammps.lmp()->atom;
    int checked = 0;
    for (int d = 0; d < 2; ++d) {  // with 2 ranks one direction's images live on the other rank
      const double rate = lammps.lmp()->domain->h_rate[d];
      ASSERT_GT(std::fabs(rate), 1e-3);
      const double L = lammps.box_length(d);
      for (int i = atom->nlocal; i < atom->nlocal + atom->nghost; ++i) {
        const int owner = atom->map(atom->tag[i]);
        if (owner < 0 || owner >= atom->nlocal) continue;
        const double images = std::round((atom->x[i][d] - atom->x[owner][d]) / L);
        if (images == 0.0) continue;
        const double expected = atom->v[owner][d] + (remap == "v" ? images * rate : 0.0);
        ASSERT_NEAR(atom->v[i][d], expected, 1e-12 * std::fabs(rate)) << "remap " << remap << ", dim " << d;
        ++checked;
      }
    }
    EXPECT_GT(checked, 0) << "no periodic ghost image with a local owner";
  }
}

TEST(FixDeformCosine, BadInputIsALammpsErrorNamingTheArgument) {
  auto fresh = [](LammpsInstance& lammps, const std::string& style = "sphere") {
    lammps.load_plugin();
    granular_packing(lammps, 2, true, 0.7, 50, style);
  };
  {
    LammpsInstance lammps;
    fresh(lammps);
    EXPECT_NE(error_of(lammps, "fix s all deform/cosine 1 phi 0.9 period 0").find("period"), std::string::npos);
    EXPECT_NE(error_of(lammps, "fix s all deform/cosine 1 phi -0.9 period 5").find("phi"), std::string::npos);
    EXPECT_NE(error_of(lammps, "fix s all deform/cosine 1 scale 0 period 5").find("scale"), std::string::npos);
    EXPECT_NE(error_of(lammps, "fix s all deform/cosine 1 period 5").find("phi"), std::string::npos);
    EXPECT_NE(error_of(lammps, "fix s all deform/cosine 1 phi 0.9").find("period"), std::string::npos);
    EXPECT_NE(error_of(lammps, "fix s all deform/cosine 1 phi 0.9 period 5 cycles 0").find("cycles"),
              std::string::npos);
    EXPECT_NE(error_of(lammps, "fix s all deform/cosine 1 phi 0.9 period 5 wobble 2").find("wobble"),
              std::string::npos);
    EXPECT_NE(error_of(lammps, "fix s all deform/cosine 1 phi 0.9 period 5 remap q").find("remap"),
              std::string::npos);
  }
  {  // start in the past
    LammpsInstance lammps;
    fresh(lammps);
    lammps.command("run 10");
    lammps.command("fix s all deform/cosine 1 phi 0.9 period 5 start 0");
    EXPECT_NE(error_of(lammps, "run 0").find("start"), std::string::npos);  // checked when the run begins
  }
  {  // a second fix changing the same box dimensions
    LammpsInstance lammps;
    fresh(lammps);
    lammps.commands({"fix s all deform/cosine 1 phi 0.75 period 5", "fix t all deform 1 x scale 1.1"});
    const std::string message = error_of(lammps, "run 1");
    EXPECT_NE(message.find("multiple fixes change box parameter x"), std::string::npos) << message;
  }
  {  // packing fraction needs radii
    LammpsInstance lammps;
    fresh(lammps, "atomic");
    EXPECT_NE(error_of(lammps, "fix s all deform/cosine 1 phi 0.9 period 5").find("radii"), std::string::npos);
  }
  {  // non-periodic dimension
    LammpsInstance lammps;
    lammps.load_plugin();
    lammps.commands({"units lj", "dimension 2", "atom_style sphere", "boundary p f p",
                     "region box block 0 10 0 10 -0.5 0.5", "create_box 1 box"});
    EXPECT_NE(error_of(lammps, "fix s all deform/cosine 1 scale 0.9 period 5").find("periodic"), std::string::npos);
  }
  {  // triclinic box
    LammpsInstance lammps;
    lammps.load_plugin();
    lammps.commands({"units lj", "dimension 2", "atom_style sphere", "boundary p p p",
                     "region box prism 0 10 0 10 -0.5 0.5 1 0 0", "create_box 1 box"});
    EXPECT_NE(error_of(lammps, "fix s all deform/cosine 1 scale 0.9 period 5").find("triclinic"),
              std::string::npos);
  }
}

// Impossible or non-finite numbers are refused when the fix is defined, each with a LAMMPS
// error naming the keyword (and, for a number as typed, the value): a packing fraction
// outside (0, 1) — 1 bounds every packing of non-overlapping particles whatever their
// sizes —, a scale, period or cycles outside (0, inf), anything non-finite ('inf', 'nan',
// 1e400 beyond a double), and combinations whose box length, edge rate or end time a
// double cannot hold.
TEST(FixDeformCosine, ImpossibleOrNonFiniteNumbersAreErrorsNamingTheKeyword) {
  struct Case {
    std::string arguments, keyword, value;  // value: as it must be quoted ("" to skip)
  };
  const std::vector<Case> cases = {
      {"1 phi 1e308 period 5", "phi", "1e308"},
      {"1 phi 1.5 period 5", "phi", "1.5"},
      {"1 phi 1 period 5", "phi", "1"},
      {"1 phi 0 period 5", "phi", "0"},
      {"1 phi inf period 5", "phi", "inf"},
      {"1 phi nan period 5", "phi", "nan"},
      {"1 phi 1e400 period 5", "phi", "1e400"},
      {"1 scale 0 period 5", "scale", "0"},
      {"1 scale -0.9 period 5", "scale", "-0.9"},
      {"1 scale inf period 5", "scale", "inf"},
      {"1 scale 1e400 period 5", "scale", "1e400"},
      {"1 scale 1e308 period 5", "scale", ""},  // L_f = L_0 × 1e308 overflows
      {"1 phi 0.9 period 0", "period", "0"},
      {"1 phi 0.9 period -5", "period", "-5"},
      {"1 phi 0.9 period inf", "period", "inf"},
      {"1 phi 0.9 period 1e400", "period", "1e400"},
      {"1 scale 1e10 period 1e-300", "period", ""},  // edge rate L_0 × 1e10 π / 1e-300 overflows
      {"1 phi 0.9 period 5 cycles 0", "cycles", "0"},
      {"1 phi 0.9 period 5 cycles -1", "cycles", "-1"},
      {"1 phi 0.9 period 5 cycles nan", "cycles", "nan"},
      {"1 phi 0.9 period 5 cycles 1e400", "cycles", "1e400"},
      {"1 phi 0.9 period 1e300 cycles 1e300", "cycles", ""},  // the end time overflows
      {"1 phi 0.9 period 5 start inf", "start", "inf"},
      {"1 phi 0.9 period 5 start -1e400", "start", "-1e400"},
      {"1 phi 0.9 period 5 start nan", "start", "nan"},
      {"99999999999 phi 0.9 period 5", "N (the box update interval)", ""},
      {"0 phi 0.9 period 5", "N (the box update interval)", ""},
  };
  LammpsInstance lammps;
  lammps.load_plugin();
  granular_packing(lammps, 2, true, 0.7, 50);
  for (const Case& c : cases) {
    const std::string message = error_of(lammps, "fix s all deform/cosine " + c.arguments);
    EXPECT_NE(message.find("Fix deform/cosine"), std::string::npos) << c.arguments << ": " << message;
    EXPECT_NE(message.find(c.keyword), std::string::npos) << c.arguments << ": " << message;
    if (!c.value.empty()) {
      EXPECT_NE(message.find("'" + c.value + "'"), std::string::npos) << message;
    }
  }
  // The messages give the range allowed.
  EXPECT_NE(error_of(lammps, "fix s all deform/cosine 1 phi 1.5 period 5").find("(0, 1)"), std::string::npos);
  EXPECT_NE(error_of(lammps, "fix s all deform/cosine 1 period inf phi 0.9").find("(0, inf)"), std::string::npos);
  // Just inside the bounds is accepted: the fix is defined.
  for (const std::string arguments : {"1 phi 0.999 period 50", "1 scale 0.85 period 50", "1 scale 1e3 period 50"}) {
    EXPECT_EQ(error_of(lammps, "fix s all deform/cosine " + arguments), "") << arguments;
    lammps.command("unfix s");
  }
}

// A phi below phi0 is documented, not refused: the first half period is an expansion to
// phi at t0 + T/2, so the box grows by (phi0/phi)^(1/d), and back. The log says so.
TEST(FixDeformCosine, PhiBelowPhi0ExpandsFirst) {
  const std::string log = jamvib_test::scratch_file("expand.log");
  double L0 = 0.0, phi0 = 0.0, half = 0.0, phi_half = 0.0, end = 0.0;
  {
    LammpsInstance lammps(log);
    lammps.load_plugin();
    granular_packing(lammps, 2, true, 0.5, 200);
    L0 = lammps.box_length(0);
    phi0 = solid_measure(lammps, 2) / box_measure(lammps, 2);  // 0.5 up to the box length's digits
    lammps.commands({"fix grow all deform/cosine 1 phi 0.25 period 20", "run 500"});  // t = T/2
    half = lammps.box_length(0);
    phi_half = lammps.fix_scalar("grow");
    lammps.command("run 500");
    end = lammps.box_length(0);
  }
  EXPECT_NEAR(half, L0 * std::sqrt(phi0 / 0.25), 1e-12 * L0);
  EXPECT_NEAR(phi_half, 0.25, 1e-12);
  EXPECT_NEAR(end, L0, 1e-12 * L0);
  jamvib_test::barrier();
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("the first half of the period is an expansion"), std::string::npos);
  jamvib_test::remove_scratch(log);
}

// After read_restart, L0 is the stored one: a scale the box at hand can take may overflow
// the stored, larger L0 (the restart was written at the end of a compression to half the
// length), an error at the first run.
TEST(FixDeformCosine, RestoredOriginIsCheckedAgainstTheTarget) {
  const std::string restart = jamvib_test::scratch_file("squeezed.restart");
  double L0 = 0.0, now = 0.0;
  {
    LammpsInstance lammps;
    lammps.load_plugin();
    granular_packing(lammps, 2, true, 0.2, 100);
    L0 = lammps.box_length(0);
    lammps.commands({"fix s all deform/cosine 1 scale 0.5 period 40 cycles 0.5", "run 1000",
                     "write_restart " + restart});
    now = lammps.box_length(0);
  }
  ASSERT_NEAR(now, 0.5 * L0, 1e-12 * L0);
  // A scale that takes the box at hand to 90% of the largest double, and L0 beyond it.
  char scale[64];
  std::snprintf(scale, sizeof scale, "%.6g", 0.9 * std::numeric_limits<double>::max() / now);
  ASSERT_FALSE(std::isfinite(L0 * std::strtod(scale, nullptr)));
  jamvib_test::barrier();
  {
    LammpsInstance second;
    second.load_plugin();
    second.commands({"read_restart " + restart, "comm_modify vel yes", "neighbor 0.3 bin",
                     "pair_style gran/hooke 1.0 NULL 0.5 NULL 0.0 0", "pair_coeff * *", "timestep 0.02"});
    EXPECT_EQ(error_of(second, std::string("fix s all deform/cosine 1 scale ") + scale + " period 1e300"), "");
    const std::string message = error_of(second, "run 0");
    EXPECT_NE(message.find("scale"), std::string::npos) << message;
    EXPECT_NE(message.find("cannot hold"), std::string::npos) << message;
  }
  jamvib_test::remove_scratch(restart);
}

// A strain step per box update too large for the neighbour skin gets a warning.
TEST(FixDeformCosine, WarnsAboutHugeStrainSteps) {
  const std::string log = jamvib_test::scratch_file("warn.log");
  {
    LammpsInstance lammps(log);
    lammps.load_plugin();
    granular_packing(lammps, 2, true, 0.5, 100);
    lammps.commands({"fix s all deform/cosine 1 scale 0.5 period 0.5", "run 0"});
  }
  jamvib_test::barrier();
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("WARNING: Fix deform/cosine: one box update"), std::string::npos);
  jamvib_test::remove_scratch(log);
}
