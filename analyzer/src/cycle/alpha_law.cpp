#include "jamvib/analyzer/cycle/alpha_law.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/core/cycle/branches.hpp"
#include "jamvib/analyzer/io/tables.hpp"

namespace jamvib {

namespace {

struct Data {
  std::vector<double> x, y, w;
};

// A fit's points as the profiled χ² reads them, made once per fit: ln Δφ, √w and √w·α.
// The search evaluates χ²(ν) a hundred times or more over every point, so an evaluation
// is Δφ^ν = exp(ν ln Δφ) once per point and a few sums, not a pow per point and a QR
// factorisation.
struct Points {
  std::vector<double> log_x, root_w, target;
  double constant_norm2 = 0.0, constant_dot_target = 0.0;  // Σ w, Σ w α
  mutable std::vector<double> power;                       // √w Δφ^ν of the last evaluation
  explicit Points(const Data& d) : log_x(d.x.size()), root_w(d.x.size()), target(d.x.size()), power(d.x.size()) {
    for (std::size_t i = 0; i < d.x.size(); ++i) {
      log_x[i] = std::log(d.x[i]);
      root_w[i] = std::sqrt(d.w[i]);
      target[i] = root_w[i] * d.y[i];
      constant_norm2 += root_w[i] * root_w[i];
      constant_dot_target += root_w[i] * target[i];
    }
  }
};

// Σ term(i) over the points, in four interleaved partial sums (shorter rounding chains).
template <typename Term>
double sum_over(std::size_t n, Term term) {
  double partial[4] = {0.0, 0.0, 0.0, 0.0};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    for (int lane = 0; lane < 4; ++lane) partial[lane] += term(i + lane);
  for (; i < n; ++i) partial[0] += term(i);
  return (partial[0] + partial[1]) + (partial[2] + partial[3]);
}

// Best linear parameters for a fixed ν and the χ² they leave: weighted least squares on
// the columns √w (offset law only) and √w Δφ^ν, by Gram–Schmidt (the QR factorisation of
// two columns, written out); a column that depends on the other within rounding gets the
// coefficient 0, as a rank-revealing QR gives it. χ² is summed from the residuals
// themselves, not as a difference of sums, so that it keeps its digits when the fit is
// close.
struct Profile {
  double chi2 = HUGE_VAL;
  Eigen::VectorXd linear;
};
Profile profile(const Points& p, AlphaLaw law, double nu) {
  const std::size_t n = p.log_x.size();
  double* power = p.power.data();
  for (std::size_t i = 0; i < n; ++i) power[i] = p.root_w[i] * std::exp(nu * p.log_x[i]);
  const double power_norm2 = sum_over(n, [&](std::size_t i) { return power[i] * power[i]; });
  Profile out;
  if (law == AlphaLaw::Power) {
    const double amplitude =
        power_norm2 > 0.0 ? sum_over(n, [&](std::size_t i) { return power[i] * p.target[i]; }) / power_norm2 : 0.0;
    out.linear = Eigen::VectorXd::Constant(1, amplitude);
    out.chi2 = sum_over(n, [&](std::size_t i) {
      const double residual = p.target[i] - amplitude * power[i];
      return residual * residual;
    });
    return out;
  }
  // The power column's part across the constant one: power − m √w.
  const double m = sum_over(n, [&](std::size_t i) { return p.root_w[i] * power[i]; }) / p.constant_norm2;
  double across_norm2 = 0.0, across_dot_target = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double across = power[i] - m * p.root_w[i];
    across_norm2 += across * across;
    across_dot_target += across * p.target[i];
  }
  const double epsilon = std::numeric_limits<double>::epsilon();
  const bool independent = across_norm2 > 4.0 * epsilon * epsilon * std::max(p.constant_norm2, power_norm2);
  const double amplitude = independent ? across_dot_target / across_norm2 : 0.0;
  // √w·(α − A Δφ^ν) projected on √w: the offset.
  const double offset = p.constant_dot_target / p.constant_norm2 - amplitude * m;
  out.linear = Eigen::Vector2d(offset, amplitude);
  out.chi2 = sum_over(n, [&](std::size_t i) {
    const double residual = p.target[i] - offset * p.root_w[i] - amplitude * power[i];
    return residual * residual;
  });
  return out;
}

// The minimum of f on [a, b] from a point x inside with f(x) = fx, to a relative
// tolerance in x: Brent's method (golden-section steps, parabolic ones where f allows;
// R. P. Brent, Algorithms for Minimization without Derivatives, 1973, ch. 5).
template <typename F>
double brent_minimum(F f, double a, double b, double x, double fx, double relative_tolerance) {
  const double golden = 0.5 * (3.0 - std::sqrt(5.0));
  double w = x, v = x, fw = fx, fv = fx, d = 0.0, e = 0.0;
  for (int it = 0; it < 200; ++it) {
    const double middle = 0.5 * (a + b), tol1 = relative_tolerance * std::fabs(x), tol2 = 2.0 * tol1;
    if (std::fabs(x - middle) <= tol2 - 0.5 * (b - a)) break;
    bool parabolic = false;
    if (std::fabs(e) > tol1) {
      double r = (x - w) * (fx - fv), q = (x - v) * (fx - fw), p = (x - v) * q - (x - w) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) p = -p;
      q = std::fabs(q);
      const double previous = e;
      e = d;
      if (std::fabs(p) < std::fabs(0.5 * q * previous) && p > q * (a - x) && p < q * (b - x)) {
        d = p / q;
        const double u = x + d;
        if (u - a < tol2 || b - u < tol2) d = std::copysign(tol1, middle - x);
        parabolic = true;
      }
    }
    if (!parabolic) {
      e = (x >= middle ? a : b) - x;
      d = golden * e;
    }
    const double u = std::fabs(d) >= tol1 ? x + d : x + std::copysign(tol1, d);
    const double fu = f(u);
    if (fu <= fx) {
      (u >= x ? a : b) = x;
      v = w, fv = fw, w = x, fw = fx, x = u, fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w, fv = fw, w = u, fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u, fv = fu;
      }
    }
  }
  return x;
}

}  // namespace

