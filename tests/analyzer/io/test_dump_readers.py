#!/usr/bin/env python3
"""The per-atom dumps of structure, chi and modes (--dump) in the portable style
(--dump-style portable, per_atom_dump.hpp, docs/outputs.md) against independent readers,
on 2d (ITEM: TIME, x y z) and 3d frames the host LAMMPS writes:

  1. ASE (ase.io.read, format lammps-dump-text) keeps every column of the ovito-style dump
     under its c_ name, with the numbers of the ovito-style dump (parsed here from its text);
     its positions, types (atomic numbers), cell and pbc are the frame's;
  2. MDAnalysis (LAMMPSDUMP) reads every frame: ids, types, timesteps, box lengths and the
     positions (float32, shifted to the box's origin, as it stores them);
  3. LAMMPS reads it back (read_dump, rerun ... x y [z] box yes): positions bit for bit;
  4. jamvib reads it back: the same structure table (but time, which the portable style
     drops), and the ovito-style dump again byte for byte but its ITEM: TIME lines;
  5. --dump-style ovito is the default's output byte for byte; an unknown style and
     --dump-style without --dump are refused by the command line; a 2d dump with z gives the
     same table as without; the ASE and MDAnalysis examples of docs/outputs.md run.

Exit code 77 (ctest's SKIP_RETURN_CODE) when ASE or MDAnalysis is not importable.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile
import warnings

try:
    import numpy as np
    import ase.io
    import MDAnalysis
except ImportError as error:
    print(f"SKIP: {error} (the test needs numpy, ASE and MDAnalysis: install-deps.sh installs python3-ase python3-mdanalysis)")
    sys.exit(77)

parser = argparse.ArgumentParser()
parser.add_argument("--lammps", required=True)
parser.add_argument("--jamvib", required=True)
parser.add_argument("--docs", required=True, help="docs/outputs.md: its ASE and MDAnalysis examples are run")
args = parser.parse_args()
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


def run(*command, expect_ok=True):
    done = subprocess.run([str(c) for c in command], capture_output=True, text=True)
    if expect_ok and done.returncode != 0:
        sys.exit(f"FAIL: {' '.join(map(str, command))}: exit {done.returncode}\n{done.stdout}{done.stderr}")
    return done


def frames(path):
    """A LAMMPS text dump parsed plainly: per frame its time (or None), step, bounds and
    the columns by name as strings."""
    lines, out, k = open(path).read().split("\n"), [], 0
    while k < len(lines) and lines[k].strip():
        time = None
        if lines[k] == "ITEM: TIME":
            time, k = float(lines[k + 1]), k + 2
        assert lines[k] == "ITEM: TIMESTEP", lines[k]
        n = int(lines[k + 3])
        names = lines[k + 8].split()[2:]
        rows = [line.split() for line in lines[k + 9 : k + 9 + n]]
        out.append({"time": time, "step": int(lines[k + 1]), "boundary": lines[k + 4].split()[3:],
                    "bounds": [[float(v) for v in lines[k + 5 + d].split()] for d in range(3)],
                    "names": names, "columns": {name: [row[c] for row in rows] for c, name in enumerate(names)}})
        k += 9 + n
    return out


def by_id(frame, name):
    ids = [int(i) for i in frame["columns"]["id"]]
    order = sorted(range(len(ids)), key=lambda i: ids[i])
    return [frame["columns"][name][i] for i in order]


def portable_name(name):
    return name if name[:2] in ("c_", "f_", "v_") else "c_" + name


def make_frames(dim, path):
    if dim == 2:
        setup = ("dimension 2\nregion box block 0 20 0 20 -0.5 0.5\ncreate_box 2 box\n"
                 "create_atoms 1 random 90 4821 NULL\ncreate_atoms 2 random 90 9137 NULL\n")
        squeeze, fix2d = "x scale 0.93 y scale 0.93", "fix flat all enforce2d\n"
    else:
        setup = ("region box block 0 9 0 9 0 9\ncreate_box 2 box\n"
                 "create_atoms 1 random 70 4821 NULL\ncreate_atoms 2 random 70 9137 NULL\n")
        squeeze, fix2d = "x scale 0.86 y scale 0.86 z scale 0.86", ""
    open(f"in.{dim}", "w").write(f"""units lj
