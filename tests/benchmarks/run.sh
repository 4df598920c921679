#!/usr/bin/env bash
# jamvib benchmarks: each one runs jamvib and its peer alternately (A B A B ...) in the
# same conditions and reports the median and min–max of the times and their ratio, or
# an error against run time, as one row of tests/benchmarks/RESULTS.md.
#
#   tests/benchmarks/run.sh [--quick] [--only WORD] [--build DIR]
#   Without --only, every benchmark runs and RESULTS.md is written afresh (about 30 minutes
#   on 2 cores; --quick: 3 rounds, shorter MD runs, faster timestep sweep, no 10^6 scaling
#   point). --only WORD runs one benchmark and appends its row: deform/cosine, hexorder,
#   contact/atom, nonaffine, sq, structure, modes, scaling, tolerance, dynmat, timestep, dos.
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
loop_time() {  # input style -> seconds of the input's last run loop
  if ! "$lmp" -nocite -screen none -log "$work/log" -in "$1" -var style "$2" -var steps "$steps" >/dev/null 2>&1 \
     || ! grep -q "^Total wall time" "$work/log"; then
    die "LAMMPS failed on $1 with style $2: $(grep -m1 ERROR "$work/log")"
  fi
  awk '/^Loop time of/ {t=$4} END {print t}' "$work/log"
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
packing() {  # N -> a jammed packing of N discs at force balance (FIRE), made once
  local file="$work/jammed$1.dump"
  [ -f "$file" ] || (cd "$work" && "$lmp" -nocite -screen none -log none -in "$root/tests/analyzer/jammed_packing.lmp" \
    -var n "$1" -var out "jammed$1.dump" >/dev/null) || die "making the $1-disc packing failed"
  echo "$file"
}
dense_reference() {  # -> prefix of the dense solve of the 3000-disc packing, made once
  [ -f "$work/dense3000.csv" ] || run_modes "$work/dense3000" "$(packing 3000)" --method dense
  echo "$work/dense3000"
}
stats() {  # values... -> "median min max"
  printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {m = NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2; print m, v[1], v[NR]}'
}

blas=$("$build/analyzer/jamvib" info 2>/dev/null | /usr/bin/python3 -c 'import json, sys; import os; p = json.load(sys.stdin)["blas_lapack"]; print(os.path.basename(os.path.dirname(p)) + "/" + os.path.basename(p).split(" ")[0])' 2>/dev/null || echo unknown)
machine="$(nproc) cores, $(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1), BLAS $blas"
# A whole run writes RESULTS.md afresh (into a scratch copy, moved into place only when
# every benchmark has finished); --only appends its rows to the existing file.
results="$here/RESULTS.md"
[ -z "$only" ] && results="$work/RESULTS.md"
[ -f "$results" ] || printf '# jamvib benchmark results\n\nWritten by `tests/benchmarks/run.sh` (all rows; `--quick` for a few-minute variant with 3 rounds, `--only WORD` appends the rows of one benchmark). Each row says what was timed and how. Peer rows: jamvib and its peer run alternately (A B A B …) in one session; median and min–max of the rounds; ratio = median(jamvib)/median(peer), below 1 when jamvib is faster. Where a baseline is named, both times have the median baseline (the MD alone) subtracted, so the ratio compares the analyses themselves. Absolute times are indicative only (shared machine, 2 cores).\n\n| date | benchmark | command | N | steps | machine | jamvib median [min–max] s | peer median [min–max] s | ratio |\n|---|---|---|---|---|---|---|---|---|\n' > "$results"
flag=$( [ "$steps" != 10000 ] && echo ' --quick' || true)

# compare WORD TITLE INPUT OURS PEER [BASELINE]: alternate OURS and PEER (and BASELINE)
# runs; WORD is the --only word that selects this benchmark alone.
compare() {
  local word=$1 title=$2 input=$3 a=$4 b=$5 base=${6:-}
  [[ -z "$only" || "$word" == *"$only"* ]] || return 0
  echo "benchmark: $title ($repeats rounds, $steps steps)" >&2
  local ours=() peer=() baseline=()
  for ((i = 0; i < repeats; i++)); do
    ours+=("$(loop_time "$input" "$a")")
    peer+=("$(loop_time "$input" "$b")")
    [ -n "$base" ] && baseline+=("$(loop_time "$input" "$base")")
  done
  local shift=0
  if [ -n "$base" ]; then
    read -r shift _ _ < <(stats "${baseline[@]}")
    ours=($(printf '%s\n' "${ours[@]}" | awk -v s="$shift" '{print $1 - s}'))
    peer=($(printf '%s\n' "${peer[@]}" | awk -v s="$shift" '{print $1 - s}'))
    title="$title (MD baseline $shift s subtracted)"
  fi
  read -r om omin omax < <(stats "${ours[@]}")
  read -r pm pmin pmax < <(stats "${peer[@]}")
  local ratio
  ratio=$(awk -v a="$om" -v b="$pm" 'BEGIN {printf "%.3f", a/b}')
  printf '| %s | %s; LAMMPS loop times | `tests/benchmarks/run.sh%s --only %s` | 3000 | %s | %s | %.4g [%.4g–%.4g] | %.4g [%.4g–%.4g] | %s |\n' \
    "$(date -u +%F)" "$title" "$flag" "$word" "$steps" "$machine" "$om" "$omin" "$omax" "$pm" "$pmin" "$pmax" "$ratio" >> "$results"
  echo "$title: ratio $ratio (medians $om s vs $pm s)" >&2
}

compare deform/cosine "fix deform/cosine vs fix deform variable" "$here/deform_cosine.lmp" cosine stock
compare hexorder "compute contactorder/atom vs hexorder/atom (nnn 6), every step" "$here/contactorder.lmp" contactorder hexorder none
compare contact/atom "compute contactorder/atom vs contact/atom, every step" "$here/contactorder.lmp" contactorder contact none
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
    times=()
    for ((i = 0; i < repeats; i++)); do
      start=$(date +%s.%N)
      "$build/analyzer/jamvib" structure "${files[@]}" -o "$work/structure.csv" --quiet
      times+=("$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')")
    done
    read -r m mn mx < <(stats "${times[@]}")
    rate=$(awk -v f="$copies" -v t="$m" 'BEGIN {printf "%.3g", f / t}')
    printf '| %s | jamvib structure (read + contacts + rattlers + Q6 partials), %s frame(s): %s frames/s; wall time of the process | `tests/benchmarks/run.sh%s --only structure` | %s | - | %s | %.4g [%.4g–%.4g] | - | - |\n' \
      "$(date -u +%F)" "$copies" "$rate" "$flag" "$n" "$machine" "$m" "$mn" "$mx" >> "$results"
    echo "structure N=$n: $rate frames/s (median $m s for $copies frames)" >&2
    rm -f "$work"/frames$n*.dump
  done
fi

# jamvib modes on a 3000-disc jammed bidisperse packing (FIRE, force balance), peers on the
# exported matrix; times are each side's own in-process solve timer, alternated; the
# agreement of the eigenvalues, relative to the largest, in the row.
if [[ -z "$only" || "modes" == *"$only"* ]]; then
  echo "benchmark: jamvib modes vs numpy/scipy (making the 3000-disc packing, ~40 s)" >&2
  jammed=$(packing 3000)
  peer="/usr/bin/python3 $here/peer_eigen.py"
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
      theirs+=("$($peer "$mtx" "${peer_args[@]}")")
    done
    local agreement
    agreement=$(/usr/bin/python3 -c "
import numpy as np
a = np.loadtxt('$work/ours.$step.eigenvalues.csv', delimiter=',', skiprows=1, usecols=1)
b = np.loadtxt('$mtx.${peer_args[0]}.txt')[$skip:]
print('%.1e' % (np.abs(a - b[:len(a)]).max() / np.abs(b).max()))")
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
  row "jamvib modes --method lowest --nev 100 (shift-invert, deflated translations, inertia check) vs scipy eigsh shift-invert k = 100" \
    2 --method lowest --nev 100 -- eigsh 100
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
  crystal() {  # N DIM -> path of the crystal dump (made once)
    local file="$work/crystal$1d$2.dump"
    [ -f "$file" ] || (cd "$work" && "$lmp" -nocite -screen none -log none -in "$here/crystal.lmp" -var N "$1" \
      -var dim "$2" -var out "crystal$1d$2" >/dev/null) || die "making the $1-site crystal failed"
    echo "$file"
  }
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

# Error against run time of the eigensolvers on the 3000-disc packing (issue: error vs time):
# for --tol 1e-4 ... 1e-12, `lowest --nev 100` and a bulk `window` against the dense
# eigenvalues: max |Δλ| / ‖D‖_∞, the largest relative residual and the solve time; a table
# in RESULTS.md and a PNG of error against time (tests/benchmarks/error_vs_time.png).
if [[ -z "$only" || "tolerance" == *"$only"* ]]; then
  echo "benchmark: error against time, tolerance sweep" >&2
  jammed=$(packing 3000)
  ref=$(dense_reference)
  sweep="$work/sweep.csv"
  echo "method,tol,seconds,max_error,max_residual" > "$sweep"
  for method in lowest window; do
    for tol in 1e-4 1e-6 1e-8 1e-10 1e-12; do
      args=(--method "$method" --tol "$tol" --nev 100)
      [ "$method" = window ] && args+=(--window 0.5 0.8)
      run_modes "$work/tol" "$jammed" "${args[@]}"
      /usr/bin/python3 - "$work" "$method" "$tol" "$ref" "$(seconds "$work/tol")" >> "$sweep" <<'PY'
import csv, sys
import numpy as np
work, method, tol, reference, seconds = sys.argv[1:6]
row = next(csv.DictReader(open(f"{work}/tol.csv")))
step = row["step"]
ref = np.loadtxt(f"{reference}.{step}.eigenvalues.csv", delimiter=",", skiprows=1, usecols=1)
got = np.loadtxt(f"{work}/tol.{step}.eigenvalues.csv", delimiter=",", skiprows=1, usecols=1, ndmin=1)
norm = abs(ref).max()  # within 1 of ||D||_inf for the scale of the errors
# Each computed eigenvalue against the nearest exact one.
error = max(abs(ref[np.abs(ref - g).argmin()] - g) for g in got) / norm
print(f"{method},{tol},{seconds},{error:.3e},{row['max_relative_residual']}")
PY
    done
  done
  dense_seconds=$(column "$ref.csv" seconds_solve)
  /usr/bin/python3 - "$sweep" "$here/error_vs_time.png" "$dense_seconds" <<'PY'
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
rows = list(csv.DictReader(open(sys.argv[1])))
fig, ax = plt.subplots(figsize=(6, 4.5))
for method, marker in (("lowest", "o"), ("window", "s")):
    part = [r for r in rows if r["method"] == method]
    t = [float(r["seconds"]) for r in part]
    e = [max(float(r["max_error"]), 1e-17) for r in part]
    ax.loglog(t, e, marker=marker, label=f"{method}")
    for r, x, y in zip(part, t, e):
        ax.annotate(r["tol"], (x, y), fontsize=7)
# The Pareto front: runs no other run beats in both time and error.
front = sorted((float(r["seconds"]), max(float(r["max_error"]), 1e-17), r) for r in rows)
front = [p for k, p in enumerate(front) if all(p[1] < q[1] for q in front[:k])]
ax.loglog([p[0] for p in front], [p[1] for p in front], "k:", lw=1, label="Pareto front")
with open(sys.argv[1] + ".front", "w") as out:
    out.write(", ".join(f"{p[2]['method']} tol {p[2]['tol']}" for p in front))
ax.axvline(float(sys.argv[3]), color="gray", ls="-.", lw=1, label="dense (the reference)")
ax.set_xlabel("solve + inertia check time [s]")
ax.set_ylabel("max |Δλ| / ‖D‖ against dense")
ax.set_title("jamvib modes, 3000-disc jammed packing: error vs time (labels: --tol)", fontsize=9)
ax.legend()
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
PY
  table=$(awk -F, 'NR > 1 {printf "%s%s tol %s: %.3g s, err %s, res %.1e", (NR > 2 ? "; " : ""), $1, $2, $3, $4, $5}' "$sweep")
  printf '| %s | error vs time of jamvib modes on the 3000-disc jammed packing (lowest --nev 100 and window 0.5–0.8 per --tol: max abs(Δλ)/‖D‖ against the dense eigenvalues, max relative residual, solve + inertia check time from the analyzer'"'"'s timers; dense itself %.3g s): %s; Pareto front: %s; plot tests/benchmarks/error_vs_time.png | `tests/benchmarks/run.sh%s --only tolerance` | 3000 | - | %s | - | - | - |\n' \
    "$(date -u +%F)" "$dense_seconds" "$table" "$(cat "$sweep.front")" "$flag" "$machine" >> "$results"
  echo "tolerance sweep: $table" >&2
fi

# Our analytic dynamical matrix (assembly, seconds_assembly) against stock LAMMPS's
# dynamical_matrix (PHONON, central finite differences; its total wall time) on a
# 1000-disc packing at force balance, with their agreement.
if [[ -z "$only" || "dynmat" == *"$only"* ]]; then
  echo "benchmark: dynamical matrix vs LAMMPS dynamical_matrix" >&2
  packing 1000 > /dev/null
  step=$(sed -n 2p "$work/jammed1000.dump")
  ours=() peer=()
  for ((i = 0; i < repeats; i++)); do
    run_modes "$work/dm" "$work/jammed1000.dump" --method inertia --bins 1 --keep-rattlers --alpha-estimator none
    ours+=("$(column "$work/dm.csv" seconds_assembly)")
    start=$(date +%s.%N)
    (cd "$work" && "$lmp" -nocite -in "$root/tests/analyzer/dynmat_lammps.lmp" -var in jammed1000.dump -var step "$step" \
       -var out dynmat.bin -log none -screen none) || die "LAMMPS dynamical_matrix failed"
    peer+=("$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')")
  done
  agreement=$(bash "$root/tests/analyzer/test_dynmat_vs_lammps.sh" "$lmp" "$build/analyzer/jamvib" "$work/jammed1000.dump" \
    "$root/tests/analyzer/dynmat_lammps.lmp" | sed -n 's/.*max |difference| \/ max |D| = \([^ ]*\).*/\1/p')
  read -r om omin omax < <(stats "${ours[@]}")
  read -r pm pmin pmax < <(stats "${peer[@]}")
  ratio=$(awk -v a="$om" -v b="$pm" 'BEGIN {printf "%.4f", a/b}')
  printf '| %s | jamvib dynamical matrix assembly vs LAMMPS dynamical_matrix (finite differences): jamvib'"'"'s assembly timer vs the LAMMPS process'"'"'s wall time; max relative difference of the matrices %s | `tests/benchmarks/run.sh%s --only dynmat` | 1000 | - | %s | %.4g [%.4g–%.4g] | %.4g [%.4g–%.4g] | %s |\n' \
    "$(date -u +%F)" "$agreement" "$flag" "$machine" "$om" "$omin" "$omax" "$pm" "$pmin" "$pmax" "$ratio" >> "$results"
  echo "dynmat: ratio $ratio, agreement $agreement" >&2
fi

# MD timestep against error and run time (the default scene, N = 500 bidisperse): dt from
# t_c/10 to t_c/200 (t_c = 1.635, the shortest, small–small contact time of the protocol's
# gran/hooke), each with the same seeds. Per dt: φ_J and φ_uJ (jamvib jamming), KE/PE at
# φ_max (thermo KE, elastic energy from jamvib structure) against the finest dt, and the
# energy balance: the relative energy drift of the φ_max frame run at that dt without
# dissipation or deformation (energy_drift.lmp); the MD loop time.
if [[ -z "$only" || "timestep" == *"$only"* ]]; then
  echo "benchmark: MD timestep sweep" >&2
  t_c=1.635
  if [ "$repeats" -ge 5 ]; then rate=1e-4; seeds=(12345 13345 14345 15345); else rate=1e-3; seeds=(12345 13345); fi
  jamvib="$build/analyzer/jamvib"
  sweep="$work/timestep.csv"
  echo "divisor,dt,seed,seconds,phi_J,phi_uJ,ke_over_pe,energy_drift" > "$sweep"
  for divisor in 10 20 50 100 200; do
    dt=$(awk -v t="$t_c" -v k="$divisor" 'BEGIN {printf "%.6g", t / k}')
    for seed in "${seeds[@]}"; do
      run_dir="$work/md_${divisor}_$seed"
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
      /usr/bin/python3 - "$run_dir" "$densest" "$divisor" "$dt" "$seed" "$seconds" >> "$sweep" <<'PY'
import csv, json, sys
import numpy as np
run, densest, divisor, dt, seed, seconds = sys.argv[1:7]
jam = json.load(open(f"{run}/jamming.json"))
energy = {r["step"]: float(r["energy"]) for r in csv.DictReader(open(f"{run}/structure.csv"))}[densest]
# Thermo blocks (one per run) of a LAMMPS log, as lists of rows by column name.
def thermo(path):
    blocks, header = [], None
    for line in open(path):
        words = line.split()
        if words and words[0] == "Step":
            header = words
            blocks.append([])
        elif header and words and words[0] == "Loop":
            header = None
        elif header and len(words) == len(header):
            blocks[-1].append(dict(zip(header, map(float, words))))
    return blocks
# The cycle's KE line nearest the densest frame.
cycle = [r for block in thermo(f"{run}/log.lammps") for r in block if "f_cycle" in r]
ke = min(cycle, key=lambda r: abs(r["Step"] - int(densest)))["KinEng"]
# The NVE run is the last block (the first, run 0, has no velocities yet).
e = np.array([r["TotEng"] for r in thermo(f"{run}/drift.log")[-1]])
balance = np.abs(e - e[0]).max() / abs(e[0])
print(f"{divisor},{dt},{seed},{seconds},{jam['phi_J']['phi']},{jam['phi_uJ']['phi']},{ke / energy:.6g},{balance:.6g}")
PY
      rm -f "$run_dir"/cycle.*.dump
      echo "  dt = t_c/$divisor, seed $seed: $(tail -1 "$sweep")" >&2
    done
  done
  summary=$(/usr/bin/python3 - "$sweep" "$here/timestep_vs_error.png" <<'PY'
# Chaos makes trajectories of different dt diverge whatever the integration error, so each
# dt is a sample over the seeds: error = |mean(dt) − mean(finest)| ± the combined standard
# error of the two means (the noise floor below which dt does not matter).
import csv, sys
from collections import defaultdict
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
rows = list(csv.DictReader(open(sys.argv[1])))
by = defaultdict(list)
for r in rows: by[int(r["divisor"])].append(r)
def column(rs, k): return np.array([float(r[k]) for r in rs])
def sem(x): return x.std(ddof=1) / np.sqrt(len(x)) if len(x) > 1 else float("nan")
finest = max(by)
stats = []
for divisor in sorted(by):
    s = dict(divisor=divisor, seconds=column(by[divisor], "seconds").mean(),
             drift=column(by[divisor], "energy_drift").mean())
    for key in ("phi_J", "phi_uJ", "ke_over_pe"):
        x, ref = column(by[divisor], key), column(by[finest], key)
        s[key] = x.mean()
        s[key + "_error"] = x.mean() - ref.mean()
        s[key + "_noise"] = np.hypot(sem(x), sem(ref)) if divisor != finest else sem(x)
    stats.append(s)
fig, ax = plt.subplots(1, 3, figsize=(14, 4.2))
t = np.array([s["seconds"] for s in stats])
# Means over the seeds with their standard errors: a dt whose mean lies within the noise
# of the others changes nothing the seeds could resolve.
for key, label in (("phi_J", "φ_J"), ("phi_uJ", "φ_uJ")):
    noise = [sem(column(by[s["divisor"]], key)) for s in stats]
    ax[0].errorbar(t, [s[key] for s in stats], yerr=noise, marker="o", capsize=3, label=label + " ± s.e.m. over seeds")
for s in stats: ax[0].annotate(f"t_c/{s['divisor']}", (s["seconds"], s["phi_J"]), fontsize=7)
ax[0].set_xscale("log"); ax[0].set_xlabel("MD loop time [s]"); ax[0].set_ylabel("packing fraction")
ax[0].legend(fontsize=8)
ax[1].errorbar(t, [s["ke_over_pe"] for s in stats], yerr=[sem(column(by[s["divisor"]], "ke_over_pe")) for s in stats],
               marker="o", capsize=3, color="C2")
ax[1].set_xscale("log"); ax[1].set_yscale("log")
ax[1].set_xlabel("MD loop time [s]"); ax[1].set_ylabel("KE / PE at φ_max")
ax[2].loglog(t, [s["drift"] for s in stats], "s-", color="C3")
for s in stats: ax[2].annotate(f"t_c/{s['divisor']}", (s["seconds"], s["drift"]), fontsize=7)
ax[2].set_xlabel("MD loop time [s]"); ax[2].set_ylabel("max |E(t) − E(0)| / E(0), no dissipation")
fig.suptitle(f"protocol timestep: error vs run time (N = 500 bidisperse, {len(by[finest])} seeds)", fontsize=10)
fig.tight_layout(); fig.savefig(sys.argv[2], dpi=110)
print("; ".join(f"t_c/{s['divisor']}: {s['seconds']:.3g} s, phi_J {s['phi_J']:.4f} (d {s['phi_J_error']:+.1e} ± {s['phi_J_noise']:.0e}), "
                f"phi_uJ {s['phi_uJ']:.4f} (d {s['phi_uJ_error']:+.1e} ± {s['phi_uJ_noise']:.0e}), KE/PE {s['ke_over_pe']:.2g} ± "
                f"{s['ke_over_pe_noise']:.0e}, drift {s['drift']:.1e}" for s in stats))
PY
)
  printf '| %s | MD timestep sweep (protocol, rate %s, %s seed(s); per dt the means over the seeds and, as d, their differences from dt = t_c/200 ± the combined standard error; KE/PE at phi_max; energy drift without dissipation at phi_max; LAMMPS loop times): %s; plot tests/benchmarks/timestep_vs_error.png | `tests/benchmarks/run.sh%s --only timestep` | 500 | - | %s | - | - | - |\n' \
    "$(date -u +%F)" "$rate" "${#seeds[@]}" "$summary" "$flag" "$machine" >> "$results"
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
  echo "method,moments,probes,seconds,l1,l1_resolved,omega_resolution" > "$dos_sweep"
  dos_row() {  # LABEL MOMENTS PROBES jamvib-arguments...
    local label=$1 moments=$2 probes=$3
    shift 3
    local times=() r
    for ((r = 0; r < (repeats < 3 ? repeats : 3); r++)); do
      run_modes "$work/dostry" "$jammed" "$@"
      times+=("$(seconds "$work/dostry")")
    done
    read -r median _ _ < <(stats "${times[@]}")
    /usr/bin/python3 - "$work" "$label" "$moments" "$probes" "$median" "$ref" >> "$dos_sweep" <<'PY'
import csv, json, sys
work, label, moments, probes, seconds, reference = sys.argv[1:7]
step = next(csv.DictReader(open(f"{work}/dostry.csv")))["step"]
exact = list(csv.DictReader(open(f"{reference}.{step}.dos.csv")))
ours = list(csv.DictReader(open(f"{work}/dostry.{step}.dos.csv")))
summary = json.load(open(f"{work}/dostry.json"))["frames"][0]
resolution = summary.get("kpm", {}).get("omega_resolution", 0.0)
total = sum(float(b["count"]) for b in exact)
l1 = sum(abs(float(a["count"]) - float(b["count"])) for a, b in zip(ours, exact)) / total
resolved = [(a, b) for a, b in zip(ours, exact) if float(b["omega_lo"]) >= resolution]
l1_resolved = sum(abs(float(a["count"]) - float(b["count"])) for a, b in resolved) / max(1.0, sum(float(b["count"]) for _, b in resolved))
print(f"{label},{moments},{probes},{seconds},{l1:.3e},{l1_resolved:.3e},{resolution:.3g}")
PY
    echo "  $(tail -1 "$dos_sweep")" >&2
  }
  dos_row inertia - - --method inertia --alpha-estimator none
  for probes in 1 4 16; do
    for moments in 128 512 2048 8192; do
      dos_row kpm "$moments" "$probes" --method kpm --kpm-moments "$moments" --kpm-probes "$probes"
    done
  done
  dense_seconds=$(column "$ref.csv" seconds_solve)
  /usr/bin/python3 - "$dos_sweep" "$here/dos_error_vs_time.png" "$dense_seconds" <<'PY'
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
rows = list(csv.DictReader(open(sys.argv[1])))
fig, ax = plt.subplots(figsize=(6.4, 4.6))
for k, (probes, marker) in enumerate((("1", "o"), ("4", "s"), ("16", "^"))):
    part = [r for r in rows if r["method"] == "kpm" and r["probes"] == probes]
    t = [float(r["seconds"]) for r in part]
    ax.loglog(t, [float(r["l1"]) for r in part], marker=marker, color=f"C{k}", label=f"kpm, {probes} probe(s): all bins")
    ax.loglog(t, [float(r["l1_resolved"]) for r in part], marker=marker, color=f"C{k}", ls=":", mfc="none",
              label=f"kpm, {probes} probe(s): bins above ω_res")
    for r, x in zip(part, t):
        ax.annotate(f"M={r['moments']}", (x, float(r["l1"])), fontsize=6)
inertia = next(r for r in rows if r["method"] == "inertia")
ax.axvline(float(inertia["seconds"]), color="k", ls="--", lw=1, label="inertia (exact counts)")
ax.axvline(float(sys.argv[3]), color="gray", ls="-.", lw=1, label="dense (exact)")
ax.set_xlabel("solve time [s]")
ax.set_ylabel("L1 distance of the 40-bin DOS from the exact one")
ax.set_title("jamvib modes, 3000-disc jammed packing: DOS error vs time", fontsize=9)
ax.legend(fontsize=6)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
PY
  table=$(awk -F, 'NR > 1 {printf "%s%s%s: %.3g s, L1 %s (above omega_res %s: %s)", (NR > 2 ? "; " : ""), $1, ($2 == "-" ? "" : " M " $2 " R " $3), $4, $5, $7, $6}' "$dos_sweep")
  printf '| %s | DOS error vs time (L1 of the default log bins against dense, dense solve %.3g s): %s; plot tests/benchmarks/dos_error_vs_time.png | `tests/benchmarks/run.sh%s --only dos` | 3000 | - | %s | - | - | - |\n' \
    "$(date -u +%F)" "$dense_seconds" "$table" "$flag" "$machine" >> "$results"
  echo "DOS error vs time: $table" >&2
fi

[ -z "$only" ] && mv "$results" "$here/RESULTS.md"
echo "run.sh: rows in $here/RESULTS.md" >&2
