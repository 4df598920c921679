#!/usr/bin/env bash
# jamvib benchmarks: each one runs jamvib and its peer alternately (A B A B ...) in the
# same conditions and reports the median and min–max of the times and their ratio, or
# an error against run time, as one row of tests/benchmarks/RESULTS.md.
#
#   tests/benchmarks/run.sh [--quick] [--only WORD] [--build DIR]
#   Without --only, every benchmark runs and RESULTS.md is written afresh (about an hour
#   on 2 cores; --quick: 3 rounds, shorter MD runs, faster timestep sweep, no 10^6 scaling
#   point). --only WORD runs one benchmark and appends its row: deform/cosine, hexorder,
#   contactorder-parts, contact/atom, nonaffine, sq, structure, modes, moduli, mainjob, scaling, tolerance,
#   dynmat, timestep, dos, tables.
# This script builds the inputs, runs and times; the Python side (the numpy/scipy peers,
# the analysis of what a benchmark leaves in the work directory, the plots) is bench.py.
set -euo pipefail
shopt -s inherit_errexit
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build="$root/build"
repeats=5
steps=10000
only=""
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) repeats=3; steps=2000; shift ;;
    --build) build=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    *) echo "run.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
lmp=$(sed -n 's/^LAMMPS_BINARY:FILEPATH=//p' "$build/CMakeCache.txt")
[ -x "$lmp" ] || { echo "run.sh: no LAMMPS binary in $build/CMakeCache.txt; build first" >&2; exit 1; }
export LAMMPS_PLUGIN_PATH="$build"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

die() { echo "run.sh: $*" >&2; kill -TERM $$; exit 1; }
loop_time() {  # input style [modify] -> seconds of the input's last run loop (or of its Modify section)
  if ! "$lmp" -nocite -screen none -log "$work/log" -in "$1" -var style "$2" -var steps "$steps" >/dev/null 2>&1 \
     || ! grep -q "^Total wall time" "$work/log"; then
    die "LAMMPS failed on $1 with style $2: $(grep -m1 ERROR "$work/log")"
  fi
  if [ "${3:-}" = modify ]; then
    awk '/^Modify +\|/ {t=$3} END {print t}' "$work/log"
  else
    awk '/^Loop time of/ {t=$4} END {print t}' "$work/log"
  fi
}
column() {  # CSV FIELD -> value of FIELD in the first data row
  awk -F, -v f="$2" 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == f) c = i} NR == 2 {print (c ? $c : "")}' "$1"
}
# run_modes OUT jamvib-modes-arguments...: jamvib modes into OUT.* (stale OUT.* removed
# first, so a failure cannot leave the previous run's numbers to be read).
run_modes() {
  local out=$1
  shift
  rm -f "$out".*
  "$build/analyzer/jamvib" modes -o "$out" --quiet "$@" || die "jamvib modes $* failed"
}
seconds() {  # OUT -> solve + counts seconds of the run written to OUT.csv
  awk -v a="$(column "$1.csv" seconds_solve)" -v b="$(column "$1.csv" seconds_counts)" 'BEGIN {print a + b}'
}
# Packings are kept between runs (FIRE on 10^5 discs takes tens of minutes on 2 cores), under
# the cache folder of the LAMMPS build, keyed by the script and the LAMMPS binary.
packings="${XDG_CACHE_HOME:-$HOME/.cache}/jamvib/benchmark-packings/$(cat "$root/tests/analyzer/jammed_packing.lmp" "$lmp" | md5sum | cut -c1-12)"
packing() {  # N -> a jammed packing of N discs at force balance (FIRE), made once
  local file="$packings/jammed$1.dump"
  if [ ! -f "$file" ]; then
    mkdir -p "$packings"
    (cd "$work" && "$lmp" -nocite -screen none -log none -in "$root/tests/analyzer/jammed_packing.lmp" \
      -var n "$1" -var out "jammed$1.dump" >/dev/null) || die "making the $1-disc packing failed"
    mv "$work/jammed$1.dump" "$file.partial" && mv "$file.partial" "$file"
  fi
  echo "$file"
}
crystal() {  # N DIM -> path of a jittered crystal dump (crystal.lmp; made once)
  local file="$work/crystal$1d$2.dump"
  [ -f "$file" ] || (cd "$work" && "$lmp" -nocite -screen none -log none -in "$here/crystal.lmp" -var N "$1" \
    -var dim "$2" -var out "crystal$1d$2" >/dev/null) || die "making the $1-site crystal failed"
  echo "$file"
}
dense_reference() {  # -> prefix of the dense solve of the 3000-disc packing, made once
  [ -f "$work/dense3000.csv" ] || run_modes "$work/dense3000" "$(packing 3000)" --method dense
  echo "$work/dense3000"
}
read_seconds() {  # structure JSON -> seconds outside the analysis (reading, checking, writing)
  /usr/bin/python3 -c 'import json, sys; s = json.load(open(sys.argv[1]))["seconds"]; print(s["total"] - s["analysis_rank0"])' "$1"
}
stats() {  # values... -> "median min max"
  printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {m = NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2; print m, v[1], v[NR]}'
}
bench() {  # SUBCOMMAND ARGS...: the Python side (peers, analysis, plots); bench.py -h lists them
  /usr/bin/python3 "$here/bench.py" "$@"
}

