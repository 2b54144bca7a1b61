"""Validation experiments: small YADE scenes measured against closed-form physics.

Each experiment builds its scene through the production code path
(:class:`~yade_scripts.model.scene.Simulation` from a validated Config and a
Packing), measures something, and returns a JSON-able dict with the measured
values. The expectations (formulas) live in the tests and in
:mod:`yade_scripts.validation.report`, never in the numbers produced here.

Run one in its own process (one YADE scene per process)::

    python -m yade_scripts.validation.experiments calibration --params '{"lattice": "hcp"}'

The last line of stdout is the JSON result.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time

import numpy as np

from glacier_setup import physics as ph
from glacier_setup.config import load_config
from glacier_setup.lattice import LAYER_SPACING, fill_columns, periodic_block
from glacier_setup.packing import packing_from_positions

#: The experiments check static, elastic and slow-loading answers, which do not depend on the step
#: (the dt-halving check): they run at 0.5 x the critical step whatever run.dt_safety defaults to, with
#: no fast-settling shortcut and no settling check (each sets up its own loading).
STEP = ["run.dt=\"auto\"", "run.dt_safety=0.5", "settle.mode=physical", "run.settle_ratio=0"]

#: Overrides that switch off everything but the lattice (no gravity, water, drag, bed, breakage).
BARE = ["gravity.g=0", "water.enabled=false", "drag.air=0", "drag.water=0", "bed.kind=none",
        "fracture.enabled=false", "fracture.after_time=0", "damping.mode=newton", "damping.newton=0.0",
        "run.duration=1", "run.output_interval=1"]


def _load(overrides):
    """Defaults + the pinned step (STEP) + ``overrides``."""
    return load_config(None, STEP + list(overrides))


def config(*extra):
    return _load(BARE + list(extra))


def _sim(cfg, packing, **kw):
    from ..model.scene import Simulation

    return Simulation(cfg, packing, **kw)


def box_positions(lattice: str, d: float, L: float, W: float, H: float, z0: float = 0.0,
                  even_rows: bool = False) -> np.ndarray:
    """Lattice sites with spheres inside [0, L] x [0, W] x [z0, z0 + H].

    ``even_rows``: let the rows that start half a diameter later (hcp rows are
    staggered by d/2) also end half a diameter later, so that every row has
    the same length between its first and last site (uniform end loading).
    """
    R = 0.5 * d
    x1 = L - R + (0.5 * d if even_rows else 0.0)
    return fill_columns(lattice, d, R, x1, R, W - R, z0 + R,
                        lambda xy: (np.full(len(xy), z0 + R), np.full(len(xy), z0 + H - R + 1e-6 * d),
                                    np.ones(len(xy), bool)))


def _settle(sim, measure, rtol: float = 1e-4, window: int = 500, max_steps: int = 100000) -> int:
    """Step until ``measure()`` changes by less than rtol (relative) over ``window`` steps."""
    prev = measure()
    for k in range(window, max_steps + 1, window):
        sim.advance(window)
        cur = measure()
        if abs(cur - prev) <= rtol * max(abs(cur), 1e-300):
            return k
        prev = cur
    return max_steps


def _relax(sim, max_steps: int, tol: float = 1e-5, every: int = 50) -> int:
    """Step in blocks of ``every`` until YADE's unbalanced force ratio is below ``tol``; returns the steps taken."""
    utils = sim.utils
    for k in range(every, max_steps + 1, every):
        sim.advance(every)
        if utils.unbalancedForce() < tol:
            return k
    return max_steps


# --------------------------------------------------------------------------
# 1. elastic constants (calibration)
# --------------------------------------------------------------------------

def calibration(lattice: str = "hcp", d: float = 1.0, reps=(6, 4, 3), strain: float = 2e-5,
                beam_width: float | None = None, relax_tol: float = 1e-6, relax_max: int = 20000,
                porosity: float = 0.0) -> dict:
    """Uniaxial-stress moduli of the bulk lattice from a periodic cell.

    Three successive small normal strains (x, then y, then z) are applied
    through the cell's velocity gradient; after each, the cell relaxes under
    strong non-viscous damping (internal, non-affine relaxation included)
    and the Love-Weber stress is read. The stress increments give the 3x3
    normal block of the stiffness, inverted for E_x, E_y, E_z and Poisson's
    ratios (uniaxial stress).
    """
    extra = [f"particles.diameter={d}", f'particles.lattice="{lattice}"', "damping.newton=0.7",
             f"bonds.porosity={porosity}"]
    if beam_width is not None:
        extra.append(f"bonds.beam_width={beam_width}")
    cfg = config(*extra)
    pos, box = periodic_block(lattice, d, tuple(reps))
    pk = packing_from_positions(cfg, pos, boxsize=box)
    sim = _sim(cfg, pk, periodic_cell=box)
    from yade.minieigenHP import Matrix3

    O, utils = sim.O, sim.utils
    dt = sim.dt
    n_ramp = 100
    stresses = [np.array(utils.getStress()).reshape(3, 3)]
    strains = [np.zeros((3, 3))]
    relax_steps = []
    for axis in range(3):
        vg = np.zeros((3, 3))
        vg[axis, axis] = strain / (n_ramp * dt)
        O.cell.velGrad = Matrix3(*vg.ravel())
        sim.advance(n_ramp)
        O.cell.velGrad = Matrix3(*np.zeros(9))
        relax_steps.append(_relax(sim, relax_max, tol=relax_tol))
        F = np.array(O.cell.trsf).reshape(3, 3)
        strains.append(0.5 * (F + F.T) - np.eye(3))
        stresses.append(np.array(utils.getStress()).reshape(3, 3))
    C3 = np.zeros((3, 3))
    for axis in range(3):
        ds = stresses[axis + 1] - stresses[axis]
        de = strains[axis + 1] - strains[axis]
        C3[:, axis] = np.diag(ds) / de[axis, axis]
    C3 = 0.5 * (C3 + C3.T)
    mod = ph.moduli_from_normal_block(C3)
    aff = ph.affine_moduli(lattice, (beam_width or cfg.bonds.beam_width) ** 2)
    kn_over_d = sim.stiff.kn / d
    return dict(lattice=lattice, d=d, n_particles=pk.n_particles, strain=strain, young_target=cfg.ice.young,
                C3=C3.tolist(), relax_steps=relax_steps,
                E_x=mod["E_x"], E_y=mod["E_y"], E_z=mod["E_z"], nu_xy=mod["nu_xy"], nu_xz=mod["nu_xz"],
                nu_zx=mod["nu_zx"], E_x_affine=aff["E_x"] * kn_over_d, E_z_affine=aff["E_z"] * kn_over_d,
                shear_ratio=sim.stiff.shear_ratio, porosity=porosity,
                weak_fraction=float(pk.weak.mean()) if pk.n_bonds else 0.0)


def _linear_slope(x: np.ndarray, u: np.ndarray) -> float:
    A = np.column_stack([x, np.ones_like(x)])
    return float(np.linalg.lstsq(A, u, rcond=None)[0][0])


