// compute nonaffine/atom: zero for affine maps, closed forms for a displaced atom, equal
// to stock fix nonaffine/displacement where their definitions meet, file references
// under rerun, restarts; on 1 and 2 MPI ranks.
#include <gtest/gtest.h>

#include "atom.h"
#include "domain.h"
#include "lammps.h"
#include "library.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "lammps_fixture.h"

using jamvib_test::error_of;
using jamvib_test::LammpsInstance;

namespace {


int columns_for(int dim) { return 1 + dim * dim + 5; }  // χ, F, tr, dev, neighbours, valid, lost

// A perturbed lattice (hex in 2d, fcc in 3d) with nearest-neighbour distance ~2, periodic.
void lattice(LammpsInstance& lammps, int dim, double jitter = 0.05) {
  const double a = 2.0;
  const double density = dim == 2 ? 2.0 / (std::sqrt(3.0) * a * a) : 4.0 / std::pow(a * std::sqrt(2.0), 3);
  lammps.commands({"units lj", "dimension " + std::to_string(dim), "atom_style sphere", "atom_modify map array",
                   "boundary p p p", "lattice " + std::string(dim == 2 ? "hex " : "fcc ") + std::to_string(density),
                   std::string("region box block 0 6 0 6 ") + (dim == 2 ? "-0.5 0.5" : "0 4"), "create_box 2 box",
                   "create_atoms 1 box", "set type 1 diameter 2.0", "set group all density 1.0",
                   "pair_style zero 3.2", "pair_coeff * *", "neighbor 0.3 bin", "comm_modify cutoff 5.0"});
  if (jitter > 0)
    lammps.command("displace_atoms all random " + std::to_string(jitter) + " " + std::to_string(jitter) + " " +
                   (dim == 2 ? "0" : std::to_string(jitter)) + " 8123 units box");
}

// Atoms 1 and 2 at (1, 1[, 1]) and (2, 2[, 2]) in a periodic box of side 10.
void two_atoms(LammpsInstance& lammps, int dim) {
  const bool three = dim == 3;
  lammps.commands({"units lj", "dimension " + std::to_string(dim), "atom_style sphere", "atom_modify map array",
                   "boundary p p p", std::string("region box block 0 10 0 10 ") + (three ? "0 10" : "-0.5 0.5"),
                   "create_box 1 box", std::string("create_atoms 1 single 1 1 ") + (three ? "1" : "0"),
                   std::string("create_atoms 1 single 2 2 ") + (three ? "2" : "0"), "pair_style zero 3.0",
                   "pair_coeff * *"});
}

double max_column(const std::vector<double>& values, int columns, int column) {
  double worst = 0.0;
  for (size_t i = column; i < values.size(); i += columns) worst = std::max(worst, std::fabs(values[i]));
  return worst;
}

}  // namespace

// Affine maps across periodic boundaries: compression, pure shear, simple shear
// (triclinic), and the box driven by fix deform/cosine. χ ≤ 1e-20 × (displacement)².
TEST(ComputeNonaffine, AffineMapsGiveZero) {
  struct Case {
    int dim;
    std::vector<std::string> map;
    double strain;
  };
  const std::vector<Case> cases = {
      {2, {"change_box all x scale 0.97 y scale 0.97 remap"}, 0.03},
      {2, {"change_box all x scale 1.03 y scale 0.970873786 remap"}, 0.03},
      {2, {"change_box all triclinic", "change_box all xy final 0.4 remap"}, 0.04},
      {3, {"change_box all x scale 0.98 y scale 0.97 z scale 1.02 remap"}, 0.03},
      {3, {"change_box all triclinic", "change_box all xz final 0.3 yz final -0.2 remap"}, 0.05},
      {2, {"plugin load " JAMVIB_PLUGIN_FILE, "fix squeeze all deform/cosine 1 scale 0.95 period 10 remap x",
           "timestep 0.01", "run 300"}, 0.05},
  };
  for (const Case& c : cases) {
    LammpsInstance lammps;
    lammps.load_plugin();
    lattice(lammps, c.dim);
    lammps.command("compute na all nonaffine/atom cutoff 2.5 reference now");
    lammps.commands(c.map);
    lammps.command("run 0");
    const int columns = columns_for(c.dim);
    const std::vector<double> values = lammps.per_atom("c_na", columns);
    const double scale = std::pow(c.strain * 2.5, 2);  // largest neighbour displacement, squared
    EXPECT_LE(max_column(values, columns, 0), 1e-20 * scale) << c.map.back();
    EXPECT_EQ(lammps.compute_vector("na", 4), 0.0) << "no invalid neighbourhoods";
    for (size_t i = columns - 2; i < values.size(); i += columns) ASSERT_EQ(values[i], 1.0);  // valid
    double gradient = 0.0;
    for (int column = 1; column <= c.dim * c.dim; ++column) gradient = std::max(gradient, max_column(values, columns, column));
    EXPECT_GT(gradient, 1e-3) << "the fitted gradient saw the map";
  }
}

