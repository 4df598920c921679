#!/usr/bin/env bash
# Restartable multi-frame analyses (`modes`, `structure` with --resume): a run stopped
# midway — by a frame that cannot be read, or by SIGKILL — and started again with --resume
# gives the same table as an uninterrupted run (every field but the timings, bit for bit:
# the resumed rows are the saved ones, the others are recomputed on the same frames), on 1
# and 2 ranks and with frames spread over the ranks; it analyses only the frames it had not
# finished; and it refuses, before any work, a checkpoint made with other options (PETSc's passed through included) or
# frames that changed since. A run without --resume starts afresh; a finished run leaves
# no checkpoint.
set -euo pipefail
jamvib=$1 dump=$2 mpiexec=$3
shift 3
mpi_flags=("$@")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
export OPENBLAS_NUM_THREADS=1
cd "$work"

# Six frames of the packing at timesteps 10..60, the fourth file also holding a frame 45
# that is cut short (a dump still being written) until it is mended.
for s in 10 20 30 40 50 60; do sed "2s/.*/$s/" "$dump" > "f$s.dump"; done
cp f40.dump whole40
sed "2s/.*/45/" whole40 > whole45
cut_short() { { cat whole40; head -c 400 whole45; } > f40.dump; }
mend() { cat whole40 whole45 > f40.dump; }

# Every field but the timings (seconds*) equal.
same_table() {
  /usr/bin/python3 - "$1" "$2" <<'PY' || fail "$3"
import csv, sys
a, b = (list(csv.DictReader(open(p))) for p in sys.argv[1:3])
assert len(a) == len(b) and len(a) > 0, (len(a), len(b))
for x, y in zip(a, b):
    for name in x:
        if not name.startswith("seconds"):
            assert x[name] == y[name], (name, x[name], y[name])
PY
}
resumed() { /usr/bin/python3 -c "import json, sys; print(json.load(open(sys.argv[1]))['resumed_frames'])" "$1"; }

mend
"$jamvib" modes "f*.dump" -o fresh --no-dos --quiet
"$jamvib" structure "f*.dump" -o fresh_structure.csv --quiet
[ ! -e fresh.checkpoint ] && [ ! -e fresh_structure.csv.checkpoint ] || fail "a finished run left its checkpoint"

for launch in "1" "2" "2 --distribute frames"; do
  set -- $launch
  ranks=$1
  shift
  run=("$mpiexec" "${mpi_flags[@]}" -n "$ranks" "$jamvib")
  rm -rf m.* m.checkpoint
  cut_short
  if "${run[@]}" modes "f*.dump" -o m --no-dos --quiet "$@" 2> err; then fail "modes read a frame cut short"; fi
  grep -q "f40.dump" err || fail "the cut frame was not named: $(cat err)"
  saved=$(ls m.checkpoint | grep -c '^frame\.')
  [ "$saved" = 4 ] || fail "$launch ranks: $saved frames saved before the cut frame, expected 4"
  [ ! -e m.csv ] || fail "a failed run wrote its table"
  ! ls m.[0-9]*.csv 2>/dev/null || fail "$launch ranks: a failed run left per-frame files beside its output"
  mend
  "${run[@]}" modes "f*.dump" -o m --no-dos --resume --quiet "$@"
  [ "$(resumed m.json)" = 4 ] || fail "$launch ranks: $(resumed m.json) frames resumed, expected 4"
  same_table m.csv fresh.csv "modes on $launch ranks: the resumed table differs from an uninterrupted run's"
  for f in fresh.[0-9]*.csv; do
    cmp -s "$f" "m${f#fresh}" || fail "$launch ranks: the resumed run's ${f#fresh} differs from an uninterrupted run's"
  done
  [ ! -e m.checkpoint ] || fail "the resumed run left its checkpoint"

  rm -rf s.csv* s.json
  cut_short
  if "${run[@]}" structure "f*.dump" -o s.csv --quiet 2> err; then fail "structure read a frame cut short"; fi
  mend
  "${run[@]}" structure "f*.dump" -o s.csv --resume --quiet
  [ "$(resumed s.json)" -ge 3 ] || fail "structure on $launch ranks resumed $(resumed s.json) frames"
  same_table s.csv fresh_structure.csv "structure on $launch ranks: the resumed table differs"
