#!/usr/bin/env bash
# The analyzer against hostile and unusual input, each case on the input that once broke
# it: a clear one-line error (or the right answer), a non-zero exit where refused, never a
# crash, a hang (every run is under `timeout`), unbounded memory or a clobbered file. The
# MPI cases run on 2 and 3 ranks: an error on one rank only must reach every rank.
set -uo pipefail
jamvib=$1 mpiexec=$2
shift 2
mpi_flags=("$@")
main_sh="$(cd "$(dirname "$0")/../../.." && pwd)/inputs/main.sh"
build_dir="$(cd "$(dirname "$jamvib")/.." && pwd)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
failed=0
fail() { echo "FAIL: $*"; failed=1; }

# 2d bidisperse frames (random positions, %.17g), written by Python: no LAMMPS needed.
cat > gen.py <<'PY'
import random, sys, zlib
def frame(step, n=200, L=20.0, lo=0.0):
    random.seed(step)
    rows = "".join("%d %d %.17g %.17g 0 %.17g\n" % (i + 1, 1 + i % 2, lo + random.random() * L, lo + random.random() * L,
                                                     0.6 if i % 2 == 0 else 0.43) for i in range(n))
    return ("ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ATOMS\n%d\nITEM: BOX BOUNDS pp pp pp\n%r %r\n%r %r\n-0.5 0.5\n"
            "ITEM: ATOMS id type x y z radius\n" % (step, n, lo, lo + L, lo, lo + L)) + rows
w = lambda name, text: open(name, "w").write(text)
good = frame(0) + frame(100) + frame(200)
w("good.dump", good)
w("later.dump", frame(300) + frame(400) + frame(500))
w("backwards.dump", frame(100) + frame(0))
w("a[1].dump", frame(0))
w("huge.dump", frame(0, n=50, L=1e6, lo=-5e5))          # 10^6 box: the cell index overflowed int
w("ref1e9.dump", frame(0, n=50, L=1e9))
w("onepoint.dump", frame(0, n=20000).split("ITEM: ATOMS")[0] + "ITEM: ATOMS id type x y z radius\n" +
  "".join("%d 1 5 5 0 0.5\n" % (i + 1) for i in range(20000)))
w("sq.dump", frame(0, n=400, L=1e4))
w("onebad.dump", frame(0) + frame(100, n=2, L=1.5) + frame(200))  # frame 2: box below twice the reach
w("big.dump", frame(0, n=2000, L=60.0))
w("walled.dump", frame(0).replace("BOX BOUNDS pp pp pp", "BOX BOUNDS pp ff pp"))
data = zlib.compress(good.encode(), 6, wbits=31) if sys.version_info >= (3, 11) else None
if data is None:
    c = zlib.compressobj(6, zlib.DEFLATED, 31); data = c.compress(good.encode()) + c.flush()
