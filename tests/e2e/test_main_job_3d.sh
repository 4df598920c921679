#!/usr/bin/env bash
# The main job in 3d (`main.sh --dim 3`) end to end on its default scene: N = 500 bidisperse
# spheres (1:1.4, 50:50 by number, O'Hern et al. 2003's mixture) at the paper's strain
# rate, with the quench, checked against what is known of frictionless spheres:
# - φ reaches φ_max = 0.72, and the two species are 50:50 by number;
# - the quenched (force-balanced) frames' rigid fraction exceeds 0.9 from 0.03 above their
#   onset on both branches, and the dynamic frames' onset on compression lies below the
#   quenched one (they lag the box);
# - the quenched frames jam where random packings of frictionless spheres
#   do: the pressure onset lies within 0.64 ± 0.03 (O'Hern et al.: φ_J → 0.64 as N → ∞;
#   at N ~ 500 the onset of one packing spreads by ~0.01 and sits lower, so 0.03 is ~3
#   spreads);
# - their rigid network is isostatic at the onset: ⟨Z⟩ over the frames 0.002–0.01 above it
#   lies between Z_iso = 2d = 6 less the 2d/N' of the periodic box's translations, and 6 +
#   8 √0.01 (Z − Z_iso ≈ 7.6 Δφ^0.5 in 3d, O'Hern et al.);
# - the φ_max frame has exactly d = 3 zero modes (the translations; a dynamic frame may
#   have negative ones, as in 2d), the three states of
#   Figs. 3 and 5 are rigid and have an α and modes near ω = 0.05, and α at φ_max exceeds α
#   near jamming (the plateau of Silbert, Liu & Nagel 2005 at φ_J, Debye-like far above);
# - the figures decode (Fig. 5 as a slice) and the results page shows its 3d section and
#   every figure.
set -euo pipefail
root=$1 build=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
main="$root/inputs/main.sh"

bash "$main" --build "$build" --out "$work/results" --dim 3 --system bidisperse --n 500 --quench 2> "$work/log" \
  || { cat "$work/log" >&2; fail "main.sh --dim 3 failed"; }
/usr/bin/python3 - "$work/results" <<'PY'
import csv, json, math, statistics, sys
import matplotlib.image
results = sys.argv[1]
d = f"{results}/bidisperse"
defined = lambda field: field not in ("", "nan")
rows = list(csv.DictReader(open(f"{d}/structure.csv")))
assert rows[0]["pzz"] != "", "no 3d pressure tensor"
phi = [float(r["phi"]) for r in rows]
# The frame nearest the top of the cosine: within half a frame interval of it, where φ
# differs from φ_max by (φ_max − φ0)/2 · (1 − cos(π/200)) ≈ 1e-5.
assert abs(max(phi) - 0.72) < 1e-4, max(phi)
# 50:50 by number: n_L and n_S are the rigid fractions of each species, so count from a dump.
dump = open(f"{d}/cycle.{rows[0]['step']}.dump").read().split("ITEM: ATOMS")[1].splitlines()
names = dump[0].split()
types = [line.split()[names.index("type")] for line in dump[1:] if line.strip()]
assert types.count("1") == 250 and types.count("2") == 250, (types.count("1"), types.count("2"))
assert "z" in names and "vz" in names, names
jam = json.load(open(f"{d}/jamming.json"))
phi_j, phi_uj = jam["phi_J"]["phi"], jam["phi_uJ"]["phi"]
qjam = json.load(open(f"{d}/quenched/jamming.json"))
q_phi_j, q_phi_uj = qjam["phi_J"]["phi"], qjam["phi_uJ"]["phi"]
assert qjam["on"] == "pressure" and abs(q_phi_j - 0.64) <= 0.03, qjam["phi_J"]
# The dynamic frames lag the box (the overdamped background): on compression their rigid
# core appears before the force-balanced onset, never after it.
assert phi_j < q_phi_j, (phi_j, q_phi_j)
# Above the onset the force-balanced network holds nearly every sphere, on both branches.
# (Below it FIRE stops at its iteration limit on some floppy frames with overlaps left, so
# their rigid fraction says nothing; the onset itself is the pressure's.)
qrows = list(csv.DictReader(open(f"{d}/quenched/structure.csv")))
for branch, density in (("compression", q_phi_j), ("decompression", q_phi_uj)):
    rigid = lambda r: (float(r["rigid_L"]) + float(r["rigid_S"])) / 2
    above = [rigid(r) for r in qrows if r["branch"] == branch and float(r["phi"]) > density + 0.03]
    assert above and min(above) > 0.9, (branch, density, above[:5])
