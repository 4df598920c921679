#pragma once
// Jamming and unjamming densities from a fraction n(φ) along one branch ([PGS],
// Supplemental Sec. II): the peak of dn/dφ by the five-point finite-difference stencil,
// O(Δφ⁴) (Fornberg's weights, so uneven φ steps are exact to the same order), refined
// between grid points by the parabola through the peak and its neighbours.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace jamvib {

// Weights w_k with f'(x0) ≈ Σ w_k f(x_k) for any distinct nodes x_k (Fornberg, Math.
// Comp. 51, 699 (1988)); five nodes give the five-point stencil.
std::vector<double> derivative_weights(double x0, const std::vector<double>& nodes);

// dn/dφ at every point of a branch sorted by φ (one-sided five-point stencils at the ends).
std::vector<double> five_point_derivative(const std::vector<double>& phi, const std::vector<double>& n);

// The φ bins the frames are averaged in before the derivative, by default: wider than the
// main job's mean frame spacing (φ 0.80 → 0.95 in 100 frames a branch: 0.0015), so that a
// bin holds a frame even where the cosine profile moves fastest.
inline constexpr double kDefaultJammingBinWidth = 0.002;

struct JammingPoint {
  double phi = 0.0;          // location of the peak of |dn/dφ|
  double peak_slope = 0.0;   // dn/dφ there
  double grid_spacing = 0.0; // local φ step at the peak
  bool found = false;
};

// Peak of |dn/dφ| on one branch (points in any order; they are sorted by φ). With
// bin_width > 0 the points are first averaged in φ bins of that width: dumps evenly spaced in
// time crowd the ends of a cosine branch (steps of 1e-4 in φ), where a jump of a few percent
// of n between two frames — one avalanche in a large packing — would outweigh the transition
// itself; binning puts every part of the branch on a comparable step.
JammingPoint locate_jamming(std::vector<double> phi, std::vector<double> n, double bin_width = 0.0);

// The density of one branch from two species' fractions: the mean of the two peaks, with
// an uncertainty from the grid spacing (half a step at each peak) and from the species
// (half their distance), added in quadrature. A species absent (empty) is left out.
struct BranchDensity {
  bool found = false;
  double phi = 0.0;
  double uncertainty = 0.0;
  JammingPoint large, small;
  // A second, rate-robust marker: the φ at which the species-mean fraction first reaches
  // half its largest value on the branch (linear interpolation; NaN if it never does).
  // Where the peak of dn/dφ sits on an early avalanche (fast compression of a large
  // packing), the two differ; both are reported.
  double midpoint = 0.0;
};
BranchDensity branch_density(const std::vector<double>& phi, const std::vector<double>& n_large,
                             const std::vector<double>& n_small, double bin_width = 0.0);

// The density of one branch of force-balanced (quenched) frames from their pressure: for
// linear contacts p ∝ φ − φ_J just above jamming ([OSLN]), so a straight line
// through the jammed frames (p > 10⁻⁵ of the branch's largest: below that a quenched
// frame has relaxed its overlaps, p = 0 to the minimiser's tolerance) within
// `span` in φ of the least dense jammed frame is extrapolated to p = 0. The uncertainty
// is the fit's standard error of that intercept, and at least half the φ step between the
// last unjammed and the first jammed frame.
BranchDensity pressure_onset(const std::vector<double>& phi, const std::vector<double>& pressure, double span = 0.02);

// φ_J (compression branch) and φ_uJ (decompression branch) from a `jamvib structure`
// table. `on` = "rigid" (non-rattler fractions rigid_L, rigid_S: the default, since the
// fraction with any contact jumps at the start of a dynamic compression, long before the
// packing is rigid), "contact" (n_L, n_S, [PGS]'s n_q) or "pressure" (quenched
// frames only: pressure_onset).
inline constexpr const char* kDefaultJammingOn = "rigid";
struct JammingReport {
  std::string on;
  double bin_width = 0.0;
  BranchDensity jamming, unjamming;
};
JammingReport jamming_from_table(const std::string& csv_path, const std::string& on,
                                 double bin_width = kDefaultJammingBinWidth);

// The columns of the table that `on` reads besides phi and branch: rigid_L, rigid_S
// (rigid), n_L, n_S (contact) or pressure. Throws OptionError for another `on`.
std::vector<std::string> jamming_columns(const std::string& on);

// The same analysis on columns held in memory, one value per frame (what jamming_from_table
// does after reading the table): phi, the branch of each frame ("compression" or
// "decompression"), and `values[c]` the column jamming_columns(on)[c]. `lines` (the table
// line of each frame, or empty) and `source` (the file, or what the columns are) name a bad
// value in the InputError: columns of unequal lengths, a value that is not finite, a branch
// of another name, a branch with too few frames.
struct JammingColumns {
  std::string source;
  std::vector<double> phi;
  std::vector<std::string> branch;
  std::vector<std::vector<double>> values;
  std::vector<long> lines;
};
JammingReport jamming_from_columns(const JammingColumns& columns, const std::string& on,
                                   double bin_width = kDefaultJammingBinWidth);

// The report as `jamvib jamming` writes it (on, detected_on, bin_width, phi_J, phi_uJ: phi,
// uncertainty, half_rise_phi, and each species' peak; null for what was not found).
nlohmann::json jamming_json(const JammingReport& report);

// The densities of such a report read back, as every command that takes one (alpha, moduli,
// summary) reads them: per transition its phi, uncertainty and half_rise_phi; NaN for what
// the report does not have (not found: null; or absent).
struct TransitionDensities {
  double phi, uncertainty, half_rise_phi;
};
struct JammingDensities {
  TransitionDensities jamming, unjamming;  // "phi_J", "phi_uJ"
};
JammingDensities jamming_densities(const nlohmann::json& report);
// The same from a file; InputError (naming it) when it cannot be read or is not JSON.
JammingDensities read_jamming_densities(const std::string& path);

}  // namespace jamvib
