// Elastic constants (mechanics/moduli.hpp) against closed forms and exact invariances, on
// 1 and 2 MPI ranks.
//
// Closed forms: a compressed crystal of equal discs (triangular, 2d) or spheres (fcc, 3d)
// with nearest-neighbour contacts at spacing a, force f and stiffness k of the law at
// δ = 2r − a. Every site is a centre of inversion, so Ξ = 0 and the nonaffine part vanishes
// exactly; the Born sums over the shell (triangular: Σ n_x⁴ = 9/4, Σ n_x² n_y² = 3/4; fcc:
// Σ n_x⁴ = 2, Σ n_x² n_y² = 1) with w = ½ (k a² + f a)/v (v the volume per particle) and the
// pressure p = (1/2v) Σ f a / d give
//   triangular  C11 = C22 = 9w/4 − p, C12 = 3w/4 + p, C33 = 3w/4 − p   (B = 3w/2, G = 3w/4 − p)
//   fcc         C11 = 2w − p, C12 = w + p, C44 = w − p
// (the Birch prestress term p(δ_αβ δ_γδ − δ_αγ δ_βδ − δ_αδ δ_βγ); at p = 0 the triangular
// network's known B = √3 k/2, G = √3 k/4). The compressed square lattice is unstable (its
// contacts push sideways with no spring to resist) and must say so with NaN.
//
// Invariances on a disordered packing at force balance (LAMMPS FIRE, the packings fixture;
// a periodic box cannot be rotated by a general angle, so the reflections and the swap stand
// for rotations, and LAMMPS's shears in test_moduli_vs_lammps.py for the rest):
// reflecting x and swapping x ↔ y transform the tensor exactly (C13, C23 change sign; C11 ↔
// C22 and C13 ↔ C23); doubling every length and tripling k_n multiplies C by 3 (C ∝ k_n
// L^{2−d}); a rattler changes nothing; the nonaffine part is negative semidefinite
// (−Ξᵀ H⁺ Ξ with H ⪰ 0). Tolerances are relative to the largest |C|: 1e-12 for the crystals
// (a few sums of O(1) terms), 1e-9 for the packing (solves of residual ~1e-14 on a Hessian
// whose condition is ~1e4 at this compression, measured).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/mechanics/moduli.hpp"
#include "packings.h"
#include "petsc_environment.h"

namespace {

using jamvib::ModuliOptions;
using jamvib::ModuliResult;
using jamvib::core::ContactLaw;

double largest(const std::vector<double>& values) {
  double out = 0.0;
  for (double v : values) out = std::max(out, std::abs(v));
  return out;
}

// (f, k) of a law at overlap δ between equal particles of radius r.
std::pair<double, double> force_and_stiffness(const ContactLaw& law, double overlap, double radius) {
  const jamvib::core::ContactResponse response = law.at(overlap, radius, radius);
  return {response.force, response.stiffness};
}

void expect_tensor(const std::vector<double>& got, const std::vector<double>& expected, double tolerance) {
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t k = 0; k < got.size(); ++k) EXPECT_NEAR(got[k], expected[k], tolerance) << "entry " << k;
}

ModuliResult moduli_of(const jamvib::Frame& frame, const ContactLaw& law) {
  ModuliOptions options;
  options.contacts.law = law;
  return jamvib::elastic_moduli(PETSC_COMM_WORLD, frame, options);
}

class CrystalModuli : public ::testing::TestWithParam<int> {};  // 0: hooke, 1: hertz

ContactLaw law_of(int which) { return which == 0 ? ContactLaw::hooke(7.0) : ContactLaw::hertz(7.0); }

