"""The two-phase run (settle, then fracture), its run folder, checkpoints and resume.

``run_new`` / ``run_resume`` are what ``hidem run`` calls. A run:

1. builds the packing (``glacier_setup``) and checks the time step before any
   folder is created (bad input never leaves a folder that looks complete);
2. writes ``config.resolved.toml``, ``manifest.json`` (``completed: false``)
   and starts ``log.txt``;
3. settles with breaking disabled until ``fracture.after_time``, then lets
   bonds break until ``run.duration``; series every ``series_interval``,
   frames every ``output_interval`` and at the end;
4. watches for numerical failure (NaN, runaway speed, particles leaving the
   domain): saves the frames so far plus the last good state, marks the run
   ``failed`` with a reason and a hint, exit code 3;
5. writes checkpoints every ``run.checkpoint_interval`` s of wall time and on
   SIGTERM/SIGINT (then exits with 128 + signal number); ``--resume`` continues
   from the newest checkpoint, bit-identically for a single-thread run.

Exit codes: 0 done, 2 bad input, 3 numerically unstable, 128+N interrupted by signal N.
"""
from __future__ import annotations

import json
import logging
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
from postprocess.runfolder import SERIES_KEYS, RunWriter, atomic_write_text, read_manifest, write_manifest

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
    st = ph.beam_stiffness(cfg.ice.young, packing.diameter, cfg.bonds.beam_width, packing.lattice)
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
    """State of one run (a Simulation plus its folder); see module docstring."""

    def __init__(self, cfg: Config, run_dir: Path, packing: Packing, log: logging.Logger, progress: bool):
        from .simulation import Simulation

        self.cfg = cfg
        self.dir = run_dir
        self.pk = packing
        self.log = log
        self.progress_enabled = progress
        self.Simulation = Simulation
        self.sim = None
        self.series = {k: [] for k in SERIES_KEYS}
        self.frame_index = 0
        self.wall_stepping = 0.0
        self.manifest: dict = {}
        self.last_checkpoint_wall = time.perf_counter()
        self.last_good = None

    # ---- schedule (health checks every 20 steps; series, frames and fracture by simulated time)
    def _schedule(self):
        cfg = self.cfg
        self.health_every = 20
        # the domain a particle may not leave: the packing's box (down to the bed) plus a margin of half its
        # size; without bed and water nothing stops a fall, so no floor
        p = self.pk.positions
        lo, hi = p.min(axis=0), p.max(axis=0)
        if cfg.bed.kind == "flat":
            lo[2] = min(lo[2], cfg.bed.z)
        elif cfg.bed.kind == "grid":
            lo[2] = min(lo[2], float(np.min(self.pk.geometry.bed)))
        margin = max(0.5 * float(np.max(hi - lo)), 10 * self.pk.diameter)
        lo, hi = lo - margin, hi + margin
        if cfg.bed.kind == "none" and not cfg.water.enabled:
            lo[2] = -np.inf
        self.bounds = (lo, hi)
        st = self.series["time"]
        self.last_series_time = float(st[-1]) if st else -np.inf

    def check_settled(self):
        """The seed's protocol: kinetic energy fell by run.settle_ratio before fracture is allowed."""
        ratio = self.cfg.run.settle_ratio
        ke = np.asarray(self.series["kinetic_energy"])
        if ratio <= 0 or len(ke) < 2:
            return
        now = self.sim.kinetic_energy()
        drop = float(ke.max()) / now if now > 0 else float("inf")
        self.manifest["kinetic_energy_drop_at_fracture"] = drop
        if drop < ratio:
            from .simulation import UnstableError

            raise UnstableError(
                f"the scene did not settle: kinetic energy fell only {drop:.3g} x from its peak by "
                f"fracture.after_time = {self.cfg.fracture.after_time} s (run.settle_ratio = {ratio:g})",
                "give more damping (damping.pair_ratio, drag) or a longer fracture.after_time; set "
                "run.settle_ratio = 0 to skip this check", kind="did not settle")

    def next_frame_time(self) -> float:
        """Nominal time of the next regular frame (frame k at k output_interval)."""
        return self.frame_index * self.cfg.run.output_interval

    def keep_last_good(self):
        s = self.sim.state()
        self.last_good = (self.sim.time, s["pos"].copy(), s["vel"].copy(), self.sim.broken.copy())

    def _attrs(self) -> dict:
        cfg = self.cfg
        # dt: the run's time step (the fracture phase; settle.mode = "fast" settles with a larger one)
        return dict(dt=self.sim.dt_run, sea_level=cfg.water.sea_level, particle_diameter=self.pk.diameter,
                    config=cfg.to_toml(), lattice=self.pk.lattice, fracture_after_time=cfg.fracture.after_time,
                    water_enabled=cfg.water.enabled,
                    front_x=float(self.pk.geometry.front_x) if self.pk.geometry.front_x is not None else np.nan)

    def _static(self) -> dict:
        N = self.pk.n_particles
        return dict(position0=self.pk.positions, radius=np.full(N, self.pk.radius), mass=np.full(N, self.pk.mass),
                    fixed=self.sim.fixed.copy(), pairs=self.pk.bonds, length0=self.pk.length0)

    # ---- outputs
    def sample_series(self):
        self.last_series_time = self.sim.time
        s = self.sim.state()
        v = s["vel"]
        self.series["time"].append(self.sim.time)
        self.series["step"].append(self.sim.iter)
        self.series["kinetic_energy"].append(self.sim.kinetic_energy())
        self.series["broken_bonds"].append(int(self.sim.broken.sum()))
        self.series["max_speed"].append(float(np.sqrt(np.max(np.einsum("ij,ij->i", v, v)))) if len(v) else 0.0)

    def _series_arrays(self) -> dict:
        out = {k: np.asarray(v) for k, v in self.series.items()}
        out["dissipated_viscous"] = np.asarray([self.sim.dissipated["viscous"]])
        return out

    def frame_arrays(self) -> dict:
        s = self.sim.state()
        return dict(position=s["pos"].copy(), velocity=s["vel"].copy(), bond_strain=self.sim.bond_strain(),
                    bond_broken=self.sim.broken.copy())

    def write_frame(self, kind="regular", arrays=None, t=None):
        self.writer.write_frame(self.frame_index, self.sim.time if t is None else t,
                                arrays if arrays is not None else self.frame_arrays(), kind)
        self.frame_index += 1
        self.writer.publish(self._series_arrays(), self.sim.broken_time, self.manifest.get("status", "running"))

    def update_manifest(self, **kw):
        self.manifest.update(kw)
        sim = self.sim
        if sim is not None:
            M = max(self.pk.n_bonds, 1)
            self.manifest.update(n_steps=sim.iter, simulated_time=sim.time, wall_time_s=self.wall_stepping,
                                 broken_bonds=int(sim.broken.sum()),
                                 broken_percent=100.0 * float(sim.broken.sum()) / M,
                                 max_overload=sim.max_overload, median_overload=sim.median_overload,
                                 python_time_s=sim.timings["python"])
        write_manifest(self.dir, self.manifest)

    # ---- checkpoints
    def write_checkpoint(self, reason: str):
        sim = self.sim
        t0 = time.perf_counter()
        name = f"checkpoint_{sim.iter:09d}"
        tmp = self.dir / f".{name}.tmp"
        shutil.rmtree(tmp, ignore_errors=True)
        tmp.mkdir()
        sim.O.save(str(tmp / "scene.yade"))
        np.savez(tmp / "python.npz", broken=sim.broken, broken_time=sim.broken_time, submerged=sim.submerged,
                 touching=sim.touching,
                 drag_coef=sim.drag_coef, perm_force=sim.perm_force, loads=sim.loads,
                 fracture_on=np.array(sim.fracture_on), dissipated_viscous=np.array(sim.dissipated["viscous"]),
                 max_overload=np.array(sim.max_overload), median_overload=np.array(sim.median_overload),
                 frame_index=np.array(self.frame_index), wall_stepping=np.array(self.wall_stepping),
                 **{f"series_{k}": np.asarray(v) for k, v in self.series.items()})
        final = self.dir / name
        shutil.rmtree(final, ignore_errors=True)
        os.rename(tmp, final)
        atomic_write_text(self.dir / "checkpoint.json", json.dumps(
            dict(latest=name, iter=sim.iter, time=sim.time, frame_index=self.frame_index, reason=reason)))
        for old in self.dir.glob("checkpoint_*"):
            if old.name != name:
                shutil.rmtree(old, ignore_errors=True)
        self.last_checkpoint_wall = time.perf_counter()
        self.manifest.setdefault("checkpoints", []).append(dict(iter=sim.iter, time=sim.time, reason=reason))
        self.update_manifest()
        self.log.info(f"checkpoint at t = {sim.time:.4g} s (step {sim.iter}, {reason}) in "
                      f"{time.perf_counter() - t0:.2f} s")

    def restore_python_state(self, npz):
        sim = self.sim
        sim.broken[:] = npz["broken"]
        sim.broken_time[:] = npz["broken_time"]
        sim.touching[:] = npz["touching"]
        sim.submerged[:] = npz["submerged"]
        sim.drag_coef[:] = npz["drag_coef"]
        sim.rekey_drag_engines()
        sim.loads[:] = npz["loads"]
        sim.fracture_on = bool(npz["fracture_on"])
        sim.dissipated["viscous"] = float(npz["dissipated_viscous"])
        for key in ("max_overload", "median_overload"):  # absent in checkpoints of earlier versions
            if key in npz:
                setattr(sim, key, float(npz[key]))
        sim._laplacian = None
        self.frame_index = int(npz["frame_index"])
        self.wall_stepping = float(npz["wall_stepping"])
        for k in SERIES_KEYS:
            self.series[k] = list(npz[f"series_{k}"])
        sim.restore_perm_forces(npz["perm_force"])

    # ---- time loop
    def loop(self) -> int:
        sim, cfg, log = self.sim, self.cfg, self.log
        self._schedule()
        prog = Progress(cfg.run.duration, self.progress_enabled)
        frac_enabled = cfg.fracture.enabled
        interval = cfg.run.checkpoint_interval
        t_loop = time.perf_counter()
        it0 = sim.iter
        status = "completed"
        code = EXIT_OK
        T = cfg.run.duration
        si = cfg.series_interval
        sim.set_settling(not sim.fracture_on)
        if not sim.fracture_on:  # the step of the settling phase (settle.mode = "fast": its own)
            self.manifest["settle_dt"] = sim.dt
        with _Signals() as sig:
            try:
                while sim.time < T - 0.5 * sim.dt:
                    if frac_enabled and not sim.fracture_on and sim.time >= cfg.fracture.after_time - 0.5 * sim.dt:
                        self.check_settled()
                        sim.set_settling(False)
                        sim.enable_fracture()
                        self.manifest["fracture_start_step"] = sim.iter
                    t_step = time.perf_counter()
                    sim.advance()
                    it = sim.iter
                    self.wall_stepping += time.perf_counter() - t_step
                    end = sim.time >= T - 0.5 * sim.dt
                    if it % self.health_every == 0:
                        sim.health_check(*self.bounds)
                        self.keep_last_good()
                    sampled = False
                    if sim.time + sim.dt > self.last_series_time + si + 1e-12 * si or end:
                        self.sample_series()
                        sampled = True
                    if sim.time >= self.next_frame_time() - 0.5 * sim.dt or end:
                        sim.reconcile_bonds()
                        sim.health_check(*self.bounds)
                        self.keep_last_good()
                        if not sampled:
                            self.sample_series()
                        self.write_frame()
                        rate = (it - it0) / max(time.perf_counter() - t_loop, 1e-9)
                        prog.update(sim.time, it, int(sim.broken.sum()), rate,
                                    "fracture" if sim.fracture_on else "settling", sim.dt)
                        self.update_manifest()
                    if sig.received is not None:
                        break
                    if interval > 0 and time.perf_counter() - self.last_checkpoint_wall > interval:
                        self.write_checkpoint("interval")
            except self._unstable_type() as exc:
                status, code = "failed", EXIT_UNSTABLE
                log.error(f"{exc.kind}: {exc.reason}")
                log.error(f"hint: {exc.hint}")
                if self.last_good is not None:
                    t_good, pos, vel, broken = self.last_good
                    arrays = dict(position=pos, velocity=vel,
                                  bond_strain=ph.bond_strain(pos, self.pk.bonds, self.pk.length0), bond_broken=broken)
                    self.write_frame(kind="last_good", arrays=arrays, t=t_good)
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
                self.writer.publish(self._series_arrays(), sim.broken_time, "interrupted")
                return 128 + int(sig.received)
        self.finish(status)
        return code

    def _unstable_type(self):
        from .simulation import UnstableError

        return UnstableError

    def finish(self, status: str):
        sim = self.sim
        completed = status == "completed"
        (self.dir / ".pid").unlink(missing_ok=True)
        self.update_manifest(status=status, completed=False)
        self.writer.finalize(self._series_arrays(), sim.broken_time, status, completed)
        if completed:
            for old in self.dir.glob("checkpoint_*"):
                shutil.rmtree(old, ignore_errors=True)
            try:
                (self.dir / "checkpoint.json").unlink()
            except FileNotFoundError:
                pass
        self.update_manifest(status=status, completed=completed,
                             finished=datetime.now(timezone.utc).isoformat(timespec="seconds"))
        M = max(self.pk.n_bonds, 1)
        self.log.info(f"{status}: t = {sim.time:.4g} s, {sim.iter} steps, dt = {sim.dt:.4g} s, stepping wall time "
                      f"{self.wall_stepping:.1f} s ({1e6 * self.wall_stepping / max(sim.iter, 1) / max(self.pk.n_particles, 1):.2f}"
                      f" us per particle-step), broken bonds {int(sim.broken.sum())} "
                      f"({100.0 * sim.broken.sum() / M:.3f} %)")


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
    run.sim = run.Simulation(cfg, packing, log=log.info)
    sim = run.sim
    run.manifest.update(dt=sim.dt, versions=versions(), setup_time_s=time.perf_counter() - t0, status="running",
                        dt_ratio_to_critical=sim.dt / sim.dt_critical)
    run.writer = RunWriter(out, run._attrs(), run._static())
    run.sample_series()
    run.keep_last_good()
    run.write_frame()
    run.update_manifest()
    log.info(f"running {cfg.run.duration} s of simulated time (fracture after {cfg.fracture.after_time} s), "
             f"dt = {sim.dt:.4g} s, damping {cfg.damping.mode}")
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
    from .simulation import Simulation

    ck = run_dir / meta["latest"]
    run.sim = Simulation.from_checkpoint(cfg, packing, ck / "scene.yade", log=log.info)
    with np.load(ck / "python.npz") as npz:
        run.restore_python_state(npz)
    run.writer = RunWriter(run_dir, run._attrs(), None)
    run.writer.frames = [(i, t) for i, t in _existing_frames(run_dir) if i < run.frame_index]
    run.manifest.setdefault("resumed", []).append(dict(iter=run.sim.iter, time=run.sim.time,
                                                       at=datetime.now(timezone.utc).isoformat(timespec="seconds")))
    run.update_manifest(status="running", completed=False)
    log.info(f"resumed from {meta['latest']} at t = {run.sim.time:.4g} s (step {run.sim.iter})")
    return run.loop()


def write_pid(run_dir: Path) -> None:
    """Mark the folder as being run by this process (see run_alive)."""
    atomic_write_text(run_dir / ".pid", f"{os.getpid()}\n")


def run_alive(run_dir: Path) -> bool:
    """True if another live process is running this folder right now."""
    try:
        pid = int((Path(run_dir) / ".pid").read_text().strip())
    except (OSError, ValueError):
        return False
    if pid == os.getpid():
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:  # a recycled pid belongs to another program: only count hidem/python processes
        cmd = Path(f"/proc/{pid}/cmdline").read_bytes().decode(errors="replace")
        return "yade_scripts" in cmd or "hidem" in cmd or "batch.py" in cmd
    except OSError:
        return True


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
