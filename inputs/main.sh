#!/usr/bin/env bash
# jamvib's main job: [PGS]'s compression–decompression protocol
# (inputs/protocol.lmp) in the host LAMMPS with jamvibplugin.so, for the monodisperse and
# the bidisperse system, then every analysis and the figures, into RESULTS (results/), with
# one page to look at them all: RESULTS/index.html.
#
#   inputs/main.sh [--system bidisperse|monodisperse|both] [--paper] [--n N] [--dim 2|3]
#                  [--delta X] [--xs X] [--realisations R] [--phi0 X] [--phi-max X]
#                  [--rate X] [--gamma G] [--dumps K] [--dump-format text|binary]
#                  [--quench] [--ranks P] [--jobs J] [--force] [--out DIR] [--build DIR]
#                  [-- extra lmp -var arguments]
#
# Default scene: both systems, N = 500, one realisation (a minute or two on 2 cores).
# --paper: N = 3000, three realisations (seeds 12345, 13345, 14345), both systems.
# --dim 3: spheres (bidisperse delta = 1/1.4, 50:50 by number as O'Hern et al. 2003;
#          phi0 0.55, phi_max 0.72 around phi_J ~ 0.64: the dynamic frames jam near 0.59);
#          2 (default) is the paper's discs.
# --delta, --xs: the bidisperse system's r_S/r_L (2d: 0.73) and area (3d: volume) fraction
#          of the small particles (2d: 0.5; 3d: delta^3/(1 + delta^3), 50:50 by number).
# --gamma: background damping of the cycle (default 10: KE/PE ~ 1e-4 near the transitions,
#          as [PGS]'s; 0.05 gives an inertial cycle, KE/PE ~ 1e-2).
# --dumps: frames over the cycle (default 200). --dump-format: text (%.17g) or binary
#          (LAMMPS's .bin: exact, a third of the disk); default binary from N = 20000.
# --quench: also every frame quenched to force balance (inputs/quench.lmp, FIRE), with its
#          own structure, pressure-onset densities, DOS, alpha and elastic moduli (B, G: they need
#          force balance, so only the quenched frames have them), in DIR/<system>/quenched.
# --ranks: MPI ranks of each realisation's LAMMPS run and analyses (default 1).
# --jobs: realisations (and systems) run side by side, J at a time (default: the number
#          of cores / --ranks); 1 runs them one after the other.
# Per realisation, stages.csv has every stage's wall seconds and peak memory per rank.
# Stages whose inputs and parameters did not change are skipped (--force reruns them); an
# interrupted analysis resumes from the frames it had written (jamvib --resume).
# Runs from the sources with a build made by `cmake --workflow --preset build` (build/, or
# --build DIR; results in results/ beside inputs/), or from an installed prefix P as
# P/share/jamvib/inputs/main.sh (`cmake --install build`: P/bin/jamvib, P/lib/jamvib and the
# LAMMPS of P/bin/jamvib-env.sh; results in ./results).
set -euo pipefail
# The whole script is one compound command, read before it runs: editing main.sh during a
# run cannot change what the run does.
{
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
prefix=$(cd "$here/../../.." && pwd)
installed=0
[ ! -f "$root/CMakeLists.txt" ] && [ -f "$prefix/bin/jamvib-env.sh" ] && installed=1
out="$root/results"
build="$root/build"
[ "$installed" = 1 ] && out="$PWD/results"
system=both n=500 dim=2 delta= xs= realisations=1 phi0= phi_max= rate=1e-4 gamma=10 quench=0 force=0 jobs=
ranks=1 dumps=200 dump_format=
extra=()
die() { echo "main.sh: $*" >&2; exit 1; }
while [ $# -gt 0 ]; do
  case "$1" in
    --system|--n|--dim|--delta|--xs|--realisations|--phi0|--phi-max|--rate|--gamma|--dumps|--dump-format|--ranks|--jobs|--out|--build)
      [ $# -ge 2 ] && [ -n "$2" ] || die "$1 needs a value (see --help)" ;;
  esac
  case "$1" in
    --system) system=${2:-}; shift 2 ;;
    --paper) n=3000; realisations=3; shift ;;
    --n) n=${2:-}; shift 2 ;;
    --dim) dim=${2:-}; shift 2 ;;
    --delta) delta=${2:-}; shift 2 ;;
    --xs) xs=${2:-}; shift 2 ;;
    --dumps) dumps=${2:-}; shift 2 ;;
    --dump-format) dump_format=${2:-}; shift 2 ;;
    --ranks) ranks=${2:-}; shift 2 ;;
    --realisations) realisations=${2:-}; shift 2 ;;
    --phi0) phi0=${2:-}; shift 2 ;;
    --phi-max) phi_max=${2:-}; shift 2 ;;
    --rate) rate=${2:-}; shift 2 ;;
    --gamma) gamma=${2:-}; shift 2 ;;
    --quench) quench=1; shift ;;
    --jobs) jobs=${2:-}; shift 2 ;;
    --force) force=1; shift ;;
    --out) out=$2; shift 2 ;;
    --build) build=$2; installed=0; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,36p' "$0"; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done

