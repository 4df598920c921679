#include "jamvib/analyzer/vibrations/dynamical_matrix.hpp"

#include <algorithm>
#include <cmath>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/core/contacts/rattlers.hpp"
#include "jamvib/core/geometry/geometry.hpp"
#include "jamvib/core/mechanics/hessian.hpp"

namespace jamvib {

namespace {

// What assembly learns about the network besides the matrix.
struct Assembled {
  std::vector<int> particles;
  std::vector<double> masses;
  std::size_t contacts = 0;
  double mean_stiffness = 0.0;
  std::vector<int> free_axes;
};

template <int Dim>
void assemble(MPI_Comm comm, const Frame& frame, const DynamicalMatrixOptions& options, Mat* matrix, Assembled& out) {
  const LogStageScope stage(LogStage::Assembly);
  const int n = static_cast<int>(frame.size());
  // Every rank builds the whole contact network (O(N), cheap next to the solve) and sets
  // only its own block rows.
  const ContactNetwork<Dim> network = contact_network<Dim>(frame, options.contacts, 0.0);
  const core::ContactGraph<Dim>& graph = network.pairs;
  const core::ContactLaw& law = options.contacts.law;
  out.contacts = graph.contact_count() / 2 + network.walls.contact_count();
  std::vector<char> excluded(n, 0);
  if (options.remove_rattlers)
    core::remove_rattlers(graph, excluded, core::minimum_contacts_or_default(options.minimum_contacts, Dim),
                          &network.wall_counts);
  const std::array<bool, Dim> free = core::free_translations(&network.walls, law, frame.radii, excluded);
  for (int d = 0; d < Dim; ++d)
    if (free[d]) out.free_axes.push_back(d);
  double stiffness_sum = 0.0, loaded = 0.0;
  for (int i = 0; i < n; ++i) {
    if (excluded[i]) continue;
    auto add = [&](const core::ContactResponse& response, double weight) {
      if (response.stiffness > 0.0) {
        stiffness_sum += weight * response.stiffness;
        loaded += weight;
      }
    };
    for (auto c = graph.begin(i); c != graph.end(i); ++c)  // each pair from both sides
      if (!excluded[c->neighbor]) add(law.at(c->overlap, frame.radii[i], frame.radii[c->neighbor]), 0.5);
    for (auto c = network.walls.begin(i); c != network.walls.end(i); ++c)
      add(law.at(c->overlap, frame.radii[i], core::kWallRadius), 1.0);
  }
  out.mean_stiffness = loaded > 0.0 ? stiffness_sum / loaded : 0.0;
  std::vector<int>& particles = out.particles;
  std::vector<double>& masses = out.masses;
  std::vector<int> row_of(n, -1);
  particles.clear();
  for (int i = 0; i < n; ++i)
    if (!excluded[i]) {
      row_of[i] = static_cast<int>(particles.size());
      particles.push_back(i);
    }
  masses.resize(particles.size());
  for (std::size_t row = 0; row < particles.size(); ++row) {
    const int i = particles[row];
    switch (options.masses) {
      case DynamicalMatrixOptions::Masses::Unit: masses[row] = 1.0; break;
      case DynamicalMatrixOptions::Masses::Dump: masses[row] = frame.masses[i]; break;
      case DynamicalMatrixOptions::Masses::Density:
        masses[row] = options.density * core::particle_measure<Dim>(frame.radii[i]);
        break;
    }
  }
  const PetscInt blocks = static_cast<PetscInt>(particles.size());
  PetscInt local = PETSC_DECIDE, global = blocks;
  JAMVIB_PETSC_CALL(PetscSplitOwnership(comm, &local, &global));
  PetscInt first = 0;
  MPI_Scan(&local, &first, 1, MPIU_INT, MPI_SUM, comm);
  first -= local;
  const PetscInt last = first + local;

  // Exact preallocation: distinct block columns per block row, inside and outside the
  // diagonal part.
  std::vector<PetscInt> diagonal_nnz(local, 0), off_nnz(local, 0);
  std::vector<int> columns;
  for (PetscInt row = first; row < last; ++row) {
    const int i = particles[row];
    columns.assign(1, static_cast<int>(row));
    for (auto c = graph.begin(i); c != graph.end(i); ++c)
      if (row_of[c->neighbor] >= 0) columns.push_back(row_of[c->neighbor]);
    std::sort(columns.begin(), columns.end());
    columns.erase(std::unique(columns.begin(), columns.end()), columns.end());
    for (int column : columns) (column >= first && column < last ? diagonal_nnz : off_nnz)[row - first]++;
  }
  JAMVIB_PETSC_CALL(MatCreate(comm, matrix));
  JAMVIB_PETSC_CALL(MatSetSizes(*matrix, local * Dim, local * Dim, blocks * Dim, blocks * Dim));
  JAMVIB_PETSC_CALL(MatSetType(*matrix, MATAIJ));
  JAMVIB_PETSC_CALL(MatSetBlockSize(*matrix, Dim));
  JAMVIB_PETSC_CALL(MatXAIJSetPreallocation(*matrix, Dim, diagonal_nnz.data(), off_nnz.data(), nullptr, nullptr));
  JAMVIB_PETSC_CALL(MatSetOption(*matrix, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));

  for (PetscInt row = first; row < last; ++row) {
    // M^{-1/2} H M^{-1/2}: the diagonal sum rule holds for H, before the scaling.
    core::Block<Dim> diagonal = core::row_blocks<Dim>(
        graph, &network.walls, law, frame.radii, options.stressed, excluded, particles[row],
        [&](int j, const core::Block<Dim>& block) {
          const PetscInt column = row_of[j];
          const core::Block<Dim> scaled = block / std::sqrt(masses[row] * masses[column]);
          JAMVIB_PETSC_CALL(MatSetValuesBlocked(*matrix, 1, &row, 1, &column, scaled.data(), ADD_VALUES));
        });
    diagonal /= masses[row];
    JAMVIB_PETSC_CALL(MatSetValuesBlocked(*matrix, 1, &row, 1, &row, diagonal.data(), ADD_VALUES));
  }
  JAMVIB_PETSC_CALL(MatAssemblyBegin(*matrix, MAT_FINAL_ASSEMBLY));
  JAMVIB_PETSC_CALL(MatAssemblyEnd(*matrix, MAT_FINAL_ASSEMBLY));
  JAMVIB_PETSC_CALL(MatSetOption(*matrix, MAT_SYMMETRIC, PETSC_TRUE));  // blocks D_ij = D_ji are symmetric
}

}  // namespace

DynamicalMatrix::DynamicalMatrix(MPI_Comm comm, const Frame& frame, const DynamicalMatrixOptions& options)
    : dimension_(frame.dimension) {
  if (options.masses == DynamicalMatrixOptions::Masses::Dump && frame.masses.size() != frame.size())
    throw InputError(frame.source, 0, "masses from the dump were asked for, but the frame at timestep " +
                                          std::to_string(frame.timestep) + " has no 'mass' column");
  if (options.masses == DynamicalMatrixOptions::Masses::Density && !(options.density > 0.0 && std::isfinite(options.density)))
    throw OptionError("density", "the mass density", "must be positive and finite");
  Assembled assembled;
  if (frame.dimension == 2)
    assemble<2>(comm, frame, options, matrix_.out(), assembled);
  else
    assemble<3>(comm, frame, options, matrix_.out(), assembled);
  particles_ = std::move(assembled.particles);
  masses_ = std::move(assembled.masses);
  contacts_ = assembled.contacts;
  mean_stiffness_ = assembled.mean_stiffness;
  free_axes_ = std::move(assembled.free_axes);
}

double checked_matrix_norm(MPI_Comm comm, const Frame& frame, const DynamicalMatrixOptions& options,
                           const DynamicalMatrix& matrix, const std::string& quantity) {
  PetscReal norm = 0.0;
  JAMVIB_PETSC_CALL(MatNorm(matrix.matrix(), NORM_INFINITY, &norm));
  if (!(norm <= kLargestMatrixNorm)) {
    DynamicalMatrixOptions unit = options;
    unit.contacts.law = options.contacts.law.unit();
    PetscReal unit_norm = 0.0;
    JAMVIB_PETSC_CALL(MatNorm(DynamicalMatrix(comm, frame, unit).matrix(), NORM_INFINITY, &unit_norm));
    options.contacts.refuse_overflow(frame, quantity, norm, kLargestMatrixNorm, unit_norm);
  }
  return norm;
}

const std::vector<Vec>& DynamicalMatrix::translations() const {
  if (!translations_.empty() || particles_.empty()) return translations_;
  PetscInt first = 0, last = 0;
  JAMVIB_PETSC_CALL(MatGetOwnershipRange(matrix_, &first, &last));
  double total_mass = 0.0;
  for (double m : masses_) total_mass += m;
  for (int axis : free_axes_) {
    owned_translations_.emplace_back();
    JAMVIB_PETSC_CALL(MatCreateVecs(matrix_, owned_translations_.back().out(), nullptr));
    const Vec v = owned_translations_.back();
    translations_.push_back(v);
    for (PetscInt row = first; row < last; ++row)
      if (row % dimension_ == axis)
        JAMVIB_PETSC_CALL(VecSetValue(v, row, std::sqrt(masses_[row / dimension_] / total_mass), INSERT_VALUES));
    JAMVIB_PETSC_CALL(VecAssemblyBegin(v));
    JAMVIB_PETSC_CALL(VecAssemblyEnd(v));
  }
  return translations_;
}

}  // namespace jamvib