AlphaLawFit fit_alpha_law(const std::vector<double>& dphi, const std::vector<double>& alpha,
                          const std::vector<double>& error, AlphaLaw law) {
  AlphaLawFit fit;
  fit.law = law;
  Data d;
  bool weighted = false;
  for (std::size_t i = 0; i < dphi.size(); ++i)
    if (dphi[i] > 0.0 && std::isfinite(dphi[i]) && std::isfinite(alpha[i])) {
      d.x.push_back(dphi[i]);
      d.y.push_back(alpha[i]);
      const double s = i < error.size() ? error[i] : 0.0;
      d.w.push_back(s > 0.0 && std::isfinite(s) ? 1.0 / (s * s) : 0.0);
      weighted = weighted || d.w.back() > 0.0;
    }
  if (!weighted) std::fill(d.w.begin(), d.w.end(), 1.0);
  // A point without an error among points with errors gets the largest error given.
  double smallest_weight = HUGE_VAL;
  for (double w : d.w)
    if (w > 0.0) smallest_weight = std::min(smallest_weight, w);
  for (double& w : d.w)
    if (!(w > 0.0)) w = smallest_weight;
  const int parameters = law == AlphaLaw::Offset ? 3 : 2;
  fit.points = static_cast<int>(d.x.size());
  if (fit.points <= parameters) {
    fit.note = std::to_string(fit.points) + " points with delta phi > 0: need more than " + std::to_string(parameters);
    return fit;
  }
  const Points points(d);
  // Profiled χ²(ν) on a log grid over [0.01, 10], then a one-dimensional minimisation. The
  // grid's best point is found coarse to fine: every 8th point (steps of 15 % in ν), then
  // the grid points around each local minimum of those. When χ²(ν) has one minimum this is
  // the whole grid's best point; a second, lower minimum narrower than a coarse step is
  // all it can miss, for a sixth of the evaluations (on 10⁶ frames an evaluation is 10⁶
  // exponentials).
  const int grid = 400, coarse = 8;
  std::vector<double> chi2(grid + 1, HUGE_VAL);
  std::vector<bool> known(grid + 1, false);
  const auto nu_at = [&](int k) { return 0.01 * std::pow(1000.0, static_cast<double>(k) / grid); };
  const auto chi2_at = [&](int k) {
    if (!known[k]) chi2[k] = profile(points, law, nu_at(k)).chi2, known[k] = true;
    return chi2[k];
  };
  for (int k = 0; k <= grid; k += coarse) chi2_at(k);
  for (int k = 0; k <= grid; k += coarse) {
    const bool below_left = k == 0 || !(chi2[k - coarse] < chi2[k]);
    const bool below_right = k == grid || !(chi2[k + coarse] < chi2[k]);
    if (below_left && below_right)
      for (int fine = std::max(0, k - coarse + 1); fine <= std::min(grid, k + coarse - 1); ++fine) chi2_at(fine);
  }
  double best_nu = 0.0, best = HUGE_VAL;
  for (int k = 0; k <= grid; ++k)
    if (known[k] && chi2[k] < best) {
      best = chi2[k];
      best_nu = nu_at(k);
    }
  // Then Brent's method between the grid's neighbours of that point, to 1e-10 in ν (χ²
  // is flat at its minimum: the rounding of χ² leaves ν known to about 1e-8).
  const double step = std::pow(1000.0, 1.0 / grid);
  fit.nu = brent_minimum([&](double nu) { return profile(points, law, nu).chi2; }, best_nu / step, best_nu * step,
                         best_nu, best, 1e-10);
  const Profile at = profile(points, law, fit.nu);
  if (law == AlphaLaw::Offset) {
    fit.alpha0 = at.linear[0];
    fit.amplitude = at.linear[1];
  } else {
    fit.alpha0 = at.linear[0];
  }
  // Covariance from the Jacobian of all parameters at the optimum.
  const int n = fit.points;
  Eigen::MatrixXd jacobian(n, parameters);
  for (int i = 0; i < n; ++i) {
    const double s = std::sqrt(d.w[i]), power = std::pow(d.x[i], fit.nu), log_x = std::log(d.x[i]);
    if (law == AlphaLaw::Offset) {
      jacobian(i, 0) = s;
      jacobian(i, 1) = s * power;
      jacobian(i, 2) = s * fit.amplitude * power * log_x;
    } else {
      jacobian(i, 0) = s * power;
      jacobian(i, 1) = s * fit.alpha0 * power * log_x;
    }
  }
  fit.chi2_reduced = at.chi2 / (n - parameters);
  const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(normal);
  if (!lu.isInvertible()) {
    fit.note = "the parameters are not determined by these points (singular normal matrix)";
    return fit;
  }
  const Eigen::MatrixXd covariance = lu.inverse() * (weighted ? std::max(1.0, fit.chi2_reduced) : fit.chi2_reduced);
  fit.alpha0_error = std::sqrt(covariance(0, 0));
  if (law == AlphaLaw::Offset) {
    fit.amplitude_error = std::sqrt(covariance(1, 1));
    fit.nu_error = std::sqrt(covariance(2, 2));
  } else {
    fit.nu_error = std::sqrt(covariance(1, 1));
  }
  if (fit.nu <= 0.0101 || fit.nu >= 9.9) fit.note = "nu at the edge of the searched range [0.01, 10]";
  if (!weighted) fit.note += std::string(fit.note.empty() ? "" : "; ") + "no errors given: unweighted, errors from the scatter";
  fit.valid = true;
  return fit;
}

