"""The HiDEM model as a YADE scene: labelled engines, in the declared scheme, that advance the whole model.

One :class:`Simulation` per process (YADE has one scene per process). It turns
a validated :class:`~glacier_setup.config.Config` and a
:class:`~glacier_setup.packing.Packing` into a YADE scene whose ``O.engines``
hold every term of the model (:mod:`yade_scripts.model.terms`), in the order
of the declared scheme (:data:`yade_scripts.model.scheme.SCHEME`), so that
``O.step()``, ``O.run()``, YADE's GUI, a ``yade -x`` script or a yade-batch job
on the scene all advance the same model. The engine table of the default
configuration, derived from the scheme, is in docs/model.md (``hidem check
--engines`` prints any configuration's).

The PyRunners of the ``start`` and ``monitors`` groups see the state after
the previous step: positions x_n, half-step velocities v_(n-1/2), time t_n =
``O.time``, ``O.iter`` = n completed steps. All PyRunners share one bulk read
of that state per step (:mod:`yade_scripts.model.state`). Their commands call
:func:`engine_call`, which finds the term in the running Simulation; after
``O.load`` the checkpoint module (:mod:`yade_scripts.model.checkpoint`)
rebuilds the Simulation around the loaded scene and restores the terms'
Python state.

The scene holds what the terms share: the time-step plan ``plan``
(:mod:`glacier_setup.timeplan`), the events ``events``
(:mod:`yade_scripts.model.events`), the bond ledger ``bonds``, the series
``series``, the dissipated energies ``dissipated`` and the last healthy state
``last_good`` (:mod:`yade_scripts.model.records`), and the output ``sink``.

:class:`ModelPlan` holds everything that needs no YADE (stiffness, masses,
the time-step plan, the terms and their engine descriptions), so ``hidem check
--engines`` can print the engine list without building a scene.
"""
from __future__ import annotations

import math
import os
import sys
import time

import numpy as np

from glacier_setup import physics as ph
from glacier_setup import timeplan
from glacier_setup.config import Config
from glacier_setup.packing import Packing

from . import scheme
from .errors import UnstableError
from .events import Events
from .records import BondLedger, EnergyLedger
from .terms.base import EngineInfo
from .yadeenv import load_yade

__all__ = ["ModelPlan", "Simulation", "UnstableError", "engine_call"]

#: advance() steps with O.step() up to this many steps and with YADE's own loop (O.run) beyond
RUN_THRESHOLD = 200

_SAID: set = set()   # notes about the engines already said in this process (said once)


def engines_choice(cfg: Config) -> tuple[bool, str]:
    """(compiled, note): whether this configuration runs on the compiled engines, and why not when it does not.

    ``model.engines = "compiled"`` uses the plugin (:mod:`yade_scripts.model.plugin`) when it is built, passed
    its ABI check and matches the installed YADE, and the configuration needs nothing only the Python engines
    have (``damping.scheme = "velocity_update"``); otherwise the Python engines run and ``note`` says why.
    """
    if cfg.model.engines == "python":
        return False, ""
    if cfg.damping.mode == "viscous" and cfg.damping.scheme == "velocity_update":
        return False, ('damping.scheme = "velocity_update" exists in the Python engines only: using them '
                       '(model.engines = "compiled" asked for the compiled ones)')
    from . import plugin

    ok, why = plugin.status()
    if not ok:
        return False, f"the compiled engines are not usable ({why}): using the Python engines"
    return True, ""


def say_once(note: str, log) -> None:
    """Log ``note`` once per process (the engines' fallback is said once, not per scene)."""
    if note and note not in _SAID:
        _SAID.add(note)
        log(note)

_CURRENT = None   # the Simulation whose engines are in O.engines


