#!/usr/bin/env bash
# Per-atom results as LAMMPS dumps (analyzer/include/jamvib/analyzer/io/per_atom_dump.hpp), on
# multi-frame dumps the host LAMMPS wrote (2d with ITEM: TIME and a squeezed box, and 3d):
#   1. `jamvib structure --dump` into one file and one file per frame, plain and .gz, on 1
#      and 2 MPI ranks: the 2-rank files are the 1-rank files byte for byte; the per-frame
#      files are the one file cut at its frames; gzip holds the same text;
#   2. LAMMPS reads every written dump back (rerun ... dump x y [z] box yes) and writes it
#      out with %.17g: positions and box bounds are the input frames' bit for bit; ids,
#      types, radii, times and timesteps are the input's too;
#   3. the per-atom columns sum to the frame table's values exactly (Z, Z_L, Z_S, n_L, n_S,
#      rigid fractions, Q6 and its partials from the same sums in the same order; the
#      pressure tensor from c_stress);
#   4. jamvib reads its own dump back (FrameStream): the same table, and the same dump
#      again byte for byte; a box whose hi is not lo + (hi - lo) in doubles and open axes
#      (letters f, m) keep the input's bounds and letters;
#   5. `chi --dump` equals its --per-atom CSV, `modes --dump` the eigenvectors of
#      PREFIX.<step>.modes.csv, value for value;
#   6. refused: a dump path that is an input, a directory, a folder name, another output,
#      a per-frame name that lands on an input; a run that fails leaves no dump and no
#      temporary behind.
set -euo pipefail
lmp=$1 jamvib=$2 mpiexec=$3
shift 3
mpi_flags=("$@")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*"; exit 1; }

# Frames written right after `run 0` (atoms remapped into the box), full precision.
make_frames() {  # DIM FILE
  local dim=$1 file=$2
  if [ "$dim" = 2 ]; then
    cat > "in.$dim" <<LAMMPS
units lj
dimension 2
atom_style sphere
boundary p p p
comm_modify vel yes
region box block 0 30 0 30 -0.5 0.5
create_box 2 box
create_atoms 1 random 180 4821 NULL
create_atoms 2 random 180 9137 NULL
set type 1 diameter 2.0
set type 2 diameter 1.46
fix flat all enforce2d
LAMMPS
  else
    cat > "in.$dim" <<LAMMPS
units lj
atom_style sphere
boundary p p p
comm_modify vel yes
region box block 0 12 0 12 0 12
create_box 2 box
create_atoms 1 random 150 4821 NULL
create_atoms 2 random 150 9137 NULL
set type 1 diameter 2.0
set type 2 diameter 1.46
LAMMPS
  fi
  # Squeezed until some particles are rigid and some rattle (3d needs more).
  cat >> "in.$dim" <<LAMMPS
variable s equal $([ "$dim" = 3 ] && echo 0.86 || echo 0.93)
set group all density 1.0
pair_style gran/hooke 1.0 NULL 0.5 NULL 0.0 0
pair_coeff * *
fix integrate all nve/sphere
fix damp all viscous 1.0
timestep 0.02
fix squeeze all deform 1 x scale \$s y scale \$s $([ "$dim" = 3 ] && echo "z scale \$s") remap x
run 100
unfix squeeze
variable k loop 4
label frames
run 50
run 0 post no
write_dump all custom $file id type x y z radius modify format float %.17g time yes append yes
next k
jump SELF frames
LAMMPS
  "$lmp" -nocite -log none -screen none -in "in.$dim"
}
make_frames 2 frames2d.dump
make_frames 3 frames3d.dump

