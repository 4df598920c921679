"""Ctrl-C inside a long solve (run by test_jamvib.py, which sends SIGINT once this prints
"solving"): a lowest-mode solve of a large packing made here with numpy, interrupted, must
raise KeyboardInterrupt out of Modes.compute before it finishes (the object keeps no
result), and the same process must then solve the jammed packing as before.

python3 interrupt_session.py JAMMED_DUMP ATOMS NEV OUT.npz"""
import json
import sys
import time

import numpy as np

import jamvib

jammed_dump, atoms, nev, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
(jammed,) = list(jamvib.read_dump(jammed_dump))
before = jamvib.Modes(method="lowest", nev=12).compute(jammed).eigenvalues

# A bidisperse random packing at phi ~ 1.1 in a periodic square: most discs overlap several.
rng = np.random.default_rng(20261220)
radii = np.where(rng.random(atoms) < 0.5, 0.5, 0.7)
side = float(np.sqrt(np.pi * np.sum(radii ** 2) / 1.1))
big = jamvib.Frame([side, side], rng.random((atoms, 2)) * side, radii)
long_solve = jamvib.Modes(method="lowest", nev=nev, unstressed=True)
print("solving", flush=True)
started = time.monotonic()
try:
    long_solve.compute(big)
    outcome = "finished"
except KeyboardInterrupt:
    outcome = "interrupted"
stopped = time.monotonic()
try:
    long_solve.eigenvalues
    kept_result = True
except jamvib.UsageError:
    kept_result = False
after = jamvib.Modes(method="lowest", nev=12).compute(jammed)
np.savez(out, before=before, after=after.eigenvalues, norm=after.matrix_norm)
print(json.dumps({"outcome": outcome, "started": started, "stopped": stopped, "kept_result": kept_result}), flush=True)
