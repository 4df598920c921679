// The dynamical matrix blocks against a central finite-difference Hessian of the
// harmonic contact energy, the translational sum rule and symmetry.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <random>

#include "jamvib/core/contacts/contact_search.hpp"
#include "jamvib/core/geometry/geometry.hpp"
#include "jamvib/core/mechanics/hessian.hpp"

using namespace jamvib::core;

namespace {
constexpr int D = 2;

struct Packing {
  std::vector<Vector<D>> x;
  std::vector<double> r;
  Box<D> box;
};

Packing random_packing(int n, double phi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Packing p;
  double area = 0;
  for (int i = 0; i < n; ++i) {
    p.r.push_back(i % 2 ? 1.0 : 0.73);
    area += pi * p.r.back() * p.r.back();
  }
  const double L = std::sqrt(area / phi);
  p.box.length.setConstant(L);
  p.box.periodic.fill(true);
  for (int i = 0; i < n; ++i) p.x.emplace_back(L * u(rng), L * u(rng));
  return p;
}

// Gradient of U = Σ_pairs ½ k δ² (δ > 0), each pair once, by direct pair search.
Eigen::VectorXd gradient(const Packing& p, const Eigen::VectorXd& flat, double k) {
  const int n = static_cast<int>(p.r.size());
  Eigen::VectorXd g = Eigen::VectorXd::Zero(D * n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Vector<D> s = p.box.minimum_image(flat.segment<D>(D * j) - flat.segment<D>(D * i));
      const double dist = s.norm(), delta = p.r[i] + p.r[j] - dist;
      if (delta <= 0) continue;
      const Vector<D> force_on_j = k * delta * s / dist;  // repulsion pushes j away from i
      g.segment<D>(D * j) -= force_on_j;
      g.segment<D>(D * i) += force_on_j;
    }
  return g;
}

Eigen::MatrixXd assembled(const Packing& p, double k, bool stressed) {
  ContactGraph<D> graph;
  find_contacts(p.x, p.r, p.box, 0.0, graph);
  const int n = static_cast<int>(p.r.size());
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(D * n, D * n);
  for_each_block(graph, static_cast<const ContactGraph<D>*>(nullptr), ContactLaw::hooke(k), p.r, stressed, {},
                 [&](int i, int j, const Block<D>& b) { h.block<D, D>(D * i, D * j) += b; });
  return h;
}
}  // namespace

// H = ∂g/∂x by central differences of the analytic gradient: error O(h²·U'''') ~ 1e-8
// relative for h = 1e-5 r; the tolerance 1e-6 × ‖H‖ leaves room for round-off ε‖g‖/h.
TEST(Hessian, EqualsFiniteDifferenceOfTheContactEnergy) {
  const Packing p = random_packing(60, 0.88, 3);
  const double k = 2.5;
  const Eigen::MatrixXd h = assembled(p, k, true);
  Eigen::VectorXd flat(D * p.x.size());
  for (std::size_t i = 0; i < p.x.size(); ++i) flat.segment<D>(D * i) = p.x[i];
  const double step = 1e-5;
  Eigen::MatrixXd fd(h.rows(), h.cols());
  for (int c = 0; c < flat.size(); ++c) {
    Eigen::VectorXd plus = flat, minus = flat;
    plus[c] += step;
    minus[c] -= step;
    fd.col(c) = (gradient(p, plus, k) - gradient(p, minus, k)) / (2 * step);
  }
  const double scale = h.cwiseAbs().maxCoeff();
  EXPECT_GT(scale, 0.0);
  EXPECT_LT((h - fd).cwiseAbs().maxCoeff(), 1e-6 * scale);
}

TEST(Hessian, SumRuleSymmetryAndUnstressedLimit) {
  const Packing p = random_packing(200, 0.9, 4);
  const Eigen::MatrixXd h = assembled(p, 1.0, true), plain = assembled(p, 1.0, false);
  const double norm = h.cwiseAbs().rowwise().sum().maxCoeff();
  for (int row = 0; row < h.rows(); ++row) {
    double sum = 0.0;  // rigid translation along the row's axis: Σ_j D_(i,a),(j,a) = 0
    for (int col = row % D; col < h.cols(); col += D) sum += h(row, col);
    ASSERT_LT(std::fabs(sum), 1e-13 * norm);
  }
  EXPECT_LT((h - h.transpose()).cwiseAbs().maxCoeff(), 1e-15 * norm);
  // The unstressed matrix is positive semi-definite; the stressed one differs by the
  // (positive) tangential term only.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(plain);
  EXPECT_GT(eigen.eigenvalues().minCoeff(), -1e-12 * norm);
  EXPECT_GT((h - plain).norm(), 0.0);
}

