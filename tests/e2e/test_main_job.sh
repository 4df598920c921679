#!/usr/bin/env bash
# The main job end to end on a tiny scene (N = 200 bidisperse discs at the paper's strain
# rate, with the quench), run from an installed prefix outside the sources (cmake --install,
# jamvib-env.sh): LAMMPS with the plugin, every analysis and the figures, checked for
# physics — φ reaches φ_max; the rigid fraction goes from < 0.2 below jamming to > 0.9 above
# on both branches; φ_J and φ_uJ lie in [0.80, 0.87] away from the branch ends; KE/PE near
# both transitions lies within a factor 10 of [PGS]'s 1e-4; the three states of Figs. 3
# and 5 are jammed (2 zero modes, an α, modes at ω = 0.05); the DOS at φ_max has d = 2 zero
# modes; α at φ_max exceeds α near jamming; the quenched frames are at force balance
# (residual force below 1e-9 k_n r_L, no negative mode where the network is rigid) and their pressure onset lies within
# 0.02 of φ_J; their elastic moduli are defined exactly where modes finds them rigid, positive,
# with G/B growing away from jamming; the PNGs decode. Bad arguments fail with a clear message before any long work.
set -euo pipefail
root=$1 build=$2 cmake=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
main="$root/inputs/main.sh"

expect_error() {  # PATTERN ARGS...: main.sh fails fast with PATTERN in its message
  local pattern=$1 out start=$SECONDS
  shift
  if out=$(bash "$main" --out "$work/bad" "$@" 2>&1); then fail "main.sh accepted: $*"; fi
  grep -q -- "$pattern" <<< "$out" || fail "main.sh $* said '$out', expected '$pattern'"
  [ $((SECONDS - start)) -le 5 ] || fail "main.sh $* took $((SECONDS - start)) s to refuse"
}
expect_error "unknown system" --build "$build" --system polydisperse
expect_error "phi0 < phi_max" --build "$build" --phi0 0.9 --phi-max 0.85
expect_error "rate" --build "$build" --rate 0
expect_error "rate" --build "$build" --rate -1e-4
expect_error "gamma" --build "$build" --gamma 100
expect_error "no LAMMPS binary" --build "$work/no-build"
expect_error "unknown argument" --build "$build" --bogus
expect_error "dim must be 2 or 3" --build "$build" --dim 4
expect_error "ranks must be an integer" --build "$build" --ranks 0
expect_error "dump-format must be text or binary" --build "$build" --dump-format hdf5
expect_error "dumps must be an integer >= 10" --build "$build" --dumps 3
expect_error "delta must lie in" --build "$build" --delta 1.4
# The protocol's own stability bound (dt_max = 0.0181 for 3d spheres at gamma 40, 0.103 in
# 2d at the default 10): main.sh asks the protocol instead of a bound of its own.
expect_error "dt = 0.02 must lie in (0, dt_max = 0.01813)" --build "$build" --dim 3 --gamma 40
expect_error "gamma must be >= 0" --build "$build" --gamma -1
[ ! -e "$work/bad" ] || [ -z "$(ls -A "$work/bad")" ] || fail "a refused run left output"

# The run itself as a user of the installed package runs it: cmake --install into a prefix
# outside the sources, its jamvib-env.sh sourced (jamvib on PATH, the plugin loaded by
# LAMMPS_PLUGIN_PATH), P/share/jamvib/inputs/main.sh started in another folder (results in
# ./results).
env -u LD_PRELOAD "$cmake" --install "$build" --prefix "$work/prefix" > "$work/install.log" 2>&1 \
  || { cat "$work/install.log" >&2; fail "cmake --install failed"; }
mkdir "$work/run"
installed_main() {
  (cd "$work/run" && . "$work/prefix/bin/jamvib-env.sh" &&
   { [ "$(command -v jamvib)" = "$work/prefix/bin/jamvib" ] || fail "jamvib-env.sh: jamvib is $(command -v jamvib)"; } &&
   bash "$work/prefix/share/jamvib/inputs/main.sh" --system bidisperse --n 200 --quench)
}
installed_main 2> "$work/log" || { cat "$work/log" >&2; fail "main.sh (installed) failed"; }
results="$work/run/results"
/usr/bin/python3 - "$results" <<'PY'
import csv, json, sys
import matplotlib.image
results = sys.argv[1]
def defined(field):  # jamvib writes an undefined value as nan
    return field not in ("", "nan")
