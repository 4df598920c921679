"""`--only tolerance`: error against time of the eigensolvers per --tol, one point per
run and the summary with its plot (tests/benchmarks/error_vs_time.png)."""
import numpy as np

from common import append_point, eigenvalues, first_row, number, pyplot, rows, save_figure

COLUMNS = ("method", "tol", "seconds", "max_error", "max_residual")


def point(sweep, work, method, tol, reference, seconds):
    """Append the run WORK/tol.* (jamvib modes -o WORK/tol) against the dense solve
    REFERENCE.* to SWEEP."""
    row = first_row(f"{work}/tol.csv")
    step = row["step"]
    ref = eigenvalues(f"{reference}.{step}.eigenvalues.csv")
    got = eigenvalues(f"{work}/tol.{step}.eigenvalues.csv")
    norm = abs(ref).max()  # within 1 of ||D||_inf for the scale of the errors
    # Each computed eigenvalue against the nearest exact one.
    error = max(abs(ref[np.abs(ref - g).argmin()] - g) for g in got) / norm
    append_point(sweep, COLUMNS, (method, tol, seconds, f"{error:.3e}", row["max_relative_residual"]))


def summary(sweep, plot, dense_seconds):
    """Plot the sweep to PLOT; two lines for the RESULTS.md row: the per-run table and the
    Pareto front."""
    points = rows(sweep)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for method, marker in (("lowest", "o"), ("window", "s")):
        part = [r for r in points if r["method"] == method]
        t = [float(r["seconds"]) for r in part]
        # An exact hit still needs a place on the log axis.
        e = [max(float(r["max_error"]), 1e-17) for r in part]
        ax.loglog(t, e, marker=marker, label=f"{method}")
        for r, x, y in zip(part, t, e):
            ax.annotate(r["tol"], (x, y), fontsize=7)
    # The Pareto front: runs no other run beats in both time and error.
    front = sorted((float(r["seconds"]), max(float(r["max_error"]), 1e-17), r) for r in points)
    front = [p for k, p in enumerate(front) if all(p[1] < q[1] for q in front[:k])]
    ax.loglog([p[0] for p in front], [p[1] for p in front], "k:", lw=1, label="Pareto front")
    ax.axvline(float(dense_seconds), color="gray", ls="-.", lw=1, label="dense (the reference)")
    ax.set_xlabel("solve + inertia check time [s]")
    ax.set_ylabel("max |Δλ| / ‖D‖ against dense")
    ax.set_title("jamvib modes, 3000-disc jammed packing: error vs time (labels: --tol)", fontsize=9)
    ax.legend()
    fig.tight_layout()
    save_figure(fig, plot)
    table = "; ".join(f"{r['method']} tol {r['tol']}: {float(r['seconds']):.3g} s, err {r['max_error']}, "
                      f"res {number(r['max_residual']):.1e}" for r in points)
    return table + "\n" + ", ".join(f"{p[2]['method']} tol {p[2]['tol']}" for p in front)