blas=$("$build/analyzer/jamvib" info 2>/dev/null | bench blas 2>/dev/null || echo unknown)
machine="$(nproc) cores, $(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1), BLAS $blas"
# A whole run writes RESULTS.md afresh (into a scratch copy, moved into place only when
# every benchmark has finished); --only appends its rows to the existing file.
results="$here/RESULTS.md"
[ -z "$only" ] && results="$work/RESULTS.md"
[ -f "$results" ] || printf '# jamvib benchmark results\n\nWritten by `tests/benchmarks/run.sh` (all rows; `--quick` for a few-minute variant with 3 rounds, `--only WORD` appends the rows of one benchmark). Each row says what was timed and how. Peer rows: jamvib and its peer run alternately (A B A B …) in one session; median and min–max of the rounds; ratio = median(jamvib)/median(peer), below 1 when jamvib is faster. Where a baseline is named, both times have the median baseline (the MD alone) subtracted, so the ratio compares the analyses themselves. Absolute times are indicative only (shared machine, 2 cores).\n\n| date | benchmark | command | N | steps | machine | jamvib median [min–max] s | peer median [min–max] s | ratio |\n|---|---|---|---|---|---|---|---|---|\n' > "$results"
flag=$( [ "$steps" != 10000 ] && echo ' --quick' || true)

# compare WORD TITLE INPUT OURS PEER [BASELINE [modify]]: alternate OURS and PEER (and
# BASELINE) runs; WORD is the --only word that selects this benchmark alone. `modify`
# times LAMMPS's Modify section instead of the whole loop: a compute invoked by fix
# ave/time runs there, away from the pair style's noise.
compare() {
  local word=$1 title=$2 input=$3 a=$4 b=$5 base=${6:-} section=${7:-loop}
  [[ -z "$only" || "$word" == *"$only"* ]] || return 0
  echo "benchmark: $title ($repeats rounds, $steps steps)" >&2
  local ours=() peer=() baseline=()
  for ((i = 0; i < repeats; i++)); do
    ours+=("$(loop_time "$input" "$a" "$section")")
    peer+=("$(loop_time "$input" "$b" "$section")")
    [ -n "$base" ] && baseline+=("$(loop_time "$input" "$base" "$section")")
  done
  local shift=0
  if [ -n "$base" ]; then
    read -r shift _ _ < <(stats "${baseline[@]}")
    mapfile -t ours < <(printf '%s\n' "${ours[@]}" | awk -v s="$shift" '{print $1 - s}')
    mapfile -t peer < <(printf '%s\n' "${peer[@]}" | awk -v s="$shift" '{print $1 - s}')
    title="$title (MD baseline $shift s subtracted)"
  fi
  read -r om omin omax < <(stats "${ours[@]}")
  read -r pm pmin pmax < <(stats "${peer[@]}")
  local ratio
  ratio=$(awk -v a="$om" -v b="$pm" 'BEGIN {printf "%.3f", a/b}')
  local timer="LAMMPS loop times"
  [ "$section" = modify ] && timer="LAMMPS Modify-section times (the compute runs in fix ave/time)"
  printf '| %s | %s; %s | `tests/benchmarks/run.sh%s --only %s` | 3000 | %s | %s | %.4g [%.4g–%.4g] | %.4g [%.4g–%.4g] | %s |\n' \
    "$(date -u +%F)" "$title" "$timer" "$flag" "$word" "$steps" "$machine" "$om" "$omin" "$omax" "$pm" "$pmin" "$pmax" "$ratio" >> "$results"
  echo "$title: ratio $ratio (medians $om s vs $pm s)" >&2
}

compare deform/cosine "fix deform/cosine vs fix deform variable" "$here/deform_cosine.lmp" cosine stock
compare hexorder "compute contactorder/atom rattlers no partials no (per-atom Q6 + Z) vs hexorder/atom (nnn 6), every step" "$here/contactorder.lmp" contactorder/qz hexorder none modify
compare hexorder "compute contactorder/atom (default: Q6, Z, rattlers, partials) vs hexorder/atom (nnn 6), every step" "$here/contactorder.lmp" contactorder hexorder none modify
compare contactorder-parts "compute contactorder/atom partials no (Q6 + Z + rattlers) vs rattlers no partials no, every step" "$here/contactorder.lmp" contactorder/rattlers contactorder/qz none modify
compare contactorder-parts "compute contactorder/atom rattlers no (Q6 + Z + partials) vs rattlers no partials no, every step" "$here/contactorder.lmp" contactorder/partials contactorder/qz none modify
compare contact/atom "compute contactorder/atom vs contact/atom, every step" "$here/contactorder.lmp" contactorder contact none modify
compare nonaffine "compute nonaffine/atom vs fix nonaffine/displacement d2min, every step" "$here/nonaffine.lmp" nonaffine stock none

