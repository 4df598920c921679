"""Peers of `jamvib modes` on the same exported matrix (Matrix Market), timed in-process
around the solve only, as jamvib's seconds_solve is: numpy.linalg.eigvalsh / eigh (LAPACK
dsyevd through numpy, Debian's python3-numpy on OpenBLAS) and scipy.sparse.linalg.eigsh
in shift-invert mode (ARPACK with SuperLU) at jamvib's target sigma = -1e-3 ||A||_inf.

    python3 peer_eigen.py MATRIX.mtx eigvalsh|eigh|eigsh [K]

Prints "seconds" and, for checks, the eigenvalues to EIGENVALUES.txt beside the matrix.
"""
import sys
import time

import numpy as np
import scipy.io
import scipy.sparse.linalg

path, kind = sys.argv[1], sys.argv[2]
matrix = scipy.io.mmread(path).tocsc()
if kind in ("eigvalsh", "eigh"):
    dense = matrix.toarray()
    start = time.perf_counter()
    values = np.linalg.eigvalsh(dense) if kind == "eigvalsh" else np.linalg.eigh(dense)[0]
    seconds = time.perf_counter() - start
else:
    k = int(sys.argv[3])
    sigma = -1e-3 * abs(matrix).sum(axis=1).max()
    start = time.perf_counter()
    values = scipy.sparse.linalg.eigsh(matrix, k=k + 2, sigma=sigma, which="LM", tol=1e-10,
                                       return_eigenvectors=False)
    seconds = time.perf_counter() - start
np.savetxt(path + "." + kind + ".txt", np.sort(values))
print(seconds)