// The block depends on the law only through its response: −k n⊗n along the normal and the
// tension f/r across it, whatever law produced f and k.
TEST(Hessian, BlockFromTheLawsForceAndStiffness) {
  ContactGraph<D>::Contact contact{1, Vector<D>(0.6, 0.8), 2.0, 0.01};
  const ContactResponse response{3.0, 5.0, 0.0};
  const Block<D> nn = contact.normal * contact.normal.transpose();
  const Block<D> expected = -5.0 * nn + 1.5 * (Block<D>::Identity() - nn);
  EXPECT_LT((contact_block<D>(contact, response, true) - expected).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((contact_block<D>(contact, response, false) + 5.0 * nn).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_EQ(contact_block<D>(contact, ContactResponse{}, true), Block<D>::Zero());
}

namespace {
// The energy of a Hertzian packing in a channel with flat walls y = 0 and y = L (x
// periodic): U = Σ_pairs U(δ_ij) + Σ_{i, walls} U(r_i − |y_i − y_w|), each U from the law's
// closed form 0.4 k_n √(R_eff δ) δ², with R_eff = r_i at a wall, computed here pair by pair.
double channel_energy(const Packing& p, const Eigen::VectorXd& flat, const ContactLaw& law, double height) {
  const int n = static_cast<int>(p.r.size());
  double energy = 0.0;
  auto hertz = [&](double delta, double reduced) {
    return delta > 0 ? 0.4 * law.normal_stiffness() * std::sqrt(reduced * delta) * delta * delta : 0.0;
  };
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Vector<D> s = p.box.minimum_image(flat.segment<D>(D * j) - flat.segment<D>(D * i));
      energy += hertz(p.r[i] + p.r[j] - s.norm(), p.r[i] * p.r[j] / (p.r[i] + p.r[j]));
    }
    energy += hertz(p.r[i] - std::abs(flat[D * i + 1]), p.r[i]) + hertz(p.r[i] - std::abs(height - flat[D * i + 1]), p.r[i]);
  }
  return energy;
}
}  // namespace

// With walls and the Hertzian law the assembled Hessian equals a central second difference
// of the energy above (an independent evaluation: no contact graph, no law object's
// derivatives). Truncation (h²/12) U'''' is (h/δ)²/48 of a contact's own stiffness
// k(δ) ∝ √δ for U ∝ δ^{5/2}; with h = 1e-4 and every gap or overlap kept ≥ 5e-3 = 50 h
// (discs nearer touching are moved) that is ≤ 1.3e-5 k(5e-3) ≤ 2e-6 ‖H‖, since k(5e-3)
// ≤ 0.13 of the stiffest contact's (δ ≳ 0.3 here); rounding ε U / h² ≈ 1e-8 ‖H‖.
// Tolerance 1e-5 ‖H‖. The wall-free axis x keeps its translation as a null vector; y has
// none.
TEST(Hessian, HertzianChannelWithWallsEqualsTheSecondDifferenceOfItsEnergy) {
  Packing p = random_packing(40, 0.85, 11);
  const double height = p.box.length[1];
  p.box.periodic = {true, false};
  const ContactLaw law = ContactLaw::hertz(2.0);
  // Keep every pair and wall contact well inside or well outside contact.
  auto near_touching = [&](double gap) { return std::abs(gap) < 5e-3; };
  for (int pass = 0; pass < 50; ++pass) {
    bool moved = false;
    for (std::size_t i = 0; i < p.x.size(); ++i) {
      bool bad = near_touching(p.r[i] - p.x[i][1]) || near_touching(p.r[i] - (height - p.x[i][1]));
      for (std::size_t j = 0; j < p.x.size() && !bad; ++j)
        if (j != i) bad = near_touching(p.r[i] + p.r[j] - p.box.minimum_image(p.x[j] - p.x[i]).norm());
      if (bad) {
        p.x[i][0] += 0.0371;
        moved = true;
      }
    }
    if (!moved) break;
  }
  ContactGraph<D> graph, walls;
  find_contacts(p.x, p.r, p.box, 0.0, graph);
  walls.reset(static_cast<int>(p.r.size()));
  for (std::size_t i = 0; i < p.r.size(); ++i)
    add_flat_wall_contacts(walls, static_cast<int>(i), p.x[i], p.r[i], {FlatWall{1, 0.0}, FlatWall{1, height}}, 0.0);
  walls.finalize();
  ASSERT_GT(walls.contact_count(), 3u);
  const int n = static_cast<int>(p.r.size());
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(D * n, D * n);
  for_each_block(graph, &walls, law, p.r, true, {},
                 [&](int i, int j, const Block<D>& b) { h.block<D, D>(D * i, D * j) += b; });
  Eigen::VectorXd flat(D * n);
  for (int i = 0; i < n; ++i) flat.segment<D>(D * i) = p.x[i];
  const double step = 1e-4;
  Eigen::MatrixXd fd(D * n, D * n);
  for (int a = 0; a < D * n; ++a)
    for (int b = a; b < D * n; ++b) {
      auto at = [&](double da, double db) {
        Eigen::VectorXd y = flat;
        y[a] += da;
        y[b] += db;
        return channel_energy(p, y, law, height);
      };
      fd(a, b) = fd(b, a) =
          (at(step, step) - at(step, -step) - at(-step, step) + at(-step, -step)) / (4 * step * step);
    }
  const double scale = h.cwiseAbs().maxCoeff();
  EXPECT_LT((h - fd).cwiseAbs().maxCoeff(), 1e-5 * scale);
  Eigen::VectorXd along_x = Eigen::VectorXd::Zero(D * n), along_y = Eigen::VectorXd::Zero(D * n);
  for (int i = 0; i < n; ++i) along_x[D * i] = along_y[D * i + 1] = 1.0;
  EXPECT_LT((h * along_x).cwiseAbs().maxCoeff(), 1e-12 * scale);
  EXPECT_GT((h * along_y).cwiseAbs().maxCoeff(), 1e-3 * scale);
  const std::array<bool, D> free = free_translations(&walls, law, p.r, {});
  EXPECT_TRUE(free[0]);
  EXPECT_FALSE(free[1]);
}
