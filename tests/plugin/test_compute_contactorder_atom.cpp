// compute contactorder/atom against lattices with known answers, stock
// orientorder/atom on the contacts, and an independent O(N²) evaluation in the test;
// on 1 and 2 MPI ranks, newton on and off. Wall contacts (keyword walls) on a pile whose
// contact numbers are known by hand.
#include <gtest/gtest.h>

#include "compute.h"
#include "lammps.h"
#include "library.h"
#include "modify.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "lammps_compat.h"
#include "lammps_fixture.h"

using jamvib_test::error_of;
using jamvib_test::LammpsInstance;

namespace {

enum Column { ORDER = 0, CONTACTS, ORDER_SAME, ORDER_OTHER, RATTLER, NCOLUMNS };
enum Entry {
  Q = 0, Q_LL, Q_SS, Q_LS, Q_SL, Z_MEAN, Z_L, Z_S, N_L, N_S, RIGID_L, RIGID_S, Z_RIGID, CONTACT_COUNT, WALL_CONTACT_COUNT,
  NENTRIES
};


// A lattice of discs (2d) or spheres (3d) of radius 1 with nearest-neighbour distance a.
void lattice(LammpsInstance& lammps, const std::string& style, double a, const std::string& extra = "") {
  const bool three = style == "fcc" || style == "bcc" || style == "sc";
  double density = 0.0;  // lattice points per unit area or volume for neighbour distance a
  if (style == "hex") density = 2.0 / (std::sqrt(3.0) * a * a);
  if (style == "sq") density = 1.0 / (a * a);
  if (style == "sc") density = 1.0 / (a * a * a);
  if (style == "fcc") density = 4.0 / std::pow(a * std::sqrt(2.0), 3);
  if (style == "bcc") density = 2.0 / std::pow(2.0 * a / std::sqrt(3.0), 3);
  lammps.commands({"units lj", std::string("dimension ") + (three ? "3" : "2"), "atom_style sphere",
                   "atom_modify map array", "boundary p p p", "comm_modify vel yes", extra,
                   "lattice " + style + " " + std::to_string(density),
                   std::string("region box block 0 6 0 6 ") + (three ? "0 6" : "-0.5 0.5"), "create_box 2 box",
                   "create_atoms 1 box", "set type 1 diameter 2.0", "set group all density 1.0",
                   "pair_style gran/hooke 1.0 NULL 0.5 NULL 0.0 0", "pair_coeff * *", "neighbor 0.3 bin"});
}

}  // namespace

TEST(ComputeContactOrder, TriangularLatticeIsPerfectlyHexatic) {
  LammpsInstance lammps;
  lammps.load_plugin();
  lattice(lammps, "hex", 1.98);
  lammps.commands({"compute co all contactorder/atom", "run 0"});
  const std::vector<double> values = lammps.per_atom("c_co", NCOLUMNS);
  const size_t n = values.size() / NCOLUMNS;
  ASSERT_EQ(n, 72u);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(values[i * NCOLUMNS + ORDER], 1.0, 1e-12);
    EXPECT_EQ(values[i * NCOLUMNS + CONTACTS], 6.0);
    EXPECT_NEAR(values[i * NCOLUMNS + ORDER_SAME], 1.0, 1e-12);  // all type 1: every contact same-species
    EXPECT_EQ(values[i * NCOLUMNS + ORDER_OTHER], 0.0);
    EXPECT_EQ(values[i * NCOLUMNS + RATTLER], 0.0);
  }
  EXPECT_NEAR(lammps.compute_vector("co", Q), 1.0, 1e-12);
  EXPECT_NEAR(lammps.compute_vector("co", Q_LL), 1.0, 1e-12);
  EXPECT_EQ(lammps.compute_vector("co", Q_SS), 0.0);
  EXPECT_EQ(lammps.compute_vector("co", Z_MEAN), 6.0);
  EXPECT_EQ(lammps.compute_vector("co", Z_S), 0.0);  // no small particles: 0, not NaN
  EXPECT_EQ(lammps.compute_vector("co", N_L), 1.0);
  EXPECT_EQ(lammps.compute_vector("co", RIGID_L), 1.0);
  EXPECT_EQ(lammps.compute_vector("co", CONTACT_COUNT), 3.0 * n);
}

TEST(ComputeContactOrder, SquareLatticeHasNoSixfoldOrder) {
  LammpsInstance lammps;
  lammps.load_plugin();
  lattice(lammps, "sq", 1.98);
  lammps.commands({"compute co all contactorder/atom", "compute co4 all contactorder/atom degree 4", "run 0"});
  const std::vector<double> six = lammps.per_atom("c_co", NCOLUMNS), four = lammps.per_atom("c_co4", NCOLUMNS);
  for (size_t i = 0; i < six.size() / NCOLUMNS; ++i) {
    EXPECT_NEAR(six[i * NCOLUMNS + ORDER], 0.0, 1e-12);
    EXPECT_NEAR(four[i * NCOLUMNS + ORDER], 1.0, 1e-12);
    EXPECT_EQ(six[i * NCOLUMNS + CONTACTS], 4.0);
    EXPECT_EQ(six[i * NCOLUMNS + RATTLER], 0.0);  // 4 contacts >= d + 1 = 3
  }
}