# 1. structure --dump, every layout, 1 and 2 ranks.
for dim in 2 3; do
  for ranks in 1 2; do
    for layout in one.dump one.dump.gz 'per.*.dump' 'per.*.dump.gz'; do
      tag=$dim.$ranks.${layout//\*/x}
      "$mpiexec" -n "$ranks" "${mpi_flags[@]}" "$jamvib" structure "frames${dim}d.dump" -o "s.$tag.csv" \
        --dump "d$dim.$ranks.$layout" --quiet
    done
  done
  for file in d$dim.1.*; do
    cmp -s "$file" "${file/d$dim.1./d$dim.2.}" || fail "$file: 1 and 2 ranks differ"
  done
  # 4. jamvib reads its dump back: the same table, the same dump.
  "$jamvib" structure "d$dim.1.one.dump" -o "again.$dim.csv" --dump "again.$dim.dump" --quiet
  cmp -s "again.$dim.csv" "s.$dim.1.one.dump.csv" || fail "${dim}d: the table of jamvib's own dump differs"
  cmp -s "again.$dim.dump" "d$dim.1.one.dump" || fail "${dim}d: jamvib's own dump, read and written again, differs"
  "$jamvib" structure "d$dim.1.per.*.dump.gz" -o "again_gz.$dim.csv" --quiet
  cmp -s "again_gz.$dim.csv" "s.$dim.1.one.dump.csv" || fail "${dim}d: the table of the per-frame .gz dumps differs"
done
# A box whose upper bound is not lo + (hi - lo) in floating point, open along y (f below, m
# above): the dump keeps the input's bounds and letters.
/usr/bin/python3 - <<'PY'
import random
random.seed(7)
lo, hi = -812.2808264515302, 0.7866340851152702
assert lo + (hi - lo) != hi
rows = "".join("%d %d %.17g %.17g 0 0.5\n" % (i + 1, 1 + i % 2, random.uniform(lo, hi), random.uniform(0, 20)) for i in range(100))
open("wide.dump", "w").write("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n100\nITEM: BOX BOUNDS pp fm pp\n"
                             "%r %r\n0 20\n-0.5 0.5\nITEM: ATOMS id type x y z radius\n%s" % (lo, hi, rows))
PY
"$jamvib" structure wide.dump -o wide.csv --dump wide.out.dump --quiet
"$jamvib" structure wide.out.dump -o wide.again.csv --dump wide.again.dump --quiet
[ "$(sed -n 6,7p wide.out.dump)" = "$(printf '%s\n%s' '-812.28082645153017 0.78663408511527022' '0 20')" ] ||
  fail "the wide box's bounds were not kept: $(sed -n 5,7p wide.out.dump)"
sed -n 5p wide.out.dump | grep -q "pp fm pp" || fail "boundary letters: $(sed -n 5p wide.out.dump)"
cmp -s wide.out.dump wide.again.dump || fail "the wide box's dump, read and written again, differs"
echo "ok   structure --dump: 1 and 2 ranks identical; jamvib reads its dumps back to the same table and dump"

# 2. LAMMPS reads every written dump back.
readback() {  # DIM OUT FILES...
  local dim=$1 out=$2
  shift 2
  local fields="x y" box="block 0 30 0 30 -0.5 0.5" first
  [ "$dim" = 3 ] && fields="x y z" box="block 0 12 0 12 0 12"
  first=$(awk 'prev == "ITEM: TIMESTEP" {print; exit} {prev = $0}' <(case $1 in *.gz) gzip -dc "$1" ;; *) cat "$1" ;; esac))
  cat > "in.back.$out" <<LAMMPS
units lj
dimension $dim
atom_style atomic
boundary p p p
region box $box
create_box 2 box
mass * 1.0
pair_style zero 1.0
pair_coeff * *
read_dump $1 $first $fields box yes add keep
dump back all custom 1 $out.*.dump id type x y z
dump_modify back format float %.17g sort id
rerun $* dump $fields box yes
LAMMPS
  "$lmp" -nocite -log none -screen none -in "in.back.$out"
}
for dim in 2 3; do
  readback $dim "back$dim.one" "d$dim.1.one.dump"
  readback $dim "back$dim.onegz" "d$dim.1.one.dump.gz"
  mapfile -t per < <(ls d$dim.1.per.*.dump | sort -t. -k4 -n)
  readback $dim "back$dim.per" "${per[@]}"
  mapfile -t per < <(ls d$dim.1.per.*.dump.gz | sort -t. -k4 -n)
  readback $dim "back$dim.pergz" "${per[@]}"
done

/usr/bin/python3 - <<'PY'
import csv, glob, gzip, math, sys

def text(path):
    return gzip.open(path, "rt").read() if path.endswith(".gz") else open(path).read()

