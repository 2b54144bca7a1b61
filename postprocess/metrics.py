"""Study metrics computed from run-folder data (numpy only).

The seed's outputs: kinetic energy (eq. S3), crevasse maps (bonds above sea
level with strain > 0.01, Figs. S2/S4), broken-bond percentage, surface
velocity over the last second (Fig. S3).
"""
from __future__ import annotations

import numpy as np

SECONDS_PER_DAY = 86400.0


def crevasse_bonds(position: np.ndarray, pairs: np.ndarray, strain: np.ndarray, sea_level: float,
                   threshold: float = 0.01, water: bool = True) -> np.ndarray:
    """Indices of bonds above sea level whose strain exceeds ``threshold`` (seed Fig. S2).

    A bond is above sea level when both of its particles are (with no water,
    every bond counts).
    """
    z = position[:, 2]
    above = (z[pairs[:, 0]] > sea_level) & (z[pairs[:, 1]] > sea_level) if water else np.ones(len(pairs), bool)
    return np.flatnonzero(above & (strain > threshold))


def surface_particles(position0: np.ndarray, diameter: float) -> np.ndarray:
    """Index of the topmost particle of every lattice column (initial positions)."""
    key = np.round(position0[:, :2] / (1e-3 * diameter)).astype(np.int64)
    order = np.lexsort((position0[:, 2], key[:, 1], key[:, 0]))
    k = key[order]
    last = np.ones(len(order), dtype=bool)
    last[:-1] = np.any(k[1:] != k[:-1], axis=1)
    return order[last]


def window_velocity(pos_a: np.ndarray, pos_b: np.ndarray, t_a: float, t_b: float) -> np.ndarray:
    """Mean velocity (m/s) between two frames: (x_b - x_a) / (t_b - t_a)."""
    if t_b <= t_a:
        raise ValueError(f"velocity window needs t_b > t_a (got {t_a} .. {t_b})")
    return (pos_b - pos_a) / (t_b - t_a)


def horizontal_speed_per_day(velocity: np.ndarray) -> np.ndarray:
    """(N,) horizontal speed |(v_x, v_y)| in m/day of (N, 3) velocities in m/s."""
    return np.linalg.norm(np.asarray(velocity)[:, :2], axis=1) * SECONDS_PER_DAY


def kinetic_energy_drop(time: np.ndarray, ke: np.ndarray, t_switch: float) -> float:
    """Peak kinetic energy up to the sample at ``t_switch`` over the kinetic energy of that sample (1).

    The run takes a sample in the step where fracture is switched on and
    records its time (manifest ``fracture_start_time``); this is the one
    definition of the settling ratio (seed section 2.1 and Fig. S1: "reduced
    by more than an order of magnitude"), shared by the run's settling check,
    the manifest and summary.json. NaN without a sample at or after t_switch.
    """
    time, ke = np.asarray(time, dtype=float), np.asarray(ke, dtype=float)
    at = np.flatnonzero(time >= t_switch - 1e-9 * max(abs(t_switch), 1.0))
    if len(at) == 0:
        return float("nan")
    k = int(at[0])
    peak = float(np.max(ke[: k + 1]))
    return peak / float(ke[k]) if ke[k] > 0 else float("inf")


def furthest_upstream_crevasse(position: np.ndarray, pairs: np.ndarray, bonds: np.ndarray,
                               front_x: float) -> float:
    """Along-flow distance (m) from the front to the furthest-upstream open crevasse bond (NaN: none)."""
    if len(bonds) == 0 or not np.isfinite(front_x):
        return float("nan")
    xm = 0.5 * (position[pairs[bonds, 0], 0] + position[pairs[bonds, 1], 0])
    return float(front_x - xm.min())


def crevasse_overlap(a: np.ndarray, b: np.ndarray, n_bonds: int) -> float:
    """Jaccard overlap |A & B| / |A | B| of two crevasse bond sets (1; 1.0 when both are empty)."""
    ma = np.zeros(n_bonds, bool)
    mb = np.zeros(n_bonds, bool)
    ma[a] = True
    mb[b] = True
    union = np.sum(ma | mb)
    return 1.0 if union == 0 else float(np.sum(ma & mb) / union)


