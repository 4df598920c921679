#include "jamvib/analyzer/cycle/jamming.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/core/cycle/branches.hpp"
#include "jamvib/analyzer/io/tables.hpp"

namespace jamvib {

std::vector<double> derivative_weights(double x0, const std::vector<double>& nodes) {
  // Fornberg's recursion for derivative orders 0 and 1.
  const int n = static_cast<int>(nodes.size());
  std::vector<std::vector<double>> c(n, std::vector<double>(2, 0.0));
  double c1 = 1.0, c4 = nodes[0] - x0;
  c[0][0] = 1.0;
  for (int i = 1; i < n; ++i) {
    const int mn = std::min(i, 1);
    double c2 = 1.0;
    const double c5 = c4;
    c4 = nodes[i] - x0;
    for (int j = 0; j < i; ++j) {
      const double c3 = nodes[i] - nodes[j];
      if (c3 == 0.0) throw UsageError("five-point derivative: repeated packing fraction in the branch");
      c2 *= c3;
      if (j == i - 1) {
        for (int k = mn; k >= 1; --k) c[i][k] = c1 * (k * c[i - 1][k - 1] - c5 * c[i - 1][k]) / c2;
        c[i][0] = -c1 * c5 * c[i - 1][0] / c2;
      }
      for (int k = mn; k >= 1; --k) c[j][k] = (c4 * c[j][k] - k * c[j][k - 1]) / c3;
      c[j][0] = c4 * c[j][0] / c3;
    }
    c1 = c2;
  }
  std::vector<double> weights(n);
  for (int i = 0; i < n; ++i) weights[i] = c[i][1];
  return weights;
}

std::vector<double> five_point_derivative(const std::vector<double>& phi, const std::vector<double>& n) {
  const int size = static_cast<int>(phi.size());
  if (size < 5) throw UsageError("five-point derivative: a branch needs at least 5 frames, got " + std::to_string(size));
  std::vector<double> slope(size);
  for (int i = 0; i < size; ++i) {
    const int first = std::min(std::max(i - 2, 0), size - 5);
    std::vector<double> nodes(phi.begin() + first, phi.begin() + first + 5);
    const std::vector<double> w = derivative_weights(phi[i], nodes);
    slope[i] = 0.0;
    for (int k = 0; k < 5; ++k) slope[i] += w[k] * n[first + k];
  }
  return slope;
}

JammingPoint locate_jamming(std::vector<double> phi, std::vector<double> n, double bin_width) {
  // Points without a finite φ and n say nothing about the transition; left in, they would
  // break the ordering (and the binning would never advance past a NaN).
  std::size_t kept = 0;
  for (std::size_t k = 0; k < phi.size() && k < n.size(); ++k)
    if (std::isfinite(phi[k]) && std::isfinite(n[k])) {
      phi[kept] = phi[k];
      n[kept] = n[k];
      ++kept;
    }
  phi.resize(kept);
  n.resize(kept);
  JammingPoint point;
  if (phi.size() != n.size() || phi.size() < 5) return point;
  std::vector<std::size_t> order(phi.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return phi[a] < phi[b]; });
  std::vector<double> x, y;
  for (std::size_t k : order) {
    if (!x.empty() && phi[k] == x.back()) continue;  // a repeated φ (rest at the turning point)
    x.push_back(phi[k]);
    y.push_back(n[k]);
  }
  if (bin_width > 0.0) {
    std::vector<double> bx, by;
    for (std::size_t k = 0; k < x.size();) {
      const double start = x[k];
      double sx = 0.0, sy = 0.0;
      std::size_t count = 0;
      for (; k < x.size() && x[k] < start + bin_width; ++k, ++count) {
        sx += x[k];
        sy += y[k];
      }
      bx.push_back(sx / count);
      by.push_back(sy / count);
    }
    x.swap(bx);
    y.swap(by);
  }
  if (x.size() < 5) return point;
  const std::vector<double> slope = five_point_derivative(x, y);
  std::size_t peak = 0;
  for (std::size_t k = 1; k < slope.size(); ++k)
    if (std::fabs(slope[k]) > std::fabs(slope[peak])) peak = k;
  if (slope[peak] == 0.0) return point;
  point.found = true;
  point.phi = x[peak];
  point.peak_slope = slope[peak];
  const std::size_t left = peak > 0 ? peak - 1 : peak, right = peak + 1 < x.size() ? peak + 1 : peak;
  point.grid_spacing = right > left ? (x[right] - x[left]) / (right - left) : 0.0;
  if (peak > 0 && peak + 1 < x.size()) {
    // Vertex of the parabola through the three points around the peak of |slope|.
    const double x0 = x[peak - 1], x1 = x[peak], x2 = x[peak + 1];
    const double y0 = std::fabs(slope[peak - 1]), y1 = std::fabs(slope[peak]), y2 = std::fabs(slope[peak + 1]);
    const double denominator = (x0 - x1) * (x0 - x2) * (x1 - x2);
    const double a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / denominator;
    const double b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / denominator;
    if (a < 0.0) point.phi = std::min(std::max(-b / (2.0 * a), x0), x2);
  }
  return point;
}

