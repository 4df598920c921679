#!/usr/bin/env bash
# `jamvib modes` end to end on a packing at force balance: every output is written and
# consistent (the DOS counts sum to the nonzero modes, the exported matrix has the
# eigenvalues written beside it), 1 and 2 MPI ranks and both ways of spreading the work
# give the same table (timings aside), and bad requests fail with one clear line before
# any output appears.
set -euo pipefail
jamvib=$1 dump=$2 mpiexec=$3
shift 3
mpi_flags=("$@")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# Two frames: the packing and a copy at timestep 7, which comes first (frames go in
# timestep order).
cp "$dump" "$work/a.dump"
sed '2s/.*/7/' "$dump" > "$work/b.dump"

"$jamvib" modes "$work/a.dump" "$work/b.dump" -o "$work/one" --method dense --export-matrix "$work/one" --quiet
for f in one.csv one.json one.7.dos.csv one.7.eigenvalues.csv one.7.mtx; do
  [[ -s "$work/$f" ]] || fail "missing $f"
done
step=$(awk -F, 'NR == 2 {print $1}' "$work/one.csv")
[[ -s "$work/one.$step.dos.csv" ]] || fail "missing one.$step.dos.csv"

/usr/bin/python3 - "$work" "$step" <<'PY'
import csv, json, sys
import numpy as np, scipy.io
work, step = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(f"{work}/one.csv")))
assert len(rows) == 2, rows
row = rows[0]
dos = list(csv.DictReader(open(f"{work}/one.{step}.dos.csv")))
total = sum(int(b["count"]) for b in dos)
summary = json.load(open(f"{work}/one.json"))["frames"][0]
below = summary["dos"]["below"]
assert total + below == int(row["nonzero_modes"]), (total, below, row["nonzero_modes"])
assert int(row["zero_modes"]) == 2 and int(row["negative_modes"]) == 0, row
# g integrates to the fraction of nonzero modes inside the bins.
integral = sum(float(b["g"]) * (float(b["omega_hi"]) - float(b["omega_lo"])) for b in dos)
assert abs(integral - total / int(row["nonzero_modes"])) < 1e-12, integral
# The exported matrix has the eigenvalues written beside it (numpy's LAPACK: same OpenBLAS).
matrix = scipy.io.mmread(f"{work}/one.{step}.mtx").toarray()
assert np.abs(matrix - matrix.T).max() <= 1e-15 * np.abs(matrix).max()
mine = np.loadtxt(f"{work}/one.{step}.eigenvalues.csv", delimiter=",", skiprows=1, usecols=1)
reference = np.linalg.eigvalsh(matrix)
error = np.abs(mine - reference).max() / np.abs(reference).max()
assert error < 1e-13, error
PY

# Same tables up to rounding: OpenBLAS's thread count (not the matrix) changes with the
# rank count, so LAPACK's sums run in another order; 1e-10 of each column's scale.
same_table() {
  /usr/bin/python3 - "$1" "$2" <<'PY' || fail "$3"
import csv, sys
a, b = (list(csv.DictReader(open(p))) for p in sys.argv[1:3])
assert len(a) == len(b), (len(a), len(b))
for name in a[0]:
    if name.startswith("seconds"):
        continue
    try:
        # an undefined value (nan) in both tables is the same value
        x = [float(r[name]) if r[name] not in ("", "nan") else 0.0 for r in a]
        y = [float(r[name]) if r[name] not in ("", "nan") else 0.0 for r in b]
    except ValueError:
        assert [r[name] for r in a] == [r[name] for r in b], name
        continue
    scale = max(max(abs(v) for v in x), 1e-300)
    assert all(abs(u - v) <= 1e-10 * scale for u, v in zip(x, y)), (name, x, y)
PY
}
"$mpiexec" -n 2 "${mpi_flags[@]}" "$jamvib" modes "$work/a.dump" "$work/b.dump" -o "$work/two" --method dense --quiet
"$mpiexec" -n 2 "${mpi_flags[@]}" "$jamvib" modes "$work/a.dump" "$work/b.dump" -o "$work/frames" --method dense \
  --distribute frames --quiet
