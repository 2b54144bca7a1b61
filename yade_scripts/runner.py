"""The two-phase run (settle, then fracture), its run folder, checkpoints and resume.

``run_new`` / ``run_resume`` are what ``hidem run`` calls. A run:

1. builds the packing (``glacier_setup``) and checks the time step before any
   folder is created (bad input never leaves a folder that looks complete);
2. writes ``config.resolved.toml``, ``manifest.json`` (``completed: false``)
   and starts ``log.txt`` with the scene's engine list;
3. advances the model with ``O.run(n, True)`` in chunks of about a second of
   wall time: every term of the model is an engine in ``O.engines``
   (:mod:`yade_scripts.simulation`), including the settle -> fracture switch
   at ``fracture.after_time``, the series every ``series_interval`` and the
   frames every ``output_interval``; between chunks the runner updates the
   progress display and the manifest, writes checkpoints and reacts to
   signals; the final frame is written after the last step;
4. watches for numerical failure (NaN, runaway speed, particles leaving the
   domain): saves the frames so far plus the last good state, marks the run
   ``failed`` with a reason and a hint, exit code 3;
5. writes checkpoints every ``run.checkpoint_interval`` s of wall time and on
   SIGTERM/SIGINT (then exits with 128 + signal number); ``--resume`` continues
   from the newest checkpoint (equal to the uninterrupted run to round-off:
   YADE rebuilds its interaction container in another order on load).

Exit codes: 0 done, 2 bad input, 3 the run stopped itself, 128+N interrupted by signal N.
"""
from __future__ import annotations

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

from glacier_setup import physics as ph
from glacier_setup.config import Config, ConfigError, load_config
from glacier_setup.geometry import GeometryError
from glacier_setup.packing import Packing, build_packing
from postprocess.runfolder import RunWriter, atomic_write_text, read_manifest, run_alive, write_manifest, write_pid

EXIT_OK, EXIT_INPUT, EXIT_UNSTABLE = 0, 2, 3
PROJECT_ROOT = Path(__file__).resolve().parent.parent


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
    from .yadeenv import yade_version

    return dict(python=platform.python_version(), numpy=np.__version__, scipy=scipy.__version__,
                h5py=h5py.__version__, yade=yade_version(), hidem=glacier_setup.__version__,
                platform=platform.platform())


def precheck(cfg: Config, packing: Packing) -> dict:
    """Time-step checks that need no YADE (raise ConfigError with a clear message)."""
    st = ph.beam_stiffness(cfg.ice.young, packing.diameter, cfg.bonds.beam_width, packing.lattice, cfg.ice.modulus_of)
    dt_c = ph.critical_time_step(st, packing.mass, packing.diameter, packing.lattice)
    if cfg.run.dt != "auto" and cfg.run.dt > dt_c and not cfg.run.allow_unstable_dt:
        raise ConfigError(
            f"run.dt = {cfg.run.dt:g} s is {cfg.run.dt / dt_c:.2f} x the critical time step {dt_c:.4g} s of "
            f"{packing.diameter} m particles (E = {cfg.ice.young:g} Pa): the run would blow up. Use run.dt <= "
            f"{dt_c:.4g} (or \"auto\"); set run.allow_unstable_dt = true only to study the instability")
    return dict(dt_critical=dt_c)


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
    """Turn SIGTERM/SIGINT into a flag the time loop checks between steps."""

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


