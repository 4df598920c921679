"""Large tables for the `tables` benchmark of run.sh: a `jamvib modes` and a `jamvib
structure` table of ROWS frames of one compression-decompression cycle, under the header
of a table jamvib itself wrote (TEMPLATE: its first line is taken as it is, so the
benchmark follows the writers), every number written as jamvib writes it (%.17g, "nan").

The cycle is the main job's: φ from 0.80 up to 0.95 and back on a cosine profile in time,
jamming at φ_J ≈ 0.842 on compression and unjamming at φ_uJ ≈ 0.835 on decompression
(sigmoids of the rigid and contact fractions, with noise), α = α0 Δφ^ν with scatter on
the rigid frames of `modes` (a few without α), floppy frames with no degrees of freedom.
Seeded: the same ROWS give the same files.
"""
import numpy as np

PHI_J, PHI_UJ = 0.842, 0.835


def _cycle(rows, rng):
    t = np.arange(rows) / max(rows - 1, 1)
    phi = 0.80 + 0.075 * (1.0 - np.cos(2.0 * np.pi * t))
    densest = int(np.argmax(phi))
    compression = np.arange(rows) <= densest
    # Distinct, full-precision values, as a real cycle gives (no two frames alike).
    phi = phi + rng.normal(0.0, 1e-9, rows)
    phi[densest] = phi.max() + 1e-9
    dphi = phi - np.where(compression, PHI_J, PHI_UJ)
    steps = 36294 + 789 * np.arange(rows, dtype=np.int64)
    return steps, phi, compression, dphi


def _sigmoid(x, width):
    return 1.0 / (1.0 + np.exp(-x / width))


def _columns(kind, names, rows, rng):
    steps, phi, compression, dphi = _cycle(rows, rng)
    particles = 1000000
    noise = lambda scale: rng.normal(0.0, scale, rows)
    values = {"step": steps, "phi": phi}
    if kind == "modes":
        rigid = dphi > 0.0
        rattlers = np.where(rigid, (particles * (0.05 + 0.02 * rng.random(rows))).astype(np.int64), particles)
        dofs = 2 * (particles - rattlers)
        with_alpha = rigid & (rng.random(rows) > 0.02)
        positive = np.clip(dphi, 1e-12, None)
        alpha = 0.45 * positive ** 0.25 * (1.0 + noise(0.05))

        def windowed(value):
            return np.where(with_alpha, value, np.nan)

        values.update(
            particles=np.full(rows, particles), rattlers=rattlers, dofs=dofs,
            contacts=(particles * (1.0 + 1.5 * _sigmoid(dphi, 0.003))).astype(np.int64),
            method=np.where(rigid, "inertia", "none"), zero_modes=np.where(rigid, 2, 0),
            negative_modes=np.zeros(rows, np.int64), nonzero_modes=np.where(rigid, dofs - 2, 0),
            omega_lowest=np.where(rigid, 1e-3 * (1.0 + np.abs(noise(0.1))), np.nan),
            alpha=windowed(alpha), alpha_error=windowed(0.05 + 0.05 * rng.random(rows)),
            alpha_lower=windowed(np.full(rows, 0.01)), alpha_upper=windowed(np.full(rows, 0.1)),
            alpha_bins=np.where(with_alpha, 8, 0), alpha_modes=np.where(with_alpha, 4000, 0),
            alpha_down=windowed(alpha * (1.0 + noise(0.05))), alpha_down_error=windowed(0.06 + 0.05 * rng.random(rows)),
            alpha_up=windowed(alpha * (1.0 + noise(0.05))), alpha_up_error=windowed(0.04 + 0.05 * rng.random(rows)),
            max_relative_residual=np.where(rigid, 1e-12 * rng.random(rows), 0.0), orthogonality_loss=np.zeros(rows),
            complete=np.ones(rows, np.int64), seconds_assembly=5.0 + rng.random(rows),
            seconds_counts=np.where(rigid, 180.0 + 10 * rng.random(rows), 0.0), seconds_solve=np.zeros(rows))
    else:
        fraction = lambda width, floor: np.clip(floor + (1.0 - floor) * _sigmoid(dphi, width) + noise(0.002), 0.0, 1.0)
        rigid_l, rigid_s = fraction(0.002, 0.0), fraction(0.0025, 0.0)
        z = 4.0 * fraction(0.004, 0.2)
        pressure = np.clip(dphi, 0.0, None) * 0.1 + np.abs(noise(1e-8))
        energy = np.clip(dphi, 0.0, None) ** 2 * 1e-2 + np.abs(noise(1e-14))
        kinetic = energy * 1e-4 * rng.random(rows)
        phi_max = phi.max()
        values.update(
            time=0.02 * steps, phi_hat=np.where(compression, phi - phi_max, phi_max - phi),
            branch=np.where(compression, "compression", "decompression"),
            n_L=fraction(0.006, 0.5), n_S=fraction(0.006, 0.4), Z=z, Z_L=z * 1.1, Z_S=z * 0.9,
            rigid_L=rigid_l, rigid_S=rigid_s, Z_rigid=np.where(rigid_l > 0, z * 1.05, 0.0), Z_minus_Ziso=z - 4.0,
            Q6=0.4 + noise(0.01), Q6_LL=0.05 + noise(0.01), Q6_SS=0.15 + noise(0.01), Q6_LS=0.16 + noise(0.01),
            Q6_SL=0.19 + noise(0.01), contacts=(particles * z / 2).astype(np.int64), wall_contacts=np.zeros(rows, np.int64),
            pressure=pressure, pxx=pressure * (1.0 + noise(1e-3)), pyy=pressure * (1.0 + noise(1e-3)),
            pzz=pressure * (1.0 + noise(1e-3)), pxy=pressure * noise(1e-3), pxz=pressure * noise(1e-3),
            pyz=pressure * noise(1e-3), energy=energy, kinetic_energy=kinetic,
            ke_pe=np.where(energy > 0, kinetic / energy, np.nan))
    missing = [name for name in names if name not in values]
    if missing:
        raise SystemExit(f"tables.py: no model for the {kind} table's column(s) {', '.join(missing)}")
    return [values[name] for name in names]


def _text(column):
    """A column as jamvib writes it: integers as integers, doubles %.17g, NaN as "nan"."""
    if column.dtype.kind in "iu" or column.dtype.kind == "U":
        return column.astype(str)
    text = np.char.mod("%.17g", column)
    text[np.isnan(column)] = "nan"
    return text


def write(kind, template, output, rows):
    """Write OUTPUT: ROWS frames of a `jamvib KIND` table (modes or structure) under the
    header of TEMPLATE."""
    if kind not in ("modes", "structure"):
        raise SystemExit(f"tables.py: KIND is modes or structure, not '{kind}'")
    with open(template) as table:
        header = table.readline().rstrip("\n")
    rows = int(rows)
    rng = np.random.default_rng(20261218 + (kind == "modes"))
    columns = _columns(kind, header.split(","), rows, rng)
    chunk = 100000
    with open(output, "w") as out:
        out.write(header + "\n")
        for start in range(0, rows, chunk):
            parts = [_text(column[start:start + chunk]) for column in columns]
            out.write("\n".join(",".join(fields) for fields in zip(*parts)) + "\n")
