"""The main job's results as one static page: RESULTS/index.html.

    python3 inputs/results_page.py RESULTS [NAME=VALUE ...]

The figures, the headline numbers beside [PGS]'s, the run's parameters (the NAME=VALUE
pairs inputs/main.sh passes) and versions (RESULTS/stack.json), and a link to every table
and summary under RESULTS. Self-contained: no server, no network, no script from
elsewhere; all links are relative, so the folder can be moved or archived whole. A short
inline script reports on load how many figures decoded (the page title and the body's
data-figures-* attributes), which the end-to-end test reads in a headless browser.
"""
import html
import json
import math
import os
import sys

# [PGS]'s values (main text and Fig. 3/4 captions): jamming and unjamming densities, the
# exponent ν of α(Δφ) on each branch, and α and KE/PE as docs/results.md reads them from
# the text (a number after ≈, → or ~ is compared with ours; words alone are not).
PAPER = {
    "monodisperse": {"phi_J": 0.87, "phi_uJ": 0.88, "nu_compression": 0.60, "nu_decompression": 0.59,
                     "alpha_near_phi_J": "low, nonzero", "alpha_at_phi_max": "→ 1", "ke_pe_near_phi_J": "~1e-4"},
    "bidisperse": {"phi_J": 0.83, "phi_uJ": 0.84, "nu_compression": 0.62, "nu_decompression": 0.67,
                   "alpha_near_phi_J": "≈ 0", "alpha_at_phi_max": "≈ 0.8", "ke_pe_near_phi_J": "~1e-4"},
}
# Where ours differs noticeably from [PGS] (|ours − paper| above the tolerance; KE/PE: more
# than a factor 3), the reason in one line, from docs/results.md ("Where we differ, and
# why"; "Where we agree").
TOLERANCE = {"phi_J": 0.015, "phi_uJ": 0.015, "nu_compression": 0.1, "nu_decompression": 0.1,
             "alpha_near_phi_J": 0.1, "alpha_at_phi_max": 0.1}
LAG = "the overdamped cycle (γ = 10) lags the box and jams early; quenched frames jam at the paper's φ"
REASONS = {
    ("bidisperse", "phi_J"): LAG + " (N = 3000: 0.841)",
    ("monodisperse", "phi_J"): LAG + " (N = 3000: 0.870)",
    ("bidisperse", "phi_uJ"): LAG + " (N = 3000: 0.841)",
    ("monodisperse", "phi_uJ"): LAG + " (N = 3000: 0.869)",
    ("bidisperse", "nu_compression"): "ν moves with the fit window and the φ_J chosen (the paper gives neither); "
                                      "quenched, N = 3000: 0.48 (0.27–0.50)",
    ("monodisperse", "nu_compression"): "α0 + A Δφ^ν fits one kinked curve with three parameters: ν not robust "
                                        "(quenched: 0.01–0.44 by window)",
    ("bidisperse", "alpha_near_phi_J"): "low, as the paper's: α falls near jamming (N = 3000: 0.22, quenched 0.14), "
                                        "the same on both branches",
    ("bidisperse", "alpha_at_phi_max"): "the fit window's top (1.12 ω_0) reaches g(ω)'s bend to its peak; an octave "
                                        "lower: 0.57, quenched 0.75",
    ("monodisperse", "alpha_at_phi_max"): "dynamic frames; the quenched ones reach 0.86 at φ_max (N = 3000), the "
                                          "paper's \"→ 1\"",
    ("bidisperse", "ke_pe_near_phi_J"): "set by the background damping: 0.1–0.2 in an inertial cycle (γ = 0.05), "
                                        "~1e-4 at the default γ = 10",
}
REASONS[("bidisperse", "nu_decompression")] = REASONS[("bidisperse", "nu_compression")]
REASONS[("monodisperse", "nu_decompression")] = REASONS[("monodisperse", "nu_compression")]
REASONS[("monodisperse", "ke_pe_near_phi_J")] = REASONS[("bidisperse", "ke_pe_near_phi_J")]
HEADLINES = [("phi_J", "φ_J"), ("phi_uJ", "φ_uJ"), ("nu_compression", "ν (compression)"),
             ("nu_decompression", "ν (decompression)"), ("alpha_near_phi_J", "α near φ_J"),
             ("alpha_at_phi_max", "α at φ_max"), ("ke_pe_near_phi_J", "KE/PE near φ_J")]
FIGURES = [("fig1_structure.png", "Fig. 1: rigid fraction, ⟨Z_q⟩, Q6, nonaffine X_q and KE/PE along the cycle"),
           ("fig3_dos.png", "Fig. 3: density of states along the cycle"),
           ("fig4_alpha.png", "Fig. 4: low-frequency exponent α against the distance from jamming, with fits"),
           ("fig5_modes.png", "Fig. 5: modes near ω = 0.05 at the three states, the discs coloured by χ_i"),
           ("figS_sq.png", "Supplemental: structure factors at the three states"),
           ("figM_moduli.png", "Beyond the paper: bulk and shear moduli B, G and G/B of the quenched frames "
                               "against the distance from jamming, with power-law fits")]
