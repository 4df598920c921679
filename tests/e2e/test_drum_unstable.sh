#!/usr/bin/env bash
# LAMMPS's own examples/granular/in.pour.drum as shipped (3d, pair granular hertz/material
# with Mindlin friction, a JKR species, gravity, a rotating cylinder wall) analysed as the
# frictionless model it is not: with --zmin 3 its matrix has more negative modes than modes
# in alpha's window, so alpha is not reported (nan in the table, valid false in the JSON,
# the reason given); with the default rattler rule (d + 1 = 4) every particle is a rattler,
# and the message names the rule and --zmin. Both exit 0: the spectrum is reported as it is.
set -euo pipefail
lmp=$1 jamvib=$2
example="$(dirname "$(dirname "$lmp")")/lammps/examples/granular/in.pour.drum"
[ -r "$example" ] || { echo "FAIL: $example is missing (cmake/build-lammps.sh keeps the LAMMPS source beside the host build)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
export OPENBLAS_NUM_THREADS=1
cd "$work"
cp "$example" in.drum
echo 'write_dump all custom drum.dump id type x y z radius modify format float %.17g' >> in.drum
"$lmp" -nocite -in in.drum -log none -screen none
law=(--law hertz/material --youngs-modulus 1e5 --poisson-ratio 0.3)

"$jamvib" modes drum.dump -o held "${law[@]}" --zmin 3 --no-dos --quiet
/usr/bin/python3 - <<'PY' || fail "alpha of the unstable drum"
import csv, json
frame = json.load(open("held.json"))["frames"][0]
alpha = frame["alpha"]
assert frame["dofs"] > 0 and frame["negative_modes"] >= alpha["modes_in_window"] > 0, frame
assert alpha["valid"] is False and alpha["alpha"] is None, alpha
assert "not near a stable state" in alpha["note"], alpha["note"]
for shifted in ("alpha_window_shifted_down", "alpha_window_shifted_up"):
    assert frame[shifted]["valid"] is False, frame[shifted]
row = next(csv.DictReader(open("held.csv")))
assert row["alpha"] == "nan" and row["alpha_down"] == "nan" and row["alpha_up"] == "nan", row
PY

"$jamvib" modes drum.dump -o loose "${law[@]}" --no-dos 2> err || fail "the all-rattler drum was refused: $(cat err)"
grep -q "every particle is a rattler under the rattler rule (fewer than 4 contacts, --zmin" err \
  || fail "the all-rattler drum's message: $(cat err)"
echo "drum: ok"
