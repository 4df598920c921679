#pragma once
// The cosine boundary profile of the paper's compression–decompression protocol
// ([PGS], Supplemental Sec. I, Eq. (1)):
//
//     L(t) = L_f + (L_0 - L_f)/2 * (1 + cos(2π (t - t0)/T)),
//
// written here for the scale factor s(t) = L(t)/L_0, which every periodic dimension shares.
// One period compresses from s = 1 to s = s_f and decompresses back, with zero strain rate
// at both ends. Before t0 the box rests at s = 1; after t0 + cycles·T it rests where the
// profile ended (s_f after half a period, 1 after whole periods).

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "jamvib/core/geometry/geometry.hpp"

namespace jamvib::core {

class CosineProfile {
 public:
  // final_scale = L_f / L_0 (> 0), period T (> 0), start time t0, cycles (> 0).
  CosineProfile(double final_scale, double period, double start_time, double cycles)
      : final_scale_(final_scale), period_(period), start_time_(start_time), cycles_(cycles) {
    if (!(final_scale > 0.0) || !std::isfinite(final_scale))
      throw std::invalid_argument("cosine profile: final scale L_f/L_0 must be positive and finite, got " +
                                  std::to_string(final_scale));
    if (!(period > 0.0) || !std::isfinite(period))
      throw std::invalid_argument("cosine profile: period must be positive and finite, got " + std::to_string(period));
    if (!(cycles > 0.0) || !std::isfinite(cycles))
      throw std::invalid_argument("cosine profile: cycles must be positive and finite, got " + std::to_string(cycles));
    if (!std::isfinite(start_time))
      throw std::invalid_argument("cosine profile: start time must be finite");
  }

  // L_f / L_0 that takes a packing of fraction phi0 to phi_max by isotropic scaling in
  // d dimensions: phi ∝ 1/L^d, so s_f = (phi0/phi_max)^(1/d).
  static double scale_for_packing_fraction(int dim, double phi0, double phi_max) {
    if (!(phi0 > 0.0) || !(phi_max > 0.0) || !std::isfinite(phi0) || !std::isfinite(phi_max))
      throw std::invalid_argument("cosine profile: packing fractions must be positive and finite (phi0 = " +
                                  std::to_string(phi0) + ", phi_max = " + std::to_string(phi_max) + ")");
    return std::pow(phi0 / phi_max, 1.0 / dim);
  }

  double final_scale() const { return final_scale_; }
  double period() const { return period_; }
  double start_time() const { return start_time_; }
  double cycles() const { return cycles_; }
  double end_time() const { return start_time_ + cycles_ * period_; }

  // Phase 2π(t - t0)/T clamped to the active window [t0, t0 + cycles·T].
  double phase(double time) const {
    const double t = std::min(std::max(time, start_time_), end_time());
    return 2.0 * pi * (t - start_time_) / period_;
  }
  bool active(double time) const { return time > start_time_ && time < end_time(); }

  // s(t) = L(t)/L_0 = s_f + (1 - s_f)/2 (1 + cos θ).
  double scale(double time) const {
    return final_scale_ + 0.5 * (1.0 - final_scale_) * (1.0 + std::cos(phase(time)));
  }
  // ds/dt = -(1 - s_f) π/T sin θ inside the window, 0 outside.
  double scale_rate(double time) const {
    if (!active(time)) return 0.0;
    return -(1.0 - final_scale_) * pi / period_ * std::sin(phase(time));
  }

  // Volumetric strain ε_v = 1 - V/V_0 = 1 - s^d and its rate dε_v/dt = -d s^(d-1) ds/dt.
  double volumetric_strain_rate(int dim, double time) const {
    return -dim * std::pow(scale(time), dim - 1) * scale_rate(time);
  }

  // Mean |dε_v/dt| over one half period (compression): |Δε_v| / (T/2). Inputs use this to
  // derive the period from the paper's mean volumetric strain rate ⟨ε̇_v⟩.
  static double period_for_mean_strain_rate(int dim, double final_scale, double mean_rate) {
    if (!(mean_rate > 0.0))
      throw std::invalid_argument("cosine profile: mean strain rate must be positive, got " + std::to_string(mean_rate));
    const double strain = std::abs(1.0 - std::pow(final_scale, dim));
    return 2.0 * strain / mean_rate;
  }

 private:
  double final_scale_;
  double period_;
  double start_time_;
  double cycles_;
};

}  // namespace jamvib::core
