// Contact graph, bond order and rattler kernels against closed forms and independent
// brute-force evaluations.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "jamvib/core/structure/bond_order.hpp"
#include "jamvib/core/contacts/contact_graph.hpp"
#include "jamvib/core/structure/contact_order.hpp"

using namespace jamvib::core;

namespace {

template <int Dim>
double order_of(const std::vector<Vector<Dim>>& normals, int degree) {
  BondOrder<Dim> order(degree);
  for (const auto& n : normals) order.add(n.normalized());
  return order.value();
}

std::vector<Vector<2>> polygon(int sides, double phase) {
  std::vector<Vector<2>> normals;
  for (int k = 0; k < sides; ++k) normals.emplace_back(std::cos(phase + 2 * pi * k / sides), std::sin(phase + 2 * pi * k / sides));
  return normals;
}

// Legendre P_l(x) by Bonnet's recurrence.
double legendre(int l, double x) {
  double p0 = 1.0, p1 = x;
  if (l == 0) return p0;
  for (int k = 2; k <= l; ++k) {
    const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  return p1;
}

// The addition theorem turns Steinhardt's q_l into a double sum over pairs of normals,
// q_l² = (1/N²) Σ_kk' P_l(n_k·n_k'): an evaluation with no spherical harmonics at all.
double steinhardt_by_addition_theorem(const std::vector<Vector<3>>& normals, int l) {
  double total = 0.0;
  for (const auto& a : normals)
    for (const auto& b : normals) total += legendre(l, a.normalized().dot(b.normalized()));
  return std::sqrt(std::max(total, 0.0)) / normals.size();
}

std::vector<Vector<3>> fcc_shell() {
  std::vector<Vector<3>> n;
  for (int a : {-1, 1})
    for (int b : {-1, 1}) {
      n.emplace_back(a, b, 0);
      n.emplace_back(a, 0, b);
      n.emplace_back(0, a, b);
    }
  return n;
}
std::vector<Vector<3>> bcc_shell() {
  std::vector<Vector<3>> n;
  for (int a : {-1, 1})
    for (int b : {-1, 1})
      for (int c : {-1, 1}) n.emplace_back(a, b, c);
  return n;
}
std::vector<Vector<3>> sc_shell() {
  return {Vector<3>(1, 0, 0), Vector<3>(-1, 0, 0), Vector<3>(0, 1, 0), Vector<3>(0, -1, 0), Vector<3>(0, 0, 1),
          Vector<3>(0, 0, -1)};
}

}  // namespace

TEST(BondOrder2d, TriangularSquareAndEmpty) {
  EXPECT_NEAR(order_of<2>(polygon(6, 0.0), 6), 1.0, 1e-14);
  EXPECT_NEAR(order_of<2>(polygon(6, 0.37), 6), 1.0, 1e-14);  // any orientation of the hexagon
  EXPECT_NEAR(order_of<2>(polygon(4, 0.0), 6), 0.0, 1e-14);   // 1 - 1 + 1 - 1
  EXPECT_NEAR(order_of<2>(polygon(4, 0.0), 4), 1.0, 1e-14);
  EXPECT_EQ(order_of<2>({}, 6), 0.0);
  EXPECT_NEAR(order_of<2>({Vector<2>(0.3, -0.8)}, 6), 1.0, 1e-14);
}

// |ψ_L|² = (1/N²) Σ_kk' cos(L(θ_k - θ_k')) with θ from atan2: no complex powers.
TEST(BondOrder2d, MatchesAngleDoubleSum) {
  std::mt19937 rng(7);
  std::normal_distribution<double> gauss;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vector<2>> normals;
    const int count = 1 + trial % 9;
    for (int k = 0; k < count; ++k) normals.emplace_back(gauss(rng), gauss(rng));
    for (int degree : {1, 4, 6, 12}) {
      double total = 0.0;
      for (const auto& a : normals)
        for (const auto& b : normals)
          total += std::cos(degree * (std::atan2(a[1], a[0]) - std::atan2(b[1], b[0])));
      EXPECT_NEAR(order_of<2>(normals, degree), std::sqrt(std::max(total, 0.0)) / count, 1e-12);
    }
  }
}

