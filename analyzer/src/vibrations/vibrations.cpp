#include "jamvib/analyzer/vibrations/vibrations.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/parallel/interruption.hpp"
#include "jamvib/analyzer/vibrations/kpm.hpp"
#include "jamvib/core/contacts/rattlers.hpp"
#include "modes_work.hpp"

namespace jamvib {

namespace {

// The methods, defined once: their names for the command line and the JSON, and the
// function behind each (auto picks dense or inertia per frame).
struct MethodEntry {
  ModesMethod method;
  const char* name;
  void (*run)(modes::ModesWork&);
};
constexpr std::array<MethodEntry, 7> kMethods{{{ModesMethod::Auto, "auto", nullptr},
                                               {ModesMethod::Dense, "dense", modes::by_dense},
                                               {ModesMethod::Lowest, "lowest", modes::by_lowest},
                                               {ModesMethod::Window, "window", modes::by_window},
                                               {ModesMethod::Inertia, "inertia", modes::by_inertia},
                                               {ModesMethod::Target, "target", modes::by_target},
                                               {ModesMethod::Kpm, "kpm", modes::by_kpm}}};

const MethodEntry& entry_of(ModesMethod method) {
  for (const MethodEntry& entry : kMethods)
    if (entry.method == method) return entry;
  throw std::logic_error("a ModesMethod without an entry in kMethods");
}

// auto: the whole spectrum by LAPACK up to a size (and the memory limit), exact counts by
// inertia beyond. Returns the method and says why in the result.
ModesMethod resolve_method(const ModesOptions& options, bool add_lowest, ModesResult& result) {
  if (options.method != ModesMethod::Auto) return options.method;
  const bool fits = options.memory_limit_bytes <= 0.0 ||
                    dense_memory_bytes(result.dofs, options.settings.vectors) <= options.memory_limit_bytes;
  if (result.dofs <= options.auto_dense_dofs && fits) {
    result.method_reason = std::to_string(result.dofs) + " degrees of freedom <= " +
                           std::to_string(options.auto_dense_dofs) + ": the whole spectrum by LAPACK";
    return ModesMethod::Dense;
  }
  result.method_reason = std::to_string(result.dofs) + " degrees of freedom > " + std::to_string(options.auto_dense_dofs) +
                         ": exact DOS counts by inertia" +
                         (add_lowest ? ", and the lowest " + std::to_string(options.auto_lowest) +
                                           " modes by shift-and-invert"
                                     : std::string());
  return ModesMethod::Inertia;
}

// The α grid, in units of ω_0 = √(k̄/m_L): the same bins for every method. k̄ is the mean
// stiffness of the loaded contacts: k_n for the linear law, so that the grid is the same
// for every frame; for the Hertzian law, whose k = (3/2) k_n √(R_eff δ) grows with the
// compression, the frame's own scale. m_L is the median mass of the largest particles in
// the matrix (1 for unit masses), so that one odd mass cannot move the grid.
AlphaGrid alpha_grid(const Frame& frame, const DynamicalMatrix& dynamical, const ModesOptions& options) {
  double largest_radius = 0.0;
  for (int p : dynamical.particles()) largest_radius = std::max(largest_radius, frame.radii[p]);
  std::vector<double> large_masses;
  for (std::size_t row = 0; row < dynamical.particles().size(); ++row)
    if (frame.radii[dynamical.particles()[row]] >= largest_radius * (1.0 - 1e-9))
      large_masses.push_back(dynamical.masses()[row]);
  std::nth_element(large_masses.begin(), large_masses.begin() + large_masses.size() / 2, large_masses.end());
  const double mass_large = large_masses[large_masses.size() / 2];
  const core::ContactLaw& law = options.matrix.contacts.law;
  const double stiffness = law.kind() == core::ContactLaw::Kind::Hooke || !(dynamical.mean_stiffness() > 0.0)
                               ? law.normal_stiffness()
                               : dynamical.mean_stiffness();
  return AlphaGrid{std::sqrt(stiffness / mass_large), options.bins_per_decade};
}

// The DOS bin edges: by default the α grid's log bins over [ω_min, ω_max].
std::vector<double> dos_edges(const ModesOptions& options, const AlphaGrid& grid, double norm) {
  const double omega_max = options.omega_max > 0.0 ? options.omega_max : std::sqrt(norm);
  const double omega_min = options.omega_min > 0.0 ? options.omega_min : (options.log_bins ? 1e-3 * omega_max : 0.0);
  if (options.log_bins && !(omega_min > 0.0))
    throw OptionError("omega_min", "the lowest DOS edge", "must be > 0 for logarithmic bins");
  if (!(omega_max > omega_min))
    throw OptionError("omega_min", "the lowest DOS edge",
                      std::to_string(omega_min) + " is above the DOS's upper edge " + std::to_string(omega_max) +
                          " (sqrt(||D||_inf) unless the upper edge is given)");
  if (!(options.log_bins && options.bins == 0))
    return modes::bin_edges(options.bins > 0 ? options.bins : 40, options.log_bins, omega_min, omega_max);
  std::vector<double> edges;
  for (int k = grid.index_below(omega_min); k <= grid.index_above(omega_max); ++k) edges.push_back(grid.edge(k));
  return edges;
}

// α describes vibrations about a state the packing can stay in. A matrix with at least as
// many unstable directions (negative modes beyond the zero tolerance) as real modes in α's
// window is not near such a state: the window's spectrum is mostly missing. Its α, and
// those of the shifted windows, are not reported. (The protocol's dynamic frames, out of
// force balance by KE/PE ~ 1e-4, have at most 0.3 negative modes per mode in the window; a
// frictional pile analysed frictionless, more than 1.)
void invalidate_alpha_of_unstable_frame(ModesResult& result) {
  const std::int64_t in_window = result.alpha.modes;
  if (!result.alpha.valid || result.negative_modes <= 0 || result.negative_modes < in_window) return;
  const std::string note = "not valid: " + std::to_string(result.negative_modes) + " negative modes, at least the " +
                           std::to_string(in_window) +
                           " modes in alpha's window: the frame is not near a stable state of the frictionless "
                           "model (not at force balance, or a frictional packing held by tangential forces)";
  for (AlphaFit* fit : {&result.alpha, &result.alpha_shifted_down, &result.alpha_shifted_up}) {
    fit->valid = false;
    fit->note = note;
  }
}

// What the counts and residuals say about the packing and the solve.
void add_spectrum_warnings(const ModesOptions& options, ModesMethod method, std::size_t translations,
                           ModesResult& result) {
  if (options.matrix.remove_rattlers && result.zero_modes >= 0 && result.zero_modes != static_cast<std::int64_t>(translations))
    result.warnings.push_back(std::to_string(result.zero_modes) + " zero modes after rattler removal, expected " +
                              std::to_string(translations) +
                              " (the rigid translations no wall pins): the contact network is floppy (or, in an "
                              "open box without walls, free to rotate)");
  if (result.negative_modes > 0)
    result.warnings.push_back(std::to_string(result.negative_modes) +
                              " negative eigenvalues: the packing is not at force balance under the normal contact law (or not at an "
                              "energy minimum; a frictional packing is held by tangential forces the matrix leaves out)");
  const double tolerance =
      method == ModesMethod::Dense ? 1e3 * result.solution.error_bound : 100.0 * options.settings.tolerance;
  if (result.solution.max_relative_residual() > tolerance)
    result.warnings.push_back("largest relative residual " + std::to_string(result.solution.max_relative_residual()) +
                              " exceeds " + std::to_string(tolerance));
}

}  // namespace

ModesMethod parse_modes_method(const std::string& name) {
  for (const MethodEntry& entry : kMethods)
    if (name == entry.name) return entry.method;
  throw OptionError("method", "the method", "'" + name + "' is unknown (expected " + modes_method_list() + ")");
}

const char* method_name(ModesMethod method) { return entry_of(method).name; }

std::vector<std::string> modes_method_names() {
  std::vector<std::string> names;
  for (const MethodEntry& entry : kMethods) names.emplace_back(entry.name);
  return names;
}

std::string modes_method_list() {
  std::string list;
  for (std::size_t k = 0; k < kMethods.size(); ++k)
    list += (k == 0 ? "" : k + 1 == kMethods.size() ? " or " : ", ") + std::string(kMethods[k].name);
  return list;
}

double DosHistogram::density(std::size_t bin) const {
  const double width = edges[bin + 1] - edges[bin];
  const double count = expected.empty() ? static_cast<double>(counts[bin]) : expected[bin];
  return nonzero_modes > 0 && width > 0.0 ? count / (static_cast<double>(nonzero_modes) * width) : 0.0;
}

double participation_ratio(const std::vector<double>& vector, int dimension) {
  const std::size_t n = vector.size() / static_cast<std::size_t>(dimension);
  double second = 0.0, fourth = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double e2 = 0.0;
    for (int a = 0; a < dimension; ++a) e2 += vector[i * dimension + a] * vector[i * dimension + a];
    second += e2;
    fourth += e2 * e2;
  }
  return fourth > 0.0 ? second * second / (static_cast<double>(n) * fourth) : 0.0;
}