// Perfect triangular lattice (a = 2), one atom moved by u: χ = 6|u|² for it and
// |u|²(1 − 2/6) for each of its 6 neighbours (closed forms of the fit, see core tests).
TEST(ComputeNonaffine, SingleDisplacedAtomClosedForm) {
  LammpsInstance lammps;
  lammps.load_plugin();
  lattice(lammps, 2, 0.0);
  lammps.commands({"compute na all nonaffine/atom cutoff 2.5 reference now", "group one id 37",
                   "displace_atoms one move 0.03 -0.02 0 units box", "run 0"});
  const int columns = columns_for(2);
  const std::vector<double> values = lammps.per_atom("c_na", columns);
  const std::vector<double> x = lammps.gather("x", 3);
  const double u2 = 0.03 * 0.03 + 0.02 * 0.02;
  const double L[2] = {lammps.box_length(0), lammps.box_length(1)};
  int neighbours = 0;
  for (size_t i = 0; i < values.size() / columns; ++i) {
    double d[2];
    for (int k = 0; k < 2; ++k) {
      d[k] = x[3 * i + k] - x[3 * 36 + k];
      d[k] -= L[k] * std::round(d[k] / L[k]);
    }
    const double distance = std::hypot(d[0], d[1]);
    const double chi = values[i * columns];
    if (i == 36) {
      EXPECT_NEAR(chi, 6.0 * u2, 1e-14);
    } else if (distance < 2.5) {
      EXPECT_NEAR(chi, u2 * (1.0 - 2.0 / 6.0), 1e-14);
      ++neighbours;
    } else {
      EXPECT_NEAR(chi, 0.0, 1e-24);
    }
  }
  EXPECT_EQ(neighbours, 6);
  EXPECT_NEAR(lammps.compute_vector("na", 0), 6.0 * u2 + 6.0 * u2 * (2.0 / 3.0), 1e-13);
}

// Where the definitions meet — neighbours in the current configuration within the same
// cutoff, normalised by the neighbour count — √χ is stock's d2min column.
TEST(ComputeNonaffine, MatchesStockFixNonaffineDisplacement) {
  LammpsInstance lammps;
  if (!lammps.has_style("fix", "nonaffine/displacement"))
    GTEST_SKIP() << "this LAMMPS has no stock fix nonaffine/displacement (EXTRA-FIX, 2024 on) to compare with";
  lammps.load_plugin();
  lattice(lammps, 2);
  lammps.commands({"compute na all nonaffine/atom cutoff 2.5 reference now neighbors current normalize yes",
                   "fix stock all nonaffine/displacement 1 d2min custom 2.5 fixed 0",
                   // stock saves its reference in the post_force of step 0 (also at a run setup on
                   // step 0) and computes in post_force: move on from step 0 before displacing.
                   "run 1", "displace_atoms all random 0.04 0.04 0 991 units box", "run 1"});
  const int columns = columns_for(2);
  // Column 1 is sqrt(D2min) in every release (3 columns until 2025, 9 in 4Jul2026).
  const int stock_columns = lammps.fix_per_atom_columns("stock");
  const std::vector<double> ours = lammps.per_atom("c_na", columns),
                            stock = lammps.per_atom("f_stock", stock_columns);
  double moved = 0.0;
  for (size_t i = 0; i < stock.size() / stock_columns; ++i) {
    EXPECT_NEAR(std::sqrt(ours[i * columns]), stock[stock_columns * i], 1e-10) << "atom " << i + 1;
    moved = std::max(moved, stock[stock_columns * i]);
  }
  EXPECT_GT(moved, 1e-3);
}