TABLE_SUFFIXES = (".csv", ".json", ".mtx")

# 3d spheres: the literature's values for frictionless soft spheres at jamming.
# [OSLN] C. S. O'Hern, L. E. Silbert, A. J. Liu, S. R. Nagel, PRE 68, 011306 (2003):
#   φ_J ≈ 0.64 for frictionless spheres (mono- and bidisperse 1:1.4, 50:50 by number) as
#   N → ∞ (smaller systems jam lower and spread more), the rigid network isostatic at φ_J
#   (Z = Z_iso = 2d = 6) and Z − Z_iso ∝ (φ − φ_J)^0.5.
# [SLN] L. E. Silbert, A. J. Liu, S. R. Nagel, PRL 95, 098301 (2005): the DOS has a
#   plateau down to ω* ∝ (φ − φ_J)^0.5, so g(ω) ~ ω^α has α → 0 at φ_J; Debye's
#   g ~ ω^(d−1) (α = 2) only below ω*.
LITERATURE_3D = [
    ("phi_J", "φ_J (onset on compression)", "≈ 0.64 as N → ∞ [OSLN]"),
    ("phi_uJ", "φ_uJ (loss of rigidity on decompression)", "= φ_J at force balance [OSLN]"),
    ("z_rigid_near_phi_J", "⟨Z⟩ of the rigid network, {near} above φ_J", "Z_iso = 2d = 6 (+ ∝ Δφ^0.5) [OSLN]"),
    ("alpha_near_phi_J", "α near φ_J", "→ 0: a plateau down to ω* ∝ Δφ^0.5 [SLN]"),
]

CHECK = """<script>
window.addEventListener("load", function () {
  var images = document.querySelectorAll("img.figure"), shown = 0;
  images.forEach(function (image) { if (image.complete && image.naturalWidth > 0) shown++; });
  document.body.dataset.figuresShown = shown;
  document.body.dataset.figuresBroken = images.length - shown;
  document.title = "jamvib results: " + shown + " of " + images.length + " figures shown";
});
</script>"""

STYLE = """<style>
body { font-family: sans-serif; margin: 2em; max-width: 1400px; }
table { border-collapse: collapse; margin: 1em 0; }
td, th { border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: right; }
th { background: #eee; } td.name { text-align: left; }
table.headline td, table.headline th { white-space: nowrap; }
table.headline .why { white-space: normal; text-align: left; font-size: 0.9em; }
figure { margin: 1.5em 0; } img.figure { max-width: 100%; border: 1px solid #ddd; }
ul.tables { columns: 3; font-size: 0.9em; }
</style>"""


def number(value, digits=4):
    if value is None:
        return "–"
    if isinstance(value, dict):
        mean, spread = value.get("mean"), value.get("spread")
        if mean is None:
            return "–"
        # One realisation without an uncertainty of its own has no spread to show (not ± 0).
        if spread is None or (spread == 0 and value.get("n") == 1):
            return f"{mean:.{digits}g}" + (" (one realisation)" if value.get("n") == 1 else "")
        return f"{mean:.{digits}g} ± {spread:.2g}"
    return f"{value:.{digits}g}" if isinstance(value, (int, float)) else html.escape(str(value))


def reference(paper):
    """The number in one of PAPER's values ("≈ 0.8" → 0.8), or None (words only)."""
    if isinstance(paper, (int, float)):
        return paper
    try:
        return float(str(paper).lstrip("≈→~ "))
    except ValueError:
        return None


def reason(name, key, ours, paper):
    """REASONS' line for a headline where ours differs noticeably from the paper's, else ""."""
    mean = ours.get("mean") if isinstance(ours, dict) else None
    value = reference(paper)
    if mean is None or value is None or (name, key) not in REASONS:
        return ""
    if key.startswith("ke_pe"):
        far = mean <= 0 or abs(math.log10(mean / value)) > math.log10(3)
    else:
        far = abs(mean - value) > TOLERANCE[key]
    return REASONS[(name, key)] if far else ""


def load(path):
    try:
        with open(path) as handle:
            return json.load(handle)
    except (OSError, ValueError):
        return None


def tables(results):
    """Every table and summary under RESULTS (hidden folders left out), by relative path."""
    found = []
    for folder, subfolders, files in os.walk(results):
        subfolders[:] = sorted(d for d in subfolders if not d.startswith("."))
        for name in sorted(files):
            if name.endswith(TABLE_SUFFIXES) and not name.startswith("."):
                found.append(os.path.relpath(os.path.join(folder, name), results))
    return found