// Reference values of Steinhardt's q4, q6 for the nearest-neighbour shells of the cubic
// lattices (e.g. Mickel et al., J. Chem. Phys. 138, 044501 (2013), Table I).
TEST(BondOrder3d, CubicLatticeShells) {
  EXPECT_NEAR(order_of<3>(fcc_shell(), 6), 0.57452, 5e-6);
  EXPECT_NEAR(order_of<3>(fcc_shell(), 4), 0.19094, 5e-6);
  EXPECT_NEAR(order_of<3>(bcc_shell(), 6), 0.62854, 5e-6);
  EXPECT_NEAR(order_of<3>(bcc_shell(), 4), 0.50918, 5e-6);
  EXPECT_NEAR(order_of<3>(sc_shell(), 6), 0.35355, 5e-6);
  EXPECT_NEAR(order_of<3>(sc_shell(), 4), 0.76376, 5e-6);
  EXPECT_EQ(order_of<3>({}, 6), 0.0);
}

TEST(BondOrder3d, MatchesAdditionTheoremAndIsRotationInvariant) {
  std::mt19937 rng(11);
  std::normal_distribution<double> gauss;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vector<3>> normals;
    const int count = 1 + trial % 13;
    for (int k = 0; k < count; ++k) normals.emplace_back(gauss(rng), gauss(rng), gauss(rng));
    normals.emplace_back(0, 0, 1);  // a pole: (n_x + i n_y)^m R_lm stays finite there
    const Eigen::Matrix3d rotation =
        Eigen::Quaterniond(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized().toRotationMatrix();
    std::vector<Vector<3>> rotated;
    for (const auto& n : normals) rotated.push_back(rotation * n);
    for (int degree : {1, 2, 4, 6, 8, 12}) {
      const double value = order_of<3>(normals, degree);
      EXPECT_NEAR(value, steinhardt_by_addition_theorem(normals, degree), 1e-11) << "l = " << degree;
      EXPECT_NEAR(order_of<3>(rotated, degree), value, 1e-11) << "l = " << degree;
    }
  }
}

TEST(BondOrder, RejectsBadDegree) {
  EXPECT_THROW(BondOrder<2>(0), std::invalid_argument);
  EXPECT_THROW(BondOrder<3>(-1), std::invalid_argument);
}

TEST(ContactGraph, GroupsContactsByOwnerInAnyOrder) {
  ContactGraph<2> graph(3);
  graph.add(2, 0, Vector<2>(3, 4), 5.0, 0.1);
  graph.add(0, 1, Vector<2>(1, 0), 1.0, 0.2);
  graph.add(2, 1, Vector<2>(0, -2), 2.0, 0.3);
  graph.finalize();
  EXPECT_EQ(graph.degree(0), 1);
  EXPECT_EQ(graph.degree(1), 0);
  EXPECT_EQ(graph.degree(2), 2);
  EXPECT_EQ(graph.begin(2)->neighbor, 0);  // stable: insertion order within an owner
  EXPECT_NEAR(graph.begin(2)->normal[1], 0.8, 1e-15);
  EXPECT_NEAR(graph.begin(2)->distance, 5.0, 1e-15);
  EXPECT_EQ((graph.begin(2) + 1)->neighbor, 1);
  EXPECT_THROW(graph.add(3, 0, Vector<2>(1, 0), 1.0, 0.0), std::out_of_range);
}

TEST(Contact, CriterionAndOverlap) {
  double distance = 0.0, overlap = 0.0;
  EXPECT_TRUE(in_contact<2>(Vector<2>(1.9, 0.0), 1.0, 1.0, 0.0, &distance, &overlap));
  EXPECT_NEAR(overlap, 0.1, 1e-15);
  EXPECT_NEAR(distance, 1.9, 1e-15);
  EXPECT_FALSE(in_contact<2>(Vector<2>(2.0, 0.0), 1.0, 1.0, 0.0, &distance, &overlap));  // touching is not overlapping
  EXPECT_TRUE(in_contact<3>(Vector<3>(0.0, 2.05, 0.0), 1.0, 1.0, 0.1, &distance, &overlap));
  EXPECT_NEAR(overlap, -0.05, 1e-15);
}

