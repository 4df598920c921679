"""Peers of `jamvib modes` on the same exported matrix (Matrix Market), timed in-process
around the solve only, as jamvib's seconds_solve is: numpy.linalg.eigvalsh / eigh (LAPACK
dsyevd through numpy, Debian's python3-numpy on OpenBLAS) and scipy.sparse.linalg.eigsh
in shift-invert mode (ARPACK with SuperLU) at jamvib's target sigma = -1e-3 ||A||_inf.

    python3 bench.py peer-eigen MATRIX.mtx eigvalsh|eigh|eigsh [K]
    python3 peer_eigen.py MATRIX.mtx eigvalsh|eigh|eigsh [K]

Prints the seconds and, for checks, saves the sorted eigenvalues to MATRIX.mtx.KIND.txt.
"""
import sys
import time

import numpy as np
import scipy.io
import scipy.sparse.linalg


def solve(matrix_file, kind, k=None):
    """Solve, save the sorted eigenvalues beside the matrix; the solve's seconds."""
    matrix = scipy.io.mmread(matrix_file).tocsc()
    if kind in ("eigvalsh", "eigh"):
        dense = matrix.toarray()
        start = time.perf_counter()
        values = np.linalg.eigvalsh(dense) if kind == "eigvalsh" else np.linalg.eigh(dense)[0]
        seconds = time.perf_counter() - start
    elif kind == "eigsh":
        if k is None:
            raise SystemExit("peer_eigen: eigsh needs K, the number of nonzero modes")
        sigma = -1e-3 * abs(matrix).sum(axis=1).max()
        start = time.perf_counter()
        # k + 2: the two translations of the 2d packing, which jamvib deflates, come out lowest.
        values = scipy.sparse.linalg.eigsh(matrix, k=int(k) + 2, sigma=sigma, which="LM", tol=1e-10,
                                           return_eigenvectors=False)
        seconds = time.perf_counter() - start
    else:
        raise SystemExit(f"peer_eigen: unknown solver '{kind}' (eigvalsh, eigh or eigsh)")
    np.savetxt(matrix_file + "." + kind + ".txt", np.sort(values))
    return seconds


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        raise SystemExit(__doc__)
    print(solve(*sys.argv[1:]))
