#pragma once
// Symmetric eigenproblems on distributed PETSc matrices: what part of the spectrum each
// method gives, at what cost, and how accurate it was.
//
//   dense     every eigenvalue (and optionally vector) by LAPACK dsyevd on OpenBLAS, on
//             rank 0 — the reference; refused, with the memory it would need, above a limit.
//   near      the K eigenpairs nearest a target σ by shift-and-invert Krylov–Schur: SLEPc
//             with an LDLᵀ factorisation of A − σI by MUMPS (so it runs distributed and σ
//             may lie inside the spectrum). Known null vectors can be deflated.
//   lowest    `near` with σ just below the bottom (σ = −f‖A‖_∞): K lowest eigenpairs.
//   window    every eigenpair in [a, b] by spectrum slicing (Krylov–Schur with
//             EPSSetInterval, MUMPS inertia), distributed.
//   count     the exact number of eigenvalues below each shift s, without eigenvectors,
//             from the inertia of an LDLᵀ factorisation of A − sI (Sylvester's law). One
//             symbolic factorisation serves all shifts.
//
// Shifts and tolerances are relative to ‖A‖_∞ (a bound on |λ|), never absolute, so the
// same request works for any stiffness. Every solve that returns vectors reports the true
// relative residual ‖A v − λ v‖ / ‖A‖_∞ of each pair (computed here, not SLEPc's estimate)
// and the loss of orthogonality max |VᵀV − I|.

#include <petscmat.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace jamvib {

struct SolverSettings {
  double tolerance = 1e-10;     // SLEPc's relative convergence tolerance
  int max_iterations = 0;       // 0: SLEPc's default
  std::string options_prefix;   // read -<prefix>eps_*, -<prefix>st_* from the options database
  bool vectors = false;         // keep the eigenvectors (gathered on rank 0)
};

struct EigenSolution {
  std::string method;
  std::vector<double> eigenvalues;         // ascending
  std::vector<double> relative_residuals;  // ‖A v − λ v‖ / ‖A‖_∞ per eigenvalue (when vectors exist)
  // Rank 0 only, when asked: eigenvectors in the matrix's global row order, unit 2-norm.
  std::vector<std::vector<double>> vectors;
  double orthogonality_loss = 0.0;         // max |VᵀV − I| over the returned vectors
  // Dense without vectors: LAPACK's a-priori backward bound n·ε relative to ‖A‖ (no
  // residual exists without vectors).
  double error_bound = 0.0;
  double matrix_norm = 0.0;                // ‖A‖_∞
  double target = 0.0;                     // the shift σ used (near, lowest)
  int iterations = 0;
  int converged = 0;
  int deflated = 0;                        // null vectors projected out (their eigenvalue is 0)
  double tolerance = 0.0;
  double seconds = 0.0;
  double max_relative_residual() const;
};

struct DenseRequest {
  bool vectors = false;
  // Refuse above this many bytes of working memory; 0: half of the machine's memory.
  double memory_limit_bytes = 0.0;
};
// Bytes dsyevd needs for an n×n problem (matrix and workspace), for the refusal message
// and for `auto`.
double dense_memory_bytes(std::int64_t n, bool vectors);
EigenSolution solve_dense(Mat matrix, const DenseRequest& request);

struct NearRequest {
  int count = 10;
  double target = 0.0;          // σ, absolute (in the matrix's units)
  // A − σI is known to be positive definite (no eigenvalue below σ, e.g. by inertia): on one
  // rank the factorisation is then CHOLMOD's supernodal LLᵀ, whose solves are several times
  // faster than MUMPS's; otherwise MUMPS LDLᵀ. -st_pc_factor_mat_solver_type overrides.
  bool positive_definite = false;
  std::vector<Vec> deflation;   // orthonormal null vectors to project out (optional)
  SolverSettings settings;
};
EigenSolution solve_near(Mat matrix, const NearRequest& request);

// An eigenvalue with |λ| ≤ τ ‖A‖_∞ is a zero mode: the default τ of the DOS's counts
// (vibrations.hpp) and of the elastic moduli's stability check (moduli.hpp).
inline constexpr double kZeroModeTolerance = 1e-10;