# Everything is checked before any long work starts.
case "$system" in
  both) systems=(bidisperse monodisperse) ;;
  bidisperse|monodisperse) systems=("$system") ;;
  *) die "unknown system '$system' (expected bidisperse, monodisperse or both)" ;;
esac
case "$dim" in
  2) : "${phi0:=0.80}" "${phi_max:=0.95}" "${delta:=0.73}" "${xs:=0.5}" ;;
  3) : "${phi0:=0.55}" "${phi_max:=0.72}" "${delta:=$(awk 'BEGIN {printf "%.17g", 1 / 1.4}')}"
     : "${xs:=$(awk -v d="$delta" 'BEGIN {printf "%.17g", d^3 / (1 + d^3)}')}" ;;
  *) die "--dim must be 2 or 3, got '$dim'" ;;
esac
is_number() { awk -v x="$1" 'BEGIN {exit !(x == x + 0 && x != "")}'; }
for pair in "n $n" "realisations $realisations" "phi0 $phi0" "phi-max $phi_max" "rate $rate" "gamma $gamma" \
            "delta $delta" "xs $xs" "dumps $dumps"; do
  set -- $pair
  is_number "$2" || die "--$1 must be a number, got '$2'"
done
awk -v n="$n" 'BEGIN {exit !(n >= 20 && n == int(n))}' || die "--n must be an integer >= 20, got $n"
awk -v r="$realisations" 'BEGIN {exit !(r >= 1 && r == int(r))}' || die "--realisations must be an integer >= 1"
[[ "$ranks" =~ ^[1-9][0-9]*$ ]] || die "--ranks must be an integer >= 1, got '$ranks'"
: "${jobs:=$(( $(nproc) / ranks > 0 ? $(nproc) / ranks : 1 ))}"
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || die "--jobs must be an integer >= 1, got '$jobs'"
[[ "$dumps" =~ ^[1-9][0-9]*$ ]] && [ "$dumps" -ge 10 ] || die "--dumps must be an integer >= 10, got '$dumps'"
awk -v d="$delta" 'BEGIN {exit !(d > 0 && d < 1)}' || die "--delta must lie in (0, 1), got $delta"
awk -v x="$xs" 'BEGIN {exit !(x > 0 && x < 1)}' || die "--xs must lie in (0, 1), got $xs"
if [ -z "$dump_format" ]; then
  dump_format=text
  [ "$n" -ge 20000 ] && dump_format=binary
fi
case "$dump_format" in
  text) ext=dump ;;
  binary) ext=bin ;;
  *) die "--dump-format must be text or binary, got '$dump_format'" ;;
esac
awk -v a="$phi0" -v b="$phi_max" 'BEGIN {exit !(a > 0.3 && b > a && b < 1)}' \
  || die "need 0.3 < phi0 < phi_max < 1 (phi0 = $phi0, phi_max = $phi_max): the cycle compresses from phi0 to phi_max"
awk -v r="$rate" 'BEGIN {exit !(r > 0 && r < 0.1)}' || die "--rate must lie in (0, 0.1), got $rate"
awk -v g="$gamma" 'BEGIN {exit !(g >= 0)}' || die "--gamma must be >= 0, got $gamma"
if [ "$installed" = 1 ]; then
  . "$prefix/bin/jamvib-env.sh"
  lmp=${JAMVIB_LMP:-}
  [ -x "$lmp" ] || die "no LAMMPS binary in $prefix/bin/jamvib-env.sh (JAMVIB_LMP='$lmp'): install from a build with LAMMPS_BINARY set"
  plugin_dir="$prefix/lib/jamvib"
  jamvib="$prefix/bin/jamvib"
  missing="the install in $prefix is incomplete; install again: cmake --install <build> --prefix $prefix"