CsvTable read_modes_table(const std::string& modes_csv) {
  std::vector<CsvColumn> columns{{"step", CsvField::Integer}, {"phi"}};
  for (const char* window : {"alpha", "alpha_down", "alpha_up"})
    for (const std::string& name : {std::string(window), std::string(window) + "_error"})
      columns.push_back({name, CsvField::Number, name == "alpha" || name == "alpha_error"});
  return read_csv(modes_csv, columns, "a `jamvib modes` table");
}

AlphaBranches fit_alpha_branches(const std::string& modes_csv, double phi_jamming, double phi_unjamming, AlphaLaw law,
                                 const std::string& column) {
  return fit_alpha_branches(read_modes_table(modes_csv), phi_jamming, phi_unjamming, law, column);
}

TableColumns alpha_branch_columns() {
  return {{"step", "LAMMPS timestep"},
          {"phi", "1 (packing fraction)"},
          {"branch", "text: compression or decompression"},
          {"dphi", "1 (φ − φ_J on compression, φ − φ_uJ on decompression)"},
          {"alpha", "1 (exponent of g(ω) ~ ω^α)"},
          {"alpha_error", "1 (0 when the modes table gives none)"}};
}

namespace {

// The frames of a modes table with a valid α in `column`, in table order, and the points
// of each branch's fit.
struct BranchPoints {
  std::vector<std::size_t> rows;  // table rows with a valid α
  std::vector<double> x[2], y[2], s[2];
  std::size_t densest = 0;
};

BranchPoints branch_points(const CsvTable& table, double phi_jamming, double phi_unjamming, const std::string& column) {
  const std::string error_column = column + "_error";
  for (const std::string& name : {column, error_column})
    if (!table.has(name)) throw InputError(table.path, 1, "no '" + name + "' column in the `jamvib modes` table");
  if (table.empty()) throw InputError(table.path, 2, "no frames in the table");
  const std::vector<double>& phi = table.numbers("phi");
  const std::vector<double>& alpha = table.numbers(column);
  const std::vector<double>& error = table.numbers(error_column);
  BranchPoints out;
  out.densest = core::densest_frame(phi.size(), [&](std::size_t k) { return phi[k]; });
  out.rows.reserve(phi.size());
  for (int branch : {0, 1}) {
    const std::size_t frames = branch == 0 ? out.densest + 1 : phi.size() - out.densest - 1;
    out.x[branch].reserve(frames), out.y[branch].reserve(frames), out.s[branch].reserve(frames);
  }
  for (std::size_t k = 0; k < phi.size(); ++k) {
    if (!std::isfinite(alpha[k])) continue;
    const int branch = static_cast<int>(core::branch_of(k, out.densest));
    out.rows.push_back(k);
    out.x[branch].push_back(phi[k] - (branch == 0 ? phi_jamming : phi_unjamming));
    out.y[branch].push_back(alpha[k]);
    out.s[branch].push_back(std::isfinite(error[k]) ? error[k] : 0.0);
  }
  return out;
}

}  // namespace

