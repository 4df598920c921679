#pragma once
// The one contact list everything is computed from: for each owned particle, the
// particles it touches and the unit normal towards each. Contact numbers, rattlers,
// orientational order, stress and Hessian blocks all read this structure.
//
// Indices: owned particles are 0..owned_count()-1. A neighbour index may be larger when
// the caller's particle array holds extra entries (LAMMPS ghost atoms, periodic images);
// per-particle inputs such as species or rattler flags are then sized to cover them.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <utility>
#include <vector>

namespace jamvib::core {

template <int Dim>
using Vector = Eigen::Matrix<double, Dim, 1>;

// Two discs (spheres) of radii r_i, r_j whose centres are `separation` apart are in contact
// when |separation| < r_i + r_j + skin (skin 0: overlapping). Coincident centres define no
// contact normal and are not a contact. touching() tests a squared centre distance, or
// returns it through the pointer; in_contact() returns the centre distance and the
// overlap r_i + r_j - distance (negative within the skin).
inline bool touching(double distance_squared, double radius_i, double radius_j, double skin) {
  const double reach = radius_i + radius_j + skin;
  return distance_squared < reach * reach && distance_squared != 0.0;
}
template <int Dim>
bool touching(const Vector<Dim>& separation, double radius_i, double radius_j, double skin, double* distance_squared) {
  *distance_squared = separation.squaredNorm();
  return touching(*distance_squared, radius_i, radius_j, skin);
}

template <int Dim>
bool in_contact(const Vector<Dim>& separation, double radius_i, double radius_j, double skin, double* distance,
                double* overlap) {
  double distance_squared = 0.0;
  if (!touching<Dim>(separation, radius_i, radius_j, skin, &distance_squared)) return false;
  *distance = std::sqrt(distance_squared);
  *overlap = radius_i + radius_j - *distance;
  return true;
}

template <int Dim>
class ContactGraph {
 public:
  struct Contact {
    int neighbor;        // index of the touching particle
    Vector<Dim> normal;  // unit vector from the owned particle towards the neighbour
    double distance;     // centre distance
    double overlap;      // r_i + r_j - distance
  };

  explicit ContactGraph(int owned_count = 0) { reset(owned_count); }

  void reset(int owned_count) {
    if (owned_count < 0) throw std::invalid_argument("contact graph: negative particle count");
    owned_ = owned_count;
    owners_.clear();
    contacts_.clear();
    offsets_.assign(static_cast<std::size_t>(owned_count) + 1, 0);
    finalized_ = false;
  }

  // Records that owned particle `owner` touches `neighbor`, which sits at
  // `separation` = x_neighbor - x_owner (minimum image) at `distance` = |separation| > 0;
  // calls may come in any order.
  void add(int owner, int neighbor, const Vector<Dim>& separation, double distance, double overlap) {
    if (owner < 0 || owner >= owned_) throw std::out_of_range("contact graph: owner index out of range");
    owners_.push_back(owner);
    contacts_.push_back({neighbor, separation / distance, distance, overlap});
    finalized_ = false;
  }

  // Groups the contacts by owner (a stable counting sort, O(particles + contacts); no
  // permutation when they came owner by owner, as from a neighbour list). Buffers keep
  // their capacity across reset(), so a graph rebuilt every step does not allocate.
  void finalize() {
    std::fill(offsets_.begin(), offsets_.end(), 0);
    bool grouped = true;
    for (std::size_t k = 0; k < owners_.size(); ++k) {
      ++offsets_[static_cast<std::size_t>(owners_[k]) + 1];
      if (k > 0 && owners_[k] < owners_[k - 1]) grouped = false;
    }
    for (int i = 0; i < owned_; ++i) offsets_[i + 1] += offsets_[i];
    if (!grouped) {
      scratch_.resize(contacts_.size());
      next_.assign(offsets_.begin(), offsets_.end() - 1);
      for (std::size_t k = 0; k < contacts_.size(); ++k) scratch_[next_[owners_[k]]++] = contacts_[k];
      contacts_.swap(scratch_);
    }
    owners_.clear();
    finalized_ = true;
  }

  int owned_count() const { return owned_; }
  std::size_t contact_count() const { return contacts_.size(); }
  int degree(int particle) const { return offsets_[particle + 1] - offsets_[particle]; }
  // The contacts of one owned particle, after finalize().
  const Contact* begin(int particle) const { return contacts_.data() + offsets_[particle]; }
  const Contact* end(int particle) const { return contacts_.data() + offsets_[particle + 1]; }
  bool finalized() const { return finalized_; }

 private:
  int owned_ = 0;
  std::vector<int> owners_;
  std::vector<Contact> contacts_;
  std::vector<int> offsets_;
  std::vector<Contact> scratch_;
  std::vector<int> next_;
  bool finalized_ = false;
};

// Who touches whom, without geometry: the contacts the rattler peel reads, for callers
// that need no normals (ContactGraph's owned_count/begin/end, each entry a neighbour).
// Contacts come as pairs, each once, from a half neighbour list: add(i, j) enters the
// contact for i and, when j is owned too, for j.
class ContactAdjacency {
 public:
  struct Entry {
    int neighbor;
  };

  void reset(int owned_count) {
    if (owned_count < 0) throw std::invalid_argument("contact adjacency: negative particle count");
    owned_ = owned_count;
    pairs_.clear();
  }
  // i owned; j owned or not (a ghost, entered for i only).
  void add(int i, int j) {
    if (i < 0 || i >= owned_ || j < 0) throw std::out_of_range("contact adjacency: index out of range");
    pairs_.push_back({i, j});
  }
  // Groups the entries by owner (a counting sort over the pairs, in their order).
  void finalize() {
    offsets_.assign(static_cast<std::size_t>(owned_) + 1, 0);
    for (const auto& [i, j] : pairs_) {
      ++offsets_[static_cast<std::size_t>(i) + 1];
      if (j < owned_) ++offsets_[static_cast<std::size_t>(j) + 1];
    }
    for (int i = 0; i < owned_; ++i) offsets_[i + 1] += offsets_[i];
    entries_.resize(static_cast<std::size_t>(offsets_.back()));
    next_.assign(offsets_.begin(), offsets_.end() - 1);
    for (const auto& [i, j] : pairs_) {
      entries_[next_[i]++].neighbor = j;
      if (j < owned_) entries_[next_[j]++].neighbor = i;
    }
  }

  int owned_count() const { return owned_; }
  std::size_t contact_count() const { return entries_.size(); }
  const Entry* begin(int particle) const { return entries_.data() + offsets_[particle]; }
  const Entry* end(int particle) const { return entries_.data() + offsets_[particle + 1]; }

 private:
  int owned_ = 0;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<Entry> entries_;
  std::vector<int> offsets_, next_;
};

}  // namespace jamvib::core