// A reference read from a dump (the φ_max frame of the paper, "in the future" of the
// compression branch) under rerun gives what `reference now` gives live at that frame.
TEST(ComputeNonaffine, FileReferenceUnderRerunEqualsLiveReference) {
  const std::string reference = jamvib_test::scratch_file("reference.dump");
  const std::string frames = jamvib_test::scratch_file("frames.dump");
  std::vector<double> live;
  {
    LammpsInstance lammps;
    lammps.load_plugin();
    lattice(lammps, 2);
    lammps.commands({"write_dump all custom " + reference + " id type x y modify format float %.17g",
                     "compute na all nonaffine/atom radius 1.2 reference now",
                     "displace_atoms all random 0.05 0.05 0 17 units box",
                     "change_box all x scale 1.02 y scale 1.02 remap",
                     "write_dump all custom " + frames + " id type x y modify format float %.17g", "run 0"});
    live = lammps.per_atom("c_na", columns_for(2));
  }
  jamvib_test::barrier();
  LammpsInstance replay;
  replay.load_plugin();
  lattice(replay, 2, 0.0);
  replay.commands({"compute na all nonaffine/atom radius 1.2 reference file " + reference,
                   "rerun " + frames + " dump x y box yes"});
  const std::vector<double> replayed = replay.per_atom("c_na", columns_for(2));
  ASSERT_EQ(replayed.size(), live.size());
  for (size_t i = 0; i < live.size(); ++i) EXPECT_NEAR(replayed[i], live[i], 1e-12 * (1 + std::fabs(live[i])));
  jamvib_test::remove_scratch(reference);
  jamvib_test::remove_scratch(frames);
}

// reference update N: the reference is refreshed at the first invocation on or after each
// multiple of N, after χ was computed against the previous one.
TEST(ComputeNonaffine, UpdatedReferenceFollowsTheConfiguration) {
  LammpsInstance lammps;
  lammps.load_plugin();
  lattice(lammps, 2);
  lammps.commands({"compute na all nonaffine/atom cutoff 2.5 reference update 5", "thermo_style custom step c_na[1]",
                   "thermo 5", "displace_atoms all random 0.04 0.04 0 77 units box", "run 5"});
  EXPECT_GT(lammps.compute_vector("na", 0), 1e-4);  // step 5: against the step-0 reference
  lammps.command("run 5");                   // step 10: against the displaced step-5 one
  EXPECT_NEAR(lammps.compute_vector("na", 0), 0.0, 1e-24);
}

