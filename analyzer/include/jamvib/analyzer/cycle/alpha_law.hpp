#pragma once
// The low-frequency exponent against the distance from jamming ([PGS] Fig. 4):
//   offset law  α = α0 + A Δφ^ν   (the paper's monodisperse fit)
//   power law   α = α0 Δφ^ν       (the paper's bidisperse fit)
// by weighted least squares (weights 1/σ_α²). For a fixed ν both laws are linear in their
// other parameters, so ν is found by a one-dimensional search of the profiled χ²(ν)
// (variable projection: no starting guess, no local-minimum trap in the linear
// parameters), then all parameters' errors come from the covariance (JᵀWJ)⁻¹ at the
// optimum, scaled by the reduced χ² when it exceeds 1 (errors that underestimate the
// scatter).

#include <string>
#include <vector>

#include "jamvib/analyzer/io/tables.hpp"

namespace jamvib {

enum class AlphaLaw { Offset, Power };

struct AlphaLawFit {
  bool valid = false;
  AlphaLaw law = AlphaLaw::Power;
  double alpha0 = 0.0, amplitude = 0.0, nu = 0.0;  // amplitude: A of the offset law (0 for power)
  double alpha0_error = 0.0, amplitude_error = 0.0, nu_error = 0.0;
  double chi2_reduced = 0.0;
  int points = 0;
  std::string note;
};

// Points with Δφ <= 0 or a non-finite α are left out; σ <= 0 everywhere means unweighted.
AlphaLawFit fit_alpha_law(const std::vector<double>& dphi, const std::vector<double>& alpha,
                          const std::vector<double>& error, AlphaLaw law);

struct AlphaBranches {
  AlphaLawFit compression, decompression;
  std::string csv;  // step, phi, branch, dphi, alpha, alpha_error per frame with a valid α
};
// The columns (names and units) of AlphaBranches::csv.
TableColumns alpha_branch_columns();
// From a `jamvib modes` table (frames in cycle order; the densest frame splits the branches)
// and the densities of `jamvib jamming`: Δφ = φ − φ_J on compression, φ − φ_uJ on
// decompression. `column` names the α column (and column + "_error" its error).
AlphaBranches fit_alpha_branches(const std::string& modes_csv, double phi_jamming, double phi_unjamming, AlphaLaw law,
                                 const std::string& column = "alpha");
// The same on a table read once (read_modes_table: step, phi and the α windows' columns
// with their errors, the shifted windows where the table has them), for several fits of
// one table.
CsvTable read_modes_table(const std::string& modes_csv);
AlphaBranches fit_alpha_branches(const CsvTable& table, double phi_jamming, double phi_unjamming, AlphaLaw law,
                                 const std::string& column = "alpha");

// ν is only as good as the choices under it: the window of α and the density Δφ is
// measured from. The sensitivity is the same fit for every pair of the three windows of
// `jamvib modes` (alpha, alpha_down, alpha_up; those the table has) and the given choices
// of (φ_J, φ_uJ), the central fit (alpha, the first choice) included.
struct JammingChoice {
  std::string name;        // e.g. "peak of dn/dphi", "half-rise", "quenched pressure -> 0"
  double phi_jamming = 0.0, phi_unjamming = 0.0;
};
struct AlphaSensitivity {
  std::string column, window, densities;
  double phi_jamming = 0.0, phi_unjamming = 0.0;
  AlphaLawFit compression, decompression;
};
// `central`: fit_alpha_branches of the same table at the first choice, when already made
// (taken as the central row instead of fitting it again).
std::vector<AlphaSensitivity> alpha_sensitivity(const CsvTable& table, const std::vector<JammingChoice>& densities,
                                                AlphaLaw law, const AlphaBranches* central = nullptr);

}  // namespace jamvib
