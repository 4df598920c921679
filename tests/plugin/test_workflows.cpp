// The plugin styles in ordinary LAMMPS workflows, each on the input that once broke it:
// values at the output steps of a deforming run equal rerun's on the same dumps;
// reference neighbours of χ are found or counted lost, never dropped; nonaffine/atom
// works on a first run with the pair style's ghost cutoff; gzip references; internal
// fixes removed by the user; errors that name their real cause. On 1 and 2 MPI ranks.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "atom.h"
#include "lammps.h"
#include "lammps_fixture.h"

using jamvib_test::error_of;
using jamvib_test::LammpsInstance;

namespace {

constexpr int kOrderColumns = 5;   // contactorder/atom: Q6, Z, Q6 same, Q6 other, rattler
constexpr int kChi2d = 10;         // nonaffine/atom in 2d: χ, F (4), tr, dev, neighbours, valid, lost
constexpr int kChi3d = 15;         // ... in 3d: χ, F (9), tr, dev, neighbours, valid, lost

// 200 bidisperse spheres (diameters 1.4 and 1) at random in a periodic cube of side 8,
// centres at least 1.2 (large) and 1.0 (small) from every earlier centre, pair granular
// hooke, newton on: the scene the deforming-run defect was found on. The positions come
// from the test's own generator, the same in every LAMMPS release (create_atoms random
// has no overlap keyword before 2022, and its sequence is the release's).
std::vector<std::string> granular_spheres() {
  std::vector<std::string> commands = {"units lj", "dimension 3", "atom_style sphere", "atom_modify map array",
                                       "boundary p p p", "newton on", "comm_modify vel yes",
                                       "region box block 0 8 0 8 0 8", "create_box 2 box"};
  std::mt19937_64 random(4821);
  std::uniform_real_distribution<double> coordinate(0.0, 8.0);
  std::vector<std::array<double, 3>> centres;
  for (int type : {1, 2}) {
    const double overlap = type == 1 ? 1.2 : 1.0;
    for (int placed = 0; placed < 100;) {
      const std::array<double, 3> x = {coordinate(random), coordinate(random), coordinate(random)};
      bool clear = true;
      for (const auto& y : centres) {
        double squared = 0.0;
        for (int d = 0; d < 3; ++d) {
          const double delta = x[d] - y[d] - 8.0 * std::round((x[d] - y[d]) / 8.0);
          squared += delta * delta;
        }
        clear = clear && squared >= overlap * overlap;
      }
      if (!clear) continue;
      centres.push_back(x);
      char command[160];
      std::snprintf(command, sizeof command, "create_atoms %d single %.17g %.17g %.17g units box", type, x[0], x[1], x[2]);
      commands.emplace_back(command);
      ++placed;
    }
  }
  commands.insert(commands.end(), {"set type 1 diameter 1.4", "set type 2 diameter 1.0", "set group all density 1.0"});
  return commands;
}
const std::vector<std::string> kGranularPair = {
    "pair_style granular", "pair_coeff * * hooke 500.0 0.5 tangential linear_nohistory 1.0 0.0", "neighbor 0.3 bin"};

double relative_gap(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0.0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
    worst = std::max(worst, std::fabs(a[i] - b[i]) / (1.0 + std::fabs(b[i])));
  return a.size() == b.size() ? worst : INFINITY;
}

std::vector<double> vector_of(const LammpsInstance& lammps, const std::string& id, int size) {
  std::vector<double> values(size);
  for (int k = 0; k < size; ++k) values[k] = lammps.compute_vector(id, k);
  return values;
}

struct Snapshot {
  std::vector<double> order, order_atoms, chi, chi_atoms;
};

Snapshot snapshot(const LammpsInstance& lammps, int chi_columns) {
  return {vector_of(lammps, "co", 14), lammps.per_atom("c_co", kOrderColumns), vector_of(lammps, "na", 6),
          lammps.per_atom("c_na", chi_columns)};
}

// The error of the first `run 0` after `setup` and the compute definition `compute`.
template <typename Setup>
std::string first_run_error(Setup&& setup, const std::string& compute) {
  LammpsInstance lammps;
  lammps.load_plugin();
  setup(lammps);
  lammps.command(compute);
  return error_of(lammps, "run 0");
}

bool log_contains(const std::string& path, const std::string& text) {
  std::ifstream in(path);
  std::stringstream all;
  all << in.rdbuf();
  return all.str().find(text) != std::string::npos;
}

}  // namespace