TEST(ComputeContactOrder, BarelyApartLatticeHasNoContacts) {
  LammpsInstance lammps;
  lammps.load_plugin();
  lattice(lammps, "hex", 2.0 * (1.0 + 1e-9), "comm_modify cutoff 2.4");  // contacts + skin + the contact skin
  lammps.commands({"compute co all contactorder/atom", "compute skin all contactorder/atom contact/skin 1e-6",
                   "run 0"});
  const std::vector<double> values = lammps.per_atom("c_co", NCOLUMNS), skin = lammps.per_atom("c_skin", NCOLUMNS);
  for (size_t i = 0; i < values.size() / NCOLUMNS; ++i) {
    EXPECT_EQ(values[i * NCOLUMNS + ORDER], 0.0);
    EXPECT_EQ(values[i * NCOLUMNS + CONTACTS], 0.0);
    EXPECT_EQ(values[i * NCOLUMNS + RATTLER], 1.0);
    EXPECT_EQ(skin[i * NCOLUMNS + CONTACTS], 6.0);  // within the contact skin
  }
  EXPECT_EQ(lammps.compute_vector("co", N_L), 0.0);
  EXPECT_EQ(lammps.compute_vector("co", RIGID_L), 0.0);
  EXPECT_EQ(lammps.compute_vector("co", Z_RIGID), 0.0);
}

// 3d: Steinhardt q6 over the contacts equals stock orientorder/atom over neighbours inside
// a cutoff that selects exactly the contacts, and the literature values of each lattice.
TEST(ComputeContactOrder, CubicLatticesMatchOrientorderAtom) {
  struct Case {
    const char* style;
    int contacts;
    double q6;
  };
  for (const Case c : {Case{"fcc", 12, 0.57452}, Case{"bcc", 8, 0.62854}, Case{"sc", 6, 0.35355}}) {
    LammpsInstance lammps;
    lammps.load_plugin();
    lattice(lammps, c.style, 1.98);
    lammps.commands({"compute co all contactorder/atom",
                     "compute oo all orientorder/atom degrees 2 6 4 nnn NULL cutoff 1.999",
                     "run 0"});
    const std::vector<double> ours = lammps.per_atom("c_co", NCOLUMNS), stock = lammps.per_atom("c_oo", 2);  // columns q6, q4
    for (size_t i = 0; i < stock.size() / 2; ++i) {
      EXPECT_EQ(ours[i * NCOLUMNS + CONTACTS], c.contacts) << c.style;
      EXPECT_NEAR(ours[i * NCOLUMNS + ORDER], stock[2 * i], 1e-12) << c.style;
      EXPECT_NEAR(ours[i * NCOLUMNS + ORDER], c.q6, 5e-6) << c.style;
    }
  }
}

namespace {
// An independent evaluation from gathered positions: all pairs with the minimum image,
// angles by atan2, exp(i 6 θ) by std::polar, Jacobi rattler removal.
struct BruteForce {
  std::vector<double> order, same, other, contacts, rattler;
  double q = 0, q_ll = 0, q_ss = 0, q_ls = 0, z_large = 0, z_small = 0, n_large = 0, rigid_small = 0;
};

BruteForce brute_force(LammpsInstance& lammps, int zmin) {
  const std::vector<double> x = lammps.gather("x", 3), radius = lammps.gather("radius", 1);
  std::vector<int> type(radius.size());
  lammps_gather_atoms(lammps.lmp(), const_cast<char*>("type"), 0, 1, type.data());
  const size_t n = radius.size();
  const double L[2] = {lammps.box_length(0), lammps.box_length(1)};
  std::vector<std::vector<size_t>> touching(n);
  std::vector<std::complex<double>> all(n), same(n), other(n);
  std::vector<int> same_count(n), other_count(n);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      double d[2];
      for (int k = 0; k < 2; ++k) {
        d[k] = x[3 * j + k] - x[3 * i + k];
        d[k] -= L[k] * std::round(d[k] / L[k]);
      }
      if (std::hypot(d[0], d[1]) >= radius[i] + radius[j]) continue;
      touching[i].push_back(j);
      const std::complex<double> e = std::polar(1.0, 6.0 * std::atan2(d[1], d[0]));
      all[i] += e;
      if (type[i] == type[j]) {
        same[i] += e;
        ++same_count[i];
      } else {
        other[i] += e;
        ++other_count[i];
      }
    }
  BruteForce b;
  b.rattler.assign(n, 0.0);
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<double> next = b.rattler;
    for (size_t i = 0; i < n; ++i) {
      if (b.rattler[i] != 0.0) continue;
      int live = 0;
      for (size_t j : touching[i]) live += b.rattler[j] == 0.0;
      if (live < zmin) next[i] = 1.0, changed = true;
    }
    b.rattler = next;
  }
  double n_large = 0, n_small = 0;
  for (size_t i = 0; i < n; ++i) {
    const double count = touching[i].size();
    b.contacts.push_back(count);
    b.order.push_back(count ? std::abs(all[i]) / count : 0.0);
    b.same.push_back(same_count[i] ? std::abs(same[i]) / same_count[i] : 0.0);
    b.other.push_back(other_count[i] ? std::abs(other[i]) / other_count[i] : 0.0);
    b.q += b.order.back() / n;
    if (type[i] == 1) {
      n_large += 1;
      b.q_ll += b.same.back() / n;
      b.q_ls += b.other.back() / n;
      b.z_large += count;
      b.n_large += count > 0;
    } else {
      n_small += 1;
      b.q_ss += b.same.back() / n;
      b.z_small += count;
      b.rigid_small += b.rattler[i] == 0.0;
    }
  }
  b.z_large /= n_large;
  b.n_large /= n_large;
  b.z_small /= n_small;
  b.rigid_small /= n_small;
  return b;
}
}  // namespace

