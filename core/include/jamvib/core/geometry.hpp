#pragma once
// Particle measures in d dimensions: what a packing fraction is made of.

#include <cmath>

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

}  // namespace jamvib::core
