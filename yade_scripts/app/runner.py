"""The two-phase run (settle, then fracture), its run folder, checkpoints and resume.

``run_new`` / ``run_resume`` are what ``hidem run`` calls. A run:

1. builds the packing (``glacier_setup``) and checks the time step before any
   folder is created (bad input never leaves a folder that looks complete);
2. writes ``config.resolved.toml``, ``manifest.json`` (``completed: false``)
   and starts ``log.txt`` with the scene's engine list;
3. advances the model with ``O.run(n, True)`` in chunks of about a second of
   wall time: every term of the model is an engine in ``O.engines``
   (:mod:`yade_scripts.model.scene`), including the settle -> fracture switch
   at ``fracture.after_time``, the series every ``series_interval`` and the
   frames every ``output_interval``; between chunks the runner updates the
   progress display and the manifest, writes checkpoints and reacts to
   signals (a signal ends the run after the chunk in progress, at most about
   a second later: YADE's loop is never paused from outside, see
   :meth:`yade_scripts.model.scene.Simulation.advance`); the final frame is
   written after the last step;
4. watches for numerical failure (NaN, runaway speed, particles leaving the
   domain): saves the frames so far plus the last good state, marks the run
   ``failed`` with a reason and a hint, exit code 3;
5. writes checkpoints every ``run.checkpoint_interval`` s of wall time and on
   SIGTERM/SIGINT (then exits with 128 + signal number), keeping the newest and
   the one before it; ``--resume`` continues from the newest usable checkpoint
   (a corrupted one falls back to the previous; equal to the uninterrupted run
   to round-off: YADE rebuilds its interaction container in another order on
   load);
6. is ``completed`` only when it reached run.duration with a finite state
   (:func:`completion_problem`); a run that fails while it is set up removes
   the folder it created.

Exit codes: 0 done, 2 bad input, 3 the run stopped itself, 128+N interrupted by signal N.
"""
from __future__ import annotations

import contextlib
import json
import logging
import math
import os
import platform
import shutil
import signal
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from glacier_setup.config import Config, ConfigError
from glacier_setup.geometry import GeometryError
from glacier_setup.packing import Packing, build_packing
from postprocess.runfolder import (RUN_FOLDER_ENTRIES, RunFolder, RunWriter, atomic_write_text, check_replaceable,
                                   check_writable, is_run_manifest, read_manifest, remove_run_folder, run_alive,
                                   write_manifest, write_pid)

from ..model import revision

EXIT_OK, EXIT_INPUT, EXIT_UNSTABLE = 0, 2, 3
PROJECT_ROOT = Path(__file__).resolve().parents[2]


class RunError(Exception):
    """A problem with the run request (exit code 2), e.g. the folder exists."""


# --------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------

def git_commit() -> dict:
    """The project's git commit and whether the work tree has local changes."""
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=PROJECT_ROOT, capture_output=True, text=True,
                              timeout=10)
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=PROJECT_ROOT,
                               capture_output=True, text=True, timeout=10)
        if head.returncode == 0:
            return dict(commit=head.stdout.strip(), dirty=bool(dirty.stdout.strip()))
    except (OSError, subprocess.TimeoutExpired):
        pass
    return dict(commit="unknown", dirty=None)


def versions() -> dict:
    import h5py
    import scipy

    import glacier_setup
    from ..model.yadeenv import yade_version

    return dict(python=platform.python_version(), numpy=np.__version__, scipy=scipy.__version__,
                h5py=h5py.__version__, yade=yade_version(), hidem=glacier_setup.__version__,
                platform=platform.platform())


def map_attrs(geom) -> dict:
    """run.h5 attributes that place the model frame on the input's map (postprocess.gis reads them).

    ``crs`` (WKT, "" unknown), ``map_turned`` (the model's x, y = the map's y, -x), ``map_grid`` = [x0, dx, nx,
    y0, dy, ny] of the input grid's nodes in the map frame (m; absent for synthetic scenes).
    """
    out = dict(crs=geom.crs or "", map_turned=bool(geom.map_turned))
    if geom.map_grid is not None:
        (x0, dx, nx), (y0, dy, ny) = geom.map_grid
        out["map_grid"] = np.array([x0, dx, nx, y0, dy, ny], dtype=float)
    return out


def precheck(cfg: Config, packing: Packing):
    """The run's time-step plan (glacier_setup.timeplan), checked (raises ConfigError with a clear message)."""
    from glacier_setup import timeplan

    from ..model.scene import engines_choice

    tp = timeplan.plan(cfg, packing, explicit_damping=engines_choice(cfg)[0])
    dt_c = tp.dt_critical
    if cfg.run.dt != "auto" and cfg.run.dt > dt_c and not cfg.run.allow_unstable_dt:
        raise ConfigError(
            f"run.dt = {cfg.run.dt:g} s is {cfg.run.dt / dt_c:.2f} x the critical time step {dt_c:.4g} s of "
            f"{packing.diameter} m particles (set by the {tp.governing}; E = {cfg.ice.young:g} Pa): the run would "
            f"blow up. Use run.dt <= {dt_c:.4g} (or \"auto\"); set run.allow_unstable_dt = true only to study the "
            "instability")
    if cfg.run.duration < tp.dt_fracture:
        raise ConfigError(f"run.duration = {cfg.run.duration:g} s is shorter than one time step ({tp.dt_fracture:.4g} s): "
                          "the run would make no step; make run.duration longer")
    return tp


