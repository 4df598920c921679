// The analyzer's mechanics of a frame against LAMMPS's own, for every contact law the
// analyzer knows and with fix wall/gran walls, on 1 and 2 MPI ranks.
//
// Each case is a random bidisperse packing (radii 0.5 and 0.7, centres no closer than 0.6
// (r_i + r_j), so overlaps are large and many) with zero velocities and no friction, in
// LAMMPS (on MPI_COMM_WORLD, so 2 ranks split the box) under one pair style and a fix
// wall/gran of the same model on the non-periodic axis (2d: boundary p f p, floor and
// ceiling; 3d: boundary p p f, floor). LAMMPS writes the frame with the wall fix's contact
// columns at %.17g; the analyzer reads it (FrameStream with ContactModel::columns()) and
// its results are compared with LAMMPS's:
//
//  D  The stressed dynamical matrix (unit masses, rattlers kept), assembled distributed on
//     PETSC_COMM_WORLD and gathered, against the force Jacobian J = −∂F/∂x by central
//     differences of LAMMPS's total forces (pair + wall; `run 0 post no` per displacement).
//     The frame need not be at force balance: the Hessian of U is −∂F/∂x anywhere.
//     Step h = 1e-6 r_small. Truncation error: h²|F'''|/6. For Hooke, F''' comes from the
//     turning normal only (~f/r³): ~1e-13 relative. For Hertz (f ∝ δ^{3/2}), F''' ∝ δ^{-3/2}
//     blows up at small overlaps, so atoms in a pair (or a wall contact) whose |gap| is
//     below 1e-3 r_small (Hooke: 10 h) are left out of the comparison (their rows and
//     columns); then h² δ^{-3/2}/6 ≲ 4e-9 relative to the largest D (δ ~ 0.3 there).
//     Rounding error: ε Σ|f| / h ~ 2e-16 · O(1) / 5e-7 ~ 1e-9 relative. So 1e-6 of max|D|
//     bounds both by two orders of magnitude, and still catches a wrong law (a factor, a
//     missing stress term, a wall with a wrong R_eff: all O(1) relative). In 2d only the
//     x, y dofs are compared (LAMMPS's z forces vanish).
//  P  The contact pressure tensor (xx yy zz xy xz yz) against compute pressure NULL virial
//     (2d: volume = area), to 1e-10 of max |P_ab|: the same contacts summed in a different
//     order (~1e-15), plus ghost images x + L in LAMMPS vs minimum image here (an O(εL)
//     change of δ, ~1e-12 relative at the smallest overlaps). fix wall/gran adds no
//     virial, and the analyzer leaves walls out of P.
//  s  Per-atom stress against compute stress/atom NULL pair (−½ Σ_j r_ij f_ij, stress ×
//     volume), to 1e-10 of its largest entry, for the same reason.
//  Z  Per atom, the analyzer's contacts (particles + walls) equal stock compute contact/atom
//     + f_wall[1] exactly; so do Σ Z = ⟨Z⟩ N and the wall contact count.
//
// Cases (kCases): pair gran/hooke ↔ hooke(k_n), gran/hertz/history ↔ hertz(k_n), granular
// `hertz k` ↔ hertz(k), granular `hertz/material E damping ν` ↔ hertz_material(E, ν), in 2d,
// and gran/hertz/history and granular hertz/material in 3d. Measured with LAMMPS 4Feb2025:
// D ≲ 1e-9, P and s ≲ 2e-15 relative, on 1 and 2 ranks; the whole suite runs in ~1 s.
#include <gtest/gtest.h>
#include <mpi.h>
#include <petscmat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "input.h"
#include "lammps.h"
#include "library.h"

#include "jamvib/analyzer/structure/contact_network.hpp"
#include "jamvib/analyzer/vibrations/dynamical_matrix.hpp"
#include "jamvib/analyzer/io/frames.hpp"
#include "jamvib/analyzer/structure/structure.hpp"
#include "jamvib/core/contacts/contact_law.hpp"
#include "petsc_environment.h"