def uniaxial_block(lattice: str = "hcp", d: float = 1.0, size=(16, 8, 8), axis: int = 0,
                   strain: float = 1e-4, relax_tol: float = 1e-5, relax_max: int = 60000) -> dict:
    """A finite block pulled along ``axis`` by its two end layers (lateral faces free).

    The end layers are held along ``axis`` only (free laterally) and moved
    apart to the given strain, then the block relaxes. E_block = F / A over
    the gauge strain (slope of the displacement in the middle half), A = cell
    volume / cell length along the axis; Poisson's ratio from the lateral
    displacement slope. Surface particles have fewer bonds, so a finite block
    is softer than the bulk by a few percent.
    """
    cfg = config(f"particles.diameter={d}", f'particles.lattice="{lattice}"', "damping.newton=0.7")
    L, W, H = (np.asarray(size, dtype=float) * d)
    pos = box_positions(lattice, d, L, W, H, even_rows=(axis == 0 and lattice == "hcp"))
    pk = packing_from_positions(cfg, pos)
    sim = _sim(cfg, pk)
    c = pos[:, axis]
    h_axis = d if axis == 0 else (math.sqrt(3) / 2 * d if axis == 1 else LAYER_SPACING[lattice] * d)
    # end planes: along x the rows are staggered by d/2, so take the first site of every row
    grip = 0.75 * d if axis == 0 else 0.5 * h_axis
    lo_ids = np.flatnonzero(c < c.min() + grip)
    hi_ids = np.flatnonzero(c > c.max() - grip)
    dof = "xyz"[axis]
    sim.block(lo_ids, dof)
    sim.block(hi_ids, dof)
    length = c.max() - c.min() - (0.5 * d if axis == 0 and lattice == "hcp" else 0.0)
    n_ramp = 400
    v = np.zeros(3)
    v[axis] = strain * length / (n_ramp * sim.dt)
    sim.set_velocities(hi_ids, v)
    sim.advance(n_ramp)
    sim.set_velocities(hi_ids, np.zeros(3))
    direction = np.zeros(3)
    direction[axis] = 1.0
    # the bonds pull the held end towards the block: reaction along +axis
    steps = _settle(sim, lambda: sim.sum_force(lo_ids, tuple(direction)), rtol=relax_tol, max_steps=relax_max)
    force = sim.sum_force(lo_ids, tuple(direction))
    p = sim.state.get()["pos"]
    u = p - pos
    mid = (c > c.min() + 0.25 * length) & (c < c.max() - 0.25 * length)
    eps_axial = _linear_slope(pos[mid, axis], u[mid, axis])
    lat = [a for a in range(3) if a != axis]
    eps_lat = [_linear_slope(pos[mid, a], u[mid, a]) for a in lat]
    spacing = {0: d, 1: math.sqrt(3) / 2 * d, 2: LAYER_SPACING[lattice] * d}
    n_planes = len(np.unique(np.round(c / (0.25 * spacing[axis]))))  # planes along the axis (rows/layers)
    cell_len = (length + spacing[axis]) if axis != 0 else (length + d)
    area = pk.n_particles * (d ** 3 / math.sqrt(2)) / cell_len
    sigma = force / area
    return dict(lattice=lattice, d=d, size=list(size), axis=axis, n_particles=pk.n_particles,
                strain_gauge=eps_axial, force=force, area=area, stress=sigma, E_block=sigma / eps_axial,
                poisson=[-e / eps_axial for e in eps_lat], lateral_axes=lat, relax_steps=steps,
                young_target=cfg.ice.young, n_planes=n_planes)


def wave(d: float = 1.0, length: int = 120, section: int = 4, v0: float = 0.01) -> dict:
    """A velocity step at one end of a slender free bar; arrival times along it.

    The end layer moves at v0 from t = 0; a gauge's arrival time is the first
    time the mean x-velocity of its slice reaches v0/2. The front speed is the
    slope of gauge position against arrival time (least squares over gauges
    between 20 % and 70 % of the length, before the reflection returns).
    """
    cfg = config(f"particles.diameter={d}", "damping.mode=contact")
    L = length * d
    pos = box_positions("hcp", d, L, section * d, section * d)
    pk = packing_from_positions(cfg, pos)
    sim = _sim(cfg, pk)
    x = pos[:, 0]
    end = np.flatnonzero(x < x.min() + 0.5 * d)
    sim.block(end, "x")
    sim.set_velocities(end, (v0, 0, 0))
    gx = np.linspace(x.min() + 0.2 * L, x.min() + 0.7 * L, 6)
    slices = [np.flatnonzero(np.abs(x - g) < 0.6 * d) for g in gx]
    arrival = [np.nan] * len(gx)
    t_max = 1.2 * L / math.sqrt(cfg.ice.young / cfg.ice.density)
    while sim.time < t_max and any(np.isnan(arrival)):
        sim.advance()
        vel = sim.state.get()["vel"][:, 0]
        for k, idx in enumerate(slices):
            if np.isnan(arrival[k]) and vel[idx].mean() >= 0.5 * v0:
                arrival[k] = sim.time
    arr = np.array(arrival)
    ok = np.isfinite(arr)
    speed = _linear_slope(arr[ok], gx[ok]) if ok.sum() >= 2 else float("nan")
    return dict(d=d, length=length, section=section, n_particles=pk.n_particles, gauges=gx.tolist(),
                arrival=arr.tolist(), speed=speed, young=cfg.ice.young, density=cfg.ice.density, dt=sim.dt)


def reflection(end: str = "dashpot", d: float = 1.0, length: int = 100, section: int = 4, pulse: float = 16.0,
               v0: float = 0.01, engines: str = "compiled") -> dict:
    """A velocity pulse in a slender bar reflected by its upstream end: ``end`` = "held", "free" or "dashpot".

    The downstream end layer (the last particle of every row) is driven along
    -x with v(t) = -v0 sin^2(pi t / T) for t < T, then held, with c T =
    ``pulse`` x d (c = sqrt(E / rho)); the pulse runs upstream to the end
    under test: its face particles held along x (``boundary.upstream =
    "held"``, upstream_dofs "x"), free, or with the Lysmer-Kuhlemeyer dashpots
    (``boundary.upstream = "dashpot"``). A gauge slice at mid-length records
    its mean x-velocity; the incident peak is the extremum before the
    reflection can arrive, the reflected one the extremum after it (signed):
    R = v_reflected / v_incident.
    """
    if end not in ("held", "free", "dashpot"):
        raise ValueError(f"end must be 'held', 'free' or 'dashpot', not {end!r}")
    from glacier_setup.packing import upstream_face

    sets = [f"particles.diameter={d}", "damping.mode=contact", f"model.engines={engines}"]
    if end == "dashpot":
        sets += ["boundary.upstream=dashpot"]
    else:
        sets += ["boundary.upstream=held", "boundary.upstream_dofs=x"]
    cfg = config(*sets)
    L = length * d
    pos = box_positions("hcp", d, L, section * d, section * d, even_rows=True)
    face = upstream_face(pos, "hcp", d)
    held = np.zeros(len(pos), bool)
    if end == "held":
        held[face] = True
    pk = packing_from_positions(cfg, pos, fixed=held)
    sim = _sim(cfg, pk)
    x = pos[:, 0]
    mirrored = pos * np.array([-1.0, 1.0, 1.0])
    drive = upstream_face(mirrored, "hcp", d)
    sim.block(drive, "x")
    c = math.sqrt(cfg.ice.young / cfg.ice.density)
    T = pulse * d / c
    gauge = x.min() + 0.5 * (x.max() - x.min())
    idx = np.flatnonzero(np.abs(x - gauge) < 0.6 * d)
    travel = (x.max() - gauge) / c                  # the drive to the gauge
    back = (x.max() - gauge + 2.0 * (gauge - x.min())) / c   # the drive to the face and back to the gauge
    t_split = 0.5 * (travel + back) + 0.5 * T       # after the incident pulse has passed, before the reflection
    t_end = back + 2.0 * T
    times, vel = [], []
    while sim.time < t_end:
        t = sim.time
        v = -v0 * math.sin(math.pi * t / T) ** 2 if t < T else 0.0
        sim.set_velocities(drive, (v, 0.0, 0.0))
        sim.advance()
        times.append(sim.time)
        vel.append(float(sim.state.get()["vel"][idx, 0].mean()))
    times, vel = np.array(times), np.array(vel)
    first, second = times < t_split, times >= t_split
    k1 = int(np.argmax(np.abs(vel[first])))
    k2 = int(np.argmax(np.abs(vel[second])))
    v_inc, v_ref = float(vel[first][k1]), float(vel[second][k2])
    boundary = sim.term["boundary"]
    return dict(end=end, d=d, length=length, section=section, n_particles=pk.n_particles, n_face=len(face),
                pulse=pulse, v0=v0, incident=v_inc, reflected=v_ref, ratio=v_ref / v_inc,
                t_incident=float(times[first][k1]), t_reflected=float(times[second][k2]),
                t_split=t_split, young=cfg.ice.young, density=cfg.ice.density, dt=sim.dt,
                engines="compiled" if sim.compiled else "python", coefficients=boundary.coef.tolist(),
                dissipated=sim.dissipated.get("boundary", 0.0))


