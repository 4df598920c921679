// The analyzer's dump reader and structure analysis against the host LAMMPS with the
// plugin: the same frame through `jamvib` kernels and through compute contactorder/atom
// must agree per atom; dumps in every coordinate flavour and gzip read the same.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "jamvib/analyzer/structure/contact_network.hpp"
#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/io/frames.hpp"
#include "jamvib/core/mechanics/hessian.hpp"
#include "jamvib/analyzer/structure/nonaffine.hpp"
#include "jamvib/analyzer/structure/structure.hpp"

namespace {

std::string scratch(const std::string& stem) { return "/tmp/jamvib-analyzer-" + std::to_string(getpid()) + "-" + stem; }

int run(const std::string& command) { return std::system(command.c_str()); }

// Runs the host lmp with the plugin on a relaxed random bidisperse packing and writes:
// per-atom dumps in several flavours, and the compute's global vector.
class LammpsFrame : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string input = scratch("frame.in");
    std::ofstream in(input);
    in << "units lj\ndimension 2\natom_style sphere\natom_modify map array\nboundary p p p\n"
          "comm_modify vel yes cutoff 4.0\n"
          "region box block 0 32 0 32 -0.5 0.5\ncreate_box 2 box\ncreate_atoms 1 random 200 4821 NULL\n"
          "create_atoms 2 random 200 9137 NULL\nset type 1 diameter 2.0\nset type 2 diameter 1.46\n"
          "set group all density 1.0\npair_style gran/hooke 1.0 NULL 0.5 NULL 0.0 0\npair_coeff * *\n"
          "neighbor 0.3 bin\nfix integrate all nve/sphere\nfix damp all viscous 1.0\nfix flat all enforce2d\n"
          "timestep 0.02\nvelocity all create 0.5 11\nrun 300\n"
          "plugin load " JAMVIB_PLUGIN_FILE "\ncompute co all contactorder/atom\n"
          "compute na all nonaffine/atom radius 1.2 reference now\n"
          "dump a all custom 100 " << scratch("plain.dump") << " id type x y radius c_co[1] c_co[2] c_co[3] c_co[4] c_co[5] c_na[1]\n"
          "dump_modify a format float %.17g\n"
          "dump b all custom 100 " << scratch("scaled.dump") << " radius xs ys type id\ndump_modify b format float %.17g\n"
          "dump c all custom 100 " << scratch("unwrapped.dump.gz") << " id xu yu diameter type\ndump_modify c format float %.17g\n"
          "dump d all custom 100 " << scratch("default.dump") << " id type x y radius\n"
          "dump e all custom 100 " << scratch("velocities.dump") << " id type x y radius vx vy mass\n"
          "dump_modify e format float %.17g\n"
          "run 200\n"
          "print \"$(ke:%.17g)\" file " << scratch("ke.txt") << "\n"
          "print \"$(c_co[1]:%.17g) $(c_co[6]:%.17g) $(c_co[7]:%.17g) $(c_co[9]:%.17g) $(c_co[13]:%.17g)\" file "
       << scratch("global.txt") << "\n"
          // Stock pair harmonic/cut with k = k_n/2 and cutoffs r_i + r_j has energy ½ k_n δ² and
          // force k_n δ per contact: its pe and virial pressure are the references for ours.
          "pair_style harmonic/cut\npair_coeff 1 1 0.5 2.0\npair_coeff 1 2 0.5 1.73\npair_coeff 2 2 0.5 1.46\n"
          "compute virial all pressure NULL virial\nthermo_style custom step pe c_virial\nrun 0\n"
          "print \"$(pe:%.17g) $(c_virial:%.17g)\" file "
       << scratch("stock.txt") << "\n";
    in.close();
    ASSERT_EQ(run(std::string(JAMVIB_LAMMPS_BINARY) + " -nocite -log none -screen none -in " + input), 0);
    std::remove(input.c_str());
  }
  static void TearDownTestSuite() {
    for (const char* stem : {"plain.dump", "scaled.dump", "unwrapped.dump.gz", "default.dump", "velocities.dump", "ke.txt",
                             "global.txt", "stock.txt"})
      std::remove(scratch(stem).c_str());
  }
};