def frames(content):
    """The frames of a dump: time, step, bounds (strings), header names, rows (lists of strings)."""
    lines, out, k = content.split("\n"), [], 0
    while k < len(lines) and lines[k].strip():
        frame = {"time": None}
        if lines[k] == "ITEM: TIME":
            frame["time"] = lines[k + 1]; k += 2
        assert lines[k] == "ITEM: TIMESTEP", lines[k]
        frame["step"] = int(lines[k + 1])
        n = int(lines[k + 3])
        frame["boundary"] = lines[k + 4].split()[3:]
        frame["bounds"] = [lines[k + 5 + d].split() for d in range(3)]
        frame["names"] = lines[k + 8].split()[2:]
        frame["rows"] = [line.split() for line in lines[k + 9 : k + 9 + n]]
        out.append(frame); k += 9 + n
    return out

def column(frame, name):
    c = frame["names"].index(name)
    return [row[c] for row in frame["rows"]]

def total(values):  # in order, plainly: the analyzer's sums (Python's sum() compensates)
    t = 0.0
    for v in values: t += v
    return t

failures = []
def check(condition, message):
    if not condition: failures.append(message)

for dim in (2, 3):
    source = frames(open(f"frames{dim}d.dump").read())
    one_text = open(f"d{dim}.1.one.dump").read()
    ours = frames(one_text)
    check(len(ours) == len(source) == 4, f"{dim}d: {len(ours)} frames written, {len(source)} read")
    # The per-frame files are the one file cut at its frames; gzip holds the same text.
    per = "".join(open(f"d{dim}.1.per.{f['step']}.dump").read() for f in source)
    check(per == one_text, f"{dim}d: per-frame files are not the one file's frames")
    check(text(f"d{dim}.1.one.dump.gz") == one_text, f"{dim}d: one.dump.gz is not one.dump compressed")
    for f in source:
        check(text(f"d{dim}.1.per.{f['step']}.dump.gz") == open(f"d{dim}.1.per.{f['step']}.dump").read(),
              f"{dim}d: per.{f['step']}.dump.gz is not per.{f['step']}.dump compressed")
    expected = ["id", "type", "x", "y", "z", "radius", "Coordination", "rattler", "Q6", "Q6_same", "Q6_other"] + \
               (["c_stress[1]", "c_stress[2]", "c_stress[4]"] if dim == 2 else [f"c_stress[{k}]" for k in range(1, 7)])
    table = {int(r["step"]): r for r in csv.DictReader(open(f"s.{dim}.1.one.dump.csv"))}
    for a, b in zip(source, ours):
        step = a["step"]
        check(a["step"] == b["step"] and b["names"] == expected, f"{dim}d step {step}: header {b['names']}")
        check(a["time"] is not None and float(a["time"]) == float(b["time"]), f"{dim}d step {step}: time")
        check(b["boundary"] == ["pp", "pp", "pp"], f"{dim}d step {step}: boundary {b['boundary']}")
        check(all(float(x) == float(y) for d in range(3) for x, y in zip(a["bounds"][d], b["bounds"][d])),
              f"{dim}d step {step}: box bounds {a['bounds']} -> {b['bounds']}")
        # LAMMPS wrote %.17g, so did jamvib: the same text, atom for atom in the same order.
        for name in ("id", "type", "x", "y", "z", "radius"):
            check(column(a, name) == column(b, name), f"{dim}d step {step}: column {name} differs from the input")
        # 3. The columns against the frame table.
        row = table[step]
        types = [int(t) for t in column(b, "type")]
        z = [float(v) for v in column(b, "Coordination")]
        rattler = [float(v) for v in column(b, "rattler")]
        q, same, other = ([float(v) for v in column(b, name)] for name in ("Q6", "Q6_same", "Q6_other"))
        n = len(types)
        large = [i for i in range(n) if types[i] == 1]
        small = [i for i in range(n) if types[i] == 2]
        want = {
            "Z": total(z) / n, "Z_L": total(z[i] for i in large) / len(large), "Z_S": total(z[i] for i in small) / len(small),
            "n_L": total(1.0 for i in large if z[i] > 0) / len(large), "n_S": total(1.0 for i in small if z[i] > 0) / len(small),
            "rigid_L": total(1.0 for i in large if rattler[i] == 0) / len(large),
            "rigid_S": total(1.0 for i in small if rattler[i] == 0) / len(small),
            "Q6": total(q) / n, "Q6_LL": total(same[i] for i in large) / n, "Q6_SS": total(same[i] for i in small) / n,
            "Q6_LS": total(other[i] for i in large) / n, "Q6_SL": total(other[i] for i in small) / n,
        }
        # The box measure as Eigen's prod() may associate it (3d: L0 (L1 L2) unrolled, or in order).
        lengths = [float(b["bounds"][d][1]) - float(b["bounds"][d][0]) for d in range(dim)]
        volumes = {lengths[0] * lengths[1]} if dim == 2 else {(lengths[0] * lengths[1]) * lengths[2],
                                                              lengths[0] * (lengths[1] * lengths[2])}
        names = ["xx", "yy", "zz", "xy", "xz", "yz"]
        for key, value in want.items():
            check(float(row[key]) == value, f"{dim}d step {step}: {key} {row[key]} in the table, {value!r} from the dump")
        for k in ([0, 1, 3] if dim == 2 else range(6)):
            virial = -total(float(v) for v in column(b, f"c_stress[{k + 1}]"))
            options = [(1.0 / volume) * virial for volume in volumes]
            check(float(row["p" + names[k]]) in options,
                  f"{dim}d step {step}: p{names[k]} {row['p' + names[k]]} in the table, {options} from the dump")
        check(0 < total(rattler) < n and total(z) > n, f"{dim}d step {step}: a degenerate frame (no rattlers or no contacts)")
    # 2. What LAMMPS read back.
    for kind in ("one", "onegz", "per", "pergz"):
        for a in source:
            files = glob.glob(f"back{dim}.{kind}.{a['step']}.dump")
            if not files:
                failures.append(f"{dim}d {kind}: LAMMPS wrote no frame for step {a['step']}"); continue
            (b,) = frames(open(files[0]).read())
            check(b["step"] == a["step"], f"{dim}d {kind}: step")
            for d in range(dim):
                check([float(x) for x in b["bounds"][d]] == [float(x) for x in a["bounds"][d]],
                      f"{dim}d {kind} step {a['step']}: box {a['bounds'][d]} read back as {b['bounds'][d]}")
            source_atoms = {row[0]: row for row in a["rows"]}
            back_atoms = {row[0]: row for row in b["rows"]}
            check(source_atoms.keys() == back_atoms.keys(), f"{dim}d {kind}: other atoms read back")
            mismatched = sum(1 for i, row in back_atoms.items()
                             if row[1] != source_atoms[i][1] or
                             any(float(row[2 + d]) != float(source_atoms[i][2 + d]) for d in range(dim)))
            check(mismatched == 0, f"{dim}d {kind} step {a['step']}: {mismatched} atoms read back other than written")
