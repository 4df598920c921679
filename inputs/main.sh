#!/usr/bin/env bash
# jamvib's main job: [PGS]'s compression–decompression protocol
# (inputs/protocol.lmp) in the host LAMMPS with jamvibplugin.so, for the monodisperse and
# the bidisperse system, then every analysis and the figures, into RESULTS (results/).
#
#   inputs/main.sh [--system bidisperse|monodisperse|both] [--paper] [--n N]
#                  [--realisations R] [--phi0 X] [--phi-max X] [--rate X] [--gamma G]
#                  [--quench] [--force] [--out DIR] [--build DIR] [-- extra lmp -var arguments]
#
# Default scene: both systems, N = 500, one realisation (a minute or two on 2 cores).
# --paper: N = 3000, three realisations (seeds 12345, 13345, 14345), both systems.
# --gamma: background damping of the cycle (default 10: KE/PE ~ 1e-4 near the transitions,
#          as [PGS]'s; 0.05 is the inertial cycle of earlier versions).
# --quench: also every frame quenched to force balance (inputs/quench.lmp, FIRE), with its
#          own structure, pressure-onset densities, DOS and alpha, in DIR/<system>/quenched.
# Stages whose inputs and parameters did not change are skipped (--force reruns them).
# Expects a build made by `cmake --workflow --preset build` (build/ by default).
set -euo pipefail
# The whole script is one compound command, read before it runs: editing main.sh during a
# run cannot change what the run does.
{
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
out="$root/results"
build="$root/build"
system=both n=500 realisations=1 phi0=0.80 phi_max=0.95 rate=1e-4 gamma=10 quench=0 force=0
extra=()
die() { echo "main.sh: $*" >&2; exit 1; }
while [ $# -gt 0 ]; do
  case "$1" in
    --system|--n|--realisations|--phi0|--phi-max|--rate|--gamma|--out|--build)
      [ $# -ge 2 ] && [ -n "$2" ] || die "$1 needs a value (see --help)" ;;
  esac
  case "$1" in
    --system) system=${2:-}; shift 2 ;;
    --paper) n=3000; realisations=3; shift ;;
    --n) n=${2:-}; shift 2 ;;
    --realisations) realisations=${2:-}; shift 2 ;;
    --phi0) phi0=${2:-}; shift 2 ;;
    --phi-max) phi_max=${2:-}; shift 2 ;;
    --rate) rate=${2:-}; shift 2 ;;
    --gamma) gamma=${2:-}; shift 2 ;;
    --quench) quench=1; shift ;;
    --force) force=1; shift ;;
    --out) out=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done

# Everything is checked before any long work starts.
case "$system" in
  both) systems=(bidisperse monodisperse) ;;
  bidisperse|monodisperse) systems=("$system") ;;
  *) die "unknown system '$system' (expected bidisperse, monodisperse or both)" ;;
esac
is_number() { awk -v x="$1" 'BEGIN {exit !(x == x + 0 && x != "")}'; }
for pair in "n $n" "realisations $realisations" "phi0 $phi0" "phi-max $phi_max" "rate $rate" "gamma $gamma"; do
  set -- $pair
  is_number "$2" || die "--$1 must be a number, got '$2'"
done
awk -v n="$n" 'BEGIN {exit !(n >= 20 && n == int(n))}' || die "--n must be an integer >= 20, got $n"
awk -v r="$realisations" 'BEGIN {exit !(r >= 1 && r == int(r))}' || die "--realisations must be an integer >= 1"
awk -v a="$phi0" -v b="$phi_max" 'BEGIN {exit !(a > 0.3 && b > a && b < 1)}' \
  || die "need 0.3 < phi0 < phi_max < 1 (phi0 = $phi0, phi_max = $phi_max): the cycle compresses from phi0 to phi_max"
