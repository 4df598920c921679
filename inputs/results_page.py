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
import os
import sys

# [PGS]'s values (main text and Fig. 3/4 captions): jamming and unjamming densities, and
# the exponent ν of α(Δφ) on each branch.
PAPER = {
    "monodisperse": {"phi_J": 0.87, "phi_uJ": 0.88, "nu_compression": 0.60, "nu_decompression": 0.59},
    "bidisperse": {"phi_J": 0.83, "phi_uJ": 0.84, "nu_compression": 0.62, "nu_decompression": 0.67},
}
HEADLINES = [("phi_J", "φ_J"), ("phi_uJ", "φ_uJ"), ("nu_compression", "ν (compression)"),
             ("nu_decompression", "ν (decompression)"), ("alpha_near_phi_J", "α near φ_J"),
             ("alpha_at_phi_max", "α at φ_max"), ("ke_pe_near_phi_J", "KE/PE near φ_J")]
FIGURES = [("fig1_structure.png", "Fig. 1: rigid fraction, ⟨Z_q⟩, Q6, nonaffine X_q and KE/PE along the cycle"),
           ("fig3_dos.png", "Fig. 3: density of states along the cycle"),
           ("fig4_alpha.png", "Fig. 4: low-frequency exponent α against the distance from jamming, with fits"),
           ("fig5_modes.png", "Fig. 5: modes near ω = 0.05 at the three states, coloured by χ_i"),
           ("figS_sq.png", "Supplemental: structure factors at the three states")]
TABLE_SUFFIXES = (".csv", ".json", ".mtx")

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
        return f"{mean:.{digits}g} ± {spread:.2g}" if spread is not None else f"{mean:.{digits}g}"
    return f"{value:.{digits}g}" if isinstance(value, (int, float)) else html.escape(str(value))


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


def page(results, parameters):
    summary = load(os.path.join(results, "summary.json")) or {}
    stack = load(os.path.join(results, "stack.json")) or {}
    parts = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
             "<title>jamvib results</title>", STYLE, "</head><body>", "<h1>jamvib: jamming and unjamming results</h1>"]
    parts.append("<p>The compression–decompression protocol of [PGS] and its analyses "
                 "(<code>inputs/main.sh</code>). Values are mean ± spread over the realisations "
                 "(with one realisation: ± the estimate's own uncertainty).</p>")
    parts.append("<h2>Headline numbers beside the paper's</h2><table><tr><th>system</th><th>quantity</th>"
                 "<th>jamvib</th><th>[PGS]</th></tr>")
    for name, entry in summary.get("systems", {}).items():
        for key, label in HEADLINES:
            paper = PAPER.get(name, {}).get(key)
            parts.append(f'<tr><td class="name">{html.escape(name)}</td><td class="name">{label}</td>'
                         f"<td>{number(entry.get(key))}</td><td>{number(paper)}</td></tr>")
    parts.append("</table>")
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
    parts.append("</table><h2>Versions</h2><table>")
    for key, value in sorted(stack.items()):
        text = json.dumps(value) if isinstance(value, (dict, list)) else str(value)
        parts.append(f'<tr><td class="name">{html.escape(key)}</td><td class="name">{html.escape(text)}</td></tr>')
    parts.append("</table><h2>Tables</h2><ul class=\"tables\">")
    for path in tables(results):
        parts.append(f'<li><a href="{html.escape(path)}">{html.escape(path)}</a></li>')
    parts.append("</ul>")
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