else
  lmp=$(sed -n 's/^LAMMPS_BINARY:FILEPATH=//p' "$build/CMakeCache.txt" 2>/dev/null || true)
  [ -x "$lmp" ] || die "no LAMMPS binary recorded in $build/CMakeCache.txt; build first: cmake --workflow --preset build"
  plugin_dir="$build"
  jamvib="$build/analyzer/jamvib"
  missing="build first: cmake --workflow --preset build"
fi
# The protocol's own check of its timestep against the stability bound of the integration
# (dt_max of protocol.lmp, one rule), for these species and this damping.
stability=$(LAMMPS_PLUGIN_PATH="$plugin_dir" "$lmp" -nocite -log none -in "$here/protocol.lmp" -var print_dt_max yes -var dim "$dim" \
              -var delta "$delta" -var gamma "$gamma" 2>&1) \
  || die "--gamma $gamma: $(grep -m1 -o "protocol.lmp: .*" <<<"$stability" || echo "$here/protocol.lmp refused it")"
grep -q "^dt_max = " <<<"$stability" || die "cannot read dt_max from $here/protocol.lmp (with $lmp)"
[ -f "$plugin_dir/jamvibplugin.so" ] || die "no $plugin_dir/jamvibplugin.so; $missing"
[ -x "$jamvib" ] || die "no $jamvib; $missing"
py=/usr/bin/python3
[ -x "$py" ] || py=python3
"$py" -c "import matplotlib" 2>/dev/null || die "$py has no matplotlib (Debian: apt-get install python3-matplotlib)"

mkdir -p "$out" || die "cannot create the output folder $out"
out=$(cd "$out" && pwd)  # LAMMPS runs inside the output folders: every path absolute
# One main job per folder: a second one started into it would overwrite the first's files.
exec 9>"$out/.lock"
flock -n 9 || die "another main.sh is running in $out (lock $out/.lock); wait for it or use another --out"
# The LAMMPS inputs and the figures script as they are now: LAMMPS re-reads its input at
# every `jump SELF`, so an edit during a run would otherwise change the run midway.
mkdir -p "$out/.inputs"
for f in protocol.lmp quench.lmp figures.py results_page.py; do
  cp "$here/$f" "$out/.inputs/$f.partial" && mv "$out/.inputs/$f.partial" "$out/.inputs/$f"
done
inputs="$out/.inputs"
total_md=0 total_analysis=0
stages=7
say() { echo "main.sh: [$1] $2" >&2; }

# install_md PARTIAL DIR: a finished protocol run replaces DIR's own files. Realisation 0
# lives in the system's folder, which also holds realisation1/, realisation2/, ...: those
# are other runs (maybe running now) and stay.
install_md() {
  mkdir -p "$2"
  find "$2" -mindepth 1 -maxdepth 1 ! -name 'realisation*' -exec rm -rf {} +
  find "$1" -mindepth 1 -maxdepth 1 -exec mv -t "$2" {} +
  rmdir "$1"
}

# Each realisation's LAMMPS and jamvib run on --ranks MPI ranks (MPIEXEC overrides mpiexec).
mpi=()
if [ "$ranks" -gt 1 ]; then
  mpiexec=${MPIEXEC:-mpiexec}
  command -v "$mpiexec" >/dev/null || die "--ranks $ranks needs $mpiexec (Open MPI's mpiexec, or set MPIEXEC)"
  mpi=("$mpiexec" -n "$ranks")
  if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
  export OMPI_MCA_rmaps_base_oversubscribe=${OMPI_MCA_rmaps_base_oversubscribe:-1}
fi
timer=/usr/bin/time
[ -x "$timer" ] || die "no GNU time at $timer (Debian: apt-get install time; cmake/install-deps.sh does)"
# timed FILE STAGE COMMAND...: runs COMMAND and adds its row to FILE: wall seconds and the
# peak resident memory of its largest process (under mpiexec: of the largest rank), in KiB.
timed() {
  local file=$1 stage=$2 status=0
  shift 2
  [ -f "$file" ] || echo "stage,seconds,peak_rss_kib" > "$file"
  "$timer" -q -f '%e,%M' -o "$file.time" "$@" || status=$?
  echo "$stage,$(tail -n 1 "$file.time" 2>/dev/null)" >> "$file"
  rm -f "$file.time"
  return "$status"
}