def section_3d(summary):
    """The 3d section: each system's jamming and DOS numbers, dynamic and quenched, beside
    the literature's (LITERATURE_3D)."""
    parts = ["<h2>3d spheres beside the literature</h2>",
             "<p>[OSLN] O'Hern, Silbert, Liu &amp; Nagel, PRE 68, 011306 (2003); [SLN] Silbert, Liu &amp; "
             "Nagel, PRL 95, 098301 (2005). Dynamic frames lag the box (overdamped background, "
             "docs/results.md); the quenched ones (<code>--quench</code>, force balance) are the ones the "
             "literature's numbers are for.</p>",
             "<table><tr><th>system</th><th>quantity</th><th>jamvib, dynamic</th><th>jamvib, quenched</th>"
             "<th>literature</th></tr>"]
    lower, upper = summary["near_transition_window"]
    near = f"{lower:g}–{upper:g}"
    for name, entry in summary.get("systems", {}).items():
        quenched = entry.get("quenched", {})
        for key, label, reference in LITERATURE_3D:
            label = label.format(near=near)
            parts.append(f'<tr><td class="name">{html.escape(name)}</td><td class="name">{label}</td>'
                         f"<td>{number(entry.get(key))}</td><td>{number(quenched.get(key))}</td>"
                         f'<td class="name">{html.escape(reference)}</td></tr>')
    parts.append("</table>")
    return parts


def section_moduli(summary):
    """The elastic moduli of the quenched frames (main.sh --quench): each system's fitted
    exponents of B and G per branch, beside the literature's (from the analyzer's JSON)."""
    rows = []
    for name, entry in summary.get("systems", {}).items():
        quenched = entry.get("quenched", {})
        runs = entry.get("realisations", [])
        literature = next((r["quenched"]["moduli"]["literature"] for r in runs
                           if "moduli" in r.get("quenched", {})), None)
        if literature is None:
            continue
        for modulus in ("G", "B"):
            for branch in ("compression", "decompression"):
                key = f"{modulus}_exponent_{branch}"
                rows.append(f'<tr><td class="name">{html.escape(name)}</td><td class="name">{modulus} ~ Δφ^x, '
                            f"{branch}</td><td>{number(quenched.get(key))}</td>"
                            f"<td>{number(literature[modulus + '_exponent'])}</td></tr>")
    if not rows:
        return ["<h2>Elastic moduli</h2><p>Not computed: the moduli need force balance, which only the quenched "
                "frames have (<code>inputs/main.sh --quench</code>).</p>"]
    return (["<h2>Elastic moduli beside the literature</h2>",
             "<p><code>jamvib moduli</code> on the quenched frames: the exponent x of a straight-line fit of "
             "log B and log G against log Δφ over the stable frames above the branch's density (mean ± "
             "spread, with one realisation ± the fit's standard error). The literature's values [OSLN], "
             "[vH10] hold as Δφ → 0 and N → ∞; a small system over 0.002 &lt; Δφ &lt; 0.1 mixes in "
             "the corrections of larger Δφ and of finite size.</p>",
             "<table><tr><th>system</th><th>quantity</th><th>jamvib</th><th>literature</th></tr>"] + rows +
            ["</table>"])


def stage_tables(results):
    """Each realisation's stages.csv (main.sh): wall seconds and peak memory per stage."""
    parts = []
    for folder, subfolders, files in os.walk(results):
        subfolders[:] = sorted(d for d in subfolders if not d.startswith("."))
        if "stages.csv" not in files:
            continue
        with open(os.path.join(folder, "stages.csv")) as handle:
            rows = [line.strip().split(",") for line in handle if line.strip()][1:]
        total = sum(float(r[1]) for r in rows if len(r) > 1 and r[1])
        parts.append(f"<h3>{html.escape(os.path.relpath(folder, results))} ({total:.0f} s)</h3><table>"
                     "<tr><th>stage</th><th>wall s</th><th>peak memory per rank, MiB</th></tr>")
        for r in rows:
            if len(r) >= 3 and r[1] and r[2]:
                parts.append(f'<tr><td class="name">{html.escape(r[0])}</td><td>{float(r[1]):.1f}</td>'
                             f"<td>{float(r[2]) / 1024:.0f}</td></tr>")
        parts.append("</table>")
    return (["<h2>Stages</h2>"] + parts) if parts else []