// A random bidisperse packing (δ = 0.73, φ = 0.86) against the brute-force evaluation,
// with newton on and off; the ctest entries run it on 1 and 2 ranks.
TEST(ComputeContactOrder, RandomBidisperseMatchesBruteForce) {
  for (const std::string newton : {"on", "off"}) {
    LammpsInstance lammps;
    lammps.load_plugin();
    const int n_large = 180, n_small = 180;
    const double area = M_PI * (n_large + n_small * 0.73 * 0.73), length = std::sqrt(area / 0.86);
    const std::string side = std::to_string(length);
    lammps.commands({"units lj", "dimension 2", "atom_style sphere", "atom_modify map array", "newton " + newton,
                     "boundary p p p", "comm_modify vel yes", "region box block 0 " + side + " 0 " + side + " -0.5 0.5",
                     "create_box 2 box", "create_atoms 1 random 180 4821 NULL", "create_atoms 2 random 180 9137 NULL",
                     "set type 1 diameter 2.0", "set type 2 diameter 1.46", "set group all density 1.0",
                     "pair_style gran/hooke 1.0 NULL 0.5 NULL 0.0 0", "pair_coeff * *", "neighbor 0.3 bin",
                     "fix integrate all nve/sphere", "fix damp all viscous 1.0", "fix flat all enforce2d",
                     "timestep 0.02", "run 200",  // relax the worst overlaps of the random insertion
                     "compute co all contactorder/atom", "run 0"});
    const BruteForce expected = brute_force(lammps, 3);
    const std::vector<double> values = lammps.per_atom("c_co", NCOLUMNS);
    double total_contacts = 0;
    int rattlers = 0;
    for (size_t i = 0; i < expected.order.size(); ++i) {
      ASSERT_EQ(values[i * NCOLUMNS + CONTACTS], expected.contacts[i]) << "atom " << i + 1;
      EXPECT_NEAR(values[i * NCOLUMNS + ORDER], expected.order[i], 1e-12) << "atom " << i + 1;
      EXPECT_NEAR(values[i * NCOLUMNS + ORDER_SAME], expected.same[i], 1e-12) << "atom " << i + 1;
      EXPECT_NEAR(values[i * NCOLUMNS + ORDER_OTHER], expected.other[i], 1e-12) << "atom " << i + 1;
      EXPECT_EQ(values[i * NCOLUMNS + RATTLER], expected.rattler[i]) << "atom " << i + 1;
      total_contacts += expected.contacts[i];
      rattlers += expected.rattler[i] != 0.0;
    }
    EXPECT_GT(rattlers, 0);  // the packing exercises the removal
    EXPECT_LT(rattlers, 360);
    EXPECT_NEAR(lammps.compute_vector("co", Q), expected.q, 1e-12);
    EXPECT_NEAR(lammps.compute_vector("co", Q_LL), expected.q_ll, 1e-12);
    EXPECT_NEAR(lammps.compute_vector("co", Q_SS), expected.q_ss, 1e-12);
    EXPECT_NEAR(lammps.compute_vector("co", Q_LS), expected.q_ls, 1e-12);
    EXPECT_NEAR(lammps.compute_vector("co", Z_L), expected.z_large, 1e-12);
    EXPECT_NEAR(lammps.compute_vector("co", Z_S), expected.z_small, 1e-12);
    EXPECT_NEAR(lammps.compute_vector("co", N_L), expected.n_large, 1e-12);
    EXPECT_NEAR(lammps.compute_vector("co", RIGID_S), expected.rigid_small, 1e-12);
    EXPECT_EQ(2.0 * lammps.compute_vector("co", CONTACT_COUNT), total_contacts);  // Σ Z = 2 × contacts
    // Species partials add up: Z_L N_L + Z_S N_S = Σ Z.
    EXPECT_NEAR(lammps.compute_vector("co", Z_L) * n_large + lammps.compute_vector("co", Z_S) * n_small, total_contacts, 1e-9);
  }
}

