#include "jamvib/analyzer/mechanics/moduli.hpp"

#include <petscksp.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/parallel/petsc_handles.hpp"
#include "jamvib/analyzer/vibrations/dynamical_matrix.hpp"
#include "jamvib/core/cycle/branches.hpp"
#include "jamvib/core/mechanics/elasticity.hpp"

namespace jamvib {

const char* status_name(ModuliResult::Status status) {
  switch (status) {
    case ModuliResult::Status::Stable: return "stable";
    case ModuliResult::Status::Floppy: return "floppy";
    case ModuliResult::Status::Unstable: return "unstable";
    case ModuliResult::Status::NoNetwork: return "no_network";
  }
  return "?";
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <int Dim>
std::vector<double> flat(const core::VoigtMatrix<Dim>& matrix) {
  std::vector<double> out;
  for (int row = 0; row < core::kVoigtSize<Dim>; ++row)
    for (int column = 0; column < core::kVoigtSize<Dim>; ++column) out.push_back(matrix(row, column));
  return out;
}

template <int Dim>
ModuliResult::Isotropic isotropic(const core::VoigtMatrix<Dim>& matrix) {
  const core::IsotropicModuli m = core::isotropic_moduli<Dim>(matrix);
  return {m.bulk, m.shear, m.shear_simple, m.shear_pure};
}

// The constants that a frame without a linear response has.
template <int Dim>
void not_a_number(ModuliResult& out, ModuliResult::Status status, const std::string& reason) {
  out.status = status;
  out.reason = reason;
  const core::VoigtMatrix<Dim> nan = core::VoigtMatrix<Dim>::Constant(kNaN);
  out.nonaffine = out.total = flat<Dim>(nan);
  out.nonaffine_moduli = out.total_moduli = isotropic<Dim>(nan);
  out.smallest_eigenvalue = kNaN;
}

// The direct solver of the held (positive definite) matrix: CHOLMOD's LLᵀ on one rank when
// PETSc has it, else MUMPS.
const char* factor_package(MPI_Comm comm) {
  int ranks = 1;
  MPI_Comm_size(comm, &ranks);
  PetscBool type_found = PETSC_FALSE, solver_found = PETSC_FALSE;
  MatSolverFunction create = nullptr;
  JAMVIB_PETSC_CALL(MatSolverTypeGet(MATSOLVERCHOLMOD, MATSEQAIJ, MAT_FACTOR_CHOLESKY, &type_found, &solver_found, &create));
  return ranks == 1 && solver_found && create ? MATSOLVERCHOLMOD : MATSOLVERMUMPS;
}

template <int Dim>
ModuliResult moduli(MPI_Comm comm, const Frame& frame, const ModuliOptions& options) {
  constexpr int kVoigt = core::kVoigtSize<Dim>;
  ModuliResult out;
  out.dimension = Dim;
  out.voigt = kVoigt;
  const core::ContactLaw& law = options.contacts.law;
  const Stopwatch assembly;

  DynamicalMatrixOptions matrix_options;
  matrix_options.contacts = options.contacts;
  matrix_options.masses = DynamicalMatrixOptions::Masses::Unit;  // statics: masses play no part
  matrix_options.stressed = true;
  matrix_options.remove_rattlers = true;
  matrix_options.minimum_contacts = options.minimum_contacts;
  const DynamicalMatrix hessian(comm, frame, matrix_options);
  const Mat H = hessian.matrix();
  const int n = static_cast<int>(frame.size());
  std::vector<char> excluded(n, 1);
  for (int i : hessian.particles()) excluded[i] = 0;
  out.particles = static_cast<int>(hessian.particles().size());
  out.rattlers = n - out.particles;
  out.volume = frame.box_of_dimension<Dim>().measure();

  // The affine part, from every contact of the network (every rank sums them all: O(N)).
  const ContactNetwork<Dim> network = contact_network<Dim>(frame, options.contacts, 0.0);
  const core::ContactGraph<Dim>& graph = network.pairs;
  const core::AffineSums<Dim> sums = core::affine_sums<Dim>(graph, law, frame.radii, excluded);
  const Eigen::Matrix<double, Dim, Dim> stress = -sums.virial / out.volume;
  const core::VoigtMatrix<Dim> affine = sums.born / out.volume + core::prestress_moduli<Dim>(stress);
  out.affine = flat<Dim>(affine);
  out.affine_moduli = isotropic<Dim>(affine);
  out.pressure = -stress.trace() / Dim;
  double force_sum = 0.0, largest_imbalance = 0.0;
  std::size_t loaded = 0;
  for (int i : hessian.particles()) {
    for (auto c = graph.begin(i); c != graph.end(i); ++c)
      if (!excluded[c->neighbor] && c->overlap > 0.0 && i < c->neighbor) {
        force_sum += law.at(c->overlap, frame.radii[i], frame.radii[c->neighbor]).force;
        ++loaded;
      }
    largest_imbalance = std::max(largest_imbalance, core::net_force<Dim>(graph, law, frame.radii, excluded, i).norm());
  }
  out.contacts = loaded;
  out.force_imbalance = loaded > 0 ? largest_imbalance / (force_sum / loaded) : 0.0;
  out.matrix_norm = checked_matrix_norm(comm, frame, matrix_options, hessian, "Hessian's norm ||H||_inf");
  if (out.particles < 2 || loaded == 0 || out.matrix_norm == 0.0) {
    not_a_number<Dim>(out, ModuliResult::Status::NoNetwork,
                      "no rigid network: " + std::to_string(out.particles) + " particles with " +
                          std::to_string(loaded) + " loaded contacts remain after removing rattlers");
    out.affine = out.total;
    out.affine_moduli = out.total_moduli;
    out.seconds_assembly = assembly.seconds();
    return out;
  }

  // Ξ_J, one vector per Voigt strain, on the matrix's row layout.
  std::vector<VecHandle> strain_forces(kVoigt), held_forces(kVoigt), relaxations(kVoigt);
  PetscInt first = 0, last = 0;
  JAMVIB_PETSC_CALL(MatGetOwnershipRange(H, &first, &last));
  for (int J = 0; J < kVoigt; ++J) JAMVIB_PETSC_CALL(MatCreateVecs(H, relaxations[J].out(), strain_forces[J].out()));
  for (PetscInt block = first / Dim; block < last / Dim; ++block) {
    const core::StrainForce<Dim> xi =
        core::strain_force<Dim>(graph, law, frame.radii, excluded, hessian.particles()[block]);
    for (int J = 0; J < kVoigt; ++J)
      for (int mu = 0; mu < Dim; ++mu)
        JAMVIB_PETSC_CALL(VecSetValue(strain_forces[J], block * Dim + mu, xi(mu, J), INSERT_VALUES));
  }
  // Σ_i Ξ_i = 0 holds to rounding only: the translations are projected out, so that the
  // held solve (which sets u of the first particle to 0) answers H u = Ξ itself.
  for (int J = 0; J < kVoigt; ++J) {
    JAMVIB_PETSC_CALL(VecAssemblyBegin(strain_forces[J]));
    JAMVIB_PETSC_CALL(VecAssemblyEnd(strain_forces[J]));
    for (Vec translation : hessian.translations()) {
      PetscScalar overlap = 0.0;
      JAMVIB_PETSC_CALL(VecDot(strain_forces[J], translation, &overlap));
      JAMVIB_PETSC_CALL(VecAXPY(strain_forces[J], -overlap, translation));
    }
    JAMVIB_PETSC_CALL(VecDuplicate(strain_forces[J], held_forces[J].out()));
    JAMVIB_PETSC_CALL(VecCopy(strain_forces[J], held_forces[J]));
  }

  // The first particle held in place: its rows and columns become c I with c the mean
  // diagonal entry (a positive eigenvalue on H's own scale), its forces 0.
  MatHandle held;
  JAMVIB_PETSC_CALL(MatDuplicate(H, MAT_COPY_VALUES, held.out()));
  {
    VecHandle diagonal;
    JAMVIB_PETSC_CALL(MatCreateVecs(H, diagonal.out(), nullptr));
    JAMVIB_PETSC_CALL(MatGetDiagonal(H, diagonal));
    PetscScalar trace = 0.0;
    JAMVIB_PETSC_CALL(VecSum(diagonal, &trace));
    PetscInt size = 0;
    JAMVIB_PETSC_CALL(MatGetSize(H, &size, nullptr));
    std::vector<PetscInt> rows;
    for (PetscInt row = 0; row < Dim; ++row)
      if (row >= first && row < last) rows.push_back(row);
    JAMVIB_PETSC_CALL(MatZeroRowsColumns(held, static_cast<PetscInt>(rows.size()), rows.data(), trace / size, nullptr,
                                         nullptr));
    for (int J = 0; J < kVoigt; ++J)
      for (PetscInt row : rows) JAMVIB_PETSC_CALL(VecSetValue(held_forces[J], row, 0.0, INSERT_VALUES));
    for (int J = 0; J < kVoigt; ++J) {
      JAMVIB_PETSC_CALL(VecAssemblyBegin(held_forces[J]));
      JAMVIB_PETSC_CALL(VecAssemblyEnd(held_forces[J]));
    }
  }
  JAMVIB_PETSC_CALL(MatSetOption(held, MAT_SYMMETRIC, PETSC_TRUE));
  out.seconds_assembly = assembly.seconds();

  // Stability, by the DOS's rule on H itself: d eigenvalues (the translations) below τ ‖H‖
  // and none below −τ ‖H‖.
  const LogStageScope stage(LogStage::Moduli);
  {
    const Stopwatch check;
    const double threshold = options.zero_tolerance * out.matrix_norm;
    InertiaCounter counter(H, options.inertia);
    out.below_tolerance = counter.below(threshold);
    if (out.below_tolerance != Dim) out.negative = counter.below(-threshold);
    out.seconds_check = check.seconds();
    if (out.below_tolerance != Dim) {
      const long long zero = out.below_tolerance - out.negative - Dim;
      const std::string tolerance = std::to_string(options.zero_tolerance) + " ||H||";
      if (out.negative > 0)
        not_a_number<Dim>(out, ModuliResult::Status::Unstable,
                          std::to_string(out.negative) + " negative eigenvalues of the Hessian (below -" + tolerance +
                              ")" + (zero > 0 ? " and " + std::to_string(zero) + " zero modes beyond the translations" : "") +
                              ": not a stable energy minimum");
      else
        not_a_number<Dim>(out, ModuliResult::Status::Floppy,
                          std::to_string(zero) + " zero modes beyond the " + std::to_string(Dim) +
                              " translations (eigenvalues within " + tolerance +
                              "): the network is floppy, its shear response is not defined");
      return out;
    }
  }

  // One factorisation, d(d+1)/2 solves.
  KspHandle ksp;
  JAMVIB_PETSC_CALL(KSPCreate(comm, ksp.out()));
  JAMVIB_PETSC_CALL(KSPSetOptionsPrefix(ksp, "moduli_"));
  JAMVIB_PETSC_CALL(KSPSetOperators(ksp, held, held));
  JAMVIB_PETSC_CALL(KSPSetType(ksp, KSPPREONLY));
  PC pc = nullptr;
  JAMVIB_PETSC_CALL(KSPGetPC(ksp, &pc));
  JAMVIB_PETSC_CALL(PCSetType(pc, PCCHOLESKY));
  JAMVIB_PETSC_CALL(PCFactorSetMatSolverType(pc, factor_package(comm)));
  JAMVIB_PETSC_CALL(KSPSetFromOptions(ksp));
  {
    const Stopwatch factorisation;
    JAMVIB_PETSC_CALL(KSPSetUp(ksp));
    out.seconds_factorisation = factorisation.seconds();
  }
  MatSolverType package = nullptr;
  JAMVIB_PETSC_CALL(PCFactorGetMatSolverType(pc, &package));
  out.solver = package ? package : "";
  const Stopwatch solves;
  VecHandle residual;
  JAMVIB_PETSC_CALL(VecDuplicate(strain_forces[0], residual.out()));
  for (int J = 0; J < kVoigt; ++J) {
    JAMVIB_PETSC_CALL(KSPSolve(ksp, held_forces[J], relaxations[J]));
    KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
    JAMVIB_PETSC_CALL(KSPGetConvergedReason(ksp, &reason));
    if (reason < 0) {
      PCFailedReason pc_reason = PC_NOERROR;
      JAMVIB_PETSC_CALL(PCGetFailedReason(pc, &pc_reason));
      throw NumericalError(frame.source + ", timestep " + std::to_string(frame.timestep) +
                           ": the elastic moduli's solve with " + out.solver + " failed (KSP reason " +
                           KSPConvergedReasons[reason] + ", PC " + PCFailedReasons[pc_reason] + ")");
    }
    JAMVIB_PETSC_CALL(MatMult(H, relaxations[J], residual));
    JAMVIB_PETSC_CALL(VecAXPY(residual, -1.0, strain_forces[J]));
    PetscReal residual_norm = 0.0, force_norm = 0.0, relaxation_norm = 0.0;
    JAMVIB_PETSC_CALL(VecNorm(residual, NORM_2, &residual_norm));
    JAMVIB_PETSC_CALL(VecNorm(strain_forces[J], NORM_2, &force_norm));
    JAMVIB_PETSC_CALL(VecNorm(relaxations[J], NORM_2, &relaxation_norm));
    const double scale = out.matrix_norm * relaxation_norm + force_norm;
    out.relative_residuals.push_back(scale > 0.0 ? residual_norm / scale : 0.0);
  }
  core::VoigtMatrix<Dim> work;
  for (int I = 0; I < kVoigt; ++I)
    for (int J = 0; J < kVoigt; ++J) JAMVIB_PETSC_CALL(VecDot(strain_forces[I], relaxations[J], &work(I, J)));
  out.seconds_solves = solves.seconds();
  const double largest = work.cwiseAbs().maxCoeff();
  out.asymmetry = largest > 0.0 ? (work - work.transpose()).cwiseAbs().maxCoeff() / largest : 0.0;
  const core::VoigtMatrix<Dim> nonaffine = -0.5 * (work + work.transpose()) / out.volume;
  out.nonaffine = flat<Dim>(nonaffine);
  out.nonaffine_moduli = isotropic<Dim>(nonaffine);
  const core::VoigtMatrix<Dim> total = affine + nonaffine;
  out.total = flat<Dim>(total);
  out.total_moduli = isotropic<Dim>(total);
  const core::VoigtMatrix<Dim> symmetric = 0.5 * (total + total.transpose());
  out.smallest_eigenvalue = Eigen::SelfAdjointEigenSolver<core::VoigtMatrix<Dim>>(symmetric, Eigen::EigenvaluesOnly)
                                .eigenvalues()
                                .minCoeff();
  return out;
}

}  // namespace

void check_moduli_options(const ModuliOptions& options) {
  if (!options.contacts.walls.empty() || !options.contacts.wall_fixes.empty())
    throw UsageError("elastic moduli: walls were given, but the elastic constants are those of a periodic box under a "
                     "homogeneous strain, which a flat wall does not follow");
  if (!(options.zero_tolerance > 0.0 && options.zero_tolerance < 1.0))
    throw OptionError("zero_tolerance", "the zero-mode tolerance", "must be in (0, 1)");
}

ModuliResult elastic_moduli(MPI_Comm comm, const Frame& frame, const ModuliOptions& options) {
  check_moduli_options(options);
  require_periodic(frame, "the elastic moduli");
  return frame.dimension == 2 ? moduli<2>(comm, frame, options) : moduli<3>(comm, frame, options);
}

}  // namespace jamvib

