#include "jamvib/analyzer/structure/structure_factor.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "jamvib/analyzer/errors.hpp"

namespace jamvib {

namespace {

template <int Dim>
core::StructureFactor frame_structure_factor(const Frame& frame, const core::SpeciesTypes& types, double q_max,
                                             double bin_width) {
  std::vector<Eigen::Matrix<double, Dim, 1>> x(frame.size());
  std::vector<int> species(frame.size(), -1);
  const Eigen::Matrix<double, Dim, 1> length = frame.box_of_dimension<Dim>().length;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    for (int d = 0; d < Dim; ++d) x[i][d] = frame.positions[i][d] - frame.box.lo[d];
    species[i] = types.of(frame.types[i]);
  }
  try {
    return core::structure_factor<Dim>(x, species, length, q_max, bin_width);
  } catch (const std::invalid_argument& error) {
    throw UsageError(frame.source + ", timestep " + std::to_string(frame.timestep) + ": " + error.what() + " (--qmax)");
  }
}

template <int Dim>
double affordable_q_max(const Frame& frame, double wanted) {
  return core::affordable_q_max<Dim>(frame.size(), frame.box_of_dimension<Dim>().length, wanted,
                                     kDefaultStructureFactorWork);
}

}  // namespace

StructureFactorResult analyse_structure_factor(const Frame& frame, const StructureFactorOptions& options) {
  StructureFactorResult result;
  const double r_large = frame.radii.empty() ? 1.0 : *std::max_element(frame.radii.begin(), frame.radii.end());
  result.q_max = options.q_max;
  if (result.q_max == 0.0) {
    result.q_max = kDefaultQMaxTimesRadius / r_large;
    const double affordable = frame.dimension == 2 ? affordable_q_max<2>(frame, result.q_max)
                                                   : affordable_q_max<3>(frame, result.q_max);
    if (affordable < result.q_max) {
      result.q_max_lowered_from = result.q_max;
      result.q_max = affordable;
    }
  }
  result.bin_width = options.bin_width == 0.0 ? kDefaultBinWidthTimesRadius / r_large : options.bin_width;
  result.bins = frame.dimension == 2
                    ? frame_structure_factor<2>(frame, options.species, result.q_max, result.bin_width)
                    : frame_structure_factor<3>(frame, options.species, result.q_max, result.bin_width);
  return result;
}

TableColumns structure_factor_columns() {
  const char* const wavenumber = "1/LAMMPS length (|q|)";
  const char* const normalised = "1 (normalised by 1/N)";
  return {{"q_lo", wavenumber}, {"q_hi", wavenumber},  {"q", "1/LAMMPS length (|q|, the bin's centre)"},
          {"wavevectors", "count (of q in the bin)"},   {"S_LL", normalised}, {"S_SS", normalised},
          {"S_mix", normalised},                        {"S", "1 (normalised by 1/N; S_LL + S_SS + 2 S_mix)"}};
}

std::string structure_factor_csv(const core::StructureFactor& s) {
  const TableColumns columns = structure_factor_columns();
  std::string csv = csv_header(columns);
  for (std::size_t b = 0; b < s.s_total.size(); ++b) {
    if (s.wavevectors[b] == 0) continue;
    csv += csv_row(columns, {csv_number(s.q_lo[b]), csv_number(s.q_hi[b]), csv_number(0.5 * (s.q_lo[b] + s.q_hi[b])),
                             std::to_string(s.wavevectors[b]), csv_number(s.s_ll[b]), csv_number(s.s_ss[b]),
                             csv_number(s.s_mix[b]), csv_number(s.s_total[b])});
  }
  return csv;
}

}  // namespace jamvib