// The rattler flags equal stock compute rattlers/atom (EXTRA-COMPUTE, 7Feb2024 on) with
// radius cutoffs and zmin d + 1, on 1 and 2 ranks. Under newton on only: in 4Feb2025 the
// stock compute is wrong under newton off (it skips half of the pairs with ghost atoms by
// a parity rule meant for newton on, and misses contacts across periodic faces).
TEST(ComputeContactOrder, RattlersEqualStockRattlersAtomUnderNewtonOn) {
  LammpsInstance lammps;
  if (!lammps.has_style("compute", "rattlers/atom"))
    GTEST_SKIP() << "this LAMMPS has no stock compute rattlers/atom (EXTRA-COMPUTE, 7Feb2024 on) to compare with";
  lammps.load_plugin();
  const double area = M_PI * (180 + 180 * 0.73 * 0.73), length = std::sqrt(area / 0.86);
  const std::string side = std::to_string(length);
  lammps.commands({"units lj", "dimension 2", "atom_style sphere", "atom_modify map array", "newton on",
                   "boundary p p p", "comm_modify vel yes", "region box block 0 " + side + " 0 " + side + " -0.5 0.5",
                   "create_box 2 box", "create_atoms 1 random 180 4821 NULL", "create_atoms 2 random 180 9137 NULL",
                   "set type 1 diameter 2.0", "set type 2 diameter 1.46", "set group all density 1.0",
                   "pair_style gran/hooke 1.0 NULL 0.5 NULL 0.0 0", "pair_coeff * *", "neighbor 0.3 bin",
                   "fix integrate all nve/sphere", "fix damp all viscous 1.0", "fix flat all enforce2d",
                   "timestep 0.02", "run 200", "compute co all contactorder/atom",
                   "compute stock all rattlers/atom radius 3 100000", "run 0"});
  const std::vector<double> ours = lammps.per_atom("c_co", NCOLUMNS), stock = lammps.per_atom("c_stock", 1);
  int rattlers = 0;
  for (size_t i = 0; i < stock.size(); ++i) {
    EXPECT_EQ(ours[i * NCOLUMNS + RATTLER], stock[i]) << "atom " << i + 1;
    rattlers += stock[i] != 0.0;
  }
  EXPECT_GT(rattlers, 0);  // the packing exercises the removal
  EXPECT_LT(rattlers, 360);
}