same_table "$work/one.csv" "$work/two.csv" "1 and 2 ranks differ"
same_table "$work/one.csv" "$work/frames.csv" "--distribute frames differs"
# inertia counts the same bins as dense on 2 ranks.
"$mpiexec" -n 2 "${mpi_flags[@]}" "$jamvib" modes "$work/b.dump" -o "$work/inertia" --method inertia --quiet
diff <(cut -d, -f1-5 "$work/one.$step.dos.csv") <(cut -d, -f1-5 "$work/inertia.$step.dos.csv") || fail "inertia bins differ"
# --no-dos: the same table (alpha and the counts from the same factorisations), no DOS
# file, and only the factorisations alpha's three windows and the zero/negative counts
# need: 2 + the distinct grid edges of the windows [k_a - o, k_b + o] (o bins an octave).
"$mpiexec" -n 2 "${mpi_flags[@]}" "$jamvib" modes "$work/b.dump" -o "$work/nodos" --method inertia --no-dos --quiet
same_table "$work/inertia.csv" "$work/nodos.csv" "--no-dos changes the table"
[[ ! -e "$work/nodos.$step.dos.csv" ]] || fail "--no-dos wrote a DOS file"
/usr/bin/python3 - "$work" <<'PY' || fail "--no-dos factorisations"
import json, math, sys
work = sys.argv[1]
full = json.load(open(f"{work}/inertia.json"))["frames"][0]
lean = json.load(open(f"{work}/nodos.json"))["frames"][0]
assert "dos" in full and "dos" not in lean, (full.keys(), lean.keys())
octave = round(10 * math.log10(2))  # the default grid: 10 bins per decade
edges = len(lean["alpha"]["edges"]) + 2 * octave
assert lean["factorisations"] <= 2 + edges, (lean["factorisations"], edges)
assert lean["factorisations"] < full["factorisations"], (lean["factorisations"], full["factorisations"])
PY
# target writes eigenvectors per atom, one row per atom and mode.
"$jamvib" modes "$work/b.dump" -o "$work/target" --method target --target-omega 0.05 --nev 3 --quiet
atoms=$(awk 'NR == 4 {print $1}' "$dump")
lines=$(($(wc -l < "$work/target.$step.modes.csv") - 1))
[[ $lines -eq $((3 * atoms)) ]] || fail "modes file has $lines rows, expected $((3 * atoms))"

# Bad requests: non-zero exit, one line naming the problem, no output files.
expect_error() {
  local pattern=$1
  shift
  local out
  if out=$("$jamvib" "$@" 2>&1); then fail "accepted: $*"; fi
  grep -q -- "$pattern" <<< "$out" || fail "message for '$*' lacks '$pattern': $out"
}
expect_error "target-omega" modes "$work/a.dump" -o "$work/bad1" --method target --target-omega -0.1
expect_error "window" modes "$work/a.dump" -o "$work/bad2" --method window
expect_error "GiB" modes "$work/a.dump" -o "$work/bad3" --method dense --memory-limit 1e-6
expect_error "unknown-option" modes "$work/a.dump" -o "$work/bad4" --unknown-option
expect_error "no such dump file" modes "$work/missing.dump" -o "$work/bad5"
expect_error "method" modes "$work/a.dump" -o "$work/bad6" --method qr
expect_error "kpm-moments must be even" modes "$work/a.dump" -o "$work/bad7" --method kpm --kpm-moments 101
expect_error "kpm-moments must be even, from 2 to 1048576" modes "$work/a.dump" -o "$work/bad8" --method kpm --kpm-moments 4000000
expect_error "kpm-probes" modes "$work/a.dump" -o "$work/bad9" --method kpm --kpm-probes 0
expect_error "drop --keep-rattlers" modes "$work/a.dump" -o "$work/bad10" --method kpm --keep-rattlers
expect_error "nothing to compute" modes "$work/a.dump" -o "$work/bad11" --method kpm --no-dos
expect_error "do not apply" modes "$work/a.dump" -o "$work/bad12" --no-dos --bins 12
# (grep without -q reads all of ls's output: no SIGPIPE for pipefail to hide a match behind)
leftover=$(ls "$work" | grep '^bad' || true)
[ -z "$leftover" ] || fail "a failed run left output: $leftover"
echo "modes CLI: all checks passed"
