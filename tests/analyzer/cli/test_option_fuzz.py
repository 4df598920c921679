#!/usr/bin/env python3
"""A seeded, bounded campaign of hostile option values over the CLI (structure, modes, chi,
sq) on a jammed packing: every run either succeeds with complete outputs and no infinite
number in its tables, or fails with exit status 1..127 (never a signal, never a hang)
and a message on stderr, leaving none of its outputs behind.

    test_option_fuzz.py JAMVIB DUMP [RUNS] [SEED]
"""
import glob
import os
import random
import shutil
import subprocess
import sys
import tempfile

jamvib, dump = sys.argv[1], sys.argv[2]
runs = int(sys.argv[3]) if len(sys.argv) > 3 else 80
seed = int(sys.argv[4]) if len(sys.argv) > 4 else 20261219
rng = random.Random(seed)

EXTREME = ["0", "-1", "1e-308", "5e-324", "1e-12", "1", "3", "1e12", "1e151", "1e306", "1e308", "1e309", "inf", "-inf",
           "nan", "2147483648", "-0", "0.5", "abc", ""]
POSITIVE = ["1e-300", "1e-6", "0.05", "1", "4000", "1e100", "1e200", "1e306"]
WALLS = ["ylo", "y=0", "y=1e308", "y=-1e308", "x=nan", "z=1", "y=13.6", "y=-30"]
# Options per subcommand: name -> pool (EXTREME: anything; POSITIVE: plausible magnitudes).
OPTIONS = {
    "structure": {"--kn": POSITIVE + EXTREME, "--law": ["hooke", "hertz", "hertz/material", "jkr"],
                  "--youngs-modulus": POSITIVE, "--poisson-ratio": ["0.3", "-0.99", "0.5", "0.49999999", "nan"],
                  "--contact-skin": EXTREME, "--zmin": ["0", "1", "3", "7", "-2", "100000"], "--degree": ["6", "0", "33", "4"],
                  "--wall": WALLS, "--dim": ["2", "3", "4"]},
    "modes": {"--kn": POSITIVE + EXTREME, "--law": ["hooke", "hertz"], "--zmin": ["0", "2", "3", "4", "9"],
              "--method": ["auto", "dense", "inertia", "lowest", "kpm", "window", "target"],
              "--nev": ["1", "0", "-3", "5000", "20"], "--tol": EXTREME, "--zero-tol": EXTREME,
              "--omega-min": EXTREME, "--omega-max": EXTREME, "--bins": ["1", "0", "40", "20000", "1000001"],
              "--bins-per-decade": ["1", "10", "1000", "0", "1001"], "--alpha-window": ["0.02 1", "1 0.02", "0 1", "1e-300 1e300", "nan 1"],
              "--kpm-moments": ["2", "3", "64", "0", "100000000"], "--kpm-probes": ["1", "0", "4"],
              "--target-omega": EXTREME, "--window": ["0 1", "1 0", "nan 2", "0.1 0.2"], "--wall": WALLS},
    "chi": {"--radius": EXTREME, "--cutoff": EXTREME, "--zmin": ["0", "2", "3", "50", "-1"],
            "--large-types": ["1", "2", "1 2", "-4", "0"], "--small-types": ["2", "1", "3"]},
    "moduli": {"--kn": POSITIVE + EXTREME, "--law": ["hooke", "hertz", "hertz/material"], "--zmin": ["0", "2", "3", "9"],
               "--youngs-modulus": POSITIVE, "--poisson-ratio": ["0.3", "0.5", "nan"], "--zero-tol": EXTREME,
               "--wall": WALLS, "--distribute": ["matrix", "frames", "both"], "--jamming": ["none.json", "p.dump"],
               "--step": ["0", "-1", "99999999999999999999"]},
    "sq": {"--qmax": EXTREME, "--dq": EXTREME, "--large-types": ["1", "2"], "--small-types": ["2", "1"]},
}


def outputs(command, out):
    if command == "modes":
        return [out + ".csv", out + ".json"] + glob.glob(out + ".*.csv") + glob.glob(out + ".checkpoint")
    stem = out[: -len(".csv")]
    return [out, stem + ".json"] + glob.glob(out + ".checkpoint")


def main():
    work = tempfile.mkdtemp()
    failures = []
    try:
        os.chdir(work)
        shutil.copy(dump, "p.dump")
        for run in range(runs):
            command = rng.choice(sorted(OPTIONS))
            pool = OPTIONS[command]
            chosen = rng.sample(sorted(pool), k=min(len(pool), rng.randint(1, 3)))
            args = []
            for name in chosen:
                args += [name] + rng.choice(pool[name]).split()
            out = "o%d" % run if command == "modes" else "o%d.csv" % run
            line = [jamvib, command, "p.dump", "-o", out, "--quiet"] + args
            if command == "chi":
                line += ["--reference", "p.dump"]
            if command == "sq":
                line = [a for a in line if a != "--quiet"]
            try:
                done = subprocess.run(line, capture_output=True, text=True, timeout=60,
                                      env=dict(os.environ, OPENBLAS_NUM_THREADS="1"))
            except subprocess.TimeoutExpired:
                failures.append("hung (60 s): " + " ".join(line[1:]))
                continue
            said = done.stderr.strip()
            present = [p for p in outputs(command, out) if os.path.exists(p)]
            if done.returncode == 0:
                tables = [p for p in present if p.endswith(".csv")]
                if not tables:
                    failures.append("exit 0 without a table: " + " ".join(line[1:]))
                for table in tables:
                    for row, text in enumerate(open(table)):
                        if any(field in ("inf", "-inf") for field in text.strip().split(",")):
                            failures.append("exit 0 with an infinite number in %s row %d: %s" % (table, row, " ".join(line[1:])))
                            break
                for path in present:
                    if os.path.isdir(path):
                        failures.append("exit 0 left its checkpoint %s: %s" % (path, " ".join(line[1:])))
            elif done.returncode < 0 or done.returncode >= 128:
                failures.append("exit %d (a signal): %s\n%s" % (done.returncode, " ".join(line[1:]), said[-400:]))
            else:
                if not said:
                    failures.append("exit %d without a message: %s" % (done.returncode, " ".join(line[1:])))
                if present:
                    failures.append("refused, yet left %s: %s\n%s" % (present, " ".join(line[1:]), said[-300:]))
            for path in present:
                shutil.rmtree(path) if os.path.isdir(path) else os.remove(path)
    finally:
        os.chdir("/")
        shutil.rmtree(work, ignore_errors=True)
    for failure in failures:
        print("FAIL:", failure)
    print("option fuzz: %d runs (seed %d), %d failures" % (runs, seed, len(failures)))
    return 1 if failures else 0


sys.exit(main())