class Progress:
    """Progress on stderr: a tqdm bar on a terminal, a line every ~5 % otherwise."""

    def __init__(self, total_time: float, enabled: bool = True):
        self.total = total_time
        self.enabled = enabled
        self.tty = sys.stderr.isatty()
        self.bar = None
        self.last_pct = -1
        if enabled and self.tty:
            from tqdm import tqdm

            self.bar = tqdm(total=total_time, unit="s(sim)", file=sys.stderr, dynamic_ncols=True,
                            bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} s [{elapsed}] {postfix}")

    def update(self, t: float, it: int, broken: int, steps_per_s: float, phase: str, dt: float):
        """Show simulated time t (s) of the total; the ETA is the remaining simulated time at the current
        step dt (s) and step rate (the fracture phase usually runs at a smaller step than settling)."""
        if not self.enabled:
            return
        eta = (self.total - t) / (dt * steps_per_s) if dt > 0 and steps_per_s > 0 else float("nan")
        if self.bar is not None:
            self.bar.n = min(t, self.total)
            self.bar.set_postfix_str(f"{steps_per_s:.0f} steps/s, ETA {eta:.0f} s, {broken} broken, {phase}",
                                     refresh=True)
            return
        pct = int(100 * t / self.total) if self.total else 100
        if pct >= self.last_pct + 5 or pct >= 100:
            self.last_pct = pct
            print(f"[hidem] t = {t:.3f}/{self.total:.3f} s ({pct}%), {steps_per_s:.0f} steps/s, "
                  f"ETA {eta:.0f} s, {broken} bonds broken, {phase}", file=sys.stderr, flush=True)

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

    def attach(self, sim, writer) -> None:
        """Connect the simulation's output to the run folder's writer."""
        self.sim = sim
        self.writer = writer
        sim.output.sink = writer
        sim.output.replan_soon()
        sim.phase.pause_at_switch = True   # the runner re-plans its chunk when the step changes

    def _attrs(self) -> dict:
        cfg = self.cfg
        # dt: the run's time step (the fracture phase; settle.mode = "fast" settles with a larger one)
        return dict(dt=self.sim.dt_run, sea_level=cfg.water.sea_level, particle_diameter=self.pk.diameter,
                    particle_size=self.pk.size, size_convention=cfg.particles.size_convention,
                    hidem_scale=cfg.hidem_scale,
                    config=cfg.to_toml(), lattice=self.pk.lattice, fracture_after_time=cfg.fracture.after_time,
                    water_enabled=cfg.water.enabled,
                    front_x=float(self.pk.geometry.front_x) if self.pk.geometry.front_x is not None else np.nan)

    def _static(self) -> dict:
        N = self.pk.n_particles
        return dict(position0=self.pk.positions, radius=np.full(N, self.pk.radius), mass=np.full(N, self.pk.mass),
                    fixed=self.sim.fixed.copy(), pairs=self.pk.bonds, length0=self.pk.length0, weak=self.pk.weak)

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
            if sim.phase.kinetic_energy_drop is not None:
                self.manifest["kinetic_energy_drop_at_fracture"] = sim.phase.kinetic_energy_drop
        write_manifest(self.dir, self.manifest)

    # ---- checkpoints
    def write_checkpoint(self, reason: str):
        from . import checkpoint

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
        atomic_write_text(self.dir / "checkpoint.json", json.dumps(
            dict(latest=name, iter=sim.iter, time=sim.time, frame_index=sim.output.frame_index, reason=reason)))
        for old in self.dir.glob("checkpoint_*"):
            if old.name != name:
                shutil.rmtree(old, ignore_errors=True)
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
        from .simulation import UnstableError

        sim, cfg, log = self.sim, self.cfg, self.log
        prog = Progress(cfg.run.duration, self.progress_enabled)
        interval = cfg.run.checkpoint_interval
        t_loop = time.perf_counter()
        it0 = sim.iter
        status, code = "completed", EXIT_OK
        T = cfg.run.duration
        rate = 0.0
        with _Signals() as sig:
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
                    prog.update(sim.time, sim.iter, int(sim.broken.sum()),
                                (sim.iter - it0) / max(time.perf_counter() - t_loop, 1e-9),
                                "settling" if sim.phase.settling else "fracture", sim.dt)
                    self.update_manifest()
                    if sig.received is not None:
                        break
                    if interval > 0 and time.perf_counter() - self.last_checkpoint_wall > interval:
                        self.write_checkpoint("interval")
                if sig.received is None:
                    sim.output.finish()
            except UnstableError as exc:
                status, code = "failed", EXIT_UNSTABLE
                log.error(f"{exc.kind}: {exc.reason}")
                log.error(f"hint: {exc.hint}")
                sim.output.write_last_good()
                self.manifest["failure"] = dict(kind=exc.kind, reason=exc.reason, hint=exc.hint, step=sim.iter,
                                                time=sim.time)
            finally:
                prog.close()
            if sig.received is not None and status == "completed":
                signame = signal.Signals(sig.received).name
                log.warning(f"received {signame} at t = {sim.time:.4g} s: writing a checkpoint; "
                            f"continue with: hidem run --resume {self.dir}")
                self.write_checkpoint(signame)
                self.update_manifest(status="interrupted", completed=False)
                (self.dir / ".pid").unlink(missing_ok=True)
                self.writer.publish(sim.output.series_arrays(), sim.broken_time, "interrupted")
                return 128 + int(sig.received)
        self.finish(status)
        return code

    def finish(self, status: str):
        sim = self.sim
        completed = status == "completed"
        (self.dir / ".pid").unlink(missing_ok=True)
        self.update_manifest(status=status, completed=False)
        self.writer.finalize(sim.output.series_arrays(), sim.broken_time, status, completed)
        if completed:
            for old in self.dir.glob("checkpoint_*"):
                shutil.rmtree(old, ignore_errors=True)
            try:
                (self.dir / "checkpoint.json").unlink()
            except FileNotFoundError:
                pass
        self.update_manifest(status=status, completed=completed,
                             finished=datetime.now(timezone.utc).isoformat(timespec="seconds"),
                             engine_timings=self.engine_timings())
        M = max(self.pk.n_bonds, 1)
        self.log.info(f"{status}: t = {sim.time:.4g} s, {sim.iter} steps, dt = {sim.dt:.4g} s, stepping wall time "
                      f"{self.wall_stepping:.1f} s ({1e6 * self.wall_stepping / max(sim.iter, 1) / max(self.pk.n_particles, 1):.2f}"
                      f" us per particle-step), broken bonds {int(sim.broken.sum())} "
                      f"({100.0 * sim.broken.sum() / M:.3f} %)")

    def engine_timings(self) -> dict:
        """Seconds spent in each labelled engine (YADE's timing stats; empty when timing is off)."""
        if not self.sim.O.timingEnabled:
            return {}
        out = {}
        for e in self.sim.O.engines:
            lab = e.label if not e.label.startswith("drag_0") else "drag_levels"
            out[lab] = out.get(lab, 0.0) + e.execTime * 1e-9
        return out


