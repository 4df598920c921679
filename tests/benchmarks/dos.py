"""`--only dos`: DOS error against run time (inertia, KPM over moments and probes), one
point per setting and the summary with its plot (tests/benchmarks/dos_error_vs_time.png)."""
from common import append_point, first_row, pyplot, read_json, rows, save_figure

COLUMNS = ("method", "moments", "probes", "seconds", "l1", "l1_resolved", "omega_resolution")


def point(sweep, work, label, moments, probes, seconds, reference):
    """Append the run WORK/dostry.* against the dense solve REFERENCE.* to SWEEP: the L1
    distance of the histograms, over all bins and over those above KPM's resolution."""
    step = first_row(f"{work}/dostry.csv")["step"]
    exact = rows(f"{reference}.{step}.dos.csv")
    ours = rows(f"{work}/dostry.{step}.dos.csv")
    frame = read_json(f"{work}/dostry.json")["frames"][0]
    resolution = frame.get("kpm", {}).get("omega_resolution", 0.0)
    total = sum(float(b["count"]) for b in exact)
    l1 = sum(abs(float(a["count"]) - float(b["count"])) for a, b in zip(ours, exact)) / total
    resolved = [(a, b) for a, b in zip(ours, exact) if float(b["omega_lo"]) >= resolution]
    l1_resolved = (sum(abs(float(a["count"]) - float(b["count"])) for a, b in resolved)
                   / max(1.0, sum(float(b["count"]) for _, b in resolved)))
    append_point(sweep, COLUMNS, (label, moments, probes, seconds, f"{l1:.3e}", f"{l1_resolved:.3e}",
                                  f"{resolution:.3g}"))


def summary(sweep, plot, dense_seconds):
    """Plot the sweep to PLOT; the per-setting text of the RESULTS.md row."""
    points = rows(sweep)
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for k, (probes, marker) in enumerate((("1", "o"), ("4", "s"), ("16", "^"))):
        part = [r for r in points if r["method"] == "kpm" and r["probes"] == probes]
        t = [float(r["seconds"]) for r in part]
        ax.loglog(t, [float(r["l1"]) for r in part], marker=marker, color=f"C{k}",
                  label=f"kpm, {probes} probe(s): all bins")
        ax.loglog(t, [float(r["l1_resolved"]) for r in part], marker=marker, color=f"C{k}", ls=":", mfc="none",
                  label=f"kpm, {probes} probe(s): bins above ω_res")
        for r, x in zip(part, t):
            ax.annotate(f"M={r['moments']}", (x, float(r["l1"])), fontsize=6)
    inertia = next(r for r in points if r["method"] == "inertia")
    ax.axvline(float(inertia["seconds"]), color="k", ls="--", lw=1, label="inertia (exact counts)")
    ax.axvline(float(dense_seconds), color="gray", ls="-.", lw=1, label="dense (exact)")
    ax.set_xlabel("solve time [s]")
    ax.set_ylabel("L1 distance of the 40-bin DOS from the exact one")
    ax.set_title("jamvib modes, 3000-disc jammed packing: DOS error vs time", fontsize=9)
    ax.legend(fontsize=6)
    fig.tight_layout()
    save_figure(fig, plot)
    return "; ".join(
        f"{r['method']}{'' if r['moments'] == '-' else ' M ' + r['moments'] + ' R ' + r['probes']}: "
        f"{float(r['seconds']):.3g} s, L1 {r['l1']} (above omega_res {r['omega_resolution']}: {r['l1_resolved']})"
        for r in points)