near = [r for r in qrows if r["branch"] == "compression" and 0.002 <= float(r["phi"]) - q_phi_j <= 0.01
        and defined(r["Z_rigid"])]
assert near, "no quenched frame just above the onset"
z = statistics.median(float(r["Z_rigid"]) for r in near)
rigid_particles = min(float(r["rigid_L"]) * 250 + float(r["rigid_S"]) * 250 for r in near)
assert 6 - 6 / rigid_particles - 1e-12 <= z <= 6 + 8 * math.sqrt(0.01), (z, rigid_particles)
modes = {r["step"]: r for r in csv.DictReader(open(f"{d}/modes.csv"))}
states = json.load(open(f"{d}/states.json"))
top = modes[states["phi_max"]]
assert int(top["zero_modes"]) == 3, top
for key in ("phi_J", "phi_max", "phi_uJ"):
    row = modes[states[key]]
    assert int(row["dofs"]) > 0 and int(row["zero_modes"]) == 3 and defined(row["alpha"]), (key, row)
    vectors = list(csv.DictReader(open(f"{d}/modes_w005.{states[key]}.modes.csv")))
    assert "z" in vectors[0] and "radius" in vectors[0], list(vectors[0])
    assert any(float(v["omega"]) > 1e-6 for v in vectors), (key, "no vibrating mode near 0.05")
order = [r["step"] for r in rows]
densest = order.index(states["phi_max"])
near_rows = sorted((modes[s] for s in order[:densest] if defined(modes[s]["alpha"]) and float(modes[s]["phi"]) > phi_j),
                   key=lambda r: float(r["phi"]))[:5]
assert len(near_rows) >= 3, len(near_rows)
near_alpha = sum(float(r["alpha"]) for r in near_rows) / len(near_rows)
assert float(top["alpha"]) > near_alpha, (top["alpha"], near_alpha)
# The quenched spheres' elastic moduli: defined exactly where modes finds the network rigid
# (3 zero modes), positive, G/B growing away from jamming; the isotropic B, G of the 6x6
# tensor.
qmodes = list(csv.DictReader(open(f"{d}/quenched/modes.csv")))
moduli = {r["step"]: r for r in csv.DictReader(open(f"{d}/quenched/moduli.csv"))}
assert "C66" in next(iter(moduli.values())), "no 6x6 tensor"
for r in qmodes:
    rigid = int(r["dofs"]) > 0 and int(r["zero_modes"]) == 3 and int(r["negative_modes"]) == 0
    assert (moduli[r["step"]]["status"] == "stable") == rigid, (r["step"], moduli[r["step"]]["status"], r["zero_modes"])
stable = sorted((m for m in moduli.values() if m["status"] == "stable"), key=lambda m: float(m["phi"]))
# B > 0; G > 0 wherever the symmetrised tensor is positive definite (a frame stable at fixed
# box may be unstable to shear, [DTSHvH12]), and in most frames.
assert len(stable) > 20 and all(float(m["B"]) > 0 for m in stable), len(stable)
assert all(float(m["G"]) > 0 for m in stable if float(m["C_min_eigenvalue"]) > 0)
assert sum(float(m["G"]) > 0 for m in stable) >= 0.8 * len(stable), [m["G"] for m in stable]
assert sorted(float(m["G_over_B"]) for m in stable[:5])[2] < sorted(float(m["G_over_B"]) for m in stable[-5:])[2]
for png in ("fig1_structure", "fig3_dos", "fig4_alpha", "fig5_modes", "figS_sq", "figM_moduli"):
    image = matplotlib.image.imread(f"{results}/{png}.png")
    assert image.shape[0] > 300 and image.shape[1] > 300, (png, image.shape)
summary = json.load(open(f"{results}/summary.json"))["systems"]["bidisperse"]
assert summary["quenched"]["phi_J"]["mean"] == q_phi_j, summary["quenched"]
page = open(f"{results}/index.html").read()
assert "3d spheres beside the literature" in page and "Z_iso = 2d = 6" in page
stages = list(csv.DictReader(open(f"{d}/stages.csv")))
assert [s["stage"] for s in stages][:2] == ["md", "structure"], stages
assert all(float(s["seconds"]) >= 0 and float(s["peak_rss_kib"]) > 1000 for s in stages), stages
print("main job 3d: phi_J %.4f (quenched %.4f), phi_uJ %.4f, quenched Z_rigid %.3f near phi_J, alpha %.2f near "
      "phi_J, %.2f at phi_max" % (phi_j, q_phi_j, phi_uj, z, near_alpha, float(top["alpha"])))
PY
/usr/bin/python3 "$root/tests/e2e/check_results_page.py" "$work/results" || fail "the results page"
echo "main job 3d: all checks passed"