// "lowest" targets σ = −kLowestShiftFraction ‖A‖_∞: below every eigenvalue of a stable
// packing, so A − σI is positive definite, and close enough to 0 for fast convergence.
inline constexpr double kLowestShiftFraction = 1e-3;
// σ of the lowest-mode solve for a matrix of norm ‖A‖_∞ = `norm`.
inline double lowest_shift(double norm, double fraction = kLowestShiftFraction) { return -fraction * norm; }

// `near` at σ = −shift_fraction ‖A‖_∞.
struct LowestRequest {
  int count = 10;               // number of eigenpairs wanted
  double shift_fraction = kLowestShiftFraction;
  std::vector<Vec> deflation;   // e.g. the d rigid translations of a periodic packing
  SolverSettings settings;
};
EigenSolution solve_lowest(Mat matrix, const LowestRequest& request);

// Every eigenpair with a <= λ <= b. Endpoints should not be eigenvalues (put them
// between, e.g. a = −τ‖A‖ to include zero modes).
EigenSolution solve_window(Mat matrix, double lower, double upper, const SolverSettings& settings);

// The nonzeros of a distributed matrix, gathered on rank 0 (empty elsewhere).
struct GatheredMatrix {
  std::int64_t size = 0;
  std::vector<long long> rows, columns;
  std::vector<double> values;
};
GatheredMatrix gather_matrix(Mat matrix);
// Matrix Market coordinate file (1-based, %.17g) written by rank 0, e.g. for SciPy's mmread.
void write_matrix_market(Mat matrix, const std::string& path);

// The working space of InertiaCounter's MUMPS factorisations. An indefinite LDLᵀ whose
// delayed pivots outgrow the space MUMPS's analysis estimated fails (INFOG(1) = -8, -9, -14,
// -15, -17, -20); the counter then analyses again with twice the margin ICNTL(14), from
// `workspace_percent` up to `max_workspace_percent`, and the failure at that cap is a
// NumericalError naming INFOG(1) and the option that sets a larger margin. A margin or a
// memory bound the user gave in the options database (-mat_mumps_icntl_14,
// -mat_mumps_icntl_23: MUMPS reads them after, and over, the counter's own) is the user's:
// it is never changed, and a factorisation that outgrows it is an error naming the option.
struct InertiaSettings {
  int workspace_percent = 0;         // ICNTL(14) of the first analysis; 0: MUMPS's default (20)
  int max_workspace_percent = 2560;  // the largest margin tried
};

// Eigenvalue counts below shifts, one shift at a time, keeping the symbolic factorisation
// between calls (the shifts may depend on earlier results).
class InertiaCounter {
 public:
  explicit InertiaCounter(Mat matrix, const InertiaSettings& settings = {});
  ~InertiaCounter();
  InertiaCounter(const InertiaCounter&) = delete;
  InertiaCounter& operator=(const InertiaCounter&) = delete;
  std::int64_t below(double shift);  // number of eigenvalues < shift
  double seconds_symbolic() const { return seconds_symbolic_; }
  double seconds_numeric() const { return seconds_numeric_; }
  int factorisations() const { return factorisations_; }
  // Analyses redone with a larger working space after a failed factorisation (below()).
  int reanalyses() const { return reanalyses_; }
  // The margin ICNTL(14) MUMPS uses now, in percent (after any reanalyses).
  int workspace_percent() const { return margin_; }

 private:
  void analyse();
  std::string option(int icntl) const;  // the options-database key of ICNTL(icntl)
  struct Factor;
  Mat matrix_;
  std::unique_ptr<Factor> factor_;
  InertiaSettings settings_;
  double seconds_symbolic_ = 0.0, seconds_numeric_ = 0.0;
  int factorisations_ = 0, reanalyses_ = 0;
  int requested_percent_ = 0;         // ICNTL(14) the next analysis sets; 0: MUMPS's default
  int margin_ = 0;                    // ICNTL(14) in effect, read back from MUMPS
  int memory_megabytes_ = 0;          // ICNTL(23) in effect (only ever the user's)
  bool margin_from_options_ = false;  // ICNTL(14) comes from the options database
  std::string options_prefix_;        // the factor's, under which MUMPS reads its options
};

}  // namespace jamvib
