#!/usr/bin/env bash
# jamvib's main job: runs the paper's protocol (inputs/protocol.lmp) on the default
# scene with the host LAMMPS and jamvibplugin.so, and writes results/.
#
#   inputs/main.sh [--out DIR] [--build DIR] [-- extra lmp -var arguments]
#
# Expects a build made by `cmake --workflow --preset build` (build/ by default).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
out="$root/results"
build="$root/build"
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "main.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done

die() { echo "main.sh: $*" >&2; exit 1; }
lmp=$(sed -n 's/^LAMMPS_BINARY:FILEPATH=//p' "$build/CMakeCache.txt" 2>/dev/null || true)
[ -x "$lmp" ] || die "no LAMMPS binary recorded in $build/CMakeCache.txt; build first: cmake --workflow --preset build"
[ -f "$build/jamvibplugin.so" ] || die "no $build/jamvibplugin.so; build first: cmake --workflow --preset build"
[ -x "$build/analyzer/jamvib" ] || die "no $build/analyzer/jamvib; build first: cmake --workflow --preset build"

mkdir -p "$out"
stage="$out/.partial"
rm -rf "$stage"
mkdir -p "$stage/bidisperse"
echo "main.sh: [1/4] LAMMPS protocol, bidisperse N=500 (log: $stage/bidisperse/log.lammps)" >&2
start=$(date +%s)
(cd "$stage/bidisperse" && LAMMPS_PLUGIN_PATH="$build" "$lmp" -nocite -in "$here/protocol.lmp" \
   -var out . "${extra[@]}" -log log.lammps -screen none) || die "LAMMPS failed; see $stage/bidisperse/log.lammps"
md_seconds=$(( $(date +%s) - start ))
echo "main.sh: [2/4] structure per frame (n_q, Z_q, rattlers, Q6 partials, pressure)" >&2
start=$(date +%s)
"$build/analyzer/jamvib" structure "$stage/bidisperse/cycle.*.dump" -o "$stage/bidisperse/structure.csv" --quiet \
  || die "jamvib structure failed"
echo "main.sh: [3/4] jamming and unjamming densities; X_q against the phi_max frame" >&2
densest=$(awk -F, 'NR > 1 && $2 > best {best = $2; step = $1} END {print step}' "$stage/bidisperse/structure.csv")
"$build/analyzer/jamvib" chi "$stage/bidisperse/cycle.*.dump" --reference "$stage/bidisperse/cycle.$densest.dump" \
  -o "$stage/bidisperse/chi.csv" || die "jamvib chi failed"
"$build/analyzer/jamvib" jamming "$stage/bidisperse/structure.csv" -o "$stage/bidisperse/jamming.json" >/dev/null \
  || die "jamvib jamming failed"
echo "main.sh: [4/4] vibrations per frame (DOS, zero/negative modes, alpha); modes at omega = 0.05 near phi_J, phi_max, phi_uJ" >&2
"$build/analyzer/jamvib" modes "$stage/bidisperse/cycle.*.dump" -o "$stage/bidisperse/modes" --quiet \
  || die "jamvib modes failed"
# The frames nearest phi_J (compression), phi_max and phi_uJ (decompression).
states=$(python3 - "$stage/bidisperse/structure.csv" "$stage/bidisperse/jamming.json" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
jam = json.load(open(sys.argv[2]))
def nearest(branch, phi):
    pool = [r for r in rows if r["branch"] == branch] or rows
    return min(pool, key=lambda r: abs(float(r["phi"]) - phi))["step"]
densest = max(rows, key=lambda r: float(r["phi"]))["step"]
steps = [densest]
for key, branch in (("phi_J", "compression"), ("phi_uJ", "decompression")):
    if jam[key]["phi"] is not None:
        steps.append(nearest(branch, jam[key]["phi"]))
print(" ".join("--step " + s for s in steps))
PY
) || die "choosing the jamming/unjamming frames failed"
# shellcheck disable=SC2086
"$build/analyzer/jamvib" modes "$stage/bidisperse/cycle.*.dump" $states -o "$stage/bidisperse/modes_w005" --method target \
  --target-omega 0.05 --nev 4 --quiet || die "jamvib modes --method target failed"
"$build/analyzer/jamvib" alpha "$stage/bidisperse/modes.csv" --jamming "$stage/bidisperse/jamming.json" \
  -o "$stage/bidisperse/alpha.json" >/dev/null || die "jamvib alpha failed"
analysis_seconds=$(( $(date +%s) - start ))
"$build/analyzer/jamvib" info > "$stage/stack.json"
frames=$(ls "$stage/bidisperse"/cycle.*.dump | wc -l)
phi_j=$(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print('%.4f +- %.4f, phi_uJ %.4f +- %.4f' % (d['phi_J']['phi'], d['phi_J']['uncertainty'], d['phi_uJ']['phi'], d['phi_uJ']['uncertainty']))" "$stage/bidisperse/jamming.json" 2>/dev/null || echo "n/a")
phi_max=$(awk '/^ *Step /{n=0; for(i=1;i<=NF;i++) if($i=="f_cycle") c=i; next} c && $1 ~ /^[0-9]+$/ {if ($c>m) m=$c} END{printf "%.6f", m}' "$stage/bidisperse/log.lammps")
nu=$(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); f=lambda b: ('%.2f +- %.2f' % (d[b]['nu'], d[b]['nu_error'])) if d[b]['valid'] else 'n/a'; print('compression %s, decompression %s' % (f('compression'), f('decompression')))" "$stage/bidisperse/alpha.json" 2>/dev/null || echo "n/a")
cat > "$stage/summary.json" <<JSON
{"scene": "default", "system": "bidisperse", "N": 500, "frames": $frames,
 "phi_max_reached": $phi_max, "jamming": "$phi_j", "alpha_nu": "$nu",
 "seconds": {"md": $md_seconds, "analysis": $analysis_seconds}}
JSON
rm -rf "$out/bidisperse" "$out/stack.json" "$out/summary.json"
mv "$stage"/* "$out"/ && rmdir "$stage"
echo "main.sh: done: $out (frames: $frames, phi_max reached: $phi_max, phi_J $phi_j; nu $nu; MD $md_seconds s, analysis $analysis_seconds s)" >&2
