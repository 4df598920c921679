#include "jamvib/analyzer/structure.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/core/species.hpp"
#include "jamvib/core/stress.hpp"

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

// LAMMPS's order of symmetric tensor components: xx yy zz xy xz yz.
constexpr int kTensorRow[6] = {0, 1, 2, 0, 0, 1}, kTensorColumn[6] = {0, 1, 2, 1, 2, 2};

template <int Dim>
std::array<double, 6> lammps_components(const Eigen::Matrix<double, Dim, Dim>& tensor, double scale) {
  std::array<double, 6> out{};
  for (int c = 0; c < 6; ++c)
    if (kTensorRow[c] < Dim && kTensorColumn[c] < Dim) out[c] = scale * tensor(kTensorRow[c], kTensorColumn[c]);
  return out;
}

template <int Dim>
StructureResult analyse(const Frame& frame, const StructureOptions& options, StructurePerAtom* per_atom) {
  const int n = static_cast<int>(frame.size());
  std::vector<int> species(n);
  for (int i = 0; i < n; ++i) species[i] = core::species_of(frame.types[i], options.large_types, options.small_types);

  const ContactNetwork<Dim> network = contact_network<Dim>(frame, options.contacts, options.contact_skin);
  const core::ContactGraph<Dim>& graph = network.pairs;
  const std::vector<char> rattler =
      core::rattler_mask(graph, options.minimum_contacts > 0 ? options.minimum_contacts : Dim + 1, &network.wall_counts);

  core::ContactOrderKernel<Dim> kernel(options.degree);
  core::ContactTotals totals;
  const core::ContactLaw& law = options.contacts.law;
  Eigen::Matrix<double, Dim, Dim> virial = Eigen::Matrix<double, Dim, Dim>::Zero();
  double energy = 0.0;
  if (per_atom) *per_atom = StructurePerAtom{};
  for (int i = 0; i < n; ++i) {
    const core::ParticleOrder order = kernel.particle(graph, species, i);
    const int walls = network.wall_counts[i];
    totals.add_particle(species[i], order, rattler[i] != 0, core::live_contacts(graph, rattler, i), walls);
    const core::ParticleMechanics<Dim> mechanics = core::particle_mechanics(graph, &network.walls, law, frame.radii, i);
    virial += mechanics.virial;
    energy += mechanics.energy;
    if (per_atom) {
      per_atom->order.push_back(order.all);
      per_atom->contacts.push_back(order.contacts + walls);
      per_atom->order_same.push_back(order.same);
      per_atom->order_other.push_back(order.other);
      per_atom->rattler.push_back(rattler[i] ? 1.0 : 0.0);
      per_atom->stress.push_back(lammps_components<Dim>(mechanics.virial, -1.0));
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
  const double volume = frame.box_of_dimension<Dim>().measure();
  result.pressure_tensor = lammps_components<Dim>(virial, 1.0 / volume);
  result.pressure = virial.trace() / (Dim * volume);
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
  return frame.dimension == 2 ? analyse<2>(frame, options, per_atom) : analyse<3>(frame, options, per_atom);
}

// The tensor components of a d-dimensional frame, in LAMMPS's order: xx yy xy in 2d.
static std::vector<int> tensor_components(int dimension) {
  return dimension == 2 ? std::vector<int>{0, 1, 3} : std::vector<int>{0, 1, 2, 3, 4, 5};
}
static const char* const kComponentNames[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};

std::string structure_csv(const std::vector<StructureResult>& rows) {
  const std::vector<int> components = tensor_components(rows.empty() ? 2 : rows.front().dimension);
  std::string csv =
      "step,time,phi,phi_hat,branch,n_L,n_S,Z,Z_L,Z_S,rigid_L,rigid_S,Z_rigid,Z_minus_Ziso,Q6,Q6_LL,Q6_SS,Q6_LS,Q6_SL,"
      "contacts,wall_contacts,pressure,";
  for (int c : components) csv += std::string("p") + kComponentNames[c] + ",";
  csv += "energy,kinetic_energy,ke_pe\n";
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
                  "%.17g,%.17g,%.17g,%.17g,",
                  static_cast<long long>(r.timestep), optional_number(r.time).c_str(), r.phi, compression ? r.phi - phi_max : phi_max - r.phi,
                  compression ? "compression" : "decompression", s.n_large, s.n_small, s.z_mean, s.z_large, s.z_small,
                  s.rigid_large, s.rigid_small, s.z_rigid, r.isostatic_excess, s.q, s.q_ll, s.q_ss, s.q_ls, s.q_sl,
                  s.contacts, s.wall_contacts, r.pressure);
    csv += line;
    for (int c : components) csv += number_text(r.pressure_tensor[c]) + ",";
    std::snprintf(line, sizeof line, "%.17g,%s,%s\n", r.energy, optional_number(r.kinetic_energy).c_str(),
                  ratio_text(r.kinetic_energy, r.energy).c_str());
    csv += line;
  }
  return csv;
}

std::string structure_per_atom_csv(const Frame& frame, const StructurePerAtom& per_atom) {
  const std::vector<int> components = tensor_components(frame.dimension);
  std::string table = "id,type,Z,Q,rattler";
  for (int c : components) table += std::string(",s") + kComponentNames[c];
  table += "\n";
  char line[256];
  for (std::size_t i = 0; i < frame.size(); ++i) {
    std::snprintf(line, sizeof line, "%lld,%d,%.17g,%.17g,%.17g", static_cast<long long>(frame.ids[i]), frame.types[i],
                  per_atom.contacts[i], per_atom.order[i], per_atom.rattler[i]);
    table += line;
    for (int c : components) table += "," + number_text(per_atom.stress[i][c]);
    table += "\n";
  }
  return table;
}

}  // namespace jamvib