def engine_call(label: str) -> None:
    """What every model PyRunner runs: the work of the term registered under ``label``.

    A failure is kept on the Simulation (``failure``) and re-raised, which stops
    YADE's loop; :meth:`Simulation.advance` turns YADE's RuntimeError back into
    the original exception.
    """
    sim = _CURRENT
    if sim is None:
        raise RuntimeError(f"engine {label!r} belongs to a HiDEM model that is not loaded in this process: open the "
                           "scene with yade_scripts.model.checkpoint.open_checkpoint(DIR) (a run folder) instead of "
                           "O.load")
    try:
        sim.handlers[label]()
    except BaseException as exc:
        sim.failure = exc
        if isinstance(exc, UnstableError) and os.environ.get("HIDEM_DEBUG") != "1":
            _quiet_report(exc)
        raise


def _quiet_report(exc: BaseException) -> None:
    """Keep YADE from printing the traceback of the model's own stop (an UnstableError the runner reports in one
    line, exit code 3): its PyRunner prints it through sys.excepthook and its thread runner logs it again.
    Undone by :func:`_loud_report` after the step (HIDEM_DEBUG=1 keeps both)."""
    global _hook
    from yade import log as ylog

    if _hook is None:
        _hook = sys.excepthook
        sys.excepthook = lambda t, v, tb: None if v is exc else _hook(t, v, tb)
    for name in _QUIET_LOGGERS:
        ylog.setLevel(name, 0)


def _loud_report() -> None:
    """Undo :func:`_quiet_report`."""
    global _hook
    if _hook is None:
        return
    from yade import log as ylog

    sys.excepthook, _hook = _hook, None
    for name in _QUIET_LOGGERS:
        ylog.unsetLevel(name)


#: YADE's loggers that report a failing engine a second time (YADE 2023.02a)
_QUIET_LOGGERS = ("ThreadRunner", "yadeWrapper.cpp")
_hook = None


def _dof_mask(dofs: str) -> np.ndarray:
    """(6,) array: 0 for the blocked degrees of freedom named in ``dofs`` ('xyzXYZ'), 1 elsewhere."""
    return np.array([0.0 if c in dofs else 1.0 for c in "xyzXYZ"])