// The numbers of every atom row of a dump's last (here: third) frame, as written.
std::vector<std::vector<double>> last_frame_rows(const std::string& path) {
  std::ifstream dump(path);
  std::string line;
  std::vector<std::vector<double>> rows;
  bool in_atoms = false;
  while (std::getline(dump, line)) {
    if (line.rfind("ITEM:", 0) == 0) {
      in_atoms = line.rfind("ITEM: ATOMS", 0) == 0;
      if (in_atoms) rows.clear();
      continue;
    }
    if (!in_atoms) continue;
    std::istringstream row(line);
    std::vector<double> values;
    for (double v; row >> v;) values.push_back(v);
    rows.push_back(values);
  }
  return rows;
}

std::vector<jamvib::Frame> read_all(const std::string& pattern) {
  jamvib::FrameStream stream({pattern});
  std::vector<jamvib::Frame> frames;
  jamvib::Frame frame;
  while (stream.next(frame)) frames.push_back(frame);
  return frames;
}

}  // namespace

// Three frames (steps 300, 400, 500) in each flavour; box coordinates agree exactly for
// x y, to round-off for the scaled ones, and up to whole box lengths for unwrapped ones.
TEST_F(LammpsFrame, EveryFlavourReadsTheSamePositions) {
  const auto plain = read_all(scratch("plain.dump")), scaled = read_all(scratch("scaled.dump")),
             unwrapped = read_all(scratch("unwrapped.dump.gz"));
  ASSERT_EQ(plain.size(), 3u);
  ASSERT_EQ(scaled.size(), 3u);
  ASSERT_EQ(unwrapped.size(), 3u);
  for (size_t f = 0; f < 3; ++f) {
    EXPECT_EQ(plain[f].timestep, 300 + 100 * static_cast<int>(f));
    EXPECT_EQ(plain[f].dimension, 2);
    ASSERT_EQ(plain[f].size(), 400u);
    const double L = plain[f].box.length[0];
    for (size_t k = 0; k < 400; ++k) {
      // LAMMPS writes atoms in the same order in every dump of one run.
      ASSERT_EQ(plain[f].ids[k], scaled[f].ids[k]);
      ASSERT_EQ(plain[f].ids[k], unwrapped[f].ids[k]);
      EXPECT_EQ(plain[f].radii[k], scaled[f].radii[k]);
      EXPECT_EQ(plain[f].radii[k], unwrapped[f].radii[k]);  // diameter / 2
      EXPECT_EQ(plain[f].types[k], unwrapped[f].types[k]);
      for (int d = 0; d < 2; ++d) {
        EXPECT_NEAR(scaled[f].positions[k][d], plain[f].positions[k][d], 1e-13 * L);
        const double shift = unwrapped[f].positions[k][d] - plain[f].positions[k][d];
        EXPECT_NEAR(shift - L * std::round(shift / L), 0.0, 1e-12 * L);
      }
    }
  }
  EXPECT_NEAR(plain[0].packing_fraction(), 400 * 0.0 + (200 * M_PI + 200 * M_PI * 0.73 * 0.73) / (32.0 * 32.0), 1e-12);
}

TEST_F(LammpsFrame, WarnsOnceAboutDefaultPrecision) {
  jamvib::FrameStream coarse({scratch("default.dump")}), fine({scratch("plain.dump")});
  jamvib::Frame frame;
  while (coarse.next(frame)) {
  }
  while (fine.next(frame)) {
  }
  EXPECT_NE(coarse.precision_warning().find("significant digits"), std::string::npos);
  EXPECT_EQ(fine.precision_warning(), "");
}

