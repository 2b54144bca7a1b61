"""The HiDEM model on YADE: scene builder, engines and the Python-side physics.

One :class:`Simulation` per process (YADE has one scene per process). It
turns a validated :class:`~glacier_setup.config.Config` and a
:class:`~glacier_setup.packing.Packing` into a YADE scene:

* spheres of diameter d with mass rho d^3/sqrt 2 (YADE density scaled so),
* beam bonds: CohFrictPhys with the moment law (stretch, shear, bending,
  torsion), stiffness from :func:`glacier_setup.physics.beam_stiffness`;
  created at step 0 for the touching neighbours found by ``glacier_setup``,
* Hertz-Mindlin contacts for every touching pair without an intact bond
  (new contacts, broken bonds) and with the bed (a wall or facets),
* gravity (NewtonIntegrator), buoyancy (permanent forces, smoothed over one
  layer), zoned linear drag (LinearDragEngine levels re-binned every
  ``drag.update_interval`` steps),
* inter-particle damping C' (``damping.mode``): ``viscous`` is the seed's
  pair damping applied as an explicit velocity update after every step
  (vectorised, momentum-conserving, sub-stepped when needed for stability);
  ``newton`` is YADE's non-viscous damping; ``contact`` leaves only the
  Mindlin contact damping,
* the breakage rule eps + w |theta_i - theta_j| >= eps_c: the pure-tension
  part by YADE itself every step (normalAdhesion = kn eps_c L0, fragile), the
  combined rule every ``fracture.check_interval`` steps from the bulk state.

YADE is imported only here (and in the modules that drive it).
"""
from __future__ import annotations

import math
import time

import numpy as np

from glacier_setup import physics as ph
from glacier_setup.config import Config
from glacier_setup.packing import Packing

from .yadeenv import load_yade

BIG = 1e30          # Pa, "unbreakable" cohesion before the fracture time
DETECT = 1.01       # interaction detection factor at step 0 (bonds within 1.01 d; glacier_setup uses the same)


def _dof_mask(dofs: str) -> np.ndarray:
    """(6,) array: 0 for the blocked degrees of freedom named in ``dofs`` ('xyzXYZ'), 1 elsewhere."""
    return np.array([0.0 if c in dofs else 1.0 for c in "xyzXYZ"])


class UnstableError(RuntimeError):
    """The run cannot go on: it blew up (NaN, runaway speed, particles leaving the domain),
    overloaded bonds between checks, or did not settle before fracture (``kind`` says which)."""

    def __init__(self, reason: str, hint: str, kind: str = "numerically unstable"):
        self.reason = reason
        self.hint = hint
        self.kind = kind
        super().__init__(f"{kind}: {reason}; {hint}")


