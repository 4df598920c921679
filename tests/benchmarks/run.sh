#!/usr/bin/env bash
# jamvib benchmarks: each one runs jamvib and its peer alternately (A B A B ...) in the
# same conditions, reports the median and min–max of the loop times and their ratio,
# and appends a row to tests/benchmarks/RESULTS.md.
#
#   tests/benchmarks/run.sh [--quick] [--build DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build="$root/build"
repeats=5
steps=10000
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) repeats=3; steps=2000; shift ;;
    --build) build=$2; shift 2 ;;
    *) echo "run.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
lmp=$(sed -n 's/^LAMMPS_BINARY:FILEPATH=//p' "$build/CMakeCache.txt")
[ -x "$lmp" ] || { echo "run.sh: no LAMMPS binary in $build/CMakeCache.txt; build first" >&2; exit 1; }
export LAMMPS_PLUGIN_PATH="$build"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

loop_time() {  # input style -> seconds of the run's loop
  "$lmp" -nocite -screen none -log "$work/log" -in "$1" -var style "$2" -var steps "$steps" >/dev/null
  awk '/^Loop time of/ {t=$4} END {print t}' "$work/log"
}
stats() {  # values... -> "median min max"
  printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {m = NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2; print m, v[1], v[NR]}'
}

machine="$(nproc) cores, $(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)"
results="$here/RESULTS.md"
[ -f "$results" ] || printf '# jamvib benchmark results\n\nEach row: jamvib vs its peer, run alternately (A B A B …) in one session; median and min–max of the loop times; ratio = median(jamvib)/median(peer). Absolute times are indicative only (shared machine).\n\n| date | benchmark | command | N | steps | machine | jamvib median [min–max] s | peer median [min–max] s | ratio |\n|---|---|---|---|---|---|---|---|---|\n' > "$results"

echo "benchmark: fix deform/cosine vs fix deform variable ($repeats pairs, $steps steps)" >&2
ours=(); peer=()
for ((i = 0; i < repeats; i++)); do
  ours+=("$(loop_time "$here/deform_cosine.lmp" cosine)")
  peer+=("$(loop_time "$here/deform_cosine.lmp" stock)")
done
read -r om omin omax < <(stats "${ours[@]}")
read -r pm pmin pmax < <(stats "${peer[@]}")
ratio=$(awk -v a="$om" -v b="$pm" 'BEGIN {printf "%.3f", a/b}')
printf '| %s | fix deform/cosine vs fix deform variable | `tests/benchmarks/run.sh%s` | 3000 | %s | %s | %s [%s–%s] | %s [%s–%s] | %s |\n' \
  "$(date -u +%F)" "$( [ "$steps" = 2000 ] && echo ' --quick')" "$steps" "$machine" "$om" "$omin" "$omax" "$pm" "$pmin" "$pmax" "$ratio" >> "$results"
echo "fix deform/cosine / fix deform variable: ratio $ratio (medians $om s vs $pm s)" >&2
