"""Frame.from_lammps: a frame gathered from a live LAMMPS instance (the LAMMPS Python module,
`lammps.lammps`) through LAMMPS's library interface, as a dump of the same step would hold it."""
from ._jamvib import Frame, InputError


def _input_error(what):
    """An InputError as the library raises them ("file: what", attributes file and line), for
    the frame named "lammps"."""
    error = InputError(f"lammps: {what}")
    error.file, error.line = "lammps", 0
    return error


def _gathered(lmp, name, integer, count):
    import numpy as np  # here, so that `import jamvib` works where numpy is not installed

    values = lmp.gather_atoms(name, 0 if integer else 1, count)
    if values is None:
        raise _input_error(f"cannot gather per-atom '{name}' (atom_style sphere has x, radius, type, id)")
    return np.ctypeslib.as_array(values).copy()


def from_lammps(lmp, velocities=False):
    """The current configuration of a LAMMPS instance as a jamvib.Frame.

    lmp         a lammps.lammps instance (atom_style sphere: x, radius, type, id; atom ids
                consecutive 1..N with an atom map, as LAMMPS's gather_atoms needs)
    velocities  also gather v (kinetic energies in Contacts.summary)

    Every rank of the instance gets the whole frame (LAMMPS gathers on all ranks). An
    orthogonal box only: the analyzer's frames have no tilt (its dump readers refuse
    triclinic dumps alike), so a LAMMPS box with a nonzero tilt xy, xz or yz raises
    jamvib.InputError (a prism of zero tilt is the orthogonal box it is); boundary letters are "pp"
    for a periodic axis and "ff" otherwise (walls at the box bounds stay where LAMMPS has
    them). Positions are LAMMPS's own (wrapped at the last reneighbouring), the numbers a
    dump of this step writes."""
    boxlo, boxhi, xy, yz, xz, periodicity, _ = lmp.extract_box()
    if xy != 0.0 or yz != 0.0 or xz != 0.0:
        raise _input_error(f"a triclinic box (xy = {xy:g}, xz = {xz:g}, yz = {yz:g}) is not supported: jamvib's frames "
                           "are orthogonal boxes, as its dump readers read them")
    import numpy as np

    dimension = int(lmp.extract_setting("dimension"))
    atoms = int(lmp.get_natoms())
    ids = _gathered(lmp, "id", True, 1).astype(np.int64)
    types = _gathered(lmp, "type", True, 1)
    positions = _gathered(lmp, "x", False, 3).reshape(atoms, 3)[:, :dimension]
    radii = _gathered(lmp, "radius", False, 1)
    box = np.array([[boxlo[d], boxhi[d]] for d in range(dimension)])
    boundary = ["pp" if periodicity[d] else "ff" for d in range(dimension)]
    v = _gathered(lmp, "v", False, 3).reshape(atoms, 3)[:, :dimension] if velocities else None
    timestep = int(lmp.extract_global("ntimestep"))
    return Frame(box, positions, radii, types=types, ids=ids, boundary=boundary, timestep=timestep, velocities=v,
                 source="lammps")
