// Tables and JSON of `jamvib modes`.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <numeric>

#include "jamvib/analyzer/io/tables.hpp"
#include "jamvib/analyzer/vibrations/vibrations.hpp"

namespace jamvib {

namespace {

// Full precision; an undefined value is "nan" (csv_number), never an empty field.
std::string number(double value) { return csv_number(value); }

// Units of the spectrum's quantities: λ = ω² of M^{-1/2} D M^{-1/2}, stiffness over mass,
// in LAMMPS units (unit masses, 1, unless --masses dump or density).
const char* const kLambdaUnit = "LAMMPS 1/time² (λ = ω²: stiffness/mass)";
const char* const kOmegaUnit = "LAMMPS 1/time (ω = √λ: √(stiffness/mass))";

double lowest_nonzero_omega(const ModesResult& result, double threshold) {
  for (double lambda : result.solution.eigenvalues)
    if (lambda > threshold) return std::sqrt(lambda);
  return std::nan("");
}

nlohmann::json alpha_json(const AlphaFit& fit) {
  using nlohmann::json;
  json out = {{"valid", fit.valid},
              {"estimator", fit.estimator},
              {"alpha", fit.valid ? json(fit.alpha) : json(nullptr)},
              {"error", fit.valid ? json(fit.error) : json(nullptr)},
              {"omega_lower", fit.lower},
              {"omega_upper", fit.upper},
              {"window_in_omega_0", fit.omega_0 > 0.0 ? json({fit.lower / fit.omega_0, fit.upper / fit.omega_0}) : json(nullptr)},
              {"modes_in_window", fit.modes},
              {"from", fit.source},
              {"note", fit.note}};
  if (fit.estimator == "bins") {
    out["fit"] = "g ~ omega^alpha: Poisson maximum likelihood on the bin counts in the window, amplitude profiled";
    out["bins"] = fit.bins;
    out["edges"] = fit.edges;
    out["counts"] = fit.counts;
    if (fit.valid) {
      out["poisson_error"] = fit.poisson_error;
      out["deviance"] = fit.deviance;
      out["dof"] = fit.dof;
      out["error_definition"] = "Fisher error times max(1, sqrt(deviance / dof))";
    }
  } else if (fit.estimator == "cumulative") {
    out["fit"] = "N(omega) ~ omega^(alpha+1), least squares in log-log at every mode (or grid edge); error: Poisson bootstrap";
    out["points"] = fit.bins;
  }
  return out;
}

}  // namespace

TableColumns modes_table_columns() {
  const char* const count = "count";
  const char* const seconds = "seconds (wall clock)";
  return {{"step", "LAMMPS timestep"},
          {"phi", "1 (packing fraction)"},
          {"particles", count},
          {"rattlers", "count (removed from the matrix)"},
          {"dofs", "count (degrees of freedom of the matrix)"},
          {"contacts", count},
          {"method", "text: the solver method used"},
          {"zero_modes", count},
          {"negative_modes", count},
          {"nonzero_modes", count},
          {"omega_lowest", kOmegaUnit},
          {"alpha", "1 (exponent of g(ω) ~ ω^α)"},
          {"alpha_error", "1"},
          {"alpha_lower", kOmegaUnit},
          {"alpha_upper", kOmegaUnit},
          {"alpha_bins", count},
          {"alpha_modes", count},
          {"alpha_down", "1 (α over the window shifted down an octave)"},
          {"alpha_down_error", "1"},
          {"alpha_up", "1 (α over the window shifted up an octave)"},
          {"alpha_up_error", "1"},
          {"max_relative_residual", "1 (‖Dv − λv‖/‖D‖_∞)"},
          {"orthogonality_loss", "1 (max |VᵀV − I|)"},
          {"complete", "flag: 1 when the spectrum asked for is complete, else 0"},
          {"seconds_assembly", seconds},
          {"seconds_counts", seconds},
          {"seconds_solve", seconds}};
}

std::string modes_table_header() { return csv_header(modes_table_columns()); }

std::string modes_table_row(const ModesResult& r) {
  std::vector<std::string> fields{std::to_string(r.timestep),
                                  number(r.phi),
                                  std::to_string(r.particles),
                                  std::to_string(r.rattlers),
                                  std::to_string(r.dofs),
                                  std::to_string(r.contacts),
                                  r.method,
                                  std::to_string(r.zero_modes),
                                  std::to_string(r.negative_modes),
                                  std::to_string(r.dos.nonzero_modes),
                                  number(lowest_nonzero_omega(r, r.zero_threshold))};
  const double undefined = std::nan("");
  const AlphaFit& a = r.alpha;
  for (double value : {a.alpha, a.error, a.lower, a.upper}) fields.push_back(number(a.valid ? value : undefined));
  fields.push_back(std::to_string(a.valid ? a.bins : 0));
  fields.push_back(std::to_string(a.valid ? a.modes : 0));
  for (const AlphaFit* shifted : {&r.alpha_shifted_down, &r.alpha_shifted_up})
    for (double value : {shifted->alpha, shifted->error}) fields.push_back(number(shifted->valid ? value : undefined));
  for (double value : {r.solution.max_relative_residual(), r.solution.orthogonality_loss})
    fields.push_back(number(value));
  fields.push_back(r.complete ? "1" : "0");
  for (double value : {r.seconds_assembly, r.seconds_counts, r.seconds_solve}) fields.push_back(number(value));
  return csv_row(modes_table_columns(), fields);
}

TableColumns eigenvalues_columns() {
  return {{"index", "index (0-based, ascending λ)"},
          {"lambda", kLambdaUnit},
          {"omega", "LAMMPS 1/time (signed ω: √λ, or −√−λ for λ < 0)"},
          {"relative_residual", "1 (‖Dv − λv‖/‖D‖_∞; undefined without eigenvectors)"}};
}

std::string eigenvalues_csv(const ModesResult& r) {
  const TableColumns columns = eigenvalues_columns();
  std::string csv = csv_header(columns);
  const auto& values = r.solution.eigenvalues;
  const auto& residuals = r.solution.relative_residuals;
  for (std::size_t k = 0; k < values.size(); ++k) {
    // Signed: an unstable (negative) mode shows as −√−λ.
    const double omega = values[k] >= 0.0 ? std::sqrt(values[k]) : -std::sqrt(-values[k]);
    csv += csv_row(columns, {std::to_string(k), number(values[k]), number(omega),
                             number(k < residuals.size() ? residuals[k] : std::nan(""))});
  }
  return csv;
}

TableColumns dos_columns() {
  return {{"omega_lo", kOmegaUnit},
          {"omega_hi", kOmegaUnit},
          {"omega", "LAMMPS 1/time (ω at the bin's centre, geometric for log bins)"},
          {"count", "count of modes in the bin (kpm: an estimate, real-valued)"},
          {"g", "LAMMPS time (1/ω): count / (nonzero modes × bin width)"},
          {"complete", "flag: 1 when the computed spectrum covers the bin, else 0"},
          {"count_error", "count (kpm: the estimate's sampling error; 0 for exact counts)"}};
}

std::string dos_csv(const ModesResult& r) {
  // count is exact, or for kpm the estimate with its sampling error count_error.
  const TableColumns columns = dos_columns();
  std::string csv = csv_header(columns);
  const DosHistogram& dos = r.dos;
  for (std::size_t b = 0; b + 1 < dos.edges.size(); ++b) {
    const double lo = dos.edges[b], hi = dos.edges[b + 1];
    // The geometric (log bins) or arithmetic centre, in a form that cannot overflow or
    // underflow where the plain one would (edges near the ends of double precision).
    const bool log_bin = lo > 0.0 && hi / lo > 1.0 + 1e-12 && dos.edges.front() > 0.0;
    const double product = lo * hi;
    const bool representable = std::isfinite(product) && product >= std::numeric_limits<double>::min();
    const double centre = log_bin ? (representable ? std::sqrt(product) : std::sqrt(lo) * std::sqrt(hi))
                                  : (std::isfinite(lo + hi) ? 0.5 * (lo + hi) : 0.5 * lo + 0.5 * hi);
    const bool estimated = !dos.expected.empty();
    csv += csv_row(columns, {number(lo), number(hi), number(centre),
                             estimated ? number(dos.expected[b]) : std::to_string(dos.counts[b]), number(dos.density(b)),
                             dos.complete[b] ? "1" : "0", estimated ? number(dos.expected_error[b]) : "0"});
  }
  return csv;
}

std::vector<std::size_t> modes_near(const ModesResult& r, double omega, int count) {
  std::vector<std::size_t> order(r.solution.vectors.size());
  std::iota(order.begin(), order.end(), 0);
  const double target = omega * omega;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::abs(r.solution.eigenvalues[a] - target) < std::abs(r.solution.eigenvalues[b] - target);
  });
  order.resize(std::min<std::size_t>(order.size(), static_cast<std::size_t>(std::max(count, 0))));
  std::sort(order.begin(), order.end());
  return order;
}