def floating(d: float = 4.0, footprint: int = 12, layers: int = 6, offset: float = 1.0, periods: float = 2.0,
             settle_drag: float = 4.0e3, settle_time: float = 15.0) -> dict:
    """A free, wide block in water: heave period (no drag) and equilibrium freeboard (with drag).

    Heave: the block starts ``offset`` m above its hydrostatic equilibrium and
    oscillates freely (no drag, no damping); the period is the mean spacing
    of the maxima and minima of the centre of mass (times 2). Freeboard: the
    same block, started at equilibrium + offset, settles under water drag; the
    freeboard is the height of the top cells' upper face above sea level. A
    footprint much wider than the height keeps the block from rocking.
    """
    out = dict(d=d, footprint=footprint, layers=layers)
    h = LAYER_SPACING["hcp"] * d
    defaults = _load([])
    rho_i, rho_w = defaults.ice.density, defaults.water.density
    fb = 1 - rho_i / rho_w
    H_eff = layers * h
    W = footprint * d
    # bottom layer centre such that the top of the top cells stands fb H_eff + offset above sea level
    z_bottom_centre = fb * H_eff + offset - H_eff + 0.5 * h
    pos = box_positions("hcp", d, W, W, (layers - 1) * h + d, z_bottom_centre - 0.5 * d)
    n_layers = len(np.unique(np.round(pos[:, 2] / (0.25 * h))))
    if n_layers != layers:
        raise RuntimeError(f"floating block has {n_layers} layers, expected {layers}")
    for phase in ("heave", "settle"):
        drag = 0.0 if phase == "heave" else settle_drag
        cfg = _load([f"particles.diameter={d}", "bed.kind=none", "fracture.enabled=false",
                     "fracture.after_time=0", "drag.air=0", f"drag.water={drag}",
                     "damping.mode=contact", "water.sea_level=0", "run.duration=1",
                     "run.output_interval=1"])
        pk = packing_from_positions(cfg, pos)
        sim = _sim(cfg, pk)
        if phase == "heave":
            T = 2 * math.pi * math.sqrt(rho_i * H_eff / (rho_w * cfg.gravity.g))
            zs, ts = [], []
            while sim.time < periods * T:
                sim.advance(5)
                zs.append(sim.state.get()["pos"][:, 2].mean())
                ts.append(sim.time)
            zs, ts = np.array(zs), np.array(ts)
            ext = [k for k in range(1, len(zs) - 1) if (zs[k] - zs[k - 1]) * (zs[k + 1] - zs[k]) < 0]
            period = 2 * float(np.mean(np.diff(ts[ext]))) if len(ext) >= 2 else float("nan")
            out.update(heave_period=period, heave_period_expected=T, heave_extrema=len(ext),
                       heave_amplitude=float(zs.max() - zs.min()) / 2, H_eff=H_eff, n_layers=n_layers,
                       n_particles=pk.n_particles)
        else:
            sim.advance(max(1, int(math.ceil((settle_time - sim.time) / sim.dt))))
            p = sim.state.get()["pos"]
            top = p[:, 2].max() + 0.5 * h
            drift = float(np.abs(p[:, :2].mean(axis=0) - pos[:, :2].mean(axis=0)).max())
            out.update(freeboard=float(top - cfg.water.sea_level), freeboard_expected=fb * H_eff,
                       freeboard_fraction=float(top - cfg.water.sea_level) / H_eff, freeboard_fraction_expected=fb,
                       layer_spacing=h, horizontal_drift=drift, settle_time=settle_time,
                       residual_speed=float(np.abs(sim.state.get()["vel"]).max()))
    return out


def cantilever(d: float = 1.0, span: int = 48, width: int = 4, depth: int = 6, load: float = 2.0e5,
               dt_factor: float = 1.0, rtol: float = 2e-5, max_steps: int = 400000,
               periodic_width: bool = False) -> dict:
    """A slender cantilever (span/depth >= 8) clamped at x = 0 with a tip load P (downwards).

    Clamp: the first two columns of particles fixed. The load is spread over
    the last column (permanent forces). ``periodic_width``: the beam is
    periodic across y (a plate strip of infinite width, plane strain, no side
    faces); ``width`` then counts lattice periods (sqrt 3 d each) and ``load``
    is per that width. The static deflection is reached by dynamic relaxation: a
    linear drag on every particle critically damps the first bending mode
    (omega_1 = 3.516 sqrt(E I / (rho A L^4))) without changing the static
    answer. The tip deflection is the mean vertical displacement of the last
    column.
    """
    h = LAYER_SPACING["hcp"] * d
    L, Hh = span * d, depth * h + (d - h)
    cfg0 = config(f"particles.diameter={d}")
    if periodic_width:
        Wy = width * math.sqrt(3) * d
        margin = 4 * d
        box = np.array([L + 2 * margin, Wy, Hh + 2 * margin])
        R = 0.5 * d
        pos = fill_columns("hcp", d, margin + R, margin + L - R, 0.25 * d, Wy - 1e-6 * d, margin + R,
                           lambda xy: (np.full(len(xy), margin + R), np.full(len(xy), margin + Hh - R + 1e-6 * d),
                                       np.ones(len(xy), bool)))
    else:
        box = None
        pos = box_positions("hcp", d, L, width * math.sqrt(3) / 2 * d + d, Hh)
    x = pos[:, 0]
    n_layers = len(np.unique(np.round(pos[:, 2] / (0.25 * h))))
    depth_eff = n_layers * h
    width_eff = len(pos) * d ** 3 / math.sqrt(2) / (depth_eff * (x.max() - x.min() + d))
    I = width_eff * depth_eff ** 3 / 12
    A = width_eff * depth_eff
    omega1 = 3.516 * math.sqrt(cfg0.ice.young * I / (cfg0.ice.density * A * L ** 4))
    m = ph.particle_mass(cfg0.ice.density, d)
    air = 2.0 * omega1 * m / d ** 2  # per particle C = air d^2 = 2 m omega_1 (critical for mode 1)
    # the step through the config (not a later set_dt): the phase switch re-applies the run's step
    cfg = config(f"particles.diameter={d}", "damping.mode=contact", f"drag.air={air}",
                 f"run.dt_safety={0.5 * dt_factor}")
    fixed = x < x.min() + 1.5 * d
    pk = packing_from_positions(cfg, pos, fixed=fixed, boxsize=box)
    sim = _sim(cfg, pk, periodic_cell=box)
    tip = np.flatnonzero(x > x.max() - 0.5 * d)
    sim.set_loads(tip, np.tile([0.0, 0.0, -load / len(tip)], (len(tip), 1)))
    deflect = lambda: -float((sim.state.get()["pos"][tip, 2] - pos[tip, 2]).mean())  # noqa: E731
    steps = _settle(sim, deflect, rtol=rtol, window=max(200, int(0.25 * 2 * math.pi / omega1 / sim.dt)),
                    max_steps=max_steps)
    deflection = deflect()
    x_clamp = 0.5 * (x[fixed].max() + x[~fixed].min())
    span_len = float(x[tip].mean() - x_clamp)
    return dict(d=d, span=span, width=width, depth=depth, n_particles=pk.n_particles, load=load,
                deflection=deflection, span_length=span_len, depth_eff=depth_eff, width_eff=width_eff,
                n_layers=n_layers, relax_steps=steps, dt=sim.dt, young=cfg.ice.young, omega1=omega1,
                periodic_width=periodic_width)


def tension(d: float = 1.0, size=(20, 6, 6), strain_rate: float = 6e-4, after_time: float = 0.0,
            duration: float | None = None, lattice: str = "hcp") -> dict:
    """A block pulled along x at a constant strain rate until it fails.

    End layers held along x only; the far end moves. Records the reaction
    force, the number of broken bonds and the first-break time. Viscous pair
    damping (ratio 0.5) keeps the loading quasi-static.
    """
    cfg = _load([f"particles.diameter={d}", f'particles.lattice="{lattice}"', "gravity.g=0",
                 "water.enabled=false", "drag.air=0", "bed.kind=none", "fracture.enabled=true",
                 f"fracture.after_time={after_time}", "damping.mode=viscous", "damping.pair_ratio=0.5",
                 "fracture.check_interval=1", "run.duration=100", "run.output_interval=1"])
    L, W, H = (np.asarray(size, dtype=float) * d)
    pos = box_positions(lattice, d, L, W, H, even_rows=lattice == "hcp")
    pk = packing_from_positions(cfg, pos)
    sim = _sim(cfg, pk)
    x = pos[:, 0]
    lo = np.flatnonzero(x < x.min() + 0.75 * d)  # first site of every (staggered) row
    hi = np.flatnonzero(x > x.max() - 0.75 * d)
    sim.block(lo, "x")
    sim.block(hi, "x")
    length = x.max() - x.min() - (0.5 * d if lattice == "hcp" else 0.0)  # grip-to-grip length of every row
    v = strain_rate * length
    sim.set_velocities(hi, (v, 0, 0))
    eps_c = cfg.fracture.strain_threshold
    area = pk.n_particles * (d ** 3 / math.sqrt(2)) / (length + d)
    t_end = duration if duration is not None else 3.0 * eps_c / strain_rate + after_time
    forces, times, broken = [], [], []
    first_break = None
    while sim.time < t_end:   # the phase engine enables fracture at after_time
        sim.advance()
        nb = int(sim.broken.sum())
        if nb and first_break is None:
            first_break = sim.time
        if sim.iter % 5 == 0:
            forces.append(sim.sum_force(lo))
            times.append(sim.time)
            broken.append(nb)
        if nb > 0.02 * pk.n_bonds and sim.time > (first_break or 0) + 0.2 * eps_c / strain_rate:
            break
    sim.reconcile_bonds()
    forces = np.array(forces)
    k = int(np.argmax(forces))
    return dict(d=d, size=list(size), n_particles=pk.n_particles, n_bonds=pk.n_bonds, area=area,
                peak_force=float(forces[k]), peak_stress=float(forces[k] / area), peak_time=float(times[k]),
                peak_strain=float(times[k] * strain_rate), first_break_time=first_break,
                broken_at_end=int(sim.broken.sum()), after_time=after_time, strain_rate=strain_rate,
                young=cfg.ice.young, eps_c=eps_c,
                broken_before_after_time=int(np.sum(sim.broken_time < after_time - 1e-12)))