# run_system NAME DELTA SEED DIR: protocol and analyses of one realisation into DIR.
run_system() {
  local name=$1 delta=$2 seed=$3 dir=$4 label
  label="$name ${dim}d N=$n seed $seed"
  local params="protocol=$(md5sum < "$inputs/protocol.lmp" | cut -c1-12) dim=$dim n=$n delta=$delta xs=$xs seed=$seed phi0=$phi0 phi_max=$phi_max rate=$rate gamma=$gamma dumps=$dumps format=$ext ranks=$ranks extra=${extra[*]:-}"
  if [ "$force" = 1 ] || [ "$(cat "$dir/.md.stamp" 2>/dev/null)" != "$params" ]; then
    say "1/$stages" "$label: LAMMPS protocol on $ranks rank(s) (log: $dir.partial/log.lammps)"
    rm -rf "$dir.partial"
    mkdir -p "$dir.partial"
    local start=$SECONDS
    (cd "$dir.partial" && timed .md.stages md env LAMMPS_PLUGIN_PATH="$plugin_dir" "${mpi[@]}" "$lmp" -nocite \
       -in "$inputs/protocol.lmp" -var out . -var dim "$dim" -var N "$n" -var delta "$delta" -var XS "$xs" \
       -var seed "$seed" -var phi0 "$phi0" -var phi_max "$phi_max" -var rate "$rate" -var gamma "$gamma" \
       -var dumps "$dumps" -var format "$ext" "${extra[@]}" -log log.lammps -screen none) \
      || die "LAMMPS failed; see $dir.partial/log.lammps"
    echo $((SECONDS - start)) > "$dir.partial/.md.seconds"
    echo "$params" > "$dir.partial/.md.stamp"
    install_md "$dir.partial" "$dir"
  else
    say "1/$stages" "$label: LAMMPS protocol up to date, skipped"
  fi
  local analysis="$params quench=$quench:$(md5sum < "$inputs/quench.lmp" | cut -c1-12) jamvib=$(stat -c %Y "$jamvib") figures=$(md5sum < "$inputs/figures.py" | cut -c1-12)"
  if [ "$force" = 0 ] && [ "$(cat "$dir/.analysis.stamp" 2>/dev/null)" = "$analysis" ]; then
    say "2-6/$stages" "$label: analyses up to date, skipped"
    return
  fi
  rm -f "$dir/.analysis.stamp"
  # The stage table starts with the MD's row; each analysis adds its own.
  local table="$dir/.stages.csv"
  cp "$dir/.md.stages" "$table" 2>/dev/null || rm -f "$table"
  local start=$SECONDS dumps_glob="$dir/cycle.*.$ext"
  # --resume: an analysis interrupted (or failed) midway goes on from the frames it wrote.
  local jv=(timed "$table")
  say "2/$stages" "$label: structure per frame (n_q, Z_q, rattlers, Q6 partials, pressure)"
  "${jv[@]}" structure "${mpi[@]}" "$jamvib" structure "$dumps_glob" -o "$dir/structure.csv" --resume --quiet \
    || die "jamvib structure failed"
  say "3/$stages" "$label: jamming and unjamming densities"
  "$jamvib" jamming "$dir/structure.csv" -o "$dir/jamming.json" >/dev/null || die "jamvib jamming failed"
  local law=power
  [ "$name" = monodisperse ] && law=offset
  local quenched_jamming=()
  if [ "$quench" = 1 ]; then
    say "3/$stages" "$label: every frame quenched to force balance (FIRE; log: $dir/quenched/log.lammps)"
    rm -rf "$dir/quenched" && mkdir -p "$dir/quenched"
    ls "$dir"/cycle.*."$ext" | sed 's/.*cycle\.\([0-9]*\)\.[a-z]*$/\1/' | sort -n > "$dir/quenched/steps.txt"
    (cd "$dir/quenched" && "${jv[@]}" quench env LAMMPS_PLUGIN_PATH="$plugin_dir" "${mpi[@]}" "$lmp" -nocite -in "$inputs/quench.lmp" -var in "$dir" \
       -var list steps.txt -var out . -var dim "$dim" -var format "$ext" -var delta "$delta" -log log.lammps -screen none) \
      || die "the quench failed; see $dir/quenched/log.lammps"
    "${mpi[@]}" "$jamvib" structure "$dir/quenched/cycle.*.dump" -o "$dir/quenched/structure.csv" --quiet \
      || die "jamvib structure (quenched) failed"
    "$jamvib" jamming "$dir/quenched/structure.csv" --on pressure -o "$dir/quenched/jamming.json" >/dev/null \
      || die "jamvib jamming --on pressure failed"
    "${jv[@]}" quenched_modes "${mpi[@]}" "$jamvib" modes "$dir/quenched/cycle.*.dump" -o "$dir/quenched/modes" --no-dos \
      --resume --quiet || die "jamvib modes (quenched) failed"
    "$jamvib" alpha "$dir/quenched/modes.csv" --jamming "$dir/quenched/jamming.json" --law "$law" \
      -o "$dir/quenched/alpha.json" >/dev/null || die "jamvib alpha (quenched) failed"
    # The elastic moduli need force balance: the quenched frames only.
    "${jv[@]}" quenched_moduli "${mpi[@]}" "$jamvib" moduli "$dir/quenched/cycle.*.dump" -o "$dir/quenched/moduli.csv" \
      --jamming "$dir/quenched/jamming.json" --quiet || die "jamvib moduli (quenched) failed"
    quenched_jamming=(--quenched-jamming "$dir/quenched/jamming.json")
  fi
  # Per frame only what alpha and the rigidity test need (the counts in alpha's windows and
  # the zero/negative modes); the DOS only at the frames Fig. 3 draws, below.
  say "4/$stages" "$label: vibrations per frame (alpha and zero/negative modes by exact counts)"
  "${jv[@]}" modes "${mpi[@]}" "$jamvib" modes "$dumps_glob" -o "$dir/modes" --no-dos --resume --quiet \
    || die "jamvib modes failed"
  "$jamvib" alpha "$dir/modes.csv" --jamming "$dir/jamming.json" "${quenched_jamming[@]}" --law "$law" \
    -o "$dir/alpha.json" >/dev/null || die "jamvib alpha failed"
  # The three states of Figs. 3 and 5 must be jammed: on each branch the least dense frame
  # at or above the density whose rattler-free network is rigid (only the d translations
  # are zero modes) and has an alpha.
  local states_text densest states=() steps=()
  states_text=$("$jamvib" states "$dir/structure.csv" "$dir/modes.csv" --jamming "$dir/jamming.json" \
    -o "$dir/states.json" --print-steps) || die "choosing the three states failed"
  mapfile -t states <<< "$states_text"  # phi_J, phi_max, phi_uJ
  densest=${states[1]}
  for s in "${states[@]}"; do steps+=(--step "$s"); done
  local dos_text dos_steps=()
  dos_text=$("$jamvib" states "$dir/structure.csv" "$dir/modes.csv" --jamming "$dir/jamming.json" --print-dos-steps \
    --quiet) || die "choosing the DOS frames failed"
  for s in $dos_text; do dos_steps+=(--step "$s"); done
  say "4/$stages" "$label: DOS by exact counts at the $((${#dos_steps[@]} / 2)) frames Fig. 3 draws"
  "${jv[@]}" dos "${mpi[@]}" "$jamvib" modes "$dumps_glob" "${dos_steps[@]}" -o "$dir/dos" --resume --quiet \
    || die "jamvib modes (DOS frames) failed"
  if [ "$quench" = 1 ]; then
    "${jv[@]}" quenched_dos "${mpi[@]}" "$jamvib" modes "$dir/quenched/cycle.*.dump" "${steps[@]}" -o "$dir/quenched/dos" \
      --resume --quiet || die "jamvib modes (quenched DOS frames) failed"
  fi
  say "4/$stages" "$label: X_q against the phi_max frame; modes at omega = 0.05 at the three states"
  "${jv[@]}" chi "${mpi[@]}" "$jamvib" chi "$dumps_glob" --reference "$dir/cycle.$densest.$ext" -o "$dir/chi.csv" \
    || die "jamvib chi failed"
  # Each frame once (phi_J may be the densest frame): jamvib refuses a file given twice.
  local state_dumps=()
  local -A state_seen=()
  for s in "${states[@]}"; do
    [ -n "${state_seen[$s]:-}" ] || state_dumps+=("$dir/cycle.$s.$ext")
    state_seen[$s]=1
  done
  "$jamvib" chi "${state_dumps[@]}" --reference "$dir/cycle.$densest.$ext" -o "$dir/chi_states.csv" \
    --per-atom "$dir/chi_atoms" || die "jamvib chi --per-atom failed"
  "${jv[@]}" modes_w005 "${mpi[@]}" "$jamvib" modes "$dumps_glob" "${steps[@]}" -o "$dir/modes_w005" --method target \
    --target-omega 0.05 --nev 12 --quiet || die "jamvib modes --method target failed"
  say "5/$stages" "$label: S(q) at the three states"
  for s in "${states[@]}"; do
    "${jv[@]}" sq "$jamvib" sq "$dumps_glob" --step "$s" -o "$dir/sq.$s.csv" || die "jamvib sq failed"
  done
  echo $((SECONDS - start)) > "$dir/.analysis.seconds"
  mv "$table" "$dir/stages.csv"
  echo "$analysis" > "$dir/.analysis.stamp"
}

