"""Figures of the main job, mirroring [PGS]'s Figs. 1, 3, 4, 5 and Supplemental
S(q), from the tables `inputs/main.sh` writes under RESULTS/<system>/.

    python3 inputs/figures.py RESULTS

Writes RESULTS/fig1_structure.png, fig3_dos.png, fig4_alpha.png, fig5_modes.png,
figS_sq.png and, with the quenched frames (main.sh --quench), figM_moduli.png (PNG via
matplotlib's Agg backend; Debian's python3-matplotlib). A system whose tables are missing
is left out of every figure, with a note on stderr.
"""
import csv
import functools
import glob
import json
import math
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.collections  # noqa: E402
import matplotlib.lines  # noqa: E402
import matplotlib.patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

SYSTEMS = ["monodisperse", "bidisperse"]
BRANCH_STYLE = {"compression": dict(color="tab:red", marker="^", mfc="none"),
                "decompression": dict(color="tab:blue", marker="o")}


def table(path):
    with open(path) as handle:
        return list(csv.DictReader(handle))


def number(text):
    return float(text) if text not in ("", None) else math.nan


@functools.lru_cache(maxsize=None)
def scene(results):
    """The scene main.sh ran (RESULTS/scene.json): dimension, N, each system's δ. Results
    written before it existed are the paper's 2d discs."""
    path = os.path.join(results, "scene.json")
    found = json.load(open(path)) if os.path.exists(path) else {}
    found.setdefault("dim", 2)
    found.setdefault("systems", {"bidisperse": {"delta": 0.73}, "monodisperse": {"delta": 0}})
    return found


def present(results):
    systems = []
    setting = scene(results)
    kind = "spheres" if setting["dim"] == 3 else "discs"
    for name in SYSTEMS:
        delta = setting["systems"].get(name, {}).get("delta", 0)
        label = f"{name} {kind} (δ = {delta:.3g})"
        if os.path.exists(os.path.join(results, name, "structure.csv")):
            systems.append((name, label))
        else:
            print(f"figures: no {name} tables in {results}; left out", file=sys.stderr)
    return systems


def fit_titles(fig):
    """Wraps every panel title onto as many lines as it needs to stay within its panel's
    width (a title wider than its panel runs into the next one or off the figure)."""
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:
        title = ax.title
        text = title.get_text()
        if not text or not ax.get_visible():
            continue
        width = ax.get_window_extent(renderer).width
        lines = text.split("\n")
        limit = max(len(line) for line in lines)
        while title.get_window_extent(renderer).width > width and limit > 12:
            limit -= 4
            title.set_text("\n".join(textwrap.fill(line, limit) for line in lines))


def titles_overflowing(fig):
    renderer = fig.canvas.get_renderer()
    figure_box = fig.bbox
    bad = []
    for ax in fig.axes:
        if not ax.title.get_text() or not ax.get_visible():
            continue
        box = ax.title.get_window_extent(renderer)
        if box.width > ax.get_window_extent(renderer).width * 1.02 or box.x0 < figure_box.x0 or box.x1 > figure_box.x1 \
                or box.y1 > figure_box.y1:
            bad.append(ax.title.get_text())
    return bad


def save(fig, results, name):
    # Wrapping a title changes the layout, which can narrow a panel (an equal-aspect one):
    # wrap and lay out again until the titles stay within their panels.
    fig.tight_layout()
    for _ in range(4):
        fit_titles(fig)
        fig.tight_layout()
        if not titles_overflowing(fig):
            break
    overflowing = titles_overflowing(fig)
    if overflowing:
        sys.exit(f"figures: {name}: titles wider than their panels: {overflowing}")
    fig.savefig(os.path.join(results, name), dpi=110)
    plt.close(fig)


def columns(systems, height):
    """One panel per system, side by side."""
    return plt.subplots(1, len(systems), figsize=(7 * len(systems), height), squeeze=False)


def states(results, name):
    """Steps of the frames nearest phi_J (compression), phi_max and phi_uJ (decompression)."""
    path = os.path.join(results, name, "states.json")
    return json.load(open(path)) if os.path.exists(path) else {}


