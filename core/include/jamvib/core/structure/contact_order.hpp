#pragma once
// Contact-network statistics of [PGS] (Fig. 1; Supplemental Sec. V): contact
// numbers Z, rattlers, contact orientational order Q_L and its species partials, all from
// one ContactGraph. Species are indexed as species.hpp defines them.

#include <array>
#include <complex>
#include <cstddef>
#include <limits>
#include <vector>

#include "jamvib/core/structure/bond_order.hpp"
#include "jamvib/core/contacts/contact_graph.hpp"
#include "jamvib/core/contacts/rattlers.hpp"
#include "jamvib/core/geometry/species.hpp"

namespace jamvib::core {

// Order of one particle over all its contacts, over contacts with its own species and
// over contacts with the other species (Supplemental Eqs. (4.1)–(4.3) before the 1/N sum).
struct ParticleOrder {
  double all = 0.0;
  double same = 0.0;
  double other = 0.0;
  int contacts = 0;
};

template <int Dim>
class ContactOrderKernel {
 public:
  // partials = false: the same- and other-species orders are neither accumulated nor
  // defined; particle() returns them as NaN, never as a 0 that looks like data.
  explicit ContactOrderKernel(int degree, bool partials = true)
      : all_(degree), same_(degree), other_(degree), partials_(partials) {}

  // `species` covers every index the graph refers to (only index i when partials is off).
  ParticleOrder particle(const ContactGraph<Dim>& graph, const std::vector<int>& species, int i) {
    all_.clear();
    same_.clear();
    other_.clear();
    const int own = species[i];
    for (auto c = graph.begin(i); c != graph.end(i); ++c) {
      all_.harmonics(c->normal, terms_.data());
      all_.accumulate(terms_.data());
      if (!partials_ || own < 0) continue;
      const int theirs = species[c->neighbor];
      if (theirs >= 0) (theirs == own ? same_ : other_).accumulate(terms_.data());
    }
    const double undefined = std::numeric_limits<double>::quiet_NaN();
    return {all_.value(), partials_ ? same_.value() : undefined, partials_ ? other_.value() : undefined,
            all_.count()};
  }

 private:
  BondOrder<Dim> all_, same_, other_;
  bool partials_;
  std::array<std::complex<double>, Dim == 2 ? 1 : 33> terms_{};  // harmonics of one normal
};

// The same orders for many particles at once, accumulated contact by contact, for callers
// that visit each contact once (a half neighbour list) and need no graph. add(i, j, s)
// adds the terms of the separation s (from i towards j) to i and, negated for odd L, to
// j: the harmonics of −n are exactly (−1)^L those of n (2d: the same products of −e;
// 3d: each step of the recurrence is odd or even in n_z as a whole), since IEEE
// arithmetic commutes with a change of sign. Each particle's terms are summed in the order
// of the calls. The terms come from BondOrder::harmonics_of_separation (no square root
// in 2d), so the orders equal ContactOrderKernel's over a graph of the same contacts to a
// few ulps.
template <int Dim>
class PairwiseContactOrders {
 public:
  // partials = false: no same- and other-species sums; order() returns them as NaN.
  PairwiseContactOrders(int degree, bool partials)
      : harmonics_(degree), partials_(partials), odd_(degree % 2 != 0), terms_(Dim == 2 ? 1 : harmonics_.terms()),
        sets_(partials ? 3 : 1) {}

  // Particles 0..count-1, no contacts yet. The buffers keep their capacity.
  void reset(int count) {
    sums_.assign(static_cast<std::size_t>(count) * sets_ * terms_, {0.0, 0.0});
    counts_.assign(static_cast<std::size_t>(count) * sets_, 0);
  }