// χ between the first and the last frame equals compute nonaffine/atom defined at the first.
TEST_F(LammpsFrame, NonaffineEqualsThePluginCompute) {
  const auto frames = read_all(scratch("plain.dump"));
  const jamvib::NonaffineResult result = jamvib::analyse_nonaffine(frames.front(), frames.back(), {});
  std::vector<double> plugin;
  for (const auto& row : last_frame_rows(scratch("plain.dump"))) plugin.push_back(row.back());  // c_na[1]
  ASSERT_EQ(plugin.size(), result.chi.size());
  double total = 0.0;
  for (size_t k = 0; k < plugin.size(); ++k) {
    EXPECT_NEAR(result.chi[k], plugin[k], 1e-12 * (1.0 + plugin[k])) << "atom " << frames.back().ids[k];
    total += plugin[k];
  }
  EXPECT_GT(total, 0.0);
  EXPECT_NEAR(result.total, total, 1e-10 * total);
  EXPECT_NEAR(result.large + result.small, result.total, 1e-12 * total);
}

// Coincident centres are never χ neighbours, one rule (core::NeighbourRule) for both
// products: a 4 × 4 square lattice (spacing 2: reduced density 0.25 in lj units; radius 1, so Ω = r < 2.4 holds the four
// nearest) with a second atom on one site, randomly displaced. compute nonaffine/atom and
// the analyzer give the same χ per atom, and the neighbour counts equal a brute-force count
// that leaves the twin out (with it, the two twins would count 5 and carry its displacement).
TEST(CoincidentCentres, AreNeverNeighboursInThePluginOrTheAnalyzer) {
  const std::string input = scratch("twin.in"), reference = scratch("twin-reference.dump"),
                    current = scratch("twin-current.dump");
  std::ofstream in(input);
  in << "units lj\ndimension 2\natom_style sphere\natom_modify map array\nboundary p p p\n"
        "region box block 0 8 0 8 -0.5 0.5\ncreate_box 1 box\n"
        "lattice sq 0.25 origin 0.5 0.5 0.0\ncreate_atoms 1 region box\n"
        "create_atoms 1 single 3 3 0 units box\nset type 1 diameter 2.0\n"
        "pair_style zero 3.0\npair_coeff * *\ncomm_modify cutoff 4.0\n"
        "write_dump all custom " << reference << " id type x y radius modify sort id format float %.17g\n"
        "plugin load " JAMVIB_PLUGIN_FILE "\ncompute na all nonaffine/atom radius 1.2 reference now\n"
        "displace_atoms all random 0.15 0.15 0 4327 units box\n"
        "dump d all custom 1 " << current << " id type x y radius c_na[1] c_na[8]\n"
        "dump_modify d sort id format float %.17g\nrun 0\n";
  in.close();
  ASSERT_EQ(run(std::string(JAMVIB_LAMMPS_BINARY) + " -nocite -log none -screen none -in " + input), 0);
  const std::vector<jamvib::Frame> before = read_all(reference), after = read_all(current);
  ASSERT_EQ(before.size(), 1u);
  ASSERT_EQ(after.size(), 1u);
  ASSERT_EQ(after[0].size(), 17u);
  const jamvib::NonaffineResult analyzer = jamvib::analyse_nonaffine(before[0], after[0], {});
  const std::vector<std::vector<double>> plugin = last_frame_rows(current);
  const jamvib::Frame& frame = before[0];
  int twins = 0;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    int expected = 0;
    bool twin = false;
    for (std::size_t j = 0; j < frame.size(); ++j) {
      if (j == i) continue;
      double squared = 0.0;
      for (int d = 0; d < 2; ++d) {
        double s = frame.positions[j][d] - frame.positions[i][d];
        s -= frame.box.length[d] * std::round(s / frame.box.length[d]);
        squared += s * s;
      }
      if (squared == 0.0) twin = true;
      else if (squared < 2.4 * 2.4) ++expected;
    }
    twins += twin ? 1 : 0;
    ASSERT_EQ(frame.ids[i], after[0].ids[i]);
    EXPECT_EQ(plugin[i][6], expected) << "atom " << frame.ids[i];
    if (twin) {
      EXPECT_EQ(expected, 4) << "atom " << frame.ids[i];
    }
    EXPECT_NEAR(analyzer.chi[i], plugin[i][5], 1e-12 * (1.0 + plugin[i][5])) << "atom " << frame.ids[i];
  }
  EXPECT_EQ(twins, 2);
  for (const std::string& path : {input, reference, current}) std::remove(path.c_str());
}