TEST_P(CrystalModuli, TriangularEqualsTheClosedForm) {
  const double radius = 0.5, spacing = 0.97;
  const ContactLaw law = law_of(GetParam());
  const ModuliResult result = moduli_of(jamvib::testing::triangular_crystal(6, spacing, radius), law);
  ASSERT_EQ(result.status, ModuliResult::Status::Stable) << result.reason;
  const auto [f, k] = force_and_stiffness(law, 2 * radius - spacing, radius);
  const double area = std::sqrt(3.0) / 2.0 * spacing * spacing;
  const double w = 0.5 * (k * spacing * spacing + f * spacing) / area;
  const double p = 3.0 * f * spacing / (2.0 * area);
  const std::vector<double> expected{9 * w / 4 - p, 3 * w / 4 + p, 0, 3 * w / 4 + p, 9 * w / 4 - p, 0, 0, 0, 3 * w / 4 - p};
  const double tolerance = 1e-12 * largest(expected);
  expect_tensor(result.total, expected, tolerance);
  expect_tensor(result.affine, expected, tolerance);
  expect_tensor(result.nonaffine, std::vector<double>(9, 0.0), tolerance);
  EXPECT_NEAR(result.pressure, p, 1e-12 * p);
  EXPECT_NEAR(result.total_moduli.bulk, 1.5 * w, tolerance);
  EXPECT_NEAR(result.total_moduli.shear_simple, 0.75 * w - p, tolerance);
  EXPECT_NEAR(result.total_moduli.shear_pure, 0.75 * w - p, tolerance);
  EXPECT_EQ(result.particles, 72);
  EXPECT_EQ(result.contacts, 3u * 72u);
  for (double residual : result.relative_residuals) EXPECT_LT(residual, 1e-12);
}

TEST_P(CrystalModuli, FccEqualsTheClosedForm) {
  const double radius = 0.5, spacing = 0.96;
  const ContactLaw law = law_of(GetParam());
  const ModuliResult result = moduli_of(jamvib::testing::fcc_crystal(3, spacing, radius), law);
  ASSERT_EQ(result.status, ModuliResult::Status::Stable) << result.reason;
  const auto [f, k] = force_and_stiffness(law, 2 * radius - spacing, radius);
  const double volume = spacing * spacing * spacing / std::sqrt(2.0);
  const double w = 0.5 * (k * spacing * spacing + f * spacing) / volume;
  const double p = 2.0 * f * spacing / volume;
  std::vector<double> expected(36, 0.0);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) expected[6 * a + b] = a == b ? 2 * w - p : w + p;
  for (int a = 3; a < 6; ++a) expected[6 * a + a] = w - p;
  const double tolerance = 1e-12 * largest(expected);
  expect_tensor(result.total, expected, tolerance);
  expect_tensor(result.nonaffine, std::vector<double>(36, 0.0), tolerance);
  EXPECT_NEAR(result.total_moduli.bulk, (3 * (2 * w - p) + 6 * (w + p)) / 9, tolerance);
  EXPECT_NEAR(result.total_moduli.shear, (3 * (2 * w - p) - 3 * (w + p) + 9 * (w - p)) / 15, tolerance);
}

INSTANTIATE_TEST_SUITE_P(Laws, CrystalModuli, ::testing::Values(0, 1));

// C ∝ k_n L^{2−d} for the linear law: in 3d, doubling every length (exact in binary) halves
// the constants.
TEST(Moduli, ThreeDimensionalConstantsScaleAsOneOverLength) {
  const ModuliResult base = moduli_of(jamvib::testing::fcc_crystal(3, 0.96, 0.5), ContactLaw::hooke(1.0));
  const ModuliResult doubled = moduli_of(jamvib::testing::fcc_crystal(3, 1.92, 1.0), ContactLaw::hooke(1.0));
  std::vector<double> half(base.total);
  for (double& v : half) v *= 0.5;
  expect_tensor(doubled.total, half, 1e-13 * largest(base.total));
}

TEST(Moduli, ARattlerChangesNothing) {
  jamvib::Frame crystal = jamvib::testing::triangular_crystal(6, 0.97, 0.5);
  const ModuliResult alone = moduli_of(crystal, ContactLaw::hooke(1.0));
  // A small disc in a hole of the lattice, touching nothing.
  jamvib::testing::add_disc(crystal, 0.97 * 0.5, 0.97 * std::sqrt(3.0) / 6.0, 0.05);
  const ModuliResult with = moduli_of(crystal, ContactLaw::hooke(1.0));
  EXPECT_EQ(with.rattlers, 1);
  expect_tensor(with.total, alone.total, 1e-14 * largest(alone.total));
}

