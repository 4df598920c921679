#include "jamvib/analyzer/cycle/alpha_law.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/core/cycle/branches.hpp"
#include "jamvib/analyzer/io/tables.hpp"

namespace jamvib {

namespace {

struct Data {
  std::vector<double> x, y, w;
};

// Best linear parameters for a fixed ν and the χ² they leave.
struct Profile {
  double chi2 = HUGE_VAL;
  Eigen::VectorXd linear;
};
Profile profile(const Data& d, AlphaLaw law, double nu) {
  const int n = static_cast<int>(d.x.size());
  const int p = law == AlphaLaw::Offset ? 2 : 1;
  Eigen::MatrixXd design(n, p);
  Eigen::VectorXd target(n);
  for (int i = 0; i < n; ++i) {
    const double s = std::sqrt(d.w[i]), power = std::pow(d.x[i], nu);
    if (law == AlphaLaw::Offset) {
      design(i, 0) = s;
      design(i, 1) = s * power;
    } else {
      design(i, 0) = s * power;
    }
    target[i] = s * d.y[i];
  }
  Profile out;
  out.linear = design.colPivHouseholderQr().solve(target);
  out.chi2 = (design * out.linear - target).squaredNorm();
  return out;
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
  // Profiled χ²(ν) on a log grid over [0.01, 10], then golden-section refinement.
  const int grid = 400;
  double best_nu = 0.0, best = HUGE_VAL;
  for (int k = 0; k <= grid; ++k) {
    const double nu = 0.01 * std::pow(1000.0, static_cast<double>(k) / grid);
    const double c = profile(d, law, nu).chi2;
    if (c < best) {
      best = c;
      best_nu = nu;
    }
  }
  const double step = std::pow(1000.0, 1.0 / grid);
  double a = best_nu / step, b = best_nu * step;
  const double golden = (std::sqrt(5.0) - 1.0) / 2.0;
  double c1 = b - golden * (b - a), c2 = a + golden * (b - a);
  double f1 = profile(d, law, c1).chi2, f2 = profile(d, law, c2).chi2;
  for (int it = 0; it < 200 && (b - a) > 1e-14 * b; ++it) {
    if (f1 < f2) {  // the minimum lies in [a, c2]: c1 becomes the new c2
      b = c2;
      c2 = c1;
      f2 = f1;
      c1 = b - golden * (b - a);
      f1 = profile(d, law, c1).chi2;
    } else {
      a = c1;
      c1 = c2;
      f1 = f2;
      c2 = a + golden * (b - a);
      f2 = profile(d, law, c2).chi2;
    }
  }
  fit.nu = 0.5 * (a + b);
  const Profile at = profile(d, law, fit.nu);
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
  return read_csv(modes_csv, {"step", "phi", "alpha", "alpha_error"}, "a `jamvib modes` table");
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

AlphaBranches fit_alpha_branches(const CsvTable& table, double phi_jamming, double phi_unjamming, AlphaLaw law,
                                 const std::string& column) {
  const std::string error_column = column + "_error";
  for (const std::string& name : {column, error_column})
    if (!table.column.count(name)) throw InputError(table.path, 1, "no '" + name + "' column in the `jamvib modes` table");
  struct Row {
    std::string step;
    double phi, alpha, error;
    bool valid;
  };
  std::vector<Row> rows;
  for (std::size_t k = 0; k < table.rows.size(); ++k) {
    Row row;
    row.step = table.at(k, "step");
    row.phi = table.number(k, "phi");
    row.alpha = table.number(k, column);
    row.valid = std::isfinite(row.alpha);
    row.error = row.valid ? table.number(k, error_column) : 0.0;
    if (!std::isfinite(row.error)) row.error = 0.0;
    rows.push_back(row);
  }
  if (rows.empty()) throw InputError(table.path, 2, "no frames in the table");
  const std::size_t densest = core::densest_frame(rows.size(), [&](std::size_t k) { return rows[k].phi; });
  AlphaBranches out;
  const TableColumns columns = alpha_branch_columns();
  out.csv = csv_header(columns);
  std::vector<double> x[2], y[2], s[2];
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (!rows[k].valid) continue;
    const int branch = static_cast<int>(core::branch_of(k, densest));
    const double dphi = rows[k].phi - (branch == 0 ? phi_jamming : phi_unjamming);
    x[branch].push_back(dphi);
    y[branch].push_back(rows[k].alpha);
    s[branch].push_back(rows[k].error);
    out.csv += csv_row(columns, {rows[k].step, csv_number(rows[k].phi), core::branch_name(core::branch_of(k, densest)),
                                 csv_number(dphi), csv_number(rows[k].alpha), csv_number(rows[k].error)});
  }
  out.compression = fit_alpha_law(x[0], y[0], s[0], law);
  out.decompression = fit_alpha_law(x[1], y[1], s[1], law);
  return out;
}

std::vector<AlphaSensitivity> alpha_sensitivity(const CsvTable& table, const std::vector<JammingChoice>& densities,
                                                AlphaLaw law) {
  static const std::pair<const char*, const char*> windows[] = {
      {"alpha", "window"}, {"alpha_down", "window shifted down x1/2"}, {"alpha_up", "window shifted up x2"}};
  // A table without the shifted windows' columns: its rows vary the density only.
  std::vector<AlphaSensitivity> out;
  for (const JammingChoice& density : densities) {
    for (const auto& window : windows) {
      if (!table.column.count(window.first)) continue;
      AlphaSensitivity row;
      row.column = window.first;
      row.window = window.second;
      row.densities = density.name;
      row.phi_jamming = density.phi_jamming;
      row.phi_unjamming = density.phi_unjamming;
      const AlphaBranches fits = fit_alpha_branches(table, density.phi_jamming, density.phi_unjamming, law, row.column);
      row.compression = fits.compression;
      row.decompression = fits.decompression;
      out.push_back(row);
    }
  }
  return out;
}

}  // namespace jamvib