// The analyzer's structure equals compute contactorder/atom on the same frame.
TEST_F(LammpsFrame, StructureEqualsThePluginCompute) {
  const auto frames = read_all(scratch("plain.dump"));
  const jamvib::Frame& last = frames.back();
  jamvib::StructurePerAtom per_atom;
  const jamvib::StructureResult result = jamvib::analyse_structure(last, jamvib::StructureOptions{}, &per_atom);
  // The plugin's per-atom columns, straight from the dump text.
  const std::vector<std::vector<double>> plugin = last_frame_rows(scratch("plain.dump"));
  ASSERT_EQ(plugin.size(), last.size());
  int contacts = 0;
  for (size_t k = 0; k < plugin.size(); ++k) {
    EXPECT_NEAR(per_atom.order[k], plugin[k][5], 1e-12) << "atom " << last.ids[k];
    EXPECT_EQ(per_atom.contacts[k], plugin[k][6]) << "atom " << last.ids[k];
    EXPECT_NEAR(per_atom.order_same[k], plugin[k][7], 1e-12) << "atom " << last.ids[k];
    EXPECT_NEAR(per_atom.order_other[k], plugin[k][8], 1e-12) << "atom " << last.ids[k];
    EXPECT_EQ(per_atom.rattler[k], plugin[k][9]) << "atom " << last.ids[k];  // column 10 is chi
    contacts += static_cast<int>(plugin[k][6]);
  }
  EXPECT_GT(contacts, 100);
  std::ifstream global(scratch("global.txt"));
  double q, z, z_large, n_large, z_rigid;
  ASSERT_TRUE(global >> q >> z >> z_large >> n_large >> z_rigid);
  EXPECT_NEAR(result.summary.q, q, 1e-12);
  EXPECT_NEAR(result.summary.z_mean, z, 1e-12);
  EXPECT_NEAR(result.summary.z_large, z_large, 1e-12);
  EXPECT_NEAR(result.summary.n_large, n_large, 1e-12);
  EXPECT_NEAR(result.summary.z_rigid, z_rigid, 1e-12);
  EXPECT_NEAR(result.isostatic_excess, z_rigid - 4.0, 1e-12);
  // Energy per particle and virial pressure against stock harmonic/cut on the same frame
  // (the dump keeps 17 digits, so only round-off separates them).
  std::ifstream stock(scratch("stock.txt"));
  double energy, pressure;
  ASSERT_TRUE(stock >> energy >> pressure);
  ASSERT_GT(energy, 0.0);
  EXPECT_NEAR(result.energy, energy, 1e-12 * energy);
  EXPECT_NEAR(result.pressure, pressure, 1e-12 * pressure);
}

// Kinetic energy per particle from the dump's velocities and masses equals LAMMPS's
// thermo ke (translational, normalised per atom in lj units) on the same frame; without
// velocities it is undefined (NaN), not zero.
TEST_F(LammpsFrame, KineticEnergyEqualsLammps) {
  const auto frames = read_all(scratch("velocities.dump"));
  const jamvib::StructureResult result = jamvib::analyse_structure(frames.back(), jamvib::StructureOptions{});
  std::ifstream reference(scratch("ke.txt"));
  double ke = 0.0;
  ASSERT_TRUE(reference >> ke);
  ASSERT_GT(ke, 0.0);
  EXPECT_NEAR(result.kinetic_energy, ke, 1e-12 * ke);
  const auto plain = read_all(scratch("default.dump"));
  EXPECT_TRUE(std::isnan(jamvib::analyse_structure(plain.back(), jamvib::StructureOptions{}).kinetic_energy));
}