def _logger(run_dir: Path, quiet: bool) -> logging.Logger:
    log = logging.getLogger(f"hidem.run.{run_dir}")
    log.handlers.clear()
    log.setLevel(logging.INFO)
    log.propagate = False
    fh = logging.FileHandler(run_dir / "log.txt", encoding="utf-8")
    fh.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
    log.addHandler(fh)
    if not quiet:
        sh = logging.StreamHandler(sys.stderr)
        sh.setFormatter(logging.Formatter("[hidem] %(message)s"))
        log.addHandler(sh)
    return log


class _Signals:
    """Turn SIGTERM/SIGINT into a flag the time loop checks between chunks."""

    def __init__(self):
        self.received = None
        self._old = {}

    def __enter__(self):
        for s in (signal.SIGTERM, signal.SIGINT):
            self._old[s] = signal.signal(s, self._handle)
        return self

    def _handle(self, signum, frame):
        self.received = signum

    def __exit__(self, *exc):
        for s, h in self._old.items():
            signal.signal(s, h)


def format_duration(seconds: float) -> str:
    """A wall-clock duration for people: "45 s", "3 min 20 s", "2 h 05 min" ("?" when unknown)."""
    if not math.isfinite(seconds) or seconds < 0:
        return "?"
    if seconds >= 1000 * 86400.0:
        return f"{seconds / 3.15576e7:.3g} years"
    s = int(round(seconds))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {(s % 3600) // 60:02d} min"


class Progress:
    """Progress of a run: a one-line bar on a terminal, plain lines otherwise and always in log.txt.

    The ETA is the remaining steps of each phase at its own step (the time-step plan's
    :meth:`~glacier_setup.timeplan.TimePlan.remaining_steps`) over the measured step rate
    (smoothed over the recent chunks). Plain lines come every 5 % of the simulated
    time or every minute of wall time, whichever is first.
    """

    EVERY_PCT = 5
    EVERY_WALL = 60.0

    def __init__(self, plan, enabled: bool = True, log: logging.Logger | None = None):
        self.plan = plan
        self.total, self.enabled, self.log = plan.duration, enabled, log
        self.tty = sys.stderr.isatty()
        self.bar = None
        self.rate = None
        self.last_pct = -self.EVERY_PCT
        self.last_wall = time.perf_counter()
        if enabled and self.tty:
            from tqdm import tqdm

            self.bar = tqdm(total=1000, file=sys.stderr, dynamic_ncols=True, leave=True,
                            bar_format="{percentage:3.0f}% |{bar}|")

    def _file_only(self, line: str) -> None:
        if self.log is None:
            return
        rec = self.log.makeRecord(self.log.name, logging.INFO, __file__, 0, line, None, None)
        for h in self.log.handlers:
            if isinstance(h, logging.FileHandler):
                h.handle(rec)

    def update(self, t: float, it: int, broken: int, steps_per_s: float, phase: str, dt: float):
        """Show simulated time ``t`` (s) of the total, ``steps_per_s`` the rate of the last chunk (1/s)."""
        if steps_per_s > 0:
            self.rate = steps_per_s if self.rate is None else 0.7 * self.rate + 0.3 * steps_per_s
        left = self.plan.remaining_steps(t, phase == "settling", dt)
        eta = left / self.rate if self.rate else float("nan")
        pct = 100.0 * min(t / self.total, 1.0) if self.total else 100.0
        rate = f"{self.rate:.0f} steps/s" if self.rate else "- steps/s"
        if self.bar is not None:
            text = f"t {t:.2f}/{self.total:g} s, ETA {format_duration(eta)}, {rate}, {broken} broken, {phase}"
            self.bar.bar_format = "{percentage:3.0f}% |{bar}| " + text.replace("{", "(").replace("}", ")")
            self.bar.n = int(round(10 * pct))
            self.bar.refresh()
        now = time.perf_counter()
        if pct >= self.last_pct + self.EVERY_PCT or now - self.last_wall >= self.EVERY_WALL or pct >= 100:
            self.last_pct = self.EVERY_PCT * math.floor(pct / self.EVERY_PCT)
            self.last_wall = now
            line = (f"progress: t = {t:.3f} of {self.total:g} s ({pct:.0f} %), step {it}, {rate}, "
                    f"ETA {format_duration(eta)}, {broken} bonds broken, {phase}")
            if self.bar is None and self.enabled and self.log is not None:
                self.log.info(line)   # log.txt and (unless quiet) stderr
            elif self.bar is None and self.enabled:
                print(f"[hidem] {line}", file=sys.stderr, flush=True)
            else:
                self._file_only(line)

    def redirect_logging(self):
        """While the bar is shown, log lines go above it (no stale bar lines left on screen)."""
        if self.bar is None or self.log is None:
            return contextlib.nullcontext()
        from tqdm.contrib.logging import logging_redirect_tqdm

        return logging_redirect_tqdm(loggers=[self.log])

    def close(self):
        if self.bar is not None:
            self.bar.close()


# --------------------------------------------------------------------------
# the run
# --------------------------------------------------------------------------

class Run:
    """One run: a Simulation driven in chunks, its folder, checkpoints and failures (see module docstring)."""

    #: wall-clock seconds one chunk of O.run should take (signals, progress and checkpoints are handled between chunks)
    CHUNK_WALL = 1.0

    def __init__(self, cfg: Config, run_dir: Path, packing: Packing, log: logging.Logger, progress: bool):
        self.cfg = cfg
        self.dir = run_dir
        self.pk = packing
        self.log = log
        self.progress_enabled = progress
        self.sim = None
        self.writer = None
        self.wall_stepping = 0.0
        self.manifest: dict = {}
        self.last_checkpoint_wall = time.perf_counter()
        #: the newest checkpoint of this run known to be good (written here, or resumed from), and the one before
        #: it: both are kept, so that a damaged newest checkpoint can fall back to the previous one
        self.last_checkpoint: str | None = None
        self.previous_checkpoint: str | None = None

    def attach(self, sim, writer) -> None:
        """Connect the simulation's output to the run folder's writer."""
        self.sim = sim
        self.writer = writer
        sim.attach_sink(writer)
        # the runner re-plans its chunk when the step changes: pause YADE's loop right after the phase switch
        sim.events.on("phase_changed", lambda settling, fast, switch: sim.request_pause() if switch else None)

    def _attrs(self) -> dict:
        cfg = self.cfg
        # dt: the run's time step (the fracture phase; settle.mode = "fast" settles with a larger one)
        return dict(dt=self.sim.dt_run, sea_level=cfg.water.sea_level, particle_diameter=self.pk.diameter,
                    particle_size=self.pk.size, size_convention=cfg.particles.size_convention,
                    hidem_scale=cfg.hidem_scale,
                    config=cfg.to_toml(), lattice=self.pk.lattice, fracture_after_time=cfg.fracture.after_time,
                    water_enabled=cfg.water.enabled,
                    front_x=float(self.pk.geometry.front_x) if self.pk.geometry.front_x is not None else np.nan,
                    **map_attrs(self.pk.geometry))

    def _static(self) -> dict:
        N = self.pk.n_particles
        g = self.pk.geometry
        geometry = dict(x=g.x, y=g.y, surface=g.surface, base=g.base, bed=g.bed, friction=g.friction,
                        mask=g.mask.astype(np.int8))
        return dict(position0=self.pk.positions, radius=np.full(N, self.pk.radius), mass=np.full(N, self.pk.mass),
                    fixed=self.sim.fixed.copy(), pairs=self.pk.bonds, length0=self.pk.length0, weak=self.pk.weak,
                    geometry=geometry)

    def log_engines(self) -> None:
        self.log.info(f"engines ({self.sim.state.describe()}):")
        for e in self.sim.engine_table():
            every = f"every {e.period:>4} step(s)" if e.period else "by simulated time"
            self.log.info(f"  {e.label:<14} {e.cls:<22} {every:<18} {e.what}")

    def update_manifest(self, **kw):
        self.manifest.update(kw)
        sim = self.sim
        if sim is not None:
            M = max(self.pk.n_bonds, 1)
            b = sim.breakage
            self.manifest.update(n_steps=sim.iter, simulated_time=sim.time, wall_time_s=self.wall_stepping,
                                 broken_bonds=int(b.broken.sum()), broken_percent=100.0 * float(b.broken.sum()) / M,
                                 max_overload=b.max_overload, median_overload=b.median_overload)
            if sim.phase.settle_dt is not None:
                self.manifest["settle_dt"] = sim.phase.settle_dt
            if sim.phase.fracture_start_step is not None:
                self.manifest["fracture_start_step"] = sim.phase.fracture_start_step
                self.manifest["fracture_start_time"] = sim.phase.fracture_start_time
            if sim.phase.kinetic_energy_drop is not None:
                self.manifest["kinetic_energy_drop_at_fracture"] = sim.phase.kinetic_energy_drop
        write_manifest(self.dir, self.manifest)

    # ---- checkpoints
    def write_checkpoint(self, reason: str):
        from ..model import checkpoint

        sim = self.sim
        t0 = time.perf_counter()
        name = f"checkpoint_{sim.iter:09d}"
        tmp = self.dir / f".{name}.tmp"
        shutil.rmtree(tmp, ignore_errors=True)
        tmp.mkdir()
        checkpoint.save(sim, tmp, dict(wall_stepping=self.wall_stepping))
        final = self.dir / name
        shutil.rmtree(final, ignore_errors=True)
        os.rename(tmp, final)
        # the previous checkpoint stays until the next one is written, so that a damaged newest one can fall back
        if self.last_checkpoint != name:   # (the final checkpoint may rewrite the one of the same step)
            self.previous_checkpoint = self.last_checkpoint
        previous = self.previous_checkpoint
        atomic_write_text(self.dir / "checkpoint.json", json.dumps(
            dict(latest=name, previous=previous, iter=sim.iter, time=sim.time, frame_index=sim.output.frame_index,
                 reason=reason)))
        for old in self.dir.glob("checkpoint_*"):
            if old.name not in (name, previous):
                shutil.rmtree(old, ignore_errors=True)
        self.last_checkpoint = name
        self.last_checkpoint_wall = time.perf_counter()
        self.manifest.setdefault("checkpoints", []).append(dict(iter=sim.iter, time=sim.time, reason=reason))
        self.update_manifest()
        self.log.info(f"checkpoint at t = {sim.time:.4g} s (step {sim.iter}, {reason}) in "
                      f"{time.perf_counter() - t0:.2f} s")

    # ---- time loop
    def _chunk(self, T: float, rate: float) -> int:
        """Steps of the next chunk: to the end of the run, at most about CHUNK_WALL seconds of stepping."""
        sim = self.sim
        to_end = int(math.floor((T - 0.5 * sim.dt - sim.time) / sim.dt)) + 1
        cap = max(1, int(rate * self.CHUNK_WALL)) if rate > 0 else 20
        return max(1, min(to_end, cap))

    def loop(self) -> int:
        from ..model.scene import UnstableError

        sim, cfg, log = self.sim, self.cfg, self.log
        prog = Progress(sim.plan, self.progress_enabled, log)
        interval = cfg.run.checkpoint_interval
        status, code = "completed", EXIT_OK
        T = cfg.run.duration
        rate = 0.0
        with _Signals() as sig, prog.redirect_logging():
            try:
                while sim.time < T - 0.5 * sim.dt:
                    n = self._chunk(T, rate)
                    t_step = time.perf_counter()
                    i_step = sim.iter
                    sim.advance(n, stop=lambda: sig.received is not None)
                    dt_wall = time.perf_counter() - t_step
                    self.wall_stepping += dt_wall
                    if sim.iter > i_step and dt_wall > 0:
                        rate = (sim.iter - i_step) / dt_wall
                    prog.update(sim.time, sim.iter, int(sim.broken.sum()), rate,
                                "settling" if sim.phase.settling else "fracture", sim.dt)
                    self.update_manifest()
                    if sig.received is not None:
                        break
                    if interval > 0 and time.perf_counter() - self.last_checkpoint_wall > interval:
                        self.write_checkpoint("interval")
                if sig.received is None:
                    sim.output.finish()
                    if cfg.run.keep_final_checkpoint:
                        self.write_checkpoint("final")   # a finished run can be extended or branched
            except UnstableError as exc:
                status, code = "failed", EXIT_UNSTABLE
                log.error(f"{exc.kind}: {exc.reason}")
                log.error(f"hint: {exc.hint}")
                sim.output.write_last_good()
                self.manifest["failure"] = dict(kind=exc.kind, reason=exc.reason, hint=exc.hint, step=sim.iter,
                                                time=sim.time)
            except Exception as exc:   # anything else (a full disk, a bug): the folder says so, the CLI one line
                self.record_error(exc)
                raise
            finally:
                prog.close()
            if sig.received is not None and status == "completed":
                signame = signal.Signals(sig.received).name
                log.warning(f"received {signame} at t = {sim.time:.4g} s: writing a checkpoint; "
                            f"continue with: hidem run --resume {self.dir}")
                self.write_checkpoint(signame)
                self.update_manifest(status="interrupted", completed=False)
                (self.dir / ".pid").unlink(missing_ok=True)
                self.writer.publish(sim.output.series_arrays(), sim.bonds.records(), "interrupted")
                return 128 + int(sig.received)
        return self.finish(status, code)

    def record_error(self, exc: BaseException) -> None:
        """Mark the run failed by an error that is not the model's own stop (its manifest and log say which)."""
        sim = self.sim
        self.manifest["failure"] = dict(kind="error", reason=f"{type(exc).__name__}: {exc}",
                                        hint="see log.txt; HIDEM_DEBUG=1 shows where it happened",
                                        step=getattr(sim, "iter", None), time=getattr(sim, "time", None))
        try:
            self.log.error(f"error: {type(exc).__name__}: {exc}")
            self.update_manifest(status="failed", completed=False)
        except Exception:   # noqa: BLE001 - the folder may be the problem (a full disk); the CLI still reports it
            pass
        (self.dir / ".pid").unlink(missing_ok=True)

    def finish(self, status: str, code: int = EXIT_OK) -> int:
        """Consolidate the run folder and write the final manifest; returns the exit code.

        A run is ``completed`` only if it reached run.duration with a finite state
        (:func:`completion_problem`); otherwise it is marked failed and the code is 3.
        """
        sim = self.sim
        if status == "completed":
            sim.state.invalidate()
            st = sim.state.get()
            dts = [sim.dt, sim.dt_run] + ([sim.phase.settle_dt] if sim.phase.settle_dt else [])
            problem = completion_problem(self.cfg.run.duration, sim.time, max(dts),
                                         bool(np.all(np.isfinite(st.raw))))
            if problem:
                status, code = "failed", EXIT_UNSTABLE
                hint = ("the settings are outside what the model can integrate (check the units of the physical "
                        "keys with hidem check)")
                self.log.error(f"not completed: {problem}")
                self.log.error(f"hint: {hint}")
                self.manifest["failure"] = dict(kind="not completed", reason=problem, hint=hint, step=sim.iter,
                                                time=sim.time)
        completed = status == "completed"
        (self.dir / ".pid").unlink(missing_ok=True)
        self.update_manifest(status=status, completed=False)
        self.writer.finalize(sim.output.series_arrays(), sim.bonds.records(), status, completed)
        if completed and not self.cfg.run.keep_final_checkpoint:
            for old in self.dir.glob("checkpoint_*"):
                shutil.rmtree(old, ignore_errors=True)
            try:
                (self.dir / "checkpoint.json").unlink()
            except FileNotFoundError:
                pass
        health, warnings = self.health_summary()
        for w in warnings:
            self.log.warning(f"health: {w}")
        self.update_manifest(status=status, completed=completed,
                             finished=datetime.now(timezone.utc).isoformat(timespec="seconds"),
                             engine_timings=self.engine_timings(), health=health)
        M = max(self.pk.n_bonds, 1)
        self.log.info(f"{status}: t = {sim.time:.4g} s, {sim.iter} steps, dt = {sim.dt:.4g} s, stepping wall time "
                      f"{self.wall_stepping:.1f} s ({1e6 * self.wall_stepping / max(sim.iter, 1) / max(self.pk.n_particles, 1):.2f}"
                      f" us per particle-step), broken bonds {int(sim.broken.sum())} "
                      f"({100.0 * sim.broken.sum() / M:.3f} %)")
        return code

    def health_summary(self):
        """glacier_setup.sanity.health_summary of the state now (see there)."""
        from glacier_setup.sanity import health_summary

        sim = self.sim
        sim.state.invalidate()
        return health_summary(self.cfg, self.pk.geometry, sim.state.get().pos, sim.broken_time)

    def engine_timings(self) -> dict:
        """Seconds spent in each labelled engine (YADE's timing stats; empty when timing is off)."""
        if not self.sim.O.timingEnabled:
            return {}
        out = {}
        for e in self.sim.O.engines:
            lab = e.label if not e.label.startswith("drag_0") else "drag_levels"
            out[lab] = out.get(lab, 0.0) + e.execTime * 1e-9
        return out


def completion_problem(duration: float, t: float, dt: float, finite: bool) -> str | None:
    """Why a run whose loop ended may not be called completed; None when it may.

    It must have a finite state (``finite``: every position, velocity, spin and orientation), a finite
    simulated time ``t`` (s) and step ``dt`` (s, the largest step it used), and have reached ``duration`` (s)
    without passing it by more than two steps.
    """
    if not (math.isfinite(t) and math.isfinite(dt) and dt > 0):
        return f"its simulated time t = {t:g} s or its time step dt = {dt:g} s is not a finite positive number"
    if not finite:
        return f"its state holds NaN or infinite positions or velocities at t = {t:.4g} s"
    if t < duration - 0.5 * dt:
        return f"it stopped at t = {t:.4g} s, before run.duration = {duration:g} s"
    if t > duration + 2.0 * dt:
        return (f"its simulated time t = {t:.4g} s overshot run.duration = {duration:g} s by more than two steps "
                f"(dt = {dt:.4g} s)")
    return None


# --------------------------------------------------------------------------
# entry points
# --------------------------------------------------------------------------

def estimate_scene(cfg: Config, purpose: str = "run"):
    """The geometry and its size estimate, refused (MemoryLimitError, one line) when the scene would not fit this
    machine's memory; nothing of the lattice's size is allocated (glacier_setup.costs).

    ``purpose``: "run" (the YADE run's memory) or "packing" (only the numpy particles and bonds: ``export
    --hidem``). Returns ``(geometry, estimate)``.
    """
    from glacier_setup import costs
    from glacier_setup.geometry import build_geometry

    costs.check_raster(cfg)
    geom = build_geometry(cfg)
    return geom, costs.check_memory(cfg, geom, purpose)


def prepare(cfg: Config, purpose: str = "run") -> tuple[Packing, dict]:
    """Build the packing and run the YADE-free checks (raises ConfigError/GeometryError/MemoryLimitError).

    The memory estimate (:func:`estimate_scene`, ``purpose`` "run" or "packing") comes first: a scene too large
    for the machine is refused before its lattice is built.

    ``info``: ``plan`` (the time-step plan, :class:`glacier_setup.timeplan.TimePlan`),
    ``dt_critical`` (s, every limit included), ``dt`` (the fracture phase's step, s),
    ``estimate`` (the :class:`glacier_setup.costs.SizeEstimate`) and
    ``warnings`` (plausibility of the settings and sanity of the scene, glacier_setup.sanity;
    errors among them are raised).
    """
    from glacier_setup import sanity

    geom, est = estimate_scene(cfg, purpose)
    packing = build_packing(cfg, geom)
    tp = precheck(cfg, packing)
    findings = sanity.plausibility(cfg) + sanity.scene_findings(cfg, packing, tp.dt_fracture, tp.dt_critical)
    findings += [sanity.Finding("warning", n) for n in packing.geometry.notes]
    info = dict(plan=tp, dt_critical=tp.dt_critical, dt=tp.dt_fracture, estimate=est,
                warnings=[f.message for f in sanity.raise_errors(findings)])
    return packing, info


#: keys a branch (hidem run CONFIG --from DIR) may change: everything the checkpoint does not freeze
BRANCH_SECTIONS = ("fracture", "run", "output", "damping", "settle", "drag")
#: keys an extension (hidem run --resume DIR --set ...) may change: they cannot change what has been computed
EXTEND_KEYS = ("run.duration", "run.checkpoint_interval", "run.threads", "health.max_speed")


def config_differences(a: Config, b: Config) -> list[str]:
    """Dotted keys whose values differ between two configurations."""
    da, db = a.to_dict(), b.to_dict()
    return [f"{sec}.{k}" for sec in da for k in da[sec] if da[sec][k] != db[sec][k]]


def run_new(cfg: Config, out: Path, force: bool = False, progress: bool = True, quiet: bool = False,
            config_file: str | None = None, overrides: list[str] | None = None, from_dir: Path | None = None,
            restart_note: str | None = None) -> int:
    """Run a configuration into a new folder ``out``; returns the exit code.

    ``from_dir``: start from the newest checkpoint of another run instead of
    t = 0 (a branch): the scene must be the same (only keys of
    BRANCH_SECTIONS may differ, run.seed excepted), the new folder starts with
    the parent's frames and series up to the branch point, and its manifest
    names the parent.
    """
    out = Path(out)
    parent = None
    if from_dir is not None:
        parent = RunFolder(from_dir).require(results=True)
        if not parent.has_checkpoint:
            raise RunError(f"{from_dir} has no checkpoint to branch from (a run keeps its final one with "
                           "run.keep_final_checkpoint = true)")
        if Path(from_dir).resolve() == out.resolve():
            raise RunError("--from DIR and --out must be different folders")
        bad = [k for k in config_differences(parent.config, cfg)
               if k.split(".")[0] not in BRANCH_SECTIONS or k == "run.seed"]
        if bad:
            raise RunError(f"{out}: a branch of {from_dir} must model the same scene; these keys differ: "
                           f"{', '.join(bad)} (a branch may change only [{'], ['.join(BRANCH_SECTIONS)}], not run.seed)")
    if run_alive(out):
        raise RunError(f"{out} is being run by process {(out / '.pid').read_text().strip()} right now")
    if force:   # only a run folder of this tool (or an empty one) is replaced: refuse anything else now
        check_replaceable(out, "run folder", RUN_FOLDER_ENTRIES, is_run_manifest)
    elif out.exists() and not out.is_dir():
        raise RunError(f"{out} exists and is not a folder: give a new or empty folder with --out")
    elif out.exists() and any(out.iterdir()):
        raise RunError(f"run folder {out} exists and is not empty: use --force to overwrite it (only a run folder "
                       f"of this tool is removed) or --resume {out} to continue it")
    check_writable(out, "run folder")
    t0 = time.perf_counter()
    packing, info = prepare(cfg)
    created, p = [], out   # the folders this run makes, deepest first (removed again if the set-up fails)
    while not p.exists() and p != p.parent:
        created.append(p)
        p = p.parent
    remove_run_folder(out)
    out.mkdir(parents=True, exist_ok=True)
    log = None
    try:
        atomic_write_text(out / "config.resolved.toml", cfg.to_toml())
        write_pid(out)
        log = _logger(out, quiet)
        run = Run(cfg, out, packing, log, progress)
        _set_up(run, cfg, out, packing, info, parent, t0, config_file, overrides, restart_note)
    except BaseException:
        _discard(out, created, log)
        raise
    return run.loop()


def _discard(out: Path, created: list[Path], log) -> None:
    """Remove what a run that failed while being set up wrote: its files, and the folders it created."""
    if log is not None:
        for h in list(log.handlers):
            h.close()
            log.removeHandler(h)
    try:
        remove_run_folder(out)
        for p in created:   # deepest first
            p.rmdir()
    except (OSError, ValueError):
        pass


def _set_up(run: "Run", cfg: Config, out: Path, packing: Packing, info: dict, parent, t0: float,
            config_file, overrides, restart_note) -> None:
    """The new run's manifest, log, simulation and first frame (run_new; a failure here removes the folder)."""
    log = run.log
    run.manifest = dict(completed=False, status="building", n_particles=packing.n_particles, n_bonds=packing.n_bonds,
                        threads=cfg.run.threads, seed=cfg.run.seed, git=git_commit(), config_file=config_file,
                        overrides=list(overrides or []), dt_critical=info["dt_critical"],
                        started=datetime.now(timezone.utc).isoformat(timespec="seconds"),
                        command=" ".join(sys.argv), packing_time_s=packing.timings["total"],
                        warnings=list(info["warnings"]), weak_bonds=int(packing.weak.sum()),
                        particle_size=packing.size, hidem_scale=cfg.hidem_scale,
                        size_convention=cfg.particles.size_convention, model_revision=revision.MODEL_REVISION)
    write_manifest(out, run.manifest)
    log.info(f"packing: {packing.n_particles} particles, {packing.n_bonds} bonds "
             f"({packing.timings['total']:.2f} s), lattice {packing.lattice}, d = {packing.diameter:.6g} m "
             f"(HiDEM Scale {cfg.hidem_scale:.6g} m)" + (f", {int(packing.weak.sum())} weak bonds"
                                                        if packing.weak.any() else ""))
    for w in info["warnings"]:
        log.warning(w)
    if restart_note:
        run.manifest["restarted"] = restart_note
        log.warning(restart_note)
    np.random.seed(cfg.run.seed)
    from ..model.scene import Simulation

    if parent is not None:
        sim, _, used = load_checkpoint(cfg, packing, parent, log, reconfigure=True)
        # a branch continues its parent's trajectory: it is as old as the older of the two revisions
        run.manifest["model_revision"] = min(revision.MODEL_REVISION, revision.of_manifest(parent.manifest))
        run.manifest["parent"] = dict(folder=str(parent.path.resolve()), checkpoint=used, iter=sim.iter,
                                      time=sim.time, changed=config_differences(parent.config, cfg))
        log.info(f"branched from {parent.path} at t = {sim.time:.4g} s (step {sim.iter}); changed: "
                 f"{', '.join(run.manifest['parent']['changed']) or 'nothing'}")
    else:
        sim = Simulation(cfg, packing, log=log.info)
    sim.O.timingEnabled = True
    run.manifest.update(engines=sim.engines_kind, dt=sim.dt_run, versions=versions(),
                        setup_time_s=time.perf_counter() - t0, status="running",
                        dt_ratio_to_critical=sim.dt_run / sim.dt_critical, state_layer=sim.state.write_path)
    run.sim = sim
    writer = RunWriter(out, run._attrs(), run._static())
    if parent is not None:
        with parent.data() as prd:
            writer.copy_frames_from(prd, sim.output.frame_index)
    run.attach(sim, writer)
    run.log_engines()
    if parent is None:
        sim.series.sample()
        sim.health.keep()
        sim.output.write(sim.output.arrays(), sim.time)
    else:
        sim.health.keep()
        writer.publish(sim.output.series_arrays(), sim.bonds.records(), "running")
    run.update_manifest()
    log.info(f"running {cfg.run.duration} s of simulated time (fracture after {cfg.fracture.after_time} s), "
             f"dt = {sim.dt_run:.4g} s, damping {cfg.damping.mode}")


def load_checkpoint(cfg: Config, packing: Packing, folder: RunFolder, log, reconfigure: bool = False):
    """The newest usable checkpoint of a run folder as a Simulation.

    The candidates are :meth:`postprocess.runfolder.RunFolder.checkpoints` (checkpoint.json's latest and previous,
    then any other checkpoint folder, newest first). A corrupted one is reported in the log and the next is
    tried; the log says which one was used. Raises RunError (one line) when none is usable.
    Returns ``(sim, run_state, name)``: the simulation, the run's own saved entries and the checkpoint's name.
    """
    from ..model import checkpoint

    names, note = folder.checkpoints()
    if note:
        log.warning(f"{folder.path}: {note}; looking for the checkpoint folders instead")
    problems = []
    for i, name in enumerate(names):
        try:
            sim, run_state = checkpoint.load(cfg, packing, folder.path / name, log=log.info, reconfigure=reconfigure)
        except checkpoint.CheckpointError as exc:
            problems.append(str(exc))
            log.warning(f"checkpoint {name} cannot be used: {exc}"
                        + ("; trying the one before it" if i + 1 < len(names) else ""))
            continue
        if i > 0 or note:
            log.warning(f"using checkpoint {name} (t = {sim.time:.4g} s, step {sim.iter})"
                        + (", an older one: the newer could not be used" if problems else ""))
        return sim, run_state, name
    what = "; ".join(problems) if problems else (note or "no checkpoint folder")
    raise RunError(f"{folder.path}: no usable checkpoint ({what}); start the run again with hidem run CONFIG "
                   f"--out {folder.path} --force (or branch from another run with --from)")


def run_resume(run_dir: Path, progress: bool = True, quiet: bool = False, overrides: list[str] | None = None) -> int:
    """Continue a run from its newest checkpoint; returns the exit code.

    * interrupted, or died (the manifest says running but its process is gone):
      from the newest usable checkpoint (:func:`load_checkpoint`: a corrupted one
      falls back to the one before it); without any checkpoint, from t = 0 (and
      the log says why);
    * completed: only to extend it, with ``overrides`` setting a longer
      ``run.duration`` (and the other EXTEND_KEYS) from its final checkpoint;
    * failed: refused (resuming would repeat the failure: branch with --from).
    """
    from glacier_setup.config import override

    run_dir = Path(run_dir)
    folder = RunFolder(run_dir).require()
    if folder.alive:
        raise RunError(f"{run_dir} is being run by process {(run_dir / '.pid').read_text().strip()} right now")
    status = folder.status
    cfg = folder.config
    overrides = list(overrides or [])
    if overrides:
        from glacier_setup.config import parse_override

        pairs = [parse_override(o) for o in overrides]
        bad = [k for k, _ in pairs if k not in EXTEND_KEYS]
        if bad:
            raise RunError(f"--resume --set may change only keys that cannot change what was computed "
                           f"({', '.join(EXTEND_KEYS)}), not {', '.join(bad)}; to change those start a branch: "
                           f"hidem run CONFIG --from {run_dir} --out NEW")
        t_now = float(folder.manifest.get("simulated_time") or 0.0)
        for item, (k, v) in zip(overrides, pairs):
            if k == "run.duration" and isinstance(v, (int, float)) and not isinstance(v, bool) and v <= t_now + 1e-9:
                raise RunError(f"--set {item}: {run_dir} has reached t = {t_now:g} s already (run.duration = "
                               f"{cfg.run.duration:g} s); an extension needs run.duration > {t_now:g} s")
        cfg = override(cfg, overrides, f"{run_dir / 'config.resolved.toml'}")
    if status == "completed" and not overrides:
        raise RunError(f"{run_dir} is already complete; nothing to resume (extend it with --set run.duration=T)")
    if status == "failed":
        fail = folder.manifest.get("failure", {})
        raise RunError(f"{run_dir} failed ({fail.get('kind', 'failed')}: {fail.get('reason', '?')}); resuming would "
                       f"repeat it: change the settings and branch with hidem run CONFIG --from {run_dir} --out NEW")
    names, note = folder.checkpoints()
    if not names:
        gone = note or "checkpoint.json names no checkpoint folder"
        if status == "completed":
            if not cfg.run.keep_final_checkpoint:
                raise RunError(f"{run_dir} kept no final checkpoint (run.keep_final_checkpoint = false): it cannot be "
                               "extended; run it again with the longer run.duration")
            raise RunError(f"{run_dir}: its final checkpoint is gone ({gone}, and no checkpoint_* folder with "
                           "scene.yade and python.npz is left; run.keep_final_checkpoint = true kept one): it cannot be "
                           "extended; run it again with the longer run.duration")
        written = folder.manifest.get("checkpoints") or []
        why = ("the process stopped before its first one" if not written else
               f"{len(written)} were written but none is left: {gone}, and no checkpoint_* folder with scene.yade "
               "and python.npz")
        note = f"{run_dir} has no checkpoint (status {status!r}: {why}): restarting from t = 0"
        return run_new(cfg, run_dir, force=True, progress=progress, quiet=quiet, restart_note=note,
                       config_file=folder.manifest.get("config_file"), overrides=folder.manifest.get("overrides"))
    for stale in list(run_dir.glob(".*.tmp*")) + list((run_dir / "frames").glob(".*.tmp*")):
        if stale.is_dir():
            shutil.rmtree(stale, ignore_errors=True)
        else:
            stale.unlink(missing_ok=True)
    check_writable(run_dir, "run folder")
    packing, info = prepare(cfg)
    if overrides:
        atomic_write_text(run_dir / "config.resolved.toml", cfg.to_toml())
    write_pid(run_dir)
    log = _logger(run_dir, quiet)
    run = Run(cfg, run_dir, packing, log, progress)
    run.manifest = read_manifest(run_dir)
    if status == "died":
        log.warning(f"the previous process of this run is gone (its manifest still said "
                    f"{run.manifest.get('status')!r}): resuming from the newest checkpoint")
    try:
        sim, run_state, used = load_checkpoint(cfg, packing, folder, log)
    except RunError:
        (run_dir / ".pid").unlink(missing_ok=True)
        raise
    if sim.time >= cfg.run.duration - 0.5 * sim.dt:   # before the folder is touched
        (run_dir / ".pid").unlink(missing_ok=True)
        raise RunError(f"{run_dir} has reached run.duration = {cfg.run.duration:g} s already (its checkpoint {used} "
                       f"is at t = {sim.time:.4g} s); extend it with --set run.duration=T, T > {sim.time:.4g}")
    run.last_checkpoint = used
    sim.O.timingEnabled = True
    run.wall_stepping = float(run_state.get("wall_stepping", 0.0))
    run.sim = sim
    writer = RunWriter(run_dir, run._attrs(), None)
    writer.frames = [(i, t) for i, t in writer.unpack() if i < sim.output.frame_index]
    run.attach(sim, writer)
    run.log_engines()
    entry = dict(iter=sim.iter, time=sim.time, checkpoint=used,
                 at=datetime.now(timezone.utc).isoformat(timespec="seconds"))
    if overrides:
        entry["set"] = overrides
        run.manifest.pop("finished", None)
        log.info(f"extending to run.duration = {cfg.run.duration:g} s ({', '.join(overrides)})")
    run.manifest.setdefault("resumed", []).append(entry)
    # the steps before the checkpoint were made by the code that wrote it: keep the oldest revision
    run.manifest["model_revision"] = min(revision.MODEL_REVISION, revision.of_manifest(run.manifest))
    run.update_manifest(status="running", completed=False)
    log.info(f"resumed from {used} at t = {sim.time:.4g} s (step {sim.iter})")
    return run.loop()


__all__ = ["run_new", "run_resume", "prepare", "RunError", "EXIT_OK", "EXIT_INPUT", "EXIT_UNSTABLE",
           "ConfigError", "GeometryError"]