awk -v r="$rate" 'BEGIN {exit !(r > 0 && r < 0.1)}' || die "--rate must lie in (0, 0.1), got $rate"
# Viscous damping is stable for dt < 2 m_S / gamma (m_S = 0.5329, dt = 0.02).
awk -v g="$gamma" 'BEGIN {exit !(g >= 0 && g <= 50)}' || die "--gamma must lie in [0, 50] (dt = 0.02 needs gamma < 2 m_S/dt = 53), got $gamma"
lmp=$(sed -n 's/^LAMMPS_BINARY:FILEPATH=//p' "$build/CMakeCache.txt" 2>/dev/null || true)
[ -x "$lmp" ] || die "no LAMMPS binary recorded in $build/CMakeCache.txt; build first: cmake --workflow --preset build"
[ -f "$build/jamvibplugin.so" ] || die "no $build/jamvibplugin.so; build first: cmake --workflow --preset build"
jamvib="$build/analyzer/jamvib"
[ -x "$jamvib" ] || die "no $jamvib; build first: cmake --workflow --preset build"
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
for f in protocol.lmp quench.lmp figures.py; do
  cp "$here/$f" "$out/.inputs/$f.partial" && mv "$out/.inputs/$f.partial" "$out/.inputs/$f"
done
inputs="$out/.inputs"
total_md=0 total_analysis=0
stages=7
say() { echo "main.sh: [$1] $2" >&2; }