namespace {
std::string bad_dump(const std::string& stem, const std::string& text) {
  const std::string path = scratch(stem);
  std::ofstream(path) << text;
  return path;
}
// The message of analysing the file's first frame's structure under `model`, "" if none.
std::string error_reading_with(const std::string& path, const jamvib::ContactModel& model) {
  std::string message;
  try {
    jamvib::StructureOptions options;
    options.contacts = model;
    jamvib::FrameStream stream({path}, jamvib::ReadOptions{0, model.columns()});
    jamvib::Frame frame;
    stream.next(frame);
    jamvib::analyse_structure(frame, options);
  } catch (const std::exception& error) {
    message = error.what();
  }
  std::remove(path.c_str());
  return message;
}
std::string error_reading(const std::string& path) {
  try {
    read_all(path);
  } catch (const jamvib::InputError& error) {
    std::remove(path.c_str());
    return error.what();
  }
  std::remove(path.c_str());
  return "";
}
const char* kHead = "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n-0.5 0.5\n";
}  // namespace

// Bad input: one clear message naming the file, the line where it applies, and what
// was expected.
TEST(FrameStream, BadInputNamesFileLineAndExpectation) {
  auto expect = [](const std::string& stem, const std::string& text, const std::string& wanted) {
    const std::string message = error_reading(bad_dump(stem, text));
    EXPECT_NE(message.find(wanted), std::string::npos) << stem << ": " << message;
    EXPECT_NE(message.find(scratch(stem)), std::string::npos) << stem << ": " << message;
  };
  const std::string atoms = "ITEM: ATOMS id type x y radius\n";
  expect("truncated", std::string(kHead) + atoms + "1 1 1 1 0.5\n", "truncated frame");
  expect("noradius", std::string(kHead) + "ITEM: ATOMS id type x y\n1 1 1 1\n2 1 2 2\n", "radius");
  expect("duplicate", std::string(kHead) + atoms + "1 1 1 1 0.5\n1 1 2 2 0.5\n", "appears twice");
  expect("nan", std::string(kHead) + atoms + "1 1 nan 1 0.5\n2 1 2 2 0.5\n", "non-finite");
  expect("outside", std::string(kHead) + atoms + "1 1 35 1 0.5\n2 1 2 2 0.5\n", "outside the box");
  expect("zeroradius", std::string(kHead) + atoms + "1 1 1 1 0\n2 1 2 2 0.5\n", "radius must be positive");
  expect("empty", "", "not a LAMMPS text dump");
  expect("dimensions",
         std::string(kHead) + atoms.substr(0, atoms.size() - 1) + "\n1 1 1 1 0.5\n2 1 2 2 0.5\n" +
             "ITEM: TIMESTEP\n6\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n"
             "ITEM: ATOMS id type x y z radius\n1 1 1 1 1 0.5\n2 1 2 2 3 0.5\n",
         "earlier frames are 2d");
  expect("garbage", std::string(kHead) + atoms + "1 1 one 1 0.5\n2 1 2 2 0.5\n", "expected numbers");
  EXPECT_THROW(jamvib::FrameStream({scratch("does-not-exist-*.dump")}), jamvib::InputError);
}

namespace {
// Two discs at the given timestep, 11 lines.
std::string two_discs(long long step) {
  return "ITEM: TIMESTEP\n" + std::to_string(step) +
         "\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n-0.5 0.5\n"
         "ITEM: ATOMS id type x y radius\n1 1 1 1 0.5\n2 1 3 3 0.5\n";
}
// The message of reading all frames of the files, "" if they read; the files are removed.
std::string error_reading_all(const std::vector<std::string>& paths) {
  std::string message;
  try {
    jamvib::FrameStream stream(paths);
    jamvib::Frame frame;
    while (stream.next(frame)) {
    }
  } catch (const jamvib::InputError& error) {
    message = error.what();
  }
  for (const auto& path : paths) std::remove(path.c_str());
  return message;
}
}  // namespace