AlphaBranches fit_alpha_branches(const CsvTable& table, double phi_jamming, double phi_unjamming, AlphaLaw law,
                                 const std::string& column) {
  const BranchPoints points = branch_points(table, phi_jamming, phi_unjamming, column);
  AlphaBranches out;
  const TableColumns columns = alpha_branch_columns();
  out.csv = csv_header(columns);
  out.csv.reserve(out.csv.size() + 128 * points.rows.size());  // a row is at most 6 numbers of 24 characters
  const std::vector<long long>& steps = table.integers("step");
  const std::vector<double>& phi = table.numbers("phi");
  std::size_t next[2] = {0, 0};
  for (std::size_t k : points.rows) {
    const core::Branch branch = core::branch_of(k, points.densest);
    const std::size_t at = next[static_cast<int>(branch)]++;
    const int b = static_cast<int>(branch);
    out.csv += csv_row(columns, {std::to_string(steps[k]), csv_number(phi[k]), core::branch_name(branch),
                                 csv_number(points.x[b][at]), csv_number(points.y[b][at]), csv_number(points.s[b][at])});
  }
  out.compression = fit_alpha_law(points.x[0], points.y[0], points.s[0], law);
  out.decompression = fit_alpha_law(points.x[1], points.y[1], points.s[1], law);
  return out;
}

std::vector<AlphaSensitivity> alpha_sensitivity(const CsvTable& table, const std::vector<JammingChoice>& densities,
                                                AlphaLaw law, const AlphaBranches* central) {
  static const std::pair<const char*, const char*> windows[] = {
      {"alpha", "window"}, {"alpha_down", "window shifted down x1/2"}, {"alpha_up", "window shifted up x2"}};
  // A table without the shifted windows' columns: its rows vary the density only.
  std::vector<AlphaSensitivity> out;
  for (const JammingChoice& density : densities) {
    for (const auto& window : windows) {
      if (!table.has(window.first)) continue;
      AlphaSensitivity row;
      row.column = window.first;
      row.window = window.second;
      row.densities = density.name;
      row.phi_jamming = density.phi_jamming;
      row.phi_unjamming = density.phi_unjamming;
      if (central && out.empty() && row.column == "alpha") {
        row.compression = central->compression;
        row.decompression = central->decompression;
      } else {
        const BranchPoints points = branch_points(table, density.phi_jamming, density.phi_unjamming, row.column);
        row.compression = fit_alpha_law(points.x[0], points.y[0], points.s[0], law);
        row.decompression = fit_alpha_law(points.x[1], points.y[1], points.s[1], law);
      }
      out.push_back(row);
    }
  }
  return out;
}

}  // namespace jamvib