# run_system NAME DELTA SEED DIR: protocol and analyses of one realisation into DIR.
run_system() {
  local name=$1 delta=$2 seed=$3 dir=$4 label
  label="$name N=$n seed $seed"
  local params="protocol=$(md5sum < "$inputs/protocol.lmp" | cut -c1-12) n=$n delta=$delta seed=$seed phi0=$phi0 phi_max=$phi_max rate=$rate gamma=$gamma extra=${extra[*]:-}"
  if [ "$force" = 1 ] || [ "$(cat "$dir/.md.stamp" 2>/dev/null)" != "$params" ]; then
    say "1/$stages" "$label: LAMMPS protocol (log: $dir.partial/log.lammps)"
    rm -rf "$dir.partial"
    mkdir -p "$dir.partial"
    local start=$SECONDS
    (cd "$dir.partial" && LAMMPS_PLUGIN_PATH="$build" "$lmp" -nocite -in "$inputs/protocol.lmp" -var out . -var N "$n" \
       -var delta "$delta" -var seed "$seed" -var phi0 "$phi0" -var phi_max "$phi_max" -var rate "$rate" -var gamma "$gamma" \
       "${extra[@]}" -log log.lammps -screen none) || die "LAMMPS failed; see $dir.partial/log.lammps"
    echo $((SECONDS - start)) > "$dir.partial/.md.seconds"
    echo "$params" > "$dir.partial/.md.stamp"
    rm -rf "$dir" && mv "$dir.partial" "$dir"
  else
    say "1/$stages" "$label: LAMMPS protocol up to date, skipped"
  fi
  total_md=$((total_md + $(cat "$dir/.md.seconds")))
  local analysis="$params quench=$quench:$(md5sum < "$inputs/quench.lmp" | cut -c1-12) jamvib=$(stat -c %Y "$jamvib") figures=$(md5sum < "$inputs/figures.py" | cut -c1-12)"
  if [ "$force" = 0 ] && [ "$(cat "$dir/.analysis.stamp" 2>/dev/null)" = "$analysis" ]; then
    say "2-6/$stages" "$label: analyses up to date, skipped"
    return
  fi
  rm -f "$dir/.analysis.stamp"
  local start=$SECONDS dumps="$dir/cycle.*.dump"
  say "2/$stages" "$label: structure per frame (n_q, Z_q, rattlers, Q6 partials, pressure)"
  "$jamvib" structure "$dumps" -o "$dir/structure.csv" --quiet || die "jamvib structure failed"
  say "3/$stages" "$label: jamming and unjamming densities"
  "$jamvib" jamming "$dir/structure.csv" -o "$dir/jamming.json" >/dev/null || die "jamvib jamming failed"
  local law=power
  [ "$name" = monodisperse ] && law=offset
  local quenched_jamming=()
  if [ "$quench" = 1 ]; then
    say "3/$stages" "$label: every frame quenched to force balance (FIRE; log: $dir/quenched/log.lammps)"
    rm -rf "$dir/quenched" && mkdir -p "$dir/quenched"
    ls "$dir"/cycle.*.dump | sed 's/.*cycle\.\([0-9]*\)\.dump$/\1/' | sort -n > "$dir/quenched/steps.txt"
    (cd "$dir/quenched" && "$lmp" -nocite -in "$inputs/quench.lmp" -var in "$dir" -var list steps.txt -var out . \
       -var delta "$delta" -log log.lammps -screen none) || die "the quench failed; see $dir/quenched/log.lammps"
    "$jamvib" structure "$dir/quenched/cycle.*.dump" -o "$dir/quenched/structure.csv" --quiet || die "jamvib structure (quenched) failed"
    "$jamvib" jamming "$dir/quenched/structure.csv" --on pressure -o "$dir/quenched/jamming.json" >/dev/null \
      || die "jamvib jamming --on pressure failed"
    "$jamvib" modes "$dir/quenched/cycle.*.dump" -o "$dir/quenched/modes" --quiet || die "jamvib modes (quenched) failed"
    "$jamvib" alpha "$dir/quenched/modes.csv" --jamming "$dir/quenched/jamming.json" --law "$law" \
      -o "$dir/quenched/alpha.json" >/dev/null || die "jamvib alpha (quenched) failed"
    quenched_jamming=(--quenched-jamming "$dir/quenched/jamming.json")
  fi
  say "4/$stages" "$label: vibrations per frame (DOS by exact counts, zero/negative modes, alpha)"
  "$jamvib" modes "$dumps" -o "$dir/modes" --quiet || die "jamvib modes failed"
  "$jamvib" alpha "$dir/modes.csv" --jamming "$dir/jamming.json" "${quenched_jamming[@]}" --law "$law" \
    -o "$dir/alpha.json" >/dev/null || die "jamvib alpha failed"
  # The three states of Figs. 3 and 5 must be jammed: on each branch the least dense frame
  # at or above the density whose rattler-free network is rigid (only the d translations
  # are zero modes) and has an alpha.
  "$py" - "$dir/structure.csv" "$dir/modes.csv" "$dir/jamming.json" "$dir/states.json" <<'PY' || die "choosing the three states failed"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
modes = {r["step"]: r for r in csv.DictReader(open(sys.argv[2]))}
jam = json.load(open(sys.argv[3]))
def rigid(step):
    m = modes.get(step)
    return m is not None and int(m["dofs"]) > 0 and int(m["zero_modes"]) == 2 and m["alpha"] != ""
densest = max(rows, key=lambda r: float(r["phi"]))
chosen = {"phi_max": densest["step"]}
why = {"phi_max": "the densest frame (phi %.4f)" % float(densest["phi"])}
for key, branch in (("phi_J", "compression"), ("phi_uJ", "decompression")):
    phi = jam[key]["phi"]
    if phi is None:
        sys.exit("main.sh: no %s was found on the %s branch" % (key, branch))
    pool = sorted((r for r in rows if r["branch"] == branch and float(r["phi"]) >= phi), key=lambda r: float(r["phi"]))
    jammed = [r for r in pool if rigid(r["step"])]
    if not jammed:
        sys.exit("main.sh: no %s frame at or above %s = %.4f has a rigid network with modes" % (branch, key, phi))
    pick = jammed[0]
    chosen[key] = pick["step"]
    skipped = pool.index(pick)
    why[key] = ("the least dense %s frame with phi >= %s = %.4f whose network is rigid (2 zero modes after rattler "
                "removal, alpha fitted): phi %.4f, %d denser-side frame(s) before it skipped as floppy or without modes"
                % (branch, key, phi, float(pick["phi"]), skipped))
json.dump({**chosen, "reasons": why}, open(sys.argv[4], "w"), indent=2)
for key in ("phi_J", "phi_max", "phi_uJ"):
    print("main.sh: state %s: step %s, %s" % (key, chosen[key], why[key]), file=sys.stderr)
PY
  local densest states=() steps=()
  densest=$("$py" -c "import json,sys; print(json.load(open(sys.argv[1]))['phi_max'])" "$dir/states.json")
  mapfile -t states < <("$py" -c "import json,sys; d=json.load(open(sys.argv[1])); print('\n'.join(d[k] for k in ('phi_J','phi_max','phi_uJ')))" "$dir/states.json")
  for s in "${states[@]}"; do steps+=(--step "$s"); done
  say "4/$stages" "$label: X_q against the phi_max frame; modes at omega = 0.05 at the three states"
  "$jamvib" chi "$dumps" --reference "$dir/cycle.$densest.dump" -o "$dir/chi.csv" || die "jamvib chi failed"
  local state_dumps=()
  for s in "${states[@]}"; do state_dumps+=("$dir/cycle.$s.dump"); done
  "$jamvib" chi "${state_dumps[@]}" --reference "$dir/cycle.$densest.dump" -o "$dir/chi_states.csv" \
    --per-atom "$dir/chi_atoms" || die "jamvib chi --per-atom failed"
  "$jamvib" modes "$dumps" "${steps[@]}" -o "$dir/modes_w005" --method target --target-omega 0.05 --nev 12 --quiet \
    || die "jamvib modes --method target failed"
  say "5/$stages" "$label: S(q) at the three states"
  for s in "${states[@]}"; do
    "$jamvib" sq "$dumps" --step "$s" -o "$dir/sq.$s.csv" || die "jamvib sq failed"
  done
  echo $((SECONDS - start)) > "$dir/.analysis.seconds"
  echo "$analysis" > "$dir/.analysis.stamp"
}