atom_style sphere
boundary p p p
comm_modify vel yes
{setup}set type 1 diameter 2.0
set type 2 diameter 1.46
{fix2d}set group all density 1.0
pair_style gran/hooke 1.0 NULL 0.5 NULL 0.0 0
pair_coeff * *
fix integrate all nve/sphere
fix damp all viscous 1.0
timestep 0.02
fix squeeze all deform 1 {squeeze} remap x
run 100
unfix squeeze
variable k loop 2
label frames
run 50
run 0 post no
write_dump all custom {path} id type x y z radius modify format float %.17g time yes append yes
next k
jump SELF frames
""")
    run(args.lammps, "-nocite", "-log", "none", "-screen", "none", "-in", f"in.{dim}")


def lammps_readback(dim, dump, out):
    """LAMMPS's read_dump and rerun of `dump`, written back with %.17g: its frames."""
    fields = "x y z" if dim == 3 else "x y"
    first = frames(dump)[0]
    box = " ".join(f"{lo!r} {hi!r}" for lo, hi in first["bounds"])
    open(f"in.{out}", "w").write(f"""units lj
dimension {dim}
atom_style atomic
boundary p p p
region box block {box}
create_box 2 box
mass * 1.0
pair_style zero 1.0
pair_coeff * *
read_dump {dump} {first['step']} {fields} box yes add keep
dump back all custom 1 {out}.*.dump id type x y z
dump_modify back format float %.17g sort id
rerun {dump} dump {fields} box yes
""")
    run(args.lammps, "-nocite", "-log", "none", "-screen", "none", "-in", f"in.{out}")
    return {f["step"]: frames(f"{out}.{f['step']}.dump")[0] for f in frames(dump)}