BranchDensity branch_density(const std::vector<double>& phi, const std::vector<double>& n_large,
                             const std::vector<double>& n_small, double bin_width) {
  BranchDensity density;
  density.large = locate_jamming(phi, n_large, bin_width);
  density.small = locate_jamming(phi, n_small, bin_width);
  density.midpoint = std::nan("");
  if (n_large.size() == phi.size()) {
    // Species mean (a species that is absent, all zero, is left out), sorted by φ.
    const bool small_present = n_small.size() == phi.size() &&
                               std::any_of(n_small.begin(), n_small.end(), [](double v) { return v != 0.0; });
    std::vector<std::size_t> order(phi.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return phi[a] < phi[b]; });
    std::vector<double> mean;
    for (std::size_t k : order) mean.push_back(small_present ? 0.5 * (n_large[k] + n_small[k]) : n_large[k]);
    const double top = mean.empty() ? 0.0 : *std::max_element(mean.begin(), mean.end());
    for (std::size_t k = 1; k < mean.size() && top > 0.0; ++k)
      if (mean[k] >= 0.5 * top && mean[k - 1] < 0.5 * top) {
        const double x0 = phi[order[k - 1]], x1 = phi[order[k]];
        density.midpoint = x0 + (0.5 * top - mean[k - 1]) / (mean[k] - mean[k - 1]) * (x1 - x0);
        break;
      }
  }
  std::vector<const JammingPoint*> found;
  for (const JammingPoint* p : {&density.large, &density.small})
    if (p->found) found.push_back(p);
  if (found.empty()) return density;
  double sum = 0.0, grid = 0.0;
  for (const JammingPoint* p : found) {
    sum += p->phi;
    grid = std::max(grid, 0.5 * p->grid_spacing);
  }
  density.found = true;
  density.phi = sum / found.size();
  const double species = found.size() == 2 ? 0.5 * std::fabs(found[0]->phi - found[1]->phi) : 0.0;
  density.uncertainty = std::hypot(grid, species);
  return density;
}