def broken_by_distance(position0: np.ndarray, pairs: np.ndarray, broken: np.ndarray, front_x: float,
                       width: float, bin_width: float, max_distance: float) -> tuple[np.ndarray, np.ndarray]:
    """Broken bonds per metre of front in bins of along-flow distance from the front.

    A bond's distance is ``front_x - x_mid`` of its initial midpoint (m); bins [k w, (k+1) w) up to
    ``max_distance``. Dividing by the strip's along-front width makes strips of different widths
    comparable (a strip with symmetry sides is a section of a wider front).

    Returns
    -------
    centres : (K,) float, m from the front
    density : (K,) float, broken bonds per metre of front per bin
    """
    if width <= 0 or bin_width <= 0 or max_distance <= 0:
        raise ValueError("broken_by_distance: width, bin_width and max_distance must be > 0")
    edges = np.arange(0.0, max_distance + 0.5 * bin_width, bin_width)
    xm = 0.5 * (position0[pairs[:, 0], 0] + position0[pairs[:, 1], 0])
    dist = front_x - xm[np.asarray(broken, dtype=bool)]
    counts, _ = np.histogram(dist, bins=edges)
    return 0.5 * (edges[:-1] + edges[1:]), counts / width


def share_broken_near_front(position0: np.ndarray, pairs: np.ndarray, broken: np.ndarray, front_x: float,
                            distance: float) -> float:
    """Broken bonds among the bonds whose initial midpoint lies within ``distance`` (m) of the front (%).

    Unlike the share of all bonds, this does not fall when the domain is made longer upstream of
    where the ice breaks. NaN when no bond lies that close.
    """
    xm = 0.5 * (position0[pairs[:, 0], 0] + position0[pairs[:, 1], 0])
    near = (front_x - xm) <= distance
    return 100.0 * float(np.asarray(broken, bool)[near].mean()) if near.any() else float("nan")


def surface_velocity(rd, window: float = 1.0):
    """Mean velocity (m/s) of the surface particles over the last ``window`` s, between the frames nearest
    that window of an open run (:class:`postprocess.runfolder.RunData`); None with fewer than two frames.
    Returns index, velocity (k, 3), position (k, 3) at the end, window (s), t0, t1 (s)."""
    times = rd.frame_times()
    if len(times) < 2:
        return None
    t_end = times[-1]
    k0 = int(np.argmin(np.abs(times - (t_end - window))))
    if k0 == len(times) - 1:
        k0 = len(times) - 2
    a, b = rd.frame(k0), rd.frame(-1)
    idx = surface_particles(rd.position0, float(rd.attrs["particle_diameter"]))
    vel = window_velocity(a["position"][idx], b["position"][idx], a["time"], b["time"])
    return dict(index=idx, velocity=vel, position=b["position"][idx], window=float(b["time"] - a["time"]),
                t0=a["time"], t1=b["time"])