// rattlers no / partials no leave out the rattler peel and the species partials: what is
// still computed has the same bits as in the default mode (on 1 and 2 ranks, newton on
// and off), and what is left out is NaN, never a 0 that looks like data.
TEST(ComputeContactOrder, OptionalPartsOffKeepTheOtherValuesAndLeaveNaN) {
  for (const std::string newton : {"on", "off"}) {
    LammpsInstance lammps;
    lammps.load_plugin();
    const double area = M_PI * (180 + 180 * 0.73 * 0.73), length = std::sqrt(area / 0.86);
    const std::string side = std::to_string(length);
    lammps.commands({"units lj", "dimension 2", "atom_style sphere", "atom_modify map array", "newton " + newton,
                     "boundary p p p", "comm_modify vel yes", "region box block 0 " + side + " 0 " + side + " -0.5 0.5",
                     "create_box 2 box", "create_atoms 1 random 180 4821 NULL", "create_atoms 2 random 180 9137 NULL",
                     "set type 1 diameter 2.0", "set type 2 diameter 1.46", "set group all density 1.0",
                     "pair_style gran/hooke 1.0 NULL 0.5 NULL 0.0 0", "pair_coeff * *", "neighbor 0.3 bin",
                     "fix integrate all nve/sphere", "fix damp all viscous 1.0", "fix flat all enforce2d",
                     "timestep 0.02", "run 200", "group some id <= 300",
                     "compute full all contactorder/atom", "compute norattlers all contactorder/atom rattlers no",
                     "compute nopartials all contactorder/atom partials no",
                     "compute qz all contactorder/atom rattlers no partials no",
                     "compute explicit all contactorder/atom rattlers yes partials yes",
                     "compute fullsome some contactorder/atom", "compute qzsome some contactorder/atom rattlers no partials no",
                     "run 0"});
    const std::vector<double> full = lammps.per_atom("c_full", NCOLUMNS);
    const std::vector<double> norattlers = lammps.per_atom("c_norattlers", NCOLUMNS);
    const std::vector<double> nopartials = lammps.per_atom("c_nopartials", NCOLUMNS);
    const std::vector<double> qz = lammps.per_atom("c_qz", NCOLUMNS);
    const std::vector<double> fullsome = lammps.per_atom("c_fullsome", NCOLUMNS);
    const std::vector<double> qzsome = lammps.per_atom("c_qzsome", NCOLUMNS);
    EXPECT_EQ(lammps.per_atom("c_explicit", NCOLUMNS), full);  // yes yes is the default
    const size_t n = full.size() / NCOLUMNS;
    ASSERT_EQ(n, 360u);
    int rattlers = 0;
    for (size_t i = 0; i < n; ++i) {
      const double* f = &full[i * NCOLUMNS];
      for (const std::vector<double>* other : {&norattlers, &nopartials, &qz}) {
        EXPECT_EQ((*other)[i * NCOLUMNS + ORDER], f[ORDER]) << newton << " atom " << i + 1;
        EXPECT_EQ((*other)[i * NCOLUMNS + CONTACTS], f[CONTACTS]) << newton << " atom " << i + 1;
      }
      EXPECT_EQ(norattlers[i * NCOLUMNS + ORDER_SAME], f[ORDER_SAME]);
      EXPECT_EQ(norattlers[i * NCOLUMNS + ORDER_OTHER], f[ORDER_OTHER]);
      EXPECT_EQ(nopartials[i * NCOLUMNS + RATTLER], f[RATTLER]);
      for (const std::vector<double>* off : {&norattlers, &qz}) EXPECT_TRUE(std::isnan((*off)[i * NCOLUMNS + RATTLER]));
      for (const std::vector<double>* off : {&nopartials, &qz}) {
        EXPECT_TRUE(std::isnan((*off)[i * NCOLUMNS + ORDER_SAME]));
        EXPECT_TRUE(std::isnan((*off)[i * NCOLUMNS + ORDER_OTHER]));
      }
      // A group: outside it Q and Z are 0 and the left-out columns NaN; inside, the same bits.
      const bool inside = i < 300;
      EXPECT_EQ(qzsome[i * NCOLUMNS + ORDER], fullsome[i * NCOLUMNS + ORDER]);
      EXPECT_EQ(qzsome[i * NCOLUMNS + CONTACTS], fullsome[i * NCOLUMNS + CONTACTS]);
      if (!inside) {
        EXPECT_EQ(qzsome[i * NCOLUMNS + CONTACTS], 0.0);
      }
      EXPECT_TRUE(std::isnan(qzsome[i * NCOLUMNS + RATTLER]));
      rattlers += f[RATTLER] != 0.0;
    }
    EXPECT_GT(rattlers, 0);  // the default mode's rattler column carries information here
    const std::vector<int> partial_entries = {Q_LL, Q_SS, Q_LS, Q_SL}, rattler_entries = {RIGID_L, RIGID_S, Z_RIGID};
    for (int entry = 0; entry < NENTRIES; ++entry) {
      const double reference = lammps.compute_vector("full", entry);
      const bool partial = std::count(partial_entries.begin(), partial_entries.end(), entry) > 0;
      const bool rattler = std::count(rattler_entries.begin(), rattler_entries.end(), entry) > 0;
      const double without_rattlers = lammps.compute_vector("norattlers", entry);
      const double without_partials = lammps.compute_vector("nopartials", entry);
      const double only_qz = lammps.compute_vector("qz", entry);
      if (rattler) {
        EXPECT_TRUE(std::isnan(without_rattlers)) << "entry " << entry;
        EXPECT_TRUE(std::isnan(only_qz)) << "entry " << entry;
      } else {
        EXPECT_EQ(without_rattlers, reference) << "entry " << entry;
      }
      if (partial) {
        EXPECT_TRUE(std::isnan(without_partials)) << "entry " << entry;
        EXPECT_TRUE(std::isnan(only_qz)) << "entry " << entry;
      } else {
        EXPECT_EQ(without_partials, reference) << "entry " << entry;
        if (!rattler) {
          EXPECT_EQ(only_qz, reference) << "entry " << entry;
        }
      }
      EXPECT_FALSE(std::isnan(reference)) << "entry " << entry;
    }
  }
}

TEST(ComputeContactOrder, SpeciesByRadiusEqualsSpeciesByType) {
  LammpsInstance lammps;
  lammps.load_plugin();
  lattice(lammps, "hex", 1.9);
  lammps.commands({"set type 1 type/fraction 2 0.5 31", "set type 2 diameter 1.6",
                   "compute bytype all contactorder/atom species types 1 2",
                   "compute byradius all contactorder/atom species radius 0.9", "run 0"});
  const std::vector<double> a = lammps.per_atom("c_bytype", NCOLUMNS), b = lammps.per_atom("c_byradius", NCOLUMNS);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]);
  for (int entry = 0; entry < NENTRIES; ++entry)
    EXPECT_EQ(lammps.compute_vector("bytype", entry), lammps.compute_vector("byradius", entry)) << "entry " << entry;
}

