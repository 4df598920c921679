#pragma once
// The linear elastic constants of a frame (core/mechanics/elasticity.hpp for the
// definition): the affine part from the contacts, the nonaffine part −(1/V) Ξᵀ H⁺ Ξ from
// d(d+1)/2 solves H u_J = Ξ_J with one sparse factorisation of the stressed Hessian H (unit
// masses, rattlers removed as for the DOS), distributed over the ranks of the communicator.
//
// H of a periodic network has the d translations as null vectors; Ξ is orthogonal to them,
// and the first particle of the matrix is held in place (its rows and columns replaced by
// the identity times the mean diagonal entry), which removes exactly the translations: the
// held matrix is positive definite if and only if H is positive semidefinite with no null
// vector but the translations. That is checked first, by the DOS's rule for zero and
// negative modes (τ = kZeroModeTolerance, eigensolver.hpp) on H itself: the inertia of
// H − τ‖H‖_∞ I and, when that finds more than the d translations, of H + τ‖H‖_∞ I. A frame
// with more eigenvalues below τ‖H‖_∞ (floppy: zero modes beyond the translations; unstable:
// negative modes below −τ‖H‖_∞) has no linear elastic response, and its total and nonaffine
// constants are NaN with the reason. A stable frame's held matrix is factorised once for
// all d(d+1)/2 solves (CHOLMOD's LLᵀ on one rank, MUMPS LDLᵀ over several;
// -moduli_pc_factor_mat_solver_type and any -moduli_* option of the KSP override), and each
// solve reports its normwise backward error ‖H u − Ξ‖₂ / (‖H‖_∞ ‖u‖₂ + ‖Ξ‖₂) against the
// unheld H (a relative residual ‖H u − Ξ‖/‖Ξ‖ would measure the conditioning of H instead,
// and means nothing where Ξ vanishes by symmetry, as in a crystal).

#include <mpi.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "jamvib/analyzer/io/frames.hpp"
#include "jamvib/analyzer/io/tables.hpp"
#include "jamvib/analyzer/structure/contact_network.hpp"
#include "jamvib/analyzer/vibrations/eigensolver.hpp"

