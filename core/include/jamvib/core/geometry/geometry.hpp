#pragma once
// Particle measures in d dimensions and the packing fraction made of them, as the
// plugin's fix deform/cosine and the analyzer's frames both measure it.

#include <cmath>
#include <cstddef>

namespace jamvib::core {

inline constexpr double pi = 3.14159265358979323846;

// Area of a disc (d = 2) or volume of a ball (d = 3) of radius r.
template <int Dim>
constexpr double particle_measure(double radius) {
  static_assert(Dim == 2 || Dim == 3, "jamvib supports d = 2 and d = 3");
  if constexpr (Dim == 2) {
    return pi * radius * radius;
  } else {
    return 4.0 / 3.0 * pi * radius * radius * radius;
  }
}

// Runtime-dimension form for code that learns d from its input (a dump, a LAMMPS domain).
inline double particle_measure(int dim, double radius) {
  return dim == 2 ? particle_measure<2>(radius) : particle_measure<3>(radius);
}

// Σ of the particle measures of `count` radii (a rank's share, to be summed over ranks).
inline double solid_measure(int dim, const double* radii, std::size_t count) {
  double solid = 0.0;
  for (std::size_t i = 0; i < count; ++i) solid += particle_measure(dim, radii[i]);
  return solid;
}

// φ: the particles' area (volume) over the box's, whose side lengths are given per axis.
template <typename Lengths>
double packing_fraction(int dim, double solid, const Lengths& lengths) {
  double measure = 1.0;
  for (int d = 0; d < dim; ++d) measure *= lengths[d];
  return solid / measure;
}

}  // namespace jamvib::core