TableColumns mode_vectors_columns(int dimension) {
  TableColumns columns{{"mode", "index (into the frame's eigenvalues table)"},
                       {"lambda", kLambdaUnit},
                       {"omega", "LAMMPS 1/time (ω = √λ; 0 for λ ≤ 0)"},
                       {"participation", "1 (participation ratio of the mode)"},
                       {"id", "LAMMPS atom ID"},
                       {"type", "LAMMPS atom type"}};
  const char* const axes[3] = {"x", "y", "z"};
  for (int a = 0; a < dimension; ++a) columns.push_back({axes[a], "LAMMPS length"});
  columns.push_back({"radius", "LAMMPS length"});
  for (int a = 0; a < dimension; ++a)
    columns.push_back({std::string("e_") + axes[a], "1 (component of the unit-norm eigenvector, mass-weighted)"});
  columns.push_back({"e2", "1 (|e|² of the atom)"});
  columns.push_back({"rattler", "flag: 1 for a rattler (not in the matrix, e = 0), else 0"});
  return columns;
}

// The one place rattlers get e = 0: the per-atom table, the per-atom dump and the Python package.
std::vector<double> mode_vector_by_atom(const ModesResult& r, std::size_t mode, std::size_t atoms) {
  const auto d = static_cast<std::size_t>(r.dimension);
  const std::vector<double>& v = r.solution.vectors.at(mode);
  std::vector<double> by_atom(atoms * d, 0.0);
  for (std::size_t row = 0; row < r.rows_particle.size(); ++row)
    for (std::size_t a = 0; a < d; ++a) by_atom.at(static_cast<std::size_t>(r.rows_particle[row]) * d + a) = v[row * d + a];
  return by_atom;
}