class ModelPlan:
    """Everything about the model that needs no YADE: numbers, boundary sets, the time-step plan, the terms.

    Parameters
    ----------
    cfg : Config
    packing : Packing
    periodic_cell : (3,) array, optional
        Size (m) of a periodic cell (validation of bulk elastic constants).
    log : callable, optional
        ``log(message)`` for one-line messages.
    dt : float, optional
        Override the fracture phase's step (s).
    plan : TimePlan, optional
        The time-step plan when the caller has it already (:func:`glacier_setup.timeplan.plan`).
    compiled : bool, optional
        Describe the scene as the compiled (True) or the Python (False) engines would run it, whatever is built
        here (the docs' tables); default: :func:`engines_choice`.
    """

    def __init__(self, cfg: Config, packing: Packing, periodic_cell=None, log=None, dt: float | None = None,
                 plan: timeplan.TimePlan | None = None, compiled: bool | None = None):
        self.cfg = cfg
        self.pk = packing
        self.periodic_cell = None if periodic_cell is None else np.asarray(periodic_cell, dtype=float)
        self.log = log or (lambda msg: None)
        d = packing.diameter
        self.R = 0.5 * d
        self.N = packing.n_particles
        self.mass = packing.mass
        self.inertia = ph.sphere_inertia(self.mass, d)
        self.stiff = ph.beam_stiffness(cfg.ice.young, d, cfg.bonds.beam_width, packing.lattice, cfg.ice.modulus_of)
        self.compiled, self.engines_note = engines_choice(cfg) if compiled is None else (bool(compiled), "")
        self.plan = plan if plan is not None and dt is None else timeplan.plan(cfg, packing, dt, self.compiled)
        for note in self.plan.notes:
            self.log(note)
        self.dt_critical = self.plan.dt_critical
        self.dt_run = self.plan.dt_fracture
        # held particles: the upstream band (boundary.upstream_dofs blocked; with boundary.upstream = "dashpot"
        # none, the boundary term's dashpots take its place) and, with lateral = "fixed", the margins (all
        # blocked); self.fixed marks them all (run.h5 /particles/fixed)
        upstream = packing.sets["fixed"].copy() if cfg.boundary.upstream == "held" else np.zeros(self.N, bool)
        self.margin = packing.sets["margin"] & ~upstream
        lateral_fixed = self.margin.copy() if cfg.boundary.lateral == "fixed" else np.zeros(self.N, bool)
        self.fixed = upstream | lateral_fixed
        self.blocked = {"upstream": (upstream, cfg.boundary.upstream_dofs), "lateral": (lateral_fixed, "xyzXYZ")}
        # degrees of freedom the Python-side terms may change (x y z, then rotations X Y Z)
        self.dof_free = np.ones((self.N, 6))
        self.dof_free[upstream] *= _dof_mask(cfg.boundary.upstream_dofs)
        self.dof_free[lateral_fixed] = 0.0
        if cfg.boundary.lateral == "slip":
            self.dof_free[self.margin] *= _dof_mask("yXZ")
        # what the terms share (module docstring)
        self.events = Events()
        self.bonds = BondLedger(packing.n_bonds, self.events)
        self.dissipated = EnergyLedger()
        self.laws = {}          # the compiled laws of the contacts (beam, mindlin), shared with damping and breakage
        self.bed_grid = None    # the compiled engines' bed raster (HidemBedGrid), shared by drag and the bed spring
        self.last_good = None
        self.sink = None
        # the terms, one per module named in the scheme, in the order of their first slot
        self.terms = [scheme.term_class(name)(self) for name in scheme.term_names()]
        self.term = {t.name: t for t in self.terms}
        for t in self.terms:
            setattr(self, t.name, t)

    def engine_plan(self) -> list[EngineInfo]:
        """The labelled engines of the scene in ``O.engines`` order, from the scheme (``hidem check --engines``)."""
        return [row for group, slot, name in scheme.SCHEME for row in self.term[name].info_for(group, slot)]