# --------------------------------------------------------------------------
# entry points
# --------------------------------------------------------------------------

def prepare(cfg: Config) -> tuple[Packing, dict]:
    """Build the packing and run the YADE-free checks (raises ConfigError/GeometryError)."""
    packing = build_packing(cfg)
    info = precheck(cfg, packing)
    return packing, info


def run_new(cfg: Config, out: Path, force: bool = False, progress: bool = True, quiet: bool = False,
            config_file: str | None = None, overrides: list[str] | None = None) -> int:
    """Run a configuration into a new folder ``out``; returns the exit code."""
    out = Path(out)
    if run_alive(out):
        raise RunError(f"{out} is being run by process {(out / '.pid').read_text().strip()} right now")
    if out.exists() and any(out.iterdir()) and not force:
        raise RunError(f"run folder {out} exists and is not empty: use --force to overwrite it or "
                       f"--resume {out} to continue it")
    t0 = time.perf_counter()
    packing, info = prepare(cfg)
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    atomic_write_text(out / "config.resolved.toml", cfg.to_toml())
    write_pid(out)
    log = _logger(out, quiet)
    run = Run(cfg, out, packing, log, progress)
    run.manifest = dict(completed=False, status="building", n_particles=packing.n_particles, n_bonds=packing.n_bonds,
                        threads=cfg.run.threads, seed=cfg.run.seed, git=git_commit(), config_file=config_file,
                        overrides=list(overrides or []), dt_critical=info["dt_critical"],
                        started=datetime.now(timezone.utc).isoformat(timespec="seconds"),
                        command=" ".join(sys.argv), packing_time_s=packing.timings["total"])
    write_manifest(out, run.manifest)
    log.info(f"packing: {packing.n_particles} particles, {packing.n_bonds} bonds "
             f"({packing.timings['total']:.2f} s), lattice {packing.lattice}, d = {packing.diameter} m")
    np.random.seed(cfg.run.seed)
    from .simulation import Simulation

    sim = Simulation(cfg, packing, log=log.info)
    sim.O.timingEnabled = True
    run.manifest.update(dt=sim.dt_run, versions=versions(), setup_time_s=time.perf_counter() - t0, status="running",
                        dt_ratio_to_critical=sim.dt_run / sim.dt_critical, state_layer=sim.state.write_path)
    run.sim = sim
    run.attach(sim, RunWriter(out, run._attrs(), run._static()))
    run.log_engines()
    sim.output.sample()
    sim.health.keep()
    sim.output.write(sim.output.arrays(), sim.time)
    run.update_manifest()
    log.info(f"running {cfg.run.duration} s of simulated time (fracture after {cfg.fracture.after_time} s), "
             f"dt = {sim.dt_run:.4g} s, damping {cfg.damping.mode}")
    return run.loop()