# S(q) of a 3000-disc frame up to q_max = 20/r_L: recurrences vs the direct cos/sin sum.
if [[ -z "$only" || "sq" == *"$only"* ]]; then
  echo "benchmark: S(q) recurrences vs direct sum" >&2
  read -r n om omin omax pm pmin pmax ratio worst < <("$build/tests/bench_structure_factor" 3000 "$repeats")
  printf '| %s | S(q) to q_max = 20/r_L: jamvib recurrences vs direct cos/sin sum (max abs ΔS %s); in-process timers of bench_structure_factor, alternated | `tests/benchmarks/run.sh%s --only sq` | %s | - | %s | %.4g [%.4g–%.4g] | %.4g [%.4g–%.4g] | %s |\n' \
    "$(date -u +%F)" "$worst" "$flag" "$n" "$machine" "$om" "$omin" "$omax" "$pm" "$pmin" "$pmax" "$ratio" >> "$results"
  echo "S(q): ratio $ratio (medians $om s vs $pm s, max |dS| $worst)" >&2
fi

# jamvib structure: frames per second at N = 3000 (10 copies of a frame) and N = 10^6.
if [[ -z "$only" || "structure" == *"$only"* ]]; then
  for n in 3000 1000000; do
    (cd "$work" && "$lmp" -nocite -screen none -log none -in "$here/frames.lmp" -var N "$n" -var out "frames$n" >/dev/null)
    copies=$([ "$n" = 3000 ] && echo 10 || echo 1)
    files=()
    for ((c = 0; c < copies; c++)); do
      sed "2s/.*/$c/" "$work/frames$n.dump" > "$work/frames$n.$c.dump"
      files+=("$work/frames$n.$c.dump")
    done
    times=() reads=()
    for ((i = 0; i < repeats; i++)); do
      start=$(date +%s.%N)
      "$build/analyzer/jamvib" structure "${files[@]}" -o "$work/structure.csv" --quiet
      times+=("$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')")
      reads+=("$(read_seconds "$work/structure.json")")
    done
    read -r m mn mx < <(stats "${times[@]}")
    read -r rm_ rmn rmx < <(stats "${reads[@]}")
    rate=$(awk -v f="$copies" -v t="$m" 'BEGIN {printf "%.3g", f / t}')
    printf '| %s | jamvib structure (read + contacts + rattlers + Q6 partials), %s text frame(s) (%%.17g): %s frames/s; wall time of the process (reading and checking alone, total − analysis of the JSON: %.3g [%.3g–%.3g] s) | `tests/benchmarks/run.sh%s --only structure` | %s | - | %s | %.4g [%.4g–%.4g] | - | - |\n' \
      "$(date -u +%F)" "$copies" "$rate" "$rm_" "$rmn" "$rmx" "$flag" "$n" "$machine" "$m" "$mn" "$mx" >> "$results"
    echo "structure N=$n: $rate frames/s (median $m s for $copies frames, reading $rm_ s)" >&2
    if [ "$n" = 1000000 ]; then
      # The same frame as LAMMPS's binary dump (write_dump ... .bin in frames.lmp).
      times=() reads=()
      for ((i = 0; i < repeats; i++)); do
        start=$(date +%s.%N)
        "$build/analyzer/jamvib" structure "$work/frames$n.bin" -o "$work/structure.bin.csv" --quiet
        times+=("$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')")
        reads+=("$(read_seconds "$work/structure.bin.json")")
      done
      cmp -s "$work/structure.csv" "$work/structure.bin.csv" ||
        die "jamvib structure: the binary dump of the $n-disc frame gives another table than its text dump"
      read -r m mn mx < <(stats "${times[@]}")
      read -r rm_ rmn rmx < <(stats "${reads[@]}")
      printf '| %s | jamvib structure, the same frame as a LAMMPS binary dump (dump custom .bin), same table as from text; wall time of the process (reading and checking alone, total − analysis of the JSON: %.3g [%.3g–%.3g] s) | `tests/benchmarks/run.sh%s --only structure` | %s | - | %s | %.4g [%.4g–%.4g] | - | - |\n' \
        "$(date -u +%F)" "$rm_" "$rmn" "$rmx" "$flag" "$n" "$machine" "$m" "$mn" "$mx" >> "$results"
      echo "structure N=$n binary: median $m s, reading $rm_ s" >&2
    fi
    rm -f "$work"/frames$n*.dump "$work"/frames$n.bin
  done
fi

