#pragma once
// Partial static structure factors on the reciprocal lattice of a periodic box ([PGS],
// Supplemental Sec. III, Eq. for S_νβ):
//
//   S_νβ(q) = (1/N) Σ_{i∈ν} Σ_{j∈β} [cos(q·r_i) cos(q·r_j) + sin(q·r_i) sin(q·r_j)]
//           = (1/N) Re[ρ_ν(q) ρ_β(q)*],   ρ_ν(q) = Σ_{i∈ν} exp(i q·r_i),
//
// S = S_LL + S_SS + 2 S_mix, averaged over the wavevectors q = 2π (n_x/L_x, n_y/L_y, …)
// with q_min ≤ |q| < q_max in radial bins. exp(i q·r) comes from per-axis powers of
// exp(i 2π x/L) (one complex product per axis step, no trigonometry per q): the cost is
// O(N × number of q) multiply-adds, and the powers carry a relative error ~ n ε.

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "jamvib/core/geometry/geometry.hpp"
#include "jamvib/core/geometry/species.hpp"

namespace jamvib::core {

struct StructureFactor {
  std::vector<double> q_lo, q_hi;    // bin edges
  std::vector<long> wavevectors;     // number of q (counting q and −q) in each bin
  std::vector<double> s_ll, s_ss, s_mix, s_total;
};

// What structure_factor() costs for n particles in this box up to q_max. The grid of
// q = 2π m / L up to q_max grows as (q_max L)^d; sizes that could not be stored or summed in
// reasonable time are refused rather than failed in the allocator. The work is N per
// wavevector, about 10 ns per multiply-add on this machine's cores: 1e11 is a quarter of an
// hour, about 100 times the paper's 3000-disc frame at q_max = 20/r_L.
struct StructureFactorCost {
  static constexpr double kMostWavevectors = 1e10, kMostPowers = 5e8, kMostWork = 1e11;
  double wavevectors = 0.0, phase_factors = 0.0, work = 0.0;
  bool affordable(double most_work = kMostWork) const {
    return std::isfinite(work) && wavevectors <= kMostWavevectors && phase_factors <= kMostPowers && work <= most_work;
  }
};

template <int Dim>
StructureFactorCost structure_factor_cost(std::size_t n, const Eigen::Matrix<double, Dim, 1>& box_length, double q_max) {
  StructureFactorCost cost;
  cost.wavevectors = 1.0;
  for (int d = 0; d < Dim; ++d) {
    const double reach = std::floor(q_max * box_length[d] / (2.0 * pi));
    cost.wavevectors *= 2.0 * reach + 1.0;
    cost.phase_factors += static_cast<double>(n) * (reach + 1.0);
  }
  cost.work = cost.wavevectors * static_cast<double>(n);
  return cost;
}

// The largest q_max ≤ wanted whose cost stays within most_work (and the storage limits):
// wanted itself when affordable, else found by bisection (the cost only grows with q_max),
// to 1e-9 of wanted.
template <int Dim>
double affordable_q_max(std::size_t n, const Eigen::Matrix<double, Dim, 1>& box_length, double wanted,
                        double most_work) {
  if (structure_factor_cost<Dim>(n, box_length, wanted).affordable(most_work)) return wanted;
  double lo = 0.0, hi = wanted;
  while (hi - lo > 1e-9 * wanted) {
    const double mid = 0.5 * (lo + hi);
    (structure_factor_cost<Dim>(n, box_length, mid).affordable(most_work) ? lo : hi) = mid;
  }
  return lo;
}

template <int Dim>
StructureFactor structure_factor(const std::vector<Eigen::Matrix<double, Dim, 1>>& positions,
                                 const std::vector<int>& species, const Eigen::Matrix<double, Dim, 1>& box_length,
                                 double q_max, double bin_width) {
  const std::size_t n = positions.size();
  if (n == 0) throw std::invalid_argument("structure factor: no particles");
  if (!(q_max > 0.0) || !(bin_width > 0.0)) throw std::invalid_argument("structure factor: q_max and bin width must be positive");
  const StructureFactorCost cost = structure_factor_cost<Dim>(n, box_length, q_max);
  if (!cost.affordable()) {
    char message[400];
    std::snprintf(message, sizeof message,
                  "structure factor: q_max = %g over a box of length %g needs %.3g wavevectors, %.3g phase factors "
                  "(%.3g GB) and %.3g multiply-adds over %zu particles (at most %.0e, %.0e and %.0e); lower q_max",
                  q_max, box_length.maxCoeff(), cost.wavevectors, cost.phase_factors, 16.0 * cost.phase_factors / 1e9,
                  cost.work, n, StructureFactorCost::kMostWavevectors, StructureFactorCost::kMostPowers,
                  StructureFactorCost::kMostWork);
    throw std::invalid_argument(message);
  }
  std::array<int, Dim> n_max{};
  for (int d = 0; d < Dim; ++d) n_max[d] = static_cast<int>(std::floor(q_max * box_length[d] / (2.0 * pi)));
  const int bins = static_cast<int>(std::ceil(q_max / bin_width));
  StructureFactor result;
  result.wavevectors.assign(bins, 0);
  result.s_ll.assign(bins, 0.0);
  result.s_ss.assign(bins, 0.0);
  result.s_mix.assign(bins, 0.0);
  result.s_total.assign(bins, 0.0);
  for (int b = 0; b < bins; ++b) {
    result.q_lo.push_back(b * bin_width);
    result.q_hi.push_back(std::min((b + 1) * bin_width, q_max));
  }
  // Per particle and axis: exp(i 2π m x_d / L_d) for m = 0..n_max[d].
  std::array<std::vector<std::complex<double>>, Dim> powers;
  for (int d = 0; d < Dim; ++d) {
    powers[d].resize(n * (n_max[d] + 1));
    for (std::size_t i = 0; i < n; ++i) {
      const std::complex<double> step = std::polar(1.0, 2.0 * pi * positions[i][d] / box_length[d]);
      std::complex<double> value(1.0, 0.0);
      for (int m = 0; m <= n_max[d]; ++m) {
        powers[d][i * (n_max[d] + 1) + m] = value;
        value *= step;
      }
    }
  }
  auto power = [&](int d, std::size_t i, int m) {
    const std::complex<double> value = powers[d][i * (n_max[d] + 1) + std::abs(m)];
    return m >= 0 ? value : std::conj(value);
  };
  // Half of q-space (first nonzero component positive): q and −q give the same S.
  std::array<int, Dim> m{};
  for (int d = 0; d < Dim; ++d) m[d] = -n_max[d];
  while (true) {
    int first_nonzero = 0;
    while (first_nonzero < Dim && m[first_nonzero] == 0) ++first_nonzero;
    if (first_nonzero < Dim && m[first_nonzero] > 0) {
      double q2 = 0.0;
      for (int d = 0; d < Dim; ++d) q2 += std::pow(2.0 * pi * m[d] / box_length[d], 2);
      const double q = std::sqrt(q2);
      if (q < q_max) {
        std::complex<double> rho_large(0.0, 0.0), rho_small(0.0, 0.0), rho_all(0.0, 0.0);
        for (std::size_t i = 0; i < n; ++i) {
          std::complex<double> e = power(0, i, m[0]);
          for (int d = 1; d < Dim; ++d) e *= power(d, i, m[d]);
          rho_all += e;
          if (species[i] == kLarge) rho_large += e;
          if (species[i] == kSmall) rho_small += e;
        }
        const int b = std::min(bins - 1, static_cast<int>(q / bin_width));
        result.wavevectors[b] += 2;
        result.s_ll[b] += 2.0 * std::norm(rho_large) / n;
        result.s_ss[b] += 2.0 * std::norm(rho_small) / n;
        result.s_mix[b] += 2.0 * (rho_large * std::conj(rho_small)).real() / n;
        result.s_total[b] += 2.0 * std::norm(rho_all) / n;
      }
    }
    int d = Dim - 1;  // odometer over m ∈ [−n_max, n_max]^d
    while (d >= 0) {
      if (++m[d] <= n_max[d]) break;
      m[d] = -n_max[d];
      --d;
    }
    if (d < 0) break;
  }
  for (int b = 0; b < bins; ++b) {
    if (result.wavevectors[b] == 0) continue;
    const double count = static_cast<double>(result.wavevectors[b]);
    result.s_ll[b] /= count;
    result.s_ss[b] /= count;
    result.s_mix[b] /= count;
    result.s_total[b] /= count;
  }
  return result;
}

}  // namespace jamvib::core