def compare(tag, dim, ovito_path, portable_path):
    ovito, portable = frames(ovito_path), frames(portable_path)
    check(len(ovito) == len(portable) == 2, f"{tag}: {len(ovito)} and {len(portable)} frames")
    # The columns beyond id type x y z, per frame (modes: the mode numbers are the frame's).
    extras = [[name for name in f["names"] if name not in ("id", "type", "x", "y", "z")] for f in ovito]
    for extra, frame, theirs in zip(extras, ovito, portable):
        check("radius" in extra and len(extra) >= 2, f"{tag}: ovito columns {frame['names']}")
        check(theirs["names"] == ["id", "type", "x", "y", "z"] + [portable_name(n) for n in extra],
              f"{tag}: portable columns {theirs['names']}")
    check(all(f["time"] is None for f in portable), f"{tag}: the portable dump has ITEM: TIME")

    # 1. ASE: every column, the ovito dump's numbers.
    images = ase.io.read(portable_path, index=":", format="lammps-dump-text")
    check(len(images) == len(ovito), f"{tag}: ASE read {len(images)} frames")
    for atoms, frame, extra in zip(images, ovito, extras):
        step = frame["step"]
        check(sorted(atoms.arrays) == sorted(["numbers", "positions"] + [portable_name(n) for n in extra]),
              f"{tag} step {step}: ASE's arrays {sorted(atoms.arrays)}")
        for name in extra:
            key = portable_name(name)
            if key not in atoms.arrays:
                failures.append(f"{tag} step {step}: ASE has no {key} (arrays {sorted(atoms.arrays)})")
                continue
            want = [float(v) for v in by_id(frame, name)]
            got = atoms.arrays[key].ravel().tolist()
            same = len(got) == len(want) and all(a == b or (math.isnan(a) and math.isnan(b)) for a, b in zip(got, want))
            check(same, f"{tag} step {step}: ASE's {key} differs from the ovito dump's {name}")
        xyz = np.array([[float(v) for v in by_id(frame, c)] for c in "xyz"]).T
        check(np.array_equal(atoms.get_positions(), xyz), f"{tag} step {step}: ASE positions")
        check(atoms.numbers.tolist() == [int(t) for t in by_id(frame, "type")], f"{tag} step {step}: ASE types")
        lo, hi = np.array(frame["bounds"]).T
        check(np.array_equal(atoms.cell.lengths(), hi - lo) and np.array_equal(atoms.get_celldisp().ravel(), lo),
              f"{tag} step {step}: ASE cell {atoms.cell.lengths()} at {atoms.get_celldisp().ravel()}")
        check(atoms.pbc.tolist() == [True] * 3, f"{tag} step {step}: ASE pbc {atoms.pbc}")

    # 2. MDAnalysis: ids, types, steps, box, positions (float32, from the box's origin).
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        universe = MDAnalysis.Universe(portable_path, format="LAMMPSDUMP")
    check(universe.trajectory.n_frames == len(ovito), f"{tag}: MDAnalysis reads {universe.trajectory.n_frames} frames")
    ids = sorted(int(i) for i in ovito[0]["columns"]["id"])
    check(universe.atoms.ids.tolist() == ids, f"{tag}: MDAnalysis ids")
    check(universe.atoms.types.tolist() == by_id(ovito[0], "type"), f"{tag}: MDAnalysis types")
    for ts, frame in zip(universe.trajectory, ovito):
        step = frame["step"]
        check(ts.data["step"] == step, f"{tag}: MDAnalysis step {ts.data['step']} for {step}")
        lo, hi = np.array(frame["bounds"]).T
        check(np.array_equal(ts.dimensions, np.array([*(hi - lo), 90, 90, 90], dtype=np.float32)),
              f"{tag} step {step}: MDAnalysis box {ts.dimensions}")
        raw = np.array([[float(v) for v in by_id(frame, c)] for c in "xyz"], dtype=np.float32).T
        want = (raw.astype(np.float64) - lo).astype(np.float32)
        check(np.array_equal(ts.positions, want), f"{tag} step {step}: MDAnalysis positions")

    # 3. LAMMPS reads it back, positions bit for bit.
    back = lammps_readback(dim, portable_path, f"back.{tag}")
    for frame in ovito:
        got = back[frame["step"]]
        for c in "xyz"[:dim]:
            check([float(v) for v in by_id(got, c)] == [float(v) for v in by_id(frame, c)],
                  f"{tag} step {frame['step']}: LAMMPS read {c} back otherwise")
        check(by_id(got, "type") == by_id(frame, "type"), f"{tag} step {frame['step']}: LAMMPS types")


def table(path):
    return list(csv.DictReader(open(path)))


work = tempfile.mkdtemp()
os.chdir(work)
jamvib = args.jamvib
for dim in (2, 3):
    source = f"frames{dim}d.dump"
    make_frames(dim, source)
    for style in ("ovito", "portable"):
        run(jamvib, "structure", source, "-o", f"s{dim}.{style}.csv", "--dump", f"s{dim}.{style}.dump",
            "--dump-style", style, "--quiet")
        run(jamvib, "chi", source, "--reference", source, "-o", f"c{dim}.{style}.csv", "--dump", f"c{dim}.{style}.dump",
            "--dump-style", style, "--quiet")
        run(jamvib, "modes", source, "-o", f"m{dim}.{style}", "--method", "dense", "--vectors", "--nev", "3",
            "--dump", f"m{dim}.{style}.dump", "--dump-style", style, "--quiet")
    # 5. The default is the ovito style, byte for byte.
    run(jamvib, "structure", source, "-o", f"s{dim}.default.csv", "--dump", f"s{dim}.default.dump", "--quiet")
    check(open(f"s{dim}.default.dump", "rb").read() == open(f"s{dim}.ovito.dump", "rb").read(),
          f"{dim}d: --dump-style ovito is not the default's dump")
    check(all(f["time"] is not None for f in frames(f"s{dim}.ovito.dump")), f"{dim}d: the ovito dump has no time")
    for kind in "scm":
        compare(f"{kind}{dim}", dim, f"{kind}{dim}.ovito.dump", f"{kind}{dim}.portable.dump")
    # 4. jamvib reads the portable dump back.
    run(jamvib, "structure", f"s{dim}.portable.dump", "-o", f"again{dim}.csv", "--dump", f"again{dim}.dump", "--quiet")
    ours, theirs = table(f"again{dim}.csv"), table(f"s{dim}.ovito.csv")
    check(len(ours) == len(theirs) == 2, f"{dim}d: jamvib's tables have {len(ours)} and {len(theirs)} rows")
    for a, b in zip(ours, theirs):
        check(a["time"] == "nan" and b["time"] != "nan", f"{dim}d: time {a['time']} from the portable dump")
        check({k: v for k, v in a.items() if k != "time"} == {k: v for k, v in b.items() if k != "time"},
              f"{dim}d step {b['step']}: jamvib's table of its portable dump differs")
    lines = open(f"s{dim}.ovito.dump").read().split("\n")
    timeless = "\n".join(line for k, line in enumerate(lines)
                         if line != "ITEM: TIME" and (k == 0 or lines[k - 1] != "ITEM: TIME"))
    check(open(f"again{dim}.dump").read() == timeless, f"{dim}d: the portable dump, read and written again, differs")