  // A contact of i and j at separation s = x_j − x_i, |s|² = squared_distance > 0. Either
  // index may be −1 for a side not kept here (a ghost atom, which its owner sums). Species
  // as in species.hpp; −1 (neither) leaves the contact out of the partials.
  void add(int i, int j, const Vector<Dim>& separation, double squared_distance, int species_i, int species_j) {
    std::complex<double> terms[Dim == 2 ? 1 : 33];
    harmonics_.harmonics_of_separation(separation, squared_distance, terms);
    if (i >= 0) accumulate(i, terms, species_i, species_j, false);
    if (j >= 0) accumulate(j, terms, species_j, species_i, odd_);
  }

  ParticleOrder order(int i) const {
    const std::size_t set = static_cast<std::size_t>(i) * sets_;
    const auto value = [&](int k) {
      return BondOrder<Dim>::value_of(sums_.data() + (set + k) * terms_, counts_[set + k], harmonics_.degree());
    };
    const double undefined = std::numeric_limits<double>::quiet_NaN();
    return {value(0), partials_ ? value(1) : undefined, partials_ ? value(2) : undefined, counts_[set]};
  }

 private:
  BondOrder<Dim> harmonics_;  // the harmonics of a normal; its own sums stay unused
  bool partials_, odd_;
  int terms_, sets_;
  std::vector<std::complex<double>> sums_;  // per particle and set (all, same, other): terms_ sums
  std::vector<int> counts_;                 // per particle and set: contacts

  void accumulate(int p, const std::complex<double>* terms, int own, int theirs, bool negate) {
    const std::size_t set = static_cast<std::size_t>(p) * sets_;
    add_terms(set, terms, negate);
    if (partials_ && own >= 0 && theirs >= 0) add_terms(set + (own == theirs ? 1 : 2), terms, negate);
  }
  void add_terms(std::size_t set, const std::complex<double>* terms, bool negate) {
    ++counts_[set];
    if constexpr (Dim == 2) {  // one term: no loop, no stride
      sums_[set] += negate ? -terms[0] : terms[0];
    } else {
      std::complex<double>* sums = sums_.data() + set * terms_;
      for (int m = 0; m < terms_; ++m) sums[m] += negate ? -terms[m] : terms[m];
    }
  }
};

// Sums over particles that ranks add up (MPI_SUM over packed()) before summarize().
//
// Z counts contacts with fixed bodies (walls) as well: `wall_contacts` of a particle add to
// its Z, to its species' Z, to "touching", and (for a non-rattler) to the rigid network's Z.
struct ContactTotals {
  static constexpr std::size_t kSize = 19;
  double particles = 0;                 // N
  std::array<double, 2> species{};      // N_L, N_S
  double q_all = 0;                     // Σ_j Q_j
  std::array<double, 2> q_same{};       // Σ_{j∈q} Q_j^same
  std::array<double, 2> q_other{};      // Σ_{j∈q} Q_j^other
  double z = 0;                         // Σ_j Z_j
  std::array<double, 2> z_species{};    // Σ_{j∈q} Z_j
  std::array<double, 2> touching{};     // N_q^c: particles of q with at least one contact
  std::array<double, 2> nonrattler{};   // non-rattlers of q
  double nonrattler_all = 0;            // non-rattlers of any species
  double nonrattler_z = 0;              // Σ over non-rattlers of contacts with non-rattlers and walls
  double walls = 0;                     // Σ_j contacts of j with walls
  double nonrattler_walls = 0;          // of which of non-rattlers

  void add_particle(int species_of, const ParticleOrder& order, bool is_rattler, int nonrattler_contacts,
                    int wall_contacts = 0) {
    const int contacts = order.contacts + wall_contacts;
    particles += 1;
    q_all += order.all;
    z += contacts;
    walls += wall_contacts;
    if (!is_rattler) {
      nonrattler_all += 1;
      nonrattler_z += nonrattler_contacts + wall_contacts;
      nonrattler_walls += wall_contacts;
    }
    if (species_of < 0) return;
    species[species_of] += 1;
    q_same[species_of] += order.same;
    q_other[species_of] += order.other;
    z_species[species_of] += contacts;
    touching[species_of] += contacts > 0 ? 1 : 0;
    nonrattler[species_of] += is_rattler ? 0 : 1;
  }

