#!/usr/bin/env bash
# Frames are independent: `jamvib structure` and `jamvib chi` on 2 MPI ranks write the
# same tables, byte for byte, as on 1 rank. Dumps come from the host LAMMPS.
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
dump frames all custom 50 $work/frame.*.dump id type x y radius
dump_modify frames format float %.17g
run 350
LAMMPS
"$lmp" -nocite -log none -screen none -in "$work/in.lmp"
for ranks in 1 2; do
  "$mpiexec" -n "$ranks" "${mpi_flags[@]}" "$jamvib" structure "$work/frame.*.dump" -o "$work/structure.$ranks.csv" --quiet
  "$mpiexec" -n "$ranks" "${mpi_flags[@]}" "$jamvib" chi "$work/frame.*.dump" --reference "$work/frame.0.dump" \
    -o "$work/chi.$ranks.csv"
done
failed=0
for table in structure chi; do
  rows=$(($(wc -l < "$work/$table.1.csv") - 1))
  if [ "$rows" -ne 8 ]; then echo "FAIL $table: $rows frames, expected 8"; failed=$((failed + 1)); continue; fi
  if cmp -s "$work/$table.1.csv" "$work/$table.2.csv"; then
    echo "ok   $table: 1 and 2 ranks identical ($rows frames)"
  else
    echo "FAIL $table: 1 and 2 ranks differ"; diff "$work/$table.1.csv" "$work/$table.2.csv" | head -5; failed=$((failed + 1))
  fi
done
echo "$((2 - failed)) passed, $failed failed"
[ "$failed" -eq 0 ]
