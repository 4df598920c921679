#!/usr/bin/env bash
# Every table the analyzer writes loads as it is: structure, sq,
# chi (per frame and per atom), modes (dense with and without eigenvectors, inertia:
# PREFIX.csv, dos, eigenvalues, modes), alpha, on a packing at force balance and on a
# compression-decompression cycle of it (jamming's input). Each CSV loads with
# numpy.genfromtxt(names=True) and numpy.loadtxt over its numeric columns, has no empty
# field (an undefined value is nan), and the "units" its JSON summary gives name exactly
# its header's columns. Progress: nothing on stderr by default when stderr is a file;
# with --progress whole lines, no \r.
set -euo pipefail
jamvib=$1 dump=$2 mpiexec=$3
shift 3
mpi_flags=("$@")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$work"

# The cycle: the packing scaled from phi = 0.88/1.06^2 up to 0.88/0.97^2 and back, with
# velocities and masses (so that kinetic_energy and ke_pe are defined), one dump.
/usr/bin/python3 - "$dump" cycle.dump <<'PY'
import random, sys
lines = open(sys.argv[1]).read().split("\n")
box = [tuple(map(float, lines[5 + d].split()[:2])) for d in range(3)]
names = lines[8].split()[2:]
atoms = [dict(zip(names, l.split())) for l in lines[9:] if l.strip()]
scales = [1.06 - 0.0075 * k for k in range(13)]
scales += scales[-2::-1]
rng = random.Random(7)
with open(sys.argv[2], "w") as out:
    for frame, s in enumerate(scales):
        out.write(f"ITEM: TIMESTEP\n{1000 * frame}\nITEM: NUMBER OF ATOMS\n{len(atoms)}\nITEM: BOX BOUNDS pp pp pp\n")
        for d, (lo, hi) in enumerate(box):
            out.write(f"{lo * s if d < 2 else lo!r} {hi * s if d < 2 else hi!r}\n")
        out.write("ITEM: ATOMS id type x y radius vx vy mass\n")
        for a in atoms:
            out.write(f"{a['id']} {a['type']} {float(a['x']) * s!r} {float(a['y']) * s!r} {a['radius']} "
                      f"{rng.gauss(0, 1e-3)!r} {rng.gauss(0, 1e-3)!r} 1.0\n")
PY

step=$(sed -n 2p "$dump")
# Every run here writes to files with stderr redirected to a file: no progress, and with
# --progress lines without \r.
quiet_run() {  # NAME ARGS...: jamvib ARGS with stderr in NAME.err, which must stay empty
  local name=$1
  shift
  "$jamvib" "$@" > "$name.out" 2> "$name.err" || { cat "$name.err" >&2; fail "jamvib $*"; }
  [ ! -s "$name.err" ] || fail "jamvib $* printed on stderr, which is not a terminal: $(head -3 "$name.err")"
}
progress_run() {  # NAME PATTERN ARGS...: jamvib ARGS --progress; NAME.err holds PATTERN, no \r
  local name=$1 pattern=$2
  shift 2
  "$jamvib" "$@" --progress > "$name.out" 2> "$name.err" || { cat "$name.err" >&2; fail "jamvib $* --progress"; }
  grep -q -- "$pattern" "$name.err" || fail "jamvib $* --progress: no '$pattern' on stderr: $(head -3 "$name.err")"
  if grep -q $'\r' "$name.err"; then fail "jamvib $* --progress wrote \\r into a file"; fi
  "$jamvib" "$@" --progress --quiet > /dev/null 2> "$name.quiet.err" || fail "jamvib $* --progress --quiet"
  [ ! -s "$name.quiet.err" ] || fail "jamvib $* --progress --quiet printed: $(head -3 "$name.quiet.err")"
}

quiet_run structure structure "$dump" -o structure.csv
quiet_run cycle structure cycle.dump -o cycle.csv
progress_run cycle_progress "structure: frame 3" structure cycle.dump -o cycle_progress.csv
cmp -s cycle.csv cycle_progress.csv || fail "--progress changed the structure table"
"$jamvib" jamming cycle.csv -o jamming.json > /dev/null 2> jamming.err || { cat jamming.err >&2; fail "jamming"; }
[ ! -s jamming.err ] || fail "jamming printed on stderr: $(cat jamming.err)"
quiet_run sq sq "$dump" -o sq.csv
quiet_run chi chi cycle.dump --reference "$dump" -o chi.csv --per-atom chi_atoms
progress_run chi_progress "chi: frame 3" chi cycle.dump --reference "$dump" -o chi_progress.csv
quiet_run dense modes "$dump" -o dense --method dense
quiet_run vectors modes "$dump" -o vectors --method dense --vectors --nev 4
quiet_run inertia modes "$dump" -o inertia --method inertia
# The cycle's loose frames have no modes and its scaled ones are off force balance, which
# modes says per frame ("jamvib: step ...": not progress, said without --progress too);
# nothing else.
"$jamvib" modes cycle.dump -o cycle_modes --method inertia 2> cycle_modes.err || fail "modes on the cycle"
if grep -v '^jamvib: \(warning: \)\?step [0-9]*: ' cycle_modes.err; then fail "modes on the cycle: progress in a file"; fi
grep -q 'no vibrational modes' cycle_modes.err || fail "modes on the cycle: every frame has modes (the test's premise)"
progress_run modes_progress "modes: step $step: dense" modes "$dump" -o modes_progress --method dense
# Two ranks: rank 0 alone says how far it got, in whole lines.
"$mpiexec" -n 2 "${mpi_flags[@]}" "$jamvib" structure cycle.dump -o cycle2.csv --progress 2> cycle2.err > /dev/null \
  || { cat cycle2.err >&2; fail "structure on 2 ranks"; }
