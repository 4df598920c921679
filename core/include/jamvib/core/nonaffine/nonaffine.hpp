#pragma once
// Nonaffine parameter of a particle's neighbourhood ([PGS], Supplemental Sec. VI;
// Ganguly et al., PRE 87, 042801 (2013); Falk & Langer, PRE 57, 7192 (1998)):
//
//   ε_i = Q Δ,  Q = (RᵀR)⁻¹ Rᵀ,   χ_i = Δᵀ P Δ,  P = I − R Q,
//
// with R stacking the reference separations r_j of the neighbours j of i and Δ their
// relative displacements Δ_j = d_j − r_j (d_j the current separation). With R written
// per neighbour, RᵀR = I ⊗ X for X = Σ_j r_j r_jᵀ, so the best-fit displacement gradient
// is J = Y X⁻¹ with Y = Σ_j Δ_j r_jᵀ, and χ = Σ_j |Δ_j − J r_j|² (units of length²; the
// Falk–Langer D²_min without normalisation by the neighbour count).
//
// χ is summed from the residuals, not as Σ|Δ|² − tr(Y X⁻¹ Yᵀ): the difference form loses
// all digits to cancellation when the motion is nearly affine.
//
// The neighbourhood Ω_i (NeighbourRule) and the per-species totals X, X_L, X_S
// (NonaffineTotals) are defined here once for the plugin's compute nonaffine/atom and the
// analyzer's chi.

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "jamvib/core/geometry/species.hpp"

namespace jamvib::core {

// The coarse-graining neighbourhood Ω_i ([PGS], Supplemental Sec. VI, leaves its choice to
// the user): j ∈ Ω_i when r_ij < C (Cutoff), when r_ij < F (r_i + r_j) (Radius), or when i and j
// overlap, r_ij < r_i + r_j (Contacts).
enum class NeighbourRegion { Cutoff, Radius, Contacts };

// The analyzer's default neighbourhood: r_ij < 1.2 (r_i + r_j), the first shell of a
// packing near jamming and no further (the plugin's compute takes its region explicitly).
inline constexpr double kDefaultRadiusFactor = 1.2;

struct NeighbourRule {
  NeighbourRegion region = NeighbourRegion::Radius;
  double value = kDefaultRadiusFactor;  // C for Cutoff, F for Radius; unused for Contacts

  bool uses_radii() const { return region != NeighbourRegion::Cutoff; }

  // j is a neighbour of i closer than this; the cutoff ignores the radii. Every search range
  // and bound of a caller comes from here, and the expression is the same on every rank and
  // in run and rerun, so that neighbour counts agree exactly.
  double limit(double radius_i, double radius_j) const {
    if (region == NeighbourRegion::Cutoff) return value;
    const double sum = radius_i + radius_j;
    return region == NeighbourRegion::Radius ? value * sum : sum;
  }

  // The rule on the squared separation r_ij² (in the reference or the current
  // configuration, as the caller chooses). Coincident centres are never neighbours: their
  // separation gives the fit no direction, and in the reference it would put a pure
  // displacement into χ that no strain can fit.
  bool is_neighbour(double distance_squared, double radius_i, double radius_j) const {
    const double reach_ij = limit(radius_i, radius_j);
    return distance_squared > 0.0 && distance_squared < reach_ij * reach_ij;
  }

  // The farthest a neighbour can be when no radius exceeds radius_max.
  double reach(double radius_max) const { return limit(radius_max, radius_max); }
};

// Sums of χ over the particles with a valid fit, whole and per species (X, X_L, X_S of
// [PGS], Supplemental Sec. VI), and the particle counts. Ranks add up packed() (MPI_SUM)
// before reading them; a particle of neither species counts in X only.
struct NonaffineTotals {
  static constexpr std::size_t kSize = 5;
  double chi = 0.0;                     // X = Σ_i χ_i
  std::array<double, 2> chi_species{};  // X_L, X_S
  double valid = 0.0;                   // particles with a χ
  double invalid = 0.0;                 // particles without one (degenerate or too small a neighbourhood)

  void add_valid(int species, double chi_i) {
    chi += chi_i;
    if (species >= 0) chi_species[species] += chi_i;
    valid += 1;
  }
  void add_invalid() { invalid += 1; }
  // Mean χ over the valid particles; 0, never NaN, when there are none.
  double mean() const { return valid > 0.0 ? chi / valid : 0.0; }