// Defect 1: fix deform/cosine remaps the box and the owned atoms at end_of_step, after the
// step's communication. Every output step of the run must give what rerun gives on the
// dump written there: contact numbers, Q6, rattlers, the pair count (an integer on any
// number of ranks) and χ with its lost-neighbour count.
TEST(Workflows, DeformingRunEqualsRerunAtEveryOutputStep) {
  const std::string data = jamvib_test::scratch_file("deform-start.data");
  const std::string reference = jamvib_test::scratch_file("deform-ref.dump");
  const std::string frames = jamvib_test::scratch_file("deform-frames.dump");
  const int outputs = 6, every = 300;
  std::vector<Snapshot> live;
  {
    LammpsInstance lammps;
    lammps.load_plugin();
    lammps.commands(granular_spheres());
    lammps.commands(kGranularPair);
    lammps.commands({"write_data " + data, "write_dump all custom " + reference + " id type x y z modify format float %.17g",
                     "timestep 0.005", "fix integrate all nve/sphere", "fix damp all viscous 1.0",
                     "fix squeeze all deform/cosine 1 phi 0.7 period 20", "compute co all contactorder/atom",
                     "compute na all nonaffine/atom contacts reference now"});
    for (int k = 0; k < outputs; ++k) {
      lammps.command("run " + std::to_string(every));
      live.push_back(snapshot(lammps, kChi3d));
      lammps.command("write_dump all custom " + frames + " id type x y z modify format float %.17g" +
                     (k > 0 ? " append yes" : ""));
    }
    EXPECT_GT(live.back().order[13], 200) << "the compression reached contact";
  }
  jamvib_test::barrier();
  LammpsInstance replay;
  replay.load_plugin();
  replay.commands({"units lj", "dimension 3", "atom_style sphere", "atom_modify map array", "boundary p p p",
                   "newton on", "comm_modify vel yes", "read_data " + data});
  replay.commands(kGranularPair);
  replay.commands({"compute co all contactorder/atom", "compute na all nonaffine/atom contacts reference file " + reference});
  for (int k = 0; k < outputs; ++k) {
    const std::string step = std::to_string((k + 1) * every);
    replay.command("rerun " + frames + " first " + step + " last " + step + " dump x y z box yes");
    const Snapshot again = snapshot(replay, kChi3d);
    EXPECT_LE(relative_gap(live[k].order, again.order), 1e-12) << "step " << step;
    EXPECT_LE(relative_gap(live[k].order_atoms, again.order_atoms), 1e-12) << "step " << step;
    EXPECT_LE(relative_gap(live[k].chi, again.chi), 1e-12) << "step " << step;
    EXPECT_LE(relative_gap(live[k].chi_atoms, again.chi_atoms), 1e-12) << "step " << step;
    EXPECT_EQ(live[k].order[13], std::round(live[k].order[13])) << "pair count at step " << step;
  }
  jamvib_test::remove_scratch(data);
  jamvib_test::remove_scratch(reference);
  jamvib_test::remove_scratch(frames);
}

