#pragma once
// Symmetric eigenproblems on PETSc matrices, solved by SLEPc.
//
// `lowest`: the K eigenvalues nearest to a target just below the bottom of the spectrum,
// by shift-and-invert with a Cholesky factorisation (MUMPS, so it runs distributed).
// The target is negative and scaled with the matrix norm, so A - σI is positive definite
// even with zero modes, for any stiffness. Every solve reports the true relative residual
// ‖A v − λ v‖ / ‖A‖_∞ of each returned pair, which it computes itself.

#include <petscmat.h>

#include <string>
#include <vector>

namespace jamvib {

struct LowestRequest {
  int count = 10;               // number of eigenpairs wanted
  double tolerance = 1e-10;     // SLEPc's relative convergence tolerance
  int max_iterations = 0;       // 0: SLEPc's default
  double shift_fraction = 1e-3; // σ = -shift_fraction · ‖A‖_∞
  std::string options_prefix;   // read -<prefix>eps_*, -<prefix>st_* from the options database
};

struct EigenSolution {
  std::vector<double> eigenvalues;         // ascending
  std::vector<double> relative_residuals;  // ‖A v − λ v‖ / ‖A‖_∞ per eigenvalue
  double matrix_norm = 0.0;                // ‖A‖_∞
  double target = 0.0;                     // the shift σ used
  int iterations = 0;
  int converged = 0;
  double tolerance = 0.0;
  double seconds = 0.0;
  double max_relative_residual() const;
};

EigenSolution solve_lowest(Mat matrix, const LowestRequest& request);

}  // namespace jamvib