void check_modes_options(const ModesOptions& options) {
  // Bounds from what an answer needs: a DOS of a million bins resolves any spectrum this
  // tool can solve (at most a few million modes); counting by inertia costs one sparse
  // LDLᵀ factorisation per bin edge; the bootstrap's error settles long before 10⁵ refits.
  constexpr int kMostBins = 1000000, kMostInertiaBins = 10000, kMostBootstrap = 100000;
  if (options.bins < 0) throw OptionError("bins", "the number of DOS bins", "must be at least 1");
  if (options.bins > kMostBins)
    throw OptionError("bins", "the number of DOS bins",
                      std::to_string(options.bins) + " exceeds " + std::to_string(kMostBins) + " (the histogram alone would take " + std::to_string(options.bins / 1000 * 24) + " kB per frame)");
  if (options.bins > kMostInertiaBins &&
      (options.method == ModesMethod::Inertia || options.method == ModesMethod::Auto))
    throw OptionError("bins", "the number of DOS bins",
                      std::to_string(options.bins) + " by inertia needs one sparse LDL^T factorisation per bin edge; at "
                      "most " + std::to_string(kMostInertiaBins) + " (the dense method gives finer bins)");
  if (options.bootstrap > kMostBootstrap)
    throw OptionError("bootstrap", "the number of bootstrap replicates",
                      std::to_string(options.bootstrap) + " exceeds " + std::to_string(kMostBootstrap) + " replicates (each refits alpha; the error settles within a few hundred)");
  if (options.bins_per_decade < 1 || options.bins_per_decade > 1000)
    throw OptionError("bins_per_decade", "the alpha grid's bins per decade", "must lie in [1, 1000]");
  if (!(options.alpha_lower > 0.0 && options.alpha_upper > options.alpha_lower && std::isfinite(options.alpha_upper)))
    throw OptionError("alpha_window", "the alpha window", "needs 0 < omega_a < omega_b (in units of omega_0 = sqrt(k/m_L), k the mean contact stiffness: k_n for hooke)");
  if (options.bootstrap < 0)
    throw OptionError("bootstrap", "the number of bootstrap replicates", "must be >= 0");
  const AlphaGrid unit_grid{1.0, options.bins_per_decade};
  if (unit_grid.nearest(options.alpha_upper) <= unit_grid.nearest(options.alpha_lower))
    throw UsageError("the alpha window [" + std::to_string(options.alpha_lower) + ", " +
                     std::to_string(options.alpha_upper) + "] omega_0 holds no bin of the grid (" +
                     std::to_string(options.bins_per_decade) + " per decade): widen it");
  if ((options.method == ModesMethod::Lowest || options.method == ModesMethod::Target) && options.count < 1)
    throw OptionError("count", "the number of modes of the lowest and target methods", "must be >= 1");
  if (!(options.zero_tolerance > 0.0 && options.zero_tolerance < 1e-2))
    throw OptionError("zero_tolerance", "the zero-mode tolerance", "must lie in (0, 1e-2) (a fraction of ||D||)");
  if (options.method == ModesMethod::Target && !(options.target_omega >= 0.0 && std::isfinite(options.target_omega)))
    throw OptionError("target_omega", "the target frequency",
                      "must be a finite frequency >= 0 (omega = sqrt(lambda) cannot be negative)");
  if (options.method == ModesMethod::Window &&
      !(options.window_lower >= 0.0 && options.window_upper > options.window_lower && std::isfinite(options.window_upper)))
    throw OptionError("window", "the frequency window", "needs 0 <= omega_a < omega_b");
  if (!(options.omega_min >= 0.0) || !(options.omega_max >= 0.0) ||
      (options.omega_max > 0.0 && !(options.omega_max > options.omega_min)))
    throw OptionError("omega_range", "the DOS range", "needs 0 <= omega_min < omega_max");
  if (options.method == ModesMethod::Kpm) {
    if (!options.dos)
      throw OptionError("dos", "the kernel polynomial method", "computes a DOS and nothing else: leave the DOS on");
    check_kpm_request(options.kpm_moments, options.kpm_probes);
    if (!options.matrix.remove_rattlers)
      throw OptionError("remove_rattlers", "the kernel polynomial method",
                        "cannot count the rattlers' zero modes (a smoothed density does not separate them from the "
                        "lowest bins): remove the rattlers, or count by inertia or dense");
  }
}

