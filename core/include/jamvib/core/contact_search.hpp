#pragma once
// Contacts of N discs (spheres) in an orthogonal, periodic or open box by a cell list:
// O(N) for a packing, each contact found from both sides (the graph is full).

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "jamvib/core/contact_graph.hpp"

namespace jamvib::core {

template <int Dim>
struct Box {
  Vector<Dim> lo = Vector<Dim>::Zero();
  Vector<Dim> length = Vector<Dim>::Ones();
  std::array<bool, Dim> periodic{};

  double measure() const { return length.prod(); }
  // Minimum image of a separation along the periodic axes.
  Vector<Dim> minimum_image(Vector<Dim> separation) const {
    for (int d = 0; d < Dim; ++d)
      if (periodic[d]) separation[d] -= length[d] * std::round(separation[d] / length[d]);
    return separation;
  }
};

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
  std::array<int, Dim> cells{};
  for (int d = 0; d < Dim; ++d) {
    if (box.periodic[d] && box.length[d] < 2.0 * reach)
      throw std::invalid_argument("contact search: the periodic box length " + std::to_string(box.length[d]) +
                                  " is less than twice the contact reach " + std::to_string(reach));
    cells[d] = std::max(1, static_cast<int>(std::floor(box.length[d] / reach)));
  }
  auto cell_of = [&](const Vector<Dim>& x, std::array<int, Dim>& c) {
    int index = 0;
    for (int d = Dim - 1; d >= 0; --d) {
      double s = (x[d] - box.lo[d]) / box.length[d];
      if (box.periodic[d]) s -= std::floor(s);
      c[d] = std::min(cells[d] - 1, std::max(0, static_cast<int>(s * cells[d])));
      index = index * cells[d] + c[d];
    }
    return index;
  };
  int total = 1;
  for (int d = 0; d < Dim; ++d) total *= cells[d];
  std::vector<int> head(total, -1), next(n, -1);
  std::vector<std::array<int, Dim>> cell(n);
  for (int i = 0; i < n; ++i) {
    const int c = cell_of(positions[i], cell[i]);
    next[i] = head[c];
    head[c] = i;
  }
  std::vector<int> visited;
  for (int i = 0; i < n; ++i) {
    visited.clear();
    std::array<int, Dim> offset{};
    std::fill(offset.begin(), offset.end(), -1);
    while (true) {
      int index = 0;
      bool inside = true;
      for (int d = Dim - 1; d >= 0; --d) {
        int c = cell[i][d] + offset[d];
        if (box.periodic[d]) {
          c = (c + cells[d]) % cells[d];
        } else if (c < 0 || c >= cells[d]) {
          inside = false;
        }
        index = index * cells[d] + c;
      }
      if (inside && std::find(visited.begin(), visited.end(), index) == visited.end()) {
        visited.push_back(index);  // with fewer than 3 cells along an axis, offsets repeat cells
        for (int j = head[index]; j >= 0; j = next[j]) {
          if (j == i) continue;
          const Vector<Dim> separation = box.minimum_image(positions[j] - positions[i]);
          double distance = 0.0, overlap = 0.0;
          if (in_contact<Dim>(separation, radii[i], radii[j], skin, &distance, &overlap))
            graph.add(i, j, separation, distance, overlap);
        }
      }
      int d = 0;
      while (d < Dim && ++offset[d] > 1) offset[d++] = -1;
      if (d == Dim) break;
    }
  }
  graph.finalize();
}

}  // namespace jamvib::core