BranchDensity pressure_onset(const std::vector<double>& phi, const std::vector<double>& pressure, double span) {
  BranchDensity density;
  density.midpoint = std::nan("");
  for (std::size_t k = 0; k < phi.size(); ++k)
    if (!std::isfinite(phi[k]) || !std::isfinite(pressure[k]))
      throw std::invalid_argument("pressure_onset: phi and pressure must be finite");
  std::vector<std::size_t> order(phi.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return phi[a] < phi[b]; });
  double top = 0.0;
  for (double p : pressure)
    if (std::isfinite(p)) top = std::max(top, p);
  if (!(top > 0.0)) return density;
  const double floor = 1e-5 * top;
  // The first jammed frame in φ order, and the densest unjammed one below it.
  std::size_t first = order.size();
  for (std::size_t k = 0; k < order.size(); ++k)
    if (pressure[order[k]] > floor) {
      first = k;
      break;
    }
  if (first == order.size()) return density;
  const double start = phi[order[first]];
  std::vector<double> x, y;
  for (std::size_t k = first; k < order.size() && phi[order[k]] <= start + span; ++k)
    if (pressure[order[k]] > floor) {
      x.push_back(phi[order[k]]);
      y.push_back(pressure[order[k]]);
    }
  if (x.size() < 3) return density;
  const double n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) mx += x[k] / n, my += y[k] / n;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) sxx += (x[k] - mx) * (x[k] - mx), sxy += (x[k] - mx) * (y[k] - my);
  const double slope = sxy / sxx;
  if (!(slope > 0.0)) return density;
  double residual = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) residual += std::pow(y[k] - my - slope * (x[k] - mx), 2);
  const double sigma2 = residual / (n - 2.0);
  density.phi = mx - my / slope;
  // Delta method for φ_J = x̄ − ȳ/b: var = σ²/b² (1/n + (φ_J − x̄)²/Sxx).
  const double fit_error = std::sqrt(sigma2 / (slope * slope) * (1.0 / n + std::pow(density.phi - mx, 2) / sxx));
  const double step = first > 0 ? 0.5 * (start - phi[order[first - 1]]) : 0.0;
  density.uncertainty = std::max(fit_error, step);
  density.found = true;
  return density;
}

std::vector<std::string> jamming_columns(const std::string& on) {
  if (on == "pressure") return {"pressure"};
  if (on == "rigid") return {"rigid_L", "rigid_S"};
  if (on == "contact") return {"n_L", "n_S"};
  throw OptionError("on", "the fraction to detect on", "must be 'rigid', 'contact' or 'pressure', got '" + on + "'");
}

JammingReport jamming_from_table(const std::string& csv_path, const std::string& on, double bin_width) {
  const std::vector<std::string> names = jamming_columns(on);
  if (!(bin_width >= 0.0)) throw OptionError("bin_width", "the packing-fraction bin width", "must be >= 0");
  std::vector<CsvColumn> read{{"phi"}, {"branch", CsvField::Text}};
  for (const std::string& name : names) read.push_back({name});
  const CsvTable table = read_csv(csv_path, read, "a `jamvib structure` table");
  JammingColumns columns;
  columns.source = csv_path;
  columns.values.resize(names.size());
  for (std::size_t row = 0; row < table.size(); ++row) {
    columns.lines.push_back(table.line(row));
    columns.branch.push_back(table.text(row, "branch"));
    // A density or fraction of a `jamvib structure` row: always a finite number there.
    columns.phi.push_back(table.finite(row, "phi"));
    for (std::size_t c = 0; c < names.size(); ++c) columns.values[c].push_back(table.finite(row, names[c]));
  }
  return jamming_from_columns(columns, on, bin_width);
}