TEST(ComputeContactOrder, BadInputIsALammpsErrorNamingTheArgument) {
  {
    LammpsInstance lammps;
    lammps.load_plugin();
    lattice(lammps, "hex", 1.98);
    EXPECT_NE(error_of(lammps, "compute c all contactorder/atom degree 0").find("degree"), std::string::npos);
    EXPECT_NE(error_of(lammps, "compute c all contactorder/atom zmin -1").find("zmin"), std::string::npos);
    EXPECT_NE(error_of(lammps, "compute c all contactorder/atom species types 1 3").find("3"), std::string::npos);
    EXPECT_NE(error_of(lammps, "compute c all contactorder/atom species types 1 1").find("both species"),
              std::string::npos);
    EXPECT_NE(error_of(lammps, "compute c all contactorder/atom species bananas 1").find("species"),
              std::string::npos);
    EXPECT_NE(error_of(lammps, "compute c all contactorder/atom wobble 2").find("wobble"), std::string::npos);
    EXPECT_NE(error_of(lammps, "compute c all contactorder/atom rattlers maybe").find("rattlers"), std::string::npos);
    EXPECT_NE(error_of(lammps, "compute c all contactorder/atom partials 0").find("partials"), std::string::npos);
    EXPECT_NE(error_of(lammps, "compute c all contactorder/atom partials no rattlers").find("rattlers"),
              std::string::npos);
    lammps.command("compute c all contactorder/atom contact/skin 0.5");
    EXPECT_NE(error_of(lammps, "run 0").find("contact/skin"), std::string::npos);
  }
  {
    LammpsInstance lammps;
    lammps.load_plugin();
    lammps.commands({"units lj", "atom_style atomic", "region box block 0 5 0 5 0 5", "create_box 1 box"});
    EXPECT_NE(error_of(lammps, "compute c all contactorder/atom").find("radii"), std::string::npos);
  }
  {  // neighbor lists that cannot reach the contacts
    LammpsInstance lammps;
    lammps.load_plugin();
    lattice(lammps, "hex", 1.98);
    lammps.commands({"pair_style zero 0.5", "pair_coeff * *", "compute c all contactorder/atom",
                     "thermo_style custom step c_c[1]"});
    EXPECT_NE(error_of(lammps, "run 0").find("contacts reach"), std::string::npos);
  }
}

// No state between steps: under rerun of a dump the compute gives what it gave live.
TEST(ComputeContactOrder, RerunReproducesTheLiveValues) {
  const std::string dump = jamvib_test::scratch_file("contactorder.dump");
  auto setup = [](LammpsInstance& lammps) {
    lammps.load_plugin();
    lammps.commands({"units lj", "dimension 2", "atom_style sphere", "atom_modify map array", "boundary p p p",
                     "comm_modify vel yes", "region box block 0 30 0 30 -0.5 0.5", "create_box 2 box",
                     "create_atoms 1 random 120 4821 NULL", "create_atoms 2 random 120 9137 NULL",
                     "set type 1 diameter 2.0", "set type 2 diameter 1.46", "set group all density 1.0",
                     "pair_style gran/hooke 1.0 NULL 0.5 NULL 0.0 0", "pair_coeff * *", "neighbor 0.3 bin",
                     "fix flat all enforce2d", "timestep 0.02", "compute co all contactorder/atom"});
  };
  std::vector<double> live;
  {
    LammpsInstance lammps;
    setup(lammps);
    lammps.commands({"fix integrate all nve/sphere", "fix damp all viscous 1.0",
                     "dump frames all custom 100 " + dump + " id type x y", "dump_modify frames format float %.17g",
                     "run 200"});
    live = lammps.per_atom("c_co", NCOLUMNS);
  }
  double contacts = 0;
  for (size_t i = 0; i < live.size(); i += NCOLUMNS) contacts += live[i + CONTACTS];
  EXPECT_GT(contacts, 0.0);  // the frame has a contact network to reproduce
  jamvib_test::barrier();  // the dump is complete on disk
  LammpsInstance replay;
  setup(replay);
  replay.command("rerun " + dump + " dump x y box yes");
  // Z and the rattler flags exactly. Q and its partials are |Σ_k e^{6iθ_k}|/Z over at most
  // Z_max unit terms, summed in neighbour-list order, which follows the atoms' local
  // order (sorted differently live and under rerun): they may differ by the rounding of
  // that sum, at most Z_max ulps of 1.
  const std::vector<double> replayed = replay.per_atom("c_co", NCOLUMNS);
  ASSERT_EQ(replayed.size(), live.size());
  double most_contacts = 0;
  for (size_t i = 0; i < live.size(); i += NCOLUMNS) most_contacts = std::max(most_contacts, live[i + CONTACTS]);
  const double rounding = most_contacts * std::numeric_limits<double>::epsilon();
  for (size_t i = 0; i < live.size(); i++) {
    const int column = static_cast<int>(i % NCOLUMNS);
    if (column == CONTACTS || column == RATTLER)
      EXPECT_EQ(replayed[i], live[i]) << "atom " << i / NCOLUMNS << " column " << column;
    else
      EXPECT_NEAR(replayed[i], live[i], rounding) << "atom " << i / NCOLUMNS << " column " << column;
  }
  jamvib_test::remove_scratch(dump);
}