namespace {
ContactGraph<2> graph_from_edges(int n, const std::vector<std::pair<int, int>>& edges) {
  ContactGraph<2> graph(n);
  for (auto [a, b] : edges) {
    graph.add(a, b, Vector<2>(1, 0), 1.0, 0.0);
    graph.add(b, a, Vector<2>(-1, 0), 1.0, 0.0);
  }
  graph.finalize();
  return graph;
}
}  // namespace

// A rigid core (K4: every node 3 contacts) with a tail: 4—5—6, 6 touching 4 and 5 only
// through a chain. Removing the tail end exposes the next one: a cascade.
TEST(Rattlers, CascadeResolvesToTheKCore) {
  const std::vector<std::pair<int, int>> edges = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3},  // K4
                                                  {3, 4}, {4, 5}, {5, 6}, {4, 6}, {6, 7}, {2, 5}};
  // Degrees: 4: {3,5,6} = 3, 5: {4,6,2} = 3, 6: {5,4,7} = 3, 7: {6} = 1.
  // zmin 3: 7 goes; then 6 has 2 and goes; then 4 and 5 have 2 each and go; K4 stays.
  const auto graph = graph_from_edges(8, edges);
  const std::vector<char> rattler = rattler_mask(graph, 3);
  const std::vector<char> expected = {0, 0, 0, 0, 1, 1, 1, 1};
  EXPECT_EQ(rattler, expected);
  // As a rank with ghosts sees it: particles 4..7 owned elsewhere (graph over 0..3 only,
  // the same K4 plus 3's contact with ghost 4). Ghost 4 not yet flagged: 3 keeps 4
  // contacts; once the owner's flag arrives, 3 still has 3 and stays.
  ContactGraph<2> local(4);
  for (auto [a, b] : edges) {
    if (a < 4) local.add(a, b, Vector<2>(1, 0), 1.0, 0.0);
    if (b < 4) local.add(b, a, Vector<2>(-1, 0), 1.0, 0.0);
  }
  local.finalize();
  std::vector<char> with_ghosts(8, 0);
  EXPECT_EQ(remove_rattlers(local, with_ghosts, 3), 0);
  with_ghosts[4] = with_ghosts[5] = 1;  // the owners' verdict arrives
  EXPECT_EQ(remove_rattlers(local, with_ghosts, 3), 0);
  EXPECT_EQ(remove_rattlers(local, with_ghosts, 4), 4);  // zmin 4: the K4 goes too
  // The k-core does not depend on the order: relabel the particles backwards.
  std::vector<std::pair<int, int>> reversed;
  for (auto [a, b] : edges) reversed.emplace_back(7 - a, 7 - b);
  const std::vector<char> flipped = rattler_mask(graph_from_edges(8, reversed), 3);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(flipped[7 - i], expected[i]);
  // zmin 0 keeps everyone; isolated particles are rattlers for any zmin >= 1.
  EXPECT_EQ(rattler_mask(graph, 0), std::vector<char>(8, 0));
  EXPECT_EQ(rattler_mask(graph_from_edges(3, {}), 1), std::vector<char>(3, 1));
}

TEST(ContactSummary, PartialsAndEmptySets) {
  ContactTotals totals;
  ParticleOrder large{1.0, 0.5, 0.25, 4}, lonely{0.0, 0.0, 0.0, 0};
  totals.add_particle(kLarge, large, false, 4);
  totals.add_particle(kLarge, lonely, true, 0);
  const ContactSummary s = summarize(ContactTotals::unpacked(totals.packed()));
  EXPECT_DOUBLE_EQ(s.q, 0.5);
  EXPECT_DOUBLE_EQ(s.q_ll, 0.25);
  EXPECT_DOUBLE_EQ(s.q_ls, 0.125);
  EXPECT_DOUBLE_EQ(s.z_large, 2.0);
  EXPECT_DOUBLE_EQ(s.n_large, 0.5);
  EXPECT_DOUBLE_EQ(s.rigid_large, 0.5);
  EXPECT_DOUBLE_EQ(s.z_rigid, 4.0);
  EXPECT_DOUBLE_EQ(s.contacts, 2.0);
  // No small particles: their entries are 0, not NaN.
  EXPECT_EQ(s.z_small, 0.0);
  EXPECT_EQ(s.n_small, 0.0);
  EXPECT_EQ(s.q_ss, 0.0);
  EXPECT_EQ(summarize(ContactTotals{}).q, 0.0);
}

