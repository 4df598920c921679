#!/usr/bin/env bash
# The README's "Analyse your own dump" session, verbatim, after `cmake --install` into a
# home folder of its own (~/.local, the preset's prefix): jamvib-env.sh puts the installed
# jamvib on PATH and makes python3 import it; the session's commands run on two dumps of the
# test packings (a jammed one at force balance and a floppy one; python3 is Debian's
# /usr/bin/python3, as on a Debian machine), and what they write says
# what those packings are: d = 2 zero modes and positive B and G for the jammed frame; the
# one below jamming (phi 0.80) all rattlers, no network and so no moduli; numpy reads the
# table as the session prints it.
set -euo pipefail
root=$1 build=$2 cmake=$3 packings=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
session=$(awk '/<!-- readme-session -->/ {found = 1; next} found && /^```sh/ {inside = 1; next}
               inside && /^```/ {exit} inside {print}' "$root/README.md")
[ -n "$session" ] || fail "README.md has no session after <!-- readme-session -->"
grep -q '/path/to/your/run' <<< "$session" || fail "the session no longer cds to /path/to/your/run"
export HOME="$work/home"
mkdir -p "$HOME" "$work/run"
env -u LD_PRELOAD "$cmake" --install "$build" --prefix "$HOME/.local" > "$work/install.log" 2>&1 \
  || { cat "$work/install.log" >&2; fail "cmake --install failed"; }
step() { awk '/^ITEM: TIMESTEP/ {getline; print; exit}' "$1"; }
cp "$packings/jammed.dump" "$work/run/packing.$(step "$packings/jammed.dump").dump"
cp "$packings/floppy.dump" "$work/run/packing.$(step "$packings/floppy.dump").dump"
# /usr/bin first: the session's python3 is Debian's, with numpy (the one the package is built for).
(export PATH="/usr/bin:$PATH"; bash -euo pipefail -c "${session//\/path\/to\/your\/run/$work/run}") \
  > "$work/out" 2> "$work/err" || { cat "$work/out" "$work/err" >&2; fail "the README session failed"; }
# The environment script as the README sources it, from bash and from Debian's /bin/sh (dash,
# which cannot say where a sourced file is: the prefix it was installed to): jamvib is the
# installed one; Python imports the installed package and LAMMPS's module where built.
for shell in bash sh; do
  where=$("$shell" -c '. "$HOME/.local/bin/jamvib-env.sh" && command -v jamvib && printf "%s\n" "$LAMMPS_PLUGIN_PATH"')
  [ "$where" = "$HOME/.local/bin/jamvib
$HOME/.local/lib/jamvib" ] || fail "$shell: jamvib-env.sh gave '$where'"
done
if compgen -G "$HOME/.local/lib/python3*/site-packages/jamvib" > /dev/null; then
  imported=$(cd "$work" && bash -c '. "$HOME/.local/bin/jamvib-env.sh" && /usr/bin/python3 -c "import jamvib, lammps; print(jamvib.__file__)"') \
    || fail "after jamvib-env.sh, python3 cannot import jamvib and lammps"
  [[ "$imported" == "$HOME/.local/lib/python3"* ]] || fail "python3 imported jamvib from $imported"
fi
/usr/bin/python3 - "$work/run" "$work/out" "$(step "$packings/jammed.dump")" <<'PY'
import csv, glob, sys
run, out, jammed = sys.argv[1], open(sys.argv[2]).read(), sys.argv[3]
structure = list(csv.DictReader(open(f"{run}/structure.csv")))
assert len(structure) == 2, structure
assert len(glob.glob(f"{run}/atoms.*.dump")) == 2
modes = {r["step"]: r for r in csv.DictReader(open(f"{run}/modes.csv"))}
moduli = {r["step"]: r for r in csv.DictReader(open(f"{run}/moduli.csv"))}
floppy = next(s for s in modes if s != jammed)
assert int(modes[jammed]["zero_modes"]) == 2, modes[jammed]
assert modes[floppy]["rattlers"] == modes[floppy]["particles"] and int(modes[floppy]["dofs"]) == 0, modes[floppy]
assert moduli[jammed]["status"] == "stable" and float(moduli[jammed]["B"]) > 0 and float(moduli[jammed]["G"]) > 0, moduli[jammed]
assert moduli[floppy]["status"] == "no_network", moduli[floppy]
import re
printed = [float(x) for x in re.findall(r"[-+]?\d+\.?\d*(?:e[-+]?\d+)?", out)]
table = [float(r["phi"]) for r in structure] + [float(r["Z"]) for r in structure]
assert len(printed) == 4 and all(abs(a - b) <= 1e-7 * abs(b) for a, b in zip(printed, table)), (out, table)
print("README session: jammed frame B = %s, G = %s; the floppy frame %s" %
      (moduli[jammed]["B"], moduli[jammed]["G"], moduli[floppy]["status"]))
PY
