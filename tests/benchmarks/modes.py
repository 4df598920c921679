"""`--only modes`: how closely jamvib's eigenvalues match the peer's on the same matrix."""
import numpy as np

from common import eigenvalues


def agreement(ours, peer, skip):
    """max |λ_jamvib − λ_peer| / max |λ_peer| as '%.1e'. ours: jamvib's eigenvalues.csv;
    peer: the sorted values peer_eigen.py saved; skip: the peer's zero modes that jamvib
    deflates (the lowest ones)."""
    a = eigenvalues(ours)
    b = np.loadtxt(peer, ndmin=1)[int(skip):]
    return "%.1e" % (np.abs(a - b[: len(a)]).max() / np.abs(b).max())