def tension_periodic(lattice: str = "hcp", d: float = 1.0, reps=(8, 4, 3), strain_rate: float = 0.02,
                     nu_lateral=None, porosity: float = 0.0) -> dict:
    """Uniaxial tension of the bulk lattice (periodic cell) until the first bonds break.

    The cell is stretched along x at ``strain_rate`` (1/s) while its lateral
    sizes shrink at -nu strain_rate (nu: the lattice's Poisson ratios from the
    calibration, passed in ``nu_lateral`` or measured here first), which keeps
    the lateral stresses ~0 (reported). Breakage is YADE's exact tension rule
    (no rotations in a uniform strain). Returns the peak sigma_xx, the strain
    at the first break and the residual lateral stress.
    """
    if nu_lateral is None:
        cal = calibration(lattice, d, reps=reps, porosity=porosity)
        nu_lateral = (cal["nu_xy"], cal["nu_xz"])
    cfg = config(f"particles.diameter={d}", f'particles.lattice="{lattice}"', "fracture.enabled=true",
                 "damping.mode=newton", "damping.newton=0.2", f"bonds.porosity={porosity}")
    pos, box = periodic_block(lattice, d, tuple(reps))
    pk = packing_from_positions(cfg, pos, boxsize=box)
    sim = _sim(cfg, pk, periodic_cell=box)
    from yade.minieigenHP import Matrix3

    O, utils = sim.O, sim.utils
    sim.enable_fracture()
    vg = np.diag([strain_rate, -nu_lateral[0] * strain_rate, -nu_lateral[1] * strain_rate])
    O.cell.velGrad = Matrix3(*vg.ravel())
    eps_c = cfg.fracture.strain_threshold
    sig, eps, lat = [], [], []
    first_break = None
    n0 = pk.n_bonds
    while True:
        sim.advance()
        if sim.iter % 10 == 0:
            S = np.array(utils.getStress()).reshape(3, 3)
            F = np.array(O.cell.trsf).reshape(3, 3)
            sig.append(S[0, 0])
            eps.append(F[0, 0] - 1.0)
            lat.append(max(abs(S[1, 1]), abs(S[2, 2])))
            nb = n0 - sim.count_bonds()
            if nb and first_break is None:
                first_break = eps[-1]
            if eps[-1] > 4.0 * eps_c or (first_break is not None and eps[-1] > first_break * 1.2):
                break
    sig = np.array(sig)
    k = int(np.argmax(sig))
    return dict(lattice=lattice, d=d, n_particles=pk.n_particles, n_bonds=n0, peak_stress=float(sig[k]),
                strain_at_peak=float(eps[k]), first_break_strain=first_break, lateral_stress_at_peak=float(lat[k]),
                young=cfg.ice.young, eps_c=eps_c, strain_rate=strain_rate, nu_lateral=list(nu_lateral),
                broken_at_end=int(n0 - sim.count_bonds()))


def energy(d: float = 1.0, span: int = 24, width: int = 4, depth: int = 4, mode: str = "none",
           steps: int = 4000, ratio: float = 0.05, newton: float = 0.2) -> dict:
    """Energy budget of a cantilever sagging under gravity from rest.

    ``mode`` "none": only conservative forces (gravity, bonds); "viscous": the
    seed's pair damping (its dissipation counted by the Python update);
    "newton": YADE's non-viscous damping (YADE's nonviscDamp energy).
    Returns the gravity work W_g, kinetic energy (translation + rotation),
    elastic energy of the bonds and the dissipated energy.
    """
    damping = {"none": "contact", "viscous": "viscous", "newton": "newton"}[mode]
    cfg = _load([f"particles.diameter={d}", "water.enabled=false", "drag.air=0", "bed.kind=none",
                 "fracture.enabled=false", "fracture.after_time=0", f"damping.mode={damping}",
                 f"damping.pair_ratio={ratio}", f"damping.newton={newton}", "run.duration=1",
                 "run.output_interval=1"])
    h = LAYER_SPACING["hcp"] * d
    pos = box_positions("hcp", d, span * d, width * math.sqrt(3) / 2 * d + d, depth * h + (d - h))
    x = pos[:, 0]
    pk = packing_from_positions(cfg, pos, fixed=x < x.min() + 1.5 * d)
    sim = _sim(cfg, pk, track_energy=True)
    z0 = sim.state.get()["pos"][:, 2].copy()
    O = sim.O
    e_start = dict(O.energy.items())
    sim.advance(steps)
    s = sim.state.get()
    free = ~pk.sets["fixed"]
    w_grav = float(pk.mass * cfg.gravity.g * np.sum(z0[free] - s["pos"][free, 2]))
    v, w = s["vel"], s["angvel"]
    kin = 0.5 * pk.mass * float(np.einsum("ij,ij->", v, v)) + 0.5 * sim.inertia * float(np.einsum("ij,ij->", w, w))
    elastic = float(sim.law_coh.elasticEnergy())
    yade_e = {k: float(v) for k, v in O.energy.items()}
    dissipated = sim.dissipated["viscous"] + yade_e.get("nonviscDamp", 0.0) - e_start.get("nonviscDamp", 0.0)
    return dict(mode=mode, steps=steps, n_particles=pk.n_particles, gravity_work=w_grav, kinetic=kin,
                elastic=elastic, dissipated=dissipated, yade_energies=yade_e, dt=sim.dt)


def hertz(d: float = 1.0, speed: float = 0.01, max_overlap: float = 0.01, restitution: float = 1.0) -> dict:
    """Two unbonded spheres: quasi-static pressing (F vs overlap) and a free collision."""
    out = dict(d=d)
    cfg = config(f"particles.diameter={d}", f"contact.restitution={restitution}", "damping.mode=contact")
    gap = 0.02 * d  # beyond the 1 % bonding distance: no bond
    pos = np.array([[0.0, 0.0, 0.0], [d + gap, 0.0, 0.0]])
    pk = packing_from_positions(cfg, pos, bonds=np.zeros((0, 2), np.int64))
    sim = _sim(cfg, pk)
    sim.block([0], "xyzXYZ")
    sim.block([1], "xyzXYZ")
    sim.set_velocities([1], (-speed, 0, 0))
    deltas, forces = [], []
    while True:
        p = sim.state.get()["pos"]
        delta = d - (p[1, 0] - p[0, 0])  # overlap at which this step evaluates the contact force
        sim.advance()
        if delta > 0:
            deltas.append(delta)
            forces.append(-sim.sum_force([0]))
        if delta > max_overlap * d:
            break
    out.update(overlap=deltas, force=forces, young=cfg.contact.young, poisson=cfg.contact.poisson, R=0.5 * d)
    return out