def run_resume(run_dir: Path, progress: bool = True, quiet: bool = False) -> int:
    """Continue an interrupted run from its newest checkpoint; returns the exit code."""
    run_dir = Path(run_dir)
    ptr = run_dir / "checkpoint.json"
    if not ptr.exists():
        try:
            m = read_manifest(run_dir)
        except FileNotFoundError:
            raise RunError(f"{run_dir} is not a run folder (no manifest.json)") from None
        if m.get("completed"):
            raise RunError(f"{run_dir} is already complete; nothing to resume")
        raise RunError(f"{run_dir} has no checkpoint to resume from (status {m.get('status')!r})")
    meta = json.loads(ptr.read_text())
    for stale in list(run_dir.glob(".*.tmp*")) + list((run_dir / "frames").glob(".*.tmp*")):
        if stale.is_dir():
            shutil.rmtree(stale, ignore_errors=True)
        else:
            stale.unlink(missing_ok=True)
    cfg = load_config(run_dir / "config.resolved.toml")
    packing, info = prepare(cfg)
    if run_alive(run_dir):
        raise RunError(f"{run_dir} is being run by process {(run_dir / '.pid').read_text().strip()} right now")
    write_pid(run_dir)
    log = _logger(run_dir, quiet)
    run = Run(cfg, run_dir, packing, log, progress)
    run.manifest = read_manifest(run_dir)
    from . import checkpoint

    try:
        sim, run_state = checkpoint.load(cfg, packing, run_dir / meta["latest"], log=log.info)
    except checkpoint.CheckpointError as exc:
        (run_dir / ".pid").unlink(missing_ok=True)
        raise RunError(str(exc)) from None
    sim.O.timingEnabled = True
    run.wall_stepping = float(run_state.get("wall_stepping", 0.0))
    run.sim = sim
    writer = RunWriter(run_dir, run._attrs(), None)
    writer.frames = [(i, t) for i, t in _existing_frames(run_dir) if i < sim.output.frame_index]
    run.attach(sim, writer)
    run.log_engines()
    run.manifest.setdefault("resumed", []).append(dict(iter=sim.iter, time=sim.time,
                                                       at=datetime.now(timezone.utc).isoformat(timespec="seconds")))
    run.update_manifest(status="running", completed=False)
    log.info(f"resumed from {meta['latest']} at t = {sim.time:.4g} s (step {sim.iter})")
    return run.loop()


def _existing_frames(run_dir: Path):
    import h5py

    out = []
    for p in sorted((run_dir / "frames").glob("*.h5")):
        try:
            with h5py.File(p, "r") as f:
                out.append((int(p.stem), float(f.attrs["time"])))
        except (OSError, ValueError, KeyError):
            continue
    return out


__all__ = ["run_new", "run_resume", "prepare", "RunError", "EXIT_OK", "EXIT_INPUT", "EXIT_UNSTABLE",
           "ConfigError", "GeometryError"]