# The realisations, --jobs at a time, each in its own processes on --ranks cores (one BLAS
# thread each when several share the machine, unless the caller chose otherwise).
if [ "$jobs" -gt 1 ] || [ "$ranks" -gt 1 ]; then
  export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1} OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
fi
pids=()
reap() {  # collects the realisations that have finished; the first that failed stops all
  local k
  for k in "${!pids[@]}"; do
    kill -0 "${pids[k]}" 2>/dev/null && continue
    if ! wait "${pids[k]}"; then
      for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
      die "a realisation failed (its message is above); the others were stopped"
    fi
    unset 'pids[k]'
  done
}
dirs=()
# The scene, for the figures and the results page.
{
  echo "{\"dim\": $dim, \"N\": $n, \"ranks\": $ranks, \"dump_format\": \"$dump_format\", \"systems\": {"
  echo "  \"bidisperse\": {\"delta\": $delta, \"xs\": $xs}, \"monodisperse\": {\"delta\": 0}}}"
} > "$out/scene.json.partial" && mv "$out/scene.json.partial" "$out/scene.json"
for name in "${systems[@]}"; do
  system_delta=$delta
  [ "$name" = monodisperse ] && system_delta=0
  for ((r = 0; r < realisations; r++)); do
    dir="$out/$name"
    [ "$r" -gt 0 ] && dir="$out/$name/realisation$r"
    seed=$((12345 + 1000 * r))
    while reap && [ "${#pids[@]}" -ge "$jobs" ]; do sleep 0.2; done
    run_system "$name" "$system_delta" "$seed" "$dir" &
    pids+=($!)
    dirs+=("$dir")
  done