std::string mode_vectors_csv(const ModesResult& r, const Frame& frame, const std::vector<std::size_t>& modes) {
  const int d = r.dimension;
  const TableColumns columns = mode_vectors_columns(d);
  std::string csv = csv_header(columns);
  std::vector<int> row_of(frame.size(), -1);
  for (std::size_t row = 0; row < r.rows_particle.size(); ++row) row_of[r.rows_particle[row]] = static_cast<int>(row);
  for (std::size_t mode : modes) {
    const std::vector<double>& v = r.solution.vectors.at(mode);
    const std::vector<double> by_atom = mode_vector_by_atom(r, mode, frame.size());
    const double lambda = r.solution.eigenvalues.at(mode);
    const std::vector<std::string> head{std::to_string(mode), number(lambda), number(lambda > 0.0 ? std::sqrt(lambda) : 0.0),
                                        number(participation_ratio(v, d))};
    for (std::size_t i = 0; i < frame.size(); ++i) {
      std::vector<std::string> fields = head;
      fields.push_back(std::to_string(frame.ids[i]));
      fields.push_back(std::to_string(frame.types[i]));
      for (int a = 0; a < d; ++a) fields.push_back(number(frame.positions[i][a]));
      fields.push_back(number(frame.radii[i]));
      double e2 = 0.0;
      for (int a = 0; a < d; ++a) {
        const double e = by_atom[i * d + a];
        e2 += e * e;
        fields.push_back(number(e));
      }
      fields.push_back(number(e2));
      fields.push_back(row_of[i] >= 0 ? "0" : "1");
      csv += csv_row(columns, fields);
    }
  }
  return csv;
}

