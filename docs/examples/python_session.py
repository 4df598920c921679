"""A jamvib session in Python: read a dump, compute Z, Q6 and alpha, plot g(omega).

    PYTHONPATH=build/python python3 docs/examples/python_session.py packing.dump [dos.png]
"""
import sys

import matplotlib

matplotlib.use("Agg")  # a file, no window
import matplotlib.pyplot as plt
import numpy as np

import jamvib

dump = sys.argv[1]
figure_path = sys.argv[2] if len(sys.argv) > 2 else "dos.png"

frame = next(iter(jamvib.read_dump(dump)))  # text, .gz or binary dumps
print(f"{len(frame)} atoms, {frame.dimension}d, phi = {frame.packing_fraction:.4f}")

contacts = jamvib.Contacts().compute(frame)  # law="hooke", kn=1 by default
rigid = ~contacts.rattler_mask
print(f"<Z> = {contacts.coordination.mean():.4f}, rattlers: {contacts.rattler_mask.sum()}, "
      f"<Z> of the rigid network = {contacts.coordination[rigid].mean():.4f}")

order = jamvib.ContactOrder(degree=6).compute(frame)
print(f"Q6 = {order.Q:.4f}")

modes = jamvib.Modes(method="dense").compute(frame)
print(f"zero modes: {modes.zero_modes}, negative modes: {modes.negative_modes}, "
      f"alpha = {modes.alpha:.3f} +- {modes.alpha_error:.3f}")

centres = np.sqrt(modes.dos_edges[:-1] * modes.dos_edges[1:])
shown = modes.dos > 0
plt.loglog(centres[shown], modes.dos[shown], "o-")
plt.xlabel(r"$\omega$")
plt.ylabel(r"$g(\omega)$")
plt.title(rf"$\alpha = {modes.alpha:.2f} \pm {modes.alpha_error:.2f}$")
plt.savefig(figure_path, dpi=100)
print(f"wrote {figure_path}")