namespace jamvib {

struct ModuliOptions {
  ContactModel contacts;           // the law; walls are refused (a flat wall does not follow the strain)
  int minimum_contacts = 0;        // rattler threshold; 0: d + 1
  double zero_tolerance = kZeroModeTolerance;  // τ: more eigenvalues of H below τ ‖H‖_∞ than d make a frame floppy
  InertiaSettings inertia;         // the MUMPS working space of the stability check
};

struct ModuliResult {
  enum class Status { Stable, Floppy, Unstable, NoNetwork };
  int dimension = 2;
  Status status = Status::Stable;
  std::string reason;              // why the constants are NaN ("" when stable)
  int voigt = 3;                   // d(d+1)/2
  // Voigt matrices (row-major, voigt × voigt): C = affine + nonaffine.
  std::vector<double> total, affine, nonaffine;
  // Isotropic moduli (core::isotropic_moduli) of each: B, G, and in 2d G_xy and G_pure.
  struct Isotropic {
    double bulk = 0.0, shear = 0.0, shear_simple = 0.0, shear_pure = 0.0;
  } total_moduli, affine_moduli, nonaffine_moduli;
  // The smallest eigenvalue of the symmetrised Voigt matrix (C + Cᵀ)/2: the box is stable
  // against every homogeneous strain when it is positive. A frame stable at fixed box (the
  // status) may still be unstable to shear: finite packings at low pressure often are
  // [DTSHvH12]; its G, or G_xy or G_pure, is then negative.
  double smallest_eigenvalue = 0.0;
  std::vector<double> relative_residuals;  // per Voigt strain J: the backward error of H u_J = Ξ_J (above)
  double asymmetry = 0.0;          // max |Ξ_Iᵀu_J − Ξ_Jᵀu_I| / max |Ξ_Iᵀu_J| (solve accuracy)
  // The largest net contact force on a particle of the network over the mean contact
  // force: the constants assume force balance (0).
  double force_imbalance = 0.0;
  double pressure = 0.0;           // p = tr P / d of the network's contacts
  double volume = 0.0;
  int particles = 0;               // in the network (rattlers removed)
  int rattlers = 0;
  std::size_t contacts = 0;        // loaded contacts in the network
  long long below_tolerance = 0;   // eigenvalues of H below τ ‖H‖_∞ (d translations for a stable frame)
  long long negative = 0;          // eigenvalues of H below −τ ‖H‖_∞
  double matrix_norm = 0.0;        // ‖H‖_∞
  std::string solver;              // the factorisation's package (cholmod, mumps)
  double seconds_assembly = 0.0, seconds_check = 0.0, seconds_factorisation = 0.0, seconds_solves = 0.0;
};

const char* status_name(ModuliResult::Status status);

// The options' own checks (τ in (0, 1), no walls: a flat wall does not follow the strain),
// which elastic_moduli makes too; a command checks them before it reads any frame.
void check_moduli_options(const ModuliOptions& options);

// Every rank of `comm` calls it with the same frame; the result is on every rank.
// Throws UsageError for a frame that is not periodic along its d axes or with walls.
ModuliResult elastic_moduli(MPI_Comm comm, const Frame& frame, const ModuliOptions& options);

// `jamvib moduli`'s table: one row per frame. Voigt entries C<I><J> (1-based, all
// d(d+1)/2 × d(d+1)/2 of them: C is not symmetric under an anisotropic prestress) of the
// total, then _affine and _nonaffine.
TableColumns moduli_columns(int dimension);
std::string moduli_row(const Frame& frame, const ModuliResult& result);
// The frame's entry of the JSON summary: status and reason, residuals, counts, timings.
nlohmann::json moduli_json(const Frame& frame, const ModuliResult& result);

// How B and G scale with the distance from jamming, per branch of a cycle ([vH10]: for
// linear contacts G ∝ Δφ^½ and B ∝ Δφ^0 near φ_J): the power law y0 Δφ^ν fitted to the
// stable frames of a `jamvib moduli` table (in cycle order: the densest frame splits the
// branches) as a straight line in log y against log Δφ (least squares; the exponent's error
// is its standard error from the scatter about the line), Δφ = φ − φ_J on compression,
// φ − φ_uJ on decompression, frames with Δφ > 0 and y > 0 only. A fit needs 3 frames.
struct PowerLawFit {
  bool valid = false;
  int left_out = 0;  // frames with Δφ > 0 but y ≤ 0 (a negative G: unstable to shear), not fitted
  double exponent = 0.0, exponent_error = 0.0, amplitude = 0.0;
  int points = 0;
  double dphi_min = 0.0, dphi_max = 0.0;
};
struct ModuliScaling {
  PowerLawFit bulk_compression, shear_compression, bulk_decompression, shear_decompression;
  // The frames the fits drew from, per branch (0 compression, 1 decompression): step and Δφ.
  std::vector<long long> steps[2];
  std::vector<double> dphi[2];
};
PowerLawFit fit_power_law(const std::vector<double>& dphi, const std::vector<double>& values);
ModuliScaling fit_moduli_scaling(const std::string& moduli_csv, double phi_jamming, double phi_unjamming);
// The exponents [vH10] gives for a contact law of force ∝ δ^a: B ∝ Δφ^{a−1}, G ∝ Δφ^{a−½}.
struct ModuliExponents {
  double bulk = 0.0, shear = 0.5;
};
ModuliExponents literature_exponents(double force_exponent);
// The fits as `jamvib moduli --jamming` writes them under "scaling": per branch B and G
// ({exponent, exponent_error, amplitude, frames, dphi_range}; null where no fit), and the
// literature's exponents for the law (f ∝ δ^force_exponent).
nlohmann::json moduli_scaling_json(const ModuliScaling& scaling, double force_exponent, double phi_jamming,
                                   double phi_unjamming);

}  // namespace jamvib