if grep -q $'\r' cycle2.err; then fail "structure on 2 ranks wrote \\r into a file"; fi
[ "$(grep -c 'frames$' cycle2.err)" -eq 1 ] || fail "structure on 2 ranks: not one final line: $(cat cycle2.err)"
"$jamvib" alpha cycle_modes.csv --jamming jamming.json -o alpha.json > /dev/null 2> alpha.err \
  || { cat alpha.err >&2; fail "alpha"; }

/usr/bin/python3 - "$step" <<'PY'
import csv, glob, json, sys
import numpy as np
step = sys.argv[1]
tables = []  # (CSV path, units of its columns)
def summary(path):
    return json.load(open(path))
def add(path, units):
    tables.append((path, units))
s = summary("structure.json")
add("structure.csv", s["units"])
c = summary("cycle.json")
add("cycle.csv", c["units"])
add("sq.csv", summary("sq.json")["units"])
x = summary("chi.json")
add("chi.csv", x["units"])
for k in range(25):
    add(f"chi_atoms.{1000 * k}.csv", x["tables"]["per_atom"]["units"])
for prefix in ("dense", "vectors", "inertia", "cycle_modes"):
    m = summary(f"{prefix}.json")
    add(f"{prefix}.csv", m["units"])
    frames = {str(f["timestep"]) for f in m["frames"]}
    for kind, table in m["tables"].items():
        assert table["files"] == f"{prefix}.<step>.{kind}.csv", table["files"]
        # (a frame without modes has no DOS)
        files = glob.glob(table["files"].replace("<step>", "*"))
        assert files and {f.split(".")[-3] for f in files} <= frames, (prefix, kind, files)
        for path in files:
            add(path, table["units"])
kinds = {prefix: set(summary(f"{prefix}.json")["tables"]) for prefix in ("dense", "vectors", "inertia")}
assert kinds == {"dense": {"dos", "eigenvalues"}, "vectors": {"dos", "eigenvalues", "modes"}, "inertia": {"dos"}}, kinds
add("alpha.csv", summary("alpha.json")["units"])
assert len(tables) >= 45, len(tables)

undefined = {}  # column -> how many nan fields, over every table
for path, units in tables:
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle))
    header, body = rows[0], rows[1:]
    assert body, (path, "no rows")
    assert len(set(header)) == len(header), (path, header)
    assert set(units) == set(header) and len(units) == len(header), (path, sorted(set(units) ^ set(header)))
    assert all(isinstance(u, str) and u for u in units.values()), (path, units)
    for number, row in enumerate(body, start=2):
        assert len(row) == len(header), (path, number, row)
        for name, field in zip(header, row):
            assert field != "", (path, number, name, "empty field")
            assert field.strip() == field and field not in ("-nan", "NaN", "NAN"), (path, number, name, field)
            if field == "nan":
                undefined[name] = undefined.get(name, 0) + 1
    text = [k for k, name in enumerate(header) if units[name].startswith("text")]
    numeric = [k for k in range(len(header)) if k not in text]
    for k in numeric:  # every field of a numeric column is a number (nan included)
        [float(row[k]) for row in body]
    loaded = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")
    assert loaded.dtype.names == tuple(header), (path, loaded.dtype.names)
    assert np.atleast_1d(loaded).shape == (len(body),), (path, loaded.shape)
    as_float = np.genfromtxt(path, delimiter=",", names=True)
    assert np.atleast_1d(as_float).shape == (len(body),), path
    values = np.loadtxt(path, delimiter=",", skiprows=1, usecols=numeric, ndmin=2)
    assert values.shape == (len(body), len(numeric)), (path, values.shape)
    for k, column in enumerate(numeric):  # what loadtxt read is what genfromtxt read
        a, b = values[:, k], np.atleast_1d(as_float)[header[column]]
        assert np.array_equal(a, b, equal_nan=True), (path, header[column])
    text_check = {name: units[name] for name in (header[k] for k in text)}
    assert set(text_check) <= {"branch", "method"}, (path, text_check)

# The undefined values are where they are expected, and only there: no time header, no
# velocities in the single frame, dense without eigenvectors has no residuals.
s_row = next(csv.DictReader(open("structure.csv")))
assert s_row["time"] == "nan" and s_row["kinetic_energy"] == "nan" and s_row["ke_pe"] == "nan", s_row
for r in csv.DictReader(open("cycle.csv")):
    assert float(r["kinetic_energy"]) > 0 and float(r["ke_pe"]) > 0 or float(r["energy"]) == 0, r
e = np.genfromtxt(f"dense.{step}.eigenvalues.csv", delimiter=",", names=True)
assert np.isnan(e["relative_residual"]).all() and np.isfinite(e["lambda"]).all(), "dense without vectors: residuals"
v = np.genfromtxt(f"vectors.{step}.eigenvalues.csv", delimiter=",", names=True)
assert np.isfinite(v["relative_residual"]).all() and v["relative_residual"].max() < 1e-10, v["relative_residual"].max()
dense_row = next(csv.DictReader(open("dense.csv")))
assert dense_row["alpha"] != "nan" and np.isfinite(float(dense_row["alpha"])), dense_row
allowed = {"time", "kinetic_energy", "ke_pe", "relative_residual", "omega_lowest", "alpha", "alpha_error",
           "alpha_lower", "alpha_upper", "alpha_down", "alpha_down_error", "alpha_up", "alpha_up_error",
           "max_relative_residual", "orthogonality_loss"}
assert set(undefined) <= allowed, undefined
assert {"time", "kinetic_energy", "relative_residual"} <= set(undefined), undefined
print(f"tables load: {len(tables)} tables; nan in {sorted(undefined)}")
PY
echo "tables load: all checks passed"
