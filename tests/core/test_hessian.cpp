// The dynamical matrix blocks against a central finite-difference Hessian of the
// harmonic contact energy, the translational sum rule and symmetry.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <random>

#include "jamvib/core/contact_search.hpp"
#include "jamvib/core/geometry.hpp"
#include "jamvib/core/hessian.hpp"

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
  for_each_block(graph, HookeLaw{k}, p.r, stressed, {},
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
