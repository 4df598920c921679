#!/usr/bin/env bash
# jamvib's analytic dynamical matrix against stock LAMMPS's (PHONON dynamical_matrix,
# central finite differences of the forces, displacement δ = 1e-6, binary output) on the
# same packing at force balance, every rattler kept. The finite difference is exact to
# O(δ²)·|U'''| (~1e-12 here) plus rounding ~ε|f|/δ (~1e-10); pairs whose gap or overlap is
# within 10δ of contact are left out (the difference would straddle the kink of the
# contact law) and counted. Agreement must hold to 1e-8 of the largest entry.
set -euo pipefail
lmp=$1 jamvib=$2 dump=$3 input=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
step=$(sed -n 2p "$dump")
(cd "$work" && "$lmp" -in "$input" -var in "$dump" -var step "$step" -var out "$work/lammps.bin" -log none -screen none)
"$jamvib" modes "$dump" -o "$work/ours" --method inertia --bins 1 --keep-rattlers --alpha-estimator none --export-matrix "$work/ours" --quiet
/usr/bin/python3 - "$dump" "$work/lammps.bin" "$work/ours.$step.mtx" <<'PY'
import sys
import numpy as np
import scipy.io
dump, lammps_path, ours_path = sys.argv[1:4]
lines = open(dump).read().split("\n")
box = [float(v) for v in lines[5].split()[:2]], [float(v) for v in lines[6].split()[:2]]
length = np.array([box[0][1] - box[0][0], box[1][1] - box[1][0]])
header = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
names = lines[header].split()[2:]
atoms = [dict(zip(names, line.split())) for line in lines[header + 1:] if line.strip()]
ids = [int(a["id"]) for a in atoms]
x = np.array([[float(a["x"]), float(a["y"])] for a in atoms])
r = np.array([float(a["radius"]) for a in atoms])
n = len(atoms)
lammps = np.fromfile(lammps_path, dtype=np.float64)
assert lammps.size == 9 * n * n, (lammps.size, n)
lammps = lammps.reshape(3 * n, 3 * n)
order = [3 * (i - 1) + a for i in ids for a in range(2)]  # LAMMPS: atoms by id, x y z
lammps = lammps[np.ix_(order, order)]
ours = scipy.io.mmread(ours_path).toarray()
assert ours.shape == lammps.shape, (ours.shape, lammps.shape)
# Pairs within 10 delta of touching (in either sense) are excluded.
delta = 1e-6
excluded = np.zeros((n, n), dtype=bool)
for i in range(n):
    d = x - x[i]
    d -= length * np.round(d / length)
    gap = np.hypot(d[:, 0], d[:, 1]) - (r + r[i])
    near = np.abs(gap) < 10 * delta
    near[i] = False
    excluded[i, near] = True
block = np.repeat(np.repeat(excluded, 2, axis=0), 2, axis=1)
rows = block.any(axis=1)
mask = ~(rows[:, None] | rows[None, :])
scale = np.abs(ours).max()
error = np.abs(ours - lammps)[mask].max() / scale
print(f"dynamical matrix vs LAMMPS dynamical_matrix: max |difference| / max |D| = {error:.2e} "
      f"({int(excluded.sum() // 2)} near-contact pairs left out, {n} atoms)")
assert mask.mean() > 0.9, "too many near-contact pairs left out"
assert error < 1e-8, error
PY
