#!/usr/bin/env bash
# LAMMPS's own examples/pour/in.pour.2d (gran/hertz/history, wall/gran walls, fix pour,
# a shrink-wrapped box, newton off), run as shipped but for the `contacts` keyword added
# to its fix wall/gran commands, with the plugin's styles added, on 1 and 2 MPI ranks:
#   - per-atom Z of compute contactorder/atom equals stock compute contact/atom at every
#     dump step (both exclude wall contacts);
#   - with `walls` (the example's wall/gran fixes), Z equals contact/atom plus the atom's
#     contact flags of those fixes at every dump step, and the last frame has fewer
#     rattlers than without walls (the pile rests on the floor);
#   - rerun of the last dump (radii from write_data) reproduces Z, Q6 and the rattler
#     flags of the run to 1e-12, with and without walls, and χ against that dump as
#     reference is exactly 0.
set -euo pipefail
lmp=$1 plugin=$2 mpiexec=$3
shift 3
mpi_flags=("$@")
examples="$(dirname "$(dirname "$lmp")")/lammps/examples"    # the source build-lammps.sh keeps beside the build
example="$examples/pour/in.pour.2d"
[ -r "$example" ] || { echo "FAIL: $example is missing (cmake/build-lammps.sh keeps the LAMMPS source beside the host build)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
steps=25000 every=5000    # the example's own length
failed=0
for ranks in 1 2; do
  dir="$work/np$ranks"
  mkdir -p "$dir"
  # The example up to its run (our styles and dumps go before it), with `contacts` added to
  # each fix wall/gran: its command is joined from its continuation lines ('&'), so the
  # keyword lands at the end of the command whatever the layout. The rewritten fix
  # commands also go to walls.lmp for the rerun; their IDs to wall_ids.
  /usr/bin/env python3 - "$example" "$dir" <<'PY'
import sys
example, d = sys.argv[1], sys.argv[2]
commands, pending = [], ""
for line in open(example).read().split("\n"):
    if line.rstrip().endswith("&"):
        pending += line.rstrip()[:-1] + " "
        continue
    commands.append(pending + line)
    pending = ""
out, walls, ids = [], [], []
for command in commands:
    words = command.split()
    if words and words[0] == "run":
        continue
    if len(words) > 3 and words[0] == "fix" and words[3].startswith("wall/gran"):
        assert "contacts" not in words, command
        command = " ".join(words + ["contacts"])
        walls.append(command)
        ids.append(words[1])
    out.append(command)
assert ids, "no fix wall/gran in " + example
open(f"{d}/in.pour", "w").write("\n".join(out) + "\n")
open(f"{d}/walls.lmp", "w").write("\n".join(walls) + "\n")
open(f"{d}/wall_ids", "w").write(" ".join(ids) + "\n")
for command in walls:
    print("wall fix: " + command)
PY
  read -r -a wall_ids < "$dir/wall_ids"
  wall_flags=$(printf ' f_%s[1]' "${wall_ids[@]}")
  cat >> "$dir/in.pour" <<LAMMPS
plugin load $plugin
compute co all contactorder/atom
compute stock all contact/atom
compute cow all contactorder/atom walls ${wall_ids[*]}
dump live all custom $every $dir/pour.*.dump id type x y z radius c_co[2] c_stock c_co[1] c_co[5] c_cow[2] c_cow[5] c_cow[1]$wall_flags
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
include $dir/walls.lmp
compute co all contactorder/atom
compute cow all contactorder/atom walls ${wall_ids[*]}
compute na all nonaffine/atom contacts reference file $dir/pour.$steps.dump
dump again all custom 1 $dir/rerun.*.dump id type x y z radius c_co[2] c_co[2] c_co[1] c_co[5] c_na[1] c_na[9] c_cow[2] c_cow[5]
dump_modify again format float %.17g
rerun $dir/pour.$steps.dump dump x y box yes
LAMMPS
  (cd "$dir" && "$mpiexec" -n "$ranks" "${mpi_flags[@]}" "$lmp" -nocite -log none -screen none -in in.rerun)
  /usr/bin/env python3 - "$dir" "$steps" "$every" "$ranks" "${#wall_ids[@]}" <<'PY' || failed=1
import glob, sys
d, steps, every, ranks, nwalls = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], int(sys.argv[5])
def rows(path):
    lines = open(path).read().split("\n")
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
    return {int(l.split()[0]): [float(v) for v in l.split()[1:]] for l in lines[start:] if l.strip()}
bad = 0
frames = sorted(glob.glob(f"{d}/pour.*.dump"))
assert len(frames) == steps // every + 1, frames
touching = checked = on_walls = 0
for path in frames:
    for tag, v in rows(path).items():
        z, stock = v[5], v[6]
        touching += z > 0
        if z != stock:
            bad += 1
            if bad < 5: print(f"{path}: atom {tag}: contactorder Z {z}, contact/atom {stock}")
        # Columns after c_co[5]: Z and rattler with walls, Q6 with walls, one flag per wall fix.
        z_walls, q_walls, flags = v[9], v[11], v[12:12 + nwalls]
        checked += 1
        on_walls += sum(flags) > 0
        if z_walls != stock + sum(flags) or q_walls != v[7]:
            bad += 1
            if bad < 5: print(f"{path}: atom {tag}: Z with walls {z_walls}, contact/atom {stock} + wall flags {flags}; "
                              f"Q6 with walls {q_walls}, without {v[7]}")
print(f"np{ranks}: Z with walls == contact/atom + wall flags checked for {checked} atom-frames "
      f"({on_walls} touching a wall)")
live, again = rows(f"{d}/pour.{steps}.dump"), rows(f"{d}/rerun.{steps}.dump")
assert len(live) > 500 and set(live) == set(again), (len(live), len(again))
rattlers = sum(v[8] for v in live.values())
rattlers_walls = sum(v[10] for v in live.values())
print(f"np{ranks}: last frame, {len(live)} atoms: {rattlers:.0f} rattlers without walls, "
      f"{rattlers_walls:.0f} with walls (asserting with < without)")
if not rattlers_walls < rattlers:
    bad += 1
    print(f"np{ranks}: walls do not reduce the rattlers")
for tag in live:
    a, b = live[tag], again[tag]
    # live: Z 5, Q6 7, rattler 8, Z with walls 9, rattler with walls 10; rerun: the same
    # first three, then the walls' Z and rattler at 11 and 12.
    for k, r, name in ((5, 5, "Z"), (7, 7, "Q6"), (8, 8, "rattler"), (9, 11, "Z with walls"),
                       (10, 12, "rattler with walls")):
        if abs(a[k] - b[r]) > 1e-12 * (1 + abs(a[k])):
            bad += 1
            if bad < 10: print(f"atom {tag}: {name} run {a[k]} rerun {b[r]}")
    if b[9] != 0.0:
        bad += 1
        if bad < 10: print(f"atom {tag}: chi against its own frame {b[9]}")
valid = sum(v[10] for v in again.values())
print(f"np{ranks}: {len(frames)} frames, {touching} atom-frames in contact, {valid:.0f} valid chi, {bad} mismatches")
sys.exit(1 if bad or touching == 0 or valid == 0 else 0)
PY
done
exit $failed