  std::array<double, kSize> packed() const { return {chi, chi_species[kLarge], chi_species[kSmall], valid, invalid}; }
  static NonaffineTotals unpacked(const std::array<double, kSize>& v) {
    NonaffineTotals t;
    t.chi = v[0];
    t.chi_species = {v[1], v[2]};
    t.valid = v[3];
    t.invalid = v[4];
    return t;
  }
};

template <int Dim>
struct NonaffineFit {
  Eigen::Matrix<double, Dim, Dim> gradient = Eigen::Matrix<double, Dim, Dim>::Zero();  // J: Δ ≈ J r
  double chi = 0.0;
  int neighbors = 0;
  bool valid = false;
  double reciprocal_condition = 0.0;  // λ_min / λ_max of X = Σ r rᵀ

  // χ as both products report it: Σ_j |Δ_j − J r_j|², or per neighbour when normalised.
  double reported_chi(bool per_neighbour) const { return per_neighbour ? chi / neighbors : chi; }
  // tr of the symmetric strain (J + Jᵀ)/2: the linear volumetric strain.
  double volumetric() const { return gradient.trace(); }
  // sqrt(½ e:e) of its deviatoric part e = sym(J) − (tr/d) I: the shear invariant.
  double deviatoric() const {
    const Eigen::Matrix<double, Dim, Dim> symmetric = 0.5 * (gradient + gradient.transpose());
    const Eigen::Matrix<double, Dim, Dim> deviator =
        symmetric - symmetric.trace() / Dim * Eigen::Matrix<double, Dim, Dim>::Identity();
    return std::sqrt(0.5 * deviator.squaredNorm());
  }
};

// A strain in d dimensions needs at least d neighbours; fewer (or a `zmin` that asks for
// more) leave the particle without a χ.
constexpr int default_minimum_neighbours(int dimension) { return dimension; }
constexpr int minimum_neighbours_or_default(int requested, int dimension) {
  return requested > 0 ? requested : default_minimum_neighbours(dimension);
}

// Neighbourhoods whose X has λ_min/λ_max below this (fewer than d independent directions:
// collinear in 2d, coplanar in 3d, or nearly so) cannot define a d-dimensional strain.
inline constexpr double kMinReciprocalCondition = 1e-8;

template <int Dim>
class NonaffineFitter {
 public:
  using Vec = Eigen::Matrix<double, Dim, 1>;

  void clear() {
    reference_.clear();
    displacement_.clear();
  }
  // One neighbour: reference separation r = X_j − X_i, current separation d = x_j − x_i.
  void add(const Vec& reference_separation, const Vec& current_separation) {
    reference_.push_back(reference_separation);
    displacement_.push_back(current_separation - reference_separation);
  }
  int size() const { return static_cast<int>(reference_.size()); }

  NonaffineFit<Dim> fit(double min_reciprocal_condition = kMinReciprocalCondition) const {
    NonaffineFit<Dim> result;
    result.neighbors = size();
    if (result.neighbors < Dim) return result;
    Eigen::Matrix<double, Dim, Dim> x = Eigen::Matrix<double, Dim, Dim>::Zero(), y = x;
    for (int k = 0; k < size(); ++k) {
      x += reference_[k] * reference_[k].transpose();
      y += displacement_[k] * reference_[k].transpose();
    }
    // Closed-form eigen-decomposition of the small symmetric X (d = 2, 3).
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, Dim, Dim>> eigen;
    eigen.computeDirect(x);
    const auto& values = eigen.eigenvalues();  // ascending
    if (!(values[Dim - 1] > 0.0)) return result;
    result.reciprocal_condition = values[0] / values[Dim - 1];
    if (!(result.reciprocal_condition >= min_reciprocal_condition)) return result;
    const Eigen::Matrix<double, Dim, Dim> x_inverse =
        eigen.eigenvectors() * values.cwiseInverse().asDiagonal() * eigen.eigenvectors().transpose();
    result.gradient = y * x_inverse;
    double chi = 0.0;
    for (int k = 0; k < size(); ++k) chi += (displacement_[k] - result.gradient * reference_[k]).squaredNorm();
    result.chi = chi;
    result.valid = true;
    return result;
  }

 private:
  std::vector<Vec, Eigen::aligned_allocator<Vec>> reference_, displacement_;
};

}  // namespace jamvib::core