// Defect 2: a triangular lattice (a = 2) sheared by u_x = A sin(2π y / L_y), A = 3.5: adjacent rows move
// apart by up to 2A sin(π√3 a / L_y), so near the largest gradient some reference neighbours (|r| < 2.5) end beyond the
// search, which reaches the ghost cutoff (comm_modify cutoff 3) minus the skin. The lost column must
// equal an independent count from the reference and current positions, those atoms are
// invalid with χ = 0, vector entry 6 counts them and the log warns once.
TEST(Workflows, ChiCountsReferenceNeighboursBeyondTheSearchAsLost) {
  const std::string log = jamvib_test::scratch_file("lost.log");
  auto lammps_owner = std::make_unique<LammpsInstance>(log);
  LammpsInstance& lammps = *lammps_owner;
  lammps.load_plugin();
  // The search is complete to the ghost cutoff minus the skin: 3.0 - 0.3.
  const double a = 2.0, ghost = 3.0, search = 2.7, limit = 2.5, amplitude = 3.5;
  lammps.commands({"units lj", "dimension 2", "atom_style sphere", "atom_modify map array", "boundary p p p",
                   "lattice hex " + std::to_string(2.0 / (std::sqrt(3.0) * a * a)), "region box block 0 8 0 6 -0.5 0.5",
                   "create_box 1 box", "create_atoms 1 box", "pair_style zero 2.6", "pair_coeff * *",
                   "neighbor 0.3 bin", "comm_modify cutoff " + std::to_string(ghost),
                   "compute na all nonaffine/atom cutoff " + std::to_string(limit) + " reference now"});
  const std::vector<double> x0 = lammps.gather("x", 3);
  const double L[2] = {lammps.box_length(0), lammps.box_length(1)};
  lammps.commands({"variable ux atom " + std::to_string(amplitude) + "*sin(2*PI*y/" + std::to_string(L[1]) + ")",
                   "displace_atoms all move v_ux 0 0 units box", "run 0"});
  const std::vector<double> x = lammps.gather("x", 3);
  const std::vector<double> chi = lammps.per_atom("c_na", kChi2d);
  const size_t n = x.size() / 3;
  auto image = [&](double* d) {
    for (int k = 0; k < 2; ++k) d[k] -= L[k] * std::round(d[k] / L[k]);
  };
  int lost_atoms = 0;
  for (size_t i = 0; i < n; ++i) {
    int reference_neighbours = 0, lost = 0;
    for (size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      double r[2] = {x0[3 * j] - x0[3 * i], x0[3 * j + 1] - x0[3 * i + 1]};
      double d[2] = {x[3 * j] - x[3 * i], x[3 * j + 1] - x[3 * i + 1]};
      image(r);
      image(d);
      if (std::hypot(r[0], r[1]) >= limit) continue;
      ++reference_neighbours;
      if (std::hypot(d[0], d[1]) > search) ++lost;
    }
    const double* row = &chi[i * kChi2d];
    EXPECT_EQ(row[9], lost) << "atom " << i + 1;
    EXPECT_EQ(row[7], reference_neighbours - lost) << "found neighbours of atom " << i + 1;
    if (lost > 0) {
      ++lost_atoms;
      EXPECT_EQ(row[8], 0.0) << "atom " << i + 1 << " lost neighbours and is invalid";
      EXPECT_EQ(row[0], 0.0);
    } else {
      EXPECT_EQ(row[8], 1.0) << "atom " << i + 1;
    }
  }
  EXPECT_GT(lost_atoms, 0) << "the shear must take some neighbours beyond the search";
  EXPECT_LT(lost_atoms, static_cast<int>(n)) << "and leave others whole";
  EXPECT_EQ(lammps.compute_vector("na", 5), lost_atoms);
  EXPECT_GE(lammps.compute_vector("na", 4), lost_atoms);
  // A search that reaches them all (comm_modify cutoff raised) loses none.
  lammps.command("comm_modify cutoff 5.0");
  lammps.command("run 0");
  EXPECT_EQ(lammps.compute_vector("na", 5), 0.0);
  lammps_owner.reset();  // closes the log
  jamvib_test::barrier();
  if (jamvib_test::mpi_rank() == 0) {
    EXPECT_TRUE(log_contains(log, "moved beyond the neighbor search"));
  }
  jamvib_test::remove_scratch(log);
}

// Defect 3: a first run with only the pair style's ghost cutoff (lj/cut 2.5 + skin 0.3),
// and the exact comm_modify value when that is too short.
TEST(Workflows, NonaffineWorksOnAFirstRunWithThePairGhostCutoff) {
  auto lj_lattice = [](LammpsInstance& lammps) {
    lammps.commands({"units lj", "dimension 2", "atom_style atomic", "atom_modify map array", "boundary p p p",
                     "lattice hex 0.8", "region box block 0 8 0 8 -0.5 0.5", "create_box 1 box", "create_atoms 1 box",
                     "mass 1 1.0", "pair_style lj/cut 2.5", "pair_coeff * * 1.0 1.0", "neighbor 0.3 bin"});
  };
  {
    LammpsInstance lammps;
    lammps.load_plugin();
    lj_lattice(lammps);
    lammps.commands({"compute na all nonaffine/atom cutoff 2.0 reference now", "change_box all x scale 1.01 remap",
                     "run 0"});
    EXPECT_EQ(lammps.compute_vector("na", 4), 0.0) << "every neighbourhood valid";
    EXPECT_LE(lammps.compute_vector("na", 0), 1e-20);
  }
  const std::string message =
      first_run_error(lj_lattice, "compute na all nonaffine/atom cutoff 3.0 reference now neighbors current");
  EXPECT_NE(message.find("reach only 2.8"), std::string::npos) << message;
  EXPECT_NE(message.find("comm_modify cutoff 3.3 "), std::string::npos) << message;  // 3.0 + the skin
}

