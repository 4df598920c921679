// Tables and JSON of `jamvib modes`.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "jamvib/analyzer/vibrations.hpp"

namespace jamvib {

namespace {

std::string format(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}
std::string number(double value) { return std::isfinite(value) ? format("%.17g", value) : std::string(); }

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

std::string modes_table_header() {
  return "step,phi,particles,rattlers,dofs,contacts,method,zero_modes,negative_modes,nonzero_modes,omega_lowest,"
         "alpha,alpha_error,alpha_lower,alpha_upper,alpha_bins,alpha_modes,alpha_down,alpha_down_error,alpha_up,alpha_up_error,"
         "max_relative_residual,orthogonality_loss,complete,"
         "seconds_assembly,seconds_counts,seconds_solve\n";
}

std::string modes_table_row(const ModesResult& r) {
  std::string row = std::to_string(r.timestep) + "," + number(r.phi) + "," + std::to_string(r.particles) + "," +
                    std::to_string(r.rattlers) + "," + std::to_string(r.dofs) + "," + std::to_string(r.contacts) + "," +
                    r.method + "," + std::to_string(r.zero_modes) + "," + std::to_string(r.negative_modes) + "," +
                    std::to_string(r.dos.nonzero_modes) + "," + number(lowest_nonzero_omega(r, r.zero_threshold)) + ",";
  if (r.alpha.valid)
    row += number(r.alpha.alpha) + "," + number(r.alpha.error) + "," + number(r.alpha.lower) + "," +
           number(r.alpha.upper) + "," + std::to_string(r.alpha.bins) + "," + std::to_string(r.alpha.modes);
  else
    row += ",,,,0,0";
  for (const AlphaFit* shifted : {&r.alpha_shifted_down, &r.alpha_shifted_up})
    row += shifted->valid ? "," + number(shifted->alpha) + "," + number(shifted->error) : std::string(",,");
  row += "," + number(r.solution.max_relative_residual()) + "," + number(r.solution.orthogonality_loss) + "," +
         (r.complete ? "1" : "0") + "," + number(r.seconds_assembly) + "," + number(r.seconds_counts) + "," +
         number(r.seconds_solve) + "\n";
  return row;
}

std::string eigenvalues_csv(const ModesResult& r) {
  std::string csv = "index,lambda,omega,relative_residual\n";
  const auto& values = r.solution.eigenvalues;
  const auto& residuals = r.solution.relative_residuals;
  for (std::size_t k = 0; k < values.size(); ++k) {
    // Signed: an unstable (negative) mode shows as −√−λ.
    const double omega = values[k] >= 0.0 ? std::sqrt(values[k]) : -std::sqrt(-values[k]);
    csv += std::to_string(k) + "," + number(values[k]) + "," + number(omega) + "," +
           (k < residuals.size() ? number(residuals[k]) : std::string()) + "\n";
  }
  return csv;
}

std::string dos_csv(const ModesResult& r) {
  // count is exact, or for kpm the estimate with its sampling error count_error.
  std::string csv = "omega_lo,omega_hi,omega,count,g,complete,count_error\n";
  const DosHistogram& dos = r.dos;
  for (std::size_t b = 0; b + 1 < dos.edges.size(); ++b) {
    const double lo = dos.edges[b], hi = dos.edges[b + 1];
    const double centre = lo > 0.0 && hi / lo > 1.0 + 1e-12 && dos.edges.front() > 0.0 ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
    const bool estimated = !dos.expected.empty();
    csv += number(lo) + "," + number(hi) + "," + number(centre) + "," +
           (estimated ? number(dos.expected[b]) : std::to_string(dos.counts[b])) + "," + number(dos.density(b)) + "," +
           (dos.complete[b] ? "1" : "0") + "," + (estimated ? number(dos.expected_error[b]) : "0") + "\n";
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

std::string mode_vectors_csv(const ModesResult& r, const Frame& frame, const std::vector<std::size_t>& modes) {
  const int d = r.dimension;
  std::string csv = d == 2 ? "mode,lambda,omega,participation,id,type,x,y,e_x,e_y,e2,rattler\n"
                           : "mode,lambda,omega,participation,id,type,x,y,z,e_x,e_y,e_z,e2,rattler\n";
  std::vector<int> row_of(frame.size(), -1);
  for (std::size_t row = 0; row < r.rows_particle.size(); ++row) row_of[r.rows_particle[row]] = static_cast<int>(row);
  for (std::size_t mode : modes) {
    const std::vector<double>& v = r.solution.vectors.at(mode);
    const double lambda = r.solution.eigenvalues.at(mode);
    const std::string head = std::to_string(mode) + "," + number(lambda) + "," +
                             number(lambda > 0.0 ? std::sqrt(lambda) : 0.0) + "," + number(participation_ratio(v, d)) + ",";
    for (std::size_t i = 0; i < frame.size(); ++i) {
      std::string line = head + std::to_string(frame.ids[i]) + "," + std::to_string(frame.types[i]);
      for (int a = 0; a < d; ++a) line += "," + number(frame.positions[i][a]);
      double e2 = 0.0;
      for (int a = 0; a < d; ++a) {
        const double e = row_of[i] >= 0 ? v[static_cast<std::size_t>(row_of[i]) * d + a] : 0.0;
        e2 += e * e;
        line += "," + number(e);
      }
      csv += line + "," + number(e2) + "," + (row_of[i] >= 0 ? "0" : "1") + "\n";
    }
  }
  return csv;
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
