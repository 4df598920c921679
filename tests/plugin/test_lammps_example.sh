#!/usr/bin/env bash
# LAMMPS's own examples/pour/in.pour.2d (gran/hertz/history, wall/gran walls, fix pour,
# a shrink-wrapped box, newton off), run as shipped with the plugin's styles added, on 1
# and 2 MPI ranks:
#   - per-atom Z of compute contactorder/atom equals stock compute contact/atom at every
#     dump step (both exclude wall contacts);
#   - rerun of the last dump (radii from write_data) reproduces Z, Q6 and the rattler
#     flags of the run to 1e-12, and χ against that dump as reference is exactly 0.
set -euo pipefail
lmp=$1 plugin=$2 mpiexec=$3
shift 3
mpi_flags=("$@")
examples="$(dirname "$(dirname "$lmp")")/lammps-4Feb2025/examples"
example="$examples/pour/in.pour.2d"
[ -r "$example" ] || { echo "FAIL: $example is missing (cmake/build-lammps.sh keeps the LAMMPS source beside the host build)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
steps=25000 every=5000    # the example's own length
failed=0
for ranks in 1 2; do
  dir="$work/np$ranks"
  mkdir -p "$dir"
  # The example unchanged up to its run, which is shortened; our styles and dumps before it.
  sed -e "/^run/d" "$example" > "$dir/in.pour"
  cat >> "$dir/in.pour" <<LAMMPS
plugin load $plugin
compute co all contactorder/atom
compute stock all contact/atom
dump live all custom $every $dir/pour.*.dump id type x y z radius c_co[2] c_stock c_co[1] c_co[5]
dump_modify live format float %.17g
run $steps
write_data $dir/final.data
LAMMPS
  (cd "$dir" && "$mpiexec" -n "$ranks" "${mpi_flags[@]}" "$lmp" -nocite -log none -screen none -in in.pour)
  cat > "$dir/in.rerun" <<LAMMPS
plugin load $plugin
dimension 2
atom_style sphere
boundary f fm p
newton off
comm_modify vel yes
read_data $dir/final.data
neighbor 0.2 bin
pair_style gran/hertz/history 4000.0 NULL 100.0 NULL 0.5 0
pair_coeff * *
compute co all contactorder/atom
compute na all nonaffine/atom contacts reference file $dir/pour.$steps.dump
dump again all custom 1 $dir/rerun.*.dump id type x y z radius c_co[2] c_co[2] c_co[1] c_co[5] c_na[1] c_na[9]
dump_modify again format float %.17g
rerun $dir/pour.$steps.dump dump x y box yes
LAMMPS
  (cd "$dir" && "$mpiexec" -n "$ranks" "${mpi_flags[@]}" "$lmp" -nocite -log none -screen none -in in.rerun)
  /usr/bin/env python3 - "$dir" "$steps" "$every" "$ranks" <<'PY' || failed=1
import glob, sys
d, steps, every, ranks = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
def rows(path):
    lines = open(path).read().split("\n")
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    return {int(l.split()[0]): [float(v) for v in l.split()[1:]] for l in lines[start:] if l.strip()}
bad = 0
frames = sorted(glob.glob(f"{d}/pour.*.dump"))
assert len(frames) == steps // every + 1, frames
touching = 0
for path in frames:
    for tag, v in rows(path).items():
        z, stock = v[5], v[6]
        touching += z > 0
        if z != stock:
            bad += 1
            if bad < 5: print(f"{path}: atom {tag}: contactorder Z {z}, contact/atom {stock}")
live, again = rows(f"{d}/pour.{steps}.dump"), rows(f"{d}/rerun.{steps}.dump")
assert len(live) > 500 and set(live) == set(again), (len(live), len(again))
for tag in live:
    a, b = live[tag], again[tag]
    for k, name in ((5, "Z"), (7, "Q6"), (8, "rattler")):
        if abs(a[k] - b[k]) > 1e-12 * (1 + abs(a[k])):
            bad += 1
            if bad < 10: print(f"atom {tag}: {name} run {a[k]} rerun {b[k]}")
    if b[9] != 0.0:
        bad += 1
        if bad < 10: print(f"atom {tag}: chi against its own frame {b[9]}")
valid = sum(v[10] for v in again.values())
print(f"np{ranks}: {len(frames)} frames, {touching} atom-frames in contact, {valid:.0f} valid chi, {bad} mismatches")
sys.exit(1 if bad or touching == 0 or valid == 0 else 0)
PY
done
exit $failed