class Simulation(ModelPlan):
    """A YADE scene for one configuration (see the module docstring).

    Parameters
    ----------
    cfg : Config
    packing : Packing
    dt : float, optional
        Override the fracture phase's step (s); default from the time-step plan.
    track_energy : bool
        Switch on YADE's energy tracking (``O.trackEnergy``).
    log : callable, optional
        ``log(message)`` for one-line messages.
    periodic_cell : (3,) array, optional
        Make the scene a periodic cell of this size (m); bonds across the faces come from the packing.
    scene_file : path, optional
        Load this ``O.save`` file instead of building (:mod:`yade_scripts.model.checkpoint` restores the rest).
    """

    #: advance() is running YADE's own loop (O.run), so an engine's pause is YADE's stop target (request_pause)
    _looping = False

    def __init__(self, cfg: Config, packing: Packing, dt: float | None = None, track_energy: bool = False,
                 log=None, periodic_cell=None, scene_file=None):
        global _CURRENT
        super().__init__(cfg, packing, periodic_cell, log, dt)
        t0 = time.perf_counter()
        if self.compiled:
            self._activate_plugin()
        say_once(self.engines_note, self.log)
        self.yade = load_yade(cfg.run.threads)
        if self.compiled and not hasattr(self.yade.wrapper, "Law2_ScGeom6D_CohFrictPhys_HidemBeam"):
            raise RuntimeError("the compiled engines were activated but YADE did not load them "
                               "(yade_scripts/model/plugin: check the prefix)")
        from yade import O, utils, wrapper as w  # noqa: N812
        from yade.minieigenHP import Vector3

        self.O, self.utils, self.w, self.Vector3 = O, utils, w, Vector3
        self.failure = None
        self.pause_requested = False
        self.timings = dict(build=0.0)
        if scene_file is None:
            O.reset()
            self._build(track_energy)
        else:
            O.load(str(scene_file))
            self._attach()
        self.timings["build"] = time.perf_counter() - t0
        _CURRENT = self
        if scene_file is None:
            self._bond()
            self.log(f"scene: {self.N} particles, {packing.n_bonds} bonds, dt = {self.dt:.4g} s "
                     f"(critical {self.dt_critical:.4g} s, {self.plan.governing}), built in "
                     f"{self.timings['build']:.2f} s")

    # ------------------------------------------------------------------ build
    def _build(self, track_energy) -> None:
        cfg, O, utils, R = self.cfg, self.O, self.utils, self.R
        self.contacts.build()   # the ice material and the interaction loop, before the particles
        if self.periodic_cell is not None:
            if cfg.bed.kind != "none":
                raise ValueError("a periodic cell needs bed.kind = \"none\"")
            O.periodic = True
            O.cell.setBox(*map(float, self.periodic_cell))
        O.bodies.append([utils.sphere((float(x), float(y), float(z)), R, material=self.contacts.ice_mat)
                         for x, y, z in self.pk.positions])
        for mask, dofs in self.blocked.values():
            for i in np.flatnonzero(mask):
                O.bodies[int(i)].state.blockedDOFs = dofs
        if cfg.boundary.lateral == "slip":
            for i in np.flatnonzero(self.margin):
                O.bodies[int(i)].state.blockedDOFs = "yXZ"
        self.state = self._state_layer()
        if self.compiled:
            self.bed_grid = self._bed_grid()
        for t in self.terms:
            if t is not self.contacts:
                t.build()
        self._connect()
        if track_energy:
            O.trackEnergy = True
        self.dt = self.dt_run
        O.dt = self.dt
        if not self.compiled:   # buoyancy and drag from the initial positions (the drag levels before the first step)
            self.buoyancy.run(force=True)
            self.drag.run(force=True)
        self.assemble()

    def _activate_plugin(self) -> None:
        """Point YADE at the compiled engines before it is imported; fall back (said once) where that fails."""
        from . import plugin

        try:
            plugin.activate()
        except RuntimeError as exc:
            if "already imported" not in str(exc):
                raise
            self.compiled = False
            self.engines_note = (f"the compiled engines cannot be loaded in this process ({exc}): using the Python "
                                 "engines")
            for t in self.terms:
                t.compiled = False

    @property
    def engines_kind(self) -> str:
        """"compiled" or "python": which engines run this scene."""
        return "compiled" if self.compiled else "python"

    def _connect(self) -> None:
        """The PyRunners' handlers and the terms' event subscriptions (after build or relink)."""
        self.events.clear()
        self.handlers = {lab: t.handler(lab) for t in self.terms for lab in t.labels}
        for t in self.terms:
            t.subscribe(self.events)

    def _bond(self) -> None:
        """Step 0 creates the bonds; then contacts turn Hertz-Mindlin and the first phase begins."""
        self.O.step()
        self.state.invalidate()
        n = self.count_bonds()
        if n != self.pk.n_bonds:
            raise RuntimeError(f"YADE created {n} bonds, glacier_setup found {self.pk.n_bonds}")
        self.n_yade_bonds = n
        self.contacts.after_bonding()
        self.phase.begin()

    def _attach(self) -> None:
        """After O.load: find every term's engines by label (their Python state comes from the checkpoint)."""
        by_label = {e.label: e for e in self.O.engines if e.label}
        self.contacts.relink(by_label)   # first, as in _build: the laws it shares are the others' to configure
        for t in self.terms:
            if t is not self.contacts:
                t.relink(by_label)
        self.state = self._state_layer()
        self._connect()
        self.dt = float(self.O.dt)

    def _bed_grid(self):
        """The bed (m) and friction (Pa s/m) rasters for the compiled drag and bed spring (HidemBedGrid: bilinear,
        clamped at the edges, as glacier_setup.geometry.bilinear); a flat bed at bed.z for bed.kind = "flat"."""
        cfg, g = self.cfg, self.pk.geometry
        grid = self.w.HidemBedGrid()
        x, y = np.asarray(g.x, float), np.asarray(g.y, float)
        grid.x0, grid.dx, grid.nx = float(x[0]), float(x[1] - x[0]) if len(x) > 1 else 1.0, int(len(x))
        grid.y0, grid.dy, grid.ny = float(y[0]), float(y[1] - y[0]) if len(y) > 1 else 1.0, int(len(y))
        if cfg.bed.kind == "flat":
            grid.bed, grid.bedZ = [], float(cfg.bed.z)
        else:
            grid.bed = np.asarray(g.bed, float).ravel().tolist()
        grid.friction = np.asarray(g.friction, float).ravel().tolist()
        return grid

    @property
    def newton(self):
        """YADE's NewtonIntegrator of the scene."""
        return self.integrator.newton

    @property
    def bed_ids(self) -> list[int]:
        """YADE ids of the bed's bodies (the Hertz bed's wall or facets; none with the bed spring)."""
        return self.bed.bed_ids

    def _state_layer(self):
        from .state import StateLayer

        return StateLayer(self.O, self.w, self.N, self.log)

    def assemble(self) -> None:
        """Put the engines into ``O.engines`` in the declared scheme's order (:mod:`.scheme`)."""
        self.O.engines = [e for group, slot, name in scheme.SCHEME for e in self.term[name].engines_for(group, slot)]

    def reconfigure(self) -> None:
        """After loading a checkpoint under another configuration: its engine schedules, order and thresholds."""
        periods = {lab: p for t in self.terms for lab, p in t.periods().items()}
        for e in self.O.engines:
            if e.label in periods:
                e.iterPeriod = int(periods[e.label])
        self.assemble()
        if self.breakage.fracture_on:
            self.breakage.apply_adhesion()
        self.output.replan_soon()
        self.phase.engine.iterPeriod = 1

    def attach_sink(self, sink) -> None:
        """Send frames and series to ``sink`` (a :class:`postprocess.runfolder.RunWriter`) from the next step."""
        self.sink = sink
        self.output.replan_soon()

    def engine_table(self) -> list[EngineInfo]:
        """The engines actually in ``O.engines`` (label, class, period), described by their terms."""
        plan = {i.label: i for i in self.engine_plan()}
        rows = []
        for e in self.O.engines:
            cls = type(e).__name__
            if cls == "LinearDragEngine":
                what = f"drag level C = {6 * math.pi * e.nu * self.R:.4g} kg/s, {len(e.ids)} particles" + \
                       (" (idle)" if e.dead else "")
                rows.append(EngineInfo(e.label, cls, 1, what, "forces"))
                continue
            info = plan.get(e.label)
            period = info.period if info else int(getattr(e, "iterPeriod", 1) or 1)
            what = info.what if info else ""
            if getattr(e, "dead", False) and cls == "PyRunner":
                what += " [switched off now]"
            rows.append(EngineInfo(e.label, cls, period, what, info.group if info else ""))
        return rows

    # ------------------------------------------------------------------ stepping
    def advance(self, n: int = 1, stop=None) -> None:
        """``n`` steps of the whole model (every engine of ``O.engines``).

        Small counts step in this thread (``O.step()``, checking ``stop()``
        after every step); larger ones run YADE's own loop (``O.run(n)``) while
        this thread polls it every 2 ms (``O.run(n, True)`` waits in steps of
        40 ms). Both run the same engines. A model engine that asks for a pause
        (the phase switch, for the runner: :meth:`request_pause`) ends the
        advance after the step it runs in; ``stop()`` (a signal arrived) ends
        the ``O.step()`` form after the current step and the loop form at the
        end of its ``n`` steps. A failure raised by a model engine
        (UnstableError, ...) is re-raised as itself.

        Why the loop form is never paused from outside: YADE 2023.02a's
        ``O.pause()`` only clears the loop's flag (core/ThreadRunner.cpp,
        ``ThreadRunner::stop``), and ``O.running``/``O.wait()`` read that flag, so
        they report the loop stopped while its thread is still inside the step.
        Whatever this thread did next (draining the broken bonds, writing a
        checkpoint, starting the next ``O.run``) raced that step: a run's breaks
        could be lost from the damped pairs and its trajectory depended on the
        timing. The pause asked for by an engine is instead YADE's own stop
        target, ``O.stopAtIter`` = this step + 1, which YADE checks after the
        whole step (core/SimulationFlow.cpp, ``singleAction``), and the loop's
        flag then falls only once the step is complete.
        """
        self.state.invalidate()
        self.pause_requested = False
        self.failure = None
        O = self.O
        target = O.iter + int(n)
        try:
            if n <= RUN_THRESHOLD:
                for _ in range(n):
                    O.step()
                    if self.pause_requested or (stop is not None and stop()):
                        break
            else:
                self._looping = True
                O.run(int(n))
                while O.running:
                    time.sleep(0.002)
                O.wait()
        except RuntimeError:
            pass  # YADE's report of a failing engine; the failure itself is raised below
        finally:
            self._looping = False
            self.state.invalidate()
            _loud_report()
        # O.wait() does not re-raise an engine's exception once the loop has already stopped: look ourselves
        exc, self.failure = self.failure, None
        if exc is not None:
            raise exc
        if O.iter < target and not (self.pause_requested or (stop is not None and stop())):
            raise RuntimeError(f"YADE's loop stopped at step {O.iter}, {target - O.iter} steps before the end of "
                               "this advance: an engine failed (see YADE's messages above)")

    def request_pause(self) -> None:
        """Called by an engine (in YADE's loop thread, during step ``O.iter``): end the current advance() after this
        step. In YADE's loop that is its stop target ``O.stopAtIter`` (see :meth:`advance` for why not ``O.pause()``)."""
        self.pause_requested = True
        if self._looping:
            self.O.stopAtIter = self.O.iter + 1

    def set_dt(self, dt: float) -> None:
        """Change the time step (s) and emit ``step_changed`` (the engines that follow simulated time re-plan)."""
        self.O.dt = self.dt = float(dt)
        self.events.emit("step_changed", dt=self.dt)

    # ------------------------------------------------------------------ derived quantities
    @property
    def time(self) -> float:
        return float(self.O.time)

    @property
    def iter(self) -> int:
        return int(self.O.iter)

    @property
    def box(self):
        """Current size of the periodic cell (m), None for an ordinary scene."""
        return None if self.periodic_cell is None else np.array(self.O.cell.size)

    @property
    def broken(self) -> np.ndarray:
        """(M,) bool, bonds broken so far (the bond ledger, brought up to date)."""
        self.bonds.sync()
        return self.bonds.broken

    @property
    def broken_time(self) -> np.ndarray:
        """(M,) s, when each bond broke (NaN: intact)."""
        return self.bonds.broken_time

    @property
    def fracture_on(self) -> bool:
        return self.breakage.fracture_on

    @property
    def law_coh(self):
        return self.contacts.law_coh

    def kinetic_energy(self) -> float:
        """Translational kinetic energy sum 1/2 m v^2 (J), seed eq. S3."""
        v = self.state.get().vel
        return 0.5 * self.mass * float(np.einsum("ij,ij->", v, v))

    def bond_strain(self) -> np.ndarray:
        """Axial strain of every bond (broken ones too: crevasse opening) (1)."""
        return ph.bond_strain(self.state.get().pos, self.pk.bonds, self.pk.length0, self.box)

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

    def sum_force(self, ids, direction=(1.0, 0.0, 0.0)) -> float:
        """Total force (N) on bodies ``ids`` along ``direction`` at the last step."""
        return float(self.utils.sumForces([int(i) for i in ids], self.Vector3(*direction)))

    def hint(self) -> str:
        """What to change when the run blew up at this step."""
        ratio = self.dt / self.dt_critical
        if ratio > 1.0:
            return (f"dt = {self.dt:.4g} s is {ratio:.2f} x the critical step {self.dt_critical:.4g} s: "
                    'use run.dt = "auto" or a smaller run.dt')
        return (f"dt = {self.dt:.4g} s ({ratio:.2f} x critical): try a smaller run.dt_safety, "
                "more damping (damping.pair_ratio) or check the loads")

    # ------------------------------------------------------------------ driving a scene (experiments)
    def set_velocities(self, ids, vel) -> None:
        """Set the velocity of particles ``ids`` to ``vel`` ((3,) or (k,3)) m/s."""
        V = self.Vector3
        vel = np.broadcast_to(np.asarray(vel, dtype=float), (len(ids), 3))
        for i, v in zip(ids, vel):
            self.O.bodies[int(i)].state.vel = V(*map(float, v))
        self.state.invalidate()

    def set_angular_velocity(self, i: int, omega) -> None:
        """Set the angular velocity (rad/s) of particle ``i``."""
        self.O.bodies[int(i)].state.angVel = self.Vector3(*map(float, omega))
        self.state.invalidate()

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
        self.state.invalidate()

    def set_loads(self, ids, force) -> None:
        """Constant external forces (N) on particles ``ids`` (added to buoyancy)."""
        self.buoyancy.set_loads(ids, force)

    def enable_fracture(self) -> None:
        """Let bonds break from now on (normally the phase switch does this at fracture.after_time)."""
        self.breakage.enable()

    def reconcile_bonds(self) -> int:
        return self.breakage.reconcile()

    def cut_bonds(self, mask: np.ndarray) -> None:
        """Remove the bonds in ``mask`` before loading (a notch); they count as broken."""
        self.breakage.cut(mask)

    def update_zones(self) -> None:
        """Re-evaluate buoyancy and drag levels from the positions now (normally their engines do)."""
        self.state.invalidate()
        self.buoyancy.run(force=True)
        self.drag.run(force=True)

    def health_check(self, bounds_lo: np.ndarray, bounds_hi: np.ndarray) -> None:
        """Raise :class:`UnstableError` on NaN, runaway speed or particles outside the given box."""
        self.state.invalidate()
        self.health.check((bounds_lo, bounds_hi))


