"""`--only timestep`: the MD timestep sweep, one point per (dt, seed) run and the summary
with its plot (tests/benchmarks/timestep_vs_error.png)."""
from collections import defaultdict

import numpy as np

from common import append_point, pyplot, read_json, rows, save_figure

COLUMNS = ("fraction", "dt", "seed", "seconds", "phi_J", "phi_uJ", "ke_over_pe", "energy_drift")


def thermo(path):
    """Thermo blocks (one per run) of a LAMMPS log, as lists of rows by column name."""
    blocks, header = [], None
    with open(path) as log:
        for line in log:
            words = line.split()
            if words and words[0] == "Step":
                header = words
                blocks.append([])
            elif header and words and words[0] == "Loop":
                header = None
            elif header and len(words) == len(header):
                blocks[-1].append(dict(zip(header, map(float, words))))
    return blocks


def point(sweep, run, densest, fraction, dt, seed, seconds):
    """Append the run in directory RUN (log.lammps, structure.csv, jamming.json, drift.log
    of the NVE run from its densest frame, step DENSEST) to SWEEP; FRACTION = dt/dt_max."""
    jam = read_json(f"{run}/jamming.json")
    energy = {r["step"]: float(r["energy"]) for r in rows(f"{run}/structure.csv")}[densest]
    # The cycle's KE line nearest the densest frame.
    cycle = [r for block in thermo(f"{run}/log.lammps") for r in block if "f_cycle" in r]
    ke = min(cycle, key=lambda r: abs(r["Step"] - int(densest)))["KinEng"]
    # The NVE run is the last block (the first, run 0, has no velocities yet).
    e = np.array([r["TotEng"] for r in thermo(f"{run}/drift.log")[-1]])
    balance = np.abs(e - e[0]).max() / abs(e[0])
    append_point(sweep, COLUMNS, (fraction, dt, seed, seconds, jam["phi_J"]["phi"], jam["phi_uJ"]["phi"],
                                  f"{ke / energy:.6g}", f"{balance:.6g}"))


def summary(sweep, plot):
    """Plot the sweep to PLOT; the per-dt text of the RESULTS.md row."""
    # Chaos makes trajectories of different dt diverge whatever the integration error, so
    # each dt is a sample over the seeds: error = |mean(dt) − mean(finest)| ± the combined
    # standard error of the two means (the noise floor below which dt does not matter).
    by = defaultdict(list)
    for r in rows(sweep):
        by[float(r["fraction"])].append(r)

    def values(rs, k):
        return np.array([float(r[k]) for r in rs])

    def sem(x):
        return x.std(ddof=1) / np.sqrt(len(x)) if len(x) > 1 else float("nan")

    finest = min(by)
    stats = []
    for fraction in sorted(by, reverse=True):
        s = dict(fraction=fraction, seconds=values(by[fraction], "seconds").mean(),
                 drift=values(by[fraction], "energy_drift").mean())
        for key in ("phi_J", "phi_uJ", "ke_over_pe"):
            x, ref = values(by[fraction], key), values(by[finest], key)
            s[key] = x.mean()
            s[key + "_error"] = x.mean() - ref.mean()
            s[key + "_noise"] = np.hypot(sem(x), sem(ref)) if fraction != finest else sem(x)
        stats.append(s)

    plt = pyplot()
    fig, ax = plt.subplots(1, 3, figsize=(14, 4.2))
    t = np.array([s["seconds"] for s in stats])
    # Means over the seeds with their standard errors: a dt whose mean lies within the
    # noise of the others changes nothing the seeds could resolve.
    for key, label in (("phi_J", "φ_J"), ("phi_uJ", "φ_uJ")):
        noise = [sem(values(by[s["fraction"]], key)) for s in stats]
        ax[0].errorbar(t, [s[key] for s in stats], yerr=noise, marker="o", capsize=3,
                       label=label + " ± s.e.m. over seeds")
    for s in stats:
        ax[0].annotate(f"{s['fraction']:g} dt_max", (s["seconds"], s["phi_J"]), fontsize=7)
    ax[0].set_xscale("log")
    ax[0].set_xlabel("MD loop time [s]")
    ax[0].set_ylabel("packing fraction")
    ax[0].legend(fontsize=8)
    ax[1].errorbar(t, [s["ke_over_pe"] for s in stats],
                   yerr=[sem(values(by[s["fraction"]], "ke_over_pe")) for s in stats],
                   marker="o", capsize=3, color="C2")
    ax[1].set_xscale("log")
    ax[1].set_yscale("log")
    ax[1].set_xlabel("MD loop time [s]")
    ax[1].set_ylabel("KE / PE at φ_max")
    ax[2].loglog(t, [s["drift"] for s in stats], "s-", color="C3")
    for s in stats:
        ax[2].annotate(f"{s['fraction']:g} dt_max", (s["seconds"], s["drift"]), fontsize=7)
    ax[2].set_xlabel("MD loop time [s]")
    ax[2].set_ylabel("max |E(t) − E(0)| / E(0), no dissipation")
    fig.suptitle(f"protocol timestep: error vs run time (N = 500 bidisperse, {len(by[finest])} seeds)", fontsize=10)
    fig.tight_layout()
    save_figure(fig, plot)
    return "; ".join(
        f"{s['fraction']:g} dt_max: {s['seconds']:.3g} s, phi_J {s['phi_J']:.4f} (d {s['phi_J_error']:+.1e} ± {s['phi_J_noise']:.0e}), "
        f"phi_uJ {s['phi_uJ']:.4f} (d {s['phi_uJ_error']:+.1e} ± {s['phi_uJ_noise']:.0e}), KE/PE {s['ke_over_pe']:.2g} ± "
        f"{s['ke_over_pe_noise']:.0e}, drift {s['drift']:.1e}" for s in stats)