class Simulation:
    """A YADE scene for one configuration (see module docstring).

    Parameters
    ----------
    cfg : Config
    packing : Packing
    periodic_cell : (3,) array, optional
        Make the scene a periodic cell of this size (m) (validation of bulk
        elastic constants; bonds across the faces come from the packing).
    dt : float, optional
        Override the time step (s); default from ``cfg.run.dt``.
    track_energy : bool
        Switch on YADE's energy tracking and the Python dissipation counters.
    log : callable, optional
        ``log(message)`` for progress messages.
    """

    def __init__(self, cfg: Config, packing: Packing, dt: float | None = None, track_energy: bool = False,
                 log=None, periodic_cell=None, _scene_file=None):
        self.cfg = cfg
        self.pk = packing
        self.periodic_cell = None if periodic_cell is None else np.asarray(periodic_cell, dtype=float)
        self.log = log or (lambda msg: None)
        t0 = time.perf_counter()
        self.yade = load_yade(cfg.run.threads)
        from yade import O, utils, wrapper as w  # noqa: N812
        from yade.minieigenHP import Vector3

        self.O, self.utils, self.w, self.Vector3 = O, utils, w, Vector3
        d = packing.diameter
        self.R = 0.5 * d
        self.N = packing.n_particles
        self.ids = list(range(self.N))
        self.mass = packing.mass
        self.inertia = ph.sphere_inertia(self.mass, d)
        self.stiff = ph.beam_stiffness(cfg.ice.young, d, cfg.bonds.beam_width, packing.lattice)
        self.dt_critical = ph.critical_time_step(self.stiff, self.mass, d, packing.lattice)
        # held particles: the upstream band (boundary.upstream_dofs blocked) and, with lateral = "fixed",
        # the margins (all blocked); self.fixed marks them all (run.h5 /particles/fixed)
        upstream = packing.sets["fixed"].copy()
        self.margin = packing.sets["margin"] & ~upstream
        lateral_fixed = self.margin.copy() if cfg.boundary.lateral == "fixed" else np.zeros(self.N, bool)
        self.fixed = upstream | lateral_fixed
        self.blocked = {"upstream": (upstream, cfg.boundary.upstream_dofs), "lateral": (lateral_fixed, "xyzXYZ")}
        # degrees of freedom the Python-side damping may change (x y z, then rotations X Y Z)
        self.dof_free = np.ones((self.N, 6))
        self.dof_free[upstream] *= _dof_mask(cfg.boundary.upstream_dofs)
        self.dof_free[lateral_fixed] = 0.0
        self.immobile = np.all(self.dof_free[:, :3] == 0.0, axis=1)  # no translation at all: no drag needed
        if cfg.boundary.lateral == "slip":
            self.dof_free[self.margin] *= _dof_mask("yXZ")
        self.drag_profile = ph.DragProfile(
            air=cfg.drag.air * d * d, water=cfg.drag.water * d * d, sea_level=cfg.water.sea_level,
            waterline_width=cfg.drag.waterline_width * d, bed_zone=cfg.drag.bed_zone * d,
            bed_transition=cfg.drag.bed_transition * d, water_enabled=cfg.water.enabled,
            has_bed=cfg.bed.kind != "none")
        self.drag_engines: dict[float, object] = {}
        # ---- Python-side state
        M = packing.n_bonds
        self.bonds = packing.bonds
        self.length0 = packing.length0
        self.broken = np.zeros(M, dtype=bool)
        self.broken_time = np.full(M, np.nan)
        self.fracture_on = False
        self.fast_settling = False
        self._below_at_last_check = None
        self.median_overload = 0.0  # largest median overload of >= 5 bonds broken at one check
        self.max_overload = 0.0   # largest (eps + w theta) / eps_c of a bond broken by the combined rule
        self.loads = np.zeros((self.N, 3))
        self.perm_force = np.zeros((self.N, 3))
        self.submerged = np.zeros(self.N)
        self.drag_coef = np.full(self.N, np.nan)
        self.touching = np.zeros(M, dtype=bool)   # broken bonds whose particles touch (pair damping)
        self.dissipated = dict(viscous=0.0)
        self._state = None
        self._state_iter = -1
        self._states = None   # cached YADE State objects of the particles (for writing velocities)
        self.c_pair = ph.pair_damping_coefficient(cfg.damping.pair_ratio, self.stiff.kn, self.mass)
        self.c_rot = ph.pair_rotational_damping(cfg.damping.pair_ratio, self.stiff.kr, self.inertia)
        self._laplacian = None
        self.timings = dict(build=0.0, python=0.0)
        if _scene_file is None:
            O.reset()
            self._build_scene(dt, track_energy)
        else:
            self._load_scene(str(_scene_file))

        self.timings["build"] = time.perf_counter() - t0
        if _scene_file is None:
            self.log(f"scene: {self.N} particles, {M} bonds, dt = {self.dt:.4g} s "
                     f"(critical {self.dt_critical:.4g} s), built in {self.timings['build']:.2f} s")

    @classmethod
    def from_checkpoint(cls, cfg: Config, packing: Packing, scene_file, log=None) -> "Simulation":
        """Re-open a scene saved by O.save (the caller restores the Python-side state)."""
        return cls(cfg, packing, log=log, _scene_file=scene_file)

    def _build_scene(self, dt, track_energy):
        cfg, O, utils, w, st, R = self.cfg, self.O, self.utils, self.w, self.stiff, self.R
        # ---- materials
        rho_sphere = self.mass / (4.0 / 3.0 * math.pi * R ** 3)
        self.ice_mat = w.CohFrictMat(
            young=st.kn / R, poisson=st.ks / st.kn, density=rho_sphere,
            frictionAngle=math.radians(cfg.contact.friction_angle),
            normalCohesion=BIG, shearCohesion=BIG, momentRotationLaw=True, fragile=True, isCohesive=True,
            alphaKr=st.kr / (R * R * st.ks), alphaKtw=st.ktw / (R * R * st.ks), etaRoll=-1.0, etaTwist=-1.0)
        O.materials.append(self.ice_mat)
        self.bed_mat = w.FrictMat(young=cfg.contact.bed_young, poisson=0.25,
                                  frictionAngle=math.radians(cfg.contact.friction_angle), density=2700.0)
        O.materials.append(self.bed_mat)

        # ---- bodies: particles first (ids 0..N-1), then the bed
        if self.periodic_cell is not None:
            if cfg.bed.kind != "none":
                raise ValueError("a periodic cell needs bed.kind = \"none\"")
            O.periodic = True
            O.cell.setBox(*map(float, self.periodic_cell))
        O.bodies.append([utils.sphere((float(x), float(y), float(z)), R, material=self.ice_mat)
                         for x, y, z in self.pk.positions])
        for mask, dofs in self.blocked.values():
            for i in np.flatnonzero(mask):
                O.bodies[int(i)].state.blockedDOFs = dofs
        if cfg.boundary.lateral == "slip":
            for i in np.flatnonzero(self.margin):
                O.bodies[int(i)].state.blockedDOFs = "yXZ"
        self.bed_ids = self._build_bed()

        # ---- engines
        self.bo1 = w.Bo1_Sphere_Aabb(aabbEnlargeFactor=DETECT)
        self.ig2 = w.Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=DETECT)
        ip2_coh = w.Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, setCohesionOnNewContacts=False)
        self.ip2_mindlin = w.Ip2_FrictMat_FrictMat_MindlinPhys(en=cfg.contact.restitution, es=cfg.contact.restitution)
        self.law_coh = w.Law2_ScGeom6D_CohFrictPhys_CohesionMoment(always_use_moment_law=True)
        self.law_mindlin = w.Law2_ScGeom_MindlinPhys_Mindlin()
        self.iloop = w.InteractionLoop(
            [self.ig2, w.Ig2_Wall_Sphere_ScGeom(), w.Ig2_Facet_Sphere_ScGeom()],
            [ip2_coh, self.ip2_mindlin], [self.law_coh, self.law_mindlin])
        newton_damping = cfg.damping.newton if cfg.damping.mode == "newton" else 0.0
        self.newton = w.NewtonIntegrator(damping=newton_damping, gravity=(0.0, 0.0, -cfg.gravity.g))
        self.collider = w.InsertionSortCollider([self.bo1, w.Bo1_Wall_Aabb(), w.Bo1_Facet_Aabb()])
        self.base_engines = [w.ForceResetter(), self.collider, self.iloop]
        self._set_engines()
        if track_energy:
            O.trackEnergy = True

        # ---- time step
        self.dt = self.dt_run = self._choose_dt(dt)
        O.dt = self.dt

        # ---- buoyancy and drag from the initial positions, then step 0 creates the bonds
        self.update_zones(force=True)
        O.step()
        self.n_yade_bonds = self.count_bonds()
        if self.n_yade_bonds != self.pk.n_bonds:
            raise RuntimeError(f"YADE created {self.n_yade_bonds} bonds, glacier_setup found {self.pk.n_bonds}")
        self.iloop.physDispatcher.functors = [self.ip2_mindlin]
        self.ig2.interactionDetectionFactor = 1.0
        self.bo1.aabbEnlargeFactor = 1.0
        self.ice_mat.young = cfg.contact.young
        self.ice_mat.poisson = cfg.contact.poisson

    def _load_scene(self, path: str):
        O, w = self.O, self.w
        O.load(path)
        eng = list(O.engines)
        self.collider = eng[1]
        self.iloop = eng[2]
        self.newton = eng[-1]
        self.base_engines = eng[:3]
        self.bo1 = self.collider.boundDispatcher.functors[0]
        self.ig2 = self.iloop.geomDispatcher.functors[0]
        self.ip2_mindlin = self.iloop.physDispatcher.functors[0]
        self.law_coh, self.law_mindlin = self.iloop.lawDispatcher.functors[:2]
        self.ice_mat, self.bed_mat = O.materials[0], O.materials[1]
        for e in eng[3:-1]:
            if isinstance(e, w.LinearDragEngine):
                self.drag_engines[float(e.nu * 6.0 * math.pi * self.R)] = e
        self.dt = float(O.dt)
        self.dt_run = self._choose_dt(None)
        self.bed_ids = list(range(self.N, len(O.bodies)))

    def rekey_drag_engines(self) -> None:
        """After O.load: key the drag engines by the exact coefficients in ``drag_coef``.

        The key recovered from an engine's nu (C = 6 pi nu R) can differ from
        the original coefficient in the last bit; this maps it back so that
        re-binning reuses the same engines exactly as the uninterrupted run.
        """
        exact = np.unique(self.drag_coef[np.isfinite(self.drag_coef)])
        rekeyed = {}
        for v, eng in self.drag_engines.items():
            k = int(np.argmin(np.abs(exact - v))) if len(exact) else -1
            key = float(exact[k]) if k >= 0 and abs(exact[k] - v) <= 1e-12 * max(abs(v), 1.0) else v
            rekeyed[key] = eng
        self.drag_engines = rekeyed

    def restore_perm_forces(self, perm_force: np.ndarray) -> None:
        """Re-apply permanent forces (buoyancy and loads) after O.load, which does not keep them."""
        V = self.Vector3
        for i in np.flatnonzero(np.any(perm_force != 0, axis=1)):
            f = perm_force[i]
            self.O.forces.setPermF(int(i), V(float(f[0]), float(f[1]), float(f[2])))
        self.perm_force = perm_force.copy()

    # ------------------------------------------------------------------ build
    def _build_bed(self) -> list[int]:
        cfg, O, utils = self.cfg, self.O, self.utils
        if cfg.bed.kind == "none":
            return []
        if cfg.bed.kind == "flat":
            return [O.bodies.append(utils.wall(cfg.bed.z, axis=2, material=self.bed_mat))]
        g = self.pk.geometry
        # facets on a grid about one particle diameter fine (the bed seen by the particles)
        d = self.pk.diameter
        x0, x1 = g.x_range
        y0, y1 = g.y_range
        pad = 2.0 * d
        nx = max(int(math.ceil((x1 - x0 + 2 * pad) / d)), 1)
        ny = max(int(math.ceil((y1 - y0 + 2 * pad) / d)), 1)
        xs = np.linspace(x0 - pad, x1 + pad, nx + 1)
        ys = np.linspace(y0 - pad, y1 + pad, ny + 1)
        X, Y = np.meshgrid(xs, ys)
        Z = g.sample("bed", X, Y)
        facets = []
        for j in range(ny):
            for i in range(nx):
                a = (X[j, i], Y[j, i], Z[j, i])
                b = (X[j, i + 1], Y[j, i + 1], Z[j, i + 1])
                c = (X[j + 1, i + 1], Y[j + 1, i + 1], Z[j + 1, i + 1])
                e = (X[j + 1, i], Y[j + 1, i], Z[j + 1, i])
                facets.append(utils.facet([a, b, c], material=self.bed_mat, fixed=True))
                facets.append(utils.facet([a, c, e], material=self.bed_mat, fixed=True))
        return list(O.bodies.append(facets))

    def _set_engines(self):
        self.O.engines = self.base_engines + [self.drag_engines[k] for k in sorted(self.drag_engines)] + [self.newton]

    def _choose_dt(self, dt_override: float | None) -> float:
        cfg = self.cfg
        c_max = self.max_drag_coefficient()
        dt_drag = ph.drag_time_step_limit(self.mass, c_max)
        if dt_override is not None:
            return float(dt_override)
        if cfg.run.dt == "auto":
            dt = cfg.run.dt_safety * self.dt_critical
            if dt > dt_drag:
                self.log(f"time step limited by the drag (C dt/m <= 1): {dt:.4g} -> {dt_drag:.4g} s")
                dt = dt_drag
            return dt
        return float(cfg.run.dt)

    def max_drag_coefficient(self) -> float:
        """Largest drag coefficient any particle can get (kg/s)."""
        cfg, d = self.cfg, self.pk.diameter
        cb = cfg.drag.friction_scale * float(np.max(self.pk.geometry.friction)) * d * d if cfg.bed.kind != "none" else 0
        return max(cfg.drag.air * d * d, cfg.drag.water * d * d if cfg.water.enabled else 0.0, cb)

    # ------------------------------------------------------------------ state access
    def count_bonds(self) -> int:
        """Number of intact cohesive interactions in YADE (a loop: slow for big scenes)."""
        CohFrictPhys = self.w.CohFrictPhys
        return sum(1 for i in self.O.interactions if isinstance(i.phys, CohFrictPhys))

    def yade_bond_pairs(self) -> np.ndarray:
        """(K, 2) sorted particle pairs of YADE's intact bonds."""
        CohFrictPhys = self.w.CohFrictPhys
        pairs = [(min(i.id1, i.id2), max(i.id1, i.id2)) for i in self.O.interactions
                 if isinstance(i.phys, CohFrictPhys)]
        a = np.array(pairs, dtype=np.int64).reshape(-1, 2)
        return a[np.lexsort((a[:, 1], a[:, 0]))]

    def state(self) -> dict:
        """Bulk state of the particles (cached per step): pos, vel, angvel (N,3), ori (N,4) as (w,x,y,z)."""
        it = self.O.iter
        if self._state is not None and self._state_iter == it:
            return self._state
        vals = self.w.Subdomain().getStateValuesFromIds(self.ids)
        raw = np.fromiter(vals, dtype=float, count=13 * self.N).reshape(self.N, 13)
        self._state = dict(pos=raw[:, 0:3], vel=raw[:, 3:6], angvel=raw[:, 6:9],
                           ori=raw[:, [12, 9, 10, 11]])
        self._state_iter = it
        return self._state

    def write_velocities(self, vel: np.ndarray | None = None, angvel: np.ndarray | None = None) -> None:
        """Write velocities (N,3) and/or angular velocities back to YADE.

        Body by body through the State objects: Subdomain.setStateValuesFromIds
        (the bulk setter of YADE 2023.02a) leaks every float passed to it
        (measured 32 bytes per value per call), which exhausted 24 GB within
        5000 steps of the demo, so it is not used.
        """
        if self._states is None:
            self._states = [self.O.bodies[i].state for i in range(self.N)]
        V = self.Vector3
        if vel is not None and angvel is not None:
            for st, r in zip(self._states, np.hstack([vel, angvel]).tolist()):
                st.vel = V(r[0], r[1], r[2])
                st.angVel = V(r[3], r[4], r[5])
        elif vel is not None:
            for st, r in zip(self._states, vel.tolist()):
                st.vel = V(r[0], r[1], r[2])
        elif angvel is not None:
            for st, r in zip(self._states, angvel.tolist()):
                st.angVel = V(r[0], r[1], r[2])
        self._state_iter = -1

    def set_velocities(self, ids, vel) -> None:
        """Set the velocity of particles ``ids`` to ``vel`` ((3,) or (k,3)) m/s."""
        V = self.Vector3
        vel = np.broadcast_to(np.asarray(vel, dtype=float), (len(ids), 3))
        for i, v in zip(ids, vel):
            self.O.bodies[int(i)].state.vel = V(*map(float, v))
        self._state_iter = -1

    def block(self, ids, dofs: str) -> None:
        """Block degrees of freedom ('xyzXYZ' letters) of particles ``ids`` and zero their velocity there.

        YADE keeps a blocked component's velocity constant: set it afterwards
        (``set_velocities``) to prescribe a motion.
        """
        ids = np.asarray(list(ids), dtype=np.int64)
        mask = _dof_mask(dofs)
        V = self.Vector3
        for i in ids:
            st = self.O.bodies[int(i)].state
            st.blockedDOFs = dofs
            st.vel = V(*(float(v) * m for v, m in zip(st.vel, mask[:3])))
            st.angVel = V(*(float(v) * m for v, m in zip(st.angVel, mask[3:])))
        self.dof_free[ids] = mask
        self._state_iter = -1

    def set_loads(self, ids, force) -> None:
        """Constant external forces (N) on particles ``ids`` (added to buoyancy)."""
        self.loads[np.asarray(ids, dtype=np.int64)] = np.asarray(force, dtype=float)
        self._apply_perm_forces(np.asarray(ids, dtype=np.int64))

    def sum_force(self, ids, direction=(1.0, 0.0, 0.0)) -> float:
        """Total force (N) on bodies ``ids`` along ``direction`` at the last step."""
        return float(self.utils.sumForces([int(i) for i in ids], self.Vector3(*direction)))

    @property
    def time(self) -> float:
        return float(self.O.time)

    @property
    def iter(self) -> int:
        return int(self.O.iter)

    def advance(self, n: int = 1) -> None:
        """``n`` time steps of the full model: YADE's step, then the Python-side physics.

        After every step: viscous pair damping (damping.mode = "viscous");
        every ``drag.update_interval`` steps: drag levels and buoyancy; every
        ``fracture.check_interval`` steps (once fracture is on): the combined
        breakage rule.
        """
        O = self.O
        viscous = self.damping_mode == "viscous"
        damp_every = self.cfg.damping.interval
        zone_every = self.cfg.drag.update_interval
        check_every = self.cfg.fracture.check_interval
        for _ in range(n):
            O.step()
            it = O.iter
            if viscous and it % damp_every == 0:
                self.viscous_damping(damp_every)
            if it % zone_every == 0:
                self.update_zones()
                if viscous:
                    self.update_touching()
            if self.fracture_on and it % check_every == 0:
                self.check_breakage()

    @property
    def damping_mode(self) -> str:
        """The damping in use now: damping.mode, or "newton" while fast-settling."""
        return "newton" if self.fast_settling else self.cfg.damping.mode

    def set_settling(self, settling: bool) -> None:
        """Switch the fast-settle shortcut (settle.mode = "fast") on or off.

        While settling fast: dt = settle.dt_safety x critical step (within the
        drag limit) and YADE's non-viscous damping settle.newton; afterwards the
        run's own dt and damping. With settle.mode = "physical" nothing changes.
        """
        cfg = self.cfg
        fast = settling and cfg.settle.mode == "fast"
        self.fast_settling = fast
        if fast:
            dt = min(cfg.settle.dt_safety * self.dt_critical, ph.drag_time_step_limit(self.mass, self.max_drag_coefficient()))
            self.newton.damping = cfg.settle.newton
        else:
            dt = self.dt_run
            self.newton.damping = cfg.damping.newton if cfg.damping.mode == "newton" else 0.0
        if fast:
            self.log(f"fast settling until fracture.after_time: dt = {dt:.4g} s, non-viscous damping "
                     f"{cfg.settle.newton}")
        self.O.dt = self.dt = dt

    # ------------------------------------------------------------------ derived quantities
    def kinetic_energy(self) -> float:
        """Translational kinetic energy sum 1/2 m v^2 (J), seed eq. S3."""
        v = self.state()["vel"]
        return 0.5 * self.mass * float(np.einsum("ij,ij->", v, v))

    @property
    def box(self):
        """Current size of the periodic cell (m), None for an ordinary scene."""
        return None if self.periodic_cell is None else np.array(self.O.cell.size)

    def bond_strain(self) -> np.ndarray:
        """Axial strain of every bond (broken ones too: crevasse opening) (1)."""
        return ph.bond_strain(self.state()["pos"], self.bonds, self.length0, self.box)

    # ------------------------------------------------------------------ external forces
    def _apply_perm_forces(self, idx: np.ndarray) -> None:
        F = self.perm_force
        new = self.loads[idx].copy()
        new[:, 2] += ph.buoyancy_force(self.submerged[idx], self.mass, self.cfg.gravity.g,
                                       self.cfg.ice.density, self.cfg.water.density)
        changed = np.any(new != F[idx], axis=1)
        V = self.Vector3
        for i, f in zip(idx[changed], new[changed]):
            self.O.forces.setPermF(int(i), V(float(f[0]), float(f[1]), float(f[2])))
        F[idx] = new

    def update_zones(self, force: bool = False) -> None:
        """Re-bin drag levels and buoyancy from the current positions."""
        cfg = self.cfg
        t = time.perf_counter()
        pos = self.state()["pos"]
        x, y, z = pos[:, 0], pos[:, 1], pos[:, 2]
        g = self.pk.geometry
        # buoyancy
        if cfg.water.enabled:
            sub = ph.submerged_fraction(z, cfg.water.sea_level, self.pk.layer_spacing)
        else:
            sub = np.zeros(self.N)
        changed = np.flatnonzero(sub != self.submerged)
        self.submerged = sub
        if len(changed) or force:
            self._apply_perm_forces(np.arange(self.N) if force else changed)
        # drag levels
        d = self.pk.diameter
        bed_z = g.sample("bed", x, y) if cfg.bed.kind != "flat" else np.full(self.N, cfg.bed.z)
        cbed = cfg.drag.friction_scale * g.sample("friction", x, y) * d * d
        coef = self.drag_profile.quantized(z, bed_z, cbed, cfg.drag.levels)
        coef[self.immobile] = 0.0
        if force or np.any(coef != self.drag_coef):
            self._assign_drag(coef)
        self.timings["python"] += time.perf_counter() - t

    def _assign_drag(self, coef: np.ndarray) -> None:
        w = self.w
        order = np.argsort(coef, kind="stable")
        vals, starts = np.unique(coef[order], return_index=True)
        groups = np.split(order, starts[1:])
        wanted = {}
        for v, idx in zip(vals, groups):
            if v > 0:
                wanted[float(v)] = idx
        old = np.nan_to_num(self.drag_coef, nan=-1.0)
        rebuilt = False
        for v, idx in wanted.items():
            eng = self.drag_engines.get(v)
            if eng is None:
                eng = w.LinearDragEngine(ids=[int(i) for i in idx], nu=v / (6.0 * math.pi * self.R))
                self.drag_engines[v] = eng
                rebuilt = True
            elif np.any(old[idx] != v) or len(eng.ids) != len(idx):
                eng.ids = [int(i) for i in idx]
            eng.dead = False
        for v, eng in self.drag_engines.items():
            if v not in wanted and not eng.dead:
                eng.ids = []
                eng.dead = True
        if rebuilt:
            self._set_engines()
        self.drag_coef = coef

    # ------------------------------------------------------------------ damping
    def update_touching(self) -> None:
        """Recompute which broken bonds' particles touch (they keep the pair damping)."""
        touching = np.zeros(len(self.bonds), dtype=bool)
        if self.broken.any():
            pos = self.state()["pos"]
            k = np.flatnonzero(self.broken)
            dv = ph.bond_vectors(pos, self.bonds[k], self.box)
            touching[k] = np.einsum("ij,ij->i", dv, dv) < (self.pk.diameter ** 2)
        if not np.array_equal(touching, self.touching):
            self.touching = touching
            self._laplacian = None

    def _damped_pairs(self) -> np.ndarray:
        return self.bonds[~self.broken | self.touching]

    def _build_laplacian(self):
        from scipy.sparse import coo_matrix

        pairs = self._damped_pairs()
        i, j = pairs[:, 0], pairs[:, 1]
        n = self.N
        A = coo_matrix((np.ones(2 * len(pairs)), (np.concatenate([i, j]), np.concatenate([j, i]))), shape=(n, n)).tocsr()
        deg = np.asarray(A.sum(axis=1)).ravel()
        from scipy.sparse import diags

        L = (diags(deg) - A).tocsr()
        self._laplacian = (L, float(deg.max()) if len(deg) else 0.0)

    def viscous_damping(self, steps: int = 1) -> None:
        """Seed eq. S1 pair damping: dv_i = -dt/m sum_j C'(v_i - v_j), likewise for spin.

        Explicit update v <- v - (s dt C'/m) L v with the graph Laplacian L of
        bonded and touching pairs (momentum-conserving), applied once for the
        last ``steps`` = s time steps (``damping.interval``); split into n
        equal sub-steps so that (s dt C'/m) lambda_max(L) / n <= 1
        (lambda_max <= 2 max degree), which keeps it stable for any ratio.
        """
        t = time.perf_counter()
        if self._laplacian is None:
            self._build_laplacian()
        L, degmax = self._laplacian
        s = self.state()
        vel, ang = s["vel"].copy(), s["angvel"].copy()
        a = steps * self.dt * self.c_pair / self.mass
        b = steps * self.dt * self.c_rot / self.inertia
        free_v, free_w = self.dof_free[:, :3], self.dof_free[:, 3:]
        e0 = 0.5 * self.mass * np.einsum("ij,ij->", vel, vel) + 0.5 * self.inertia * np.einsum("ij,ij->", ang, ang)
        for arr, coef, free in ((vel, a, free_v), (ang, b, free_w)):
            nsub = max(1, int(math.ceil(coef * 2.0 * degmax)))
            c = coef / nsub
            for _ in range(nsub):
                arr -= c * (L @ arr) * free
        e1 = 0.5 * self.mass * np.einsum("ij,ij->", vel, vel) + 0.5 * self.inertia * np.einsum("ij,ij->", ang, ang)
        self.dissipated["viscous"] += e0 - e1
        self.write_velocities(vel, ang)
        self.timings["python"] += time.perf_counter() - t

    # ------------------------------------------------------------------ fracture
    def enable_fracture(self) -> None:
        """From now on bonds may break: tension by YADE (exact), the combined rule by check_breakage."""
        eps_c = self.cfg.fracture.strain_threshold
        CohFrictPhys = self.w.CohFrictPhys
        n = 0
        for inter in self.O.interactions:
            if isinstance(inter.phys, CohFrictPhys):
                inter.phys.normalAdhesion = inter.phys.kn * eps_c * self.pk.diameter
                n += 1
        self.fracture_on = True
        self._below_at_last_check = None
        self.log(f"t = {self.time:.4g} s: fracture enabled on {n} bonds (eps_c = {eps_c:g})")

    def check_breakage(self) -> int:
        """Apply the combined rule to intact bonds; returns the number broken now.

        Bonds YADE broke in pure tension since the last check are found among
        the candidates (load >= eps_c / 2) and recorded too; a full
        :meth:`reconcile_bonds` at each frame catches any that sprang back.
        """
        if not self.fracture_on:
            return 0
        t = time.perf_counter()
        cfg = self.cfg.fracture
        s = self.state()
        intact = np.flatnonzero(~self.broken)
        pairs = self.bonds[intact]
        eps = ph.bond_strain(s["pos"], pairs, self.length0[intact], self.box)
        rot = ph.relative_rotation(s["ori"], pairs, cfg.rotation_measure)
        load = ph.breakage_load(eps, rot, cfg.bending_weight)
        over = load >= cfg.strain_threshold
        cand = intact[(load >= 0.5 * cfg.strain_threshold) & ~over]
        # overload: bonds that were below eps_c at the previous check and are far above it now
        # (bonds already beyond eps_c when fracture is switched on simply break: not an overload)
        fresh = over & self._below_at_last_check[intact] if self._below_at_last_check is not None else None
        self._below_at_last_check = np.zeros(len(self.bonds), dtype=bool)
        self._below_at_last_check[intact[~over]] = True
        if fresh is not None and fresh.any():
            loads = load[fresh] / cfg.strain_threshold
            self.max_overload = max(self.max_overload, float(loads.max()))
            # a lone bond hit by an impact can jump far past eps_c within one interval; a check interval
            # that is too long shows as a typical (median) overload of many bonds breaking at one check
            if len(loads) >= 5:
                typical = float(np.median(loads))
                self.median_overload = max(self.median_overload, typical)
                if cfg.max_overload > 0 and typical > cfg.max_overload:
                    if self.dt > self.dt_critical:
                        # bonds stretched far past eps_c within a few steps at a step above the critical one:
                        # the integration is blowing up; say so rather than blame the check interval
                        raise UnstableError(
                            f"{len(loads)} bonds were stretched to {typical:.3g} x eps_c (median) within "
                            f"{cfg.check_interval} steps at t = {self.time:.6g} s (step {self.iter})", self._hint())
                    raise UnstableError(
                        f"{len(loads)} bonds were loaded to {typical:.2f} x eps_c (median) before the breakage check "
                        f"at t = {self.time:.6g} s (step {self.iter}): fracture.check_interval = "
                        f"{cfg.check_interval} steps is too long",
                        f"use a smaller fracture.check_interval (1 checks every step), or raise "
                        f"fracture.max_overload = {cfg.max_overload}")
        O, CohFrictPhys = self.O, self.w.CohFrictPhys
        newly = []
        for k in intact[over]:
            i, j = int(self.bonds[k, 0]), int(self.bonds[k, 1])
            inter = O.interactions[i, j] if O.interactions.has(i, j) else None
            if inter is not None and isinstance(inter.phys, CohFrictPhys):
                O.interactions.erase(i, j)
            newly.append(k)
        for k in cand:
            i, j = int(self.bonds[k, 0]), int(self.bonds[k, 1])
            if not O.interactions.has(i, j) or not isinstance(O.interactions[i, j].phys, CohFrictPhys):
                newly.append(k)
        if newly:
            newly = np.array(newly, dtype=np.int64)
            self.broken[newly] = True
            self.broken_time[newly] = self.time
            self._laplacian = None
        self.timings["python"] += time.perf_counter() - t
        return len(newly)

    def reconcile_bonds(self) -> int:
        """Compare the bookkeeping with YADE's intact bonds (full loop); returns bonds found broken."""
        if not self.fracture_on:
            return 0
        t = time.perf_counter()
        pairs = self.yade_bond_pairs()
        key = self.bonds[:, 0] * self.N + self.bonds[:, 1]
        alive = np.isin(key, pairs[:, 0] * self.N + pairs[:, 1])
        missing = np.flatnonzero(~alive & ~self.broken)
        if len(missing):
            self.broken[missing] = True
            self.broken_time[missing] = self.time
            self._laplacian = None
        self.timings["python"] += time.perf_counter() - t
        return len(missing)

    # ------------------------------------------------------------------ health
    def health_check(self, bounds_lo: np.ndarray, bounds_hi: np.ndarray) -> None:
        """Raise :class:`UnstableError` on NaN, runaway speed or particles leaving the domain."""
        s = self.state()
        pos, vel = s["pos"], s["vel"]
        if not (np.all(np.isfinite(pos)) and np.all(np.isfinite(vel))):
            raise UnstableError(f"non-finite positions or velocities at t = {self.time:.6g} s (step {self.iter})",
                                self._hint())
        vmax = float(np.sqrt(np.max(np.einsum("ij,ij->i", vel, vel)))) if self.N else 0.0
        if vmax > self.cfg.run.max_speed:
            raise UnstableError(f"a particle moves at {vmax:.3g} m/s > run.max_speed = {self.cfg.run.max_speed} m/s "
                                f"at t = {self.time:.6g} s (step {self.iter})", self._hint())
        out = np.any((pos < bounds_lo) | (pos > bounds_hi), axis=1)
        if out.any():
            raise UnstableError(f"{int(out.sum())} particles left the domain at t = {self.time:.6g} s "
                                f"(step {self.iter}; first: particle {int(np.argmax(out))})", self._hint())

    def _hint(self) -> str:
        ratio = self.dt / self.dt_critical
        if ratio > 1.0:
            return (f"dt = {self.dt:.4g} s is {ratio:.2f} x the critical step {self.dt_critical:.4g} s: "
                    'use run.dt = "auto" or a smaller run.dt')
        return (f"dt = {self.dt:.4g} s ({ratio:.2f} x critical): try a smaller run.dt_safety, "
                "more damping (damping.pair_ratio) or check the loads")
