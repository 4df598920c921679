#pragma once
// Rattlers: the particles a frictionless contact network cannot hold. A particle needs at
// least d + 1 contacts to be in stable force balance with repulsive central forces
// ([PGS], Supplemental Sec. V; O'Hern et al. [OSLN]), and losing a rattler's contacts can
// make its neighbours rattlers too, so the rigid network is the k-core of the contact
// graph with k = d + 1. The threshold rule is here once for the plugin's
// contactorder/atom and the analyzer's structure and modes.

#include <cstddef>
#include <vector>

#include "jamvib/core/contacts/contact_graph.hpp"

namespace jamvib::core {

// The rattler threshold in d dimensions: d + 1 contacts.
constexpr int default_minimum_contacts(int dimension) { return dimension + 1; }
// The threshold a user asked for (`--zmin`, `zmin`), or the default where none was (0).
constexpr int minimum_contacts_or_default(int requested, int dimension) {
  return requested > 0 ? requested : default_minimum_contacts(dimension);
}

// Contacts of owned particle i with non-rattlers. Graph: a ContactGraph or a
// ContactAdjacency (anything with owned_count(), begin(i), end(i) over entries with a
// `neighbor`), here and in RattlerPeeler.
template <typename Graph>
int live_contacts(const Graph& graph, const std::vector<char>& rattler, int i) {
  int live = 0;
  for (auto c = graph.begin(i); c != graph.end(i); ++c) live += rattler[c->neighbor] ? 0 : 1;
  return live;
}

// Rattler removal on the owned particles: flags every owned particle left with fewer
// than `minimum_contacts` unflagged contacts, repeatedly, until none is left (a worklist
// peel, O(particles + contacts)). `rattler` covers every index the graph refers to (owned
// first); flags of non-owned entries (ghosts) are read, never written. Returns the number
// newly flagged. What remains is the k-core of the contact network (k =
// minimum_contacts), which is unique: neither the order of removal nor the split of the
// particles over MPI ranks changes it. With ghosts, repeat rounds — peel, then refresh
// the ghosts' flags from their owners — until no rank flags anything.
//
// Contacts with fixed bodies (walls), `fixed[i]` for owned particle i (null: none), count
// towards every round's live contacts and are never lost: a wall does not rattle.
class RattlerPeeler {
 public:
  // First round: counts every owned particle's unflagged contacts, then peels.
  template <typename Graph>
  int operator()(const Graph& graph, std::vector<char>& rattler, int minimum_contacts,
                 const std::vector<int>* fixed = nullptr) {
    const int owned = graph.owned_count();
    fixed_ = fixed;
    live_.assign(static_cast<std::size_t>(owned), 0);
    boundary_.clear();
    queue_.clear();
    // Count first, flag after: a neighbour flagged while counting would be both missing
    // from a count and decremented from it later.
    for (int i = 0; i < owned; ++i) {
      bool touches_ghost = false;
      int live = 0;
      for (auto c = graph.begin(i); c != graph.end(i); ++c) {  // one pass for both
        touches_ghost |= c->neighbor >= owned;
        live += rattler[c->neighbor] ? 0 : 1;
      }
      if (touches_ghost) boundary_.push_back(i);
      if (!rattler[i]) live_[i] = live + fixed_count(i);
    }
    for (int i = 0; i < owned; ++i) flag_if_underconnected(i, rattler, minimum_contacts);
    return propagate(graph, rattler, minimum_contacts);
  }

  // Later rounds, after the ghosts' flags were refreshed from their owners: only owned
  // particles touching ghosts can have lost contacts since the last round.
  template <typename Graph>
  int resume(const Graph& graph, std::vector<char>& rattler, int minimum_contacts) {
    queue_.clear();
    for (int i : boundary_)
      if (!rattler[i]) live_[i] = live_contacts(graph, rattler, i) + fixed_count(i);
    for (int i : boundary_) flag_if_underconnected(i, rattler, minimum_contacts);
    return propagate(graph, rattler, minimum_contacts);
  }

 private:
  int fixed_count(int i) const { return fixed_ ? (*fixed_)[static_cast<std::size_t>(i)] : 0; }
  void flag_if_underconnected(int i, std::vector<char>& rattler, int minimum_contacts) {
    if (!rattler[i] && live_[i] < minimum_contacts) {
      rattler[i] = 1;
      queue_.push_back(i);
    }
  }

  template <typename Graph>
  int propagate(const Graph& graph, std::vector<char>& rattler, int minimum_contacts) {
    const int owned = graph.owned_count();
    for (std::size_t head = 0; head < queue_.size(); ++head) {
      for (auto c = graph.begin(queue_[head]); c != graph.end(queue_[head]); ++c) {
        const int j = c->neighbor;
        if (j >= owned || rattler[j]) continue;
        if (--live_[j] < minimum_contacts) {
          rattler[j] = 1;
          queue_.push_back(j);
        }
      }
    }
    return static_cast<int>(queue_.size());
  }

  // Kept between calls: no allocation per invocation.
  std::vector<int> live_, queue_, boundary_;
  const std::vector<int>* fixed_ = nullptr;
};

template <int Dim>
int remove_rattlers(const ContactGraph<Dim>& graph, std::vector<char>& rattler, int minimum_contacts,
                    const std::vector<int>* fixed = nullptr) {
  return RattlerPeeler{}(graph, rattler, minimum_contacts, fixed);
}

// Rattler flags of a graph whose neighbours are all owned (one process, no ghosts).
template <int Dim>
std::vector<char> rattler_mask(const ContactGraph<Dim>& graph, int minimum_contacts,
                               const std::vector<int>* fixed = nullptr) {
  std::vector<char> rattler(static_cast<std::size_t>(graph.owned_count()), 0);
  remove_rattlers(graph, rattler, minimum_contacts, fixed);
  return rattler;
}

}  // namespace jamvib::core
