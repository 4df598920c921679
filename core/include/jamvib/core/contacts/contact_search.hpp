#pragma once
// Contacts of N discs (spheres) in an orthogonal, periodic or open box by a cell list:
// O(N) for a packing, each contact found from both sides (the graph is full).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "jamvib/core/contacts/contact_graph.hpp"
#include "jamvib/core/geometry/box.hpp"
#include "jamvib/core/geometry/geometry.hpp"

namespace jamvib::core {

// A cell list over N points in an orthogonal box (periodic or open per axis): visits,
// for a point, every other point whose cell lies within one cell along each axis, which
// holds all points closer than `reach`. Cells are at least `reach` wide; there are never
// more than about 2N + 8 of them, so a sparse set of points in a huge box costs O(N)
// memory, not one cell per reach³ of empty space (and no cell index can overflow).
template <int Dim>
class CellList {
 public:
  CellList(const std::vector<Vector<Dim>>& positions, const Box<Dim>& box, double reach)
      : positions_(positions), box_(box) {
    if (!(reach > 0.0) || !std::isfinite(reach))
      throw std::invalid_argument("cell list: the reach must be positive and finite, got " + std::to_string(reach));
    for (int d = 0; d < Dim; ++d)
      if (!(box.length[d] > 0.0) || !std::isfinite(box.length[d]))
        throw std::invalid_argument("cell list: the box length must be positive and finite, got " +
                                    std::to_string(box.length[d]));
    const long long limit = 2 * static_cast<long long>(positions.size()) + 8;
    double width = reach;
    while (true) {
      long long total = 1;
      for (int d = 0; d < Dim; ++d) {
        const double count = std::floor(box.length[d] / width);
        cells_[d] = count < 1.0 ? 1 : count > 1e9 ? 1000000000 : static_cast<int>(count);
        total = std::min(total * cells_[d], limit + 1);
      }
      if (total <= limit) break;
      width *= 1.5;
    }
    std::size_t total = 1;
    for (int d = 0; d < Dim; ++d) total *= static_cast<std::size_t>(cells_[d]);
    head_.assign(total, -1);
    next_.assign(positions.size(), -1);
    cell_.resize(positions.size());
    std::vector<std::size_t> occupancy(total, 0);
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const std::size_t c = index_of(positions[i], cell_[i]);
      next_[i] = head_[c];
      head_[c] = static_cast<long long>(i);
      most_ = std::max(most_, ++occupancy[c]);
    }
    cell_measure_ = 1.0;
    for (int d = 0; d < Dim; ++d) cell_measure_ *= box.length[d] / cells_[d];
  }

  // The most points in one cell, and a cell's area (volume): a query costs O(most).
  std::size_t most_in_a_cell() const { return most_; }
  double cell_measure() const { return cell_measure_; }

  // visit(j, separation) for every j != i in the neighbouring cells, separation being the
  // minimum image of x_j - x_i.
  template <class Visit>
  void for_each_near(std::size_t i, Visit&& visit) const {
    visited_.clear();
    std::array<int, Dim> offset;
    offset.fill(-1);
    while (true) {
      std::size_t index = 0;
      bool inside = true;
      for (int d = Dim - 1; d >= 0; --d) {
        int c = cell_[i][d] + offset[d];
        if (box_.periodic[d]) {
          c = (c + cells_[d]) % cells_[d];
        } else if (c < 0 || c >= cells_[d]) {
          inside = false;
        }
        index = index * static_cast<std::size_t>(cells_[d]) + static_cast<std::size_t>(inside ? c : 0);
      }
      if (inside && std::find(visited_.begin(), visited_.end(), index) == visited_.end()) {
        visited_.push_back(index);  // with fewer than 3 cells along an axis, offsets repeat cells
        for (long long j = head_[index]; j >= 0; j = next_[j]) {
          if (static_cast<std::size_t>(j) == i) continue;
          visit(static_cast<std::size_t>(j), box_.minimum_image(positions_[j] - positions_[i]));
        }
      }
      int d = 0;
      while (d < Dim && ++offset[d] > 1) offset[d++] = -1;
      if (d == Dim) break;
    }
  }

 private:
  std::size_t index_of(const Vector<Dim>& x, std::array<int, Dim>& c) const {
    std::size_t index = 0;
    for (int d = Dim - 1; d >= 0; --d) {
      double s = (x[d] - box_.lo[d]) / box_.length[d];
      if (box_.periodic[d]) s -= std::floor(s);
      const double scaled = s * cells_[d];
      c[d] = !(scaled >= 0.0) ? 0 : scaled >= cells_[d] - 1 ? cells_[d] - 1 : static_cast<int>(scaled);  // NaN: cell 0
      index = index * static_cast<std::size_t>(cells_[d]) + static_cast<std::size_t>(c[d]);
    }
    return index;
  }

  const std::vector<Vector<Dim>>& positions_;
  Box<Dim> box_;
  std::array<int, Dim> cells_{};
  std::vector<long long> head_, next_;
  std::vector<std::array<int, Dim>> cell_;
  std::size_t most_ = 0;
  double cell_measure_ = 0.0;
  mutable std::vector<std::size_t> visited_;
};

// The cell list of a search for pairs closer than `reach` among particles whose radius is
// at least `smallest_radius`, after refusing what it cannot search soundly: a periodic box
// shorter than twice the reach, where a pair would meet through two images, and a pile of
// centres (below).
template <int Dim>
CellList<Dim> pair_search_cells(const std::vector<Vector<Dim>>& positions, const Box<Dim>& box, double reach,
                                double smallest_radius) {
  for (int d = 0; d < Dim; ++d)
    if (box.periodic[d] && box.length[d] < 2.0 * reach)
      throw std::invalid_argument("contact search: the periodic box length " + std::to_string(box.length[d]) +
                                  " is less than twice the contact reach " + std::to_string(reach));
  CellList<Dim> cells(positions, box, reach);
  // Soft particles overlap, but a cell holding many more centres than discs of the
  // smallest radius would tile it eight times over is no packing (atoms at one point):
  // refused, rather than searched in O(N^2).
  const double allowed = 64.0 + 8.0 * cells.cell_measure() / particle_measure(Dim, smallest_radius);
  if (static_cast<double>(cells.most_in_a_cell()) > allowed)
    throw std::invalid_argument("contact search: " + std::to_string(cells.most_in_a_cell()) +
                                " particle centres share one cell of the contact reach " + std::to_string(reach) +
                                ", far denser than any packing (coincident atoms?)");
  return cells;
}

template <int Dim>
void find_contacts(const std::vector<Vector<Dim>>& positions, const std::vector<double>& radii, const Box<Dim>& box,
                   double skin, ContactGraph<Dim>& graph) {
  const int n = static_cast<int>(positions.size());
  if (static_cast<int>(radii.size()) != n) throw std::invalid_argument("contact search: positions and radii differ in size");
  graph.reset(n);
  if (n == 0) {
    graph.finalize();
    return;
  }
  const double reach = 2.0 * *std::max_element(radii.begin(), radii.end()) + skin;
  const CellList<Dim> cells =
      pair_search_cells(positions, box, reach, *std::min_element(radii.begin(), radii.end()));
  for (int i = 0; i < n; ++i)
    cells.for_each_near(i, [&](std::size_t j, const Vector<Dim>& separation) {
      double distance = 0.0, overlap = 0.0;
      if (in_contact<Dim>(separation, radii[i], radii[j], skin, &distance, &overlap))
        graph.add(i, static_cast<int>(j), separation, distance, overlap);
    });
  graph.finalize();
}

}  // namespace jamvib::core
