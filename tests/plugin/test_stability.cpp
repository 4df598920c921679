// Stability matrix of the plugin styles: length scales 1e-6 … 1e6, contacts from 1e-14
// of a diameter apart to φ = 0.99, one and two particles, zero contacts, and stiffnesses
// 1e-6 … 1e9. Each case asserts what must hold exactly or to round-off: scale
// invariance, closed forms of perfect crystals, and the time-rescaling symmetry of
// Hookean dynamics. On 1 and 2 MPI ranks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "lammps_fixture.h"

using jamvib_test::LammpsInstance;

namespace {

enum Column { ORDER = 0, CONTACTS, ORDER_SAME, ORDER_OTHER, RATTLER, NCOLUMNS };
enum Entry { Q = 0, Z_MEAN = 5, N_L = 8, RIGID_L = 10, Z_RIGID = 12, CONTACT_COUNT = 13, NENTRIES = 14 };
constexpr int kChiColumns = 10;  // 2d nonaffine/atom: χ, J (4), tr J, deviatoric, neighbours, valid, lost
constexpr int kChiValid = 8;     // its "valid" column

std::string number(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

// A 6 × 6-cell triangular crystal (72 discs of radius `radius`, nearest-neighbour distance
// `spacing`) placed atom by atom at full precision, in a periodic box that fits it
// exactly; `jitter` (in radii) moves each site by the same pseudo-random offset at every
// scale.
void crystal(LammpsInstance& lammps, double radius, double spacing, double jitter = 0.0) {
  const double height = std::sqrt(3.0) * spacing;  // rectangular cell with a two-atom basis
  lammps.commands({"units lj", "dimension 2", "atom_style sphere", "atom_modify map array", "boundary p p p",
                   "comm_modify vel yes cutoff " + number(5.0 * radius),
                   "region box block 0 " + number(6 * spacing) + " 0 " + number(6 * height) + " " +
                       number(-0.5 * radius) + " " + number(0.5 * radius),
                   "create_box 2 box"});
  std::mt19937 generator(8123);
  std::uniform_real_distribution<double> offset(-jitter * radius, jitter * radius);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int basis = 0; basis < 2; ++basis) {
        const double x = (i + 0.5 * basis + 0.25) * spacing + offset(generator);  // inside the box
        const double y = (j + 0.5 * basis + 0.25) * height + offset(generator);
        lammps.command("create_atoms 1 single " + number(x) + " " + number(y) + " 0 units box");
      }
  lammps.commands({"set type 1 diameter " + number(2 * radius), "set group all density 1.0",
                   "pair_style zero " + number(2.5 * radius), "pair_coeff * *",
                   "neighbor " + number(0.3 * radius) + " bin"});
  ASSERT_EQ(lammps.gather("radius", 1).size(), 72u) << "every site became an atom";
}

bool all_finite(const std::vector<double>& values) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

// Lengths from 1e-6 to 1e6 (everything scaled): contact numbers identical, Q6 and the
// nonaffine fit equal to round-off, χ scaling as length².
TEST(Stability, ContactsOrderAndChiAreScaleInvariant) {
  std::vector<double> order_unit, chi_unit;
  std::vector<double> contacts_unit;
  for (double scale : {1.0, 1e-6, 1e6}) {
    LammpsInstance lammps;
    lammps.load_plugin();
    crystal(lammps, scale, 1.98 * scale, 0.02);
    lammps.commands({"compute co all contactorder/atom", "compute na all nonaffine/atom cutoff " + number(2.5 * scale) +
                                                              " reference now",
                     "change_box all x scale 0.99 y scale 0.995 remap",
                     // a smooth nonaffine field, the same in units of the scale
                     "variable dx atom " + number(0.01 * scale) + "*sin(1.7*x/" + number(scale) + ")",
                     "variable dy atom " + number(0.01 * scale) + "*cos(2.3*y/" + number(scale) + "+x/" +
                         number(scale) + ")",
                     "displace_atoms all move v_dx v_dy 0 units box", "run 0"});
    const std::vector<double> order = lammps.per_atom("c_co", NCOLUMNS);
    const std::vector<double> chi = lammps.per_atom("c_na", kChiColumns);
    ASSERT_TRUE(all_finite(order) && all_finite(chi)) << "scale " << scale;
    std::vector<double> q, z, x;
    for (size_t i = 0; i < order.size() / NCOLUMNS; ++i) {
      q.push_back(order[i * NCOLUMNS + ORDER]);
      z.push_back(order[i * NCOLUMNS + CONTACTS]);
      x.push_back(chi[i * kChiColumns] / (scale * scale));
      ASSERT_EQ(chi[i * kChiColumns + kChiValid], 1.0) << "valid neighbourhood at scale " << scale;
    }
    if (scale == 1.0) {
      order_unit = q, contacts_unit = z, chi_unit = x;
      double total = 0;
      for (double c : z) total += c;
      EXPECT_GT(total, 2.0 * q.size()) << "the jittered crystal keeps most contacts";
      continue;
    }
    for (size_t i = 0; i < q.size(); ++i) {
      EXPECT_EQ(z[i], contacts_unit[i]) << "atom " << i + 1 << " at scale " << scale;
      EXPECT_NEAR(q[i], order_unit[i], 1e-12) << "atom " << i + 1 << " at scale " << scale;
      // χ/L² is a sum of squares of O(1e-2) displacements: round-off of the scaled positions
      // (1e-16 relative) enters χ/L² at 1e-16 · 1e-2 · (box/scale ≈ 20).
      EXPECT_NEAR(x[i], chi_unit[i], 1e-12 * chi_unit[i] + 1e-16) << "atom " << i + 1 << " at scale " << scale;
    }
  }
}

// Perfect crystals at every scale: touching within 1e-14 of a diameter is six contacts with
// Q6 = 1; apart by 1e-14 is none (every disc a rattler); φ = 0.99 (overlaps of 4 % of
// the diameter, the second shell still far) is six contacts with Q6 = 1.
TEST(Stability, TouchingAndDenseCrystalsAreExact) {
  const double touching = 2.0, packing_limit = M_PI / (2.0 * std::sqrt(3.0));  // φ at spacing 2r
  struct Case {
    const char* name;
    double spacing;  // over the radius
    int contacts;
  };
  const Case cases[] = {{"overlap 1e-14", touching * (1.0 - 1e-14), 6},
                        {"gap 1e-14", touching * (1.0 + 1e-14), 0},
                        {"phi 0.99", touching * std::sqrt(packing_limit / 0.99), 6}};
  for (double scale : {1e-6, 1.0, 1e6})
    for (const Case& c : cases) {
      LammpsInstance lammps;
      lammps.load_plugin();
      crystal(lammps, scale, c.spacing * scale);
      lammps.commands({"compute co all contactorder/atom", "run 0"});
      const std::vector<double> values = lammps.per_atom("c_co", NCOLUMNS);
      ASSERT_EQ(values.size(), 72u * NCOLUMNS);
      ASSERT_TRUE(all_finite(values));
      for (size_t i = 0; i < 72; ++i) {
        ASSERT_EQ(values[i * NCOLUMNS + CONTACTS], c.contacts) << c.name << ", scale " << scale << ", atom " << i + 1;
        ASSERT_NEAR(values[i * NCOLUMNS + ORDER], c.contacts ? 1.0 : 0.0, 1e-12) << c.name << ", scale " << scale;
        ASSERT_EQ(values[i * NCOLUMNS + RATTLER], c.contacts ? 0.0 : 1.0) << c.name << ", scale " << scale;
      }
      EXPECT_EQ(lammps.compute_vector("co", CONTACT_COUNT), 72 * c.contacts / 2) << c.name << ", scale " << scale;
      EXPECT_EQ(lammps.compute_vector("co", RIGID_L), c.contacts ? 1.0 : 0.0) << c.name << ", scale " << scale;
    }
}

// One disc, and two discs in contact, in a large box; one disc touching its own periodic
// images (box 1.9 r wide: four image contacts at 0°, 90°, 180°, 270°, so Q6 = 0).
TEST(Stability, OneAndTwoParticles) {
  struct Case {
    const char* name;
    double box;
    std::vector<std::string> atoms;
    double contacts, order;
    bool rattler;
  };
  const Case cases[] = {
      {"one disc", 10.0, {"create_atoms 1 single 2 2 0"}, 0, 0, true},
      {"two discs in contact", 10.0, {"create_atoms 1 single 2 2 0", "create_atoms 1 single 3.5 3.2 0"}, 1, 1, true},
      {"one disc touching its images", 1.9, {"create_atoms 1 single 0.5 0.5 0"}, 4, 0, false},
  };
  for (const Case& c : cases) {
    LammpsInstance lammps;
    lammps.load_plugin();
    lammps.commands({"units lj", "dimension 2", "atom_style sphere", "atom_modify map array", "boundary p p p",
                     "comm_modify vel yes cutoff 5", "region box block 0 " + number(c.box) + " 0 " + number(c.box) +
                                                         " -0.5 0.5",
                     "create_box 2 box"});
    lammps.commands(c.atoms);
    lammps.commands({"set type 1 diameter 2.0", "set group all density 1.0", "pair_style zero 2.5",
                     "pair_coeff * *", "compute co all contactorder/atom", "run 0"});
    const std::vector<double> values = lammps.per_atom("c_co", NCOLUMNS);
    ASSERT_TRUE(all_finite(values)) << c.name;
    for (size_t i = 0; i < values.size() / NCOLUMNS; ++i) {
      EXPECT_EQ(values[i * NCOLUMNS + CONTACTS], c.contacts) << c.name;
      EXPECT_NEAR(values[i * NCOLUMNS + ORDER], c.order, 1e-12) << c.name;
      EXPECT_EQ(values[i * NCOLUMNS + RATTLER], c.rattler ? 1.0 : 0.0) << c.name;
    }
    for (int entry = 0; entry < NENTRIES; ++entry) EXPECT_TRUE(std::isfinite(lammps.compute_vector("co", entry)));
    EXPECT_EQ(lammps.compute_vector("co", Z_RIGID), c.rattler ? 0.0 : c.contacts) << c.name;
    if (c.box > 5) {
      // nonaffine/atom: no neighbours within the cutoff is an invalid neighbourhood, χ = 0.
      lammps.commands({"compute na all nonaffine/atom cutoff 1.0 reference now", "run 0"});
      const std::vector<double> chi = lammps.per_atom("c_na", kChiColumns);
      ASSERT_TRUE(all_finite(chi)) << c.name;
      for (size_t i = 0; i < chi.size() / kChiColumns; ++i) {
        EXPECT_EQ(chi[i * kChiColumns], 0.0) << c.name;
        EXPECT_EQ(chi[i * kChiColumns + kChiValid], 0.0) << c.name << ": flagged invalid";
      }
    }
  }
}

// A dilute gas: no contacts anywhere, every summary entry finite and the contact ones 0.
TEST(Stability, ZeroContacts) {
  LammpsInstance lammps;
  lammps.load_plugin();
  crystal(lammps, 1.0, 3.0, 0.1);
  lammps.commands({"compute co all contactorder/atom", "compute na all nonaffine/atom contacts reference now",
                   "run 0"});
  const std::vector<double> values = lammps.per_atom("c_co", NCOLUMNS);
  const std::vector<double> chi = lammps.per_atom("c_na", kChiColumns);
  ASSERT_TRUE(all_finite(values) && all_finite(chi));
  for (size_t i = 0; i < 72; ++i) {
    EXPECT_EQ(values[i * NCOLUMNS + CONTACTS], 0.0);
    EXPECT_EQ(values[i * NCOLUMNS + RATTLER], 1.0);
    EXPECT_EQ(chi[i * kChiColumns + kChiValid], 0.0);
  }
  for (int entry = 0; entry < NENTRIES; ++entry) EXPECT_EQ(lammps.compute_vector("co", entry), 0.0) << entry;
}

// Hookean dynamics has no intrinsic time scale beyond √(m/k_n): with k_n × s, the timestep
// and the damping rates scaled by 1/√s and √s, the trajectory is the same at every
// step. A compression by fix deform/cosine of a disordered packing at k_n = 1e-6 and 1e9
// must then give the same contact network and positions as k_n = 1 (round-off, grown
// by the packing's chaos over 400 steps, stays far below 1e-6 of a radius).
TEST(Stability, StiffAndSoftContactsFollowTheSameRescaledDynamics) {
  std::vector<double> x_unit, z_unit;
  for (double stiffness : {1.0, 1e-6, 1e9}) {
    const double time = 1.0 / std::sqrt(stiffness);  // the time unit √(m/k_n)
    LammpsInstance lammps;
    lammps.load_plugin();
    crystal(lammps, 1.0, 2.02, 0.15);
    lammps.commands({"pair_style gran/hooke " + number(stiffness) + " NULL " + number(0.5 / time) + " NULL 0.0 0",
                     "pair_coeff * *", "fix integrate all nve/sphere disc", "fix flat all enforce2d",
                     "fix damp all viscous " + number(0.05 / time), "timestep " + number(0.02 * time),
                     "velocity all create " + number(1e-4 * stiffness) + " 5551 dist gaussian",
                     "fix squeeze all deform/cosine 1 phi 0.9 period " + number(16.0 * time) + " remap x",
                     "compute co all contactorder/atom", "run 400"});
    const std::vector<double> x = lammps.gather("x", 3);
    const std::vector<double> values = lammps.per_atom("c_co", NCOLUMNS);
    ASSERT_TRUE(all_finite(x) && all_finite(values)) << "k_n " << stiffness;
    std::vector<double> z;
    for (size_t i = 0; i < values.size() / NCOLUMNS; ++i) z.push_back(values[i * NCOLUMNS + CONTACTS]);
    if (stiffness == 1.0) {
      x_unit = x, z_unit = z;
      double total = 0;
      for (double c : z) total += c;
      EXPECT_GT(total, 72.0) << "the compression made contacts";
      continue;
    }
    for (size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], x_unit[i], 1e-6) << "k_n " << stiffness;
    for (size_t i = 0; i < z.size(); ++i) EXPECT_EQ(z[i], z_unit[i]) << "atom " << i + 1 << ", k_n " << stiffness;
  }
}
