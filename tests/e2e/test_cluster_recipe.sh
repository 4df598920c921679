#!/usr/bin/env bash
# The multi-node recipe (inputs/cluster.sbatch) as Slurm would start it, on this machine:
# SLURM_NTASKS=2 stands for a 2-task allocation. The recipe must run every realisation's
# LAMMPS and its frame analyses on all the tasks (LAMMPS's log: 2 procs; the analyzer's
# JSON: 2 ranks), write binary dumps (LAMMPS's magic, not text), give every stage's time and
# peak memory, and, resubmitted unchanged, skip the finished work.
set -euo pipefail
root=$1 build=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
run() {
  SLURM_NTASKS=2 bash "$root/inputs/cluster.sbatch" --build "$build" --out "$work/results" --system bidisperse --n 150 \
    --dumps 20 2> "$1" || { cat "$1" >&2; fail "cluster.sbatch failed"; }
}
run "$work/log"
grep -q "2 ranks per realisation" "$work/log" || fail "the recipe did not say its rank layout"
d="$work/results/bidisperse"
grep -q "Loop time of .* on 2 procs" "$d/log.lammps" || fail "LAMMPS did not run on the 2 tasks"
ls "$d"/cycle.*.bin > /dev/null || fail "no binary dumps"
[ -z "$(ls "$d"/cycle.*.dump 2>/dev/null)" ] || fail "text dumps beside the binary ones"
head -c 18 "$(ls "$d"/cycle.*.bin | head -n 1)" | grep -aq DUMPCUSTOM || fail "the .bin dumps are not LAMMPS binary dumps"
/usr/bin/python3 - "$d" <<'PY'
import csv, json, sys
d = sys.argv[1]
for name in ("structure.json", "modes.json", "dos.json"):
    ranks = json.load(open(f"{d}/{name}"))["mpi_ranks"]
    assert ranks == 2, (name, ranks)
rows = list(csv.DictReader(open(f"{d}/structure.csv")))
assert 20 <= len(rows) <= 21, len(rows)
stages = {s["stage"]: s for s in csv.DictReader(open(f"{d}/stages.csv"))}
for stage in ("md", "structure", "modes", "dos", "chi", "modes_w005", "sq"):
    assert stage in stages and float(stages[stage]["peak_rss_kib"]) > 1000, (stage, stages.get(stage))
print("cluster recipe: %d frames on 2 ranks; md %.1f s, modes %.1f s" %
      (len(rows), float(stages["md"]["seconds"]), float(stages["modes"]["seconds"])))
PY
run "$work/log2"
grep -q "protocol up to date, skipped" "$work/log2" || fail "the resubmitted job repeated the MD"
grep -q "analyses up to date, skipped" "$work/log2" || fail "the resubmitted job repeated the analyses"
echo "cluster recipe: all checks passed"