namespace {
// A pile of five discs (radius 1, contact distance 1.98: all contact angles multiples of
// 60°) resting on a floor, in a box 20 × 20 with y bounded (boundary p f p), plus three
// loners: G floating, H lying on the floor, I touching the ceiling. Ids in order:
//
//          D(4)   E(5)                 I(8) at the ceiling
//      A(1)   B(2)   C(3)      G(6)    H(7) on the floor
//     ===================== floor (y = 0) =====================
//
// Pair contacts: A–B, B–C, A–D, B–D, D–E, B–E, C–E (7); wall contacts: A, B, C, H with the
// floor, I with the ceiling (5). Split over x (processors * 1 1), two ranks cut the pile
// at x = 10 between A, D and B, C, E, so the peel crosses ranks.
void pile_on_a_floor(LammpsInstance& lammps, const std::vector<std::string>& computes) {
  const double top = 0.99 + 1.98 * std::sqrt(3.0) / 2.0;
  auto single = [](double x, double y) { return "create_atoms 1 single " + std::to_string(x) + " " + std::to_string(y) + " 0"; };
  lammps.load_plugin();
  lammps.commands({"units lj", "dimension 2", "atom_style sphere", "atom_modify map array", "boundary p f p",
                   "processors * 1 1", "comm_modify vel yes", "region box block 0 20 0 20 -0.5 0.5", "create_box 1 box",
                   single(8.03, 0.99), single(10.01, 0.99), single(11.99, 0.99), single(9.02, top), single(11.0, top),
                   single(3.0, 10.0), single(16.0, 0.5), single(16.0, 19.2), "set type 1 diameter 2.0",
                   "set group all density 1.0", "pair_style gran/hooke 1.0 NULL 0.5 NULL 0.0 0", "pair_coeff * *",
                   "neighbor 0.3 bin"});
  // The computes come first: the walls fixes are looked up at init, not when the compute is defined.
  lammps.commands(computes);
  lammps.commands({"fix floor all wall/gran hooke 1.0 NULL 0.5 NULL 0.0 0 yplane 0 NULL contacts",
                   "fix ceiling all wall/gran hooke 1.0 NULL 0.5 NULL 0.0 0 yplane NULL 20 contacts", "run 0"});
}
}  // namespace

// Z counts the walls, a disc resting on the floor with two neighbours is held (zmin 3 in
// 2d), Q6 stays over the pair contacts; without the keyword the walls do not count. On 1
// and 2 ranks (the ctest entries).
TEST(ComputeContactOrder, WallContactsCountInZAndHoldAtomsInTheRigidNetwork) {
  LammpsInstance lammps;
  pile_on_a_floor(lammps, {"group some id <= 6", "compute co all contactorder/atom",
                           "compute cow all contactorder/atom walls floor ceiling zmin 3",
                           "compute qzw all contactorder/atom walls floor ceiling rattlers no partials no",
                           "compute cowsome some contactorder/atom walls ceiling floor"});
  const std::vector<double> co = lammps.per_atom("c_co", NCOLUMNS), cow = lammps.per_atom("c_cow", NCOLUMNS);
  const std::vector<double> qzw = lammps.per_atom("c_qzw", NCOLUMNS), some = lammps.per_atom("c_cowsome", NCOLUMNS);
  const std::vector<double> floor = lammps.per_atom("f_floor", 8), ceiling = lammps.per_atom("f_ceiling", 8);
  ASSERT_EQ(co.size(), 8u * NCOLUMNS);
  const double z_without[8] = {2, 4, 2, 3, 3, 0, 0, 0}, z_with[8] = {3, 5, 3, 3, 3, 0, 1, 1};
  const double rattler_without[8] = {1, 1, 1, 1, 1, 1, 1, 1}, rattler_with[8] = {0, 0, 0, 0, 0, 1, 1, 1};
  const double on_floor[8] = {1, 1, 1, 0, 0, 0, 1, 0}, on_ceiling[8] = {0, 0, 0, 0, 0, 0, 0, 1};
  for (size_t i = 0; i < 8; ++i) {
    const double* plain = &co[i * NCOLUMNS];
    const double* walls = &cow[i * NCOLUMNS];
    EXPECT_EQ(floor[i * 8], on_floor[i]) << "atom " << i + 1;  // the fixes see what the sketch shows
    EXPECT_EQ(ceiling[i * 8], on_ceiling[i]) << "atom " << i + 1;
    EXPECT_EQ(plain[CONTACTS], z_without[i]) << "atom " << i + 1;
    EXPECT_EQ(plain[RATTLER], rattler_without[i]) << "atom " << i + 1;
    EXPECT_EQ(walls[CONTACTS], z_with[i]) << "atom " << i + 1;
    EXPECT_EQ(walls[RATTLER], rattler_with[i]) << "atom " << i + 1;
    EXPECT_EQ(qzw[i * NCOLUMNS + CONTACTS], z_with[i]) << "atom " << i + 1;  // the graph-free path counts walls too
    EXPECT_TRUE(std::isnan(qzw[i * NCOLUMNS + RATTLER]));
    // A wall is not a bond of the packing: the orders are those over pair contacts only.
    for (const int column : {ORDER, ORDER_SAME, ORDER_OTHER}) {
      EXPECT_EQ(walls[column], plain[column]) << "atom " << i + 1 << " column " << column;
    }
    EXPECT_EQ(qzw[i * NCOLUMNS + ORDER], plain[ORDER]);
    EXPECT_NEAR(plain[ORDER], i < 5 ? 1.0 : 0.0, 1e-12) << "atom " << i + 1;  // contacts at multiples of 60°
    // Group "some" (ids 1-6): H and I are outside it, and so are their walls.
    EXPECT_EQ(some[i * NCOLUMNS + CONTACTS], i < 6 ? z_with[i] : 0.0) << "atom " << i + 1;
  }
  // Global vector: N = 8; pair contacts 7, wall contacts 5.
  EXPECT_EQ(lammps.compute_vector("cow", Z_MEAN), 19.0 / 8.0);
  EXPECT_EQ(lammps.compute_vector("cow", N_L), 7.0 / 8.0);  // all but G touch something
  EXPECT_EQ(lammps.compute_vector("cow", RIGID_L), 5.0 / 8.0);
  EXPECT_DOUBLE_EQ(lammps.compute_vector("cow", Z_RIGID), 17.0 / 5.0);  // A..E: 3 + 5 + 3 + 3 + 3
  EXPECT_EQ(lammps.compute_vector("cow", CONTACT_COUNT), 12.0);
  EXPECT_EQ(lammps.compute_vector("cow", WALL_CONTACT_COUNT), 5.0);
  EXPECT_EQ(lammps.compute_vector("qzw", CONTACT_COUNT), 12.0);
  EXPECT_EQ(lammps.compute_vector("qzw", WALL_CONTACT_COUNT), 5.0);
  EXPECT_EQ(lammps.compute_vector("co", Z_MEAN), 14.0 / 8.0);
  EXPECT_EQ(lammps.compute_vector("co", N_L), 5.0 / 8.0);
  EXPECT_EQ(lammps.compute_vector("co", RIGID_L), 0.0);
  EXPECT_EQ(lammps.compute_vector("co", Z_RIGID), 0.0);
  EXPECT_EQ(lammps.compute_vector("co", CONTACT_COUNT), 7.0);
  EXPECT_EQ(lammps.compute_vector("co", WALL_CONTACT_COUNT), 0.0);
  EXPECT_EQ(lammps.compute_vector("cowsome", WALL_CONTACT_COUNT), 3.0);
  EXPECT_EQ(lammps.compute_vector("cowsome", CONTACT_COUNT), 10.0);
  EXPECT_EQ(lammps.compute_vector("cow", Q), lammps.compute_vector("co", Q));
}