done
while reap && [ "${#pids[@]}" -gt 0 ]; do sleep 0.2; done
for dir in "${dirs[@]}"; do
  total_md=$((total_md + $(cat "$dir/.md.seconds")))
  total_analysis=$((total_analysis + $(cat "$dir/.analysis.seconds")))
done

say "6/$stages" "figures (fig1_structure, fig3_dos, fig4_alpha, fig5_modes, figS_sq)"
"$py" "$inputs/figures.py" "$out" || die "figures failed"
say "7/$stages" "summary"
"$jamvib" info > "$out/stack.json.partial" && mv "$out/stack.json.partial" "$out/stack.json"
system_dirs=()
for name in "${systems[@]}"; do system_dirs+=("$out/$name"); done
"$jamvib" summary "${system_dirs[@]}" --realisations "$realisations" --n "$n" --md-seconds "$total_md" \
  --analysis-seconds "$total_analysis" --wall-seconds "$SECONDS" --jobs "$jobs" -o "$out/summary.json" \
  || die "summary failed"
"$py" "$inputs/results_page.py" "$out" "system=$system" "dimension=$dim" "N=$n" "delta (bidisperse)=$delta" \
  "X_S (bidisperse)=$xs" "realisations=$realisations" "phi0=$phi0" "phi_max=$phi_max" "rate=$rate" "gamma=$gamma" \
  "dumps=$dumps" "dump format=$dump_format" "MPI ranks per realisation=$ranks" "quench=$quench" \
  "extra LAMMPS variables=${extra[*]:-none}" \
  || die "the results page failed"
echo "main.sh: done: $out/index.html in $SECONDS s ($jobs side by side; summed over the realisations: MD $total_md s, analysis $total_analysis s)" >&2
exit
}