def page(results, parameters):
    summary = load(os.path.join(results, "summary.json")) or {}
    scene = load(os.path.join(results, "scene.json")) or {}
    stack = load(os.path.join(results, "stack.json")) or {}
    parts = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
             "<title>jamvib results</title>", STYLE, "</head><body>", "<h1>jamvib: jamming and unjamming results</h1>"]
    parts.append("<p>The compression–decompression protocol of [PGS] and its analyses "
                 "(<code>inputs/main.sh</code>). Values are mean ± spread over the realisations "
                 "(with one realisation: ± the estimate's own uncertainty).</p>")
    discs = scene.get("dim", 2) == 2  # [PGS] is 2d: spheres are set beside the literature below
    if discs:
        parts.append("<h2>Headline numbers beside the paper's</h2><p>Dynamic frames. Where ours differs noticeably "
                     "from [PGS]'s, the last column says why in one line; <code>docs/results.md</code> in jamvib's "
                     "source (\"Where we differ, and why\") has the measurements behind each line: the cycle, the "
                     "system size and the definitions each play a part. Numbers in parentheses are the paper "
                     "preset's (N = 3000, <code>--paper --quench</code>).</p><table class=\"headline\"><tr>"
                     "<th>system</th><th>quantity</th><th>jamvib</th><th>[PGS]</th>"
                     "<th class=\"why\">why ours differs (docs/results.md)</th></tr>")
    else:
        parts.append("<h2>Headline numbers</h2><p>Dynamic frames. [PGS] studied discs; the spheres' numbers are set "
                     "beside the literature in the next section.</p><table class=\"headline\"><tr><th>system</th>"
                     "<th>quantity</th><th>jamvib</th></tr>")
    for name, entry in summary.get("systems", {}).items():
        for key, label in HEADLINES:
            row = (f'<tr><td class="name">{html.escape(name)}</td><td class="name">{label}</td>'
                   f"<td>{number(entry.get(key))}</td>")
            if discs:
                paper = PAPER.get(name, {}).get(key)
                why = reason(name, key, entry.get(key), paper)
                quenched = entry.get("quenched", {}).get(key)
                if why and quenched and quenched.get("mean") is not None:
                    why += f"; quenched here: {quenched['mean']:.3g}"
                row += f'<td>{number(paper)}</td><td class="why">{html.escape(why)}</td>'
            parts.append(row + "</tr>")
    parts.append("</table>")
    if scene.get("dim") == 3:
        parts += section_3d(summary)
    parts += section_moduli(summary)
    parts.append("<h2>Figures</h2>")
    for file, caption in FIGURES:
        if os.path.exists(os.path.join(results, file)):
            parts.append(f'<figure><a href="{file}"><img class="figure" src="{file}" alt="{html.escape(caption)}"></a>'
                         f"<figcaption>{html.escape(caption)}</figcaption></figure>")
    parts.append("<h2>Parameters</h2><table>")
    rows = [(k, v) for k, v in parameters]
    rows += [("N", summary.get("N")), ("realisations", summary.get("realisations"))]
    seconds = summary.get("seconds", {})
    rows += [("wall seconds, the whole job", seconds.get("wall")),
             ("realisations side by side (--jobs)", seconds.get("jobs")),
             ("MD seconds, summed over the realisations", seconds.get("md")),
             ("analysis seconds, summed over the realisations", seconds.get("analysis"))]
    for key, value in rows:
        parts.append(f'<tr><td class="name">{html.escape(str(key))}</td><td>{number(value, 6)}</td></tr>')
    parts.append("</table>")
    parts += stage_tables(results)
    parts.append("<h2>Versions</h2><table>")
    for key, value in sorted(stack.items()):
        text = json.dumps(value) if isinstance(value, (dict, list)) else str(value)
        parts.append(f'<tr><td class="name">{html.escape(key)}</td><td class="name">{html.escape(text)}</td></tr>')
    parts.append("</table><h2>Tables</h2><p>Every table and JSON summary, by folder (each CSV's units are in "
                 "the JSON beside it, under \"units\").</p>")
    by_folder = {}
    for path in tables(results):
        by_folder.setdefault(os.path.dirname(path) or ".", []).append(path)
    for folder, paths in by_folder.items():
        parts.append(f"<details><summary>{html.escape(folder)} ({len(paths)} files)</summary><ul class=\"tables\">")
        for path in paths:
            parts.append(f'<li><a href="{html.escape(path)}">{html.escape(os.path.basename(path))}</a></li>')
        parts.append("</ul></details>")
    parts.append(CHECK)
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: results_page.py RESULTS [NAME=VALUE ...]")
    results = sys.argv[1]
    parameters = []
    for pair in sys.argv[2:]:
        if "=" not in pair:
            sys.exit(f"results_page.py: '{pair}' is not NAME=VALUE")
        name, value = pair.split("=", 1)
        parameters.append((name, value))
    text = page(results, parameters)
    partial = os.path.join(results, "index.html.partial")
    with open(partial, "w") as handle:
        handle.write(text)
    os.replace(partial, os.path.join(results, "index.html"))
    print(f"results page: {os.path.join(results, 'index.html')}", file=sys.stderr)


if __name__ == "__main__":
    main()