done

# Killed outright (SIGKILL, no chance to clean up) once two frames are saved: nothing
# half-written is left, and the resumed run completes the table.
rm -rf k.* k.checkpoint
for s in 70 80 90 100 110 120; do sed "2s/.*/$s/" "$dump" > "f$s.dump"; done
"$jamvib" modes "f*.dump" -o fresh12 --no-dos --method inertia --quiet
"$jamvib" modes "f*.dump" -o k --no-dos --method inertia --quiet &
pid=$!
for _ in $(seq 600); do
  [ "$(ls k.checkpoint 2>/dev/null | grep -c '^frame\.')" -ge 2 ] && break
  sleep 0.05
done
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
if [ -e k.csv ]; then
  echo "note: the run finished before it was killed; the kill case is not exercised" >&2
else
  ! ls k.checkpoint | grep -v -e '^frame\.[0-9]*\.cbor$' -e '^run\.json$' || fail "a killed run left a partial file"
  "$jamvib" modes "f*.dump" -o k --no-dos --method inertia --resume --quiet
  [ "$(resumed k.json)" -ge 2 ] || fail "the killed run's frames were not resumed"
  same_table k.csv fresh12.csv "the table resumed after SIGKILL differs"
fi
rm -f f70.dump f80.dump f90.dump f100.dump f110.dump f120.dump

# A damaged checkpoint: an unreadable frame file, or one not of the shape save() writes
# (right keys, wrong values, no digest), is never used: its frame is analysed again and a
# warning says so; neither crashes.
rm -rf g.* g.checkpoint
cut_short
"$jamvib" modes "f*.dump" -o g --no-dos --quiet 2>/dev/null && fail "modes read a frame cut short"
mend
printf 'not cbor' > g.checkpoint/frame.0.cbor
"$jamvib" modes "f*.dump" -o g --no-dos --resume --quiet 2> err || fail "an unreadable frame file stopped the resume"
grep -q "frame.0.cbor is not used (it cannot be read" err || fail "no warning for the unreadable frame file: $(cat err)"
[ "$(resumed g.json)" = 3 ] || fail "$(resumed g.json) frames resumed beside the unreadable one, expected 3"
same_table g.csv fresh.csv "the table resumed beside an unreadable frame file differs"
cut_short
"$jamvib" modes "f*.dump" -o g --no-dos --quiet 2>/dev/null && fail "modes read a frame cut short"
mend
/usr/bin/python3 - <<'PY'
import sys
# CBOR of {"index": 1, "timestep": 20, "fingerprint": 7, "result": 5}: the right keys, wrong values
sys.stdout.flush()
open("g.checkpoint/frame.1.cbor", "wb").write(bytes([0xa4, 0x65]) + b"index" + bytes([0x01, 0x68]) + b"timestep" +
    bytes([0x14, 0x6b]) + b"fingerprint" + bytes([0x07, 0x66]) + b"result" + bytes([0x05]))
PY
"$jamvib" modes "f*.dump" -o g --no-dos --resume --quiet 2> err || fail "a malformed record stopped the resume"
grep -q "frame.1.cbor is not used (not a frame file" err || fail "a malformed record: $(cat err)"
[ "$(resumed g.json)" = 3 ] || fail "$(resumed g.json) frames resumed beside the malformed one, expected 3"
same_table g.csv fresh.csv "the table resumed beside a malformed frame file differs"