// Under rerun the neighbour list is set up once: frames whose box keeps growing must
// still find every reference neighbour (none invalid), and atoms created after a stored
// reference are an error, not garbage.
TEST(ComputeNonaffine, GrowingBoxUnderRerunAndAtomsWithoutReference) {
  const std::string reference = jamvib_test::scratch_file("grow-ref.dump");
  const std::string frames = jamvib_test::scratch_file("grow-frames.dump");
  {
    LammpsInstance lammps;
    lammps.load_plugin();
    lattice(lammps, 2);
    lammps.commands({"write_dump all custom " + reference + " id type x y modify format float %.17g",
                     "change_box all x scale 1.05 y scale 1.05 remap",
                     "write_dump all custom " + frames + " id type x y modify format float %.17g",
                     "change_box all x scale 1.15 y scale 1.15 remap",
                     "write_dump all custom " + frames + " id type x y modify append yes format float %.17g"});
  }
  jamvib_test::barrier();
  {
    LammpsInstance replay;
    replay.load_plugin();
    lattice(replay, 2, 0.0);
    replay.commands({"compute na all nonaffine/atom radius 1.2 reference file " + reference,
                     "thermo_style custom step c_na[5]", "rerun " + frames + " dump x y box yes"});
    EXPECT_EQ(replay.compute_vector("na", 4), 0.0);  // the last, most stretched frame
    EXPECT_LE(replay.compute_vector("na", 0), 1e-20);  // an affine stretch
  }
  {
    LammpsInstance lammps;
    lammps.load_plugin();
    lattice(lammps, 2);
    lammps.commands({"compute na all nonaffine/atom cutoff 2.5 reference now", "create_atoms 1 single 0.5 0.5 0",
                     "thermo_style custom step c_na[1]"});
    EXPECT_NE(error_of(lammps, "run 0").find("added after the reference"), std::string::npos);
  }
  jamvib_test::remove_scratch(reference);
  jamvib_test::remove_scratch(frames);
}

// The stored reference survives write_restart / read_restart.
TEST(ComputeNonaffine, StoredReferenceSurvivesRestart) {
  const std::string restart = jamvib_test::scratch_file("nonaffine.restart");
  std::vector<double> expected;
  {
    LammpsInstance lammps;
    lammps.load_plugin();
    lattice(lammps, 2);
    lammps.commands({"compute na all nonaffine/atom cutoff 2.5 reference now", "run 0",
                     "displace_atoms all random 0.04 0.04 0 5 units box", "write_restart " + restart, "run 0"});
    expected = lammps.per_atom("c_na", columns_for(2));
  }
  jamvib_test::barrier();
  LammpsInstance resumed;
  resumed.load_plugin();
  resumed.commands({"read_restart " + restart, "pair_style zero 3.2", "pair_coeff * *", "comm_modify cutoff 5.0",
                    "compute na all nonaffine/atom cutoff 2.5 reference now", "run 0"});
  const std::vector<double> values = resumed.per_atom("c_na", columns_for(2));
  double chi = 0.0;
  for (size_t i = 0; i < values.size(); ++i) EXPECT_NEAR(values[i], expected[i], 1e-12 * (1 + std::fabs(expected[i])));
  for (size_t i = 0; i < values.size(); i += columns_for(2)) chi += values[i];
  EXPECT_GT(chi, 0.0);  // the restored reference predates the displacement
  jamvib_test::remove_scratch(restart);
}