  std::array<double, kSize> packed() const {
    return {particles, species[0], species[1], q_all, q_same[0], q_same[1], q_other[0], q_other[1], z,
            z_species[0], z_species[1], touching[0], touching[1], nonrattler[0], nonrattler[1], nonrattler_all,
            nonrattler_z, walls, nonrattler_walls};
  }
  static ContactTotals unpacked(const std::array<double, kSize>& v) {
    ContactTotals t;
    t.particles = v[0];
    t.species = {v[1], v[2]};
    t.q_all = v[3];
    t.q_same = {v[4], v[5]};
    t.q_other = {v[6], v[7]};
    t.z = v[8];
    t.z_species = {v[9], v[10]};
    t.touching = {v[11], v[12]};
    t.nonrattler = {v[13], v[14]};
    t.nonrattler_all = v[15];
    t.nonrattler_z = v[16];
    t.walls = v[17];
    t.nonrattler_walls = v[18];
    return t;
  }
};

// The global quantities, normalised as the paper does: the Q partials by the total N
// (Eqs. (4.1)–(4.3)); means and fractions by the size of their own set. An empty set
// gives 0, never NaN.
struct ContactSummary {
  static constexpr std::size_t kSize = 15;
  double q = 0;            // Q = (1/N) Σ_j Q_j
  double q_ll = 0;         // (1/N) Σ_{j∈L} Q_j over L contacts
  double q_ss = 0;         // (1/N) Σ_{j∈S} Q_j over S contacts
  double q_ls = 0;         // (1/N) Σ_{j∈L} Q_j over S contacts (Eq. (4.3))
  double q_sl = 0;         // (1/N) Σ_{j∈S} Q_j over L contacts
  double z_mean = 0;       // ⟨Z⟩ over all particles
  double z_large = 0;      // ⟨Z_L⟩
  double z_small = 0;      // ⟨Z_S⟩
  double n_large = 0;      // n_L = N_L^c / N_L
  double n_small = 0;      // n_S
  double rigid_large = 0;  // non-rattler fraction of L
  double rigid_small = 0;  // non-rattler fraction of S
  double z_rigid = 0;      // mean Z of the non-rattler network
  double contacts = 0;     // number of contacts, each pair once, walls included
  double wall_contacts = 0;  // of which with walls

  std::array<double, kSize> as_array() const {
    return {q, q_ll, q_ss, q_ls, q_sl, z_mean, z_large, z_small, n_large, n_small, rigid_large, rigid_small, z_rigid,
            contacts, wall_contacts};
  }
};

inline ContactSummary summarize(const ContactTotals& t) {
  auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
  ContactSummary s;
  s.q = ratio(t.q_all, t.particles);
  s.q_ll = ratio(t.q_same[kLarge], t.particles);
  s.q_ss = ratio(t.q_same[kSmall], t.particles);
  s.q_ls = ratio(t.q_other[kLarge], t.particles);
  s.q_sl = ratio(t.q_other[kSmall], t.particles);
  s.z_mean = ratio(t.z, t.particles);
  s.z_large = ratio(t.z_species[kLarge], t.species[kLarge]);
  s.z_small = ratio(t.z_species[kSmall], t.species[kSmall]);
  s.n_large = ratio(t.touching[kLarge], t.species[kLarge]);
  s.n_small = ratio(t.touching[kSmall], t.species[kSmall]);
  s.rigid_large = ratio(t.nonrattler[kLarge], t.species[kLarge]);
  s.rigid_small = ratio(t.nonrattler[kSmall], t.species[kSmall]);
  s.z_rigid = ratio(t.nonrattler_z, t.nonrattler_all);
  s.contacts = 0.5 * (t.z - t.walls) + t.walls;  // a pair is counted from both sides, a wall contact once
  s.wall_contacts = t.walls;
  return s;
}

}  // namespace jamvib::core
