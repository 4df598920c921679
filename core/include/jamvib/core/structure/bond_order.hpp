#pragma once
// Orientational order of a set of unit vectors (the contact normals of one particle):
//   2d: ψ_L = |(1/N_c) Σ_k exp(i L θ_k)|, θ_k the angle of n_k from the x axis
//       ([PGS], Supplemental Sec. V: Q6_j for L = 6);
//   3d: Steinhardt's q_L = sqrt(4π/(2L+1) Σ_m |(1/N_c) Σ_k Y_Lm(n_k)|²)
//       (Steinhardt, Nelson, Ronchetti, PRB 28, 784 (1983)), here over contacts.
// Zero contacts give 0, never NaN.

#include <Eigen/Core>

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include "jamvib/core/geometry/geometry.hpp"

namespace jamvib::core {

template <int Dim>
class BondOrder {
  static_assert(Dim == 2 || Dim == 3, "jamvib supports d = 2 and d = 3");

 public:
  explicit BondOrder(int degree) : degree_(degree) {
    if (degree < 1 || degree > 32)
      throw std::invalid_argument("bond order: degree must be in 1..32, got " + std::to_string(degree));
    if constexpr (Dim == 3) {
      // N_lm (-1)^m (2m-1)!! with N_lm = sqrt((2l+1)/(4π) (l-m)!/(l+m)!): Y_lm(n) is this
      // times (n_x + i n_y)^m R_lm(n_z), R the associated Legendre function over sin^m θ,
      // which keeps the poles free of 0/0.
      const int l = degree;
      prefactor_.resize(static_cast<std::size_t>(l) + 1);
      for (int m = 0; m <= l; ++m) {
        double ratio = 1.0;  // (l-m)!/(l+m)!
        for (int k = l - m + 1; k <= l + m; ++k) ratio /= k;
        double double_factorial = 1.0;
        for (int k = 2 * m - 1; k > 1; k -= 2) double_factorial *= k;
        prefactor_[m] = std::sqrt((2.0 * l + 1.0) / (4.0 * pi) * ratio) * (m % 2 ? -1.0 : 1.0) * double_factorial;
      }
      sums_.assign(static_cast<std::size_t>(l) + 1, {0.0, 0.0});
    }
  }

  int degree() const { return degree_; }
  int count() const { return count_; }

  void clear() {
    count_ = 0;
    sum2d_ = {0.0, 0.0};
    if constexpr (Dim == 3) std::fill(sums_.begin(), sums_.end(), std::complex<double>(0.0, 0.0));
  }

  // Number of complex terms one normal contributes: 1 in 2d, L + 1 (m = 0..L) in 3d.
  int terms() const { return Dim == 2 ? 1 : degree_ + 1; }

  // The terms of unit normal n: exp(i L θ) = (n_x + i n_y)^L in 2d; Y_Lm(n), m = 0..L, in
  // 3d. Computed once per contact, they can be accumulated into several BondOrders.
  void harmonics(const Eigen::Matrix<double, Dim, 1>& n, std::complex<double>* out) const {
    const std::complex<double> e(n[0], n[1]);
    if constexpr (Dim == 2) {
      out[0] = power(e, degree_);
    } else {
      const int l = degree_;
      const double z = n[2];
      std::complex<double> e_m(1.0, 0.0);  // (n_x + i n_y)^m
      for (int m = 0; m <= l; ++m) {
        // R_l^m by the three-term recurrence in l at fixed m, from R_m^m = 1.
        double r = 1.0;
        if (l > m) {
          double r_previous = 1.0;
          r = z * (2 * m + 1);
          for (int k = m + 2; k <= l; ++k) {
            const double next = ((2 * k - 1) * z * r - (k + m - 1) * r_previous) / (k - m);
            r_previous = r;
            r = next;
          }
        }
        out[m] = prefactor_[m] * r * e_m;
        e_m = times(e_m, e);
      }
    }
  }

