"""jamvib's Python package against the jamvib CLI on the same frames: the same library
runs behind both, so Z, Q6, chi, counts and alpha agree bit for bit and eigenvalues to
1e-12 ||D||; frames from numpy arrays equal frames read from dumps; bad input raises a
jamvib error with a clear message."""
import csv
import gzip
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest
import scipy.io
import scipy.sparse

import jamvib


def read_csv(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def read_text_dump(path):
    """The per-atom columns of a one-frame LAMMPS text dump, by header name, as strings."""
    with open(path) as handle:
        lines = handle.read().splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    names = lines[start].split()[2:]
    rows = [line.split() for line in lines[start + 1:] if line.strip()]
    return {name: [row[k] for row in rows] for k, name in enumerate(names)}


def write_text_dump(path, frame, positions, timestep):
    """A LAMMPS text dump of the frame's atoms at other positions (%.17g)."""
    lo_hi = frame.box
    with open(path, "w") as out:
        out.write(f"ITEM: TIMESTEP\n{timestep}\nITEM: NUMBER OF ATOMS\n{len(frame)}\nITEM: BOX BOUNDS pp pp pp\n")
        for lo, hi in list(lo_hi) + [(-0.5, 0.5)] * (3 - frame.dimension):
            out.write(f"{lo!r} {hi!r}\n")
        out.write("ITEM: ATOMS id type x y radius\n")
        for i, t, (x, y), r in zip(frame.ids, frame.types, positions, frame.radii):
            out.write(f"{i} {t} {x!r} {y!r} {r!r}\n")


def test_errors_are_one_hierarchy():
    for name in ("InputError", "UsageError", "OptionError", "NumericalError", "OutputError", "PetscError"):
        assert issubclass(getattr(jamvib, name), jamvib.Error)
    assert issubclass(jamvib.OptionError, jamvib.UsageError)
    assert issubclass(jamvib.InputError, ValueError)


def test_frame_from_arrays_equals_dump(jammed, jammed_dump, tmp_path):
    frame = jammed
    assert frame.dimension == 2 and len(frame) == 300
    assert frame.positions.shape == (300, 2) and not frame.positions.flags.writeable
    built = jamvib.Frame(frame.box, frame.positions.copy(), frame.radii.copy(), types=frame.types.copy(),
                         ids=frame.ids.copy(), timestep=frame.timestep)
    for name in ("positions", "radii", "ids", "types", "box", "box_lengths"):
        np.testing.assert_array_equal(getattr(built, name), getattr(frame, name), err_msg=name)
    assert built.packing_fraction == frame.packing_fraction
    assert built.boundary == frame.boundary
    # gzip: the same reader through zlib.
    packed = tmp_path / "jammed.dump.gz"
    with open(jammed_dump, "rb") as source, gzip.open(packed, "wb") as target:
        shutil.copyfileobj(source, target)
    (unpacked,) = list(jamvib.read_dump(packed))
    np.testing.assert_array_equal(unpacked.positions, frame.positions)
    # and Z from either frame is the same.
    np.testing.assert_array_equal(jamvib.Contacts().compute(built).coordination,
                                  jamvib.Contacts().compute(frame).coordination)


def test_binary_dump_equals_text(tmp_path):
    lmp = os.environ.get("JAMVIB_LAMMPS")
    if not lmp:
        pytest.skip("no host LAMMPS (JAMVIB_LAMMPS)")
    script = tmp_path / "in.lmp"
    script.write_text(f"""units lj
dimension 2
atom_style sphere
region box block 0 12 0 12 -0.5 0.5
create_box 2 box
create_atoms 1 random 40 4821 NULL
create_atoms 2 random 40 9137 NULL
set type 2 diameter 1.46
write_dump all custom {tmp_path}/f.dump id type x y radius modify format float %.17g
write_dump all custom {tmp_path}/f.bin id type x y radius
""")
    subprocess.run([lmp, "-nocite", "-log", "none", "-screen", "none", "-in", str(script)], check=True)
    (text,) = list(jamvib.read_dump(tmp_path / "f.dump"))
    (binary,) = list(jamvib.read_dump(str(tmp_path / "f.bin")))
    for name in ("positions", "radii", "ids", "types", "box"):
        np.testing.assert_array_equal(getattr(binary, name), getattr(text, name), err_msg=name)


def test_contacts_and_order_equal_structure_cli(jammed, jammed_dump, cli, tmp_path):
    cli("structure", jammed_dump, "-o", tmp_path / "s.csv", "--dump", tmp_path / "atoms.dump")
    (row,) = read_csv(tmp_path / "s.csv")
    atoms = read_text_dump(tmp_path / "atoms.dump")
    contacts = jamvib.Contacts().compute(jammed)
    order = jamvib.ContactOrder(degree=6).compute(jammed)
    np.testing.assert_array_equal(atoms["id"], [str(i) for i in jammed.ids])
    np.testing.assert_array_equal(contacts.coordination, np.array(atoms["Coordination"], dtype=float))
    np.testing.assert_array_equal(contacts.rattler_mask, np.array(atoms["rattler"], dtype=float) != 0)
    np.testing.assert_array_equal(order.order, np.array(atoms["Q6"], dtype=float))
    np.testing.assert_array_equal(order.order_same, np.array(atoms["Q6_same"], dtype=float))
    assert order.Q == float(row["Q6"]) and order.summary["Q_LS"] == float(row["Q6_LS"])
    assert contacts.summary["Z_mean"] == float(row["Z"]) and contacts.summary["Z_rigid"] == float(row["Z_rigid"])
    assert contacts.contact_count == int(row["contacts"])
    assert contacts.pressure == float(row["pressure"]) and contacts.energy == float(row["energy"])
    # every contact is a pair once, and Z counts each pair from both sides.
    assert contacts.contact_count == len(contacts.pairs)
    z = np.bincount(contacts.pairs.ravel(), minlength=len(jammed))
    np.testing.assert_array_equal(z, contacts.coordination)


def test_nonaffine_equals_chi_cli(jammed, jammed_dump, cli, tmp_path):
    rng = np.random.default_rng(7)
    moved = jammed.positions @ np.array([[1.0, 0.01], [0.0, 1.0]]).T + 1e-3 * rng.standard_normal(jammed.positions.shape)
    write_text_dump(tmp_path / "moved.dump", jammed, moved, timestep=jammed.timestep + 100)
    (frame,) = list(jamvib.read_dump(tmp_path / "moved.dump"))
    cli("chi", tmp_path / "moved.dump", "--reference", jammed_dump, "-o", tmp_path / "chi.csv",
        "--per-atom", tmp_path / "chi")
    per_atom = read_csv(tmp_path / f"chi.{frame.timestep}.csv")
    (row,) = read_csv(tmp_path / "chi.csv")
    chi = jamvib.Nonaffine().compute(jammed, frame)
    np.testing.assert_array_equal(chi.chi, np.array([float(r["chi"]) for r in per_atom]))
    assert chi.total == float(row["X"]) and chi.large == float(row["X_L"]) and chi.invalid == int(row["invalid"])
    assert chi.chi.max() > 0


def test_structure_factor_equals_sq_cli(jammed, jammed_dump, cli, tmp_path):
    cli("sq", jammed_dump, "-o", tmp_path / "sq.csv")
    rows = read_csv(tmp_path / "sq.csv")
    sq = jamvib.StructureFactor().compute(jammed)
    held = sq.wavevectors > 0  # the CLI writes the bins that hold wavevectors
    for ours, theirs in ((sq.q_lo, "q_lo"), (sq.s_ll, "S_LL"), (sq.s_mix, "S_mix"), (sq.s, "S")):
        np.testing.assert_array_equal(ours[held], [float(r[theirs]) for r in rows], err_msg=theirs)
    np.testing.assert_array_equal(sq.wavevectors[held], [int(r["wavevectors"]) for r in rows])


def test_dynamical_matrix_equals_export(jammed, jammed_dump, cli, tmp_path):
    cli("modes", jammed_dump, "-o", tmp_path / "m", "--method", "inertia", "--export-matrix", tmp_path / "mx")
    exported = scipy.io.mmread(tmp_path / f"mx.{jammed.timestep}.mtx").tocsr()
    dm = jamvib.DynamicalMatrix().compute(jammed)
    assert isinstance(dm.matrix, scipy.sparse.csr_matrix)
    assert dm.matrix.shape == exported.shape == (2 * len(dm.particles), 2 * len(dm.particles))
    assert (dm.matrix != exported).nnz == 0
    assert dm.rattler_mask.sum() == len(jammed) - len(dm.particles)
    np.testing.assert_array_equal(dm.rattler_mask, jamvib.Contacts().compute(jammed).rattler_mask)


@pytest.mark.parametrize("method,extra", [("dense", []), ("lowest", ["--nev", "12"])])
def test_modes_equal_modes_cli(jammed, jammed_dump, cli, tmp_path, method, extra):
    cli("modes", jammed_dump, "-o", tmp_path / "m", "--method", method, *extra)
    summary = json.loads((tmp_path / "m.json").read_text())["frames"][0]
    eigen = read_csv(tmp_path / f"m.{jammed.timestep}.eigenvalues.csv")
    dos = read_csv(tmp_path / f"m.{jammed.timestep}.dos.csv")
    modes = jamvib.Modes(method=method, nev=12 if extra else None).compute(jammed)
    assert modes.method == method
    cli_lambda = np.array([float(r["lambda"]) for r in eigen])
    assert modes.eigenvalues.shape == cli_lambda.shape
    assert np.abs(modes.eigenvalues - cli_lambda).max() <= 1e-12 * modes.matrix_norm
    assert modes.zero_modes == summary["zero_modes"] and modes.negative_modes == summary["negative_modes"]
    np.testing.assert_array_equal(modes.dos_counts, [int(r["count"]) for r in dos])
    if method == "dense":  # the whole spectrum: alpha is defined
        assert modes.alpha == summary["alpha"]["alpha"] and modes.alpha_error == summary["alpha"]["error"]
        assert np.isfinite(modes.alpha)
        assert modes.zero_modes == 2  # the free translations of the periodic box
    assert set(summary) <= set(modes.diagnostics)
    assert modes.diagnostics["zero_modes"] == summary["zero_modes"]


def test_bad_input_raises(jammed, tmp_path):
    box, x, r = [10.0, 10.0], np.array([[1.0, 1.0], [3.0, 1.0]]), np.array([1.0, 1.0])
    jamvib.Frame(box, x, r)
    cases = [
        (dict(box=box, positions=np.zeros((2, 4)), radii=r), "positions must be an (N, 2) or (N, 3) array"),
        (dict(box=box, positions=x, radii=np.ones(3)), "radii must have one value per atom"),
        (dict(box=box, positions=np.array([[np.nan, 1.0], [3.0, 1.0]]), radii=r), "non-finite coordinate"),
        (dict(box=box, positions=x, radii=np.array([1.0, -1.0])), "radius must be positive"),
        (dict(box=[10.0, 0.0], positions=x, radii=r), "positive finite length"),
        (dict(box=[10.0], positions=x, radii=r), "box must be 2 lengths"),
        (dict(box=box, positions=x, radii=r, ids=[3, 3]), "appears twice"),
        (dict(box=box, positions=x, radii=r, boundary="pf"), "is not a LAMMPS boundary"),
        (dict(box=box, positions="abc", radii=r), "positions must be an array of numbers"),
    ]
    for keywords, message in cases:
        with pytest.raises(jamvib.InputError) as raised:
            jamvib.Frame(**keywords)
        assert message in str(raised.value), (keywords, str(raised.value))
    with pytest.raises(jamvib.InputError, match="no such dump file"):
        jamvib.read_dump(tmp_path / "missing.dump")
    (tmp_path / "bad.dump").write_text("ITEM: TIMESTEP\nabc\n")
    with pytest.raises(jamvib.InputError, match=r"bad.dump:2"):
        list(jamvib.read_dump(tmp_path / "bad.dump"))
    with pytest.raises(jamvib.UsageError, match="unknown keyword degre"):
        jamvib.ContactOrder(degre=6)
    with pytest.raises(jamvib.UsageError, match="law must be hooke"):
        jamvib.Contacts(law="linear")
    with pytest.raises(jamvib.UsageError, match="hertz/material needs"):
        jamvib.Contacts(law="hertz/material")
    with pytest.raises(jamvib.OptionError) as raised:
        jamvib.Modes(bins_per_decade=0)
    assert raised.value.option == "bins_per_decade"
    with pytest.raises(jamvib.UsageError):
        jamvib.Modes(method="fastest")
    with pytest.raises(jamvib.OptionError, match="number of modes"):
        jamvib.Modes(method="lowest", nev=0)
    with pytest.raises(jamvib.OptionError, match="frequency window"):
        jamvib.Modes(method="window")
    with pytest.raises(jamvib.InputError, match="no 'mass' column"):
        jamvib.Modes(masses="dump").compute(jammed)
    with pytest.raises(jamvib.UsageError, match="compute"):
        jamvib.Contacts().coordination


def test_installed_package_imports(tmp_path):
    """cmake --install puts the package under the prefix's site-packages, importable there."""
    build = os.environ.get("JAMVIB_BUILD_DIR")
    if not build:
        pytest.skip("JAMVIB_BUILD_DIR is not set (ctest sets it)")
    subprocess.run([os.environ.get("JAMVIB_CMAKE", "cmake"), "--install", build, "--prefix", str(tmp_path)],
                   check=True, capture_output=True)
    (site,) = list(tmp_path.glob("lib/python3*/site-packages"))
    done = subprocess.run([sys.executable, "-c", "import jamvib; print(jamvib.__file__)"], capture_output=True,
                          text=True, cwd=tmp_path, env={**os.environ, "PYTHONPATH": str(site)})
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith(str(site))


def test_example_session(jammed_dump, tmp_path):
    script = os.path.join(os.environ["JAMVIB_SOURCE_DIR"], "docs", "examples", "python_session.py")
    done = subprocess.run([sys.executable, script, jammed_dump, str(tmp_path / "dos.png")], capture_output=True,
                          text=True, env={**os.environ, "MPLBACKEND": "Agg"})
    assert done.returncode == 0, done.stderr
    assert "alpha" in done.stdout and (tmp_path / "dos.png").stat().st_size > 0


@pytest.mark.parametrize("ranks", [1, 2])
def test_from_lammps_equals_structure_of_its_dump(cli, tmp_path, ranks):
    """A live LAMMPS instance on 1 and 2 ranks: Frame.from_lammps gives what a dump of the
    same step gives `jamvib structure` and `jamvib modes` (Z, Q6, rattlers per atom by id;
    the dense spectrum, with Modes solving on the ranks' communicator)."""
    if not os.environ.get("JAMVIB_LAMMPS_PYTHON"):
        pytest.skip("no LAMMPS Python module (JAMVIB_LAMMPS_PYTHON)")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([os.environ["PYTHONPATH"], os.environ["JAMVIB_LAMMPS_PYTHON"]])}
    script = os.path.join(os.path.dirname(__file__), "lammps_session.py")
    mpiexec = [os.environ["JAMVIB_MPIEXEC"], "-n", str(ranks), *os.environ.get("JAMVIB_MPIEXEC_FLAGS", "").split()]
    done = subprocess.run([*mpiexec, sys.executable, script, str(tmp_path)], env=env, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    ours = np.load(tmp_path / "python.npz")
    assert int(ours["ranks"]) == ranks
    cli("structure", tmp_path / "step.dump", "-o", tmp_path / "s.csv", "--dump", tmp_path / "atoms.dump")
    atoms = read_text_dump(tmp_path / "atoms.dump")
    by_id = np.argsort(ours["ids"])
    cli_by_id = np.argsort(np.array(atoms["id"], dtype=np.int64))
    for ours_name, cli_name in (("coordination", "Coordination"), ("order", "Q6"), ("rattler", "rattler")):
        np.testing.assert_array_equal(ours[ours_name][by_id].astype(float),
                                      np.array(atoms[cli_name], dtype=float)[cli_by_id], err_msg=ours_name)
    cli("modes", tmp_path / "step.dump", "-o", tmp_path / "m", "--method", "dense")
    summary = json.loads((tmp_path / "m.json").read_text())["frames"][0]
    eigen = np.array([float(r["lambda"]) for r in read_csv(tmp_path / f"m.{int(ours['timestep'])}.eigenvalues.csv")])
    assert np.abs(ours["eigenvalues"] - eigen).max() <= 1e-12 * float(ours["norm"])
    assert int(ours["zero_modes"]) == summary["zero_modes"]
    assert float(ours["alpha"]) == summary["alpha"]["alpha"] or not summary["alpha"]["valid"]


def write_cycle_table(path):
    """A `jamvib structure` table of one compression-decompression cycle, made here: smooth
    rise of the rigid and contact fractions and a pressure onset, on uneven phi steps."""
    up = 0.80 + 0.10 * np.sin(np.linspace(0.0, np.pi / 2, 61)) ** 2
    down = up[::-1]
    phi = np.concatenate([up, down])
    branch = ["compression"] * len(up) + ["decompression"] * len(down)
    shift = np.concatenate([np.full(len(up), 0.842), np.full(len(down), 0.838)])
    rise = lambda width, offset: 1.0 / (1.0 + np.exp(-(phi - shift - offset) / width))  # noqa: E731
    columns = {"step": np.arange(len(phi)) * 1000, "phi": phi, "branch": branch,
               "n_L": rise(0.006, -0.01), "n_S": rise(0.006, -0.008), "rigid_L": rise(0.003, 0.0),
               "rigid_S": rise(0.003, 0.001), "pressure": np.maximum(phi - shift, 0.0) * 0.7}
    with open(path, "w", newline="") as out:
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(columns)
        for row in range(len(phi)):
            writer.writerow([repr(v) if isinstance(v, float) else v
                             for v in (columns[name][row] for name in columns)])
    return path


@pytest.mark.parametrize("on,bin_width", [(None, None), ("contact", None), ("rigid", 0.0), ("pressure", None)])
def test_jamming_equals_jamming_cli(tmp_path, on, bin_width):
    """jamvib.Jamming on the table, and on its columns as arrays, gives what `jamvib jamming`
    prints for that table, every number bit for bit."""
    table = write_cycle_table(tmp_path / "s.csv")
    flags = (["--on", on] if on else []) + (["--bin-width", repr(bin_width)] if bin_width is not None else [])
    done = subprocess.run([os.environ["JAMVIB_CLI"], "jamming", str(table), *flags], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    printed = json.loads(done.stdout)
    jamming = jamvib.Jamming(on=on, bin_width=bin_width).compute(table)
    assert jamming.summary == printed
    assert jamming.phi_J == printed["phi_J"]["phi"] and jamming.phi_uJ == printed["phi_uJ"]["phi"]
    assert jamming.phi_J_uncertainty == printed["phi_J"]["uncertainty"]
    assert jamming.jamming == printed["phi_J"] and jamming.unjamming == printed["phi_uJ"]
    assert jamming.on == printed["on"] and jamming.bin_width == printed["bin_width"]
    assert 0.82 < jamming.phi_J < 0.86 and 0.82 < jamming.phi_uJ < 0.86
    rows = read_csv(table)
    names = {"rigid": ["rigid_L", "rigid_S"], "contact": ["n_L", "n_S"], "pressure": ["pressure"]}[on or "rigid"]
    arrays = jamvib.Jamming(on=on, bin_width=bin_width).compute(
        phi=np.array([float(r["phi"]) for r in rows]), branch=[r["branch"] for r in rows],
        **{name: np.array([float(r[name]) for r in rows]) for name in names})
    assert arrays.summary == {**printed, "table": None}


def test_jamming_refuses_bad_input(tmp_path):
    phi = np.linspace(0.80, 0.90, 10)
    branch = ["compression"] * 5 + ["decompression"] * 5
    rigid = np.linspace(0.0, 1.0, 10)
    jamming = jamvib.Jamming()
    jamming.compute(phi=phi, branch=branch, rigid_L=rigid, rigid_S=rigid)
    with pytest.raises(jamvib.InputError, match=r"column 'rigid_S' has 9 values and 'phi' 10"):
        jamming.compute(phi=phi, branch=branch, rigid_L=rigid, rigid_S=rigid[:9])
    with pytest.raises(jamvib.InputError, match=r"column 'branch' has 11 values"):
        jamming.compute(phi=phi, branch=branch + ["compression"], rigid_L=rigid, rigid_S=rigid)
    holed = phi.copy()
    holed[3] = np.nan
    with pytest.raises(jamvib.InputError, match=r"'phi' must be a finite number, found nan \(at index 3\)"):
        jamming.compute(phi=holed, branch=branch, rigid_L=rigid, rigid_S=rigid)
    with pytest.raises(jamvib.InputError, match=r"'rigid_L' must be a finite number, found inf"):
        jamming.compute(phi=phi, branch=branch, rigid_L=np.where(phi > 0.85, np.inf, rigid), rigid_S=rigid)
    with pytest.raises(jamvib.InputError, match="expected 'compression' or 'decompression'"):
        jamming.compute(phi=phi, branch=["up"] * 10, rigid_L=rigid, rigid_S=rigid)
    with pytest.raises(jamvib.InputError, match="the decompression branch has 2 frames"):
        jamming.compute(phi=phi, branch=["compression"] * 8 + ["decompression"] * 2, rigid_L=rigid, rigid_S=rigid)
    with pytest.raises(jamvib.InputError, match="'phi' must be one value per frame"):
        jamming.compute(phi=np.zeros((2, 5)), branch=branch, rigid_L=rigid, rigid_S=rigid)
    with pytest.raises(jamvib.UsageError, match="needs the column"):
        jamming.compute(phi=phi, branch=branch, rigid_L=rigid)
    with pytest.raises(jamvib.UsageError, match="unknown column n_L"):
        jamming.compute(phi=phi, branch=branch, rigid_L=rigid, rigid_S=rigid, n_L=rigid)
    with pytest.raises(jamvib.UsageError, match="not both"):
        jamming.compute(tmp_path / "s.csv", phi=phi, branch=branch)
    with pytest.raises(jamvib.OptionError) as raised:
        jamvib.Jamming(on="volume")
    assert raised.value.option == "on" and "must be 'rigid', 'contact' or 'pressure'" in str(raised.value)
    with pytest.raises(jamvib.OptionError) as raised:
        jamvib.Jamming(bin_width=-1.0)
    assert raised.value.option == "bin_width"
    with pytest.raises(jamvib.InputError, match="cannot open"):
        jamming.compute(tmp_path / "missing.csv")
    with pytest.raises(jamvib.UsageError, match="compute"):
        jamvib.Jamming().phi_J


def test_vectors_by_atom_follow_the_dof_map(jammed, cli, tmp_path):
    """Modes.vectors_by_atom is Modes.vectors put on the frame's atoms through the dof map
    `particles`, zeros on rattlers: equal to the flat vectors, and to the per-atom table of
    `jamvib modes --vectors` on the same frame (the jammed packing with three discs shrunk
    into rattlers)."""
    radii = jammed.radii.copy()
    radii[[5, 50, 150]] *= 0.3
    shrunk = jamvib.Frame(jammed.box, jammed.positions.copy(), radii, types=jammed.types.copy(), ids=jammed.ids.copy(),
                          timestep=jammed.timestep)
    write_text_dump(tmp_path / "shrunk.dump", shrunk, shrunk.positions, timestep=jammed.timestep)
    (frame,) = list(jamvib.read_dump(tmp_path / "shrunk.dump"))
    modes = jamvib.Modes(method="dense", vectors=True).compute(frame)
    flat, by_atom = modes.vectors, modes.vectors_by_atom
    d = frame.dimension
    assert by_atom.shape == (flat.shape[0], len(frame), d)
    np.testing.assert_array_equal(by_atom[:, modes.particles, :], flat.reshape(flat.shape[0], -1, d))
    rattlers = np.ones(len(frame), dtype=bool)
    rattlers[modes.particles] = False
    assert rattlers.sum() == modes.rattlers >= 3
    np.testing.assert_array_equal(rattlers, jamvib.Contacts().compute(frame).rattler_mask)
    assert not by_atom[:, rattlers, :].any()
    cli("modes", tmp_path / "shrunk.dump", "-o", tmp_path / "m", "--method", "dense", "--vectors", "--nev", "5")
    rows = read_csv(tmp_path / f"m.{frame.timestep}.modes.csv")
    index_of_id = {int(i): k for k, i in enumerate(frame.ids)}
    assert len(rows) == 5 * len(frame)
    for row in rows:
        atom = index_of_id[int(row["id"])]
        assert by_atom[int(row["mode"]), atom, 0] == float(row["e_x"])
        assert by_atom[int(row["mode"]), atom, 1] == float(row["e_y"])
        assert (row["rattler"] == "1") == rattlers[atom]
    assert jamvib.Modes(method="dense").compute(frame).vectors_by_atom is None


TRICLINIC_SESSION = """
import sys
from lammps import lammps
import jamvib
lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
lmp.commands_string('''
units lj
dimension 2
atom_style sphere
region box prism 0 10 0 10 -0.5 0.5 1.5 0 0
create_box 1 box
create_atoms 1 random 20 4821 NULL
''')
try:
    jamvib.Frame.from_lammps(lmp)
except jamvib.InputError as error:
    print("InputError:", error, "|", error.file, error.line)
    sys.exit(0)
sys.exit("no error for a triclinic box")
"""


def test_from_lammps_refuses_a_triclinic_box(tmp_path):
    """The analyzer's frames are orthogonal boxes (the dump readers refuse tilted boxes too):
    a tilted LAMMPS box is a clear jamvib.InputError, not a frame with the wrong geometry."""
    if not os.environ.get("JAMVIB_LAMMPS_PYTHON"):
        pytest.skip("no LAMMPS Python module (JAMVIB_LAMMPS_PYTHON)")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([os.environ["PYTHONPATH"], os.environ["JAMVIB_LAMMPS_PYTHON"]])}
    script = tmp_path / "triclinic.py"
    script.write_text(TRICLINIC_SESSION)
    done = subprocess.run([sys.executable, str(script)], env=env, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "InputError: lammps: a triclinic box (xy = 1.5, xz = 0, yz = 0) is not supported" in done.stdout
    assert "| lammps 0" in done.stdout


def test_keyboard_interrupt_stops_a_long_solve(jammed_dump, cli, tmp_path):
    """SIGINT about 1 s into a lowest-mode solve of a 20000-disc packing (50 modes: about 10 s
    uninterrupted on 2 cores, Krylov-Schur restarts every few tenths of a second):
    Modes.compute raises KeyboardInterrupt within a few seconds, unfinished (no result kept),
    and the next solve in the same process equals the one before it and the CLI's."""
    import signal
    import time

    script = os.path.join(os.path.dirname(__file__), "interrupt_session.py")
    session = subprocess.Popen([sys.executable, script, jammed_dump, "20000", "50", str(tmp_path / "after.npz")],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        if session.stdout.readline().strip() != "solving":
            pytest.fail(f"the session did not start its solve: {session.communicate(timeout=30)[1]}")
        time.sleep(1.0)
        signalled = time.monotonic()
        session.send_signal(signal.SIGINT)
        stdout, stderr = session.communicate(timeout=30)
    finally:
        session.kill()
    assert session.returncode == 0, stderr
    report = json.loads(stdout.strip().splitlines()[-1])
    assert report["outcome"] == "interrupted" and not report["kept_result"], report
    assert report["stopped"] - signalled < 3.0, report["stopped"] - signalled
    ours = np.load(tmp_path / "after.npz")
    np.testing.assert_array_equal(ours["after"], ours["before"])
    cli("modes", jammed_dump, "-o", tmp_path / "m", "--method", "lowest", "--nev", "12")
    (step,) = {name.split(".")[1] for name in os.listdir(tmp_path) if name.endswith(".eigenvalues.csv")}
    eigen = np.array([float(r["lambda"]) for r in read_csv(tmp_path / f"m.{step}.eigenvalues.csv")])
    assert np.abs(ours["after"] - eigen).max() <= 1e-12 * float(ours["norm"])


@pytest.mark.parametrize("law", ["hooke", "hertz"])
def test_moduli_equal_moduli_cli(jammed, jammed_dump, cli, tmp_path, law):
    # The same library call as `jamvib moduli`: the table's row and every number bit for bit.
    cli("moduli", jammed_dump, "-o", tmp_path / "m.csv", "--law", law)
    (row,) = read_csv(tmp_path / "m.csv")
    moduli = jamvib.Moduli(law=law).compute(jammed)
    header = (tmp_path / "m.csv").read_text().splitlines()[0]
    assert moduli.row == (tmp_path / "m.csv").read_text().splitlines()[1] + "\n"
    assert moduli.status == row["status"] == "stable"
    assert moduli.tensor.shape == (3, 3) and header.count(",C") >= 27
    for i in range(3):
        for j in range(3):
            assert moduli.tensor[i, j] == float(row[f"C{i + 1}{j + 1}"])
            assert moduli.nonaffine[i, j] == float(row[f"C{i + 1}{j + 1}_nonaffine"])
    assert moduli.bulk == float(row["B"]) and moduli.shear == float(row["G"])
    assert moduli.moduli["affine"]["G_xy"] == float(row["G_xy_affine"])
    np.testing.assert_allclose(moduli.tensor, moduli.affine + moduli.nonaffine, rtol=0, atol=1e-15 * abs(moduli.tensor).max())
    assert max(moduli.relative_residuals) == float(row["residual"])
    summary = json.loads((tmp_path / "m.json").read_text())["frames"][0]
    assert moduli.diagnostics["relative_residuals"] == summary["relative_residuals"]


def test_moduli_of_a_floppy_or_walled_frame(jammed):
    # Shrunk by half, the discs touch nothing: no network, NaN constants with the reason.
    loose = jamvib.Frame(jammed.box, jammed.positions, 0.5 * jammed.radii, types=jammed.types, ids=jammed.ids)
    moduli = jamvib.Moduli().compute(loose)
    assert moduli.status == "no_network" and "no rigid network" in moduli.reason
    assert np.isnan(moduli.tensor).all() and np.isnan(moduli.shear)
    with pytest.raises(jamvib.UsageError, match="wall"):
        jamvib.Moduli(walls=["ylo"]).compute(jammed)
    with pytest.raises(jamvib.UsageError, match="misspelt|not a keyword|unknown|accepted"):
        jamvib.Moduli(kn_=2.0)