open("good.dump.gz", "wb").write(data)
open("cut.dump.gz", "wb").write(data[: len(data) * 2 // 3])
b = bytearray(data); b[-6] ^= 1; open("crc.dump.gz", "wb").write(bytes(b))
c = zlib.compressobj(6, zlib.DEFLATED, 31)   # ends cleanly after two frames, without the gzip trailer
open("boundary.dump.gz", "wb").write(c.compress((frame(0) + frame(100)).encode()) + c.flush(zlib.Z_FULL_FLUSH))
PY
/usr/bin/env python3 gen.py || { echo "FAIL: cannot write the test dumps"; exit 1; }

# expect_error NAME PATTERN -- command...: a non-zero exit that is not a signal (jamvib
# exits 1; CLI11's option errors have their own codes), a message matching PATTERN.
expect_error() {
  local name=$1 pattern=$2
  shift 3
  local out rc
  out=$(timeout 120 "$@" 2>&1 >/dev/null); rc=$?
  if [ $rc -eq 124 ]; then fail "$name: hung (killed after 120 s)"; return; fi
  if [ $rc -eq 0 ] || [ $rc -ge 128 ]; then fail "$name: exit $rc, expected an error exit: $out"; return; fi
  grep -q -- "$pattern" <<<"$out" || fail "$name: message does not say '$pattern': $out"
}
expect_ok() {
  local name=$1
  shift 2
  local out rc
  out=$(timeout 120 "$@" 2>&1 >/dev/null); rc=$?
  [ $rc -eq 0 ] || fail "$name: exit $rc: $out"
}

# Crashes and unbounded memory once.
expect_ok "10^6 box" -- "$jamvib" structure huge.dump -o huge.csv --quiet
expect_ok "chi against a 10^9 box" -- "$jamvib" chi huge.dump --reference ref1e9.dump -o chi9.csv
expect_error "atoms at one point" "denser than any packing" -- "$jamvib" structure onepoint.dump -o one.csv --quiet
# Its default range is lowered to what the budget allows (a note says so); a --qmax beyond
# the hard limit is refused.
expect_ok "S(q) of a 10^4 box, default range" -- "$jamvib" sq sq.dump -o sq.csv
/usr/bin/python3 -c "import json, sys; j = json.load(open('sq.json')); sys.exit(not (j['q_max'] < j['q_max_lowered_from']))" \
  || fail "S(q) of a 10^4 box: the default range was not lowered"
expect_error "S(q) of a 10^4 box to q = 33" "lower q_max" -- "$jamvib" sq sq.dump -o sq33.csv --qmax 33
expect_error "--bins 1e9" "exceeds" -- "$jamvib" modes good.dump -o m --bins 1000000000 --quiet
expect_error "--bins 2e4 by inertia" "factorisation per" -- "$jamvib" modes good.dump -o m --bins 20000 --method inertia --quiet
expect_error "--bootstrap 1e8" "exceeds" -- "$jamvib" modes good.dump -o m --bootstrap 100000000 --alpha-estimator cumulative --quiet

# Integrity of compressed input.
expect_ok "gzip" -- "$jamvib" structure good.dump.gz -o gz.csv --quiet
expect_error "truncated gzip" "truncated gzip" -- "$jamvib" structure cut.dump.gz -o cut.csv --quiet
expect_error "gzip with a bad CRC" "incorrect data check" -- "$jamvib" structure crc.dump.gz -o crc.csv --quiet
expect_error "gzip cut at a frame boundary" "unexpected end of file" -- "$jamvib" structure boundary.dump.gz -o b.csv --quiet
[ -e cut.csv ] || [ -e crc.csv ] || [ -e b.csv ] && fail "a refused input left an output behind"

# Names that look like patterns.
expect_ok "a file named a[1].dump" -- "$jamvib" structure 'a[1].dump' -o a1.csv --quiet
mkdir -p 'run[1]' && cp good.dump 'run[1]/cycle.0.dump' && cp later.dump 'run[1]/cycle.1.dump'
expect_ok "a folder named run[1]" -- "$jamvib" structure 'run[1]/cycle.*.dump' -o r1.csv --quiet
[ "$(wc -l < r1.csv)" = 7 ] || fail "run[1]/cycle.*.dump: expected 6 frames, got $(($(wc -l < r1.csv) - 1))"

# Timesteps out of order: within a file, and one timestep in two files.
expect_error "descending timesteps in a file" "backwards.dump:211: timestep 0 follows timestep 100 (line 2)" -- \
  "$jamvib" structure backwards.dump -o back.csv --quiet
cp good.dump again.dump
expect_error "one timestep in two files" "good.dump:2: timestep 0 is also the first timestep of again.dump:2" -- \
  "$jamvib" structure good.dump again.dump -o again.csv --quiet
[ -e back.csv ] || [ -e again.csv ] && fail "a refused input left an output behind"

# Destructive output paths.
cp good.dump input.dump
expect_error "-o the input" "is the input" -- "$jamvib" structure input.dump -o input.dump --quiet
cmp -s good.dump input.dump || fail "-o the input: the input was changed"
expect_error "-o its own JSON" "twice" -- "$jamvib" structure good.dump -o table.json --quiet
mkfifo fifo
expect_error "-o a FIFO" "a FIFO" -- "$jamvib" structure good.dump -o fifo --quiet
expect_error "-o a directory" "a directory" -- "$jamvib" structure good.dump -o run[1] --quiet
expect_error "-o /dev/null" "character device" -- "$jamvib" structure good.dump -o /dev/null --quiet
[ -c /dev/null ] || fail "/dev/null is no longer a device"
expect_error "alpha -o its CSV" "twice" -- "$jamvib" alpha modes.csv --jamming j.json -o out.csv

# Options.
expect_error "--window without --method window" "applies to --method window" -- "$jamvib" modes good.dump -o m --method dense --window 0 1
expect_error "chi --cutoff with --contacts" "excludes" -- "$jamvib" chi good.dump --reference good.dump -o c.csv --cutoff 2 --contacts
expect_error "chi --cutoff -1" "positive" -- "$jamvib" chi good.dump --reference good.dump -o c.csv --cutoff -1
expect_error "a type in both species" "both --large-types" -- "$jamvib" structure good.dump -o s.csv --large-types 1 --small-types 1
expect_error "-options_file missing" "cannot open the PETSc options file" -- "$jamvib" structure good.dump -o s.csv -options_file /nonexistent
out=$("$jamvib" modes good.dump -o m --kn -1 2>&1)
[ ${#out} -lt 200 ] || fail "--kn -1: a message of ${#out} characters: $out"
# Contact laws and walls: parameters given together or not at all, walls that exist.
expect_error "hertz/material without E" "needs --youngs-modulus" -- "$jamvib" structure good.dump -o s.csv --law hertz/material
expect_error "hertz/material with --kn" "not --kn" -- "$jamvib" modes good.dump -o m --law hertz/material --youngs-modulus 1 --poisson-ratio 0.3 --kn 2
expect_error "hooke with a modulus" "apply to --law hertz/material" -- "$jamvib" structure good.dump -o s.csv --youngs-modulus 1
expect_error "Poisson ratio 0.5" "Poisson's ratio" -- "$jamvib" structure good.dump -o s.csv --law hertz/material --youngs-modulus 1 --poisson-ratio 0.5
expect_error "unknown law" "hertz/material" -- "$jamvib" structure good.dump -o s.csv --law jkr
expect_error "--wall q=1" "AXIS=POSITION" -- "$jamvib" structure walled.dump -o s.csv --wall q=1
expect_error "--wall across a periodic axis" "periodic axis" -- "$jamvib" structure walled.dump -o s.csv --wall xlo
expect_error "--wall z in 2d" "2d" -- "$jamvib" modes walled.dump -o m --wall zlo
expect_error "--wall-fix without its columns" "f_floor.1.' column in the ATOMS header" -- "$jamvib" structure walled.dump -o s.csv --wall-fix floor
expect_error "sq on an open box" "periodic boxes only" -- "$jamvib" sq walled.dump -o q.csv
expect_ok "structure with a floor" -- "$jamvib" structure walled.dump -o walled.csv --wall ylo --wall yhi --law hertz --quiet
expect_ok "modes with a floor, 2 ranks" -- "$mpiexec" -n 2 "${mpi_flags[@]}" "$jamvib" modes walled.dump -o walled --wall ylo --law hertz --method inertia --quiet
expect_ok "chi --quiet" -- "$jamvib" chi good.dump --reference good.dump -o c.csv --quiet
expect_ok "sq --quiet" -- "$jamvib" sq good.dump -o q.csv --quiet

# A solve stopped by --max-it is never "complete".
expect_ok "--max-it 1" -- "$jamvib" modes big.dump -o short --method lowest --nev 5 --max-it 1 --quiet
/usr/bin/env python3 - <<'PY' || fail "--max-it 1: the modes table says complete"
import csv
rows = list(csv.DictReader(open("short.csv")))
assert rows and all(r["complete"] == "0" for r in rows), [r["complete"] for r in rows]
PY

# Arithmetic that overflows: a k_n whose forces or matrix double precision cannot hold is
# refused naming the k_n the frame holds, for every solver.
expect_error "structure --kn 1e308" "too stiff for this frame.*k_n up to about" -- \
  "$jamvib" structure good.dump -o over.csv --law hertz --kn 1e308 --quiet
for method in auto inertia lowest dense; do
  expect_error "modes --kn 1e308 --method $method" "dynamical matrix's norm.*too stiff" -- \
    "$jamvib" modes good.dump -o over_$method --law hertz --kn 1e308 --method $method --quiet
done
expect_error "a wall at 1e308" "more than a box length" -- "$jamvib" structure walled.dump -o far.csv --wall y=1e308 --quiet
# Outputs that destroy or stay behind: what stands where a checkpoint goes is never
# removed; a refused run leaves no per-frame file.
echo precious > keep.csv.checkpoint
expect_error "a file where the checkpoint goes" "not one jamvib made" -- "$jamvib" structure good.dump -o keep.csv --quiet
grep -q precious keep.csv.checkpoint || fail "the file in the checkpoint's place was changed"
mkdir -p mine.csv.checkpoint && echo mine > mine.csv.checkpoint/notes.txt
expect_error "a user's folder where the checkpoint goes" "holds notes.txt" -- \
  "$jamvib" structure good.dump -o mine.csv --quiet
grep -q mine mine.csv.checkpoint/notes.txt || fail "the user's file in the checkpoint's place was removed"
mkdir -p sd && ln -sf /nonexistent sd/200.dump
expect_error "--dump onto a symbolic link" "symbolic link" -- "$jamvib" structure good.dump -o sd.csv --dump 'sd/*.dump' --quiet
[ "$(ls sd)" = 200.dump ] || fail "a refused --dump run left files: $(ls sd)"
expect_error "modes, one bad frame" "onebad.dump" -- "$jamvib" modes onebad.dump -o left --quiet
! ls left.[0-9]*.csv 2>/dev/null || fail "a refused modes run left per-frame files beside its output"

# An error in a frame that only one rank analyses reaches every rank: no deadlock.
for ranks in 2 3; do
  expect_error "structure, one bad frame, $ranks ranks" "rank 1: onebad.dump" -- \
    "$mpiexec" -n $ranks "${mpi_flags[@]}" "$jamvib" structure onebad.dump -o s$ranks.csv --quiet
  expect_error "chi, one bad frame, $ranks ranks" "rank 1: onebad.dump" -- \
    "$mpiexec" -n $ranks "${mpi_flags[@]}" "$jamvib" chi onebad.dump --reference good.dump -o c$ranks.csv
  expect_error "modes --distribute frames, one bad frame, $ranks ranks" "rank 1: onebad.dump" -- \
    "$mpiexec" -n $ranks "${mpi_flags[@]}" "$jamvib" modes onebad.dump -o m$ranks --distribute frames --quiet
done
# The main job: an option without its value, and a second job into a folder in use.
expect_error "main.sh --out without a value" "needs a value" -- bash "$main_sh" --out
mkdir -p busy
exec 8>busy/.lock
flock -n 8 || fail "cannot take the test's own lock"
expect_error "main.sh into a folder in use" "another main.sh is running" -- \
  bash "$main_sh" --build "$build_dir" --out busy --n 20
exec 8>&-
# Rank 0 alone writes the exported matrix, before the collective solve: its failure too.
for ranks in 2 3; do
  expect_error "modes --export-matrix into a missing folder, $ranks ranks" "cannot write" -- \
    "$mpiexec" -n $ranks "${mpi_flags[@]}" "$jamvib" modes good.dump -o x$ranks --method dense \
    --export-matrix nonexistent/dir/D --quiet
done
[ $failed -eq 0 ] && echo "hostile inputs: all refused cleanly or answered"
exit $failed