namespace {

constexpr double kSmall = 0.5, kLarge = 0.7;  // radii of types 2 and 1
constexpr double kStep = 1e-6 * kSmall;       // finite-difference step h

int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

struct Case {
  const char* name;
  int dimension;
  bool newton;
  std::string pair;         // pair_style + pair_coeff, ';'-separated
  std::string wall_model;   // fix wall/gran model and parameters
  bool ceiling;             // wall at the upper bound of the wall axis as well
  jamvib::core::ContactLaw law;
  unsigned seed;            // of the random positions
};
void PrintTo(const Case& c, std::ostream* out) { *out << c.name; }

// A quiet LAMMPS instance on MPI_COMM_WORLD, through its C++ API.
class Lammps {
 public:
  Lammps() {
    std::vector<std::string> words = {"jamvib-test", "-log", "none", "-screen", "none", "-nocite"};
    std::vector<char*> argv;
    for (auto& word : words) argv.push_back(word.data());
    lmp_ = new LAMMPS_NS::LAMMPS(static_cast<int>(argv.size()), argv.data(), MPI_COMM_WORLD);
  }
  ~Lammps() { delete lmp_; }
  Lammps(const Lammps&) = delete;
  Lammps& operator=(const Lammps&) = delete;

  void command(const std::string& line) { lmp_->input->one(line); }
  void* handle() const { return lmp_; }
  // Per-atom values by atom id (1..N), on every rank.
  std::vector<double> atoms(const char* name, int components) const {
    std::vector<double> v(static_cast<std::size_t>(lammps_get_natoms(lmp_)) * components);
    lammps_gather_atoms(lmp_, const_cast<char*>(name), 1, components, v.data());
    return v;
  }
  std::vector<double> per_atom(const char* name, int columns) const {
    std::vector<double> v(static_cast<std::size_t>(lammps_get_natoms(lmp_)) * columns);
    lammps_gather(lmp_, const_cast<char*>(name), 1, columns, v.data());
    return v;
  }

 private:
  LAMMPS_NS::LAMMPS* lmp_;
};

// Random sequential placement of n discs/spheres (types alternate 1, 2) in a box of side
// `side`, centres at least 0.6 (r_i + r_j) apart, inside [margin, side − margin] along the
// non-periodic last axis. The same numbers on every rank (same seed, same binary).
std::vector<double> random_positions(int dimension, int n, double side, unsigned seed) {
  std::mt19937_64 generator(seed);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * (generator() >> 11) * 0x1.0p-53; };
  const int wall_axis = dimension - 1;
  const double margin = 0.02;
  std::vector<double> x;
  for (int i = 0; i < n; ++i) {
    const double ri = i % 2 == 0 ? kLarge : kSmall;
    for (int attempt = 0;; ++attempt) {
      if (attempt > 100000) throw std::runtime_error("random_positions: box too full");
      std::array<double, 3> p{0.0, 0.0, 0.0};
      for (int d = 0; d < dimension; ++d) p[d] = d == wall_axis ? uniform(margin, side - margin) : uniform(0.0, side);
      bool free = true;
      for (int j = 0; j < i && free; ++j) {
        const double rj = j % 2 == 0 ? kLarge : kSmall;
        double r2 = 0.0;
        for (int d = 0; d < dimension; ++d) {
          double s = p[d] - x[3 * j + d];
          if (d != wall_axis) s -= side * std::round(s / side);
          r2 += s * s;
        }
        free = r2 >= std::pow(0.6 * (ri + rj), 2);
      }
      if (free) {
        x.insert(x.end(), p.begin(), p.end());
        break;
      }
    }
  }
  return x;
}