// Frames are taken in timestep order across files: one timestep in two files, or a file
// whose frames run past the next file's first, has no place in that order. The error names
// the file and line of the later timestep and where the earlier one was read.
TEST(FrameStream, TimestepsIncreaseStrictlyAcrossFiles) {
  const std::string a = scratch("order-a.dump"), b = scratch("order-b.dump");
  std::string message = error_reading_all({bad_dump("order-b.dump", two_discs(0) + two_discs(100)),
                                           bad_dump("order-a.dump", two_discs(0))});
  EXPECT_NE(message.find(b + ":2: timestep 0 is also the first timestep of " + a + ":2: expected distinct timesteps "
                         "across files"),
            std::string::npos)
      << message;
  message = error_reading_all({bad_dump("order-a.dump", two_discs(0) + two_discs(200)), bad_dump("order-b.dump", two_discs(100))});
  EXPECT_NE(message.find(b + ":2: timestep 100 follows timestep 200 of " + a + ":13: expected strictly increasing "
                         "timesteps across files"),
            std::string::npos)
      << message;
  message = error_reading_all({bad_dump("order-a.dump", two_discs(0)), a});
  EXPECT_NE(message.find(a + ":2: the file is given twice"), std::string::npos) << message;
  // Within one file it is the reader's error, at its line.
  message = error_reading_all({bad_dump("order-a.dump", two_discs(300) + two_discs(300))});
  EXPECT_NE(message.find(a + ":13: timestep 300 follows timestep 300 (line 2)"), std::string::npos) << message;
  // Files in any order on the command line whose timesteps interleave nowhere are read.
  EXPECT_EQ(error_reading_all({bad_dump("order-b.dump", two_discs(300) + two_discs(400)),
                               bad_dump("order-a.dump", two_discs(0) + two_discs(200))}),
            "");
}

namespace {
// Three equal discs of radius 1/2 on a floor y = 0 (x periodic, y fixed: boundary p f p):
// A and B rest on the floor overlapping each other by 1/20, C sits on both. Written with
// the columns fix wall/gran ... contacts gives (flag, wall point) for the floor fix `floor`.
const char* kOnTheFloor =
    "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS pp ff pp\n0 10\n0 10\n-0.5 0.5\n"
    "ITEM: ATOMS id type x y radius f_floor[1] f_floor[5] f_floor[6] f_floor[7]\n"
    "1 1 2 0.45 0.5 1 2 0 0\n2 1 2.95 0.45 0.5 1 2.95 0 0\n3 1 2.475 1.3 0.5 0 0 0 0\n";

jamvib::ContactModel plane_at(const std::string& wall) {
  jamvib::ContactModel model;
  model.walls.push_back(jamvib::WallPlane::parse(wall));
  return model;
}

jamvib::Frame only_frame(const std::string& path, const jamvib::ContactModel& model) {
  jamvib::FrameStream stream({path}, jamvib::ReadOptions{0, model.columns()});
  jamvib::Frame frame;
  EXPECT_TRUE(stream.next(frame));
  return frame;
}
}  // namespace