# Frame files bound to their run and their content, on 1 and 2 ranks: a frame file of a
# run with other options (--contact-skin for structure, --kn for modes) copied in, one
# with a byte of its record flipped, and one cut short are never used; each frame is
# analysed again with a warning, and the table equals an uninterrupted run's.
for ranks in 1 2; do
  run=("$mpiexec" "${mpi_flags[@]}" -n "$ranks" "$jamvib")
  for command in structure modes; do
    if [ "$command" = structure ]; then
      flags=() other=(--contact-skin 0.05) out=b.csv other_out=a.csv table=b.csv fresh_table=fresh_structure.csv
    else
      flags=(--no-dos) other=(--kn 3) out=b other_out=a table=b.csv fresh_table=fresh.csv
    fi
    rm -rf a.* b.* a.checkpoint b.checkpoint
    cut_short
    "${run[@]}" "$command" "f*.dump" -o "$other_out" "${flags[@]}" "${other[@]}" --quiet 2>/dev/null \
      && fail "$command read a frame cut short"
    "${run[@]}" "$command" "f*.dump" -o "$out" "${flags[@]}" --quiet 2>/dev/null && fail "$command read a frame cut short"
    mend
    cp "$other_out.checkpoint/frame.0.cbor" "$out.checkpoint/frame.0.cbor"
    /usr/bin/python3 - "$out.checkpoint/frame.1.cbor" "$out.checkpoint/frame.2.cbor" <<'PY'
import sys
flipped = bytearray(open(sys.argv[1], "rb").read())
flipped[len(flipped) // 2] ^= 0x01
open(sys.argv[1], "wb").write(flipped)
cut = open(sys.argv[2], "rb").read()
open(sys.argv[2], "wb").write(cut[: len(cut) // 2])
PY
    "${run[@]}" "$command" "f*.dump" -o "$out" "${flags[@]}" --resume --quiet 2> err \
      || fail "$command on $ranks ranks: damaged frame files stopped the resume: $(cat err)"
    grep -q "frame.0.cbor is not used (it was made by a run with another description" err \
      || fail "$command on $ranks ranks: a frame file of another run was not refused: $(cat err)"
    grep -q "frame.1.cbor is not used (its content does not match its digest" err \
      || fail "$command on $ranks ranks: a tampered frame file was not refused: $(cat err)"
    grep -q "frame.2.cbor is not used (it cannot be read" err \
      || fail "$command on $ranks ranks: a truncated frame file was not refused: $(cat err)"
    [ "$(resumed b.json)" = 1 ] || fail "$command on $ranks ranks: $(resumed b.json) frames resumed, expected 1"
    same_table "$table" "$fresh_table" "$command on $ranks ranks: the table resumed beside damaged frame files differs"
  done
done

# Refusals, before any work: other options, frames changed since, --dump.
cut_short
"$jamvib" modes "f*.dump" -o r --no-dos --quiet 2>/dev/null && fail "modes read a frame cut short"
mend
if "$jamvib" modes "f*.dump" -o r --no-dos --resume --zmin 4 --quiet 2> err; then fail "resumed with another --zmin"; fi
grep -q "different run.*zmin" err || fail "the option that differs was not named: $(cat err)"
if "$jamvib" modes "f*.dump" -o r --no-dos --resume --quiet -mat_mumps_icntl_7 2 2> err; then
  fail "resumed with another PETSc option"
fi
grep -q "different run.*petsc_options" err || fail "the PETSc option that differs was not named: $(cat err)"
sed -i '10s/ 0\./ 0.1/' f20.dump
if "$jamvib" modes "f*.dump" -o r --no-dos --resume --quiet 2> err; then fail "resumed on a changed frame"; fi
grep -q "timestep 20.*changed since" err || fail "the changed frame was not named: $(cat err)"
[ ! -e r.csv ] || fail "a refused resume wrote a table"
if "$jamvib" structure "f*.dump" -o r.csv --resume --dump 'a.*.dump' 2> err; then fail "--resume with --dump"; fi
grep -q "resume cannot go on with --dump" err || fail "--resume with --dump: $(cat err)"
# Without --resume the checkpoint is discarded and every frame analysed.
"$jamvib" modes "f*.dump" -o r --no-dos --quiet
[ "$(resumed r.json)" = 0 ] || fail "a run without --resume took frames from the checkpoint"
echo "resume: ok"