namespace jamvib {

namespace {

// The isotropic moduli's columns of one part ("" for the total, "_affine", "_nonaffine").
std::vector<std::string> isotropic_names(int dimension, const std::string& part) {
  std::vector<std::string> names{"B" + part, "G" + part};
  if (dimension == 2) {
    names.push_back("G_xy" + part);
    names.push_back("G_pure" + part);
  }
  return names;
}

void push_isotropic(std::vector<std::string>& fields, int dimension, const ModuliResult::Isotropic& moduli) {
  fields.push_back(csv_number(moduli.bulk));
  fields.push_back(csv_number(moduli.shear));
  if (dimension == 2) {
    fields.push_back(csv_number(moduli.shear_simple));
    fields.push_back(csv_number(moduli.shear_pure));
  }
}

}  // namespace

TableColumns moduli_columns(int dimension) {
  const std::string modulus = "pressure (LAMMPS units: energy / volume, area in 2d)";
  TableColumns columns{{"step", "LAMMPS timestep"},
                       {"time", "LAMMPS time (the dump's TIME header; undefined without it)"},
                       {"phi", "1 (packing fraction)"},
                       {"status", "text: stable, floppy, unstable (then the total and nonaffine parts are nan) or "
                                  "no_network (every modulus nan)"},
                       {"particles", "count (the rigid network: rattlers removed)"},
                       {"rattlers", "count"},
                       {"contacts", "count (loaded contacts of the network)"},
                       {"pressure", "pressure of the network's contacts, the stress the constants carry (a "
                                    "rattler's contacts left out; `jamvib structure`'s pressure has every contact) "
                                    "(LAMMPS units: energy / volume, area in 2d)"}};
  for (const std::string part : {"", "_affine", "_nonaffine"})
    for (const std::string& name : isotropic_names(dimension, part)) columns.push_back({name, modulus});
  columns.push_back({"G_over_B", "1"});
  columns.push_back({"C_min_eigenvalue", modulus + "; the smallest eigenvalue of (C + C^T)/2: negative when the box is "
                                                   "unstable to some homogeneous strain (e.g. to shear)"});
  const int voigt = dimension * (dimension + 1) / 2;
  for (const std::string part : {"", "_affine", "_nonaffine"})
    for (int row = 1; row <= voigt; ++row)
      for (int column = 1; column <= voigt; ++column)
        columns.push_back({"C" + std::to_string(row) + std::to_string(column) + part, modulus});
  columns.push_back({"residual", "1 (the largest backward error ||H u - Xi|| / (||H|| ||u|| + ||Xi||) of the solves)"});
  columns.push_back({"force_imbalance", "1 (largest net force on a particle over the mean contact force)"});
  return columns;
}

std::string moduli_row(const Frame& frame, const ModuliResult& result) {
  const int dimension = result.dimension;
  std::vector<std::string> fields{std::to_string(static_cast<long long>(frame.timestep)), csv_number(frame.time),
                                  csv_number(frame.packing_fraction()), status_name(result.status),
                                  std::to_string(result.particles), std::to_string(result.rattlers),
                                  std::to_string(result.contacts), csv_number(result.pressure)};
  push_isotropic(fields, dimension, result.total_moduli);
  push_isotropic(fields, dimension, result.affine_moduli);
  push_isotropic(fields, dimension, result.nonaffine_moduli);
  fields.push_back(csv_number(result.total_moduli.shear / result.total_moduli.bulk));
  fields.push_back(csv_number(result.smallest_eigenvalue));
  for (const std::vector<double>* part : {&result.total, &result.affine, &result.nonaffine})
    for (double value : *part) fields.push_back(csv_number(value));
  const double residual = result.relative_residuals.empty()
                              ? std::nan("")
                              : *std::max_element(result.relative_residuals.begin(), result.relative_residuals.end());
  fields.push_back(csv_number(residual));
  fields.push_back(csv_number(result.force_imbalance));
  return csv_row(moduli_columns(dimension), fields);
}

nlohmann::json moduli_json(const Frame& frame, const ModuliResult& result) {
  return {{"step", frame.timestep},
          {"status", status_name(result.status)},
          {"reason", result.reason},
          {"particles", result.particles},
          {"rattlers", result.rattlers},
          {"contacts", result.contacts},
          {"relative_residuals", result.relative_residuals},
          {"asymmetry", result.asymmetry},
          {"force_imbalance", result.force_imbalance},
          {"matrix_norm", result.matrix_norm},
          {"eigenvalues_below_tolerance", result.below_tolerance},
          {"negative_eigenvalues", result.negative},
          {"solver", result.solver},
          {"seconds",
           {{"assembly", result.seconds_assembly},
            {"stability_check", result.seconds_check},
            {"factorisation", result.seconds_factorisation},
            {"solves", result.seconds_solves}}}};
}

}  // namespace jamvib

