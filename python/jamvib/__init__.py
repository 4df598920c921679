"""jamvib: jamming, contact networks and vibrations of soft-disc packings, from Python.

Thin bindings over the analyzer library that the ``jamvib`` command line calls (same
readers, same kernels, same PETSc/SLEPc solves). Objects follow freud's convention:
construct with parameters, call ``.compute(...)``, read results as numpy properties.

>>> import jamvib
>>> frame = next(iter(jamvib.read_dump("packing.dump")))
>>> jamvib.Contacts().compute(frame).coordination
>>> jamvib.Modes(method="dense").compute(frame).alpha

See docs/python.md for every object.
"""
from ._jamvib import (  # noqa: F401
    __version__,
    CollectiveError,
    ContactOrder,
    Contacts,
    DumpReader,
    DynamicalMatrix,
    Error,
    Frame,
    InputError,
    Jamming,
    Moduli,
    Modes,
    Nonaffine,
    NumericalError,
    OptionError,
    OutputError,
    PetscError,
    StructureFactor,
    UsageError,
    read_dump,
)

from ._lammps import from_lammps as _from_lammps

Frame.from_lammps = staticmethod(_from_lammps)

__all__ = [
    "Frame", "read_dump", "DumpReader", "Contacts", "ContactOrder", "Nonaffine", "StructureFactor", "DynamicalMatrix", "Modes", "Moduli", "Jamming",
    "Error", "InputError", "UsageError", "OptionError", "NumericalError", "OutputError", "CollectiveError",
    "PetscError",
]