std::vector<DumpColumn> mode_vector_columns(const ModesResult& r, const Frame& frame,
                                            const std::vector<std::size_t>& modes) {
  const int d = r.dimension;
  std::vector<int> row_of(frame.size(), -1);
  for (std::size_t row = 0; row < r.rows_particle.size(); ++row) row_of[r.rows_particle[row]] = static_cast<int>(row);
  std::vector<DumpColumn> columns;
  for (std::size_t mode : modes) {
    const std::vector<double> by_atom = mode_vector_by_atom(r, mode, frame.size());
    const std::string name = "e" + std::to_string(mode);
    std::vector<DumpColumn> parts;
    for (int a = 0; a < d; ++a) parts.push_back({name + "_" + "xyz"[a], std::vector<double>(frame.size(), 0.0)});
    parts.push_back({name + "_2", std::vector<double>(frame.size(), 0.0)});
    for (std::size_t i = 0; i < frame.size(); ++i) {
      double e2 = 0.0;  // summed as mode_vectors_csv sums it: the same bits
      for (int a = 0; a < d; ++a) {
        const double e = by_atom[i * d + a];
        e2 += e * e;
        parts[a].values[i] = e;
      }
      parts[d].values[i] = e2;
    }
    for (DumpColumn& part : parts) columns.push_back(std::move(part));
  }
  DumpColumn rattler{"rattler", std::vector<double>(frame.size(), 0.0)};
  for (std::size_t i = 0; i < frame.size(); ++i) rattler.values[i] = row_of[i] >= 0 ? 0.0 : 1.0;
  columns.push_back(std::move(rattler));
  return columns;
}

nlohmann::json modes_json(const ModesResult& r) {
  using nlohmann::json;
  const EigenSolution& s = r.solution;
  auto finite = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json out = {
      {"timestep", r.timestep},
      {"phi", r.phi},
      {"dimension", r.dimension},
      {"particles", r.particles},
      {"rattlers_removed", r.rattlers},
      {"contacts", r.contacts},
      {"dofs", r.dofs},
      {"method", r.method},
      {"method_reason", r.method_reason},
      {"matrix_norm_inf", r.matrix_norm},
      {"zero_modes", r.zero_modes},
      {"negative_modes", r.negative_modes},
      {"nonzero_modes", r.dos.nonzero_modes},
      {"omega_0", r.omega_0},
      {"alpha", alpha_json(r.alpha)},
      {"alpha_window_shifted_down", alpha_json(r.alpha_shifted_down)},
      {"alpha_window_shifted_up", alpha_json(r.alpha_shifted_up)},
      {"accuracy",
       {{"solver", s.method},
        {"eigenvalues", s.eigenvalues.size()},
        {"max_relative_residual", s.relative_residuals.empty() ? json(nullptr) : json(s.max_relative_residual())},
        {"residual_definition", "||D v - lambda v|| / ||D||_inf"},
        {"orthogonality_loss", s.relative_residuals.empty() ? json(nullptr) : json(s.orthogonality_loss)},
        {"a_priori_bound", s.error_bound > 0.0 ? json(s.error_bound) : json(nullptr)},
        {"tolerance", s.tolerance > 0.0 ? json(s.tolerance) : json(nullptr)},
        {"iterations", s.iterations},
        {"converged", s.converged},
        {"deflated", s.deflated},
        {"target", finite(s.target)},
        {"counted_in_returned_range", r.counted_in_range},
        {"complete", r.complete}}},
      {"seconds", {{"assembly", r.seconds_assembly}, {"counts", r.seconds_counts}, {"solve", r.seconds_solve}}},
      {"factorisations", r.factorisations},
      {"warnings", r.warnings},
      {"message", r.message}};
  if (!r.dos.edges.empty())
    out["dos"] = {{"bins", r.dos.counts.size()},
                  {"omega_min", r.dos.edges.front()},
                  {"omega_max", r.dos.edges.back()},
                  {"below", r.dos.below},
                  {"above", r.dos.above},
                  {"normalisation", "g = count / (nonzero_modes * bin width)"}};
  if (r.kpm_moments > 0)
    out["kpm"] = {{"moments", r.kpm_moments},
                  {"probes", r.kpm_probes},
                  {"matrix_vector_products", r.kpm_products},
                  {"spectral_bounds", {r.kpm_lower, r.kpm_upper}},
                  {"bounds_from", "Gershgorin discs"},
                  {"kernel", "Jackson"},
                  {"omega_resolution", r.kpm_omega_resolution},
                  {"deflated", "rigid translations"},
                  {"zero_and_negative_modes", "not counted (-1)"}};
  return out;
}

}  // namespace jamvib
