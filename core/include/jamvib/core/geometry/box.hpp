#pragma once
// The simulation box of a frame, and the one minimum image of both products: orthogonal
// boxes (the analyzer's frames) and LAMMPS's triclinic cells (the plugin's stored
// references) alike.

#include <Eigen/Core>

#include <array>
#include <cmath>

namespace jamvib::core {

template <int Dim>
using Vector = Eigen::Matrix<double, Dim, 1>;

template <int Dim>
struct Box {
  Vector<Dim> lo = Vector<Dim>::Zero();
  Vector<Dim> length = Vector<Dim>::Ones();
  std::array<bool, Dim> periodic{};
  // Tilt factors of a triclinic cell in LAMMPS's order (yz, xz, xy: Domain::h[3..5]), the
  // cell's edges a = (lx, 0, 0), b = (xy, ly, 0), c = (xz, yz, lz); all 0 for an orthogonal box.
  std::array<double, 3> tilt{};

  double measure() const { return length.prod(); }

  // Minimum image of a separation along the periodic axes, in LAMMPS's order
  // (Domain::minimum_image): from the last axis to the first, an image along z moving x and
  // y by the tilt and one along y moving x, each by the nearest whole number of periods.
  void wrap(double* separation) const {
    if constexpr (Dim == 3) {
      if (periodic[2]) {
        const double n = std::round(separation[2] / length[2]);
        separation[2] -= n * length[2];
        if (tilt[0] != 0.0) separation[1] -= n * tilt[0];
        if (tilt[1] != 0.0) separation[0] -= n * tilt[1];
      }
    }
    if (periodic[1]) {
      const double n = std::round(separation[1] / length[1]);
      separation[1] -= n * length[1];
      if (tilt[2] != 0.0) separation[0] -= n * tilt[2];
    }
    if (periodic[0]) separation[0] -= std::round(separation[0] / length[0]) * length[0];
  }
  Vector<Dim> minimum_image(Vector<Dim> separation) const {
    wrap(separation.data());
    return separation;
  }
};

}  // namespace jamvib::core
