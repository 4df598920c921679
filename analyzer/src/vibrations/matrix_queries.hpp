#pragma once
// Small queries on a PETSc matrix that the sparse and the dense solvers share. Private to
// the analyzer library.

#include <petscmat.h>

#include <string>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/parallel/petsc_handles.hpp"

namespace jamvib::detail {

inline MPI_Comm communicator(Mat matrix) {
  MPI_Comm comm = MPI_COMM_NULL;
  JAMVIB_PETSC_CALL(PetscObjectGetComm(reinterpret_cast<PetscObject>(matrix), &comm));
  return comm;
}

inline PetscInt square_size(Mat matrix, const char* method) {
  PetscInt rows = 0, columns = 0;
  JAMVIB_PETSC_CALL(MatGetSize(matrix, &rows, &columns));
  if (rows != columns) throw UsageError(std::string(method) + ": the matrix is not square");
  return rows;
}

inline double infinity_norm(Mat matrix) {
  PetscReal norm = 0.0;
  JAMVIB_PETSC_CALL(MatNorm(matrix, NORM_INFINITY, &norm));
  return norm;
}


}  // namespace jamvib::detail
