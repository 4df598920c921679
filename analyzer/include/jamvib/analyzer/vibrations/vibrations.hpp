#pragma once
// Vibrations of one frame: the dynamical matrix (dynamical_matrix.hpp), the part of its
// spectrum a request needs (eigensolver.hpp), and what [PGS] reads off it —
// zero and negative modes, the DOS g(ω) and the low-frequency exponent α of
// g(ω) ~ ω^α ([PGS] Sec. IV, Figs. 3-5).
//
// Frequencies are ω = √λ of the eigenvalues λ of D (unit masses) or M^{-1/2} H M^{-1/2}.
// An eigenvalue with |λ| ≤ τ ‖D‖_∞ is a zero mode (τ = zero_tolerance, relative so that it
// scales with k_n); λ < −τ ‖D‖_∞ is negative (a packing not at force balance). g(ω) is
// normalised over the nonzero modes: Σ_b g_b Δω_b = 1 when every mode falls in a bin.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "jamvib/analyzer/vibrations/alpha_estimator.hpp"
#include "jamvib/analyzer/vibrations/dynamical_matrix.hpp"
#include "jamvib/analyzer/vibrations/eigensolver.hpp"
#include "jamvib/analyzer/io/frames.hpp"
#include "jamvib/analyzer/io/per_atom_dump.hpp"
#include "jamvib/analyzer/io/tables.hpp"