// FixStoreAtom leaves the row a created atom takes as it was: after delete_atoms it can
// still hold the deleted atom's reference and id, and create_atoms hands the largest id out
// again (after `reset_atoms id` too). A created atom has no reference whatever its id:
// under `reference update` it is invalid until the next update (one warning) and then
// gets χ; under `reference now` it is an error. Every other atom has not moved since the
// reference: χ = 0 and valid.
TEST(ComputeNonaffine, CreatedAtomReusingADeletedAtomsIdHasNoReference) {
  const std::string log = jamvib_test::scratch_file("reused-id.log");
  const int columns = columns_for(2), valid = columns - 2;
  for (const bool renumber : {false, true}) {
    const std::string label = renumber ? "delete_atoms, reset_atoms id, create_atoms" : "delete_atoms, create_atoms";
    std::vector<double> before, after;
    double invalid = -1.0;
    int natoms = 0;
    {
      LammpsInstance lammps(log);
      lammps.load_plugin();
      lattice(lammps, 2, 0.0);  // no displace_atoms, no run: atoms keep their creation order
      natoms = static_cast<int>(lammps_get_natoms(lammps.lmp()));
      // The atom with the largest id was created last: it holds the last row on its rank,
      // the row an atom created there takes. Without renumbering it is the one deleted, and
      // the created atom gets its id back. With renumbering the first atom of that rank is
      // deleted and the last atom moves into its row (a copy: the last row keeps its
      // reference and id); reset_atoms id then leaves the largest id free again. The new
      // atom goes near where the last row's reference is, so that a stale reference would
      // give it a full neighbourhood and χ > 0 instead of lost neighbours.
      auto* atom = lammps.lmp()->atom;
      auto* domain = lammps.lmp()->domain;
      double chosen[3] = {-1.0, 0.0, 0.0};  // victim id, the new atom's x and y
      const int last = atom->map(natoms);
      if (last >= 0 && last < atom->nlocal) {
        EXPECT_EQ(last, atom->nlocal - 1) << "atom " << natoms << " holds the last row";
        chosen[0] = static_cast<double>(atom->tag[renumber ? 0 : last]);
        // 30% of the way to the centre of the subdomain: another place, on the same rank.
        for (int d = 0; d < 2; ++d)
          chosen[1 + d] = atom->x[last][d] + 0.3 * (0.5 * (domain->sublo[d] + domain->subhi[d]) - atom->x[last][d]);
      }
      int owner = chosen[0] > 0.0 ? jamvib_test::mpi_rank() : -1, root = -1;
      MPI_Allreduce(&owner, &root, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
      MPI_Bcast(chosen, 3, MPI_DOUBLE, root, MPI_COMM_WORLD);
      const int victim = static_cast<int>(chosen[0]);
      char position[128];
      std::snprintf(position, sizeof position, "%.17g %.17g 0", chosen[1], chosen[2]);
      lammps.commands({"compute na all nonaffine/atom cutoff 2.5 reference update 100",
                       "thermo_style custom step c_na[5]", "thermo 100", "group victim id " + std::to_string(victim),
                       "delete_atoms group victim compress no"});
      // reset_atoms id is called reset_atom_ids before 2022 (29Sep2021).
      if (renumber) lammps.command(lammps.has_style("command", "reset_atoms") ? "reset_atoms id" : "reset_atom_ids");
      lammps.commands({"create_atoms 1 single " + std::string(position) + " units box", "run 0"});
      ASSERT_EQ(lammps_get_natoms(lammps.lmp()), natoms);
      before = lammps.per_atom("c_na", columns);
      invalid = lammps.compute_vector("na", 4);
      lammps.commands({"run 100", "run 0"});  // the update at step 100 gives the new atom a reference
      after = lammps.per_atom("c_na", columns);
    }
    jamvib_test::barrier();
    const int created = natoms - 1;  // index of the created atom: it has the largest id again
    EXPECT_EQ(before[created * columns + valid], 0.0) << label << ": no reference, so no χ";
    EXPECT_EQ(before[created * columns], 0.0) << label;
    // Nor is it anyone's neighbour: an atom with a reference has χ = 0.
    for (int i = 0; i < created; ++i) {
      if (before[i * columns + valid] != 1.0) continue;
      EXPECT_LE(before[i * columns], 1e-20) << label << ", atom " << i + 1;
    }
    if (!renumber) {  // renumbered atoms have no reference either
      EXPECT_EQ(invalid, 1.0) << label;
      for (int i = 0; i < created; ++i) EXPECT_EQ(before[i * columns + valid], 1.0) << label << ", atom " << i + 1;
    } else {
      EXPECT_GE(invalid, 2.0) << label << ": the atom moved into the deleted one's row is renumbered";
    }
    for (int i = 0; i < natoms; ++i) {
      EXPECT_EQ(after[i * columns + valid], 1.0) << label << " and a reference update, atom " << i + 1;
      EXPECT_LE(after[i * columns], 1e-20) << label << " and a reference update, atom " << i + 1;
    }
    if (jamvib_test::mpi_rank() == 0) {
      std::ifstream in(log);
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      EXPECT_NE(text.find("have no reference yet"), std::string::npos) << label;
    }
    jamvib_test::barrier();
  }
  {  // reference now: a replaced atom is an error, not a χ against the deleted atom
    LammpsInstance lammps;
    lammps.load_plugin();
    lattice(lammps, 2, 0.0);
    const int natoms = static_cast<int>(lammps_get_natoms(lammps.lmp()));
    const std::vector<double> x = lammps.gather("x", 3);
    char position[128];  // next to the last atom created, in the top right corner: on its rank
    std::snprintf(position, sizeof position, "%.17g %.17g 0", x[3 * (natoms - 1)] - 0.5, x[3 * (natoms - 1) + 1] - 0.5);
    lammps.commands({"compute na all nonaffine/atom cutoff 2.5 reference now", "thermo_style custom step c_na[1]",
                     "group victim id " + std::to_string(natoms), "delete_atoms group victim compress no",
                     "create_atoms 1 single " + std::string(position) + " units box"});
    const std::string message = error_of(lammps, "run 0");
    EXPECT_NE(message.find("replaced"), std::string::npos) << message;
  }
  jamvib_test::remove_scratch(log);
}

TEST(ComputeNonaffine, BadInputIsALammpsErrorNamingWhat) {
  const std::string wrong = jamvib_test::scratch_file("wrong.dump");
  {
    LammpsInstance lammps;
    lammps.load_plugin();
    lattice(lammps, 2);
    EXPECT_NE(error_of(lammps, "compute c all nonaffine/atom cutoff 2.5 reference file /nonexistent/ref.dump")
                  .find("cannot open"),
              std::string::npos);
    EXPECT_NE(error_of(lammps, "compute c all nonaffine/atom cutoff 0 reference now").find("cutoff"),
              std::string::npos);
    EXPECT_NE(error_of(lammps, "compute c all nonaffine/atom sphere reference now").find("neighbourhood"),
              std::string::npos);
    EXPECT_NE(error_of(lammps, "compute c all nonaffine/atom cutoff 2.5").find("reference"), std::string::npos);
    EXPECT_NE(error_of(lammps, "compute c all nonaffine/atom cutoff 2.5 reference later").find("reference"),
              std::string::npos);
    EXPECT_NE(error_of(lammps, "compute c all nonaffine/atom cutoff 2.5 reference now zmin 1").find("zmin"),
              std::string::npos);
    lammps.command("compute big all nonaffine/atom cutoff 9.0 reference now");
    EXPECT_NE(error_of(lammps, "run 0").find("half the box length"), std::string::npos);
    lammps.command("uncompute big");
    lammps.command("compute far all nonaffine/atom cutoff 5.5 reference now neighbors current");
    EXPECT_NE(error_of(lammps, "run 0").find("comm_modify cutoff"), std::string::npos);
    lammps.command("uncompute far");
    // A reference with fewer atoms, and one with an id the system lacks.
    lammps.command("group some id 1:50");
    lammps.command("write_dump some custom " + wrong + " id type x y");
    EXPECT_NE(error_of(lammps, "compute c all nonaffine/atom cutoff 2.5 reference file " + wrong).find("atoms"),
              std::string::npos);
  }
  jamvib_test::barrier();
  if (jamvib_test::mpi_rank() == 0) {
    std::ofstream out(wrong);
    out << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n"
           "ITEM: ATOMS id type x y\n1 1 1.0 1.0\n9 1 2.0 2.0\n";
  }
  jamvib_test::barrier();
  {
    LammpsInstance lammps;
    lammps.load_plugin();
    two_atoms(lammps, 3);
    EXPECT_NE(error_of(lammps, "compute c all nonaffine/atom cutoff 2.5 reference file " + wrong).find("no z column"),
              std::string::npos);
  }
  {  // the same two-atom file against a 2d system whose second atom has id 2, not 9
    LammpsInstance lammps;
    lammps.load_plugin();
    two_atoms(lammps, 2);
    EXPECT_NE(error_of(lammps, "compute c all nonaffine/atom cutoff 2.5 reference file " + wrong).find("absent"),
              std::string::npos);
  }
  jamvib_test::remove_scratch(wrong);
}