  // The same terms from a separation s (any length > 0) and its |s|², for callers that
  // need no distance. 2d: z = (s_x + i s_y)²/|s|², of unit modulus to rounding, raised to
  // L/2 (times s/|s| for odd L), which takes no square root for even L; s² neither
  // overflows nor underflows for 1e-154 < |s| < 1e154. Equal to harmonics(s/|s|) to a
  // few ulps, not bit for bit.
  void harmonics_of_separation(const Eigen::Matrix<double, Dim, 1>& s, double squared_length,
                               std::complex<double>* out) const {
    if constexpr (Dim == 2) {
      const std::complex<double> e(s[0], s[1]);
      const std::complex<double> square = times(e, e);
      const std::complex<double> z(square.real() / squared_length, square.imag() / squared_length);
      const std::complex<double> even = degree_ >= 2 ? power(z, degree_ / 2) : std::complex<double>(1.0, 0.0);
      out[0] = degree_ % 2 == 0 ? even : times(even, e / std::sqrt(squared_length));
    } else {
      harmonics(s / std::sqrt(squared_length), out);
    }
  }

  void accumulate(const std::complex<double>* terms_of_one_normal) {
    ++count_;
    if constexpr (Dim == 2) {
      sum2d_ += terms_of_one_normal[0];
    } else {
      for (int m = 0; m <= degree_; ++m) sums_[m] += terms_of_one_normal[m];
    }
  }

  // n must be a unit vector.
  void add(const Eigen::Matrix<double, Dim, 1>& n) {
    std::complex<double> buffer[33];
    harmonics(n, buffer);
    accumulate(buffer);
  }

  double value() const {
    if constexpr (Dim == 2) {
      return value_of(&sum2d_, count_, degree_);
    } else {
      return value_of(sums_.data(), count_, degree_);
    }
  }

  // The order of `count` normals whose terms sum to sums[0..terms()): what value() returns
  // for them, for callers that keep the sums of many particles themselves.
  static double value_of(const std::complex<double>* sums, int count, int degree) {
    if (count == 0) return 0.0;
    if constexpr (Dim == 2) {
      return std::sqrt(std::norm(sums[0])) / count;
    } else {
      // |q_l,-m| = |q_lm|, so Σ_m over -l..l is |q_l0|² + 2 Σ_{m>0} |q_lm|².
      double total = std::norm(sums[0]);
      for (int m = 1; m <= degree; ++m) total += 2.0 * std::norm(sums[m]);
      return std::sqrt(4.0 * pi / (2.0 * degree + 1.0) * total) / count;
    }
  }

 private:
  // Plain (a + ib)(c + id): the inputs are unit-modulus and finite, so std::complex's
  // Annex G NaN/infinity recovery (a branch and a libgcc call per product) is not needed.
  static std::complex<double> times(std::complex<double> a, std::complex<double> b) {
    return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
  }
  // Square-and-multiply without its two idle steps, a product with the initial 1 and a
  // squaring after the last bit: for L = 6 two products, e² · (e² e²), instead of five. The
  // bits are those of the full loop (the product with 1 is exact, up to the sign of a zero).
  static std::complex<double> power(std::complex<double> base, int exponent) {
    // The default degree's powers straight-line, with the products of the loop below:
    // e⁶ = e² · (e² e²), and z³ = z · z² (2d's default from a separation).
    if (exponent == 6) {
      const std::complex<double> square = times(base, base);
      return times(square, times(square, square));
    }
    if (exponent == 3) return times(base, times(base, base));
    std::complex<double> result(1.0, 0.0);
    bool first = true;
    for (;;) {
      if (exponent & 1) {
        result = first ? base : times(result, base);
        first = false;
      }
      exponent >>= 1;
      if (exponent == 0) return result;
      base = times(base, base);
    }
  }

  int degree_;
  int count_ = 0;
  std::complex<double> sum2d_{0.0, 0.0};
  std::vector<double> prefactor_;
  std::vector<std::complex<double>> sums_;
};

}  // namespace jamvib::core
