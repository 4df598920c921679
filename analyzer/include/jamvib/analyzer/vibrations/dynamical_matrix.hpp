#pragma once
// The sparse dynamical matrix of a frame in PETSc (AIJ with block size d, preallocated
// exactly, block rows distributed over the ranks of the communicator), from the contact
// graph of the core kernels (core/hessian.hpp) under the contact law and with the walls of
// a ContactModel. Unit masses are [PGS]'s choice; with real masses the matrix is
// M^{-1/2} H M^{-1/2}, whose eigenvalues are ω².

#include <petscmat.h>

#include <string>
#include <vector>

#include "jamvib/analyzer/structure/contact_network.hpp"
#include "jamvib/analyzer/io/frames.hpp"
#include "jamvib/analyzer/parallel/petsc_handles.hpp"

namespace jamvib {

struct DynamicalMatrixOptions {
  enum class Masses { Unit, Dump, Density };
  ContactModel contacts;        // the law and the walls
  Masses masses = Masses::Unit;  // Dump: the dump's mass column; Density: ρ × disc area (sphere volume in 3d)
  double density = 1.0;
  bool stressed = true;         // keep the (f/r)(I − n n) term
  bool remove_rattlers = true;  // drop rattlers (their zero modes) before assembly
  int minimum_contacts = 0;     // rattler threshold; 0: d + 1
};

// The largest ‖D‖_∞ a frame's solvers take: the norms of residuals and vectors sum squares
// of D's entries, which must stay below double precision's 1.8e308.
inline constexpr double kLargestMatrixNorm = 1e150;

class DynamicalMatrix;
// ‖D‖_∞ of a frame's assembled matrix (collective), or the NumericalError of
// ContactModel::refuse_overflow, naming `quantity` and the largest k_n that fits, when it
// exceeds kLargestMatrixNorm: no solver starts on a matrix whose norm, or the squares of
// its entries in the norms of the residuals, double precision cannot hold. Every rank
// refuses alike.
double checked_matrix_norm(MPI_Comm comm, const Frame& frame, const DynamicalMatrixOptions& options,
                           const DynamicalMatrix& matrix, const std::string& quantity);

class DynamicalMatrix {
 public:
  DynamicalMatrix(MPI_Comm comm, const Frame& frame, const DynamicalMatrixOptions& options);

  Mat matrix() const { return matrix_; }
  int dimension() const { return dimension_; }
  // Frame index of the particle behind each block row (rattlers removed).
  const std::vector<int>& particles() const { return particles_; }
  std::size_t contacts() const { return contacts_; }  // pairs and wall contacts, before rattler removal
  // The mean stiffness k(δ) of the loaded contacts (δ > 0) between the particles of the
  // matrix, walls included (k_n for the linear law); 0 when none is loaded.
  double mean_stiffness() const { return mean_stiffness_; }
  // Mass of each block row's particle (all 1 for unit masses).
  const std::vector<double>& masses() const { return masses_; }
  // The rigid translations M^{1/2} e_α (unit norm) along the axes no wall contact pins
  // (core::free_translations): exact null vectors of the network, for deflation; all d of
  // them without walls. Owned by this object.
  const std::vector<Vec>& translations() const;

 private:
  MatHandle matrix_;
  int dimension_ = 2;
  std::vector<int> particles_;
  std::size_t contacts_ = 0;
  double mean_stiffness_ = 0.0;
  std::vector<int> free_axes_;
  std::vector<double> masses_;
  mutable std::vector<VecHandle> owned_translations_;
  mutable std::vector<Vec> translations_;  // views of owned_translations_, for deflation requests
};

}  // namespace jamvib