for failure in failures[:20]:
    print("FAIL:", failure)
if failures:
    sys.exit(1)
print("ok   LAMMPS reads every layout back bit for bit; the columns give the frame table exactly")
PY

# 5. chi and modes.
last=$(awk 'prev == "ITEM: TIMESTEP" {step = $0} {prev = $0} END {print step}' frames2d.dump)
"$jamvib" chi frames2d.dump --reference frames2d.dump -o chi.csv --per-atom chi_atoms --dump chi.dump --quiet
"$mpiexec" -n 2 "${mpi_flags[@]}" "$jamvib" chi frames2d.dump --reference frames2d.dump -o chi2.csv --dump chi2.dump.gz
"$jamvib" modes frames2d.dump --step "$last" -o m --method dense --vectors --nev 4 --dump 'm.*.dump' --quiet
"$jamvib" modes frames2d.dump -o t --method target --target-omega 0.5 --nev 3 --dump t.dump --quiet
/usr/bin/python3 - "$last" <<'PY'
import csv, gzip, sys
last = int(sys.argv[1])
def frames(content):
    lines, out, k = content.split("\n"), [], 0
    while k < len(lines) and lines[k].strip():
        if lines[k] == "ITEM: TIME": k += 2
        step, n = int(lines[k + 1]), int(lines[k + 3])
        names = lines[k + 8].split()[2:]
        out.append((step, [dict(zip(names, line.split())) for line in lines[k + 9 : k + 9 + n]]))
        k += 9 + n
    return out
failures = []
chi = frames(open("chi.dump").read())
if len(chi) != 4 or gzip.open("chi2.dump.gz", "rt").read() != open("chi.dump").read():
    failures.append("chi: 4 frames, the same on 2 ranks")