def hidem_pair(scale: float = 2.0, bonded: bool = False, r_start: float = 1.17, r_end: float = 1.115,
               steps: int = 400, damping: bool = False, engines: str = "compiled") -> dict:
    """Two particles of HiDEM's contact law (contact.law = "hidem_v2"), Scale ``scale`` m, pressed together.

    Particle 1 is driven at constant speed along x from the centre distance
    r_start s to r_end s in ``steps`` steps (particle 0 held); after each step
    the force on particle 0 along x (N, positive: pushed away from 1) and the
    distance r (m) at which the step evaluated it are recorded. ``bonded``: the
    pair is a bond of the lattice (bonded at r = 2^(1/6) s), which then carries
    the beam's axial force too. ``damping``: the pair damping is on (HiDEM
    damps a pair closer than LNN, a bond twice).
    """
    over = [f"particles.diameter={scale}", "particles.size_convention=hidem_scale", "particles.lattice=fcc",
            "contact.law=hidem_v2", "ice.modulus_of=beam", f"model.engines={engines}",
            "damping.mode=" + ("viscous" if damping else "contact"), "damping.interval=1", "damping.pairs_interval=1"]
    cfg = config(*over)
    d = cfg.sphere_diameter
    r0 = (d if bonded else r_start * scale)
    pos = np.array([[0.0, 0.0, 0.0], [r0, 0.0, 0.0]])
    pk = packing_from_positions(cfg, pos, bonds=np.array([[0, 1]]) if bonded else np.zeros((0, 2), np.int64))
    sim = _sim(cfg, pk)
    sim.block([0], "xyzXYZ")
    sim.block([1], "xyzXYZ")
    if bonded:   # start at r_start s, away from the bond's rest length (the bond keeps its rest length d)
        sim.O.bodies[1].state.pos = sim.Vector3(r_start * scale, 0.0, 0.0)
        sim.state.invalidate()
    speed = (r_start - r_end) * scale / (steps * sim.dt)
    sim.set_velocities([1], (-speed, 0, 0))
    rs, fs = [], []
    for _ in range(steps):
        p = sim.state.get()["pos"]
        r = float(p[1, 0] - p[0, 0])
        sim.advance()
        rs.append(r)
        fs.append(-sim.sum_force([0]))
    st = sim.stiff
    return dict(scale=scale, bonded=bonded, r=rs, force=fs, young=cfg.ice.young, kn=st.kn, d=d, speed=speed,
                attraction_force=cfg.contact.attraction_force, attraction_distance=cfg.contact.attraction_distance,
                c_pair=sim.damping.c_pair, engines=sim.engines_kind, dt=sim.dt)


def collision(d: float = 1.0, restitution: float = 0.5, impact_speed: float = 0.1) -> dict:
    """A free sphere hits a fixed one head on: rebound speed over impact speed."""
    cfg = config(f"particles.diameter={d}", f"contact.restitution={restitution}", "damping.mode=contact")
    pos = np.array([[0.0, 0.0, 0.0], [d + 0.02 * d, 0.0, 0.0]])
    pk = packing_from_positions(cfg, pos, bonds=np.zeros((0, 2), np.int64))
    sim = _sim(cfg, pk)
    sim.block([0], "xyzXYZ")
    sim.set_velocities([1], (-impact_speed, 0, 0))
    touched = False
    while sim.time < 100 * d / impact_speed:
        sim.advance()
        p = sim.state.get()["pos"]
        gap = p[1, 0] - p[0, 0] - d
        if gap < 0:
            touched = True
        elif touched and gap > 0.001 * d:
            break
    v_after = float(sim.state.get()["vel"][1, 0])
    return dict(d=d, restitution=restitution, impact_speed=impact_speed, rebound_speed=v_after,
                measured_restitution=v_after / impact_speed)


def drag_decay(d: float = 2.0, v0: float = 1.0, depth: float = 20.0) -> dict:
    """A free particle deep in water (no gravity) slows by drag: v(t) against exp(-C t/m)."""
    cfg = _load([f"particles.diameter={d}", "gravity.g=0", "bed.kind=none", "water.enabled=true",
                 "water.sea_level=0", "fracture.enabled=false", "fracture.after_time=0",
                 "damping.mode=contact", "run.duration=1", "run.output_interval=1"])
    pk = packing_from_positions(cfg, np.array([[0.0, 0.0, -depth]]), bonds=np.zeros((0, 2), np.int64))
    sim = _sim(cfg, pk)
    sim.set_velocities([0], (v0, 0, 0))
    C = cfg.drag.water * d * d
    tau = pk.mass / C
    ts, vs = [], []
    while sim.time < 2 * tau:
        sim.advance()
        ts.append(sim.time)
        vs.append(float(sim.state.get()["vel"][0, 0]))
    ts, vs = np.array(ts), np.array(vs)
    rate = -_linear_slope(ts, np.log(vs))
    return dict(d=d, mass=pk.mass, coefficient=C, rate=rate, rate_expected=C / pk.mass, dt=sim.dt,
                v_end=float(vs[-1]), t_end=float(ts[-1]))


def buoyancy_rise(d: float = 2.0, depth: float = 20.0, duration: float = 0.5) -> dict:
    """A particle released at rest deep in water (no drag) rises with g (rho_w/rho_i - 1)."""
    cfg = _load([f"particles.diameter={d}", "bed.kind=none", "water.enabled=true", "drag.water=0",
                 "drag.air=0", "water.sea_level=0", "fracture.enabled=false", "fracture.after_time=0",
                 "damping.mode=contact", "run.duration=1", "run.output_interval=1"])
    pk = packing_from_positions(cfg, np.array([[0.0, 0.0, -depth]]), bonds=np.zeros((0, 2), np.int64))
    sim = _sim(cfg, pk)
    v0 = float(sim.state.get()["vel"][0, 2])
    t0 = sim.time
    while sim.time < duration:
        sim.advance()
    acc = (float(sim.state.get()["vel"][0, 2]) - v0) / (sim.time - t0)
    # the force on it in the last step: buoyancy only (no drag, no contact; gravity is NewtonIntegrator's). YADE's
    # permF() of a body without a permanent force crashes in 2023.02a, and the compiled buoyancy is not one
    force = float(sim.O.forces.f(0, True)[2])
    return dict(d=d, acceleration=acc, g=cfg.gravity.g, rho_i=cfg.ice.density, rho_w=cfg.water.density,
                buoyancy_force=force, mass=pk.mass, engines=sim.engines_kind)


def bed_spring(d: float = 2.0, damping: float = 1.0, stiffness: float = 1.0e8, periods: float = 3.0) -> dict:
    """One particle on HiDEM's bed spring (bed.contact = "spring"), released at rest where the spring starts.

    Its centre height z(t) above the onset is recorded (no drag, no water): the
    penetration p = onset - z of a spring-dashpot oscillator m p'' = m g - k p - c p'
    with c = 2 f sqrt(m k).
    """
    cfg = _load([f"particles.diameter={d}", "bed.kind=flat", "bed.z=0", "bed.contact=spring",
                 f"bed.spring_stiffness={stiffness}", f"bed.spring_damping={damping}", "water.enabled=false",
                 "drag.air=0", "drag.water=0", "fracture.enabled=false", "fracture.after_time=0",
                 "damping.mode=contact", "run.duration=1", "run.output_interval=1"])
    onset = cfg.bed.z + cfg.bed.contact_offset + 0.5 * d
    pk = packing_from_positions(cfg, np.array([[0.0, 0.0, onset]]), bonds=np.zeros((0, 2), np.int64))
    sim = _sim(cfg, pk)
    T = 2 * math.pi * math.sqrt(pk.mass / stiffness)
    ts, ps = [], []
    while sim.time < periods * T:
        sim.advance()
        ts.append(sim.time)
        ps.append(onset - float(sim.state.get()["pos"][0, 2]))
    ts, ps = np.array(ts), np.array(ps)
    peaks = [k for k in range(1, len(ps) - 1) if ps[k] >= ps[k - 1] and ps[k] > ps[k + 1]]
    return dict(d=d, mass=pk.mass, stiffness=stiffness, damping=damping, g=cfg.gravity.g, dt=sim.dt,
                period_expected=T, max_penetration=float(ps.max()), final_penetration=float(ps[-1]),
                period=float(np.mean(np.diff(ts[peaks]))) if len(peaks) >= 2 else float("nan"),
                bed_bodies=len(sim.bed_ids))


def drag_profile(d: float = 2.0, bed_z: float = -30.0, friction: float = 1.0e9, n: int = 61) -> dict:
    """Drag coefficients YADE applies to unbonded particles stacked across the bed zone and waterline.

    Each particle gets the same small velocity with gravity off; C = -F/v from
    the force YADE's LinearDragEngines applied in one step.
    """
    cfg = _load([f"particles.diameter={d}", "gravity.g=0", "bed.kind=flat", f"bed.z={bed_z}",
                 f"bed.friction={friction}", "water.enabled=true", "water.sea_level=0",
                 "fracture.enabled=false", "fracture.after_time=0", "damping.mode=contact",
                 "run.duration=1", "run.output_interval=1"])
    z = np.linspace(bed_z + 0.5 * d, 2 * d, n)
    pos = np.column_stack([3 * d * np.arange(n), np.zeros(n), z])  # far apart: no contacts
    pk = packing_from_positions(cfg, pos, bonds=np.zeros((0, 2), np.int64))
    sim = _sim(cfg, pk)
    sim.update_zones()
    v = 1e-3
    sim.set_velocities(range(n), (v, 0, 0))
    sim.advance()
    F = np.array([sim.sum_force([i], (1, 0, 0)) for i in range(n)])
    p = sim.state.get()["pos"]
    return dict(d=d, z=p[:, 2].tolist(), coefficient=(-F / v).tolist(), bed_z=bed_z, friction=friction,
                air=cfg.drag.air * d * d, water=cfg.drag.water * d * d,
                bed=cfg.drag.friction_scale * friction * d * d, levels=cfg.drag.levels,
                waterline_width=cfg.drag.waterline_width * d, bed_zone=cfg.drag.bed_zone * d,
                bed_transition=cfg.drag.bed_transition * d)