def fig1(results, systems):
    """Per system, the five panels in two rows of three, the sixth cell a legend that every
    panel shares (colour: branch; marker: species), so that no legend covers data."""
    fig, axes = plt.subplots(2 * len(systems), 3, figsize=(16, 8.4 * len(systems)), squeeze=False)
    dim = scene(results)["dim"]
    kind = "spheres" if dim == 3 else "discs"
    for row, (name, label) in enumerate(systems):
        panel = [axes[2 * row + k // 3][k % 3] for k in range(6)]
        rows = table(os.path.join(results, name, "structure.csv"))
        chi_path = os.path.join(results, name, "chi.csv")
        chi = {r["step"]: r for r in table(chi_path)} if os.path.exists(chi_path) else {}
        # Species present: a monodisperse packing has no small discs, so no S curves.
        species = [("L", "o", None)]
        if any(number(r["n_S"]) > 0 or number(r["Z_S"]) > 0 for r in rows):
            species.append(("S", "s", "none"))
        for branch, style in BRANCH_STYLE.items():
            part = [r for r in rows if r["branch"] == branch]
            x = [number(r["phi_hat"]) for r in part]
            kw = dict(ls="-", ms=3, lw=0.8, color=style["color"])
            for q, marker, face in species:
                panel[0].plot(x, [number(r["rigid_" + q]) for r in part], marker=marker, mfc=face, **kw)
                panel[1].plot(x, [number(r["Z_" + q]) for r in part], marker=marker, mfc=face, **kw)
            panel[2].plot(x, [number(r["Q6"]) for r in part], marker="o", **kw)
            if len(species) == 2:
                panel[2].plot(x, [number(r["Q6_LL"]) for r in part], marker="^", mfc="none", **kw)
                panel[2].plot(x, [number(r["Q6_SS"]) for r in part], marker="v", mfc="none", **kw)
            ratio = [(number(r["phi_hat"]), number(r.get("ke_pe", ""))) for r in part]
            ratio = [(a, b) for a, b in ratio if b > 0]
            panel[4].plot([a for a, _ in ratio], [b for _, b in ratio], marker="o", **kw)
            if chi:
                pick = [r for r in part if r["step"] in chi]
                for q, marker, face in species:
                    points = [(number(r["phi_hat"]), number(chi[r["step"]]["X_" + q])) for r in pick]
                    points = [(a, b) for a, b in points if b > 0]
                    panel[3].plot([a for a, _ in points], [b for _, b in points], marker=marker, mfc=face, **kw)
        titles = ["rigid (non-rattler) fraction n_q", "mean contact number ⟨Z_q⟩", "contact orientational order Q6",
                  "nonaffine X_q against the φ_max frame", "kinetic / elastic energy KE/PE"]
        for col, ax in enumerate(panel[:5]):
            ax.set_xlabel("φ̂  (φ − φ_max < 0: compression; φ_max − φ > 0: decompression)", fontsize=9)
            ax.set_title(f"{label}: {titles[col]}", fontsize=10)
            ax.axvline(0.0, color="gray", lw=0.5)
        panel[1].axhline(2 * dim, color="gray", lw=0.8, ls=":")
        panel[3].set_yscale("log")
        panel[4].set_yscale("log")
        panel[4].axhline(1e-4, color="gray", lw=0.8, ls="--")
        # The shared legend: proxies, one entry per colour, marker and reference line.
        grey = dict(color="dimgray", ls="none", ms=6)
        entries = [(dict(color=BRANCH_STYLE["compression"]["color"], lw=2), "compression (φ̂ < 0)"),
                   (dict(color=BRANCH_STYLE["decompression"]["color"], lw=2), "decompression (φ̂ > 0)")]
        if len(species) == 2:
            entries += [(dict(grey, marker="o"), f"L: large {kind} (Q6: all contacts)"),
                        (dict(grey, marker="s", mfc="none"), f"S: small {kind}"),
                        (dict(grey, marker="^", mfc="none"), "Q6 of the L–L contacts"),
                        (dict(grey, marker="v", mfc="none"), "Q6 of the S–S contacts")]
        else:
            entries += [(dict(grey, marker="o"), f"L: all {kind} (one size)")]
        entries += [(dict(color="gray", lw=0.8, ls=":"), f"Z_iso = 2d = {2 * dim}, in the ⟨Z_q⟩ panel"),
                    (dict(color="gray", lw=0.8, ls="--"), "KE/PE = 1e-4: the paper's, near φ_J and φ_uJ")]
        panel[5].axis("off")
        panel[5].legend([matplotlib.lines.Line2D([], [], **kw) for kw, _ in entries], [text for _, text in entries],
                        loc="center", fontsize=10, title=f"{label}: legend of every panel", title_fontsize=10,
                        frameon=False)
    save(fig, results, "fig1_structure.png")


def fig3(results, systems):
    fig, axes = columns(systems, 6.5)
    for col, (name, label) in enumerate(systems):
        ax = axes[0][col]
        modes_path = os.path.join(results, name, "modes.csv")
        if not os.path.exists(modes_path):
            continue
        rows = [r for r in table(modes_path) if int(r["dofs"]) > 0]
        chosen = states(results, name)
        marked = {chosen.get("phi_J"): ("near φ_J (compression)", "tab:red", "^"),
                  chosen.get("phi_max"): ("φ_max", "black", "D"),
                  chosen.get("phi_uJ"): ("near φ_uJ (decompression)", "tab:blue", "o")}
        # A few intermediate frames on each branch, as `jamvib states` chose them (main.sh
        # computes the DOS of these frames only, into dos.<step>.dos.csv).
        drawn = chosen.get("drawn", {})
        branch_of = {}
        for branch, colour in (("compression", "salmon"), ("decompression", "lightblue")):
            branch_of[colour] = branch
            for step in drawn.get(branch, []):
                marked.setdefault(str(step), (None, colour, "."))
        # One legend entry per branch for its intermediate frames (a short legend).
        phi_of = {r["step"]: number(r["phi"]) for r in rows}
        between = {}
        for step, (text, colour, _) in marked.items():
            if not text and os.path.exists(os.path.join(results, name, f"dos.{step}.dos.csv")):
                between.setdefault(colour, []).append(phi_of.get(step, math.nan))
        debye_drawn = False
        slope = scene(results)["dim"] - 1  # Debye: g ~ ω^(d-1)
        # The quenched frames (main.sh --quench) of the three states, dashed beside the dynamic ones.
        curves = [(step, text, colour, marker, "dos", "-") for step, (text, colour, marker) in marked.items()]
        curves += [(step, f"{text}, quenched", colour, None, os.path.join("quenched", "dos"), "--")
                   for step, (text, colour, marker) in marked.items() if text]
        for step, text, colour, marker, prefix, line in curves:
            path = os.path.join(results, name, f"{prefix}.{step}.dos.csv")
            if not step or not os.path.exists(path):
                continue
            bins = [b for b in table(path) if float(b["count"]) > 0 and b["complete"] == "1"]
            omega = [number(b["omega"]) for b in bins]
            g = [number(b["g"]) for b in bins]
            phi = phi_of.get(step, math.nan)
            if text:
                legend = f"{text}, φ = {phi:.3f}"
            elif colour in between:
                legend = f"other {branch_of[colour]} frames, φ = " + ", ".join(f"{v:.3f}" for v in between.pop(colour))
            else:
                legend = "_nolegend_"
            ax.loglog(omega, g, marker=marker, color=colour, ls=line, ms=5 if text else 3, lw=1.2 if text else 0.6,
                      label=legend)
            if text == "φ_max" and omega and not debye_drawn:
                w0 = omega[len(omega) // 3]
                g0 = g[len(g) // 3]
                ax.loglog([omega[0], omega[-1]], [g0 * (omega[0] / w0) ** slope, g0 * (omega[-1] / w0) ** slope], "k--",
                          lw=0.8, label="Debye g ~ ω" + ("²" if slope == 2 else ""))
                debye_drawn = True
        ax.set_xlabel("ω  [√(k_n/m)]")
        ax.set_ylabel("g(ω)  (normalised over nonzero modes)")
        ax.set_title(f"{label}: density of states", fontsize=10)
        # Below the axes: the curves fill the panel from corner to corner.
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    save(fig, results, "fig3_dos.png")


def alpha_window(results, name):
    """α's window in units of ω_0 as `jamvib modes` snapped it to its grid (modes.json)."""
    path = os.path.join(results, name, "modes.json")
    if not os.path.exists(path):
        return None
    for frame in json.load(open(path)).get("frames", []):
        window = frame.get("alpha", {}).get("window_in_omega_0")
        if window:
            return window
    return None


def fig4(results, systems):
    fig, axes = columns(systems, 5)
    for col, (name, label) in enumerate(systems):
        ax = axes[0][col]
        path = os.path.join(results, name, "alpha.csv")
        if not os.path.exists(path):
            continue
        sets = [("", path, os.path.join(results, name, "alpha.json"), "-", None)]
        quenched = os.path.join(results, name, "quenched", "alpha.csv")
        if os.path.exists(quenched):
            sets.append((", quenched", quenched, os.path.join(results, name, "quenched", "alpha.json"), "--", "none"))
        for suffix, csv_path, json_path, line, face in sets:
            rows = table(csv_path)
            fits = json.load(open(json_path))
            for branch, style in BRANCH_STYLE.items():
                part = [r for r in rows if r["branch"] == branch and number(r["dphi"]) > 0]
                x = [number(r["dphi"]) for r in part]
                marker_style = dict(style, **({"mfc": face} if face else {}))
                ax.errorbar(x, [number(r["alpha"]) for r in part], yerr=[number(r["alpha_error"]) for r in part],
                            ls="none", ms=4, capsize=2, label=branch + suffix, **marker_style)
                fit = fits[branch]
                if fit["valid"] and x:
                    lo, hi = min(x), max(x)
                    grid = [lo * (hi / lo) ** (k / 60) for k in range(61)]
                    a0, nu, amp = fit["alpha0"], fit["nu"], fit.get("A")
                    model = [a0 + amp * v ** nu if amp is not None else a0 * v ** nu for v in grid]
                    ax.plot(grid, model, color=style["color"], lw=1.2, ls=line,
                            label=f"fit{suffix}: ν = {nu:.2f} ± {fit['nu_error']:.2f}")
        ax.set_xscale("log")
        ax.set_xlabel("Δφ = φ − φ_J (compression), φ − φ_uJ (decompression)")
        window = alpha_window(results, name)
        ax.set_ylabel("α of g(ω) ~ ω^α" + (f"  (window {window[0]:.2g}–{window[1]:.3g} √(k_n/m_L))" if window else ""))
        ax.set_title(f"{label}: low-frequency exponent", fontsize=10)
        ax.legend(fontsize=7)
    save(fig, results, "fig4_alpha.png")


FIG5_ATOMS = 2000  # a panel shows at most about this many particles (a window of a larger frame)


def shown_atoms(atoms):
    """The particles a Fig. 5 panel draws, each with the radius of its drawn circle. In 3d,
    the slab |z − z_mid| < r_L through the box's middle, each sphere cut by the plane z_mid;
    in a frame larger than FIG5_ATOMS, the square window about the particle that moves most.
    Returns them and the words that say which part is shown ("" for all)."""
    for a in atoms:
        a["shown_radius"] = number(a.get("radius", "")) if a.get("radius") else 0.5
    where = ""
    if "z" in atoms[0]:
        zs = sorted(number(a["z"]) for a in atoms)
        middle = 0.5 * (zs[0] + zs[-1])
        cut = []
        for a in atoms:
            dz = number(a["z"]) - middle
            if abs(dz) < a["shown_radius"]:
                a["shown_radius"] = math.sqrt(a["shown_radius"] ** 2 - dz ** 2)
                cut.append(a)
        atoms, where = cut, f", slice z = {middle:.1f}"
    if len(atoms) > FIG5_ATOMS:
        xs, ys = [number(a["x"]) for a in atoms], [number(a["y"]) for a in atoms]
        side = math.sqrt((max(xs) - min(xs)) * (max(ys) - min(ys)) * FIG5_ATOMS / len(atoms))
        centre = max(atoms, key=lambda a: number(a["e2"]))
        cx, cy = number(centre["x"]), number(centre["y"])
        atoms = [a for a in atoms if abs(number(a["x"]) - cx) < side / 2 and abs(number(a["y"]) - cy) < side / 2]
        where += f", window {side:.0f} × {side:.0f} r_L"
    return atoms, where


# χ_i's classes in Fig. 5: fill colour and legend text.
CHI_CLASSES = {"high": ("tab:red", "χ_i > 5"), "mid": ("lightskyblue", "1 ≤ χ_i ≤ 5"),
               "low": ("0.93", "χ_i < 1"), "none": ("white", "no χ_i")}


def chi_class(value):
    return "high" if value > 5 else "mid" if value >= 1 else "low" if value == value else "none"


def fig5(results, systems):
    panels = []
    for name, label in systems:
        chosen = states(results, name)
        for key, text in (("phi_J", "near φ_J"), ("phi_max", "φ_max"), ("phi_uJ", "near φ_uJ")):
            step = chosen.get(key)
            path = os.path.join(results, name, f"modes_w005.{step}.modes.csv")
            if step and os.path.exists(path):
                panels.append((name, label, text, step, path))
    if not panels:
        return
    columns = 3
    rows_n = (len(panels) + columns - 1) // columns
    fig, axes = plt.subplots(rows_n, columns, figsize=(6 * columns, 6 * rows_n), squeeze=False)
    for k, (name, label, text, step, path) in enumerate(panels):
        ax = axes[k // columns][k % columns]
        atoms = table(path)
        # The computed mode nearest ω = 0.05 among the vibrating ones (ω > 0).
        omegas = {a["mode"]: number(a["omega"]) for a in atoms}
        vibrating = [m for m, w in omegas.items() if w > 1e-6]
        if not vibrating:
            ax.axis("off")
            ax.text(0.5, 0.5, f"{label}, {text}:\nno vibrating mode near ω = 0.05\n(a floppy network: zero modes only)",
                    ha="center", va="center", transform=ax.transAxes)
            continue
        chosen_mode = min(vibrating, key=lambda m: abs(omegas[m] - 0.05))
        atoms = [a for a in atoms if a["mode"] == chosen_mode]
        chi_path = os.path.join(results, name, f"chi_atoms.{step}.csv")
        chi = {r["id"]: number(r["chi"]) for r in table(chi_path)} if os.path.exists(chi_path) else {}
        atoms, where = shown_atoms(atoms)
        xs = [number(a["x"]) for a in atoms]
        ys = [number(a["y"]) for a in atoms]
        # Each particle a disc of its drawn radius in data units, filled by its χ class.
        classes = [chi_class(chi.get(a["id"], math.nan)) for a in atoms]
        diameters = [2 * a["shown_radius"] for a in atoms]
        ax.add_collection(matplotlib.collections.EllipseCollection(
            diameters, diameters, [0.0] * len(atoms), units="xy", offsets=list(zip(xs, ys)),
            offset_transform=ax.transData, facecolors=[CHI_CLASSES[c][0] for c in classes], edgecolors="gray",
            linewidths=0.4))
        ex = [number(a["e_x"]) for a in atoms]
        ey = [number(a["e_y"]) for a in atoms]
        ax.quiver(xs, ys, ex, ey, color="black", angles="xy", scale_units="xy",
                  scale=max(1e-12, max(math.hypot(u, v) for u, v in zip(ex, ey))) / 2.0, width=0.004)
        omega = number(atoms[0]["omega"])
        pr = number(atoms[0]["participation"])
        ax.set_aspect("equal")
        ax.set_title(f"{label}, {text}: mode ω = {omega:.3f} (PR {pr:.2f}){where}\narrows: eigenvector; discs: "
                     "nonaffine χ_i against the φ_max frame", fontsize=9)
        shown = [c for c in CHI_CLASSES if c != "none" or c in classes]  # the same key in every panel
        ax.legend([matplotlib.patches.Patch(facecolor=CHI_CLASSES[c][0], edgecolor="gray") for c in shown],
                  [CHI_CLASSES[c][1] for c in shown], loc="upper center", bbox_to_anchor=(0.5, -0.09),
                  ncol=len(shown), fontsize=11, handlelength=1.2, columnspacing=1.2)
        ax.set_xlabel("x [r_L]")
        ax.set_ylabel("y [r_L]")
        reach = max(a["shown_radius"] for a in atoms)
        ax.set_xlim(min(xs) - reach, max(xs) + reach)
        ax.set_ylim(min(ys) - reach, max(ys) + reach)
    for k in range(len(panels), rows_n * columns):
        axes[k // columns][k % columns].axis("off")
    save(fig, results, "fig5_modes.png")


def fig_sq(results, systems):
    fig, axes = columns(systems, 5)
    for col, (name, label) in enumerate(systems):
        ax = axes[0][col]
        chosen = states(results, name)
        for key, text, colour in (("phi_J", "near φ_J", "tab:red"), ("phi_max", "φ_max", "black"),
                                  ("phi_uJ", "near φ_uJ", "tab:blue")):
            path = os.path.join(results, name, f"sq.{chosen.get(key)}.csv")
            if not os.path.exists(path):
                continue
            rows = table(path)
            ax.plot([number(r["q"]) for r in rows], [number(r["S"]) for r in rows], color=colour, lw=1.0, label=f"S(q), {text}")
            if name == "bidisperse":
                ax.plot([number(r["q"]) for r in rows], [number(r["S_LL"]) for r in rows], color=colour, lw=0.6, ls=":",
                        label=f"S_LL, {text}")
        ax.set_xlabel("q  [1/r_L]")
        ax.set_ylabel("S(q)  (1/N normalisation)")
        ax.set_title(f"{label}: structure factor", fontsize=10)
        ax.legend(fontsize=7)
    save(fig, results, "figS_sq.png")


def fig_moduli(results, systems):
    """B, G (top) and G/B (bottom) of the quenched frames against the distance from their
    jamming densities, with the power laws `jamvib moduli --jamming` fitted and the
    literature's exponents (from its JSON: [OSLN], [vH10])."""
    chosen = [(name, label) for name, label in systems
              if os.path.exists(os.path.join(results, name, "quenched", "moduli.json"))]
    if not chosen:
        print("figures: no quenched moduli (main.sh --quench); figM_moduli.png not drawn", file=sys.stderr)
        return
    fig, axes = plt.subplots(2, len(chosen), figsize=(7 * len(chosen), 9), squeeze=False)
    for col, (name, label) in enumerate(chosen):
        folder = os.path.join(results, name, "quenched")
        rows = table(os.path.join(folder, "moduli.csv"))
        scaling = json.load(open(os.path.join(folder, "moduli.json")))["scaling"]
        literature = scaling["literature"]
        by_step = {r["step"]: r for r in rows}
        top, bottom = axes[0][col], axes[1][col]
        for branch, style in BRANCH_STYLE.items():
            # The frames the analyzer's fits drew from (stable, above the branch's density).
            part = [by_step[str(step)] for step in scaling[branch]["steps"]]
            x = scaling[branch]["dphi"]
            for modulus, face in (("B", "none"), ("G", style["color"])):
                y = [number(r[modulus]) for r in part]
                top.plot(x, y, ls="none", ms=4, **dict(style, mfc=face), label=f"{modulus}, {branch}")
                fit = scaling[branch][modulus]
                if fit["exponent"] is not None:
                    lo, hi = fit["dphi_range"]
                    grid = [lo * (hi / lo) ** (k / 40) for k in range(41)]
                    top.plot(grid, [fit["amplitude"] * v ** fit["exponent"] for v in grid], color=style["color"],
                             lw=1.0, ls="-" if modulus == "G" else ":",
                             label=f"{modulus} ~ Δφ^{fit['exponent']:.2f} ± {fit['exponent_error']:.2f}")
            bottom.plot(x, [number(r["G_over_B"]) for r in part], ls="none", ms=4, **style, label=f"G/B, {branch}")
        # The literature's G/B ~ Δφ^(G_exponent − B_exponent), over the frames' range of Δφ,
        # through the median point.
        points = sorted((x, y) for line in bottom.get_lines() for x, y in zip(line.get_xdata(), line.get_ydata())
                        if x > 0 and y > 0)
        if points:
            slope = literature["G_exponent"] - literature["B_exponent"]
            anchor_x, anchor = points[len(points) // 2]
            lo, hi = points[0][0], points[-1][0]
            grid = [lo * (hi / lo) ** (k / 40) for k in range(41)]
            bottom.plot(grid, [anchor * (v / anchor_x) ** slope for v in grid], color="grey", lw=1.0, ls="--",
                        label=f"literature: G/B ~ Δφ^{slope:g}")
        for ax in (top, bottom):
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel("Δφ = φ − φ_J (compression), φ − φ_uJ (decompression), quenched frames")
            ax.legend(fontsize=7)
        top.set_ylabel("modulus  [k_n / r_L^(d−2)]")
        top.set_title(f"{label}: bulk B and shear G (literature: B ~ Δφ^{literature['B_exponent']:g}, "
                      f"G ~ Δφ^{literature['G_exponent']:g})", fontsize=10)
        bottom.set_ylabel("G / B")
        bottom.set_title(f"{label}: G/B → 0 at jamming", fontsize=10)
    save(fig, results, "figM_moduli.png")


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: figures.py RESULTS")
    results = sys.argv[1]
    systems = present(results)
    if not systems:
        sys.exit(f"figures: no system tables under {results}")
    for draw in (fig1, fig3, fig4, fig5, fig_sq, fig_moduli):
        draw(results, systems)
    print("figures: " + ", ".join(sorted(os.path.basename(p) for p in glob.glob(os.path.join(results, "*.png")))),
          file=sys.stderr)


if __name__ == "__main__":
    main()