TEST(Moduli, TheCompressedSquareLatticeIsUnstable) {
  jamvib::Frame frame = jamvib::testing::empty_box(8 * 0.95);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) jamvib::testing::add_disc(frame, 0.95 * i, 0.95 * j, 0.5, 1);
  const ModuliResult result = moduli_of(frame, ContactLaw::hooke(1.0));
  EXPECT_EQ(result.status, ModuliResult::Status::Unstable);
  EXPECT_GT(result.negative, 0);
  EXPECT_NE(result.reason.find("negative eigenvalues"), std::string::npos) << result.reason;
  for (double v : result.total) EXPECT_TRUE(std::isnan(v));
  EXPECT_TRUE(std::isnan(result.total_moduli.shear));
  EXPECT_FALSE(std::isnan(result.affine[0]));  // the affine part is still defined
}

TEST(Moduli, RefusesWallsAndOpenBoxes) {
  jamvib::Frame frame = jamvib::testing::triangular_crystal(4, 0.97, 0.5);
  ModuliOptions options;
  options.contacts.walls.push_back(jamvib::WallPlane::parse("ylo"));
  EXPECT_THROW(jamvib::elastic_moduli(PETSC_COMM_WORLD, frame, options), jamvib::UsageError);
  frame.box.periodic[1] = false;
  EXPECT_THROW(jamvib::elastic_moduli(PETSC_COMM_WORLD, frame, ModuliOptions{}), jamvib::InputError);
}

#ifdef JAMVIB_JAMMED_DUMP
jamvib::Frame jammed_frame() {
  jamvib::FrameStream stream({JAMVIB_JAMMED_DUMP});
  jamvib::Frame frame;
  EXPECT_TRUE(stream.next(frame));
  return frame;
}

// Voigt entry (I, J) of a 3×3 row-major tensor.
double at(const std::vector<double>& c, int i, int j) { return c[3 * i + j]; }

TEST(ModuliJammed, TransformLikeATensorAndScale) {
  const jamvib::Frame frame = jammed_frame();
  const ModuliResult base = moduli_of(frame, ContactLaw::hooke(1.0));
  ASSERT_EQ(base.status, ModuliResult::Status::Stable) << base.reason;
  const double tolerance = 1e-9 * largest(base.total);

  jamvib::Frame reflected = frame;  // x → lo + hi − x
  for (auto& x : reflected.positions) x[0] = 2 * frame.box.lo[0] + frame.box.length[0] - x[0];
  const ModuliResult r = moduli_of(reflected, ContactLaw::hooke(1.0));
  const std::vector<double> sign{1, 1, -1, 1, 1, -1, -1, -1, 1};
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(r.total[k], sign[k] * base.total[k], tolerance) << k;

  jamvib::Frame swapped = frame;  // x ↔ y
  std::swap(swapped.box.lo[0], swapped.box.lo[1]);
  std::swap(swapped.box.length[0], swapped.box.length[1]);
  for (auto& x : swapped.positions) std::swap(x[0], x[1]);
  const ModuliResult s = moduli_of(swapped, ContactLaw::hooke(1.0));
  const int image[3] = {1, 0, 2};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(at(s.total, image[i], image[j]), at(base.total, i, j), tolerance);

  jamvib::Frame doubled = frame;  // lengths × 2 (exact in binary), k_n × 3: C × 3 in 2d
  doubled.box.lo *= 2.0;
  doubled.box.length *= 2.0;
  for (auto& x : doubled.positions)
    for (double& c : x) c *= 2.0;
  for (double& radius : doubled.radii) radius *= 2.0;
  const ModuliResult d = moduli_of(doubled, ContactLaw::hooke(3.0));
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(d.total[k], 3.0 * base.total[k], 3.0 * tolerance) << k;
}

TEST(ModuliJammed, TheNonaffinePartIsNegativeSemidefinite) {
  const ModuliResult result = moduli_of(jammed_frame(), ContactLaw::hertz(1.0));
  ASSERT_EQ(result.status, ModuliResult::Status::Stable) << result.reason;
  // For any strain e, eᵀ C^na e = −(Ξe)ᵀ H⁺ (Ξe)/V ≤ 0: random strains, and the axes.
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  const double scale = largest(result.nonaffine);
  EXPECT_GT(scale, 0.0);
  for (int trial = 0; trial < 50; ++trial) {
    double e[3] = {normal(rng), normal(rng), normal(rng)}, form = 0.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) form += e[i] * at(result.nonaffine, i, j) * e[j];
    EXPECT_LE(form, 1e-12 * scale);
  }
  EXPECT_LT(result.total_moduli.shear, result.affine_moduli.shear);
  EXPECT_LT(result.asymmetry, 1e-10);
}
#endif

}  // namespace