# jamvib modes on a 3000-disc jammed bidisperse packing (FIRE, force balance), peers on the
# exported matrix; times are each side's own in-process solve timer, alternated; the
# agreement of the eigenvalues, relative to the largest, in the row.
if [[ -z "$only" || "modes" == *"$only"* ]]; then
  echo "benchmark: jamvib modes vs numpy/scipy (making the 3000-disc packing, ~40 s)" >&2
  jammed=$(packing 3000)
  run_modes "$work/export" "$jammed" --method inertia --export-matrix "$work/m"
  mtx=$(ls "$work"/m.*.mtx)
  step=$(column "$work/export.csv" step)
  row() {  # TITLE SKIP ours... -- peer...: SKIP = the peer's zero modes jamvib deflates
    local title=$1 skip=$2
    shift 2
    local ours=() theirs=() args=() peer_args=() side=ours
    for a in "$@"; do
      if [ "$a" = "--" ]; then side=peer; continue; fi
      if [ $side = ours ]; then args+=("$a"); else peer_args+=("$a"); fi
    done
    for ((i = 0; i < repeats; i++)); do
      run_modes "$work/ours" "$jammed" "${args[@]}"
      ours+=("$(seconds "$work/ours")")
      theirs+=("$(bench peer-eigen "$mtx" "${peer_args[@]}")")
    done
    local agreement
    agreement=$(bench modes-agreement "$work/ours.$step.eigenvalues.csv" "$mtx.${peer_args[0]}.txt" "$skip")
    read -r om omin omax < <(stats "${ours[@]}")
    read -r pm pmin pmax < <(stats "${theirs[@]}")
    local ratio
    ratio=$(awk -v a="$om" -v b="$pm" 'BEGIN {printf "%.3f", a/b}')
    printf '| %s | %s; eigenvalues agree to %s of the largest; each side'"'"'s in-process solve time, the peer on the matrix jamvib exported | `tests/benchmarks/run.sh%s --only modes` | 3000 | - | %s | %.4g [%.4g–%.4g] | %.4g [%.4g–%.4g] | %s |\n' \
      "$(date -u +%F)" "$title" "$agreement" "$flag" "$machine" "$om" "$omin" "$omax" "$pm" "$pmin" "$pmax" "$ratio" >> "$results"
    echo "$title: ratio $ratio (medians $om s vs $pm s), agreement $agreement" >&2
  }
  row "jamvib modes --method dense (LAPACK dsyevd, values) vs numpy.linalg.eigvalsh" 0 --method dense -- eigvalsh
  cp "$work/ours.$step.dos.csv" "$work/dense.dos.csv"
  dense_solve=$(column "$work/ours.csv" seconds_solve)
  row "jamvib modes --method lowest --nev 100 --alpha-estimator none (shift-invert, deflated translations, inertia check of completeness; no alpha, which the peer does not fit) vs scipy eigsh shift-invert k = 100" \
    2 --method lowest --nev 100 --alpha-estimator none -- eigsh 100
  # inertia DOS (the default log bins, 10 per decade) against the dense solve of the same session: identical counts.
  times=()
  for ((i = 0; i < repeats; i++)); do
    run_modes "$work/ours" "$jammed" --method inertia --alpha-estimator none
    times+=("$(seconds "$work/ours")")
  done
  read -r im imin imax < <(stats "${times[@]}")
  same=$(cmp -s <(cut -d, -f1-5 "$work/dense.dos.csv") <(cut -d, -f1-5 "$work/ours.$step.dos.csv") && echo identical || echo DIFFERENT)
  ratio=$(awk -v a="$im" -v b="$dense_solve" 'BEGIN {printf "%.3f", a/b}')
  printf '| %s | jamvib modes --method inertia (default bins, exact counts, no alpha) vs --method dense; bin counts %s; solve + counts timers of each | `tests/benchmarks/run.sh%s --only modes` | 3000 | - | %s | %.4g [%.4g–%.4g] | %.4g (last dense run) | %s |\n' \
    "$(date -u +%F)" "$same" "$flag" "$machine" "$im" "$imin" "$imax" "$dense_solve" "$ratio" >> "$results"
  echo "inertia vs dense: ratio $ratio, bins $same" >&2
fi

