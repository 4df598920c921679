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
#include <vector>

namespace jamvib::core {

template <int Dim>
using Vector = Eigen::Matrix<double, Dim, 1>;

// Two discs (spheres) of radii r_i, r_j whose centres are `separation` apart are in contact
// when |separation| < r_i + r_j + skin (skin 0: overlapping). Returns the centre distance
// and the overlap r_i + r_j - distance (negative within the skin) through the pointers.
// Coincident centres define no contact normal and are not a contact.
template <int Dim>
bool in_contact(const Vector<Dim>& separation, double radius_i, double radius_j, double skin, double* distance,
                double* overlap) {
  const double reach = radius_i + radius_j;
  const double distance_squared = separation.squaredNorm();
  if (distance_squared >= (reach + skin) * (reach + skin) || distance_squared == 0.0) return false;
  *distance = std::sqrt(distance_squared);
  *overlap = reach - *distance;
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

}  // namespace jamvib::core