d = f"{results}/bidisperse"
rows = list(csv.DictReader(open(f"{d}/structure.csv")))
phi = [float(r["phi"]) for r in rows]
assert abs(max(phi) - 0.95) < 1e-6, max(phi)
jam = json.load(open(f"{d}/jamming.json"))
phi_j, phi_uj = jam["phi_J"]["phi"], jam["phi_uJ"]["phi"]
for name, value in (("phi_J", phi_j), ("phi_uJ", phi_uj)):
    assert value is not None and 0.80 <= value <= 0.87, (name, value)
for branch, density in (("compression", phi_j), ("decompression", phi_uj)):
    part = [r for r in rows if r["branch"] == branch]
    lo, hi = min(float(r["phi"]) for r in part), max(float(r["phi"]) for r in part)
    assert lo + 0.005 < density < hi - 0.005, (branch, density, lo, hi)
    rigid = lambda r: (float(r["rigid_L"]) + float(r["rigid_S"])) / 2
    below = [rigid(r) for r in part if float(r["phi"]) < density - 0.008]
    above = [rigid(r) for r in part if float(r["phi"]) > density + 0.04]
    assert below and max(below) < 0.2, (branch, below[:5])
    assert above and min(above) > 0.9, (branch, above[:5])
    # Quasi-static: [PGS]'s KE/PE ~ 1e-4 near the transition (median over the frames
    # 0.002-0.01 above it), within a factor 10.
    ratios = sorted(float(r["ke_pe"]) for r in part if defined(r["ke_pe"]) and 0.002 <= float(r["phi"]) - density <= 0.01)
    assert ratios, (branch, "no frame near the transition has a KE/PE")
    median = ratios[len(ratios) // 2]
    assert 1e-5 <= median <= 1e-3, (branch, median)
states = json.load(open(f"{d}/states.json"))
modes = {r["step"]: r for r in csv.DictReader(open(f"{d}/modes.csv"))}
top = modes[states["phi_max"]]
assert int(top["zero_modes"]) == 2, top
# Every state is a jammed frame with modes near omega = 0.05 for Fig. 5.
import glob
for key in ("phi_J", "phi_max", "phi_uJ"):
    row = modes[states[key]]
    assert int(row["dofs"]) > 0 and int(row["zero_modes"]) == 2 and defined(row["alpha"]), (key, row)
    vectors = list(csv.DictReader(open(f"{d}/modes_w005.{states[key]}.modes.csv")))
    assert any(float(v["omega"]) > 1e-6 for v in vectors), (key, "no vibrating mode near 0.05")
    assert key in states["reasons"], states
# The quenched frames: force balance, a stable matrix, a pressure onset near phi_J.
quench = list(csv.DictReader(open(f"{d}/quenched/quench.csv")))
assert len(quench) == len(rows), (len(quench), len(rows))
assert max(float(q["fmax"]) for q in quench) < 1e-9, max(float(q["fmax"]) for q in quench)
qmodes = list(csv.DictReader(open(f"{d}/quenched/modes.csv")))
# A rigid quenched network (only the translations are zero modes) is at an energy minimum;
# a floppy one at the onset may stop on a saddle of its floppy directions.
rigid_q = [r for r in qmodes if int(r["dofs"]) > 0 and int(r["zero_modes"]) == 2]
assert len(rigid_q) > len(qmodes) / 2, (len(rigid_q), len(qmodes))
assert all(int(r["negative_modes"]) == 0 for r in rigid_q), "a rigid quenched frame has negative modes"
qjam = json.load(open(f"{d}/quenched/jamming.json"))
assert qjam["on"] == "pressure" and abs(qjam["phi_J"]["phi"] - phi_j) < 0.02, (qjam["phi_J"], phi_j)
# Their elastic moduli: jamvib moduli's stability check (inertia of the held Hessian) and
# jamvib modes' zero-mode count are two paths to one rigidity: they must agree frame by frame.
# A stable frame has B, G > 0 and is at force balance; G/B grows away from jamming.
moduli = {r["step"]: r for r in csv.DictReader(open(f"{d}/quenched/moduli.csv"))}
assert len(moduli) == len(qmodes), (len(moduli), len(qmodes))
for r in qmodes:
    rigid = int(r["dofs"]) > 0 and int(r["zero_modes"]) == 2 and int(r["negative_modes"]) == 0
    assert (moduli[r["step"]]["status"] == "stable") == rigid, (r["step"], moduli[r["step"]]["status"], r["zero_modes"])
stable = sorted((m for m in moduli.values() if m["status"] == "stable"), key=lambda m: float(m["phi"]))
# B > 0 always; G of a frame stable at fixed box may still be negative (unstable to shear,
# [DTSHvH12]: a few percent of these frames, as LAMMPS straining them confirms), but only
# where the symmetrised tensor has a negative eigenvalue (G, G_xy, G_pure are quadratic
# forms of it), and in most frames it is positive.
assert all(float(m["B"]) > 0 and float(m["force_imbalance"]) < 1e-6 for m in stable)
for m in stable:
    if float(m["C_min_eigenvalue"]) > 0:
        assert min(float(m["G"]), float(m["G_xy"]), float(m["G_pure"])) > 0, m["step"]
assert sum(float(m["G"]) > 0 for m in stable) >= 0.8 * len(stable), [m["G"] for m in stable]
assert all(float(m["residual"]) < 1e-12 for m in stable), max(float(m["residual"]) for m in stable)
low = sorted(float(m["G_over_B"]) for m in stable[:5])[2]
high = sorted(float(m["G_over_B"]) for m in stable[-5:])[2]
assert low < high, (low, high)
scaling = json.load(open(f"{d}/quenched/moduli.json"))["scaling"]
assert scaling["compression"]["G"]["exponent"] > 0 and scaling["literature"]["G_exponent"] == 0.5, scaling
alpha = json.load(open(f"{d}/alpha.json"))
assert len(alpha["sensitivity"]) == 9, len(alpha["sensitivity"])  # 3 windows x (peak, half-rise, quenched)
assert alpha["nu_range"]["compression"][0] <= alpha["compression"]["nu"] <= alpha["nu_range"]["compression"][1]
# Near jamming: the five compression frames closest above phi_J that have an alpha (just at
# phi_J the rigid network may be too small for a fit); their mean lies below alpha at phi_max.
order = [r["step"] for r in rows]
densest = order.index(states["phi_max"])
near_rows = sorted((modes[s] for s in order[:densest] if defined(modes[s]["alpha"]) and float(modes[s]["phi"]) > phi_j),
                   key=lambda r: float(r["phi"]))[:5]
assert len(near_rows) >= 3 and defined(top["alpha"]), (len(near_rows), top["alpha"])
near_alpha = sum(float(r["alpha"]) for r in near_rows) / len(near_rows)
assert float(top["alpha"]) > near_alpha, (top["alpha"], near_alpha)
for png in ("fig1_structure", "fig3_dos", "fig4_alpha", "fig5_modes", "figS_sq", "figM_moduli"):
    path = f"{results}/{png}.png"
    image = matplotlib.image.imread(path)
    assert image.shape[0] > 300 and image.shape[1] > 300, (png, image.shape)
    assert open(path, "rb").read(8) == b"\x89PNG\r\n\x1a\n"
    import os
    assert os.path.getsize(path) > 20000, (png, os.path.getsize(path))
summary = json.load(open(f"{results}/summary.json"))
assert summary["systems"]["bidisperse"]["phi_J"]["mean"] == phi_j
assert summary["systems"]["bidisperse"]["quenched"]["G_exponent_compression"]["mean"] == scaling["compression"]["G"]["exponent"]
print("main job: phi_J %.4f, phi_uJ %.4f, alpha %.2f near phi_J, %.2f at phi_max" %
      (phi_j, phi_uj, near_alpha, float(top["alpha"])))
PY
# The results page: every figure shown and no broken link in headless chromium.
/usr/bin/python3 "$root/tests/e2e/check_results_page.py" "$results" || fail "the results page"
# The README's claim about numpy, on every table the main job wrote: genfromtxt(names=True,
# dtype=None) reads each with its header's names and every row (the csv module's count);
# loadtxt(skiprows=1) each table none of whose fields is text.
/usr/bin/python3 - "$results" <<'PY' || fail "a table numpy does not read as the README says"
import csv, glob, sys, warnings
import numpy as np
def number(field):
    try:
        float(field)
        return True
    except ValueError:
        return False
tables = sorted(glob.glob(f"{sys.argv[1]}/**/*.csv", recursive=True))
assert len(tables) > 50, len(tables)
numeric = 0
for path in tables:
    with open(path) as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # "Empty input file" or a ragged row is a failure too
        data = np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding=None)) if body else None
    if body:
        assert list(data.dtype.names) == header, (path, data.dtype.names, header)
        assert len(data) == len(body), (path, len(data), len(body))
    if body and all(number(x) for row in body for x in row):
        table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        assert table.shape == (len(body), len(header)), (path, table.shape)
        numeric += 1
print(f"numpy: {len(tables)} tables read by genfromtxt, {numeric} of them by loadtxt")
PY
# A rerun with nothing changed skips every stage.
installed_main 2> "$work/log2"
grep -q "protocol up to date, skipped" "$work/log2" || fail "the rerun repeated the MD"
grep -q "analyses up to date, skipped" "$work/log2" || fail "the rerun repeated the analyses"
echo "main job: all checks passed"