// An open box is read; walls from the command line (a plane at the box's lower y bound)
// and from a wall fix's dump columns give the same contacts: Z counts the two floor
// contacts (A: B, C, floor; B: A, C, floor; C: A, B), the contact count is 3 pairs + 2
// wall contacts, and the rattler peel keeps no disc (C has 2 < 3 contacts, then A and B
// are left with 2) either way.
TEST(WalledFrame, FloorContactsCountInZFromAPlaneAndFromAWallFix) {
  const std::string path = bad_dump("floor.dump", kOnTheFloor);
  jamvib::ContactModel plane;
  plane.walls.push_back(jamvib::WallPlane::parse("ylo"));
  jamvib::ContactModel fix;
  fix.wall_fixes.push_back("floor");
  for (const jamvib::ContactModel* model : {&plane, &fix}) {
    const jamvib::Frame frame = only_frame(path, *model);
    EXPECT_FALSE(frame.box.periodic[1]);
    jamvib::StructureOptions options;
    options.contacts = *model;
    jamvib::StructurePerAtom per_atom;
    const jamvib::StructureResult result = jamvib::analyse_structure(frame, options, &per_atom);
    EXPECT_EQ(result.summary.wall_contacts, 2.0);
    EXPECT_EQ(result.summary.contacts, 5.0);
    EXPECT_DOUBLE_EQ(result.summary.z_mean, 8.0 / 3.0);
    EXPECT_EQ(per_atom.contacts, (std::vector<double>{3, 3, 2}));
    EXPECT_EQ(per_atom.rattler, (std::vector<double>{1, 1, 1}));
    // zmin 2: nothing peels, and the rigid network's Z counts the floor.
    options.minimum_contacts = 2;
    const jamvib::StructureResult rigid = jamvib::analyse_structure(frame, options, &per_atom);
    EXPECT_EQ(per_atom.rattler, (std::vector<double>{0, 0, 0}));
    EXPECT_DOUBLE_EQ(rigid.summary.z_rigid, 8.0 / 3.0);
    // 5 constraints (3 pairs, 2 floor contacts) on 6 degrees of freedom, one of them the
    // free x translation: isostatic, and Z − Z_iso = 8/3 + 2/3 − 4 = −2/3 is −2f/N with f = 1
    // free translation, the O(1/N) left out as in a periodic box.
    EXPECT_NEAR(rigid.isostatic_excess, -2.0 / 3.0, 1e-15);
  }
  // Without walls the floor contacts are not there.
  const jamvib::StructureResult bare = jamvib::analyse_structure(only_frame(path, {}), jamvib::StructureOptions{});
  EXPECT_EQ(bare.summary.wall_contacts, 0.0);
  EXPECT_EQ(bare.summary.contacts, 3.0);
  std::remove(path.c_str());
}

