#!/usr/bin/env bash
# LAMMPS's binary dumps (`dump custom ... file.bin`) read directly: the host LAMMPS, on 2
# ranks (so frames come in 2 chunks), writes the same frames as text (%.17g) and as binary;
# `jamvib structure` gives the same table, byte for byte, from either, also from a binary
# file that is not named .bin (it is told by its magic string) and from all frames in one
# binary file. Truncated and corrupted binary files are one clear error line, exit 1.
set -euo pipefail
lmp=$1 jamvib=$2 mpiexec=$3
shift 3
mpi_flags=("$@")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/in.lmp" <<LAMMPS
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
set group all density 1.0
pair_style gran/hooke 1.0 NULL 0.5 NULL 0.0 0
pair_coeff * *
fix integrate all nve/sphere
fix damp all viscous 1.0
fix flat all enforce2d
fix squeeze all deform 1 x scale 0.9 y scale 0.9 remap x
timestep 0.02
dump text all custom 50 $work/frame.*.dump id type x y radius vx vy
dump_modify text format float %.17g time yes
dump binary all custom 50 $work/frame.*.bin id type x y radius vx vy
dump_modify binary time yes
dump scaled all custom 50 $work/all.bin id type xs ys diameter
run 350
LAMMPS
"$mpiexec" -n 2 "${mpi_flags[@]}" "$lmp" -nocite -log none -screen none -in "$work/in.lmp"
failed=0 passed=0
check() {  # name, status (0 = ok), detail
  if [ "$2" -eq 0 ]; then echo "ok   $1"; passed=$((passed + 1)); else echo "FAIL $1: $3"; failed=$((failed + 1)); fi
}
structure() {  # output, dumps...
  local out=$1
  shift
  "$jamvib" structure "$@" -o "$out" --quiet
}
structure "$work/text.csv" "$work/frame.*.dump"
structure "$work/binary.csv" "$work/frame.*.bin"
rows=$(($(wc -l < "$work/text.csv") - 1))
check "text dumps: 8 frames" $([ "$rows" -eq 8 ]; echo $?) "$rows frames"
cmp -s "$work/text.csv" "$work/binary.csv"; check "binary and text dumps give the same table" $? \
  "$(diff "$work/text.csv" "$work/binary.csv" | head -4)"
cp "$work/frame.350.bin" "$work/renamed.dat"
cp "$work/frame.350.dump" "$work/renamed.txt"
structure "$work/renamed.binary.csv" "$work/renamed.dat"
structure "$work/renamed.text.csv" "$work/renamed.txt"
cmp -s "$work/renamed.binary.csv" "$work/renamed.text.csv"; check "a binary dump named .dat is read as binary" $? ""
structure "$work/all.csv" "$work/all.bin"
# all.bin has no time column (no dump_modify time): compare all but the time field.
cut -d, -f1 "$work/all.csv" > "$work/all.steps"
cut -d, -f1 "$work/text.csv" > "$work/text.steps"
cmp -s "$work/all.steps" "$work/text.steps"; check "one binary file with all frames (xs ys diameter)" $? \
  "$(diff "$work/all.steps" "$work/text.steps" | head -4)"

refused() {  # name, expected message part, file
  local message status=0
  message=$("$jamvib" structure "$3" -o "$work/refused.csv" --quiet 2>&1) || status=$?
  if [ "$status" -eq 1 ] && [ "$(printf '%s\n' "$message" | wc -l)" -eq 1 ] && [[ "$message" == *"$2"* ]]; then
    check "$1" 0 ""
  else
    check "$1" 1 "exit $status, '$message'"
  fi
}
size=$(stat -c %s "$work/frame.350.bin")
head -c $((size - 100)) "$work/frame.350.bin" > "$work/cut.bin"
refused "binary dump cut in the atoms" "truncated frame at timestep 350" "$work/cut.bin"
head -c 60 "$work/frame.350.bin" > "$work/header.bin"
refused "binary dump cut in the header" "truncated binary dump: expected" "$work/header.bin"
# dd runs without the sanitizer build's LD_PRELOAD of the ASan runtime (it is not ours, and
# its aligned_alloc trips ASan).
patch_bytes() { env -u LD_PRELOAD dd "$@"; }
cp "$work/frame.350.bin" "$work/revision.bin"
printf '\x07' | patch_bytes of="$work/revision.bin" bs=1 seek=22 conv=notrunc status=none
refused "binary dump of another revision" "expected format revision 2, found 7" "$work/revision.bin"
cp "$work/frame.350.bin" "$work/count.bin"
printf '\xff\xff\xff\x7f' | patch_bytes of="$work/count.bin" bs=1 seek=34 conv=notrunc status=none
refused "binary dump with an absurd atom count" "atoms" "$work/count.bin"
cp "$work/frame.350.bin" "$work/columns.bin"
printf '\x00\x00\x00\x40' | patch_bytes of="$work/columns.bin" bs=1 seek=118 conv=notrunc status=none
refused "binary dump with an absurd column count" "columns, found 1073741824" "$work/columns.bin"
cp "$work/frame.350.bin" "$work/marker.bin"
printf '\xf5' | patch_bytes of="$work/marker.bin" bs=1 seek=0 conv=notrunc status=none
refused "binary dump with a wrong magic length" "byte 0: expected the LAMMPS binary dump marker -10" "$work/marker.bin"
refused "binary dump with a wrong magic length: what was read" "found -11 before the magic string DUMPCUSTOM" "$work/marker.bin"
cp "$work/frame.350.bin" "$work/again.bin"
message=$("$jamvib" structure "$work/frame.350.bin" "$work/again.bin" -o "$work/refused.csv" --quiet 2>&1) && status=0 || status=$?
same=0
[[ $status -eq 1 && "$message" == *"frame.350.bin: byte 26: timestep 350 is also the first timestep of $work/again.bin, byte 26"* ]] || same=1
check "one timestep in two binary dumps" $same "exit $status, '$message'"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