// The two counts of contacts (entries 14 and 15) are extensive, every other entry intensive.
TEST(ComputeContactOrder, OnlyTheContactCountsAreExtensive) {
  LammpsInstance lammps;
  lattice(lammps, "hex", 1.98);
  lammps.load_plugin();
  lammps.command("compute co all contactorder/atom");
  const LAMMPS_NS::Compute* compute = LAMMPS_NS::jamvib_compat::compute_by_id(lammps.lmp()->modify, "co");
  ASSERT_NE(compute, nullptr);
  ASSERT_EQ(compute->size_vector, NENTRIES);
  EXPECT_EQ(compute->extvector, -1);
  for (int entry = 0; entry < NENTRIES; ++entry)
    EXPECT_EQ(compute->extlist[entry], entry == CONTACT_COUNT || entry == WALL_CONTACT_COUNT ? 1 : 0)
        << "entry " << entry + 1;
}

TEST(ComputeContactOrder, WallsThatAreNoWallContactsAreALammpsErrorNamingTheFix) {
  auto setup = [](LammpsInstance& lammps) {
    lattice(lammps, "hex", 1.98);
    lammps.load_plugin();
  };
  {  // the keyword without IDs, or with one twice
    LammpsInstance lammps;
    setup(lammps);
    EXPECT_NE(error_of(lammps, "compute c all contactorder/atom walls").find("walls"), std::string::npos);
    EXPECT_NE(error_of(lammps, "compute c all contactorder/atom walls zmin 3").find("walls"), std::string::npos);
    EXPECT_NE(error_of(lammps, "compute c all contactorder/atom walls w w").find("twice"), std::string::npos);
  }
  {  // no fix of that ID (at init: the compute itself may come before its fixes)
    LammpsInstance lammps;
    setup(lammps);
    EXPECT_EQ(error_of(lammps, "compute c all contactorder/atom walls nowhere"), "");
    const std::string message = error_of(lammps, "run 0");
    EXPECT_NE(message.find("nowhere"), std::string::npos) << message;
    EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
  }
  {  // a fix of another style
    LammpsInstance lammps;
    setup(lammps);
    lammps.commands({"fix move all nve/sphere", "compute c all contactorder/atom walls move"});
    const std::string message = error_of(lammps, "run 0");
    EXPECT_NE(message.find("fix move has style nve/sphere"), std::string::npos) << message;
    EXPECT_NE(message.find("wall/gran"), std::string::npos) << message;
  }
  {  // a wall/gran fix without its contacts keyword
    LammpsInstance lammps;
    lammps.load_plugin();
    lammps.commands({"units lj", "dimension 2", "atom_style sphere", "boundary p f p", "comm_modify vel yes",
                     "region box block 0 10 0 10 -0.5 0.5", "create_box 1 box", "create_atoms 1 single 5 0.9 0",
                     "pair_style gran/hooke 1.0 NULL 0.5 NULL 0.0 0", "pair_coeff * *",
                     "fix floor all wall/gran hooke 1.0 NULL 0.5 NULL 0.0 0 yplane 0 NULL",
                     "compute c all contactorder/atom walls floor"});
    const std::string message = error_of(lammps, "run 0");
    EXPECT_NE(message.find("fix floor has no per-atom contacts"), std::string::npos) << message;
    EXPECT_NE(message.find("'contacts' keyword"), std::string::npos) << message;
  }
}
