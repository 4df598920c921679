#pragma once
// Frames with known physics for the analyzer's tests, built in memory (same on every rank).
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "jamvib/analyzer/io/frames.hpp"

namespace jamvib::testing {

// A triangular crystal of `cells` × 2·`cells` discs of radius `radius` at nearest-neighbour
// spacing `spacing` in a periodic box that fits it exactly; each coordinate moved by a
// uniform random amount up to `jitter` (0: perfect). Contacts are the nearest neighbours
// when 2r/√3 < spacing < 2r.
inline Frame triangular_crystal(int cells, double spacing, double radius, double jitter = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  Frame frame;
  frame.source = "triangular crystal";
  const double h = spacing * std::sqrt(3.0) / 2.0;
  for (int row = 0; row < 2 * cells; ++row)
    for (int col = 0; col < cells; ++col) {
      frame.ids.push_back(static_cast<std::int64_t>(frame.ids.size()) + 1);
      frame.types.push_back(1);
      frame.radii.push_back(radius);
      const double dx = jitter > 0.0 ? u(rng) : 0.0, dy = jitter > 0.0 ? u(rng) : 0.0;
      frame.positions.push_back({spacing * (col + 0.5 * (row % 2)) + dx, h * row + dy, 0.0});
    }
  frame.box.length = core::Vector<3>(spacing * cells, 2 * h * cells, 1.0);
  frame.box.periodic = {true, true, true};
  frame.dimension = 2;
  return frame;
}

// Adds a disc of radius `radius` at (x, y) (an isolated rattler when it touches nothing).
inline void add_disc(Frame& frame, double x, double y, double radius, int type = 2) {
  frame.ids.push_back(static_cast<std::int64_t>(frame.ids.size()) + 1);
  frame.types.push_back(type);
  frame.radii.push_back(radius);
  frame.positions.push_back({x, y, 0.0});
}

// An empty periodic square box of side `side`.
inline Frame empty_box(double side) {
  Frame frame;
  frame.source = "box";
  frame.box.length = core::Vector<3>(side, side, 1.0);
  frame.box.periodic = {true, true, true};
  frame.dimension = 2;
  return frame;
}

// An fcc crystal of `cells`³ cubic cells (4 spheres each) of radius `radius` at
// nearest-neighbour spacing `spacing` (cube edge spacing √2) in a periodic box that fits it
// exactly. Contacts are the 12 nearest neighbours when spacing < 2r < √2 spacing (the next
// shell, at √2 spacing, out of reach).
inline Frame fcc_crystal(int cells, double spacing, double radius) {
  Frame frame;
  frame.source = "fcc crystal";
  const double edge = spacing * std::sqrt(2.0);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      for (int k = 0; k < cells; ++k)
        for (const auto& b : basis) {
          frame.ids.push_back(static_cast<std::int64_t>(frame.ids.size()) + 1);
          frame.types.push_back(1);
          frame.radii.push_back(radius);
          frame.positions.push_back({edge * (i + b[0]), edge * (j + b[1]), edge * (k + b[2])});
        }
  frame.box.length = core::Vector<3>(edge * cells, edge * cells, edge * cells);
  frame.box.periodic = {true, true, true};
  frame.dimension = 3;
  return frame;
}

}  // namespace jamvib::testing
