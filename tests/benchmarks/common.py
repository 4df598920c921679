"""Helpers shared by the benchmark modules: reading jamvib's tables, appending to a sweep,
saving a plot."""
import csv
import json
import os
import sys


def rows(path):
    """All rows of a CSV table with a header, as dicts."""
    with open(path, newline="") as table:
        return list(csv.DictReader(table))


def first_row(path):
    """The first data row of a CSV table (jamvib's per-run summaries have one per frame)."""
    with open(path, newline="") as table:
        return next(csv.DictReader(table))


def read_json(path):
    with open(path) as summary:
        return json.load(summary)


def eigenvalues(path):
    """The eigenvalue column of a `jamvib modes` OUT.STEP.eigenvalues.csv."""
    import numpy as np

    # ndmin: a window holding a single eigenvalue is still a list of them.
    return np.loadtxt(path, delimiter=",", skiprows=1, usecols=1, ndmin=1)


def number(text):
    """A CSV field as a float; an undefined value is nan (or an empty field)."""
    return float(text) if text not in ("", "nan") else float("nan")


def append_point(sweep, columns, values):
    """Append one line to a sweep table, starting it with its header when new or empty."""
    assert len(values) == len(columns)
    new = not os.path.exists(sweep) or os.path.getsize(sweep) == 0
    with open(sweep, "a") as table:
        if new:
            table.write(",".join(columns) + "\n")
        table.write(",".join(str(v) for v in values) + "\n")


def pyplot():
    """matplotlib's pyplot on the Agg backend (no display); imported only by the plots,
    so the per-run commands do not pay for it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, path, dpi=110):
    """Write a PNG through a temporary file beside it, so a failed run leaves the
    previous plot in place rather than half of a new one."""
    temporary = f"{path}.{os.getpid()}.part"
    try:
        fig.savefig(temporary, format="png", dpi=dpi)
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.unlink(temporary)


def blas():
    """'DIR/LIBRARY' of the BLAS/LAPACK in the `jamvib info` JSON on stdin, e.g.
    openblas-pthread/libopenblasp-r0.3.21.so, for the machine column."""
    path = json.load(sys.stdin)["blas_lapack"]
    # The path is followed by the library's own version text, e.g. " (OpenBLAS 0.3.21 ...)".
    return os.path.basename(os.path.dirname(path)) + "/" + os.path.basename(path).split(" ")[0]