namespace jamvib {

ModuliScaling fit_moduli_scaling(const std::string& moduli_csv, double phi_jamming, double phi_unjamming) {
  const CsvTable table = read_csv(moduli_csv,
                                  {{"step", CsvField::Integer}, {"phi"}, {"status", CsvField::Text}, {"B"}, {"G"}},
                                  "a `jamvib moduli` table");
  const std::size_t densest = core::densest_frame(table.size(), [&](std::size_t k) { return table.finite(k, "phi"); });
  std::vector<double> dphi[2], bulk[2], shear[2];
  std::vector<long long> steps[2];
  for (std::size_t row = 0; row < table.size(); ++row) {
    if (table.text(row, "status") != status_name(ModuliResult::Status::Stable)) continue;
    const int branch = core::branch_of(row, densest) == core::Branch::Compression ? 0 : 1;
    const double distance = table.finite(row, "phi") - (branch == 0 ? phi_jamming : phi_unjamming);
    if (!(distance > 0.0)) continue;
    dphi[branch].push_back(distance);
    bulk[branch].push_back(table.number(row, "B"));
    shear[branch].push_back(table.number(row, "G"));
    steps[branch].push_back(table.integer(row, "step"));
  }
  ModuliScaling scaling;
  scaling.bulk_compression = fit_power_law(dphi[0], bulk[0]);
  scaling.shear_compression = fit_power_law(dphi[0], shear[0]);
  scaling.bulk_decompression = fit_power_law(dphi[1], bulk[1]);
  scaling.shear_decompression = fit_power_law(dphi[1], shear[1]);
  for (int branch = 0; branch < 2; ++branch) {
    scaling.steps[branch] = steps[branch];
    scaling.dphi[branch] = dphi[branch];
  }
  return scaling;
}

PowerLawFit fit_power_law(const std::vector<double>& dphi, const std::vector<double>& values) {
  PowerLawFit fit;
  std::vector<double> x, y;
  for (std::size_t k = 0; k < dphi.size() && k < values.size(); ++k) {
    if (!(dphi[k] > 0.0 && std::isfinite(dphi[k]) && std::isfinite(values[k]))) continue;
    if (!(values[k] > 0.0)) {
      ++fit.left_out;
      continue;
    }
    x.push_back(std::log(dphi[k]));
    y.push_back(std::log(values[k]));
  }
  fit.points = static_cast<int>(x.size());
  if (fit.points < 3) return fit;
  const double n = fit.points;
  double mean_x = 0.0, mean_y = 0.0;
  for (int k = 0; k < fit.points; ++k) {
    mean_x += x[k] / n;
    mean_y += y[k] / n;
  }
  double sxx = 0.0, sxy = 0.0;
  for (int k = 0; k < fit.points; ++k) {
    sxx += (x[k] - mean_x) * (x[k] - mean_x);
    sxy += (x[k] - mean_x) * (y[k] - mean_y);
  }
  if (!(sxx > 0.0)) return fit;
  fit.exponent = sxy / sxx;
  double squares = 0.0;
  for (int k = 0; k < fit.points; ++k) {
    const double r = y[k] - mean_y - fit.exponent * (x[k] - mean_x);
    squares += r * r;
  }
  fit.exponent_error = std::sqrt(squares / (n - 2.0) / sxx);
  fit.amplitude = std::exp(mean_y - fit.exponent * mean_x);
  fit.dphi_min = std::exp(*std::min_element(x.begin(), x.end()));
  fit.dphi_max = std::exp(*std::max_element(x.begin(), x.end()));
  fit.valid = true;
  return fit;
}

ModuliExponents literature_exponents(double force_exponent) { return {force_exponent - 1.0, force_exponent - 0.5}; }

nlohmann::json moduli_scaling_json(const ModuliScaling& scaling, double force_exponent, double phi_jamming,
                                   double phi_unjamming) {
  const auto number = [](bool valid, double value) {
    return valid && std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
  };
  const auto fit_json = [&](const PowerLawFit& fit) {
    return nlohmann::json{{"exponent", number(fit.valid, fit.exponent)},
                          {"exponent_error", number(fit.valid, fit.exponent_error)},
                          {"amplitude", number(fit.valid, fit.amplitude)},
                          {"frames", fit.points},
                          {"frames_left_out_nonpositive", fit.left_out},
                          {"dphi_range", {number(fit.valid, fit.dphi_min), number(fit.valid, fit.dphi_max)}}};
  };
  const ModuliExponents literature = literature_exponents(force_exponent);
  return {{"phi_J", number(true, phi_jamming)},
          {"phi_uJ", number(true, phi_unjamming)},
          {"compression",
           {{"B", fit_json(scaling.bulk_compression)},
            {"G", fit_json(scaling.shear_compression)},
            {"steps", scaling.steps[0]},
            {"dphi", scaling.dphi[0]}}},
          {"decompression",
           {{"B", fit_json(scaling.bulk_decompression)},
            {"G", fit_json(scaling.shear_decompression)},
            {"steps", scaling.steps[1]},
            {"dphi", scaling.dphi[1]}}},
          {"literature",
           {{"B_exponent", literature.bulk},
            {"G_exponent", literature.shear},
            {"source", "[OSLN], [vH10]: contact force ~ overlap^a gives B ~ dphi^(a-1), G ~ dphi^(a-1/2)"}}}};
}

}  // namespace jamvib
