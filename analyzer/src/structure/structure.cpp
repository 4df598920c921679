#include "jamvib/analyzer/structure/structure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/io/tables.hpp"
#include "jamvib/core/cycle/branches.hpp"
#include "jamvib/core/geometry/species.hpp"
#include "jamvib/core/mechanics/stress.hpp"

namespace jamvib {

namespace {

// nan when undefined: no velocities, or no elastic energy to compare with.
double kinetic_over_elastic(double kinetic, double elastic) {
  return std::isfinite(kinetic) && elastic > 0.0 ? kinetic / elastic : std::nan("");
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
  for (int i = 0; i < n; ++i) species[i] = options.species.of(frame.types[i]);

  const ContactNetwork<Dim> network = contact_network<Dim>(frame, options.contacts, options.contact_skin);
  const core::ContactGraph<Dim>& graph = network.pairs;
  const std::vector<char> rattler =
      core::rattler_mask(graph, core::minimum_contacts_or_default(options.minimum_contacts, Dim), &network.wall_counts);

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
  // Isostatic: as many constraints as degrees of freedom, N_pairs + N_walls = d N. A pair
  // is two particles' contact and a wall contact one's, so ⟨Z⟩ = (2 N_pairs + N_walls)/N
  // needs the wall contacts once more: ⟨Z⟩ + N_walls/N = 2d.
  const double rigid_walls = totals.nonrattler_all > 0 ? totals.nonrattler_walls / totals.nonrattler_all : 0.0;
  result.isostatic_excess = result.summary.z_rigid + rigid_walls - 2.0 * Dim;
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
  StructureResult result =
      frame.dimension == 2 ? analyse<2>(frame, options, per_atom) : analyse<3>(frame, options, per_atom);
  // The contact sums are linear in k_n: one that overflowed is refused with the k_n the frame
  // holds, found from the same frame under the unit law. The sums are the virial (the
  // pressure tensor times the volume) and the energy (per particle times N).
  double volume = 1.0;
  for (int d = 0; d < frame.dimension; ++d) volume *= frame.box.length[d];
  if (!(volume > 0.0) || !std::isfinite(volume)) volume = 1.0;  // the sums' scale only bounds the message's k_n
  const auto largest_contact_sum = [&](const StructureResult& r) {
    double largest = 0.0;
    for (double value : {r.pressure_tensor[0], r.pressure_tensor[1], r.pressure_tensor[2], r.pressure_tensor[3],
                         r.pressure_tensor[4], r.pressure_tensor[5], frame.dimension * r.pressure})
      largest = std::isnan(value) ? value : std::max(largest, std::abs(value) * volume);
    const double energy = r.energy * static_cast<double>(r.particles);
    return std::isnan(energy) ? energy : std::max(largest, std::abs(energy));
  };
  const double largest = largest_contact_sum(result);
  if (!std::isfinite(largest)) {
    StructureOptions unit = options;
    unit.contacts.law = options.contacts.law.unit();
    const double unit_largest = largest_contact_sum(frame.dimension == 2 ? analyse<2>(frame, unit, nullptr)
                                                                         : analyse<3>(frame, unit, nullptr));
    options.contacts.refuse_overflow(frame, "virial or elastic energy summed over the contacts", largest,
                                     std::numeric_limits<double>::max(), unit_largest);
  }
  if (!std::isnan(result.kinetic_energy) && !std::isfinite(result.kinetic_energy))
    throw NumericalError(frame.source + ", timestep " + std::to_string(frame.timestep) +
                         ": the kinetic energy overflows double precision (the dump's masses and velocities)");
  return result;
}

// The tensor components of a d-dimensional frame, in LAMMPS's order: xx yy xy in 2d.
static std::vector<int> tensor_components(int dimension) {
  return dimension == 2 ? std::vector<int>{0, 1, 3} : std::vector<int>{0, 1, 2, 3, 4, 5};
}
static const char* const kComponentNames[6] = {"xx", "yy", "zz", "xy", "xz", "yz"};

TableColumns structure_columns(int dimension) {
  const std::string per_particle = "contacts per particle";
  TableColumns columns{{"step", "LAMMPS timestep"},
                       {"time", "LAMMPS time (the dump's TIME header; undefined without it)"},
                       {"phi", "1 (packing fraction)"},
                       {"phi_hat", "1 (φ − φ_max on compression, φ_max − φ on decompression)"},
                       {"branch", "text: compression or decompression"},
                       {"n_L", "1 (fraction of the species' particles with a contact)"},
                       {"n_S", "1 (fraction of the species' particles with a contact)"},
                       {"Z", per_particle},
                       {"Z_L", per_particle},
                       {"Z_S", per_particle},
                       {"rigid_L", "1 (fraction of the species' particles that are not rattlers)"},
                       {"rigid_S", "1 (fraction of the species' particles that are not rattlers)"},
                       {"Z_rigid", "contacts per non-rattler particle"},
                       {"Z_minus_Ziso", per_particle},
                       {"Q6", "1"},
                       {"Q6_LL", "1"},
                       {"Q6_SS", "1"},
                       {"Q6_LS", "1"},
                       {"Q6_SL", "1"},
                       {"contacts", "count"},
                       {"wall_contacts", "count"},
                       {"pressure", "pressure (LAMMPS units)"}};
  for (int c : tensor_components(dimension))
    columns.push_back({std::string("p") + kComponentNames[c], "pressure (LAMMPS units)"});
  columns.push_back({"energy", "LAMMPS energy per particle (elastic)"});
  columns.push_back({"kinetic_energy", "LAMMPS energy per particle (undefined without velocities and masses)"});
  columns.push_back({"ke_pe", "1 (kinetic over elastic energy)"});
  return columns;
}

std::string structure_csv(const std::vector<StructureResult>& rows) {
  const int dimension = rows.empty() ? 2 : rows.front().dimension;
  const TableColumns columns = structure_columns(dimension);
  std::string csv = csv_header(columns);
  const std::size_t densest = core::densest_frame(rows.size(), [&](std::size_t k) { return rows[k].phi; });
  const double phi_max = rows.empty() ? 0.0 : rows[densest].phi;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const StructureResult& r = rows[k];
    const core::Branch branch = core::branch_of(k, densest);
    const bool compression = branch == core::Branch::Compression;
    const core::ContactSummary& s = r.summary;
    std::vector<std::string> fields{std::to_string(static_cast<long long>(r.timestep)), csv_number(r.time),
                                    csv_number(r.phi), csv_number(compression ? r.phi - phi_max : phi_max - r.phi),
                                    core::branch_name(branch)};
    for (double value : {s.n_large, s.n_small, s.z_mean, s.z_large, s.z_small, s.rigid_large, s.rigid_small, s.z_rigid,
                         r.isostatic_excess, s.q, s.q_ll, s.q_ss, s.q_ls, s.q_sl, s.contacts, s.wall_contacts, r.pressure})
      fields.push_back(csv_number(value));
    for (int c : tensor_components(dimension)) fields.push_back(csv_number(r.pressure_tensor[c]));
    for (double value : {r.energy, r.kinetic_energy, kinetic_over_elastic(r.kinetic_energy, r.energy)})
      fields.push_back(csv_number(value));
    csv += csv_row(columns, fields);
  }
  return csv;
}

TableColumns structure_dump_layout(int dimension, int degree) {
  const std::string order = "Q" + std::to_string(degree);
  TableColumns columns{{"Coordination", "contacts (walls included)"},
                       {"rattler", "flag: 1 for a rattler, else 0"},
                       {order, "1"},
                       {order + "_same", "1 (over the contacts with the particle's own species)"},
                       {order + "_other", "1 (over the contacts with the other species)"}};
  for (int c : tensor_components(dimension))
    columns.push_back({"c_stress[" + std::to_string(c + 1) + "]",
                       std::string("pressure*volume (LAMMPS's compute stress/atom units), ") + kComponentNames[c]});
  return columns;
}

std::vector<DumpColumn> structure_dump_columns(const Frame& frame, const StructurePerAtom& per_atom, int degree) {
  const TableColumns layout = structure_dump_layout(frame.dimension, degree);
  std::vector<DumpColumn> columns{{layout[0].name, per_atom.contacts},
                                  {layout[1].name, per_atom.rattler},
                                  {layout[2].name, per_atom.order},
                                  {layout[3].name, per_atom.order_same},
                                  {layout[4].name, per_atom.order_other}};
  std::size_t next = columns.size();
  for (int c : tensor_components(frame.dimension)) {
    DumpColumn column{layout[next++].name, {}};
    column.values.reserve(per_atom.stress.size());
    for (const auto& stress : per_atom.stress) column.values.push_back(stress[c]);
    columns.push_back(std::move(column));
  }
  return columns;
}

}  // namespace jamvib