JammingReport jamming_from_columns(const JammingColumns& columns, const std::string& on, double bin_width) {
  const std::vector<std::string> names = jamming_columns(on);
  if (!(bin_width >= 0.0)) throw OptionError("bin_width", "the packing-fraction bin width", "must be >= 0");
  const std::string& source = columns.source;
  const std::size_t frames = columns.phi.size();
  const auto length = [&](const std::string& name, std::size_t size) {
    if (size != frames)
      throw InputError(source, 0, "column '" + name + "' has " + std::to_string(size) + " values and 'phi' " +
                                      std::to_string(frames) + ": one value per frame in every column");
  };
  length("branch", columns.branch.size());
  if (columns.values.size() != names.size())
    throw UsageError("jamming on " + on + " reads " + std::to_string(names.size()) + " columns besides phi and branch, got " +
                     std::to_string(columns.values.size()));
  for (std::size_t c = 0; c < names.size(); ++c) length(names[c], columns.values[c].size());
  if (!columns.lines.empty()) length("(line numbers)", columns.lines.size());
  const auto line = [&](std::size_t row) { return columns.lines.empty() ? 0L : columns.lines[row]; };
  const auto where = [&](std::size_t row) { return columns.lines.empty() ? " (at index " + std::to_string(row) + ")" : std::string(); };
  const auto finite = [&](const std::string& name, double value, std::size_t row) {
    if (!std::isfinite(value))
      throw InputError(source, line(row), "'" + name + "' must be a finite number, found " +
                                              (std::isnan(value) ? std::string("nan") : value > 0 ? "inf" : "-inf") +
                                              where(row));
    return value;
  };
  // values[c][branch]: column c (φ first) on the compression (0) or decompression (1) branch.
  std::vector<std::array<std::vector<double>, 2>> values(names.size() + 1);
  for (std::size_t row = 0; row < frames; ++row) {
    const std::string& name = columns.branch[row];
    const bool compression = name == core::branch_name(core::Branch::Compression);
    if (!compression && name != core::branch_name(core::Branch::Decompression))
      throw InputError(source, line(row), "expected 'compression' or 'decompression' in column 'branch', found '" +
                                              name + "'" + where(row));
    const int branch = compression ? 0 : 1;
    values[0][branch].push_back(finite("phi", columns.phi[row], row));
    for (std::size_t c = 0; c < names.size(); ++c)
      values[c + 1][branch].push_back(finite(names[c], columns.values[c][row], row));
  }
  // Each branch needs the frames its estimator reads: the five-point derivative 5, the
  // pressure extrapolation 3. Fewer is a table that is not a cycle, not a missing
  // transition. (Binning may still leave too few bins: then no transition is found.)
  const std::size_t needed = on == "pressure" ? 3 : 5;
  for (int branch : {0, 1})
    if (values[0][branch].size() < needed)
      throw InputError(source, 0, "the " + std::string(core::branch_name(static_cast<core::Branch>(branch))) +
                                        " branch has " + std::to_string(values[0][branch].size()) + " frames; " +
                                        (on == "pressure" ? "the pressure onset" : "the five-point derivative") +
                                        " needs at least " + std::to_string(needed) +
                                        " (a `jamvib structure` table of a whole cycle)");
  JammingReport report;
  report.on = on;
  if (on == "pressure") {
    report.jamming = pressure_onset(values[0][0], values[1][0]);
    report.unjamming = pressure_onset(values[0][1], values[1][1]);
    return report;
  }
  // A species that never changes (monodisperse: no small particles) has no peak.
  report.bin_width = bin_width;
  report.jamming = branch_density(values[0][0], values[1][0], values[2][0], bin_width);
  report.unjamming = branch_density(values[0][1], values[1][1], values[2][1], bin_width);
  return report;
}

namespace {

nlohmann::json density_json(const BranchDensity& density) {
  auto point = [](const JammingPoint& p) {
    return p.found ? nlohmann::json{{"phi", p.phi}, {"peak_slope", p.peak_slope}, {"grid_spacing", p.grid_spacing}}
                   : nlohmann::json(nullptr);
  };
  return {{"phi", density.found ? nlohmann::json(density.phi) : nlohmann::json(nullptr)},
          {"uncertainty", density.uncertainty},
          {"half_rise_phi", std::isfinite(density.midpoint) ? nlohmann::json(density.midpoint) : nlohmann::json(nullptr)},
          {"large", point(density.large)},
          {"small", point(density.small)}};
}

const char* detected_on(const std::string& on) {
  return on == "rigid"     ? "rigid (non-rattler) fraction"
         : on == "contact" ? "fraction with a contact"
                           : "pressure of quenched frames, extrapolated to 0";
}

}  // namespace

nlohmann::json jamming_json(const JammingReport& report) {
  return {{"on", report.on},
          {"detected_on", detected_on(report.on)},
          {"bin_width", report.bin_width},
          {"phi_J", density_json(report.jamming)},
          {"phi_uJ", density_json(report.unjamming)}};
}

JammingDensities jamming_densities(const nlohmann::json& report) {
  const auto transition = [&](const char* key) {
    const auto field = [&](const char* name) {
      const bool present = report.is_object() && report.contains(key) && report[key].is_object() &&
                           report[key].contains(name) && report[key][name].is_number();
      return present ? report[key][name].get<double>() : std::nan("");
    };
    return TransitionDensities{field("phi"), field("uncertainty"), field("half_rise_phi")};
  };
  return {transition("phi_J"), transition("phi_uJ")};
}

JammingDensities read_jamming_densities(const std::string& path) {
  return jamming_densities(read_json(path, "a `jamvib jamming` summary"));
}

}  // namespace jamvib