// A wall fix whose columns are absent, a flag that is not 0/1, a wall point beyond the
// diameter, and a plane across a periodic axis are refused with what was expected.
TEST(WalledFrame, BadWallInputIsRefusedWithItsReason) {
  jamvib::ContactModel fix;
  fix.wall_fixes.push_back("floor");
  const std::string missing = bad_dump("nofix.dump", std::string(kHead) + "ITEM: ATOMS id type x y radius\n1 1 1 1 0.5\n2 1 2 2 0.5\n");
  EXPECT_NE(error_reading_with(missing, fix).find("no 'f_floor[1]' column"), std::string::npos);
  std::string text = kOnTheFloor;
  const std::string flag = bad_dump("flag.dump", text.replace(text.find("1 1 2 0.45 0.5 1"), 16, "1 1 2 0.45 0.5 2"));
  EXPECT_NE(error_reading_with(flag, fix).find("expected 0 or 1"), std::string::npos);
  text = kOnTheFloor;
  const std::string far = bad_dump("far.dump", text.replace(text.find("1 2 0 0\n2"), 7, "1 2 5 0"));
  EXPECT_NE(error_reading_with(far, fix).find("from the centre"), std::string::npos);
  jamvib::ContactModel across;
  across.walls.push_back(jamvib::WallPlane::parse("xlo"));
  const std::string floor = bad_dump("across.dump", kOnTheFloor);
  EXPECT_NE(error_reading_with(floor, across).find("periodic axis"), std::string::npos);
  for (const char* wrong : {"wlo", "x", "x=", "x=1e999", "ymid", "z=1 "})
    EXPECT_THROW(jamvib::WallPlane::parse(wrong), jamvib::OptionError) << wrong;
  // The same plane twice; a box bound that is shrink-wrapped; a centre on the plane; a
  // wall fix whose contact normal is not along an axis.
  jamvib::ContactModel twice;
  twice.walls = {jamvib::WallPlane::parse("ylo"), jamvib::WallPlane::parse("y=0")};
  const std::string again = bad_dump("twice.dump", kOnTheFloor);
  EXPECT_NE(error_reading_with(again, twice).find("given twice"), std::string::npos);
  text = kOnTheFloor;
  const std::string shrink = bad_dump("shrink.dump", text.replace(text.find("pp ff pp"), 8, "pp sm pp"));
  EXPECT_NE(error_reading_with(shrink, plane_at("ylo")).find("shrink-wrapped"), std::string::npos);
  const std::string centre = bad_dump("centre.dump", kOnTheFloor);
  EXPECT_NE(error_reading_with(centre, plane_at("y=0.45")).find("lies on the wall"), std::string::npos);
  text = kOnTheFloor;
  const std::string tilted = bad_dump("tilted.dump", text.replace(text.find("1 2 0 0\n2"), 7, "1 2.1 0 0"));
  EXPECT_NE(error_reading_with(tilted, fix).find("not a plane normal to an axis"), std::string::npos);
  // The floor of the fix given again as a plane (by its bound or its position), or by a
  // second fix reading the same columns: one plane by two routes. A flagged point beyond
  // the radius (0.6 from a centre of radius 0.5); a
  // plane farther than a box length outside the box.
  for (const char* again_as : {"ylo", "y=0"}) {
    jamvib::ContactModel both = fix;
    both.walls.push_back(jamvib::WallPlane::parse(again_as));
    EXPECT_NE(error_reading_with(bad_dump("both.dump", kOnTheFloor), both).find("its contacts would count twice"),
              std::string::npos)
        << again_as;
  }
  jamvib::ContactModel two_fixes = fix;
  two_fixes.wall_fixes.push_back("floor");
  EXPECT_NE(error_reading_with(bad_dump("two.dump", kOnTheFloor), two_fixes).find("an earlier wall fix"),
            std::string::npos);
  text = kOnTheFloor;
  const std::string beyond = bad_dump("beyond.dump", text.replace(text.find("1 1 2 0.45 0.5 1 2 0 0"), 22, "1 1 2 0.45 0.5 1 2 -0.15 0"));
  EXPECT_NE(error_reading_with(beyond, fix).find("expected at most the radius"), std::string::npos);
  for (const char* outside : {"y=1e308", "y=-10.5"})
    EXPECT_NE(error_reading_with(bad_dump("outside.dump", kOnTheFloor), plane_at(outside)).find("more than a box length"),
              std::string::npos)
        << outside;
}

// A dump with unwrapped coordinates (xu: atom 1 one box length to the right) and the wall
// point LAMMPS computed from the wrapped one: the floor contact's normal is exactly
// vertical, so the floor pins y only and x stays a free translation.
TEST(WalledFrame, WallFixNormalsStayOnTheirAxisWithUnwrappedCoordinates) {
  std::string text = kOnTheFloor;
  text.replace(text.find("id type x y"), 11, "id type xu y");
  text.replace(text.find("1 1 2 0.45"), 10, "1 1 12.000000000000002 0.45");
  const std::string path = bad_dump("unwrapped.dump", text);
  jamvib::ContactModel fix;
  fix.wall_fixes.push_back("floor");
  const jamvib::Frame frame = only_frame(path, fix);
  const jamvib::ContactNetwork<2> network = jamvib::contact_network<2>(frame, fix, 0.0);
  ASSERT_EQ(network.walls.contact_count(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(network.walls.begin(i)->normal[0], 0.0) << i;
    EXPECT_EQ(network.walls.begin(i)->normal[1], -1.0) << i;
  }
  const auto free = jamvib::core::free_translations(&network.walls, jamvib::core::ContactLaw::hooke(1.0), frame.radii, {});
  EXPECT_TRUE(free[0]);
  EXPECT_FALSE(free[1]);
  std::remove(path.c_str());
}
