#include "jamvib/analyzer/structure.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/core/contact_law.hpp"
#include "jamvib/core/contact_search.hpp"
#include "jamvib/core/species.hpp"

namespace jamvib {

namespace {

// Full precision; NaN prints as "nan".
std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}
std::string optional_number(double value) {  // empty when undefined (NaN)
  return std::isnan(value) ? std::string() : number_text(value);
}
// Empty when undefined: no velocities, or no elastic energy to compare with.
std::string ratio_text(double kinetic, double elastic) {
  return std::isfinite(kinetic) && elastic > 0.0 ? optional_number(kinetic / elastic) : std::string();
}

template <int Dim>
StructureResult analyse(const Frame& frame, const StructureOptions& options, StructurePerAtom* per_atom) {
  const int n = static_cast<int>(frame.size());
  const core::Box<Dim> box = frame.box_of_dimension<Dim>();
  const std::vector<core::Vector<Dim>> positions = frame.positions_of_dimension<Dim>();
  std::vector<int> species(n);
  for (int i = 0; i < n; ++i) species[i] = core::species_of(frame.types[i], options.large_types, options.small_types);

  core::ContactGraph<Dim> graph;
  try {
    core::find_contacts(positions, frame.radii, box, options.contact_skin, graph);
  } catch (const std::invalid_argument& error) {
    throw InputError(frame.source, 0, std::string("timestep ") + std::to_string(frame.timestep) + ": " + error.what());
  }
  const std::vector<char> rattler =
      core::rattler_mask(graph, options.minimum_contacts > 0 ? options.minimum_contacts : Dim + 1);

  core::ContactOrderKernel<Dim> kernel(options.degree);
  core::ContactTotals totals;
  const core::HookeLaw law{options.stiffness};
  // The graph holds each contact from both sides: virial = 2 Σ_contacts f r, energy = Σ_contacts U.
  double virial = 0.0, energy = 0.0;
  if (per_atom) *per_atom = StructurePerAtom{};
  for (int i = 0; i < n; ++i) {
    const core::ParticleOrder order = kernel.particle(graph, species, i);
    totals.add_particle(species[i], order, rattler[i] != 0, core::live_contacts(graph, rattler, i));
    for (auto c = graph.begin(i); c != graph.end(i); ++c) {
      const core::ContactResponse response = law.at(c->overlap, frame.radii[i], frame.radii[c->neighbor]);
      virial += response.force * c->distance;
      energy += 0.5 * response.energy;
    }
    if (per_atom) {
      per_atom->order.push_back(order.all);
      per_atom->contacts.push_back(order.contacts);
      per_atom->order_same.push_back(order.same);
      per_atom->order_other.push_back(order.other);
      per_atom->rattler.push_back(rattler[i] ? 1.0 : 0.0);
    }
  }
  StructureResult result;
  result.timestep = frame.timestep;
  result.time = frame.time;
  result.dimension = Dim;
  result.particles = frame.size();
  result.phi = frame.packing_fraction();
  result.summary = core::summarize(totals);
  result.isostatic_excess = result.summary.z_rigid - 2.0 * Dim;
  result.pressure = 0.5 * virial / (Dim * box.measure());
  result.energy = n > 0 ? energy / n : 0.0;
  result.kinetic_energy = std::nan("");
  if (!frame.velocities.empty() && frame.masses.size() == frame.size()) {
    double kinetic = 0.0;
    for (std::size_t i = 0; i < frame.size(); ++i)
      for (int d = 0; d < Dim; ++d) kinetic += 0.5 * frame.masses[i] * frame.velocities[i][d] * frame.velocities[i][d];
    result.kinetic_energy = n > 0 ? kinetic / n : 0.0;
  }
  return result;
}

}  // namespace

StructureResult analyse_structure(const Frame& frame, const StructureOptions& options, StructurePerAtom* per_atom) {
  if (options.degree < 1 || options.degree > 32)
    throw OptionError("degree", "the degree L of the orientational order Q_L",
                      "must be in 1..32, got " + std::to_string(options.degree));
  if (options.minimum_contacts < 0)
    throw OptionError("minimum_contacts", "the rattler threshold (fewest contacts of a rigid particle)",
                      "must be >= 0, got " + std::to_string(options.minimum_contacts));
  if (!(options.stiffness > 0.0))
    throw OptionError("stiffness", "the normal stiffness k_n",
                      "must be positive, got " + number_text(options.stiffness));
  return frame.dimension == 2 ? analyse<2>(frame, options, per_atom) : analyse<3>(frame, options, per_atom);
}

std::string structure_csv(const std::vector<StructureResult>& rows) {
  std::string csv =
      "step,time,phi,phi_hat,branch,n_L,n_S,Z,Z_L,Z_S,rigid_L,rigid_S,Z_rigid,Z_minus_Ziso,Q6,Q6_LL,Q6_SS,Q6_LS,Q6_SL,"
      "contacts,pressure,energy,kinetic_energy,ke_pe\n";
  std::size_t densest = 0;
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (rows[k].phi > rows[densest].phi) densest = k;
  const double phi_max = rows.empty() ? 0.0 : rows[densest].phi;
  char line[1024];
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const StructureResult& r = rows[k];
    const bool compression = k <= densest;
    const core::ContactSummary& s = r.summary;
    std::snprintf(line, sizeof line,
                  "%lld,%s,%.17g,%.17g,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
                  "%.17g,%.17g,%.17g,%.17g,%s,%s\n",
                  static_cast<long long>(r.timestep), optional_number(r.time).c_str(), r.phi, compression ? r.phi - phi_max : phi_max - r.phi,
                  compression ? "compression" : "decompression", s.n_large, s.n_small, s.z_mean, s.z_large, s.z_small,
                  s.rigid_large, s.rigid_small, s.z_rigid, r.isostatic_excess, s.q, s.q_ll, s.q_ss, s.q_ls, s.q_sl,
                  s.contacts, r.pressure, r.energy, optional_number(r.kinetic_energy).c_str(),
                  ratio_text(r.kinetic_energy, r.energy).c_str());
    csv += line;
  }
  return csv;
}

}  // namespace jamvib