def bond_pull(d: float = 1.0, rate: float = 1e-3, check_interval: int = 10) -> dict:
    """One bond pulled apart along its axis: the strain at which YADE breaks it."""
    cfg = config(f"particles.diameter={d}", "fracture.enabled=true", f"fracture.check_interval={check_interval}")
    pos = np.array([[0.0, 0.0, 0.0], [d, 0.0, 0.0]])
    pk = packing_from_positions(cfg, pos)
    sim = _sim(cfg, pk)
    sim.block([0], "xyzXYZ")
    sim.block([1], "xyzXYZ")
    sim.enable_fracture()
    sim.set_velocities([1], (rate * d, 0, 0))
    last = 0.0
    while sim.count_bonds() == 1 and sim.time < 10 * cfg.fracture.strain_threshold / rate:
        last = float(sim.bond_strain()[0])
        sim.advance()
    return dict(d=d, strain_at_break=last, step_strain=rate * sim.dt, eps_c=cfg.fracture.strain_threshold,
                broken=sim.count_bonds() == 0)


def bond_rotate(d: float = 1.0, omega: float = 0.05, mode: str = "bend", check_interval: int = 1,
                stretch: float = 0.0) -> dict:
    """One bond whose second particle spins at ``omega`` (bending or twisting): the angle at breakage.

    ``stretch`` pre-strains the bond axially (eps) so that breakage needs
    w theta = eps_c - eps.
    """
    cfg = config(f"particles.diameter={d}", "fracture.enabled=true", f"fracture.check_interval={check_interval}")
    pos = np.array([[0.0, 0.0, 0.0], [d * (1.0 + stretch), 0.0, 0.0]])
    # strain measured from the touching length: the bond starts stretched by ``stretch``
    pk = packing_from_positions(cfg, pos, bonds=np.array([[0, 1]]), length0=np.array([d]))
    sim = _sim(cfg, pk)
    sim.block([0], "xyzXYZ")
    sim.block([1], "xyzXYZ")
    sim.enable_fracture()
    sim.set_angular_velocity(1, (0.0, omega, 0.0) if mode == "bend" else (omega, 0.0, 0.0))
    angle = strain = 0.0
    broken_by = None
    while sim.time < 10 * cfg.fracture.strain_threshold / (cfg.fracture.bending_weight * omega):
        # the breakage engine checks the state at the start of a step: the one measured here
        angle = float(ph.relative_rotation(sim.state.get().ori, pk.bonds)[0])
        strain = float(sim.bond_strain()[0])
        sim.advance()
        if sim.broken[0]:
            broken_by = "rule" if strain < cfg.fracture.strain_threshold else "tension"
            break
    return dict(d=d, mode=mode, omega=omega, angle_at_break=angle, step_angle=omega * sim.dt * check_interval,
                eps_c=cfg.fracture.strain_threshold, w=cfg.fracture.bending_weight, stretch=stretch,
                strain=strain, broken=bool(sim.broken[0]), broken_by=broken_by)