#: the markers around the generated engine table in docs/model.md
TABLE_BEGIN, TABLE_END = "<!-- engine table: begin (generated) -->", "<!-- engine table: end -->"


def engine_table_markdown(config_path="configs/demo.toml") -> str:
    """The engine tables of a configuration with the compiled and with the Python engines, as docs/model.md
    shows them (no YADE needed): regenerate with
    ``python -c "from yade_scripts.model.scene import write_engine_table; write_engine_table()"``."""
    from glacier_setup.config import load_config
    from glacier_setup.packing import build_packing

    cfg = load_config(config_path)
    pk = build_packing(cfg)
    out = []
    for compiled, title in ((True, "compiled engines (`model.engines = \"compiled\"`, the default)"),
                            (False, "Python engines (`model.engines = \"python\"`, the readable reference)")):
        out += [f"With the {title}:", "", scheme.table_markdown(ModelPlan(cfg, pk, compiled=compiled).engine_plan()),
                ""]
    return "\n".join(out).rstrip()


def write_engine_table(doc="docs/model.md", config_path="configs/demo.toml") -> None:
    """Rewrite the generated engine table between the markers of ``doc``."""
    from pathlib import Path

    p = Path(doc)
    text = p.read_text()
    a, b = text.index(TABLE_BEGIN) + len(TABLE_BEGIN), text.index(TABLE_END)
    p.write_text(text[:a] + "\n" + engine_table_markdown(config_path) + "\n" + text[b:])