namespace jamvib {

enum class ModesMethod { Auto, Dense, Lowest, Window, Inertia, Target, Kpm };
ModesMethod parse_modes_method(const std::string& name);
const char* method_name(ModesMethod method);
// Every method's name, in the order of the enum ("auto", "dense", ...), and as prose.
std::vector<std::string> modes_method_names();
std::string modes_method_list();

struct ModesOptions {
  DynamicalMatrixOptions matrix;
  ModesMethod method = ModesMethod::Auto;
  int count = 100;                     // lowest, target: number of modes K
  double target_omega = 0.05;          // target: ω_t
  double window_lower = 0.0;           // window: ω range
  double window_upper = 0.0;
  // DOS bins. 0 with log bins: the α grid ω_0 10^{(k+½)/B} (B = bins_per_decade) from
  // omega_min to omega_max, the same bins for every frame; N: N bins spread evenly
  // (in log, or linearly with log_bins false; 40 when 0) over [omega_min, omega_max].
  int bins = 0;
  // false: no DOS histogram, only what α and the zero/negative counts need (for inertia:
  // the factorisations at α's grid edges and at ±τ‖D‖, none at the other DOS edges).
  bool dos = true;
  int bins_per_decade = kAlphaBinsPerDecade;  // B: the α grid, and the default DOS bins
  bool log_bins = true;
  double omega_min = 0.0;              // 0: 1e-3 ω_max for log bins, 0 for linear
  double omega_max = 0.0;              // 0: √‖D‖_∞ (Gershgorin: no mode above)
  double zero_tolerance = kZeroModeTolerance;
  // α (alpha_estimator.hpp): the estimator and its window in units of ω_0 = √(k̄/m_L),
  // m_L the median mass of the largest particles. The window's ends are snapped to the grid.
  AlphaEstimator alpha_estimator = AlphaEstimator::Bins;
  double alpha_lower = kAlphaWindowLower;
  double alpha_upper = kAlphaWindowUpper;
  int bootstrap = 200;                 // cumulative: Poisson bootstrap replicates for α's error
  int auto_lowest = 0;                 // auto: also the lowest modes (K) beside the counts
  int kpm_moments = 1024;              // kpm: Chebyshev moments M (see kpm.hpp)
  int kpm_probes = 8;                  // kpm: random probe vectors
  SolverSettings settings;             // tolerance, iterations, options prefix, vectors
  double memory_limit_bytes = 0.0;     // dense: 0 is half the machine's memory
  // auto: dense up to this many degrees of freedom. Above ~2000 the exact counts plus the
  // lowest modes cost less than the O(n³) dense solve (measured: tests/benchmarks/RESULTS.md).
  std::int64_t auto_dense_dofs = 2000;
  std::string matrix_market;           // write the assembled matrix there ("": no)
};

// Counts of nonzero modes per bin; exact when they come from eigenvalue counts or a full
// spectrum. complete[b] is false for a bin that a partial spectrum does not cover. The
// kernel polynomial method estimates them: `expected` holds its real-valued counts and
// `expected_error` their sampling errors (counts are then those rounded).
struct DosHistogram {
  std::vector<double> edges;           // bins + 1 frequencies
  std::vector<std::int64_t> counts;
  std::vector<double> expected, expected_error;
  std::vector<char> complete;
  std::int64_t below = 0;              // nonzero modes under the first edge
  std::int64_t above = 0;              // and above the last (-1: unknown)
  std::int64_t nonzero_modes = 0;      // the normalisation
  double density(std::size_t bin) const;  // g_b = counts_b / (nonzero_modes Δω_b)
};

// Participation ratio (Σ_i |e_i|²)² / (N Σ_i |e_i|⁴) of a mode over its N particles.
double participation_ratio(const std::vector<double>& vector, int dimension);

struct ModesResult {
  std::int64_t timestep = 0;
  double phi = 0.0;
  int dimension = 2;
  std::size_t particles = 0;           // in the frame
  std::size_t rattlers = 0;            // removed before assembly
  std::size_t contacts = 0;
  std::int64_t dofs = 0;
  std::string method;                  // the one that ran
  std::string method_reason;
  double matrix_norm = 0.0;
  double zero_threshold = 0.0;         // τ ‖D‖_∞
  std::int64_t zero_modes = 0;
  std::int64_t negative_modes = 0;
  EigenSolution solution;              // empty for inertia
  DosHistogram dos;
  double omega_0 = 0.0;                // √(k̄/m_L): the unit of the α grid (k̄ = k_n for hooke)
  AlphaFit alpha;                      // over the window
  // The same estimator over the window shifted down and up by a factor 2 (to the grid):
  // how much α owes to where the window sits.
  AlphaFit alpha_shifted_down, alpha_shifted_up;
  // lowest, target, auto: the number of eigenvalues between the smallest and the largest
  // returned, by inertia. Krylov-Schur may return only part of a degenerate level; then the
  // range is solved again by spectrum slicing (method_reason says so), and `complete` is
  // false, with a warning, only if even that falls short.
  std::int64_t counted_in_range = -1;
  bool complete = true;
  std::vector<std::string> warnings;
  // kpm: what the estimate rests on (kpm.hpp); zero and negative modes are then not
  // counted (-1): a smoothed density cannot separate them.
  int kpm_moments = 0, kpm_probes = 0;
  std::int64_t kpm_products = 0;
  double kpm_lower = 0.0, kpm_upper = 0.0;
  double kpm_omega_resolution = 0.0;   // √(π (b − a) / 2M): no ω below it is resolved
  std::vector<int> rows_particle;      // frame index of the particle of each block row
  double seconds_assembly = 0.0, seconds_counts = 0.0, seconds_solve = 0.0;
  int factorisations = 0;              // numeric LDLᵀ factorisations the eigenvalue counts took
  std::string message;                 // e.g. "no vibrational modes"
};

// Throws UsageError for options no frame could satisfy (bins, tolerances, windows, DOS
// range, kpm's moments and probes); analyse_modes calls it first, and a driver should
// call it before reading any frame, so that every rank refuses together.
void check_modes_options(const ModesOptions& options);
ModesResult analyse_modes(MPI_Comm comm, const Frame& frame, const ModesOptions& options);
// α of a list of nonzero frequencies (a whole spectrum) by the options' estimator and
// window on the grid of ω_0: what analyse_modes computes from a dense spectrum.
AlphaFit alpha_of_modes(std::vector<double> omega, double omega_0, const ModesOptions& options);

// Writers (tidy CSV, JSON text) of a result; `jamvib modes` puts them in files. Each
// table's columns (names and units) come from one list, *_columns(), which gives both
// the CSV header and the units in the JSON summary; an undefined value is "nan".
TableColumns modes_table_columns();
std::string modes_table_header();
std::string modes_table_row(const ModesResult& result);     // one line per frame
TableColumns eigenvalues_columns();
std::string eigenvalues_csv(const ModesResult& result);     // index, lambda, omega, relative_residual
TableColumns dos_columns();
std::string dos_csv(const ModesResult& result);             // bins: edges, centre, count, g, complete
// Per-atom eigenvectors of the chosen modes (indices into result.solution) over the
// frame's particles; rattlers, which are not in the matrix, have e = 0 and rattler = 1.
// Mode `mode` of result.solution over the frame's `atoms` particles, atom-major (atom i,
// axis a at i d + a): rattlers, which are not in the matrix, have e = 0.
std::vector<double> mode_vector_by_atom(const ModesResult& result, std::size_t mode, std::size_t atoms);
TableColumns mode_vectors_columns(int dimension);
std::string mode_vectors_csv(const ModesResult& result, const Frame& frame, const std::vector<std::size_t>& modes);
// The same eigenvectors as per-atom dump columns (per_atom_dump.hpp): for each mode k
// (its index, the `mode` column of mode_vectors_csv) e<k>_x e<k>_y [e<k>_z] and
// e<k>_2 = |e|², then rattler (1 or 0; rattlers have e = 0).
std::vector<DumpColumn> mode_vector_columns(const ModesResult& result, const Frame& frame,
                                            const std::vector<std::size_t>& modes);
// The modes to write: the `count` computed ones nearest the frequency `omega`.
std::vector<std::size_t> modes_near(const ModesResult& result, double omega, int count);
nlohmann::json modes_json(const ModesResult& result);       // counts, α, accuracy, timings, warnings

}  // namespace jamvib