// The assembled matrix, gathered densely on every rank (rows and columns in block-row order).
std::vector<double> gather_dense(Mat matrix, int dofs) {
  std::vector<double> local(static_cast<std::size_t>(dofs) * dofs, 0.0), all(local.size());
  PetscInt first = 0, last = 0;
  MatGetOwnershipRange(matrix, &first, &last);
  for (PetscInt row = first; row < last; ++row) {
    PetscInt count = 0;
    const PetscInt* columns = nullptr;
    const PetscScalar* values = nullptr;
    MatGetRow(matrix, row, &count, &columns, &values);
    for (PetscInt k = 0; k < count; ++k) local[static_cast<std::size_t>(row) * dofs + columns[k]] = values[k];
    MatRestoreRow(matrix, row, &count, &columns, &values);
  }
  MPI_Allreduce(local.data(), all.data(), static_cast<int>(all.size()), MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  return all;
}

class ContactLawVersusLammps : public ::testing::TestWithParam<Case> {};

TEST_P(ContactLawVersusLammps, MatrixStressAndContactsEqualLammps) {
  const Case& c = GetParam();
  const auto started = std::chrono::steady_clock::now();
  const int dim = c.dimension, wall_axis = dim - 1;
  const int n = dim == 2 ? 64 : 60;
  // Packing fraction 0.9 (2d) / 0.65 (3d) of the box: overlaps everywhere.
  const double measure = dim == 2 ? (n / 2) * M_PI * (kLarge * kLarge + kSmall * kSmall)
                                  : (n / 2) * (4.0 / 3.0) * M_PI * (std::pow(kLarge, 3) + std::pow(kSmall, 3));
  const double side = std::pow(measure / (dim == 2 ? 0.9 : 0.65), 1.0 / dim);
  const std::vector<double> x0 = random_positions(dim, n, side, c.seed);
  int pid = static_cast<int>(getpid());
  MPI_Bcast(&pid, 1, MPI_INT, 0, MPI_COMM_WORLD);
  const std::string dump = "/tmp/jamvib-contact-laws-" + std::to_string(pid) + "-" + c.name + ".dump";

  // a. LAMMPS: the frame, its pressure, per-atom stress and contacts.
  Lammps lammps;
  char box[160];
  if (dim == 2)
    std::snprintf(box, sizeof box, "region box block 0 %.17g 0 %.17g -0.5 0.5", side, side);
  else
    std::snprintf(box, sizeof box, "region box block 0 %.17g 0 %.17g 0 %.17g", side, side, side);
  char wall[160];
  if (c.ceiling)
    std::snprintf(wall, sizeof wall, "%s 0.0 %.17g contacts", dim == 2 ? "yplane" : "zplane", side);
  else
    std::snprintf(wall, sizeof wall, "%s 0.0 NULL contacts", dim == 2 ? "yplane" : "zplane");
  for (const std::string& line :
       {std::string("units lj"), "dimension " + std::to_string(dim), std::string("atom_style sphere"),
        std::string("atom_modify map array"), std::string(dim == 2 ? "boundary p f p" : "boundary p p f"),
        std::string(c.newton ? "newton on" : "newton off"), std::string("comm_modify vel yes"), std::string(box),
        std::string("create_box 2 box")})
    lammps.command(line);
  std::vector<LAMMPS_NS::tagint> ids(n);
  std::vector<int> types(n);
  for (int i = 0; i < n; ++i) {
    ids[i] = i + 1;
    types[i] = i % 2 == 0 ? 1 : 2;
  }
  ASSERT_EQ(lammps_create_atoms(lammps.handle(), n, ids.data(), types.data(), x0.data(), nullptr, nullptr, 0), n);
  for (const std::string& line :
       {std::string("set type 1 diameter ") + std::to_string(2 * kLarge),
        std::string("set type 2 diameter ") + std::to_string(2 * kSmall), std::string("set group all density 1.0"),
        std::string("velocity all set 0.0 0.0 0.0"), std::string("neighbor 0.3 bin")})
    lammps.command(line);
  for (std::size_t at = 0, next; at < c.pair.size(); at = next + 1) {
    next = c.pair.find(';', at);
    if (next == std::string::npos) next = c.pair.size();
    lammps.command(c.pair.substr(at, next - at));
  }
  lammps.command("fix wall all wall/gran " + c.wall_model + " " + wall);
  lammps.command("compute st all stress/atom NULL pair");
  lammps.command("compute press all pressure NULL virial");
  lammps.command("compute cn all contact/atom");
  lammps.command("run 0 post no");
  ASSERT_EQ(lammps_get_natoms(lammps.handle()), n) << "atoms lost";
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const int owned_atoms = *static_cast<int*>(lammps_extract_global(lammps.handle(), "nlocal"));
  EXPECT_GT(owned_atoms, 0) << "LAMMPS gives rank " << rank() << " no atoms";
  lammps.command("write_dump all custom " + dump +
                 " id type x y z radius f_wall[1] f_wall[5] f_wall[6] f_wall[7] modify format float %.17g");
  const std::vector<double> stress_lammps = lammps.per_atom("c_st", 6), contacts_lammps = lammps.per_atom("c_cn", 1);
  std::array<double, 6> pressure_lammps{};
  {
    const auto* values = static_cast<const double*>(
        lammps_extract_compute(lammps.handle(), "press", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR));
    ASSERT_NE(values, nullptr);
    std::copy(values, values + 6, pressure_lammps.begin());
  }
  MPI_Barrier(MPI_COMM_WORLD);  // rank 0 has written the dump

  // b. The analyzer on the dump.
  jamvib::ContactModel model{c.law, {}, {"wall"}};
  jamvib::Frame frame;
  {
    jamvib::FrameStream stream({dump}, jamvib::ReadOptions{dim, model.columns()});
    ASSERT_TRUE(jamvib::find_frame(stream, -1, frame));
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank() == 0) std::remove(dump.c_str());
  ASSERT_EQ(frame.size(), static_cast<std::size_t>(n));
  ASSERT_EQ(frame.dimension, dim);
  jamvib::DynamicalMatrixOptions matrix_options;
  matrix_options.contacts = model;
  matrix_options.stressed = true;
  matrix_options.remove_rattlers = false;
  const jamvib::DynamicalMatrix matrix(PETSC_COMM_WORLD, frame, matrix_options);
  ASSERT_EQ(matrix.particles().size(), static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) ASSERT_EQ(matrix.particles()[k], k);
  const int dofs = dim * n;
  {
    PetscInt first = 0, last = 0;
    MatGetOwnershipRange(matrix.matrix(), &first, &last);
    EXPECT_GT(last, first) << "PETSc gives rank " << rank() << " no rows";
  }
  const std::vector<double> D = gather_dense(matrix.matrix(), dofs);
  // The same walls as planes at the box bounds (--wall ylo [yhi]) give the same matrix: the
  // separations differ from the fix's wall points only by the rounding of x − dx.
  {
    const std::string axis(1, dim == 2 ? 'y' : 'z');
    jamvib::DynamicalMatrixOptions planes = matrix_options;
    planes.contacts.wall_fixes.clear();
    planes.contacts.walls.push_back(jamvib::WallPlane::parse(axis + "lo"));
    if (c.ceiling) planes.contacts.walls.push_back(jamvib::WallPlane::parse(axis + "hi"));
    const std::vector<double> from_planes =
        gather_dense(jamvib::DynamicalMatrix(PETSC_COMM_WORLD, frame, planes).matrix(), dofs);
    double largest = 0.0, difference = 0.0;
    for (std::size_t e = 0; e < D.size(); ++e) {
      largest = std::max(largest, std::fabs(D[e]));
      difference = std::max(difference, std::fabs(D[e] - from_planes[e]));
    }
    EXPECT_LE(difference, 1e-12 * largest) << "walls as planes against the fix's contacts";
  }
  jamvib::StructureOptions structure_options;
  structure_options.contacts = model;
  jamvib::StructurePerAtom per_atom;
  const jamvib::StructureResult structure = jamvib::analyse_structure(frame, structure_options, &per_atom);

  // Atoms in a pair or wall contact within `near` of touching: left out of the D comparison.
  const double near = c.law.kind() == jamvib::core::ContactLaw::Kind::Hertz ? 1e-3 * kSmall : 10 * kStep;
  std::vector<char> excluded(n, 0);
  int wall_contacts = 0, floor_contacts = 0;
  double smallest_overlap = INFINITY, largest_overlap = 0.0;  // of the contacts compared, for the report
  auto record = [&](double overlap) {
    if (overlap >= near) smallest_overlap = std::min(smallest_overlap, overlap);
    largest_overlap = std::max(largest_overlap, overlap);
  };
  for (int k = 0; k < n; ++k) {
    const auto& p = frame.positions[k];
    const double r = frame.radii[k];
    for (double distance : {p[wall_axis], c.ceiling ? side - p[wall_axis] : INFINITY}) {
      if (std::fabs(distance - r) < near) excluded[k] = 1;
      record(r - distance);
    }
    for (int l = 0; l < k; ++l) {
      double r2 = 0.0;
      for (int d = 0; d < dim; ++d) {
        double s = p[d] - frame.positions[l][d];
        if (d != wall_axis) s -= side * std::round(s / side);
        r2 += s * s;
      }
      if (std::fabs(std::sqrt(r2) - r - frame.radii[l]) < near) excluded[k] = excluded[l] = 1;
      record(r + frame.radii[l] - std::sqrt(r2));
    }
    if (frame.columns[0][k] == 1.0) {
      ++wall_contacts;
      if (p[wall_axis] < 0.5 * side) ++floor_contacts;
    }
  }
  const int left_out = static_cast<int>(std::count(excluded.begin(), excluded.end(), 1));
  EXPECT_GE(floor_contacts, 2) << "too few discs overlap the floor";
  EXPECT_LE(left_out, n / 10) << "too many atoms near touching";

  // c. −∂F/∂x by central differences of LAMMPS's forces, columns in id order.
  std::vector<double> J(static_cast<std::size_t>(dofs) * dofs, 0.0);  // J[(id row) * dofs + (id column)]
  const std::vector<double> start = lammps.atoms("x", 3);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < dim; ++a) {
      std::array<std::vector<double>, 2> force;
      for (int side_of = 0; side_of < 2; ++side_of) {
        std::vector<double> x = start;
        x[3 * i + a] += side_of == 0 ? kStep : -kStep;
        lammps_scatter_atoms(lammps.handle(), const_cast<char*>("x"), 1, 3, x.data());
        lammps.command("run 0 post no");
        force[side_of] = lammps.atoms("f", 3);
      }
      for (int j = 0; j < n; ++j)
        for (int b = 0; b < dim; ++b)
          J[static_cast<std::size_t>(dim * j + b) * dofs + dim * i + a] =
              -(force[0][3 * j + b] - force[1][3 * j + b]) / (2 * kStep);
    }
  double D_scale = 0.0, D_gap = 0.0;
  for (double v : D) D_scale = std::max(D_scale, std::fabs(v));
  for (int k = 0; k < n; ++k)
    for (int l = 0; l < n; ++l) {
      if (excluded[k] || excluded[l]) continue;
      const auto ik = frame.ids[k] - 1, il = frame.ids[l] - 1;
      for (int b = 0; b < dim; ++b)
        for (int a = 0; a < dim; ++a)
          D_gap = std::max(D_gap, std::fabs(D[static_cast<std::size_t>(dim * k + b) * dofs + dim * l + a] -
                                            J[static_cast<std::size_t>(dim * ik + b) * dofs + dim * il + a]));
    }
  ASSERT_GT(D_scale, 0.0);
  EXPECT_LE(D_gap, 1e-6 * D_scale) << c.name << ": dynamical matrix vs LAMMPS's force Jacobian";

  // d. Pressure tensor and per-atom stress.
  double P_scale = 0.0, P_gap = 0.0;
  for (int q = 0; q < 6; ++q) P_scale = std::max(P_scale, std::fabs(pressure_lammps[q]));
  ASSERT_GT(P_scale, 0.0);
  for (int q = 0; q < 6; ++q) {
    P_gap = std::max(P_gap, std::fabs(structure.pressure_tensor[q] - pressure_lammps[q]));
    EXPECT_NEAR(structure.pressure_tensor[q], pressure_lammps[q], 1e-10 * P_scale) << c.name << ": P component " << q;
  }
  EXPECT_NEAR(structure.pressure, (pressure_lammps[0] + pressure_lammps[1] + pressure_lammps[2]) / dim, 1e-10 * P_scale);
  double s_scale = 0.0, s_gap = 0.0;
  for (double v : stress_lammps) s_scale = std::max(s_scale, std::fabs(v));
  ASSERT_GT(s_scale, 0.0);
  ASSERT_EQ(per_atom.stress.size(), static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    for (int q = 0; q < 6; ++q)
      s_gap = std::max(s_gap, std::fabs(per_atom.stress[k][q] - stress_lammps[6 * (frame.ids[k] - 1) + q]));
  EXPECT_LE(s_gap, 1e-10 * s_scale) << c.name << ": per-atom stress vs compute stress/atom";

  // e. Contacts: particles (compute contact/atom) + the wall fix's flag.
  double z_total = 0.0;
  for (int k = 0; k < n; ++k) {
    const double lammps_z = contacts_lammps[frame.ids[k] - 1] + frame.columns[0][k];
    z_total += lammps_z;
    EXPECT_EQ(per_atom.contacts[k], lammps_z) << c.name << ": atom " << frame.ids[k];
  }
  EXPECT_NEAR(structure.summary.z_mean * n, z_total, 1e-9 * z_total);
  EXPECT_EQ(structure.summary.wall_contacts, wall_contacts);

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (rank() == 0)
    std::printf("[ %s, %d rank(s) ] max|D-J|/max|D| = %.2e (%d of %d atoms left out), max|dP|/max|P| = %.2e, "
                "max|ds|/max|s| = %.2e, Z = %.4f, %d wall contacts, overlaps %.1e..%.2f, %.2f s\n",
                c.name, ranks, D_gap / D_scale, left_out, n, P_gap / P_scale, s_gap / s_scale, structure.summary.z_mean,
                wall_contacts, smallest_overlap, largest_overlap, seconds);
}

using jamvib::core::ContactLaw;
const Case kCases[] = {
    {"hooke_2d", 2, true, "pair_style gran/hooke 1000.0 NULL 0.0 NULL 0.0 0;pair_coeff * *",
     "hooke 1000.0 NULL 0.0 NULL 0.0 0", true, ContactLaw::hooke(1000.0), 11u},
    {"hertz_history_2d", 2, false, "pair_style gran/hertz/history 1000.0 NULL 0.0 NULL 0.0 0;pair_coeff * *",
     "hertz/history 1000.0 NULL 0.0 NULL 0.0 0", true, ContactLaw::hertz(1000.0), 12u},
    {"granular_hertz_2d", 2, true,
     "pair_style granular;pair_coeff * * hertz 1000.0 0.5 tangential linear_nohistory 0.0 0.0",
     "granular hertz 1000.0 0.5 tangential linear_nohistory 0.0 0.0", true, ContactLaw::hertz(1000.0), 13u},
    {"granular_hertz_material_2d", 2, false,
     "pair_style granular;pair_coeff * * hertz/material 1000.0 0.5 0.3 tangential linear_nohistory 0.0 0.0",
     "granular hertz/material 1000.0 0.5 0.3 tangential linear_nohistory 0.0 0.0", true,
     ContactLaw::hertz_material(1000.0, 0.3), 14u},
    {"hertz_history_3d", 3, true, "pair_style gran/hertz/history 1000.0 NULL 0.0 NULL 0.0 0;pair_coeff * *",
     "hertz/history 1000.0 NULL 0.0 NULL 0.0 0", false, ContactLaw::hertz(1000.0), 15u},
    {"granular_hertz_material_3d", 3, false,
     "pair_style granular;pair_coeff * * hertz/material 1000.0 0.5 0.3 tangential linear_nohistory 0.0 0.0",
     "granular hertz/material 1000.0 0.5 0.3 tangential linear_nohistory 0.0 0.0", false,
     ContactLaw::hertz_material(1000.0, 0.3), 16u},
};

INSTANTIATE_TEST_SUITE_P(Laws, ContactLawVersusLammps, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

}  // namespace