def notched_plate(d: float = 1.0, length: float = 32.0, height: float = 16.0, notch: float = 4.0,
                  periods: int = 2, strain_rate: float = 5e-4) -> dict:
    """A plate strip (periodic across y: plane strain) with an edge notch, pulled along x to failure.

    The notch is a cut of depth ``notch`` down from the top face at mid-length:
    every bond crossing the plane x = L/2 above z = H - a is removed before
    loading. The end columns are held along x (free laterally) and pulled apart
    at ``strain_rate``; the peak reaction over the cross-section gives the
    failure stress sigma_f. LEFM: sigma_f Y sqrt(pi a) = K_c, which for HiDEM
    grows as sqrt(d) at fixed eps_c.
    """
    cfg = _load([f"particles.diameter={d}", "gravity.g=0", "water.enabled=false", "drag.air=0",
                 "bed.kind=none", "fracture.enabled=true", "fracture.after_time=0",
                 "damping.mode=viscous", "damping.pair_ratio=0.5", "fracture.check_interval=1",
                 "run.duration=100", "run.output_interval=1"])
    Wy = periods * math.sqrt(3) * d
    margin = 4 * d
    box = np.array([length + 2 * margin, Wy, height + 2 * margin])
    R = 0.5 * d
    pos = fill_columns("hcp", d, margin + R, margin + length - R + 0.5 * d, 0.25 * d, Wy - 1e-6 * d, margin + R,
                       lambda xy: (np.full(len(xy), margin + R), np.full(len(xy), margin + height - R + 1e-6 * d),
                                   np.ones(len(xy), bool)))
    pk = packing_from_positions(cfg, pos, boxsize=box)
    x, z = pos[:, 0], pos[:, 2]
    xc = margin + 0.5 * length + 0.25 * d  # off the lattice sites, so every row is cut
    ztop = z.max() + 0.5 * LAYER_SPACING["hcp"] * d
    i, j = pk.bonds[:, 0], pk.bonds[:, 1]
    crosses = ((x[i] - xc) * (x[j] - xc) < 0) & (np.minimum(z[i], z[j]) > ztop - notch)
    sim = _sim(cfg, pk, periodic_cell=box)
    sim.cut_bonds(crosses)
    lo = np.flatnonzero(x < x.min() + 0.75 * d)
    hi = np.flatnonzero(x > x.max() - 0.75 * d)
    sim.block(lo, "x")
    sim.block(hi, "x")
    span = x.max() - x.min() - 0.5 * d
    sim.set_velocities(hi, (strain_rate * span, 0, 0))
    sim.enable_fracture()
    area = Wy * (len(np.unique(np.round(z / (0.25 * LAYER_SPACING["hcp"] * d)))) * LAYER_SPACING["hcp"] * d)
    forces, eps = [], []
    n_cut = int(crosses.sum())
    peak_seen = 0.0
    while True:
        sim.advance()
        if sim.iter % 5 == 0:
            f = sim.sum_force(lo)
            forces.append(f)
            eps.append(sim.time * strain_rate)
            peak_seen = max(peak_seen, f)
            if peak_seen > 0 and f < 0.5 * peak_seen and int(sim.broken.sum()) > n_cut:
                break
            if eps[-1] > 5 * cfg.fracture.strain_threshold:
                break
    forces = np.array(forces)
    k = int(np.argmax(forces))
    curve = [(float(e), float(f / area)) for e, f in zip(eps[::max(1, len(eps) // 12)], forces[::max(1, len(eps) // 12)])]
    return dict(d=d, length=length, height=height, notch=notch, n_particles=pk.n_particles, cut_bonds=n_cut,
                curve=curve,
                peak_stress=float(forces[k] / area), strain_at_peak=float(eps[k]), area=area,
                beam_modulus=sim.stiff.beam_modulus, young=cfg.ice.young, eps_c=cfg.fracture.strain_threshold,
                broken_at_end=int(sim.broken.sum()) - n_cut)


def long_stability(steps: int = 100000, d: float = 2.0, dt_safety: float = 0.9) -> dict:
    """A small block on a flat bed, half in water, at ``dt_safety`` x the critical step for ``steps`` steps.

    Full default physics (gravity, buoyancy, drag, viscous damping, breakage).
    The default 0.9 is the largest automatic step the code uses (settle.dt_safety
    of the fast settling phase); run.dt_safety is smaller.
    Returns the largest speed and kinetic energy seen and whether the health
    checks (NaN, runaway speed, leaving the domain) stayed quiet.
    """
    cfg = _load([f"particles.diameter={d}", "scene.length=12", "scene.width=8", "scene.height=10",
                 "water.sea_level=5", "bed.kind=flat", "bed.z=0", "fracture.after_time=0",
                 "run.duration=1000", "particles.min_layers=3", f"run.dt_safety={dt_safety}"])
    from glacier_setup.packing import build_packing

    pk = build_packing(cfg)
    sim = _sim(cfg, pk)
    sim.enable_fracture()
    lo, hi = pk.positions.min(axis=0) - 20, pk.positions.max(axis=0) + 20
    vmax, kemax, ok = 0.0, 0.0, True
    reason = ""
    from ..model.scene import UnstableError

    try:
        for k in range(steps // 100):
            sim.advance(100)
            sim.health_check(lo, hi)
            v = sim.state.get()["vel"]
            vmax = max(vmax, float(np.sqrt(np.max(np.einsum("ij,ij->i", v, v)))))
            kemax = max(kemax, sim.kinetic_energy())
    except UnstableError as exc:
        ok, reason = False, str(exc)
    return dict(steps=sim.iter, n_particles=pk.n_particles, dt=sim.dt, dt_critical=sim.dt_critical, stable=ok,
                reason=reason, max_speed=vmax, max_kinetic_energy=kemax, final_kinetic_energy=sim.kinetic_energy(),
                broken=int(sim.broken.sum()))


def scene_bonds(config_path: str = "configs/demo.toml", overrides=()) -> dict:
    """Build a configured scene and compare YADE's bonds with glacier_setup's bond list."""
    from glacier_setup.packing import build_packing

    cfg = load_config(config_path, list(overrides))
    pk = build_packing(cfg)
    sim = _sim(cfg, pk)
    yb = sim.yade_bond_pairs()
    same = yb.shape == pk.bonds.shape and bool(np.all(yb == pk.bonds))
    return dict(n_particles=pk.n_particles, n_bonds=pk.n_bonds, yade_bonds=int(len(yb)), identical=same,
                n_bed_bodies=len(sim.bed_ids), dt=sim.dt, dt_critical=sim.dt_critical)


def state_layer_leak(n: int = 10000, writes: int = 5000, plain_writes: int = 20) -> dict:
    """Resident memory and reference counts around bulk velocity writes of ``n`` bodies.

    First ``plain_writes`` writes straight through YADE's bulk setter (the
    leak, measured), then ``writes`` writes through the state layer (the
    helper releases what the setter keeps). Memory is the resident set size
    (/proc/self/statm) after a warm-up of 50 writes and after all writes.
    """
    import sys as _sys

    from ..model.state import StateLayer
    from ..model.yadeenv import load_yade

    load_yade(1)
    from yade import O, utils, wrapper as w

    O.reset()
    O.bodies.append([utils.sphere((3.0 * i, 0.0, 0.0), 1.0) for i in range(n)])
    layer = StateLayer(O, w, n)

    def rss() -> float:
        with open("/proc/self/statm") as fh:
            return int(fh.read().split()[1]) * 4096 / 2 ** 20

    sd = w.Subdomain()
    ids = list(range(n))
    m0 = rss()
    for _ in range(plain_writes):
        sd.setStateValuesFromIds(ids, layer.get().raw.ravel().tolist())
    plain_growth = rss() - m0
    vel = np.zeros((n, 3))
    for _ in range(50):
        layer.invalidate()
        layer.write_velocities(vel, vel)
    m1 = rss()
    for k in range(writes):
        layer.invalidate()
        vel[:, 0] = 1e-6 * k
        layer.write_velocities(vel, vel)
    m2 = rss()
    # reference counts of the values of one write, before and after it
    raw = layer.get().raw
    values = raw.ravel().tolist()
    before = [_sys.getrefcount(v) for v in values[:1000]]
    from ..model import _bulkref

    released = _bulkref.call(sd.setStateValuesFromIds, ids, values)
    after = [_sys.getrefcount(v) for v in values[:1000]]
    check = np.array(sd.getStateValuesFromIds([n - 1])).tolist()  # pos 0-2, vel 3-5, ...
    return dict(n=n, writes=writes, write_path=layer.write_path, reason=layer.write_reason,
                rss_before_MB=m1, rss_after_MB=m2, growth_MB=m2 - m1, plain_writes=plain_writes,
                plain_growth_MB=plain_growth, refcounts_restored=before == after, released_per_value=released / len(values),
                last_velocity=check[3], expected_last_velocity=1e-6 * (writes - 1))


def shear_slip(scheme: str = "force", d: float = 1.0, dt_safety: float = 0.5, ratio: float = 0.05,
               strain: float = 1e-4, periods: float = 40.0) -> dict:
    """One bond pushed sideways and let go, damped to rest: does its shear spring end where the positions are?

    Particle 0 is held; particle 1 may only translate (rotations held). A
    constant force F = ks u0 across the bond (u0 = ``strain`` x d) acts for
    ``periods`` shear periods, is then removed, and the pair damping brings the
    pair back to rest. With no external force the only equilibrium is the
    undeformed bond: zero tangential offset and zero shear force. YADE's shear
    spring is incremental (ScGeom adds the contact-point velocity x dt each
    step), so a damping that changes the velocities after the positions moved
    with the undamped ones (``velocity_update``) makes the spring and the
    positions disagree: the pair comes to rest with an offset and no force.
    Returns the offset left, in units of u0.
    """
    cfg = config(f"particles.diameter={d}", "damping.mode=viscous", f"damping.pair_ratio={ratio}",
                 f"damping.scheme={scheme}", "damping.interval=1", f"run.dt_safety={dt_safety}")
    pos = np.array([[0.0, 0.0, 0.0], [d, 0.0, 0.0]])
    pk = packing_from_positions(cfg, pos)
    sim = _sim(cfg, pk)
    sim.block([0], "xyzXYZ")
    sim.block([1], "XYZ")
    u0 = strain * d
    # the lateral stiffness of the held-held bond: YADE's shear spring plus the bending spring's share
    omega = math.sqrt(sim.stiff.ks / pk.mass)
    steps = int(periods * 2 * math.pi / omega / sim.dt)
    sim.set_loads([1], [0.0, sim.stiff.ks * u0, 0.0])
    sim.advance(steps)
    loaded = float(sim.state.get().pos[1, 1])
    sim.set_loads([1], [0.0, 0.0, 0.0])
    sim.advance(steps)
    s = sim.state.get()
    offset = float(s.pos[1, 1])
    fs = float(sim.O.interactions[0, 1].phys.shearForce[1])
    return dict(scheme=scheme, dt=sim.dt, dt_safety=dt_safety, ratio=ratio, u0=u0, loaded_offset=loaded,
                offset=offset, offset_over_u0=offset / u0, shear_force=fs, shear_force_over_ks_u0=fs / (sim.stiff.ks * u0),
                residual_speed=float(np.abs(s.vel[1]).max()), steps=sim.iter)


def rigid_rotation(form: str = "bond_rate", d: float = 1.0, size=(6, 4, 4), omega: float = 0.05,
                   duration: float = 2.0, ratio: float = 0.05, interval: int = 1) -> dict:
    """A free bonded block set spinning rigidly about z (no gravity, drag or bed): is the rotation damped?

    No external force or torque acts: the angular momentum about the centre of
    mass L = sum m (x - c) x v + I w must stay constant, and a rigid rotation
    deforms no bond. Returns L_z and the kinetic energy at the end relative to
    the start.
    """
    cfg = config(f"particles.diameter={d}", "damping.mode=viscous", f"damping.pair_ratio={ratio}",
                 f"damping.form={form}", "damping.scheme=force", f"damping.interval={interval}")
    L, W, H = (np.asarray(size, dtype=float) * d)
    pos = box_positions("hcp", d, L, W, H)
    pk = packing_from_positions(cfg, pos)
    sim = _sim(cfg, pk)
    c = pos.mean(axis=0)
    w = np.array([0.0, 0.0, omega])
    sim.set_velocities(range(pk.n_particles), np.cross(w, pos - c))
    for i in range(pk.n_particles):
        sim.set_angular_velocity(i, w)

    def momentum():
        s = sim.state.get()
        cm = s.pos.mean(axis=0)
        Lz = pk.mass * np.cross(s.pos - cm, s.vel)[:, 2].sum() + sim.inertia * s.angvel[:, 2].sum()
        ke = 0.5 * pk.mass * np.einsum("ij,ij->", s.vel, s.vel) + 0.5 * sim.inertia * np.einsum("ij,ij->", s.angvel, s.angvel)
        return float(Lz), float(ke)

    L0, K0 = momentum()
    sim.advance(max(1, int(duration / sim.dt)))
    L1, K1 = momentum()
    return dict(form=form, n_particles=pk.n_particles, duration=sim.time, L_ratio=L1 / L0, KE_ratio=K1 / K0,
                dissipated=sim.dissipated["viscous"], KE0=K0, dt=sim.dt)


def advance_path(config_path: str = "configs/bench_block.toml", overrides=(), steps: int = 3000,
                 path: str = "run") -> dict:
    """Advance a configured scene ``steps`` steps by ``O.run(n, True)`` ("run") or ``O.step()`` ("step").

    Both only run ``O.engines``; returns the final positions, broken bonds and
    the number of times each model engine fired.
    """
    from glacier_setup.packing import build_packing

    cfg = load_config(config_path, list(overrides))
    pk = build_packing(cfg)
    sim = _sim(cfg, pk)
    O = sim.O
    if path == "run":
        O.run(int(steps), True)
    else:
        for _ in range(int(steps)):
            O.step()
    sim.state.invalidate()
    fired = {e.label: int(e.nDone) for e in O.engines if type(e).__name__ == "PyRunner"}
    return dict(path=path, iter=sim.iter, time=sim.time, position=sim.state.get().pos.tolist(),
                broken=int(sim.broken.sum()), fracture_on=sim.fracture_on, fired=fired,
                series_samples=len(sim.series.data["time"]))


def engine_pause(config_path: str = "configs/bench_block.toml", overrides=(), at_step: int = 300,
                 slow_s: float = 0.2, steps: int = 1000) -> dict:
    """An engine asks for a pause (as the phase switch does for the runner) at step ``at_step`` of an advance
    long enough for YADE's own loop (O.run), and the last engine of that step (after NewtonIntegrator) takes
    ``slow_s`` seconds of wall time. Returns the step advance() stopped at, whether the slow engine had
    finished its step when advance() returned, and the positions right then and after a moment.

    advance() must return only after the whole step: iter == at_step + 1, the slow engine done, nothing moving
    afterwards. (With ``O.pause()`` from the engine YADE's loop reports itself stopped at once and advance()
    returned while the step was still running.)
    """
    import builtins
    import time as _time

    from glacier_setup.packing import build_packing

    cfg = load_config(config_path, list(overrides))
    sim = _sim(cfg, build_packing(cfg))
    O, w = sim.O, sim.w
    seen = dict(asked=None, slow_done=False)

    def ask():
        if O.iter == at_step:
            seen["asked"] = O.iter
            sim.request_pause()

    def slow():
        if O.iter == at_step:
            _time.sleep(slow_s)
            seen["slow_done"] = True

    builtins._hidem_pause_probe = dict(ask=ask, slow=slow)
    O.engines = ([w.PyRunner(iterPeriod=1, command="import builtins; builtins._hidem_pause_probe['ask']()",
                             label="probe_ask")] + list(O.engines)
                 + [w.PyRunner(iterPeriod=1, command="import builtins; builtins._hidem_pause_probe['slow']()",
                               label="probe_slow")])
    sim.advance(int(steps))
    returned_iter, done_at_return = sim.iter, seen["slow_done"]
    sim.state.invalidate()
    pos0 = sim.state.get().pos.copy()
    _time.sleep(2 * slow_s)
    sim.state.invalidate()
    return dict(asked=seen["asked"], iter=returned_iter, slow_done_at_return=done_at_return,
                iter_later=sim.iter, moved_after_return=float(np.abs(sim.state.get().pos - pos0).max()),
                running=bool(O.running))


#: the Python engines' settings that make them act every step, as the compiled engines do
PYTHON_EVERY_STEP = ["damping.interval=1", "fracture.check_interval=1", "drag.update_interval=1",
                     "buoyancy.update_interval=1", "damping.pairs_interval=1", "bed.update_interval=1"]


def trajectory(config_path: str = "configs/bench_block.toml", overrides=(), times=(1.0, 3.0, 3.5, 4.0)) -> dict:
    """Advance a configured scene through the given times (s); at each: positions (N, 3) m, velocities (N, 3)
    m/s, the broken bonds (indices, times), kinetic energy (J) and the dissipated energies (J).

    With ``model.engines`` in ``overrides`` this runs either kind of engines on the same scene, so that their
    trajectories can be compared (tests/test_compiled.py).
    """
    from glacier_setup.packing import build_packing

    cfg = load_config(config_path, list(overrides))
    sim = _sim(cfg, build_packing(cfg))
    frames = []
    for t in times:
        while sim.time < t - 0.5 * sim.dt:
            sim.advance(max(1, int(round((t - sim.time) / sim.dt))))
        s = sim.state.get()
        broken = np.flatnonzero(sim.broken)
        frames.append(dict(time=sim.time, step=sim.iter, position=s.pos.tolist(), velocity=s.vel.tolist(),
                           broken=broken.tolist(), broken_time=sim.broken_time[broken].tolist(),
                           kinetic_energy=sim.kinetic_energy(), dissipated=dict(sim.dissipated.items())))
    return dict(engines=sim.engines_kind, dt=sim.dt, frames=frames, n_bonds=int(sim.pk.n_bonds))


def hidem_case(inp: str, overrides=(), duration: float = 0.1, every: float = 1.0e-3, hidem_limits: bool = False,
               positions: bool = True) -> dict:
    """A HiDEM case folder's input file run here as ``hidem import-hidem`` converts it (``overrides`` after).

    Returns the scene's particles and bonds, the translational kinetic energy
    1/2 sum m v^2 (J) every ``every`` s from t = 0 (0 at the start, as HiDEM's
    record; v the half-step velocity, HiDEM's backward difference), the initial
    and final positions (model frame, m) with ``positions``, the step, the
    engines, the wall time of the stepping (s) and the broken bonds (indices into the packing's bonds, times).
    """
    from glacier_setup.hidem import config_from_inp
    from glacier_setup.packing import build_packing

    over, _ = config_from_inp(inp, hidem_limits=hidem_limits)
    cfg = load_config(None, list(overrides), extra=over, extra_origin="import-hidem")
    pk = build_packing(cfg)
    t0 = time.perf_counter()
    sim = _sim(cfg, pk)
    ts, ke = [0.0], [0.0]
    n_every = max(1, int(round(every / sim.dt)))
    t1 = time.perf_counter()
    while sim.time < duration - 0.5 * sim.dt:
        sim.advance(min(n_every - sim.iter % n_every, max(1, int(round((duration - sim.time) / sim.dt)))))
        ts.append(sim.time)
        ke.append(sim.kinetic_energy())
    wall = time.perf_counter() - t1
    broken = np.flatnonzero(sim.broken)
    out = dict(n_particles=int(pk.n_particles), n_bonds=int(pk.n_bonds), time=ts, kinetic_energy=ke, dt=sim.dt,
               engines=sim.engines_kind, wall_s=wall, build_s=t1 - t0, threads=cfg.run.threads,
               broken=broken.tolist(), broken_time=sim.broken_time[broken].tolist(), weak=int(pk.weak.sum()))
    if positions:
        out.update(x0=pk.positions.tolist(), x=sim.state.get().pos.tolist())
    return out


def engine_order(config_path: str = "configs/bench_block.toml", overrides=()) -> dict:
    """The labels of a built scene's O.engines next to the printed plan's and the scheme's term list."""
    from glacier_setup.packing import build_packing

    from ..model import scheme

    cfg = load_config(config_path, list(overrides))
    sim = _sim(cfg, build_packing(cfg))
    return dict(scene=[e.label for e in sim.O.engines], plan=[i.label for i in sim.engine_plan()],
                plan_classes=[i.cls for i in sim.engine_plan()],
                checkpoint_terms=[t.name for t in sim.terms], scheme_terms=scheme.term_names())


# --------------------------------------------------------------------------
# registry and command line
# --------------------------------------------------------------------------

EXPERIMENTS = {f.__name__: f for f in (calibration, uniaxial_block, wave, reflection, floating, cantilever, tension, tension_periodic, energy, hertz,
                                       collision, hidem_pair, drag_decay, buoyancy_rise, bed_spring, drag_profile, bond_pull, bond_rotate,
                                       notched_plate, long_stability, scene_bonds, state_layer_leak, advance_path, engine_order,
                                       engine_pause,
                                       trajectory, hidem_case,
                                       shear_slip, rigid_rotation)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("name", choices=sorted(EXPERIMENTS))
    ap.add_argument("--params", default="{}", help="JSON object of keyword arguments")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    res = EXPERIMENTS[args.name](**json.loads(args.params))
    res["wall_time_s"] = time.perf_counter() - t0
    sys.stdout.write(json.dumps(res, default=_plain) + "\n")
    sys.stdout.flush()
    return 0


def _plain(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(type(o))


if __name__ == "__main__":
    sys.exit(main())
