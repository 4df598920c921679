#!/usr/bin/env bash
# LAMMPS's own examples/pour/in.pour.2d (gran/hertz/history k_n = 4000, fix wall/gran side
# walls and floor, boundary f fm p, gravity, a poured pile) analysed end to end with jamvib,
# as docs/analyzer.md's "Analyse your own granular run" describes:
#   1. as shipped (frictional), the wall fixes given `contacts`: `jamvib structure` with the
#      Hertzian law and both wall fixes gives per atom Z = stock contact/atom + the fixes'
#      contact flags exactly; walls hold many more discs in the rigid network than without
#      them; `jamvib modes` analyses the pile without refusal, the same spectrum on 1 and 2
#      ranks (counts exactly, eigenvalues to 1e-10 of ‖D‖);
#   2. the same pour frictionless (xmu 0) and at rest (velocities zeroed, so no damping
#      force): the per-atom stress equals LAMMPS's compute stress/atom NULL pair and the
#      pressure tensor compute pressure NULL virial, to 1e-10 of their largest entry (the
#      same forces summed in another order; the dump carries 17 digits).
set -euo pipefail
lmp=$1 jamvib=$2 mpiexec=$3
shift 3
mpi_flags=("$@")
example="$(dirname "$(dirname "$lmp")")/lammps/examples/pour/in.pour.2d"
[ -r "$example" ] || { echo "FAIL: $example is missing (cmake/build-lammps.sh keeps the LAMMPS source beside the host build)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
columns="id type x y z radius c_stock f_xwalls[1] f_xwalls[5] f_xwalls[6] f_xwalls[7] f_ywalls[1] f_ywalls[5] f_ywalls[6] f_ywalls[7] c_sa[1] c_sa[2] c_sa[4]"
walls=(--law hertz --kn 4000 --wall-fix xwalls --wall-fix ywalls)

pour() {  # DIR FRICTION: the example with contacts on its walls, its run, then the analysed frame
  local dir=$1 friction=$2
  mkdir -p "$dir"
  sed -e "/^run/d" -e "s/xplane 0 100/xplane 0 100 contacts/" -e "s/yplane 0 NULL/yplane 0 NULL contacts/" \
      -e "s/^pair_style\(.*\) 0\.5 0$/pair_style\1 $friction 0/" "$example" > "$dir/in.pour"
  grep -q "contacts" "$dir/in.pour" && grep -q "NULL $friction 0$" "$dir/in.pour" || { echo "FAIL: the example changed"; exit 1; }
  cat >> "$dir/in.pour" <<LAMMPS
compute stock all contact/atom
compute sa all stress/atom NULL pair
compute press all pressure NULL virial
run 25000
velocity all set 0.0 0.0 0.0
run 0 post no
write_dump all custom $dir/pour.dump $columns modify format float %.17g
print "\$(c_press[1]:%.17g) \$(c_press[2]:%.17g) \$(c_press[4]:%.17g)" file $dir/pressure.txt
LAMMPS
  (cd "$dir" && "$lmp" -nocite -log none -screen none -in in.pour)
}

pour "$work/frictional" 0.5
pour "$work/frictionless" 0.0
f="$work/frictional"
"$jamvib" structure "$f/pour.dump" -o "$f/walls.csv" "${walls[@]}" --dump "$f/atoms.dump" --quiet
"$jamvib" structure "$f/pour.dump" -o "$f/bare.csv" --law hertz --kn 4000 --quiet
for ranks in 1 2; do
  "$mpiexec" -n "$ranks" "${mpi_flags[@]}" "$jamvib" modes "$f/pour.dump" -o "$f/modes.np$ranks" "${walls[@]}" --quiet
done
g="$work/frictionless"
"$jamvib" structure "$g/pour.dump" -o "$g/walls.csv" "${walls[@]}" --dump "$g/atoms.dump" --quiet

/usr/bin/python3 - "$f" "$g" <<'PY'
import csv, json, sys
frictional, frictionless = sys.argv[1:3]
failures = []
def atoms(path):
    lines = open(path).read().split("\n")
    header = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    names = lines[header].split()[2:]
    return {int(l.split()[0]): dict(zip(names, map(float, l.split()))) for l in lines[header + 1:] if l.strip()}
def rows(path):
    return list(csv.DictReader(open(path)))
# 1. Z with walls, rattlers, the spectrum on 1 and 2 ranks.
dump = atoms(f"{frictional}/pour.dump")
ours = atoms(f"{frictional}/atoms.dump")  # jamvib structure --dump: Z is its Coordination column
mismatched = sum(ours[i]["Coordination"] != a["c_stock"] + a["f_xwalls[1]"] + a["f_ywalls[1]"] for i, a in dump.items())
on_walls = sum(a["f_xwalls[1]"] + a["f_ywalls[1]"] for a in dump.values())
walled, bare = rows(f"{frictional}/walls.csv")[0], rows(f"{frictional}/bare.csv")[0]
print(f"pour: {len(dump)} discs, {on_walls:.0f} wall contacts; Z = contact/atom + wall flags: {mismatched} mismatches; "
      f"rigid fraction {float(walled['rigid_L']):.3f} with walls, {float(bare['rigid_L']):.3f} without")
if len(dump) != 1000 or on_walls < 50 or mismatched:
    failures.append("Z with walls")
if float(walled["wall_contacts"]) != on_walls or not float(walled["rigid_L"]) > 5 * float(bare["rigid_L"]):
    failures.append("wall contacts or rigid fraction")
one, two = (json.load(open(f"{frictional}/modes.np{r}.json"))["frames"][0] for r in (1, 2))
print(f"modes: {one['method']}, {one['dofs']} dofs, {one['zero_modes']} zero and {one['negative_modes']} negative modes, "
      f"{one['contacts']} contacts, law {json.load(open(f'{frictional}/modes.np1.json'))['options']['contacts']['law']}")
if one["dofs"] < 500 or one["contacts"] != float(walled["contacts"]):
    failures.append("modes size")
for key in ("dofs", "zero_modes", "negative_modes", "contacts", "rattlers_removed"):
    if one[key] != two[key]:
        failures.append(f"modes {key} differs between 1 and 2 ranks: {one[key]} vs {two[key]}")
values = [(float(a["lambda"]), float(b["lambda"])) for a, b in zip(rows(f"{frictional}/modes.np1.25000.eigenvalues.csv"),
                                                                   rows(f"{frictional}/modes.np2.25000.eigenvalues.csv"))]
spread = max(abs(a - b) for a, b in values) / one["matrix_norm_inf"]
print(f"eigenvalues on 1 and 2 ranks: {len(values)}, max difference {spread:.1e} of ||D||")
if not values or spread > 1e-10:
    failures.append("eigenvalues differ between rank counts")
# 2. Stress and pressure of the frictionless pour at rest against LAMMPS.
dump = atoms(f"{frictionless}/pour.dump")
ours = atoms(f"{frictionless}/atoms.dump")
pairs = (("c_stress[1]", "c_sa[1]"), ("c_stress[2]", "c_sa[2]"), ("c_stress[4]", "c_sa[4]"))
scale = max(abs(a[c]) for a in dump.values() for _, c in pairs)
worst = max(abs(ours[i][k] - a[c]) for i, a in dump.items() for k, c in pairs) / scale
lammps = [float(v) for v in open(f"{frictionless}/pressure.txt").read().split()]
table = rows(f"{frictionless}/walls.csv")[0]
mine = [float(table[k]) for k in ("pxx", "pyy", "pxy")]
pressure = max(abs(a - b) for a, b in zip(mine, lammps)) / max(abs(v) for v in lammps)
print(f"frictionless pour at rest: stress/atom max difference {worst:.1e}, pressure tensor {pressure:.1e} (relative)")
if not scale > 0 or worst > 1e-10 or pressure > 1e-10:
    failures.append("stress or pressure differs from LAMMPS")
for failure in failures:
    print("FAIL:", failure)
sys.exit(1 if failures else 0)
PY