def bond_fitted_stress(position: np.ndarray, pairs: np.ndarray, strain: np.ndarray, young: float, poisson: float,
                       intact: np.ndarray | None = None) -> np.ndarray:
    """Stress of every particle (Pa, (N, 6): xx, yy, zz, yz, xz, xy; tension positive) from its bonds' forces.

    A bond's axial force is F = kn dL with dL = eps L0 (eps: the frame's bond strain), so its strain is the
    elongation along its direction n. Each particle's strain tensor E is the least-squares fit of its intact
    bonds' strains, eps_b = n_b . E . n_b (six unknowns; a bulk particle has 12 bonds, a top-surface particle
    9; a particle whose bonds span fewer than six independent directions, e.g. on an edge of the ice, gets
    NaN: its strain is not determined by its bonds), and the stress follows
    from the lattice's isotropic stiffness (``young`` E, ``poisson`` nu):
    sigma = lambda tr(E) I + 2 mu E, lambda = E nu / ((1 + nu)(1 - 2 nu)), mu = E / (2 (1 + nu)).
    Exact for a uniform strain; shear forces and moments of the beams are not used (the tensile bond
    strain is what HiDEM's and the seed's breakage rules test).
    """
    pos = np.asarray(position, dtype=float)
    pairs = np.asarray(pairs)
    eps = np.asarray(strain, dtype=float)
    if intact is not None:
        keep = np.asarray(intact, dtype=bool)
        pairs, eps = pairs[keep], eps[keep]
    v = pos[pairs[:, 1]] - pos[pairs[:, 0]]
    n = v / np.linalg.norm(v, axis=1)[:, None]
    m = np.column_stack([n[:, 0] ** 2, n[:, 1] ** 2, n[:, 2] ** 2, 2 * n[:, 1] * n[:, 2], 2 * n[:, 0] * n[:, 2],
                         2 * n[:, 0] * n[:, 1]])
    N = len(pos)
    A = np.zeros((N, 6, 6))
    rhs = np.zeros((N, 6))
    mm = np.einsum("bi,bj->bij", m, m)
    for end in (0, 1):
        np.add.at(A, pairs[:, end], mm)
        np.add.at(rhs, pairs[:, end], m * eps[:, None])
    w = np.linalg.eigvalsh(A)                                  # ascending, per particle
    ok = w[:, 0] > 1e-8 * np.maximum(w[:, -1], 1e-300)         # six independent bond directions
    A[~ok] = np.eye(6)
    e = np.linalg.solve(A, rhs[..., None])[..., 0]
    e[~ok] = np.nan
    nu = poisson
    lame = young * nu / ((1 + nu) * (1 - 2 * nu))
    mu = young / (2 * (1 + nu))
    tr = e[:, 0] + e[:, 1] + e[:, 2]
    sig = np.empty_like(e)
    sig[:, :3] = lame * tr[:, None] + 2 * mu * e[:, :3]
    sig[:, 3:] = 2 * mu * e[:, 3:]
    return sig


def horizontal_principal_stress(sigma: np.ndarray) -> np.ndarray:
    """(N,) the larger principal stress of the horizontal part (xx, yy, xy) of (N, 6) stresses (Pa)."""
    sxx, syy, sxy = sigma[:, 0], sigma[:, 1], sigma[:, 5]
    return 0.5 * (sxx + syy) + np.sqrt((0.5 * (sxx - syy)) ** 2 + sxy ** 2)


def largest_by_distance(distance: np.ndarray, value: np.ndarray, bin_width: float,
                        max_distance: float) -> tuple[np.ndarray, np.ndarray]:
    """Bins [k w, (k+1) w) of ``distance`` (m) up to ``max_distance``: (centres, largest ``value`` per bin; NaN
    in an empty bin)."""
    edges = np.arange(0.0, max_distance + 0.5 * bin_width, bin_width)
    k = np.floor(np.asarray(distance) / bin_width).astype(np.int64)
    out = np.full(len(edges) - 1, np.nan)
    ok = (k >= 0) & (k < len(out))
    np.fmax.at(out, k[ok], np.asarray(value, dtype=float)[ok])
    return 0.5 * (edges[:-1] + edges[1:]), out


def rule_load(frame: dict, pairs: np.ndarray, length0: np.ndarray, fracture) -> np.ndarray | None:
    """Every bond's load in the breakage rule (1): eps + w |theta_i - theta_j|, which breaks the bond at
    ``fracture.strain_threshold`` (seed eq. S2; HiDEM v2.1.1's wave2.f90 form with w = bending_weight x 1 m / L,
    ``fracture.rule = "hidem_v2"``), from a frame's bond strains and orientations; the rotation measure is
    ``fracture.rotation_measure`` (glacier_setup.physics.relative_rotation). None when the frame has no
    orientations (frames written before they were stored, a failed run's last-good frame)."""
    from glacier_setup import physics as ph

    if "orientation" not in frame:
        return None
    w = ph.bending_weights(fracture.rule, fracture.bending_weight, length0)
    rot = ph.relative_rotation(np.asarray(frame["orientation"], float), pairs, fracture.rotation_measure)
    return ph.breakage_load(np.asarray(frame["bond_strain"], float), rot,
                            fracture.bending_weight if w is None else w)