// An occasional list is complete only to the ghost cutoff minus the skin (atoms move up to
// the skin between reneighbourings). A hot WCA fluid on several ranks with neighbours in
// the current frame near that limit: the neighbour counts of the run must equal rerun's at
// every output step, and a neighbourhood that the skin would cut is refused at init.
TEST(Workflows, CurrentNeighboursNearTheGhostCutoffEqualRerun) {
  const std::string frames = jamvib_test::scratch_file("wca-frames.dump");
  auto fluid = [](LammpsInstance& lammps) {
    lammps.commands({"units lj", "dimension 2", "atom_style atomic", "atom_modify map array", "boundary p p p",
                     "region box block 0 24 0 24 -0.5 0.5", "create_box 1 box", "create_atoms 1 random 400 551 NULL",
                     "mass 1 1.0", "pair_style lj/cut 1.122462", "pair_coeff * * 1.0 1.0", "pair_modify shift yes",
                     "neighbor 0.3 bin"});
  };
  const std::string message =
      first_run_error(fluid, "compute na all nonaffine/atom cutoff 1.4 reference now neighbors current");
  EXPECT_NE(message.find("comm_modify cutoff 1.7 "), std::string::npos) << message;
  const int outputs = 25, every = 7;
  std::vector<std::vector<double>> live;
  {
    LammpsInstance lammps;
    lammps.load_plugin();
    fluid(lammps);
    lammps.commands({"comm_modify cutoff 1.7", "minimize 0 0 100 1000", "velocity all create 2.0 87287 loop geom",
                     "fix integrate all nve", "fix flat all enforce2d", "timestep 0.002",
                     "compute na all nonaffine/atom cutoff 1.4 reference now neighbors current"});
    for (int k = 0; k < outputs; ++k) {
      lammps.command("run " + std::to_string(every));
      live.push_back(lammps.per_atom("c_na", kChi2d));
      lammps.command("write_dump all custom " + frames + " id type x y modify format float %.17g" +
                     (k > 0 ? " append yes" : ""));
    }
  }
  jamvib_test::barrier();
  LammpsInstance replay;
  replay.load_plugin();
  fluid(replay);
  replay.commands({"comm_modify cutoff 1.7", "compute na all nonaffine/atom cutoff 1.4 reference now neighbors current"});
  const std::vector<std::string> steps = [&] {
    std::vector<std::string> list;
    std::ifstream in(frames);
    for (std::string line; std::getline(in, line);)
      if (line == "ITEM: TIMESTEP" && std::getline(in, line)) list.push_back(line);
    return list;
  }();
  ASSERT_EQ(static_cast<int>(steps.size()), outputs);
  for (int k = 0; k < outputs; ++k) {
    replay.command("rerun " + frames + " first " + steps[k] + " last " + steps[k] + " dump x y box yes");
    const std::vector<double> again = replay.per_atom("c_na", kChi2d);
    int differ = 0;
    for (size_t i = 7; i < again.size(); i += kChi2d) differ += again[i] != live[k][i];
    EXPECT_EQ(differ, 0) << "neighbour counts at step " << steps[k];
  }
  jamvib_test::remove_scratch(frames);
}

// Defect 4: errors name their real cause.
TEST(Workflows, ErrorsNameTheirRealCause) {
  {
    LammpsInstance lammps;
    lammps.load_plugin();
    lammps.commands(granular_spheres());
    const std::string message = error_of(lammps, "fix squeeze all deform/cosine phi 0.7 period 20");
    EXPECT_NE(message.find("box update interval"), std::string::npos) << message;
  }
  {  // ids renumbered by delete_atoms ... compress yes: not "atoms were added"
    LammpsInstance lammps;
    lammps.load_plugin();
    lammps.commands(granular_spheres());
    lammps.commands(kGranularPair);
    lammps.commands({"compute na all nonaffine/atom contacts reference now", "region corner block 0 4 0 4 0 4",
                     "delete_atoms region corner compress yes", "thermo_style custom step c_na[1]"});
    const std::string message = error_of(lammps, "run 0");
    EXPECT_NE(message.find("renumbered"), std::string::npos) << message;
    EXPECT_EQ(message.find("added"), std::string::npos) << message;
  }
}