AlphaFit alpha_of_modes(std::vector<double> omega, double omega_0, const ModesOptions& options) {
  std::sort(omega.begin(), omega.end());
  modes::ModeCounts counts(0.0);
  counts.set_modes(&omega, 0.0, HUGE_VAL, 0);
  const AlphaGrid grid{omega_0, options.bins_per_decade};
  const AlphaWindow window{grid.nearest(options.alpha_lower), grid.nearest(options.alpha_upper)};
  return modes::estimate_alpha(counts, grid, window, options.alpha_estimator, options.bootstrap);
}

ModesResult analyse_modes(MPI_Comm comm, const Frame& frame, const ModesOptions& options) {
  check_modes_options(options);
  ModesResult result;
  result.timestep = frame.timestep;
  result.phi = frame.packing_fraction();
  result.dimension = frame.dimension;
  result.particles = frame.size();

  const Stopwatch assembly;
  const DynamicalMatrix dynamical(comm, frame, options.matrix);
  result.seconds_assembly = assembly.seconds();
  result.rows_particle = dynamical.particles();
  result.rattlers = options.matrix.remove_rattlers ? frame.size() - dynamical.particles().size() : 0;
  result.contacts = dynamical.contacts();
  result.dofs = static_cast<std::int64_t>(dynamical.particles().size()) * frame.dimension;
  const Mat matrix = dynamical.matrix();
  if (!options.matrix_market.empty()) write_matrix_market(matrix, options.matrix_market);
  if (result.dofs == 0) {
    result.method = "none";
    result.message = "no vibrational modes: every particle is a rattler under the rattler rule (fewer than " +
                     std::to_string(core::minimum_contacts_or_default(options.matrix.minimum_contacts, frame.dimension)) +
                     " contacts, --zmin; the default d + 1 is the frictionless one): the frame is unjammed, or, if it "
                     "is a pile held by friction or by walls the analysis was not given, its particles have fewer "
                     "contacts: give the walls, or a smaller --zmin";
    return result;
  }
  const double norm = checked_matrix_norm(comm, frame, options.matrix, dynamical, "dynamical matrix's norm ||D||_inf");
  result.matrix_norm = norm;
  if (norm == 0.0) {
    result.method = "none";
    result.zero_modes = result.dofs;
    result.message = "no contact carries stiffness: all " + std::to_string(result.dofs) + " modes are zero modes";
    return result;
  }
  const double threshold = options.zero_tolerance * norm;
  result.zero_threshold = threshold;

  const bool add_lowest = options.method == ModesMethod::Auto && options.auto_lowest > 0;
  const ModesMethod method = resolve_method(options, add_lowest, result);
  result.method = method_name(method);
  if (add_lowest && method == ModesMethod::Inertia) result.method += "+lowest";

  const AlphaGrid grid = alpha_grid(frame, dynamical, options);
  result.omega_0 = grid.omega_0;
  const int octave = std::max(1, static_cast<int>(std::lround(options.bins_per_decade * std::log10(2.0))));
  const AlphaWindow window{grid.nearest(options.alpha_lower), grid.nearest(options.alpha_upper)};
  std::vector<double> edges = dos_edges(options, grid, norm);
  if (method != ModesMethod::Target && options.dos) result.dos.edges = std::move(edges);

  modes::ModesWork work{frame,  options, dynamical, result, matrix, norm, threshold, grid, window,
                        octave, add_lowest, modes::ModeCounts(threshold), {}, Stopwatch()};
  throw_if_interrupted(comm, "after the assembly of the dynamical matrix");
  entry_of(method).run(work);
  throw_if_interrupted(comm, "after the solve");
  invalidate_alpha_of_unstable_frame(result);
  add_spectrum_warnings(options, method, dynamical.translations().size(), result);
  return result;
}

}  // namespace jamvib
