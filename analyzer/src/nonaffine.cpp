#include "jamvib/analyzer/nonaffine.hpp"

#include <algorithm>
#include <unordered_map>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/core/contact_order.hpp"
#include "jamvib/core/contact_search.hpp"
#include "jamvib/core/nonaffine.hpp"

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
  // Ω as a contact search with scaled radii: a cutoff C is a contact of radius C/2 discs;
  // F (r_i + r_j) one of radius F r_i discs.
  std::vector<double> reach(n);
  for (int i = 0; i < n; ++i) {
    const double r = frame.radii[i];
    reach[i] = options.region == NonaffineOptions::Region::Cutoff ? 0.5 * options.value
               : options.region == NonaffineOptions::Region::Radius ? options.value * r
                                                                    : r;
  }
  core::ContactGraph<Dim> neighbours;
  try {
    core::find_contacts(options.neighbors_in_reference ? x0 : x, reach, options.neighbors_in_reference ? then : now, 0.0,
                        neighbours);
  } catch (const std::invalid_argument& error) {
    throw InputError(frame.source, 0, error.what());
  }
  NonaffineResult result;
  result.timestep = frame.timestep;
  result.chi.assign(n, 0.0);
  core::NonaffineFitter<Dim> fitter;
  const int minimum = options.minimum_neighbors > 0 ? options.minimum_neighbors : Dim;
  long valid = 0;
  for (int i = 0; i < n; ++i) {
    fitter.clear();
    for (auto c = neighbours.begin(i); c != neighbours.end(i); ++c) {
      const int j = c->neighbor;
      fitter.add(then.minimum_image(x0[j] - x0[i]), now.minimum_image(x[j] - x[i]));
    }
    const core::NonaffineFit<Dim> fit = fitter.fit();
    if (!fit.valid || fit.neighbors < minimum) {
      ++result.invalid;
      continue;
    }
    const double chi = options.normalize ? fit.chi / fit.neighbors : fit.chi;
    result.chi[i] = chi;
    result.total += chi;
    const int species = core::species_of(frame.types[i], options.large_types, options.small_types);
    if (species == core::kLarge)
      result.large += chi;
    else if (species == core::kSmall)
      result.small += chi;
    ++valid;
  }
  result.mean = valid > 0 ? result.total / valid : 0.0;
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
  if (!(options.value > 0.0)) throw UsageError("the neighbourhood size must be positive");
  return frame.dimension == 2 ? analyse<2>(reference, frame, options) : analyse<3>(reference, frame, options);
}

}  // namespace jamvib
