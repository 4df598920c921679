#include "jamvib/analyzer/structure/nonaffine.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <unordered_map>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/core/contacts/contact_search.hpp"
#include "jamvib/core/nonaffine/nonaffine.hpp"
#include "jamvib/core/geometry/species.hpp"

namespace jamvib {

namespace {

template <int Dim>
NonaffineResult analyse(const Frame& reference, const Frame& frame, const NonaffineOptions& options) {
  const int n = static_cast<int>(frame.size());
  std::unordered_map<std::int64_t, int> in_reference;
  for (int k = 0; k < static_cast<int>(reference.size()); ++k) in_reference[reference.ids[k]] = k;
  std::vector<int> partner(n);
  for (int i = 0; i < n; ++i) {
    auto found = in_reference.find(frame.ids[i]);
    if (found == in_reference.end())
      throw InputError(frame.source, 0, "atom id " + std::to_string(frame.ids[i]) + " is absent from the reference frame");
    partner[i] = found->second;
  }
  const core::Box<Dim> now = frame.box_of_dimension<Dim>(), then = reference.box_of_dimension<Dim>();
  const std::vector<core::Vector<Dim>> x = frame.positions_of_dimension<Dim>(), in_reference_order =
                                                                                  reference.positions_of_dimension<Dim>();
  std::vector<core::Vector<Dim>> x0(n);
  for (int i = 0; i < n; ++i) x0[i] = in_reference_order[partner[i]];
  NonaffineResult result;
  result.timestep = frame.timestep;
  result.chi.assign(n, 0.0);
  if (n == 0) return result;
  const core::NeighbourRule& rule = options.neighbourhood;
  const std::vector<core::Vector<Dim>>& searched = options.neighbors_in_reference ? x0 : x;
  const core::Box<Dim>& searched_box = options.neighbors_in_reference ? then : now;
  const auto radius_range = std::minmax_element(frame.radii.begin(), frame.radii.end());
  // Ω of equal discs of radius r is the contacts of discs of radius reach(r)/2: the search
  // and its density guard are a contact search's at that scale.
  const core::CellList<Dim> cells = [&] {
    try {
      return core::pair_search_cells(searched, searched_box, rule.reach(*radius_range.second),
                                     0.5 * rule.reach(*radius_range.first));
    } catch (const std::invalid_argument& error) {
      throw InputError(frame.source, 0, error.what());
    }
  }();
  core::NonaffineFitter<Dim> fitter;
  core::NonaffineTotals totals;
  const int minimum = core::minimum_neighbours_or_default(options.minimum_neighbors, Dim);
  for (int i = 0; i < n; ++i) {
    fitter.clear();
    cells.for_each_near(i, [&](std::size_t j, const core::Vector<Dim>& separation) {
      if (!rule.is_neighbour(separation.squaredNorm(), frame.radii[i], frame.radii[j])) return;
      fitter.add(then.minimum_image(x0[j] - x0[i]), now.minimum_image(x[j] - x[i]));
    });
    const core::NonaffineFit<Dim> fit = fitter.fit();
    if (!fit.valid || fit.neighbors < minimum) {
      totals.add_invalid();
      continue;
    }
    const double chi = fit.reported_chi(options.normalize);
    result.chi[i] = chi;
    totals.add_valid(options.species.of(frame.types[i]), chi);
  }
  result.total = totals.chi;
  result.large = totals.chi_species[core::kLarge];
  result.small = totals.chi_species[core::kSmall];
  result.mean = totals.mean();
  result.invalid = static_cast<long>(totals.invalid);
  return result;
}

}  // namespace

NonaffineResult analyse_nonaffine(const Frame& reference, const Frame& frame, const NonaffineOptions& options) {
  if (reference.size() != frame.size())
    throw InputError(frame.source, 0, "frame has " + std::to_string(frame.size()) + " atoms, the reference " +
                                          std::to_string(reference.size()));
  if (reference.dimension != frame.dimension)
    throw InputError(frame.source, 0, "frame is " + std::to_string(frame.dimension) + "d, the reference " +
                                          std::to_string(reference.dimension) + "d");
  if (!(options.neighbourhood.value > 0.0)) {
    char message[160];
    std::snprintf(message, sizeof message,
                  "the neighbourhood size (the cutoff C, or F of F (r_i + r_j)) must be positive, got %.17g",
                  options.neighbourhood.value);
    throw UsageError(message);
  }
  return frame.dimension == 2 ? analyse<2>(reference, frame, options) : analyse<3>(reference, frame, options);
}

}  // namespace jamvib
