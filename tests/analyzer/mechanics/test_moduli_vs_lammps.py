#!/usr/bin/python3
"""`jamvib moduli` against LAMMPS straining the same packing (finite_strain.py, LAMMPS only).

    test_moduli_vs_lammps.py --lammps LMP --jamvib JAMVIB --dim 2|3 --law hooke|hertz
                             [--mpiexec MPIEXEC [-- MPIEXEC_FLAGS...]]

finite_strain.py makes a force-balanced packing in LAMMPS (max |f| <= 1e-12 k_n r_L),
strains the box by +-eps per Voigt component (change_box ... remap, FIRE again) and turns
the central differences of `compute pressure` into the stress-strain coefficients C_IJ,
with its own estimate of the finite-difference error at the best eps (truncation from the
larger eps, rounding from the smaller; reference.json "error_estimate_relative_per_strain",
relative to max |C|). jamvib reads the packing's dump and must give every C_IJ (all
d(d+1)/2 x d(d+1)/2 entries: C is not symmetric under the packing's anisotropic prestress)
to within 3 x that error, on 1 rank, on 2 (one distributed factorisation) and on 2 with
--distribute frames. Measured with LAMMPS 4Feb2025 (the default
seed), the difference over the FD error estimate: 2d hooke 1.3, 2d hertz 1.0, 3d hooke
0.8, 3d hertz 1.0, i.e. jamvib equals LAMMPS to the finite-difference error (4e-9, 5e-8,
5e-9, 1.3e-6 of max |C|). B and G (2d: G_xy, G_pure) must equal their definitions applied
to LAMMPS's tensor (the shear moduli read its symmetric part: C is not symmetric under
the packings' ~10 % anisotropic stress, so this checks that too). The frame must be stable
(no floppy or negative modes) and its contacts unchanged at the best eps.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def read_tensor(path, voigt, frames):
    with open(path) as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == frames, f"{path}: {len(rows)} rows, expected {frames}"
    return rows, [[float(rows[0][f"C{i + 1}{j + 1}"]) for j in range(voigt)] for i in range(voigt)]


def isotropic(c, dim):
    """B and the shear moduli from a Voigt tensor by their definitions: B = (1/d^2) sum of the
    normal block; shear moduli are quadratic forms, of the symmetric part."""
    v = len(c)
    s = [[0.5 * (c[i][j] + c[j][i]) for j in range(v)] for i in range(v)]
    bulk = sum(c[i][j] for i in range(dim) for j in range(dim)) / dim ** 2
    if dim == 2:
        simple = s[2][2]
        pure = 0.25 * (s[0][0] + s[1][1] - 2 * s[0][1])  # eps = e diag(1, -1): sigma_xx - sigma_yy over 4e
        return {"B": bulk, "G_xy": simple, "G_pure": pure, "G": 0.5 * (simple + pure)}
    shear = (sum(s[i][i] for i in range(3)) - (s[0][1] + s[0][2] + s[1][2]) + 3 * sum(s[i][i] for i in range(3, 6))) / 15
    return {"B": bulk, "G": shear}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--lammps", required=True)
    parser.add_argument("--jamvib", required=True)
    parser.add_argument("--dim", type=int, choices=(2, 3), required=True)
    parser.add_argument("--law", choices=("hooke", "hertz"), required=True)
    parser.add_argument("--mpiexec", default="")
    parser.add_argument("mpiexec_flags", nargs="*", help="after --: flags for mpiexec")
    args = parser.parse_args()
    voigt = args.dim * (args.dim + 1) // 2
    with tempfile.TemporaryDirectory(prefix="jamvib-moduli-") as work:
        oracle = os.path.join(work, "oracle")
        subprocess.run([sys.executable, os.path.join(HERE, "finite_strain.py"), "--lammps", args.lammps, "--dim",
                        str(args.dim), "--law", args.law, "--out", oracle, "--quiet"], check=True)
        with open(os.path.join(oracle, "reference.json")) as handle:
            reference = json.load(handle)
        best = reference["best_strain"]
        key = next(k for k in reference["error_estimate_relative_per_strain"] if float(k) == best)
        relative_error = reference["error_estimate_relative_per_strain"][key]
        assert reference["contacts_changed_per_strain"][key] == 0, "the contacts changed at the best strain"
        # The oracle itself must be sharp (measured worst 1.3e-6, 3d hertz), or the tolerance
        # built on it could not fail.
        assert relative_error < 1e-5, f"the finite-difference error {relative_error} is too large to test against"
        expected = reference["C"]
        scale = max(abs(x) for row in expected for x in row)
        tolerance = 3.0 * relative_error * scale
        runs = [("1 rank", [])]
        if args.mpiexec:
            runs.append(("2 ranks", [args.mpiexec, "-n", "2", *args.mpiexec_flags]))
            runs.append(("2 ranks, --distribute frames", [args.mpiexec, "-n", "2", *args.mpiexec_flags]))
        # The same packing under a second timestep, so that --distribute frames gives each
        # rank a frame.
        packing = os.path.join(oracle, "packing.dump")
        with open(packing) as handle:
            lines = handle.read().split("\n")
        step_at = lines.index("ITEM: TIMESTEP") + 1
        lines[step_at] = str(int(lines[step_at]) + 1)
        second = os.path.join(work, "second.dump")
        with open(second, "w") as handle:
            handle.write("\n".join(lines))
        failures = 0
        for name, launcher in runs:
            table = os.path.join(work, f"moduli.{len(runs)}.{name.replace(' ', '_').replace(',', '')}.csv")
            extra = ["--distribute", "frames", second] if "frames" in name else []
            subprocess.run([*launcher, args.jamvib, "moduli", packing, *extra, "-o", table, "--law", args.law,
                            "--kn", str(reference["k_n"]), "--quiet"], check=True)
            rows, got = read_tensor(table, voigt, 2 if extra else 1)
            if extra and rows[0] != {**rows[1], "step": rows[0]["step"]}:
                print(f"{name}: the two frames of one packing differ")
                failures += 1
            row = rows[0]
            if row["status"] != "stable":
                print(f"{name}: status {row['status']}, expected stable")
                failures += 1
                continue
            worst = max(abs(got[i][j] - expected[i][j]) for i in range(voigt) for j in range(voigt))
            print(f"{args.dim}d {args.law}, {name}: max |C_jamvib - C_LAMMPS| = {worst / scale:.3g} of max |C| "
                  f"(finite-difference error {relative_error:.3g}, tolerance {tolerance / scale:.3g}); "
                  f"residual {row['residual']}, force imbalance {row['force_imbalance']}")
            for i in range(voigt):
                for j in range(voigt):
                    if abs(got[i][j] - expected[i][j]) > tolerance:
                        print(f"  C{i + 1}{j + 1}: jamvib {got[i][j]!r}, LAMMPS {expected[i][j]!r}")
                        failures += 1
            # B and G as jamvib reports them, against their definitions applied to LAMMPS's
            # tensor (a linear map of it: the same tolerance, times the map's norm <= 2).
            for modulus, value in isotropic(expected, args.dim).items():
                if abs(float(row[modulus]) - value) > 2 * tolerance:
                    print(f"  {modulus}: jamvib {row[modulus]}, from LAMMPS's tensor {value!r}")
                    failures += 1
        return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