// The worklist peel against the definition applied literally: synchronous sweeps that
// flag every particle with fewer than zmin unflagged contacts, until nothing changes.
TEST(Rattlers, PeelEqualsNaiveSweepsOnRandomGraphs) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 5 + trial % 40;
    std::uniform_int_distribution<int> pick(0, n - 1);
    std::vector<std::pair<int, int>> edges;
    for (int e = 0; e < 2 * n; ++e) {
      const int a = pick(rng), b = pick(rng);
      if (a != b) edges.emplace_back(a, b);
    }
    const auto graph = graph_from_edges(n, edges);
    for (int zmin : {1, 2, 3, 4}) {
      std::vector<char> naive(n, 0);
      for (bool changed = true; changed;) {
        changed = false;
        std::vector<char> next = naive;
        for (int i = 0; i < n; ++i) {
          int live = 0;
          for (auto c = graph.begin(i); c != graph.end(i); ++c) live += naive[c->neighbor] ? 0 : 1;
          if (!naive[i] && live < zmin) next[i] = 1, changed = true;
        }
        naive = next;
      }
      ASSERT_EQ(rattler_mask(graph, zmin), naive) << "trial " << trial << ", zmin " << zmin;
    }
  }
}

#include "jamvib/core/contacts/contact_search.hpp"

// The cell list finds exactly the pairs an all-pairs minimum-image search finds, in 2d and
// 3d, periodic and open, for boxes with few cells per axis too.
TEST(ContactSearch, EqualsAllPairsSearch) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto check = [&](auto dimension_tag, double length, int n, bool periodic) {
    constexpr int Dim = decltype(dimension_tag)::value;
    Box<Dim> box;
    box.lo.setConstant(-3.0);
    box.length.setConstant(length);
    box.periodic.fill(periodic);
    std::vector<Vector<Dim>> x(n);
    std::vector<double> r(n);
    for (int i = 0; i < n; ++i) {
      for (int d = 0; d < Dim; ++d) x[i][d] = box.lo[d] + length * (1.2 * unit(rng) - 0.1);  // some outside
      r[i] = unit(rng) < 0.5 ? 1.0 : 0.73;
    }
    ContactGraph<Dim> graph;
    find_contacts(x, r, box, 0.05, graph);
    for (int i = 0; i < n; ++i) {
      std::vector<int> expected, found;
      for (int j = 0; j < n; ++j)
        if (j != i && box.minimum_image(x[j] - x[i]).norm() < r[i] + r[j] + 0.05) expected.push_back(j);
      for (auto c = graph.begin(i); c != graph.end(i); ++c) found.push_back(c->neighbor);
      std::sort(found.begin(), found.end());
      ASSERT_EQ(found, expected) << "particle " << i << ", d = " << Dim << ", L = " << length;
    }
  };
  for (bool periodic : {true, false}) {
    check(std::integral_constant<int, 2>{}, 30.0, 300, periodic);
    check(std::integral_constant<int, 2>{}, 4.2, 12, periodic);  // two cells per axis
    check(std::integral_constant<int, 3>{}, 12.0, 250, periodic);
  }
  ContactGraph<2> graph;
  Box<2> tiny;
  tiny.length.setConstant(3.0);
  tiny.periodic.fill(true);
  EXPECT_THROW(find_contacts<2>({Vector<2>(0, 0)}, {1.0}, tiny, 0.0, graph), std::invalid_argument);
}

// Cells are never more than ~2N: 100 touching pairs scattered over a 10⁶ × 10⁶ periodic
// box (2·10¹¹ cells of the contact reach) are found exactly, in O(N) memory. The cell
// index used to overflow int here.
TEST(ContactSearch, SparsePairsInAHugeBox) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Box<2> box;
  box.lo.setConstant(-5e5);
  box.length.setConstant(1e6);
  box.periodic.fill(true);
  std::vector<Vector<2>> x;
  for (int k = 0; k < 100; ++k) {
    const Vector<2> centre(box.lo[0] + 1e6 * unit(rng), box.lo[1] + 1e6 * unit(rng));
    x.push_back(centre);
    x.push_back(centre + Vector<2>(1.9, 0.0));  // radii 1: overlap 0.1
  }
  ContactGraph<2> graph;
  find_contacts(x, std::vector<double>(x.size(), 1.0), box, 0.0, graph);
  for (int i = 0; i < static_cast<int>(x.size()); ++i) {
    ASSERT_EQ(graph.end(i) - graph.begin(i), 1) << "particle " << i;
    EXPECT_EQ(graph.begin(i)->neighbor, i ^ 1);
  }
}