nonzero = 0
for step, atoms in chi:
    table = list(csv.DictReader(open(f"chi_atoms.{step}.csv")))
    if [(r["id"], r["x"], r["y"], r["chi"]) for r in table] != [(a["id"], a["x"], a["y"], a["chi"]) for a in atoms]:
        failures.append(f"chi step {step}: the dump differs from chi_atoms.{step}.csv")
    nonzero += sum(float(a["chi"]) > 0 for a in atoms)
if nonzero == 0:
    failures.append("chi: every value is 0")
((step, atoms),) = frames(open(f"m.{last}.dump").read())
rows = list(csv.DictReader(open(f"m.{last}.modes.csv")))
modes = sorted({int(r["mode"]) for r in rows})
if step != last or len(modes) != 4:
    failures.append(f"modes: step {step}, modes {modes}")
by_atom = [{a["id"]: a for a in atoms}]
compared = 0
for r in rows:
    a, k = by_atom[0][r["id"]], r["mode"]
    for ours, theirs in ((f"e{k}_x", "e_x"), (f"e{k}_y", "e_y"), (f"e{k}_2", "e2"), ("rattler", "rattler")):
        compared += 1
        if a[ours] != r[theirs]:
            failures.append(f"modes: atom {r['id']} mode {k}: {ours} = {a[ours]}, modes.csv {theirs} = {r[theirs]}")
if "e0_z" in atoms[0] or compared != 4 * len(rows):
    failures.append("modes: a 2d frame has z components")
target = frames(open("t.dump").read())
if len(target) != 4 or any(sum(name.endswith("_2") for name in atoms[0]) != 3 for _, atoms in target):
    failures.append("modes --method target: 4 frames of 3 modes each")
for failure in failures[:20]:
    print("FAIL:", failure)
if failures:
    sys.exit(1)
print(f"ok   chi --dump equals chi_atoms CSV; modes --dump equals modes.csv ({compared} values)")
PY

# 6. Refused before any work, or cleaned up after a failure.
expect_error() {  # NAME PATTERN -- command...
  local name=$1 pattern=$2
  shift 3
  local out rc
  out=$(timeout 120 "$@" 2>&1 >/dev/null); rc=$?
  if [ $rc -eq 0 ] || [ $rc -ge 124 ]; then fail "$name: exit $rc, expected an error: $out"; fi
  grep -q -- "$pattern" <<<"$out" || fail "$name: message does not say '$pattern': $out"
}
set +e
mkdir adir
cp frames2d.dump keep.dump
expect_error "dump onto the input" "is the input" -- "$jamvib" structure keep.dump -o h.csv --dump keep.dump --quiet
cmp -s keep.dump frames2d.dump || fail "the input was touched"
expect_error "dump onto a directory" "a directory" -- "$jamvib" structure keep.dump -o h.csv --dump adir --quiet
expect_error "dump to a folder name" "give a file name" -- "$jamvib" structure keep.dump -o h.csv --dump adir/ --quiet
expect_error "dump into a missing folder" "no folder" -- "$jamvib" chi keep.dump --reference keep.dump -o h.csv --dump nowhere/x.dump
expect_error "dump onto the table" "twice" -- "$jamvib" structure keep.dump -o h.csv --dump h.csv --quiet
expect_error "modes dump without vectors" "give --vectors" -- "$jamvib" modes keep.dump -o hm --method dense --dump hm.dump --quiet
cp frames2d.dump "in.$last.dump"
expect_error "per-frame dump onto an input, 2 ranks" "is the input" -- \
  "$mpiexec" -n 2 "${mpi_flags[@]}" "$jamvib" structure "in.$last.dump" -o h.csv --dump 'in.*.dump' --quiet
cmp -s "in.$last.dump" frames2d.dump || fail "the per-frame dump replaced an input"
head -c $(($(wc -c < frames2d.dump) - 2000)) frames2d.dump > cut.dump
for ranks in 1 2; do
  expect_error "a run that fails, $ranks ranks" "cut.dump:" -- \
    "$mpiexec" -n "$ranks" "${mpi_flags[@]}" "$jamvib" structure cut.dump -o h.csv --dump cut.out.dump --quiet
done
set -e
[ ! -e cut.out.dump ] || fail "a failed run left its dump"
leftovers=$(ls | grep -E '\.(tmp|part)[0-9]*\.' || true)
[ -z "$leftovers" ] || fail "temporaries left behind: $leftovers"
echo "ok   refused: input, directory, folder name, missing folder, another output, no vectors, per-frame onto an input; nothing left by a failed run"