for name in "${systems[@]}"; do
  delta=0.73
  [ "$name" = monodisperse ] && delta=0
  for ((r = 0; r < realisations; r++)); do
    dir="$out/$name"
    [ "$r" -gt 0 ] && dir="$out/$name/realisation$r"
    seed=$((12345 + 1000 * r))
    run_system "$name" "$delta" "$seed" "$dir"
    total_analysis=$((total_analysis + $(cat "$dir/.analysis.seconds")))
  done
done

say "6/$stages" "figures (fig1_structure, fig3_dos, fig4_alpha, fig5_modes, figS_sq)"
"$py" "$inputs/figures.py" "$out" || die "figures failed"
say "7/$stages" "summary"
"$jamvib" info > "$out/stack.json.partial" && mv "$out/stack.json.partial" "$out/stack.json"
"$py" - "$out" "$n" "$realisations" "$total_md" "$total_analysis" "${systems[@]}" <<'PY' || die "summary failed"
import csv, glob, json, math, os, re, statistics, sys
out, n, realisations, md, analysis = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
summary = {"N": n, "realisations": realisations, "seconds": {"md": md, "analysis": analysis}, "systems": {}}
for name in sys.argv[6:]:
    dirs = [os.path.join(out, name)] + sorted(glob.glob(os.path.join(out, name, "realisation*")))
    runs = []
    for d in dirs:
        jam = json.load(open(os.path.join(d, "jamming.json")))
        alpha = json.load(open(os.path.join(d, "alpha.json")))
        phi_max = max(float(line.split(",")[2]) for line in open(os.path.join(d, "structure.csv")).readlines()[1:])
        rows = list(csv.DictReader(open(os.path.join(d, "structure.csv"))))
        modes = {r["step"]: r for r in csv.DictReader(open(os.path.join(d, "modes.csv")))}
        def near(key, branch, column, table):
            # Median over the frames 0.002 <= phi - phi_x <= 0.01 above the branch's density.
            phi = jam[key]["phi"]
            values = [float(table[r["step"]][column]) for r in rows
                      if phi is not None and r["branch"] == branch and 0.002 <= float(r["phi"]) - phi <= 0.01
                      and r["step"] in table and table[r["step"]][column] != ""]
            return statistics.median(values) if values else None
        by_step = {r["step"]: r for r in rows}
        densest = max(rows, key=lambda r: float(r["phi"]))["step"]
        extra = {"ke_pe_near_phi_J": near("phi_J", "compression", "ke_pe", by_step),
                 "ke_pe_near_phi_uJ": near("phi_uJ", "decompression", "ke_pe", by_step),
                 "alpha_near_phi_J": near("phi_J", "compression", "alpha", modes),
                 "alpha_near_phi_uJ": near("phi_uJ", "decompression", "alpha", modes),
                 "alpha_at_phi_max": float(modes[densest]["alpha"]) if modes[densest]["alpha"] else None,
                 "nu_range": alpha.get("nu_range")}
        quenched = os.path.join(d, "quenched")
        if os.path.exists(os.path.join(quenched, "alpha.json")):
            qjam = json.load(open(os.path.join(quenched, "jamming.json")))
            qalpha = json.load(open(os.path.join(quenched, "alpha.json")))
            qmodes = list(csv.DictReader(open(os.path.join(quenched, "modes.csv"))))
            extra["quenched"] = {"phi_J": qjam["phi_J"]["phi"], "phi_uJ": qjam["phi_uJ"]["phi"],
                                 "nu_compression": qalpha["compression"].get("nu"),
                                 "nu_decompression": qalpha["decompression"].get("nu"),
                                 "rigid_frames_with_negative_modes": sum(
                                     1 for r in qmodes if int(r["dofs"]) > 0 and int(r["zero_modes"]) == 2
                                     and int(r["negative_modes"]) > 0)}
        runs.append({"folder": os.path.relpath(d, out), **extra, "phi_J": jam["phi_J"]["phi"], "phi_J_error": jam["phi_J"]["uncertainty"],
                     "phi_uJ": jam["phi_uJ"]["phi"], "phi_uJ_error": jam["phi_uJ"]["uncertainty"], "phi_max_frame": phi_max,
                     "phi_J_half_rise": jam["phi_J"].get("half_rise_phi"), "phi_uJ_half_rise": jam["phi_uJ"].get("half_rise_phi"),
                     "nu_compression": alpha["compression"].get("nu"), "nu_compression_error": alpha["compression"].get("nu_error"),
                     "nu_decompression": alpha["decompression"].get("nu"),
                     "nu_decompression_error": alpha["decompression"].get("nu_error")})
    entry = {"realisations": runs}
    for key in ("phi_J", "phi_uJ", "nu_compression", "nu_decompression", "phi_J_half_rise", "phi_uJ_half_rise",
                "ke_pe_near_phi_J", "ke_pe_near_phi_uJ", "alpha_near_phi_J", "alpha_near_phi_uJ", "alpha_at_phi_max"):
        values = [r[key] for r in runs if r[key] is not None]
        if values:
            entry[key] = {"mean": statistics.mean(values),
                          "spread": statistics.stdev(values) if len(values) > 1 else runs[0].get(key + "_error", 0.0)}
    summary["systems"][name] = entry
with open(os.path.join(out, "summary.json.partial"), "w") as f:
    json.dump(summary, f, indent=2)
os.replace(os.path.join(out, "summary.json.partial"), os.path.join(out, "summary.json"))
for name, entry in summary["systems"].items():
    def show(key):
        e = entry.get(key)
        return f"{e['mean']:.4g} +- {e['spread']:.2g}" if e else "n/a"
    print(f"main.sh: {name}: phi_J {show('phi_J')}, phi_uJ {show('phi_uJ')}, nu {show('nu_compression')} / "
          f"{show('nu_decompression')}; alpha near phi_J {show('alpha_near_phi_J')}, at phi_max {show('alpha_at_phi_max')}; "
          f"KE/PE near phi_J {show('ke_pe_near_phi_J')}, near phi_uJ {show('ke_pe_near_phi_uJ')}", file=sys.stderr)
PY
echo "main.sh: done: $out (MD $total_md s, analysis $total_analysis s)" >&2
exit
}