namespace {
// PairwiseContactOrders fed each contact once, both sides, against ContactOrderKernel over
// a graph of the same contacts with explicit normals s/|s|: Q and the partials agree to
// rounding, Z exactly. Each term is a product chain of unit-modulus factors whose
// rounding grows at most linearly in L; Q sums Z of them: bound L·Z ulps of 1. Particle 0 is treated as owned elsewhere (its side passed as -1): its own order
// stays empty while its contacts still count for the others.
template <int Dim>
void pairwise_equals_graph(int degree, double scale) {
  std::mt19937 random(1234 + degree + Dim);
  std::uniform_real_distribution<double> position(0.0, 6.0 * scale);
  const int n = 60;
  std::vector<Vector<Dim>> x(n);
  std::vector<int> species(n);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < Dim; ++d) x[i][d] = position(random);
    species[i] = i % 3 == 2 ? -1 : i % 2;  // L, S and neither
  }
  const double radius = 1.1 * scale;
  ContactGraph<Dim> graph(n);
  PairwiseContactOrders<Dim> pairwise(degree, true);
  pairwise.reset(n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Vector<Dim> s = x[j] - x[i];
      double squared = 0.0;
      if (!touching<Dim>(s, radius, radius, 0.0, &squared)) continue;
      const double distance = std::sqrt(squared);
      graph.add(i, j, s, distance, 2 * radius - distance);
      graph.add(j, i, -s, distance, 2 * radius - distance);
      pairwise.add(i == 0 ? -1 : i, j, s, squared, species[i], species[j]);
    }
  graph.finalize();
  ASSERT_GT(graph.contact_count(), static_cast<std::size_t>(2 * n));  // a network, not a gas
  ContactOrderKernel<Dim> kernel(degree, true);
  for (int i = 1; i < n; ++i) {
    const ParticleOrder expected = kernel.particle(graph, species, i), got = pairwise.order(i);
    const double bound = degree * std::max(1, expected.contacts) * std::numeric_limits<double>::epsilon();
    EXPECT_EQ(got.contacts, expected.contacts) << i;
    EXPECT_NEAR(got.all, expected.all, bound) << i;
    EXPECT_NEAR(got.same, expected.same, bound) << i;
    EXPECT_NEAR(got.other, expected.other, bound) << i;
  }
  EXPECT_EQ(pairwise.order(0).contacts, 0);
  EXPECT_EQ(pairwise.order(0).all, 0.0);
}
}  // namespace

// Even and odd degrees (the −n side negated for odd L), 2d and 3d, at lengths from 1e-120
// to 1e120 (2d's square-root-free terms divide s² by |s|²).
TEST(PairwiseContactOrders, EqualOrdersOverAGraphOfTheSameContacts) {
  for (double scale : {1.0, 1e-120, 1e120}) {
    for (int degree : {1, 4, 5, 6, 7, 12}) {
      SCOPED_TRACE("degree " + std::to_string(degree) + ", scale " + std::to_string(scale));
      pairwise_equals_graph<2>(degree, scale);
      pairwise_equals_graph<3>(degree, scale);
    }
  }
}

TEST(PairwiseContactOrders, WithoutPartialsTheyAreUndefined) {
  PairwiseContactOrders<2> orders(6, false);
  orders.reset(2);
  orders.add(0, 1, Vector<2>(1.0, 0.0), 1.0, 0, 0);
  EXPECT_DOUBLE_EQ(orders.order(1).all, 1.0);
  EXPECT_EQ(orders.order(1).contacts, 1);
  EXPECT_TRUE(std::isnan(orders.order(0).same));
  EXPECT_TRUE(std::isnan(orders.order(0).other));
}