// Defect 4, with fix pour: atoms inserted during a run under `reference update N` are
// invalid until the next update (one warning), then get χ; the neighbourhood's reach grows
// with them without any false "the box has grown" error.
TEST(Workflows, InsertedAtomsWaitForTheNextReferenceUpdate) {
  const std::string log = jamvib_test::scratch_file("pour.log");
  auto lammps = std::make_unique<LammpsInstance>(log);
  lammps->load_plugin();
  lammps->commands({"units lj", "dimension 3", "atom_style sphere", "atom_modify map array", "boundary p p p",
                    "comm_modify vel yes cutoff 3.5", "region box block 0 8 0 8 0 8", "create_box 1 box"});
  lammps->commands(kGranularPair);
  lammps->commands({"compute na all nonaffine/atom radius 3.0 reference update 50", "region slab block 1 7 1 7 4 7",
                    "fix gravity all gravity 1.0 vector 0 0 -1",
                    "fix pour all pour 40 1 4767548 diam one 1.0 region slab", "fix integrate all nve/sphere",
                    "timestep 0.005", "thermo_style custom step atoms c_na[5]", "thermo 50", "run 50"});
  const double atoms = static_cast<double>(lammps->lmp()->atom->natoms);
  ASSERT_GT(atoms, 0.0) << "fix pour inserted atoms";
  EXPECT_EQ(lammps->compute_vector("na", 4), atoms) << "at step 50 none has a reference yet";
  EXPECT_EQ(lammps->compute_vector("na", 0), 0.0);
  lammps->command("run 50");
  EXPECT_LT(lammps->compute_vector("na", 4), atoms) << "after the update at step 50 they have one";
  EXPECT_GT(lammps->compute_vector("na", 0), 0.0) << "and they fell: chi > 0";
  lammps.reset();
  jamvib_test::barrier();
  if (jamvib_test::mpi_rank() == 0) {
    EXPECT_TRUE(log_contains(log, "have no reference yet"));
    EXPECT_FALSE(log_contains(log, "box has"));
  }
  jamvib_test::remove_scratch(log);
}

// Defect 5: a reference written by dump custom/gz equals the plain one.
TEST(Workflows, GzipReferenceEqualsPlainReference) {
  const std::string plain = jamvib_test::scratch_file("ref.dump");
  const std::string packed = jamvib_test::scratch_file("ref.dump.gz");
  LammpsInstance lammps;
  lammps.load_plugin();
  lammps.commands(granular_spheres());
  lammps.commands(kGranularPair);
  lammps.commands({"write_dump all custom " + plain + " id type x y z modify format float %.17g",
                   "write_dump all custom/gz " + packed + " id type x y z modify format float %.17g",
                   "displace_atoms all random 0.05 0.05 0.05 771 units box",
                   "compute plain all nonaffine/atom contacts reference file " + plain,
                   "compute packed all nonaffine/atom contacts reference file " + packed, "run 0"});
  const std::vector<double> a = lammps.per_atom("c_plain", kChi3d), b = lammps.per_atom("c_packed", kChi3d);
  EXPECT_EQ(a, b);
  EXPECT_GT(lammps.compute_vector("packed", 0), 0.0);
  // A .gz cut short by 10 bytes decompresses to a frame whose last line is cut: a
  // shortened last number, or a missing field. Either way the error must name the broken
  // compressed file, never accept the shortened coordinate.
  jamvib_test::barrier();
  if (jamvib_test::mpi_rank() == 0) {
    std::ifstream in(packed, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream cut(packed, std::ios::binary | std::ios::trunc);
    cut << bytes.substr(0, bytes.size() - 10);
  }
  jamvib_test::barrier();
  std::string message = error_of(lammps, "compute cut all nonaffine/atom contacts reference file " + packed);
  EXPECT_NE(message.find("corrupt or truncated"), std::string::npos) << message;
  jamvib_test::barrier();
  if (jamvib_test::mpi_rank() == 0) {
    std::ofstream cut(packed, std::ios::trunc);
    cut << "not gzip";
  }
  jamvib_test::barrier();
  message = error_of(lammps, "compute broken all nonaffine/atom contacts reference file " + packed);
  EXPECT_NE(message.find(packed), std::string::npos) << message;
  jamvib_test::remove_scratch(plain);
  jamvib_test::remove_scratch(packed);
}

// Defect 6: unfix of the compute's internal store fixes is a clear error, not a crash.
TEST(Workflows, RemovedInternalFixIsAnErrorNotACrash) {
  for (const std::string suffix : {"_NONAFFINE_REFERENCE", "_NONAFFINE_BOX"}) {
    LammpsInstance lammps;
    lammps.load_plugin();
    lammps.commands(granular_spheres());
    lammps.commands(kGranularPair);
    lammps.commands({"compute na all nonaffine/atom contacts reference now", "run 0", "unfix na" + suffix,
                     "thermo_style custom step c_na[1]"});
    const std::string message = error_of(lammps, "run 0");
    EXPECT_NE(message.find("na" + suffix), std::string::npos) << message;
    EXPECT_NE(message.find("unfix"), std::string::npos) << message;
  }
}
