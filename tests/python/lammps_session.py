"""A packing made in LAMMPS and analysed in memory (no dump read): run on 1 or 2 ranks
(mpiexec -n 2 python3 lammps_session.py OUT). Every rank gathers the frame
(Frame.from_lammps) and computes Z, Q6 and the modes (on the ranks' communicator); rank 0
saves them, with a dump of the same step for `jamvib structure` to compare with, in OUT."""
import sys

import numpy as np
from mpi4py import MPI
from lammps import lammps

import jamvib

out = sys.argv[1]
comm = MPI.COMM_WORLD
lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"], comm=comm)
lmp.commands_string("""
units lj
dimension 2
atom_style sphere
boundary p p p
region box block 0 14 0 14 -0.5 0.5
create_box 2 box
create_atoms 1 random 60 4821 NULL
create_atoms 2 random 60 9137 NULL
set type 1 diameter 2.0
set type 2 diameter 1.46
pair_style harmonic/cut
pair_coeff 1 1 0.5 2.0
pair_coeff 2 2 0.5 1.46
pair_coeff 1 2 0.5 1.73
fix flat all enforce2d
min_style fire
minimize 0 1e-10 2000 20000
""")
frame = jamvib.Frame.from_lammps(lmp)
lmp.command(f"write_dump all custom {out}/step.dump id type x y radius modify format float %.17g sort id")
contacts = jamvib.Contacts().compute(frame)
order = jamvib.ContactOrder().compute(frame)
modes = jamvib.Modes(method="dense").compute(frame, comm=comm)
if comm.rank == 0:
    np.savez(f"{out}/python.npz", ids=frame.ids, coordination=contacts.coordination, order=order.order,
             rattler=contacts.rattler_mask, eigenvalues=modes.eigenvalues, zero_modes=modes.zero_modes,
             alpha=modes.alpha, ranks=comm.size, timestep=frame.timestep, norm=modes.matrix_norm)
lmp.close()
