#!/usr/bin/python3
"""Finite-strain oracle of the elastic constants of a jammed packing, using LAMMPS only.

An independent reference for `jamvib moduli` (issue 33): nothing here calls or imports
jamvib. LAMMPS makes a force-balanced packing, deforms it homogeneously by +-eps per
displacement-gradient component, re-minimises in the fixed deformed box and reports the
pressure tensor; this script turns the central differences into the stress-strain
(Birch) coefficients.

    finite_strain.py --lammps LMP --dim 2|3 --law hooke|hertz --out DIR
                     [--phi PHI] [--n N] [--seed S] [--strains 1e-7,1e-6,1e-5]
                     [--kn K] [--rl R_L] [--rs R_S] [--ftol F] [--quiet]
    finite_strain.py --lammps LMP --dim 2|3 --law hooke|hertz --out DIR --crystal

Packing (finite_strain_packing.lmp). N/2 discs (spheres) of radius r_L = 1 and N/2 of
r_S = 0.7 at random (centres >= r_S apart) in a square (cube) fully periodic box at
packing fraction phi (default 0.88 in 2d, 0.70 in 3d; N default 200 / 300), pair_style
granular, frictionless and undamped: hooke f = k_n delta, hertz f = k_n sqrt(R_eff delta)
delta, delta = r_i + r_j - r, R_eff = r_i r_j / (r_i + r_j), k_n = 1 (`hooke|hertz k_n 0.0
tangential linear_nohistory 0.0 0.0`). pair granular with zero damping works under
minimize, but it tallies no energy, so FIRE (verlet, tmax 10, dt 0.05) runs with etol 0
on the force criterion alone (min_modify norm inf, ftol 1e-14: every minimisation here
stops on it); after a `run 0` an independent compute (reduce max of |f_x|, |f_y|, |f_z|)
must be <= 1e-12 k_n r_L (hertz: k_n r_L^2), or the script stops with a message and exit
status 1 (the same for every strained state). The reference is DIR/packing.dump
(`id type x y [z] radius`, %.17g, sorted by id: what jamvib reads) and a binary restart
that every strained run starts from (the same numbers: %.17g round-trips doubles).

Strains (finite_strain_deform.lmp). For each Voigt component J (2d: 1=xx 2=yy 3=xy; 3d:
1=xx 2=yy 3=zz 4=yz 5=xz 6=xy), each eps in --strains and both signs: change_box all
triclinic, then `x scale 1+eps remap` (du_x/dx = eps) or `xy delta eps*L_y remap`
(du_x/dy = eps; xz: du_x/dz, yz: du_y/dz, tilt eps*L_z), FIRE to the same tolerance,
`run 0`, compute pressure NULL virial (2d: per area). The applied eps is read back from
the box (L'/L - 1, tilt/L), not the nominal one. The contact network (pairs with
delta > 0, from the relaxed positions, minimum image in the tilted box) is compared with
the reference's.

Coefficients. sigma = -P (Cauchy stress, tension positive, units of k_n/r_L^(d-2) for
hooke: force/length in 2d, force/area in 3d). For the gradient G = e_a (x) e_b,
    dsigma/deps = (sigma(+eps) - sigma(-eps)) / (eps_+ - eps_-),
and the shear gradient also rotates the prestress by omega = eps (G - G^T)/2, so
    C_IJ = [dsigma/deps - (W sigma0 - sigma0 W)]_I,  W = (G - G^T)/2,
the Birch (stress-strain) coefficient C_IJ = d sigma_I / d eps_J with engineering shear
strain (eps_xy,eng = tilt / L = 2 e_xy). [Wallace, Thermodynamics of Crystals (1972), ch. 2;
Barron & Klein, Proc. Phys. Soc. 85, 523 (1965).] Under an anisotropic prestress C is not
symmetric: Wallace's relation to the energy second derivative (1/V) d^2U/deta deta
(Lagrangian strain eta, current state), which is symmetric, is
    C_ijkl = Cen_ijkl + (d_ik s_jl + d_jk s_il + d_il s_jk + d_jl s_ik)/2 - d_kl s_ij,
so C_IJ - C_JI = sigma0_kl d_ij - sigma0_ij d_kl exactly (e.g. C_12 - C_21 = s_yy - s_xx).
reference.json reports both |C_IJ - C_JI| and what is left after that term, and Cen.

Outputs (written to a temporary name and renamed):
  DIR/packing.dump        the reference frame (see above)
  DIR/finite_strain.csv   one row per eps: strain, then the upper triangle C_IJ, I <= J
                          (2d: C11,C12,C13,C22,C23,C33; 3d: C11..C16,C22..C26,...,C66),
                          max_force_residual (largest |f| component over the 2 x d(d+1)/2
                          relaxed states of that eps), contacts_changed (0/1, any state)
  DIR/reference.json      inputs, the reference P and sigma tensors, volume (2d: area), N,
                          k_n, r_L, law, contacts, the full C matrices per eps, the best eps
                          and its C, Cen, symmetry errors, spreads, residuals, timings
  DIR/lammps/             LAMMPS logs, states and relaxed frames

Finite-difference error. The central difference of sigma(eps) has
  truncation  C''' eps^2 / 6 (the even orders cancel): the contact geometry changes on
              the scale of the overlaps, and nonaffine displacements are 10..100 eps r,
              so this is ~ (A eps r / delta)^2; for hertz the stiffness ~ delta^(1/2)
              varies on the scale of the smallest overlaps (~3e-4 r here), so truncation
              is 10..300 x larger than for hooke;
  rounding    the relaxed state is force-balanced only to f_res ~ 1e-14..5e-14 (FIRE
              stops at 1e-14; the final `run 0` re-sums the forces, ~3e-14 noise). Its
              position error dx ~ f_res / lambda (soft modes), so the stress error is
              ~ N^(1/2) k_n r_L dx / V and the modulus error
              ~ f_res r_L N^(1/2) (k_n / lambda_min) / (eps V), measured ~ 0.2 f_res / eps
              (2d hooke: with ftol 1e-13 the 1e-7/1e-6 spread is 5.0e-7, with 1e-14 it
              is 2.1e-8); rounding of the stress sum itself (~1e-17) adds ~1e-10 / eps;
  contacts    a pair whose gap is below ~ eps L opens or closes: then the response is not
              linear at that eps (contacts_changed = 1 in the csv; reference.json lists the
              pairs, and the smallest gap and overlap of the reference).
So the error falls with eps until truncation (or a contact change) takes over. The best
eps is the one where the spread to its neighbouring eps is smallest, refined thus: with
s_k = max_IJ |C(eps_k) - C(eps_k+1)|, eps_k's error is bounded by the larger of
s_k (eps_k/eps_k+1)^2 (the upper spread blamed on truncation) and s_k-1 eps_k-1/eps_k
(the lower spread blamed on rounding; an end point takes its one spread); the smallest
bound wins ("best_strain", "error_estimate_best" (units of C) in reference.json).
Measured (LAMMPS 4Feb2025, all defaults: seed 12345, --strains 1e-7,1e-6,1e-5; spreads
and errors relative to max |C|; residual = largest |f| over all strained states; time =
wall time of the whole script, 2 shared cores, nice 10, ~0.6 s of it per LAMMPS start):
  case      P       <Z>   residual  spread 1e-7/1e-6  1e-6/1e-5  err(1e-6)  |C-C^T| raw / after prestress  time
  2d hooke  1.9e-2  4.67  <=5.0e-14      2.1e-8       3.9e-7     3.9e-9     2.2e-3 / 1.0e-9               14 s
  2d hertz  2.1e-3  4.60  <=1.2e-14      4.4e-7       5.0e-6 *   5.0e-8     1.2e-4 / 3.3e-9               12-18 s
  3d hooke  1.6e-2  7.90  <=2.9e-14      5.3e-8       5.3e-7     5.3e-9     7.4e-4 / 1.5e-9               26-31 s
  3d hertz  2.2e-3  7.75  <=1.0e-14      2.1e-6       1.3e-4     1.3e-6     1.6e-4 / 2.9e-8               29-39 s
  (* one contact closes at eps_xy = -1e-5 in 2d hertz: contacts_changed = 1 for that row.
  FIRE needs <= 1.1e3 (hooke) / 3.2e3 (hertz) iterations per state; |f| limit 1e-12.)
Best eps = 1e-6 in all four. The raw asymmetry |C_IJ - C_JI| is the prestress term (the
packings' sigma is anisotropic by ~10%); after it the rest is the FD error.
Crystal check (--crystal, overlap 0.01 of the diameter, 80 discs / 108 spheres, a
triangular / fcc lattice, equilateral and stretched by (0.998, 1.0015, 1.001) along the
axes for an anisotropic prestress): C against hand-derived closed forms (hooke) and
lattice bond sums (both laws) agrees to <= 4e-10 of max |C|, sigma to 1.4e-14, and
C_12 - C_21 = sigma_yy - sigma_xx to <= 3e-11 (absolute; max |C| 0.06..1.3).
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
PACKING_LMP = os.path.join(HERE, "finite_strain_packing.lmp")
DEFORM_LMP = os.path.join(HERE, "finite_strain_deform.lmp")
AXES = "xyz"
VOIGT = {2: [(0, 0), (1, 1), (0, 1)], 3: [(0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1)]}


class OracleError(RuntimeError):
    pass


def log(args, message):
    if not args.quiet:
        print(message, file=sys.stderr, flush=True)


# ---------------------------------------------------------------- files


def write_atomic(path, text):
    directory = os.path.dirname(os.path.abspath(path))
    handle, temporary = tempfile.mkstemp(dir=directory, prefix=".tmp-" + os.path.basename(path))
    with os.fdopen(handle, "w") as stream:
        stream.write(text)
    os.replace(temporary, path)


def read_state(path):
    state = {}
    with open(path) as stream:
        for line in stream:
            words = line.split()
            if len(words) == 2:
                state[words[0]] = float(words[1])
    return state


def read_dump(path, dim):
    with open(path) as stream:
        lines = stream.read().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    columns = lines[start].split()[2:]
    rows = np.array([[float(v) for v in line.split()] for line in lines[start + 1:] if line.strip()])
    ids = rows[:, columns.index("id")].astype(int)
    order = np.argsort(ids)
    x = rows[order][:, [columns.index(c) for c in AXES[:dim]]]
    radius = rows[order][:, columns.index("radius")]
    return ids[order], x, radius


def box_matrix(state, dim):
    h = np.array([[state["lx"], state["xy"], state["xz"]], [0.0, state["ly"], state["yz"]], [0.0, 0.0, state["lz"]]])
    return h[:dim, :dim]


def stress_tensor(state, dim):
    p = np.array([[state["pxx"], state["pxy"], state["pxz"]], [state["pxy"], state["pyy"], state["pyz"]],
                  [state["pxz"], state["pyz"], state["pzz"]]])
    return -p[:dim, :dim]


def overlaps(x, radius, h):
    """All pairs (i < j) closer than r_i + r_j + 0.1 r_L: delta = r_i + r_j - |minimum image|."""
    n = len(radius)
    inverse = np.linalg.inv(h)
    i_index, j_index = np.triu_indices(n, 1)
    separation = x[i_index] - x[j_index]
    fractional = separation @ inverse.T
    fractional -= np.round(fractional)
    distance = np.linalg.norm(fractional @ h.T, axis=1)
    delta = radius[i_index] + radius[j_index] - distance
    near = delta > -0.1 * radius.max()
    return {(int(i), int(j)): float(d) for i, j, d in zip(i_index[near], j_index[near], delta[near])}


def contact_set(pairs):
    return {pair for pair, delta in pairs.items() if delta > 0.0}


# ---------------------------------------------------------------- LAMMPS


def find_lammps(given):
    if given:
        return given
    cache = os.path.join(HERE, "..", "..", "..", "build", "CMakeCache.txt")
    if os.path.exists(cache):
        for line in open(cache):
            if line.startswith("LAMMPS_BINARY:"):
                return line.split("=", 1)[1].strip()
    raise OracleError("no LAMMPS binary: pass --lammps")


def run_lammps(args, script, variables, log_path):
    command = [args.lammps, "-in", script, "-log", log_path, "-screen", "none", "-nocite"]
    for name, value in variables.items():
        command += ["-var", name, str(value)]
    started = time.monotonic()
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        tail = ""
        if os.path.exists(log_path):
            tail = "".join(open(log_path).readlines()[-8:])
        raise OracleError(f"LAMMPS failed ({' '.join(command)}):\n{result.stdout[-2000:]}{result.stderr[-2000:]}{tail}")
    return time.monotonic() - started


def lammps_version(args):
    result = subprocess.run([args.lammps, "-h"], capture_output=True, text=True)
    match = re.search(r"Large-scale Atomic/Molecular Massively Parallel Simulator - (.*)", result.stdout)
    return match.group(1).strip() if match else "unknown"


# ---------------------------------------------------------------- the oracle


def force_limit(args):
    return 1e-12 * args.kn * args.rl ** (2 if args.law == "hertz" else 1)


def common_variables(args):
    return {"dim": args.dim, "law": args.law, "kn": repr(args.kn), "ftol": repr(args.ftol),
            "steps": args.steps, "dt": repr(args.dt), "here": HERE}


def make_reference(args, out, data_file=None):
    lammps_dir = os.path.join(out, "lammps")
    os.makedirs(lammps_dir, exist_ok=True)
    variables = common_variables(args)
    variables.update({"dir": lammps_dir, "rl": repr(args.rl), "rs": repr(args.rs)})
    if data_file:
        variables.update({"init": "data", "data": data_file})
    else:
        variables.update({"init": "random", "n": args.n, "phi": repr(args.phi), "seed": args.seed})
    seconds = run_lammps(args, PACKING_LMP, variables, os.path.join(lammps_dir, "packing.log"))
    state = read_state(os.path.join(lammps_dir, "reference.state"))
    if state["fmax"] > force_limit(args):
        raise OracleError(f"reference packing not force-balanced: max |f| = {state['fmax']:.3e} > "
                          f"{force_limit(args):.1e} after {int(state['fire_steps'])} FIRE steps "
                          f"(see {lammps_dir}/packing.log; raise --steps or lower --ftol)")
    os.replace(os.path.join(lammps_dir, "packing.dump"), os.path.join(out, "packing.dump"))
    return state, seconds


def strain_runs(args, out, reference):
    """Every (J, eps, sign): the applied eps (read back from the box), sigma, max |f|, contacts."""
    dim = args.dim
    lammps_dir = os.path.join(out, "lammps")
    restart = os.path.join(lammps_dir, "reference.restart")
    h0 = box_matrix(reference, dim)
    _, x0, radius = read_dump(os.path.join(out, "packing.dump"), dim)
    reference_contacts = contact_set(overlaps(x0, radius, h0))
    runs = {}
    seconds = 0.0
    total = len(VOIGT[dim]) * len(args.strains) * 2
    for J, (a, b) in enumerate(VOIGT[dim]):
        for eps in args.strains:
            for sign in (+1, -1):
                name = f"{J + 1}_{eps!r}_{'p' if sign > 0 else 'm'}"
                if a == b:
                    axis, how, value = AXES[a], "scale", "%.17g" % (1.0 + sign * eps)
                else:
                    axis, how = AXES[a] + AXES[b], "delta"
                    value = "%.17g" % (sign * eps * h0[b, b])
                variables = common_variables(args)
                state_path = os.path.join(lammps_dir, name + ".state")
                frame_path = os.path.join(lammps_dir, name + ".dump")
                variables.update({"restart": restart, "axis": axis, "how": how, "value": value,
                                  "state": state_path, "frame": frame_path})
                seconds += run_lammps(args, DEFORM_LMP, variables, os.path.join(lammps_dir, name + ".log"))
                state = read_state(state_path)
                h = box_matrix(state, dim)
                applied = h[a, a] / h0[a, a] - 1.0 if a == b else h[a, b] / h[b, b]
                _, x, _ = read_dump(frame_path, dim)
                pairs = overlaps(x, radius, h)
                contacts = contact_set(pairs)
                changed = sorted(contacts ^ reference_contacts)
                runs[(J, eps, sign)] = {
                    "applied": applied, "sigma": stress_tensor(state, dim), "fmax": state["fmax"],
                    "fire_steps": int(state["fire_steps"]), "contacts_changed": len(changed),
                    "changed_pairs": [[i + 1, j + 1, pairs.get((i, j), float("nan"))] for i, j in changed[:10]]}
                if state["fmax"] > force_limit(args):
                    raise OracleError(f"strained state {name} not force-balanced: max |f| = {state['fmax']:.3e}"
                                      f" (see {lammps_dir}/{name}.log)")
                log(args, f"  [{len(runs)}/{total}] J={J + 1} eps={sign * eps:+.0e}: max|f| = {state['fmax']:.2e}, "
                          f"{state['fire_steps']:.0f} FIRE steps, contacts changed: {len(changed)}")
    return runs, reference_contacts, seconds


def birch_matrix(dim, sigma0, runs, eps):
    voigt = VOIGT[dim]
    m = len(voigt)
    matrix = np.zeros((m, m))
    for J, (a, b) in enumerate(voigt):
        plus, minus = runs[(J, eps, +1)], runs[(J, eps, -1)]
        derivative = (plus["sigma"] - minus["sigma"]) / (plus["applied"] - minus["applied"])
        gradient = np.zeros((dim, dim))
        gradient[a, b] = 1.0
        spin = 0.5 * (gradient - gradient.T)
        derivative -= spin @ sigma0 - sigma0 @ spin
        for I, (i, j) in enumerate(voigt):
            matrix[I, J] = derivative[i, j]
    return matrix


def prestress_terms(dim, sigma0):
    """Wallace: C_ijkl - Cen_ijkl = (d_ik s_jl + d_jk s_il + d_il s_jk + d_jl s_ik)/2 - d_kl s_ij."""
    d = np.eye(dim)
    voigt = VOIGT[dim]
    terms = np.zeros((len(voigt), len(voigt)))
    for I, (i, j) in enumerate(voigt):
        for J, (k, l) in enumerate(voigt):
            terms[I, J] = 0.5 * (d[i, k] * sigma0[j, l] + d[j, k] * sigma0[i, l] + d[i, l] * sigma0[j, k]
                                 + d[j, l] * sigma0[i, k]) - d[k, l] * sigma0[i, j]
    return terms


def analyse(args, reference, runs):
    dim = args.dim
    sigma0 = stress_tensor(reference, dim)
    matrices = {eps: birch_matrix(dim, sigma0, runs, eps) for eps in args.strains}
    strains = sorted(args.strains)
    scale = max(np.abs(m).max() for m in matrices.values())
    spreads = [{"strains": [strains[k], strains[k + 1]],
                "max_abs": float(np.abs(matrices[strains[k]] - matrices[strains[k + 1]]).max()),
                "relative": float(np.abs(matrices[strains[k]] - matrices[strains[k + 1]]).max() / scale)}
               for k in range(len(strains) - 1)]
    # Per eps, two bounds on its error, each blaming a whole neighbouring spread on one
    # mechanism: truncation (~eps^2) from the spread to the next larger eps, rounding
    # (~1/eps) from the spread to the next smaller one; the best eps has the smallest
    # larger bound. An end point lacks one side and takes its own spread instead.
    estimates = []
    for k, eps in enumerate(strains):
        upper = spreads[k]["max_abs"] if k + 1 < len(strains) else None
        lower = spreads[k - 1]["max_abs"] if k > 0 else None
        truncation = upper * (eps / strains[k + 1]) ** 2 if upper is not None else lower
        rounding = lower * strains[k - 1] / eps if lower is not None else upper
        estimates.append(max(truncation, rounding) if truncation is not None else None)
    best = strains[min((e, k) for k, e in enumerate(estimates))[1]] if spreads else strains[0]
    birch = matrices[best]
    prestress = prestress_terms(dim, sigma0)
    energy = birch - prestress
    asymmetry_expected = prestress - prestress.T
    return {"sigma0": sigma0, "matrices": matrices, "spreads": spreads, "best": best, "birch": birch,
            "error_estimates": dict(zip(strains, estimates)),
            "energy": energy, "symmetry_raw": np.abs(birch - birch.T),
            "symmetry_after_prestress": np.abs(birch - birch.T - asymmetry_expected),
            "asymmetry_expected": asymmetry_expected}


def upper_names(dim):
    m = len(VOIGT[dim])
    return [f"C{I + 1}{J + 1}" for I in range(m) for J in range(I, m)]


def write_outputs(args, out, reference, reference_contacts, runs, result, timings, extra=None):
    dim = args.dim
    m = len(VOIGT[dim])
    lines = [",".join(["strain"] + upper_names(dim) + ["max_force_residual", "contacts_changed"])]
    for eps in args.strains:
        matrix = result["matrices"][eps]
        these = [r for key, r in runs.items() if key[1] == eps]
        residual = max(r["fmax"] for r in these)
        changed = int(any(r["contacts_changed"] for r in these))
        values = [matrix[I, J] for I in range(m) for J in range(I, m)]
        lines.append(",".join([repr(eps)] + ["%.17g" % v for v in values] + ["%.6g" % residual, str(changed)]))
    write_atomic(os.path.join(out, "finite_strain.csv"), "\n".join(lines) + "\n")

    h0 = box_matrix(reference, dim)
    _, x0, radius = read_dump(os.path.join(out, "packing.dump"), dim)
    pairs = overlaps(x0, radius, h0)
    deltas = np.array(list(pairs.values()))
    contacts_per_atom = np.zeros(len(radius), int)
    for (i, j) in reference_contacts:
        contacts_per_atom[i] += 1
        contacts_per_atom[j] += 1
    pressure = -result["sigma0"]
    voigt_names = ["".join(AXES[i] + AXES[j]) for i, j in VOIGT[dim]]
    matrix_list = lambda a: [[float(v) for v in row] for row in a]
    summary = {
        "tool": "tests/analyzer/mechanics/finite_strain.py (LAMMPS-only oracle, no jamvib code)",
        "lammps": {"binary": args.lammps, "version": lammps_version(args)},
        "inputs": {"dim": dim, "law": args.law, "k_n": args.kn, "r_L": args.rl, "r_S": args.rs,
                   "n": int(reference["natoms"]), "phi": None if args.crystal else args.phi,
                   "seed": None if args.crystal else args.seed, "strains": args.strains, "ftol": args.ftol,
                   "fire_step_cap": args.steps, "dt": args.dt, "crystal": bool(args.crystal)},
        "units": "LAMMPS lj units of the run: lengths in r_L = %g, k_n = %g; stress and C in force/length^(d-1)"
                 " (2d: per area)" % (args.rl, args.kn),
        "conventions": {
            "pressure": "compute pressure NULL virial, compression positive, P_ab = (1/V) sum_pairs r_a f_b",
            "sigma": "Cauchy stress, sigma = -P (tension positive)",
            "voigt": voigt_names,
            "C": "Birch coefficients C[I][J] = d sigma_I / d eps_J at the reference, eps_J engineering "
                 "(shear: tilt/L = 2 e_ab), rotation of the prestress removed; row I = stress, column J = strain",
            "C_energy": "Cen = C - prestress terms (Wallace): (1/V) d2U/deta_I deta_J, symmetric",
        },
        "N": int(reference["natoms"]),
        "volume": float(np.linalg.det(h0)),
        "box": matrix_list(h0),
        "k_n": args.kn, "r_L": args.rl, "law": args.law,
        "pressure_tensor": matrix_list(pressure),
        "pressure": float(np.trace(pressure) / dim),
        "sigma_tensor": matrix_list(result["sigma0"]),
        "reference_max_force": reference["fmax"],
        "reference_fire_steps": int(reference["fire_steps"]),
        "force_limit": force_limit(args),
        "contacts": len(reference_contacts),
        "mean_contact_number": 2.0 * len(reference_contacts) / len(radius),
        "rattlers_fewer_than_d_plus_1": int(np.sum(contacts_per_atom < dim + 1)),
        "smallest_overlap": float(deltas[deltas > 0].min()) if np.any(deltas > 0) else None,
        "largest_overlap": float(deltas.max()),
        "smallest_gap": float(-deltas[deltas <= 0].max()) if np.any(deltas <= 0) else None,
        "best_strain": result["best"],
        "error_estimate_per_strain": {repr(eps): e for eps, e in result["error_estimates"].items()},
        "error_estimate_best": result["error_estimates"][result["best"]],
        "error_estimate_relative_per_strain": {repr(eps): None if e is None else e / float(np.abs(result["birch"]).max())
                                               for eps, e in result["error_estimates"].items()},
        "C": matrix_list(result["birch"]),
        "C_energy": matrix_list(result["energy"]),
        "symmetry_error_raw_max": float(result["symmetry_raw"].max()),
        "symmetry_error_raw": matrix_list(result["symmetry_raw"]),
        "symmetry_error_expected_from_prestress": matrix_list(result["asymmetry_expected"]),
        "symmetry_error_after_prestress_max": float(result["symmetry_after_prestress"].max()),
        "symmetry_error_after_prestress": matrix_list(result["symmetry_after_prestress"]),
        "C_per_strain": {repr(eps): matrix_list(result["matrices"][eps]) for eps in args.strains},
        "spreads": result["spreads"],
        "max_force_residual_per_strain": {repr(eps): max(r["fmax"] for k, r in runs.items() if k[1] == eps)
                                          for eps in args.strains},
        "contacts_changed_per_strain": {repr(eps): sum(r["contacts_changed"] for k, r in runs.items() if k[1] == eps)
                                        for eps in args.strains},
        "changed_pairs": {f"J{k[0] + 1} {k[2] * k[1]!r}": r["changed_pairs"] for k, r in runs.items()
                          if r["contacts_changed"]},
        "fire_steps_max": max(r["fire_steps"] for r in runs.values()),
        "timings_seconds": timings,
    }
    if extra:
        summary.update(extra)
    write_atomic(os.path.join(out, "reference.json"), json.dumps(summary, indent=1) + "\n")
    return summary


def oracle(args, out, data_file=None, extra=None):
    os.makedirs(out, exist_ok=True)
    started = time.monotonic()
    reference, packing_seconds = make_reference(args, out, data_file)
    log(args, f"reference: N = {int(reference['natoms'])}, max|f| = {reference['fmax']:.2e} after "
              f"{int(reference['fire_steps'])} FIRE steps")
    runs, reference_contacts, strain_seconds = strain_runs(args, out, reference)
    result = analyse(args, reference, runs)
    timings = {"packing_lammps": packing_seconds, "strains_lammps": strain_seconds,
               "total": time.monotonic() - started}
    extra_fn = extra(result, reference) if extra else None
    return write_outputs(args, out, reference, reference_contacts, runs, result, timings, extra_fn), result


# ---------------------------------------------------------------- crystals (closed forms)


def crystal_sites(dim, spacing, stretch, cells):
    """A triangular (2d) or fcc (3d) Bravais lattice of nearest-neighbour distance `spacing`,
    axis a scaled by stretch[a]; returns positions, box lengths and the half-set of
    nearest-neighbour bond vectors (one per +-pair)."""
    if dim == 2:
        nx, ny = cells
        ax, ay = spacing * stretch[0], spacing * math.sqrt(3.0) / 2.0 * stretch[1]
        sites = [((i + 0.5 * (j % 2)) * ax, j * ay) for j in range(ny) for i in range(nx)]
        box = (nx * ax, ny * ay)
        bonds = [(ax, 0.0), (ax / 2.0, ay), (-ax / 2.0, ay)]
    else:
        nc = cells[0]
        cube = spacing * math.sqrt(2.0)
        basis = [(0, 0, 0), (0.5, 0.5, 0), (0.5, 0, 0.5), (0, 0.5, 0.5)]
        sites = [tuple((c[a] + q[a]) * cube * stretch[a] for a in range(3))
                 for c in [(i, j, k) for i in range(nc) for j in range(nc) for k in range(nc)] for q in basis]
        box = tuple(nc * cube * stretch[a] for a in range(3))
        half = [(1, 1, 0), (1, -1, 0), (1, 0, 1), (1, 0, -1), (0, 1, 1), (0, 1, -1)]
        bonds = [tuple(0.5 * cube * v[a] * stretch[a] for a in range(3)) for v in half]
    return np.array(sites), box, np.array(bonds)


def write_crystal_data(path, dim, sites, box, radius):
    lines = ["finite_strain.py crystal", "", f"{len(sites)} atoms", "2 atom types", ""]
    lines.append(f"0 {box[0]:.17g} xlo xhi")
    lines.append(f"0 {box[1]:.17g} ylo yhi")
    lines.append(f"0 {box[2]:.17g} zlo zhi" if dim == 3 else "-0.5 0.5 zlo zhi")
    lines += ["", "Atoms # sphere", ""]
    for n, p in enumerate(sites):
        z = p[2] if dim == 3 else 0.0
        lines.append(f"{n + 1} 1 {2 * radius:.17g} 1.0 {p[0]:.17g} {p[1]:.17g} {z:.17g}")
    write_atomic(path, "\n".join(lines) + "\n")


def bond_sum_moduli(dim, law, kn, radius, bonds, volume_per_site):
    """Closed-form lattice sums for a Bravais lattice of equal particles (every site an
    inversion centre, so the response is affine): sigma = -(1/v) sum_b s(r) b b with
    s = f/r, Cen_abcd = (1/v) sum_b (-s'(r)/r) b_a b_b b_c b_d, C = Cen + prestress (Wallace)."""
    r_eff = radius / 2.0
    sigma = np.zeros((dim, dim))
    energy = np.zeros((dim,) * 4)
    for b in bonds:
        r = np.linalg.norm(b)
        delta = 2 * radius - r
        if law == "hooke":
            f, df = kn * delta, -kn                      # df = df/dr
        else:
            f, df = kn * math.sqrt(r_eff * delta) * delta, -1.5 * kn * math.sqrt(r_eff * delta)
        s, ds = f / r, df / r - f / r ** 2
        sigma -= s * np.outer(b, b) / volume_per_site
        energy += (-ds / r) * np.einsum("a,b,c,d->abcd", b, b, b, b) / volume_per_site
    voigt = VOIGT[dim]
    cen = np.array([[energy[i, j, k, l] for (k, l) in voigt] for (i, j) in voigt])
    return sigma, cen, cen + prestress_terms(dim, sigma)


def crystal_mode(args):
    """Two crystals of equal particles (r = r_L) with nearest-neighbour overlap `delta`:
    equilateral (isotropic prestress; closed forms below) and stretched along the axes
    (anisotropic prestress, so the rotation term and the asymmetry C_IJ != C_JI matter)."""
    dim, kn, radius = args.dim, args.kn, args.rl
    delta = args.crystal_overlap * 2 * radius
    spacing = 2 * radius - delta
    report = {"overlap": delta, "spacing": spacing, "cases": {}}
    worst = 0.0
    for name, stretch in [("equilateral", (1.0, 1.0, 1.0)), ("stretched", (1.0 - 0.002, 1.0 + 0.0015, 1.0 + 0.001))]:
        cells = (8, 10) if dim == 2 else (3,)
        sites, box, bonds = crystal_sites(dim, spacing, stretch[:dim], cells)
        out = os.path.join(args.out, name)
        os.makedirs(os.path.join(out, "lammps"), exist_ok=True)
        data = os.path.join(out, "lammps", "crystal.data")
        write_crystal_data(data, dim, sites, box, radius)
        volume_per_site = float(np.prod(box[:dim])) / len(sites)
        sigma_bond, cen_bond, birch_bond = bond_sum_moduli(dim, args.law, kn, radius, bonds, volume_per_site)
        closed = None
        if name == "equilateral" and args.law == "hooke":
            a, d = spacing, delta
            if dim == 2:
                # triangular: K1 = 2k(a+d)/(sqrt3 a), P = sqrt3 k d / a; Cen11 = 9K1/8, Cen12 = Cen33 = 3K1/8;
                # C11 = 9K1/8 - P, C12 = 3K1/8 + P, C33 = 3K1/8 - P  (d = 0: C11 = 3 sqrt3 k / 4)
                k1, p = 2 * kn * (a + d) / (math.sqrt(3) * a), math.sqrt(3) * kn * d / a
                closed = {"P": p, "C11": 9 * k1 / 8 - p, "C12": 3 * k1 / 8 + p, "C33": 3 * k1 / 8 - p,
                          "C13": 0.0, "C22": 9 * k1 / 8 - p, "C23": 0.0}
            else:
                # fcc: K = sqrt2 k (a+d)/a^2, P = 2 sqrt2 k d / a^2; Cen11 = K, Cen12 = Cen44 = K/2;
                # C11 = K - P, C12 = K/2 + P, C44 = K/2 - P  (d = 0: C11 = 2k/a_cube, C12 = C44 = k/a_cube)
                big_k, p = math.sqrt(2) * kn * (a + d) / a ** 2, 2 * math.sqrt(2) * kn * d / a ** 2
                closed = {"P": p, "C11": big_k - p, "C12": big_k / 2 + p, "C44": big_k / 2 - p,
                          "C22": big_k - p, "C33": big_k - p, "C13": big_k / 2 + p, "C23": big_k / 2 + p,
                          "C55": big_k / 2 - p, "C66": big_k / 2 - p}
        summary, result = oracle(args, out, data_file=data)
        birch = result["birch"]
        scale = np.abs(birch_bond).max()
        case = {
            "N": len(sites), "sigma_bond_sum": sigma_bond.tolist(), "C_bond_sum": birch_bond.tolist(),
            "C_energy_bond_sum": cen_bond.tolist(), "C_lammps": birch.tolist(),
            "max_rel_error_C": float(np.abs(birch - birch_bond).max() / scale),
            "max_rel_error_C_energy": float(np.abs(result["energy"] - cen_bond).max() / scale),
            "max_rel_error_sigma": float(np.abs(result["sigma0"] - sigma_bond).max() / np.abs(sigma_bond).max()),
            "asymmetry_C12_minus_C21_lammps": float(birch[0, 1] - birch[1, 0]),
            "asymmetry_expected_syy_minus_sxx": float(sigma_bond[1, 1] - sigma_bond[0, 0]),
            "per_strain_max_rel_error_C": {repr(e): float(np.abs(m - birch_bond).max() / scale)
                                           for e, m in result["matrices"].items()},
        }
        worst = max(worst, case["max_rel_error_C"], case["max_rel_error_C_energy"], case["max_rel_error_sigma"])
        if closed:
            case["closed_form"] = closed
            errors = {}
            for key, value in closed.items():
                if key == "P":
                    errors[key] = abs(summary["pressure"] - value) / value
                else:
                    I, J = int(key[1]) - 1, int(key[2]) - 1
                    errors[key] = abs(birch[I, J] - value) / scale
            case["closed_form_rel_error"] = errors
            worst = max(worst, max(errors.values()))
        report["cases"][name] = case
        log(args, f"crystal {name}: max rel. error of C vs closed form / bond sum {case['max_rel_error_C']:.2e}")
    report["worst_relative_error"] = worst
    report["tolerance"] = args.crystal_tolerance
    write_atomic(os.path.join(args.out, "crystal.json"), json.dumps(report, indent=1) + "\n")
    if worst > args.crystal_tolerance:
        raise OracleError(f"crystal check failed: relative error {worst:.2e} > {args.crystal_tolerance:.1e}")
    return report


# ---------------------------------------------------------------- main


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--lammps", help="LAMMPS executable (default: LAMMPS_BINARY of build/CMakeCache.txt)")
    parser.add_argument("--dim", type=int, choices=(2, 3), required=True)
    parser.add_argument("--law", choices=("hooke", "hertz"), required=True)
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--phi", type=float, help="packing fraction (default 0.88 in 2d, 0.70 in 3d)")
    parser.add_argument("--n", type=int, help="particles (default 200 in 2d, 300 in 3d)")
    parser.add_argument("--seed", type=int, default=12345)
    parser.add_argument("--strains", default="1e-7,1e-6,1e-5", help="comma-separated eps > 0")
    parser.add_argument("--kn", type=float, default=1.0, help="contact stiffness k_n")
    parser.add_argument("--rl", type=float, default=1.0, help="large radius r_L")
    parser.add_argument("--rs", type=float, default=0.7, help="small radius r_S")
    parser.add_argument("--ftol", type=float, default=1e-14, help="FIRE target for the largest force component")
    parser.add_argument("--steps", type=int, default=200000, help="FIRE iteration cap per minimisation")
    parser.add_argument("--dt", type=float, default=0.05, help="FIRE initial timestep (dtmax = 10 dt)")
    parser.add_argument("--crystal", action="store_true", help="closed-form check on triangular / fcc crystals")
    parser.add_argument("--crystal-overlap", type=float, default=0.01, help="crystal overlap / diameter")
    parser.add_argument("--crystal-tolerance", type=float, default=1e-6)
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args()
    args.strains = sorted({float(s) for s in args.strains.split(",") if s.strip()})
    if not args.strains or min(args.strains) <= 0:
        parser.error("--strains: positive values")
    if args.phi is None:
        args.phi = 0.88 if args.dim == 2 else 0.70
    if args.n is None:
        args.n = 200 if args.dim == 2 else 300
    try:
        args.lammps = find_lammps(args.lammps)
        os.makedirs(args.out, exist_ok=True)
        if args.crystal:
            report = crystal_mode(args)
            print(f"crystal: worst relative error {report['worst_relative_error']:.2e}")
        else:
            summary, _ = oracle(args, args.out)
            print(f"best strain {summary['best_strain']:.0e}; spreads "
                  + ", ".join(f"{s['strains'][0]:.0e}/{s['strains'][1]:.0e}: {s['relative']:.2e}"
                              for s in summary["spreads"])
                  + f"; symmetry error after prestress term {summary['symmetry_error_after_prestress_max']:.2e}")
    except OracleError as error:
        print(f"finite_strain.py: {error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
