#!/usr/bin/env bash
# Stability matrix of the analyzer end to end: every subcommand (structure, sq, chi,
# modes) on one disc, two touching discs, a contact-free gas, a jammed packing written
# with LAMMPS's default 6 digits, and the same packing scaled to lengths 1e-6 and 1e6.
# Each run either succeeds with finite outputs, or fails with one "jamvib:" line and no
# output (the jammed packing at every scale must succeed); low-precision dumps are warned
# about; scaled packings give the same contact
# network, Q6, pressure, elastic energy / length² and spectrum as the unscaled one.
set -euo pipefail
jamvib=$1 jammed=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

/usr/bin/python3 - "$work" "$jammed" <<'PY'
import sys
work, jammed = sys.argv[1:3]
def write(name, box, atoms, fmt="%.17g"):
    with open(f"{work}/{name}.dump", "w") as out:
        out.write(f"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{len(atoms)}\nITEM: BOX BOUNDS pp pp pp\n")
        for lo, hi in box: out.write(f"{fmt % lo} {fmt % hi}\n")
        out.write("ITEM: ATOMS id type x y radius\n")
        for k, (t, x, y, r) in enumerate(atoms):
            out.write(f"{k + 1} {t} {fmt % x} {fmt % y} {fmt % r}\n")
write("one", [(0, 10), (0, 10), (-0.5, 0.5)], [(1, 2.0, 2.0, 1.0)])
write("two", [(0, 10), (0, 10), (-0.5, 0.5)], [(1, 2.0, 2.0, 1.0), (2, 3.5, 2.6, 0.73)])
write("gas", [(0, 30), (0, 30), (-0.5, 0.5)], [(1 + k % 2, 3.0 * (k % 10) + 1, 3.0 * (k // 10) + 1, 1.0) for k in range(100)])
# The jammed packing, read back from its dump.
lines = open(jammed).read().split("\n")
box = [tuple(map(float, lines[5 + d].split()[:2])) for d in range(3)]
header = lines[8].split()[2:]
rows = [dict(zip(header, l.split())) for l in lines[9:] if l.strip()]
atoms = [(int(r["type"]), float(r["x"]), float(r["y"]), float(r["radius"])) for r in rows]
write("unit", box, atoms)
write("coarse", box, atoms, "%g")
for name, s in (("tiny", 1e-6), ("huge", 1e6)):
    write(name, [(lo * s, hi * s) for lo, hi in box[:2]] + [box[2]], [(t, x * s, y * s, r * s) for t, x, y, r in atoms])
PY

# A table: every field present and finite, except nan (jamvib's undefined value) in the
# columns a value can be undefined in by definition: no TIME header or velocities in these
# dumps, no eigenvectors for a residual, no mode or no fit for alpha and its window.
undefined_columns="time kinetic_energy ke_pe relative_residual omega_lowest alpha alpha_error alpha_lower alpha_upper"
undefined_columns+=" alpha_down alpha_down_error alpha_up alpha_up_error"
undefined_only_where_allowed() {
  awk -F, -v allowed="$undefined_columns" '
    BEGIN { n = split(allowed, names, " "); for (k = 1; k <= n; k++) ok[names[k]] = 1 }
    NR == 1 { columns = NF; for (k = 1; k <= NF; k++) header[k] = $k; next }
    {
      if (NF != columns) { print FILENAME ":" NR ": " NF " fields under " columns " columns"; bad = 1 }
      for (k = 1; k <= NF; k++)
        if ($k == "") { print FILENAME ":" NR ": empty " header[k]; bad = 1 }
        else if (tolower($k) ~ /^-?(nan|inf)/ && !($k == "nan" && (header[k] in ok))) {
          print FILENAME ":" NR ": " header[k] " = " $k; bad = 1
        }
    }
    END { exit bad }' "$1" | head -3
  return "${PIPESTATUS[0]}"
}

# run NAME LABEL SUBCOMMAND ARGS...: outputs under $work/out/NAME.LABEL*; stderr kept.
run() {
  local name=$1 label=$2 sub=$3
  shift 3
  local out="$work/out/$name.$label" status=0
  mkdir -p "$work/out"
  "$jamvib" "$sub" "$work/$name.dump" -o "$out" "$@" 2> "$out.stderr" > /dev/null || status=$?
  if [[ $status -ne 0 ]]; then
    [[ $(grep -c . "$out.stderr") -eq 1 && $(head -1 "$out.stderr") == jamvib:* ]] \
      || fail "$name $sub: exit $status without one clear 'jamvib:' line: $(cat "$out.stderr")"
    leftover=$(ls "$out"* | grep -v '\.stderr$' || true)
    [ -z "$leftover" ] || fail "$name $sub failed but left output: $leftover"
    echo "$name $sub: refused: $(cat "$out.stderr")"
    echo "$name $label" >> "$work/refused"
    return 0
  fi
  for f in "$out"*; do
    [[ $f == *.stderr ]] && continue
    if [[ $f == *.json ]]; then
      grep -qiE '(^|[,: ])-?(nan|inf)' "$f" && fail "$name $sub: non-finite value in $f"
    else
      local bad
      bad=$(undefined_only_where_allowed "$f") || fail "$name $sub: $bad"
    fi
  done
  echo "$name $sub: ok"
}
touch "$work/refused"
for name in one two gas coarse unit tiny huge; do
  run "$name" structure structure
  run "$name" sq sq
  run "$name" chi chi --reference "$work/$name.dump"
  run "$name" dense modes --method dense --quiet
  run "$name" lowest modes --method lowest --nev 20 --quiet
  run "$name" inertia modes --method inertia --quiet
  run "$name" kpm modes --method kpm --kpm-moments 64 --kpm-probes 2 --quiet
done
# A jammed packing at any length scale is analysed, never refused.
refused=$(grep -E '^(unit|tiny|huge) ' "$work/refused" || true)
[ -z "$refused" ] || fail "refused on a valid jammed packing: $refused"
# q up to 20 per length unit on a box of 5e7: a grid of 1e16 wavevectors, refused.
run huge sq_absolute sq --qmax 20
grep -q "lower q_max" "$work/out/huge.sq_absolute.stderr" || fail "a q grid too large to store was not refused"
grep -q "significant digits" "$work/out/coarse.structure.stderr" || fail "6-digit dump not warned about"
grep -q "significant digits" "$work/out/unit.structure.stderr" && fail "17-digit dump warned about"

/usr/bin/python3 - "$work/out" <<'PY'
import csv, sys
import numpy as np
out = sys.argv[1]
def row(name, sub="structure"):
    return next(csv.DictReader(open(f"{out}/{name}.{sub}")))
# Contacts per particle and the rigid network: closed forms for one, two and the gas.
one, two, gas = row("one"), row("two"), row("gas")
assert float(one["Z"]) == 0 and float(one["contacts"]) == 0, one
assert float(two["Z"]) == 1 and float(two["contacts"]) == 1 and float(two["Z_rigid"]) == 0, two
assert float(gas["Z"]) == 0 and float(gas["energy"]) == 0 and float(gas["pressure"]) == 0, gas
unit = row("unit")
for name, s in (("tiny", 1e-6), ("huge", 1e6)):
    r = row(name)
    for key in ("Z", "Z_rigid", "contacts", "rigid_L", "rigid_S"):
        assert r[key] == unit[key], (name, key, r[key], unit[key])
    for key, power in (("Q6", 0), ("Q6_LL", 0), ("phi", 0), ("pressure", 0), ("energy", 2)):
        a, b = float(r[key]) / s**power, float(unit[key])
        # overlaps δ ~ 1e-2 of coordinates ~ 50: 17 digits keep δ to ~1e-13 relative
        assert abs(a - b) <= 1e-9 * abs(b), (name, key, a, b)
    # The spectrum with k_n = 1 and unit masses does not depend on the length scale.
    ours = np.loadtxt(f"{out}/{name}.dense.0.eigenvalues.csv", delimiter=",", skiprows=1, usecols=1)
    ref = np.loadtxt(f"{out}/unit.dense.0.eigenvalues.csv", delimiter=",", skiprows=1, usecols=1)
    assert ours.shape == ref.shape and np.abs(ours - ref).max() <= 1e-9 * np.abs(ref).max(), name
    ours = np.loadtxt(f"{out}/{name}.lowest.0.eigenvalues.csv", delimiter=",", skiprows=1, usecols=1)
    ref = np.loadtxt(f"{out}/unit.lowest.0.eigenvalues.csv", delimiter=",", skiprows=1, usecols=1)
    assert ours.shape == ref.shape and np.abs(ours - ref).max() <= 1e-9 * np.abs(ref).max(), name
    # DOS bins (edges relative to sqrt(||D||), itself scale-free): exact counts equal, and
    # KPM's estimate (the same probes on the same matrix) equal to round-off.
    for method, rtol in (("inertia", 0.0), ("kpm", 1e-9)):
        ours, ref = (np.loadtxt(f"{out}/{n}.{method}.0.dos.csv", delimiter=",", skiprows=1) for n in (name, "unit"))
        assert ours.shape == ref.shape and np.abs(ours[:, 3] - ref[:, 3]).max() <= rtol * ref[:, 3].max(), (name, method)
    for method in ("dense", "lowest", "inertia", "kpm"):
        frame = row(name, f"{method}.csv")
        for key in ("dofs", "nonzero_modes", "max_relative_residual", "seconds_solve"):
            assert frame[key] != "" and np.isfinite(float(frame[key])), (name, method, key, frame[key])
    # χ against the frame itself is exactly zero.
    chi = row(name, "chi")
    assert float(chi["X"]) == 0 and float(chi["invalid"]) == 0, (name, chi)
    # S as a function of q r_L (the defaults follow r_L).
    sq, sq_ref = (np.loadtxt(f"{out}/{n}.sq", delimiter=",", skiprows=1) for n in (name, "unit"))
    assert sq.shape == sq_ref.shape, name
    assert np.allclose(sq[:, 2] * s, sq_ref[:, 2], rtol=1e-12) and (sq[:, 3] == sq_ref[:, 3]).all(), name
    assert np.abs(sq[:, 7] - sq_ref[:, 7]).max() <= 1e-9 * sq_ref[:, 7].max(), name
print("stability matrix: closed forms and scale invariance hold")
PY
