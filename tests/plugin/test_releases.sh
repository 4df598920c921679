#!/usr/bin/env bash
# The plugin across LAMMPS releases: given build folders of jamvib, each configured against
# another host LAMMPS (the default `build/` against 4Feb2025, `build-lammps-29Sep2021/`,
# `build-lammps-4Jul2026/`: cmake --workflow --preset lammps-<release>),
#   - one input with all three styles (fix deform/cosine squeezing a packing read from a
#     data file, then a deterministic displacement; compute contactorder/atom and
#     compute nonaffine/atom), run in each release on 1 and 2 ranks, gives the same
#     per-atom values and fix outputs in every release, to 1e-12 of each column's scale;
#   - the same squeeze split by write_restart / read_restart ends where the whole run does
#     (fix deform/cosine's clock across a restart: 29Sep2021 restarts LAMMPS's own time);
#   - each release's plugin loaded into another release's lmp is refused: either by the
#     plugin's version guard (an error naming both releases, non-zero exit) or, when the
#     plugin needs a symbol that release lacks, by the dynamic loader — and then none of
#     its styles exists.
# Usage: test_releases.sh MPIEXEC "MPIEXEC FLAGS" BUILD_DIR BUILD_DIR [...]
set -euo pipefail
mpiexec=$1 mpi_flags=$2
shift 2
[ $# -ge 2 ] || { echo "usage: $0 MPIEXEC 'FLAGS' BUILD_DIR BUILD_DIR [...]" >&2; exit 2; }
work=$(mktemp -d)
trap '[ -n "${JAMVIB_KEEP:-}" ] || rm -rf "$work"' EXIT

names=() lmps=() plugins=()
for dir in "$@"; do
  lmp=$(sed -n 's/^LAMMPS_BINARY:FILEPATH=//p' "$dir/CMakeCache.txt")
  plugin="$dir/jamvibplugin.so"
  [ -x "$lmp" ] && [ -f "$plugin" ] || { echo "FAIL: $dir has no built plugin and host lmp ($plugin, '$lmp')"; exit 1; }
  version=$(sed -n 's/^#define LAMMPS_VERSION "\(.*\)"/\1/p' "$(sed -n 's/^LAMMPS_SOURCE_DIR:PATH=//p' "$dir/CMakeCache.txt")/version.h")
  names+=("${version// /}") lmps+=("$lmp") plugins+=("$plugin")
done
echo "releases: ${names[*]}"

# 144 discs of radii 0.5 and 0.7 on a jittered grid, phi 0.55 (squeezed to 0.85): fixed by this
# script, not by any release's random-number or create_atoms code.
python3 - "$work/packing.data" <<'PY'
import math, sys
n, side = 144, 12
lx = side * 1.45
with open(sys.argv[1], "w") as f:
    f.write(f"jamvib release comparison\n\n{n} atoms\n2 atom types\n\n0 {lx!r} xlo xhi\n0 {lx!r} ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n")
    for i in range(n):
        large = (i * 7) % 2
        d = 1.4 if large else 1.0
        x = (i % side + 0.5 + 0.08 * math.sin(3.1 * i)) * 1.45
        y = (i // side + 0.5 + 0.08 * math.cos(1.7 * i)) * 1.45
        f.write(f"{i + 1} {1 + (1 - large)} {d} 1.0 {x!r} {y!r} 0.0\n")
PY
cat > "$work/in.releases" <<'EOF'
units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p p p
newton on
comm_modify vel yes
read_data ${data}
pair_style gran/hooke 1000.0 NULL 0.0 NULL 0.0 0
pair_coeff * *
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
plugin load ${plugin}
# No integrator: the box and the remapped atoms alone move, so every release moves them
# the same way and the styles see the same configurations.
timestep 2.0
fix squeeze all deform/cosine 1 phi 0.85 period 400 start 0
compute co all contactorder/atom species types 1 2
compute na all nonaffine/atom contacts reference now
thermo_style custom step f_squeeze f_squeeze[2] f_squeeze[4]
thermo_modify format float %.17g
thermo 50
run 100    # to t = T/2 = 200: phi_max
variable dx atom 0.004*sin(7.3*id)
variable dy atom 0.004*cos(5.1*id)
displace_atoms all move v_dx v_dy 0.0 units box
run 0
variable phi equal f_squeeze
variable eps equal f_squeeze[2]
variable lx equal f_squeeze[4]
print "deform $(v_phi:%.17g) $(v_eps:%.17g) $(v_lx:%.17g)" file ${out}.fix
dump d all custom 1 ${out}.dump id c_co[*] c_na[*]
dump_modify d sort id format float %.17g
run 0
EOF

# The squeeze of in.releases split at t = 100 by a restart file.
sed -n '1,/^run 100/p' "$work/in.releases" | sed 's/^run 100.*/run 50\nwrite_restart ${out}.restart/' > "$work/in.first"
cat > "$work/in.second" <<'EOF2'
plugin load ${plugin}
read_restart ${out}.restart
timestep 2.0
fix squeeze all deform/cosine 1 phi 0.85 period 400 start 0
# write_data initialises LAMMPS before the run (29Sep2021's clock is settled only then)
write_data ${out}.data
run 50
variable phi equal f_squeeze
variable eps equal f_squeeze[2]
variable lx equal f_squeeze[4]
print "deform $(v_phi:%.17g) $(v_eps:%.17g) $(v_lx:%.17g)" file ${out}.fix
EOF2
grep -q "^fix squeeze all deform/cosine 1 phi 0.85 period 400 start 0$" "$work/in.releases" \
  || { echo "FAIL: in.second's fix command is not in.releases' one"; exit 1; }

failed=0
read -r -a flags <<<"$mpi_flags"
for k in "${!names[@]}"; do
  for ranks in 1 2; do
    out="$work/${names[$k]}-np$ranks"
    if ! "$mpiexec" "${flags[@]}" -np "$ranks" "${lmps[$k]}" -nocite -log "$out.log" -screen none -in "$work/in.releases" \
         -var data "$work/packing.data" -var plugin "${plugins[$k]}" -var out "$out" >/dev/null 2>&1; then
      echo "FAIL: ${names[$k]} on $ranks ranks did not run the input:"; tail -5 "$out.log"; failed=1
    fi
    out="$work/${names[$k]}-np$ranks-restart"
    for part in first second; do
      "$mpiexec" "${flags[@]}" -np "$ranks" "${lmps[$k]}" -nocite -log "$out.$part.log" -screen none -in "$work/in.$part" \
        -var data "$work/packing.data" -var plugin "${plugins[$k]}" -var out "$out" >/dev/null 2>&1 \
        || { echo "FAIL: ${names[$k]} on $ranks ranks, restart leg $part:"; tail -5 "$out.$part.log"; failed=1; }
    done
  done
done
[ "$failed" = 0 ] || exit 1

python3 - "$work" "${names[@]}" <<'PY'
import sys
work, names = sys.argv[1], sys.argv[2:]
def table(path):
    rows = []
    with open(path) as f:
        lines = f.read().split("\n")
    start = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS")))
    header = lines[start].split()[2:]
    for line in lines[start + 1:]:
        if line.strip(): rows.append([float(v) for v in line.split()])
    return header, rows
runs = [f"{name}-np{ranks}" for name in names for ranks in (1, 2)]
ref_header, ref = table(f"{work}/{runs[0]}.dump")
ref_fix = [float(v) for v in open(f"{work}/{runs[0]}.fix").read().split()[1:]]
columns = list(zip(*ref))
# Each column's own scale: chi is a square of displacements (~1e-5 here), Q6 is O(1).
scales = [max(abs(v) for v in column) or 1.0 for column in columns]
bad = 0
for run in runs[1:]:
    header, rows = table(f"{work}/{run}.dump")
    if header != ref_header or len(rows) != len(ref):
        print(f"FAIL: {run}: columns {header} / {len(rows)} rows, {runs[0]}: {ref_header} / {len(ref)} rows"); bad += 1; continue
    worst = max(abs(a - b) / scales[k] for row, row0 in zip(rows, ref) for k, (a, b) in enumerate(zip(row, row0)))
    fix = [float(v) for v in open(f"{work}/{run}.fix").read().split()[1:]]
    worst_fix = max(abs(a - b) / abs(b) for a, b in zip(fix, ref_fix))
    print(f"{run} vs {runs[0]}: per-atom values differ by {worst:.3g}, fix outputs by {worst_fix:.3g} (relative to scale)")
    if worst > 1e-12 or worst_fix > 1e-12: bad += 1
for run in runs:
    whole = [float(v) for v in open(f"{work}/{run}.fix").read().split()[1:]]
    split = [float(v) for v in open(f"{work}/{run}-restart.fix").read().split()[1:]]
    worst = max(abs(a - b) / abs(b) for a, b in zip(split, whole))
    print(f"{run}: squeeze split by a restart vs whole: fix outputs differ by {worst:.3g} (relative)")
    if worst > 1e-12: bad += 1
z = [row[ref_header.index("c_co[2]")] for row in ref]    # column 2: Z
if not (2.0 < sum(z) / len(z) < 8.0): print(f"FAIL: mean Z {sum(z)/len(z)} is not that of a squeezed packing"); bad += 1
sys.exit(1 if bad else 0)
PY

# Each plugin in each other release's lmp.
for a in "${!names[@]}"; do
  for b in "${!names[@]}"; do
    [ "$a" != "$b" ] || continue
    printf 'plugin load %s\nfix s all deform/cosine 1 phi 0.8 period 10\n' "${plugins[$a]}" > "$work/cross.in"
    printf 'units lj\natom_style sphere\nregion b block 0 4 0 4 0 4\ncreate_box 1 b\n' | cat - "$work/cross.in" > "$work/cross2.in"
    status=0
    output=$("${lmps[$b]}" -nocite -log none -in "$work/cross2.in" 2>&1) || status=$?
    if grep -q "compiled against LAMMPS ${names[$a]} but loaded into LAMMPS ${names[$b]}" <<<"$output" && [ "$status" != 0 ]; then
      echo "plugin for ${names[$a]} in ${names[$b]}: refused by the version guard (exit $status)"
    elif grep -qi "undefined symbol" <<<"$output" && grep -qi "Unrecognized fix style\|Unknown fix style" <<<"$output" && [ "$status" != 0 ]; then
      echo "plugin for ${names[$a]} in ${names[$b]}: refused by the dynamic loader (a symbol ${names[$b]} lacks), no style registered (exit $status)"
    else
      echo "FAIL: plugin for ${names[$a]} in ${names[$b]} (exit $status):"; echo "$output" | tail -5; failed=1
    fi
  done
done
exit "$failed"