# A 2d dump without z (LAMMPS's own 2d dumps, inputs/protocol.lmp): the same table as with z.
frame2 = frames("frames2d.dump")
with open("frames2d_xy.dump", "w") as out:
    for line in open("frames2d.dump").read().split("\n")[:-1]:
        words = line.split()
        if line.startswith("ITEM: ATOMS"):
            out.write(line.replace(" z ", " ") + "\n")
        elif len(words) == len(frame2[0]["names"]) and not line.startswith("ITEM"):
            out.write(" ".join(words[:4] + words[5:]) + "\n")
        else:
            out.write(line + "\n")
run(jamvib, "structure", "frames2d_xy.dump", "-o", "s2xy.csv", "--quiet")
check(table("s2xy.csv") == table("s2.ovito.csv"), "2d: a dump without z gives another table")

# The examples of docs/outputs.md (but OVITO's) on a portable structure dump.
docs = open(args.docs).read().split("```python\n")[1:]
examples = [block.split("```")[0] for block in docs if "ovito" not in block.split("\n")[0]]
check(len(examples) == 2, f"docs/outputs.md: {len(examples)} ASE/MDAnalysis examples")
os.replace("s3.portable.dump", "structure.dump")
for example in examples:
    done = subprocess.run([sys.executable, "-W", "ignore", "-c", example], capture_output=True, text=True)
    check(done.returncode == 0 and done.stdout.strip(), f"docs/outputs.md example fails:\n{example}{done.stderr}")

# 5. Refusals by the command line.
refused = run(jamvib, "structure", "frames2d.dump", "-o", "r.csv", "--dump", "r.dump", "--dump-style", "ase",
              expect_ok=False)
check(refused.returncode != 0 and "--dump-style: ase not in {ovito,portable}" in refused.stderr,
      f"an unknown --dump-style: exit {refused.returncode}: {refused.stderr}")
refused_alone = run(jamvib, "chi", "frames2d.dump", "--reference", "frames2d.dump", "-o", "r.csv",
                    "--dump-style", "portable", expect_ok=False)
check(refused_alone.returncode != 0 and "--dump-style requires --dump" in refused_alone.stderr,
      f"--dump-style without --dump: exit {refused_alone.returncode}: {refused_alone.stderr}")
check(not any(os.path.exists(p) for p in ("r.csv", "r.dump")), "a refused run left an output")

for failure in failures[:30]:
    print("FAIL:", failure)
if failures:
    print(f"(work folder kept: {work})")
    sys.exit(1)
subprocess.run(["rm", "-rf", work])
print("ok   portable dumps of structure, chi, modes (2d, 3d): ASE has every column with the ovito dump's numbers; "
      "MDAnalysis its ids, types, steps, box, positions; LAMMPS and jamvib read them back; refusals")