# The elastic moduli of a frame (one stability check, one factorisation, d(d+1)/2 solves)
# against what `modes --no-dos` costs on the same frame (alpha's exact counts): the
# analyzer's own timers of each (assembly included), alternated; the 3000-disc packing at
# force balance, and a jittered 10^5-site crystal (2·10^5 dofs; FIRE does not bring 10^5
# discs to force balance within its 2·10^5 iterations, and the cost does not need it).
if [[ -z "$only" || "moduli" == *"$only"* ]]; then
  for frame_moduli in "3000 jammed packing:$(packing 3000)" "100000-site crystal:$(crystal 100000 2)"; do
    what=${frame_moduli%%:*} jammed_moduli=${frame_moduli#*:}
    ours=() theirs=()
    for ((i = 0; i < repeats; i++)); do
      rm -f "$work/moduli".*
      "$build/analyzer/jamvib" moduli "$jammed_moduli" -o "$work/moduli.csv" --quiet || die "jamvib moduli failed"
      ours+=("$(/usr/bin/python3 -c 'import json, sys; f = json.load(open(sys.argv[1]))["frames"][0]; assert f["status"] == "stable", f["reason"]; print(sum(f["seconds"].values()))' "$work/moduli.json")")
      run_modes "$work/ours" "$jammed_moduli" --no-dos
      theirs+=("$(awk -v a="$(column "$work/ours.csv" seconds_assembly)" -v b="$(seconds "$work/ours")" 'BEGIN {print a + b}')")
    done
    residual=$(column "$work/moduli.csv" residual)
    dofs=$(column "$work/ours.csv" dofs)
    read -r om omin omax < <(stats "${ours[@]}")
    read -r pm pmin pmax < <(stats "${theirs[@]}")
    ratio=$(awk -v a="$om" -v b="$pm" 'BEGIN {printf "%.3f", a/b}')
    printf '| %s | jamvib moduli (stability check, one factorisation, 3 solves; largest backward error %s) vs jamvib modes --no-dos on the same frame (%s, %s dofs); the analyzer'"'"'s timers of each, assembly included | `tests/benchmarks/run.sh%s --only moduli` | %s | - | %s | %.4g [%.4g–%.4g] | %.4g [%.4g–%.4g] | %s |\n' \
      "$(date -u +%F)" "$residual" "$what" "$dofs" "$flag" "${what%% *}" "$machine" "$om" "$omin" "$omax" "$pm" "$pmin" "$pmax" "$ratio" >> "$results"
    echo "moduli vs modes --no-dos, $what: ratio $ratio (medians $om s vs $pm s)" >&2
  done
fi
# Scaling of the analyzer's stages with N on a jittered crystal (rigid: only the d
# translations are zero modes), on 1 and 2 ranks: 2d at N = 10^3 … 10^5 (--quick) or
# … 10^6, and one 3d point (fcc, N = 10976; at 32000 inertia and lowest take ~2 minutes
# each). Methods: inertia (4 bins: exact counts), lowest (K = 100; up to 10^5 sites: at
# 10^6 one solve takes ~15 minutes) and kpm (512 moments, 4 probes). Per run: assembly and solve (+ counts) from the analyzer's own
# timers, the whole process's wall time and peak resident memory per rank (GNU time, one
# per rank); the exponent of solve time against dofs by least squares in log–log.
if [[ -z "$only" || "scaling" == *"$only"* ]]; then
  sizes=(1000 10000 100000)
  [ "$repeats" -ge 5 ] && sizes+=(1000000)
  mpiexec=$(sed -n 's/^MPIEXEC_EXECUTABLE:FILEPATH=//p' "$build/CMakeCache.txt")
  scale_run() {  # METHOD RANKS DUMP -> "dofs assembly solve wall peak_MiB_per_rank"
    rm -f "$work/rss" "$work"/scale.*
    "$mpiexec" -n "$2" --oversubscribe --allow-run-as-root /usr/bin/time -f "%e %M" -a -o "$work/rss" \
      "$build/analyzer/jamvib" modes "$3" -o "$work/scale" --method "$1" --bins 4 --nev 100 --alpha-estimator none \
      --kpm-moments 512 --kpm-probes 4 --quiet || die "jamvib modes --method $1 on $2 rank(s) failed on $3"
    printf '%s %s %s ' "$(column "$work/scale.csv" dofs)" "$(column "$work/scale.csv" seconds_assembly)" "$(seconds "$work/scale")"
    awk '{if ($1 > w) w = $1; if ($2 > m) m = $2} END {printf "%s %.0f\n", w, m / 1024}' "$work/rss"
  }
  for method in inertia lowest kpm; do
    for ranks in 1 2; do
      points=() largest=0
      for n in "${sizes[@]}"; do
        [ "$method" = lowest ] && [ "$n" -gt 100000 ] && continue
        largest=$n
        points+=("$(scale_run "$method" "$ranks" "$(crystal "$n" 2)")")
        echo "  $method, $ranks rank(s): ${points[-1]} (dofs assembly solve wall MiB)" >&2
      done
      fit=$(printf '%s\n' "${points[@]}" | awk '{x = log($1); y = log($3); sx += x; sy += y; sxx += x*x; sxy += x*y; n++}
        END {printf "%.2f", (n*sxy - sx*sy) / (n*sxx - sx*sx)}')
      list=$(printf '%s\n' "${points[@]}" | awk '{printf "%s%d dofs: solve %.3g s, assembly %.3g s, wall %.3g s, %d MiB/rank", (NR > 1 ? "; " : ""), $1, $3, $2, $4, $5}')
      printf '| %s | scaling of jamvib modes --method %s, 2d crystal, %s rank(s): solve time ~ dofs^%s (%s); times from the analyzer'"'"'s timers, wall and peak RSS from GNU time | `tests/benchmarks/run.sh%s --only scaling` | %s–%s | - | %s | - | - | - |\n' \
        "$(date -u +%F)" "$method" "$ranks" "$fit" "$list" "$flag" "${sizes[0]}" "$largest" "$machine" >> "$results"
      echo "scaling $method on $ranks rank(s): exponent $fit" >&2
    done
  done
  list=""
  for method in inertia lowest kpm; do
    for ranks in 1 2; do
      read -r dofs assembly solve wall mib < <(scale_run "$method" "$ranks" "$(crystal 11000 3)")
      list+="${list:+; }$(printf '%s on %s rank(s): solve %.3g s, assembly %.3g s, wall %.3g s, %s MiB/rank' \
        "$method" "$ranks" "$solve" "$assembly" "$wall" "$mib")"
      echo "  3d, $method, $ranks rank(s): $dofs dofs, solve $solve s" >&2
    done
  done
  printf '| %s | scaling, one 3d point (fcc crystal, %s dofs): %s | `tests/benchmarks/run.sh%s --only scaling` | 10976 | - | %s | - | - | - |\n' \
    "$(date -u +%F)" "$dofs" "$list" "$flag" "$machine" >> "$results"
fi

# The main job end to end (inputs/main.sh, both systems; --quick: the default scene, else
# the paper preset, N = 3000 x 3 realisations), realisations side by side on every core
# (--jobs = nproc, the default) against one after the other (--jobs 1); each from scratch
# (--force) into its own folder; one run each (minutes apiece); wall time of the process,
# with MD and analysis summed over the realisations from summary.json.
if [[ -z "$only" || "mainjob" == *"$only"* ]]; then
  scene=() label="default scene (N = 500, 1 realisation)"
  [ "$repeats" -ge 5 ] && scene=(--paper) label="paper preset (N = 3000, 3 realisations)"
  echo "benchmark: main job, $label, --jobs $(nproc) vs --jobs 1" >&2
  declare -A wall md analysis
  for j in "$(nproc)" 1; do
    start=$(date +%s.%N)
    bash "$root/inputs/main.sh" "${scene[@]}" --jobs "$j" --force --out "$work/main$j" --build "$build" 2>"$work/main$j.log" \
      || die "main.sh --jobs $j failed: $(tail -3 "$work/main$j.log")"
    wall[$j]=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}')
    read -r md[$j] analysis[$j] < <(/usr/bin/python3 -c 'import json, sys; s = json.load(open(sys.argv[1]))["seconds"]; print(s["md"], s["analysis"])' "$work/main$j/summary.json")
  done
  cores=$(nproc)
  ratio=$(awk -v a="${wall[$cores]}" -v b="${wall[1]}" 'BEGIN {printf "%.3f", a/b}')
  printf '| %s | main job end to end, %s, both systems: inputs/main.sh --jobs %s (realisations side by side) vs --jobs 1; one run each, wall time of the process (summed over the realisations: MD %s s / %s s, analysis %s s / %s s) | `tests/benchmarks/run.sh%s --only mainjob` | %s | - | %s | %s | %s | %s |\n' \
    "$(date -u +%F)" "$label" "$cores" "${md[$cores]}" "${md[1]}" "${analysis[$cores]}" "${analysis[1]}" "$flag" \
    "$([ "$repeats" -ge 5 ] && echo 3000 || echo 500)" "$machine" "${wall[$cores]}" "${wall[1]}" "$ratio" >> "$results"
  echo "main job: ratio $ratio (${wall[$cores]} s vs ${wall[1]} s)" >&2
fi

# Error against run time of the eigensolvers on the 3000-disc packing (issue: error vs time):
# for --tol 1e-4 ... 1e-12, `lowest --nev 100` and a bulk `window` against the dense
# eigenvalues: max |Δλ| / ‖D‖_∞, the largest relative residual and the solve time; a table
# in RESULTS.md and a PNG of error against time (tests/benchmarks/error_vs_time.png).
if [[ -z "$only" || "tolerance" == *"$only"* ]]; then
  echo "benchmark: error against time, tolerance sweep" >&2
  jammed=$(packing 3000)
  ref=$(dense_reference)
  sweep="$work/sweep.csv"
  rm -f "$sweep"
  for method in lowest window; do
    for tol in 1e-4 1e-6 1e-8 1e-10 1e-12; do
      args=(--method "$method" --tol "$tol" --nev 100)
      [ "$method" = window ] && args+=(--window 0.5 0.8)
      run_modes "$work/tol" "$jammed" "${args[@]}"
      bench tolerance-point "$sweep" "$work" "$method" "$tol" "$ref" "$(seconds "$work/tol")"
    done
  done
  dense_seconds=$(column "$ref.csv" seconds_solve)
  summary=$(bench tolerance-summary "$sweep" "$here/error_vs_time.png" "$dense_seconds")
  table=${summary%%$'\n'*} front=${summary#*$'\n'}
  printf '| %s | error vs time of jamvib modes on the 3000-disc jammed packing (lowest --nev 100 and window 0.5–0.8 per --tol: max abs(Δλ)/‖D‖ against the dense eigenvalues, max relative residual, solve + inertia check time from the analyzer'"'"'s timers; dense itself %.3g s): %s; Pareto front: %s; plot tests/benchmarks/error_vs_time.png | `tests/benchmarks/run.sh%s --only tolerance` | 3000 | - | %s | - | - | - |\n' \
    "$(date -u +%F)" "$dense_seconds" "$table" "$front" "$flag" "$machine" >> "$results"
  echo "tolerance sweep: $table" >&2
fi

# Our analytic dynamical matrix (assembly, seconds_assembly) against stock LAMMPS's
# dynamical_matrix (PHONON, central finite differences; its total wall time) on a
# 1000-disc packing at force balance, with their agreement.
if [[ -z "$only" || "dynmat" == *"$only"* ]]; then
  echo "benchmark: dynamical matrix vs LAMMPS dynamical_matrix" >&2
  jammed1000=$(packing 1000)
  step=$(sed -n 2p "$jammed1000")
  ours=() peer=()
  for ((i = 0; i < repeats; i++)); do
    run_modes "$work/dm" "$jammed1000" --method inertia --bins 1 --keep-rattlers --alpha-estimator none
    ours+=("$(column "$work/dm.csv" seconds_assembly)")
    start=$(date +%s.%N)
    (cd "$work" && "$lmp" -nocite -in "$root/tests/analyzer/vibrations/dynmat_lammps.lmp" -var in "$jammed1000" -var step "$step" \
       -var out dynmat.bin -log none -screen none) || die "LAMMPS dynamical_matrix failed"
    peer+=("$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')")
  done
  agreement=$(bash "$root/tests/analyzer/vibrations/test_dynmat_vs_lammps.sh" "$lmp" "$build/analyzer/jamvib" "$jammed1000" \
    "$root/tests/analyzer/vibrations/dynmat_lammps.lmp" | sed -n 's/.*max |difference| \/ max |D| = \([^ ]*\).*/\1/p')
  read -r om omin omax < <(stats "${ours[@]}")
  read -r pm pmin pmax < <(stats "${peer[@]}")
  ratio=$(awk -v a="$om" -v b="$pm" 'BEGIN {printf "%.4f", a/b}')
  printf '| %s | jamvib dynamical matrix assembly vs LAMMPS dynamical_matrix (finite differences): jamvib'"'"'s assembly timer vs the LAMMPS process'"'"'s wall time; max relative difference of the matrices %s | `tests/benchmarks/run.sh%s --only dynmat` | 1000 | - | %s | %.4g [%.4g–%.4g] | %.4g [%.4g–%.4g] | %s |\n' \
    "$(date -u +%F)" "$agreement" "$flag" "$machine" "$om" "$omin" "$omax" "$pm" "$pmin" "$pmax" "$ratio" >> "$results"
  echo "dynmat: ratio $ratio, agreement $agreement" >&2
fi

# MD timestep against error and run time (the default scene, N = 500 bidisperse): dt from
# 0.8 to 0.05 of dt_max, the stability bound of the protocol's explicit integration (printed
# by protocol.lmp; 0.103: the cycle's background damping, m_S/gamma = 0.053, is its shortest
# time, far below the contact time t_c = 1.635 of gran/hooke alone, so t_c/10 would lie
# beyond the bound), each with the same seeds. Per dt: φ_J and φ_uJ (jamvib jamming), KE/PE at
# φ_max (thermo KE, elastic energy from jamvib structure) against the finest dt, and the
# energy balance: the relative energy drift of the φ_max frame run at that dt without
# dissipation or deformation (energy_drift.lmp); the MD loop time.
if [[ -z "$only" || "timestep" == *"$only"* ]]; then
  echo "benchmark: MD timestep sweep" >&2
  dt_max=$("$lmp" -nocite -log none -in "$root/inputs/protocol.lmp" -var print_dt_max yes | sed -n 's/^dt_max = //p')
  [ -n "$dt_max" ] || die "protocol.lmp printed no dt_max"
  if [ "$repeats" -ge 5 ]; then rate=1e-4; seeds=(12345 13345 14345 15345); else rate=1e-3; seeds=(12345 13345); fi
  jamvib="$build/analyzer/jamvib"
  sweep="$work/timestep.csv"
  rm -f "$sweep"
  for fraction in 0.8 0.4 0.2 0.1 0.05; do
    dt=$(awk -v t="$dt_max" -v f="$fraction" 'BEGIN {printf "%.6g", t * f}')
    for seed in "${seeds[@]}"; do
      run_dir="$work/md_${fraction}_$seed"
      mkdir -p "$run_dir"
      "$lmp" -nocite -screen none -log "$run_dir/log.lammps" -in "$root/inputs/protocol.lmp" -var dt "$dt" \
        -var seed "$seed" -var rate "$rate" -var out "$run_dir" >/dev/null \
        || die "protocol failed at dt $dt: $(grep -m1 ERROR "$run_dir/log.lammps")"
      seconds=$(awk '/^Loop time of/ {t += $4} END {print t}' "$run_dir/log.lammps")
      "$jamvib" structure "$run_dir"/cycle.*.dump -o "$run_dir/structure.csv" --quiet
      "$jamvib" jamming "$run_dir/structure.csv" -o "$run_dir/jamming.json" >/dev/null
      densest=$(awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) h[$i] = i} NR > 1 && $h["phi"] > best {best = $h["phi"]; s = $h["step"]} END {print s}' "$run_dir/structure.csv")
      "$lmp" -nocite -screen none -log "$run_dir/drift.log" -in "$here/energy_drift.lmp" -var in "$run_dir/cycle.$densest.dump" \
        -var step "$densest" -var dt "$dt" >/dev/null \
        || die "energy_drift.lmp failed at dt $dt: $(grep -m1 ERROR "$run_dir/drift.log")"
      bench timestep-point "$sweep" "$run_dir" "$densest" "$fraction" "$dt" "$seed" "$seconds"
      rm -f "$run_dir"/cycle.*.dump
      echo "  dt = $fraction dt_max, seed $seed: $(tail -1 "$sweep")" >&2
    done
  done
  summary=$(bench timestep-summary "$sweep" "$here/timestep_vs_error.png")
  printf '| %s | MD timestep sweep (protocol, rate %s, %s seed(s); per dt the means over the seeds and, as d, their differences from the finest dt ± the combined standard error; dt as fractions of the stability bound dt_max = %s; KE/PE at phi_max; energy drift without dissipation at phi_max; LAMMPS loop times): %s; plot tests/benchmarks/timestep_vs_error.png | `tests/benchmarks/run.sh%s --only timestep` | 500 | - | %s | - | - | - |\n' \
    "$(date -u +%F)" "$rate" "${#seeds[@]}" "$dt_max" "$summary" "$flag" "$machine" >> "$results"
  echo "timestep sweep: $summary" >&2
fi

# DOS error against run time on the 3000-disc packing: the L1 distance
# Σ_b |n_b − n_b^exact| / Σ_b n_b^exact of the 40-bin histogram from the exact (dense)
# one, for inertia (exact counts) and the kernel polynomial method over moments and
# probes; also over the bins above KPM's resolution ω_res only (its known low-ω bias).
if [[ -z "$only" || "dos" == *"$only"* ]]; then
  echo "benchmark: DOS error against time (inertia, kpm)" >&2
  jammed=$(packing 3000)
  ref=$(dense_reference)
  dos_sweep="$work/dos.csv"
  rm -f "$dos_sweep"
  dos_row() {  # LABEL MOMENTS PROBES jamvib-arguments...
    local label=$1 moments=$2 probes=$3
    shift 3
    local times=() r
    for ((r = 0; r < (repeats < 3 ? repeats : 3); r++)); do
      run_modes "$work/dostry" "$jammed" "$@"
      times+=("$(seconds "$work/dostry")")
    done
    read -r median _ _ < <(stats "${times[@]}")
    bench dos-point "$dos_sweep" "$work" "$label" "$moments" "$probes" "$median" "$ref"
    echo "  $(tail -1 "$dos_sweep")" >&2
  }
  dos_row inertia - - --method inertia --alpha-estimator none
  for probes in 1 4 16; do
    for moments in 128 512 2048 8192; do
      dos_row kpm "$moments" "$probes" --method kpm --kpm-moments "$moments" --kpm-probes "$probes"
    done
  done
  dense_seconds=$(column "$ref.csv" seconds_solve)
  table=$(bench dos-summary "$dos_sweep" "$here/dos_error_vs_time.png" "$dense_seconds")
  printf '| %s | DOS error vs time (L1 of the default log bins against dense, dense solve %.3g s): %s; plot tests/benchmarks/dos_error_vs_time.png | `tests/benchmarks/run.sh%s --only dos` | 3000 | - | %s | - | - | - |\n' \
    "$(date -u +%F)" "$dense_seconds" "$table" "$flag" "$machine" >> "$results"
  echo "DOS error vs time: $table" >&2
fi

# jamvib jamming, states and alpha on the tables of a 10^6-frame cycle (bench.py big-table:
# a structure and a modes table of 10^6 rows under the header jamvib writes, taken from
# its own tables of a 500-disc packing): wall time and peak resident memory of each
# process (GNU time), median and min–max over the rounds.
if [[ -z "$only" || "tables" == *"$only"* ]]; then
  echo "benchmark: jamvib jamming, states, alpha on 10^6-row tables (making them, ~1 min)" >&2
  rows=1000000
  small=$(packing 500)
  "$build/analyzer/jamvib" structure "$small" -o "$work/small_structure.csv" --quiet || die "jamvib structure failed on $small"
  run_modes "$work/small_modes" "$small" --method inertia --bins 4
  bench big-table structure "$work/small_structure.csv" "$work/big_structure.csv" "$rows"
  bench big-table modes "$work/small_modes.csv" "$work/big_modes.csv" "$rows"
  cp "$work/small_modes.json" "$work/big_modes.json"  # the frames' dimension, for states
  "$build/analyzer/jamvib" jamming "$work/big_structure.csv" -o "$work/big_jamming.json" >/dev/null \
    || die "jamvib jamming failed on the $rows-row structure table"
  declare -A table_commands=(
    [jamming]="jamming $work/big_structure.csv -o $work/out_jamming.json"
    [states]="states $work/big_structure.csv $work/big_modes.csv --jamming $work/big_jamming.json -o $work/out_states.json --quiet"
    [alpha]="alpha $work/big_modes.csv --jamming $work/big_jamming.json -o $work/out_alpha.json")
  for name in jamming states alpha; do
    times=() memory=()
    for ((i = 0; i < (repeats < 3 ? repeats : 3); i++)); do
      # shellcheck disable=SC2086  # the command's words, none with a space
      /usr/bin/time -f "%e %M" -o "$work/time" "$build/analyzer/jamvib" ${table_commands[$name]} >/dev/null \
        || die "jamvib ${table_commands[$name]} failed"
      read -r seconds kib < "$work/time"
      times+=("$seconds") memory+=("$(awk -v k="$kib" 'BEGIN {printf "%.0f", k / 1024}')")
    done
    read -r m mn mx < <(stats "${times[@]}")
    read -r mm mmn mmx < <(stats "${memory[@]}")
    printf '| %s | jamvib %s on the tables of a %s-frame cycle (bench.py big-table, %%.17g, the writers'"'"' header): peak RSS %s [%s–%s] MiB; wall time and peak RSS of the process (GNU time) | `tests/benchmarks/run.sh%s --only tables` | %s rows | - | %s | %.4g [%.4g–%.4g] | - | - |\n' \
      "$(date -u +%F)" "$name" "$rows" "$mm" "$mmn" "$mmx" "$flag" "$rows" "$machine" "$m" "$mn" "$mx" >> "$results"
    echo "tables: jamvib $name median $m s, peak $mm MiB" >&2
  done
  rm -f "$work"/big_*.csv
fi

[ -z "$only" ] && mv "$results" "$here/RESULTS.md"
echo "run.sh: rows in $here/RESULTS.md" >&2
