"""``hidem sweep``: parameter sweeps, one process per run, distributed with Dask.

A sweep file (TOML)::

    [sweep]
    base = "../demo.toml"          # base configuration (relative to the sweep file)
    mode = "product"               # "product" (every combination) | "zip" (axes side by side)
    replicates = 1                 # runs per point; replicate k uses run.seed = base seed + k
    from = "runs/settled"          # optional: every point starts from this run's checkpoint (hidem run --from)
    [axes]                         # dotted config keys -> lists of values
    "particles.diameter" = [12.0, 10.0]
    [set]                          # fixed overrides for every run (optional)
    "run.duration" = 15.0

Every point's configuration is validated before anything runs (a typo in a
key fails at once, naming the key). Each run is ``hidem run`` in its own
process writing ``OUT/<run_id>/``; ``OUT/summary.csv`` gets one row per run
(parameters, status, metrics from the post-processing summary, cost) and is
rewritten atomically after every finished run.

Resuming: a run whose manifest says completed is skipped; an interrupted (or
died) run with a checkpoint continues with ``--resume``; anything else starts afresh.
With ``from``, one settled state is shared: the points may change only what a
branch may change (fracture, run, output, damping, settle and drag keys). A
failing run is recorded with its error and does not stop the others.

Distribution: a Dask ``LocalCluster`` in this process (inproc transport; its HTTP
servers on 127.0.0.1 only, no dashboard) with ``--jobs`` concurrent runs, or any running scheduler via ``--scheduler``
(e.g. started by dask-jobqueue on SLURM/PBS; the workers need the project and
a shared file system). ``--yade-batch-table FILE`` writes the equivalent table
for ``yade-batch FILE yade_scripts/app/batch.py`` instead.
"""
from __future__ import annotations

import csv
import io
import itertools
import json
import re
import subprocess
import sys
import time
import tomllib
from pathlib import Path

from glacier_setup.config import ConfigError, load_config, schema_keys

from postprocess.runfolder import atomic_write_text

SWEEP_KEYS = {"base", "mode", "replicates", "name", "from"}
PROJECT_ROOT = Path(__file__).resolve().parents[2]


class SweepError(ConfigError):
    """A sweep file that cannot be run as it is."""


# --------------------------------------------------------------------------
# reading and expanding
# --------------------------------------------------------------------------

def load_sweep(path: Path) -> dict:
    """Read and check a sweep file; returns {base, mode, replicates, axes, fixed, name}."""
    from glacier_setup.gridio import open_problem

    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise SweepError(f"{path}: not a text (UTF-8) sweep file") from None
    except OSError as exc:
        raise SweepError(open_problem(exc, path, "sweep file")) from None
    except tomllib.TOMLDecodeError as exc:
        raise SweepError(f"{path}: not valid TOML: {exc}") from None
    errors = []
    for sec in data:
        if sec not in ("sweep", "axes", "set"):
            errors.append(f"{path}: unknown section [{sec}] (allowed: [sweep], [axes], [set])")
        elif not isinstance(data[sec], dict):
            errors.append(f"{path}: '{sec}' must be a [{sec}] table of key = value lines, got {data[sec]!r}")
    if errors:
        raise SweepError(errors)
    sw = data.get("sweep", {})
    for k in sw:
        if k not in SWEEP_KEYS:
            errors.append(f"{path}: unknown key sweep.{k} (allowed: {', '.join(sorted(SWEEP_KEYS))})")
    base = sw.get("base")
    if not isinstance(base, str) or not base:
        errors.append(f"{path}: sweep.base must name the base configuration file")
        base_path = None
    else:
        base_path = (path.parent / base).resolve()
        if base_path.is_dir():
            errors.append(f"{path}: sweep.base = {base!r} is a folder ({base_path}): name the base configuration "
                          "file (TOML)")
        elif not base_path.is_file():
            errors.append(f"{path}: sweep.base = {base!r}: file not found ({base_path})")
    mode = sw.get("mode", "product")
    if mode not in ("product", "zip"):
        errors.append(f'{path}: sweep.mode = {mode!r}: must be "product" or "zip"')
    reps = sw.get("replicates", 1)
    if isinstance(reps, bool) or not isinstance(reps, int) or reps < 1:
        errors.append(f"{path}: sweep.replicates = {reps!r}: must be an integer >= 1")
    known = set(schema_keys())
    axes = data.get("axes", {})
    if not axes:
        errors.append(f"{path}: [axes] is empty: nothing to sweep")
    for k, v in axes.items():
        if k not in known:
            errors.append(f"{path}: axes key '{k}' is not a configuration key{_suggest(k, known)}")
        if not isinstance(v, list) or not v:
            errors.append(f"{path}: axes.'{k}' must be a non-empty list of values")
    fixed = data.get("set", {})
    for k in fixed:
        if k not in known:
            errors.append(f"{path}: set key '{k}' is not a configuration key{_suggest(k, known)}")
    if mode == "zip" and axes and len({len(v) for v in axes.values() if isinstance(v, list)}) > 1:
        errors.append(f"{path}: sweep.mode = \"zip\" needs axes of equal length, got "
                      + ", ".join(f"{k}: {len(v)}" for k, v in axes.items()))
    src = sw.get("from")
    from_dir = None
    if src is not None:
        from postprocess.runfolder import FolderError, RunFolder

        from_dir = (path.parent / src).resolve()
        try:
            if not RunFolder(from_dir).require(results=True).has_checkpoint:
                errors.append(f"{path}: sweep.from = {src!r}: {from_dir} has no checkpoint to start from")
        except FolderError as exc:
            errors.append(f"{path}: sweep.from = {src!r}: {exc}")
    if errors:
        raise SweepError(errors)
    return dict(base=base_path, mode=mode, replicates=reps, axes=axes, fixed=fixed,
                name=sw.get("name", path.stem), from_dir=from_dir)


def _suggest(key: str, known) -> str:
    import difflib

    m = difflib.get_close_matches(key, sorted(known), n=1)
    return f" (did you mean '{m[0]}'?)" if m else ""


def _short(key: str, keys: list[str]) -> str:
    name = key.split(".", 1)[1]
    clash = sum(1 for k in keys if k.split(".", 1)[1] == name) > 1
    return key.replace(".", "_") if clash else name


def _fmt(v) -> str:
    if isinstance(v, float):
        s = f"{v:g}"
    elif isinstance(v, list):
        s = "-".join(_fmt(x) for x in v) or "none"
    else:
        s = str(v)
    return re.sub(r"[^A-Za-z0-9.+-]", "", s)


def expand(sweep: dict) -> list[dict]:
    """The sweep's points: [{run_id, overrides (dotted -> value), params, replicate}]."""
    keys = list(sweep["axes"])
    values = [sweep["axes"][k] for k in keys]
    combos = list(zip(*values)) if sweep["mode"] == "zip" else list(itertools.product(*values))
    base_cfg = load_config(sweep["base"], [], extra=dict(sweep["fixed"]))
    points = []
    # replicate-major: every point's first member, then every point's second, ...; a sweep stopped part-way
    # (or a session that ends) leaves every point with about the same number of members
    for rep in range(sweep["replicates"]):
        for combo in combos:
            over = dict(sweep["fixed"])
            over.update(dict(zip(keys, combo)))
            if sweep["replicates"] > 1:
                over["run.seed"] = base_cfg.run.seed + rep
            rid = "_".join(f"{_short(k, keys)}={_fmt(v)}" for k, v in zip(keys, combo))
            if sweep["replicates"] > 1:
                rid += f"_r{rep}"
            points.append(dict(run_id=rid, overrides=over, params=dict(zip(keys, combo)), replicate=rep))
    ids = [p["run_id"] for p in points]
    if len(set(ids)) != len(ids):
        raise SweepError("two sweep points get the same run id; make the axis values distinct")
    return points


def validate_points(sweep: dict, points: list[dict]) -> list:
    """Validate every point's configuration up front; returns the Config objects."""
    cfgs, errors = [], []
    for p in points:
        try:
            cfgs.append(load_config(sweep["base"], [], extra=p["overrides"]))
        except ConfigError as exc:
            errors.extend(f"sweep point {p['run_id']}: {e}" for e in exc.errors)
    if errors:
        raise SweepError(errors)
    return cfgs


# --------------------------------------------------------------------------
# one run (executed on a Dask worker)
# --------------------------------------------------------------------------

def run_point(config_file: str, run_dir: str, hidem_python: str, project_root: str,
              from_dir: str | None = None) -> dict:
    """Run (or resume) one sweep point in its own process; returns a result row (never raises).

    ``from_dir``: the point starts from that run's checkpoint (``hidem run --from``), e.g. one settled state
    shared by every point of the sweep.
    """
    run_dir = Path(run_dir)
    t0 = time.time()
    manifest = run_dir / "manifest.json"
    status = _status(run_dir)
    if status in ("completed", "resumable") and not _same_config(config_file, run_dir):
        status = "restart"  # the folder holds a run of another configuration: run this one afresh
    if status == "completed":
        return dict(status="completed", exit_code=0, skipped=True, error="", elapsed_s=0.0)
    from postprocess.runfolder import RunFolder, run_alive

    if run_alive(run_dir):
        return dict(status="running elsewhere", exit_code="", skipped=True, error="another process runs it now",
                    elapsed_s=0.0)
    if status == "resumable":
        cmd = [hidem_python, "-m", "yade_scripts.app.cli", "run", "--resume", str(run_dir), "--quiet", "--no-progress"]
    else:
        cmd = [hidem_python, "-m", "yade_scripts.app.cli", "run", config_file, "--out", str(run_dir), "--force",
               "--quiet", "--no-progress"] + (["--from", str(from_dir)] if from_dir else [])
    try:
        p = subprocess.run(cmd, cwd=project_root, capture_output=True, text=True)
        code, err = p.returncode, p.stderr
    except OSError as exc:
        code, err = -1, str(exc)
    row = dict(exit_code=code, skipped=False, elapsed_s=time.time() - t0,
               error=" | ".join(err.strip().splitlines()[-3:]) if code != 0 else "")
    folder = RunFolder(run_dir)
    row["status"] = _folder_status(folder) if manifest.exists() else ("failed" if code else "unknown")
    if code != 0 and row["status"] in ("running", "building", "unknown", "died"):
        row["status"] = "failed"  # the process died without saying why (killed?)
    if code != 0 and manifest.exists():
        try:
            fail = folder.manifest.get("failure")
        except ValueError:
            fail = None
        if fail:
            row["error"] = f"{fail.get('kind', 'failed')}: {fail['reason']}; {fail['hint']}"
        elif not row["error"]:
            row["error"] = f"exit code {code}" + (" (killed by a signal)" if code < 0 else "")
    if code == 0 and row["status"] == "completed":
        try:
            from postprocess.post import summarize

            folder.write_summary(summarize(folder))
        except Exception as exc:  # the run itself is fine; the row says what went wrong
            row["error"] = f"post-processing failed: {exc}"
    return row


def _same_config(config_file: str, run_dir: Path) -> bool:
    """True if the run folder was made from the same configuration (compared as validated Configs)."""
    from glacier_setup.config import ConfigError, load_config
    from postprocess.runfolder import RunFolder

    try:
        return load_config(config_file) == RunFolder(run_dir).config
    except (ConfigError, ValueError, OSError):
        return False


def _folder_status(folder) -> str:
    try:
        return folder.status
    except ValueError:
        return "unknown"


def _status(run_dir: Path) -> str:
    """new | completed | resumable | restart, for deciding what a sweep does with a point's folder."""
    from postprocess.runfolder import RunFolder

    folder = RunFolder(run_dir)
    if not (run_dir / "manifest.json").exists():
        return "new"
    try:
        if folder.completed:
            return "completed"
        if folder.status == "failed":
            return "restart"   # resuming would repeat the failure
    except ValueError:
        return "new"
    if folder.has_checkpoint:
        return "resumable"
    return "restart"


# --------------------------------------------------------------------------
# the sweep
# --------------------------------------------------------------------------

METRICS = ("broken_percent", "broken_bonds", "settling_kinetic_energy_ratio", "max_crevasse_strain",
           "crevasse_bonds", "furthest_upstream_crevasse_from_front", "surface_speed_median_m_per_day",
           "n_particles", "n_bonds", "dt", "wall_time_s", "n_steps")


def _row(point: dict, result: dict, run_dir: Path) -> dict:
    row = dict(run_id=point["run_id"], replicate=point["replicate"])
    row.update({k: json.dumps(v) if isinstance(v, list) else v for k, v in point["params"].items()})
    row.update(status=result.get("status", "pending"), exit_code=result.get("exit_code", ""),
               error=result.get("error", ""), skipped=result.get("skipped", ""))
    from postprocess.runfolder import RunFolder

    s = RunFolder(run_dir).summary
    if s:
        for k in METRICS:
            row[k] = s.get(k, "")
    return row


def write_summary(out: Path, rows: list[dict]) -> None:
    keys = list(dict.fromkeys(k for r in rows for k in r))
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=keys)
    w.writeheader()
    w.writerows(rows)
    atomic_write_text(out / "summary.csv", buf.getvalue())


def yade_batch_command(table: str, out_dir: Path) -> str:
    """The yade-batch command line that keeps its logs under the sweep's folder (not the working directory), with
    YADE_PREFIX set to the compiled engines' prefix when they are built (YADE finds its plugins as it starts).

    yade-batch's ``--log FORMAT`` names each job's log (``@``: the table's description column, here the run id)
    and ``--global-log`` takes its own output.
    """
    from ..model import plugin

    logs = Path(out_dir) / "yade-batch-logs"
    pre = plugin.prefix()   # the compiled engines load in the yade processes only through YADE's own plugin scan
    env = f"YADE_PREFIX='{pre}' " if pre else ""
    return (f"{env}yade-batch --log '{logs}/@.log' --global-log '{logs}/yade-batch.log' {table} "
            "yade_scripts/app/batch.py")


def yade_batch_table(sweep: dict, points: list[dict], out_dir: Path) -> str:
    """The yade-batch table: description, config file, output folder, one column per dotted key."""
    keys = sorted({k for p in points for k in p["overrides"]})
    cols = ["description", "config", "out"] + [k.replace(".", "__") for k in keys]
    lines = [f"# yade-batch table written by hidem sweep; run: {yade_batch_command('THIS_FILE', out_dir)}",
             " ".join(cols)]
    for p in points:
        vals = [p["run_id"], repr(str(sweep["base"])), repr(str(out_dir / p["run_id"]))]
        for k in keys:
            v = p["overrides"].get(k, "*")
            vals.append(v if v == "*" else repr(v).replace(" ", ""))
        lines.append(" ".join(vals))
    return "\n".join(lines) + "\n"


#: s between the sweep's progress lines while no run finishes
PROGRESS_EVERY = 60.0


def work_fraction(run) -> float:
    """How much of one run (a folder path or an open RunFolder) is done, 0..1: 1 if completed, else its
    manifest's ``simulated_time`` over ``run.duration`` (0 without a readable manifest)."""
    from postprocess.runfolder import RunFolder

    folder = run if isinstance(run, RunFolder) else RunFolder(run)
    try:
        if folder.completed:
            return 1.0
        return min(1.0, float(folder.manifest.get("simulated_time", 0.0)) / float(folder.config.run.duration))
    except (ValueError, OSError):
        return 0.0


def progress_line(name: str, pending: list[dict], out: Path, total: int, failed: int, elapsed: float,
                  work_at_start: float = 0.0) -> str:
    """One line of sweep progress: done / running / failed / waiting and an ETA.

    Running runs are those whose manifest says "running"; their simulated time (manifest
    ``simulated_time`` against ``run.duration``) gives the fraction done of each. Work counts a
    finished run as 1 and a running one as its fraction; ``work_at_start`` is the work that was
    already done when this sweep started (runs completed earlier, checkpoints resumed), which took
    none of ``elapsed``. ETA = elapsed x (work left) / (work done since the start); "?" until some
    work has been done.
    """
    from postprocess.runfolder import RunFolder

    running, frac = 0, 0.0
    for p in pending:
        folder = RunFolder(out / p["run_id"])
        try:
            if folder.manifest.get("status") == "running":
                running += 1
                frac += work_fraction(folder)   # the manifest just read, not read again
        except (ValueError, OSError):
            continue
    done = total - len(pending)
    work = done + frac
    since = work - work_at_start
    eta = elapsed * (total - work) / since if since > 1e-9 else float("nan")
    from .runner import format_duration

    return (f"sweep {name}: {done - failed} done, {running} running, {failed} failed, "
            f"{len(pending) - running} waiting; elapsed {format_duration(elapsed)}, ETA {format_duration(eta)}")


def local_cluster(jobs: int):
    """An in-process Dask cluster for ``jobs`` concurrent runs that listens on loopback only.

    The scheduler and worker talk over ``inproc://`` (no socket). Dask still starts an HTTP
    server on each of them (health and metrics routes; ``dashboard_address=None`` does not stop
    it, it then binds ``0.0.0.0:8787``): both are bound to ``127.0.0.1`` on a free port and the
    scheduler's dashboard is off. Each task only waits on its own ``hidem run`` process, so one
    worker with ``jobs`` threads is enough.
    """
    from distributed import LocalCluster

    return LocalCluster(n_workers=1, threads_per_worker=max(1, jobs), processes=False,
                        dashboard_address="127.0.0.1:0", worker_dashboard_address="127.0.0.1:0",
                        scheduler_kwargs={"dashboard": False})


def check_sweep_folder(out: Path, run_ids: list[str]) -> None:
    """``out`` must be new, empty or a sweep folder of this tool: every entry is ``configs``, ``summary.csv``,
    ``yade-batch-logs``, a point's run folder (each of those is then replaced only by ``hidem run --force``'s
    own rule) or a run folder of this tool from an earlier sweep of other points (left as it is). Raises
    SweepError naming what else is there."""
    from postprocess.runfolder import (RUN_FOLDER_ENTRIES, FolderError, check_replaceable, is_run_manifest)

    def earlier_run(p: Path) -> bool:
        try:
            return p.is_dir() and check_replaceable(p, "run folder", RUN_FOLDER_ENTRIES, is_run_manifest)
        except FolderError:
            return False

    try:
        earlier = [p.name for p in out.iterdir() if p.name not in run_ids and earlier_run(p)] if out.is_dir() else []
        check_replaceable(out, "sweep folder", ("configs", "summary.csv", "yade-batch-logs", *run_ids, *earlier))
    except FolderError as exc:
        raise SweepError(str(exc)) from None
    except OSError as exc:
        raise SweepError(f"{out}: cannot be read ({exc.strerror or exc})") from None


def check_point_memory(points: list[dict], cfgs: list, jobs: int, available=None) -> None:
    """Refuse (SweepError, before any run starts) points whose run would not fit this machine's memory, alone or
    ``jobs`` at a time (the largest ``jobs`` estimates together); the geometry of each point is built, no lattice.
    """
    from glacier_setup import costs
    from glacier_setup.geometry import build_geometry

    available = costs.available_memory() if available is None else available
    if available is None:
        return
    errors, needs = [], []
    for p, cfg in zip(points, cfgs):
        try:
            costs.check_raster(cfg, available)
            geom = build_geometry(cfg)
        except ValueError as exc:   # the geometry's own problems (GeometryError, MemoryLimitError)
            errors.append(f"sweep point {p['run_id']}: {exc}")
            continue
        est = costs.size_estimate(cfg, geom)
        msg = costs.memory_problem(cfg, geom, est, "run", available)
        if msg:
            errors.append(f"sweep point {p['run_id']}: {msg}")
        needs.append((est.needed("run"), p["run_id"]))
    if errors:
        raise SweepError(errors)
    k = min(max(1, jobs), len(needs))
    top = sorted(needs, reverse=True)[:k]
    total = sum(n for n, _ in top)
    if k > 1 and total > available[0]:
        raise SweepError(f"--jobs {jobs}: the {k} largest points ({', '.join(r for _, r in top)}) would need about "
                         f"{costs.format_bytes(total)} of memory together, more than the "
                         f"{costs.format_bytes(available[0])} this machine has available ({available[1]}): use "
                         f"fewer --jobs")


def connect(scheduler: str):
    """A Dask client of the scheduler at ``scheduler`` (tcp://host:port); SweepError (one line) when nobody answers
    there. A plain TCP probe first, so that a wrong address fails at once instead of after Dask's 30 s timeout."""
    import socket
    from urllib.parse import urlparse

    from distributed import Client

    try:
        u = urlparse(scheduler)
        host, port = u.hostname, u.port
    except ValueError:
        host = port = None
    if not host or not port:
        raise SweepError(f"--scheduler {scheduler}: not a scheduler address of the form tcp://host:port")
    try:
        socket.create_connection((host, port), timeout=10).close()
    except OSError as exc:
        raise SweepError(f"--scheduler {scheduler}: no Dask scheduler answers there ({exc.strerror or exc}); start "
                         "one (dask scheduler, or dask-jobqueue on a cluster) or leave out --scheduler to run on "
                         "a local cluster") from None
    try:
        return Client(scheduler, timeout="30s")
    except (OSError, TimeoutError) as exc:
        raise SweepError(f"--scheduler {scheduler}: something answers there but not a Dask scheduler "
                         f"({type(exc).__name__}: {exc})") from None


def run_sweep(path: Path, out: Path, jobs: int = 1, scheduler: str | None = None, batch_table: str | None = None,
              dry_run: bool = False, done_elsewhere=()) -> int:  # noqa: C901
    """Run a sweep file into ``out`` (see module docstring); returns 0 if every run completed, else 1.

    ``done_elsewhere``: run ids whose results the caller already holds from another machine or session (the
    seed study's member archive); such a point is not run while ``out`` has no folder of it, and its summary row
    says "done elsewhere".

    Everything is checked before a folder is made or a run starts: the sweep file, every point's configuration,
    the output folder (new, empty or a sweep folder of this tool, writable), every point's memory on a local
    cluster (on a scheduler's workers each run checks its own) and the scheduler's address.
    """
    from postprocess.runfolder import FolderError, check_writable

    if jobs < 1:
        raise SweepError(f"jobs = {jobs}: the number of runs at once must be >= 1")
    sweep = load_sweep(path)
    points = expand(sweep)
    cfgs = validate_points(sweep, points)
    out = Path(out).resolve()
    check_sweep_folder(out, [p["run_id"] for p in points])
    try:
        check_writable(out, "sweep folder")
    except FolderError as exc:
        raise SweepError(str(exc)) from None
    if batch_table:
        Path(batch_table).write_text(yade_batch_table(sweep, points, out))
        (out / "yade-batch-logs").mkdir(parents=True, exist_ok=True)
        print(f"wrote yade-batch table {batch_table} ({len(points)} runs); run it with\n  "
              f"{yade_batch_command(str(batch_table), out)}")
        return 0
    if dry_run:
        for p in points:
            st = _status(out / p["run_id"])
            print(f"{p['run_id']}: {'done elsewhere' if st == 'new' and p['run_id'] in done_elsewhere else st}")
        return 0
    if not scheduler:
        check_point_memory(points, cfgs, jobs)
    from distributed import Client, wait
    from distributed.utils import TimeoutError as DaskTimeout

    cluster = None
    if scheduler:
        client = connect(scheduler)
    else:
        cluster = local_cluster(jobs)
        client = Client(cluster)
    failed = 0
    try:
        out.mkdir(parents=True, exist_ok=True)
        cfg_dir = out / "configs"
        cfg_dir.mkdir(exist_ok=True)
        for p, c in zip(points, cfgs):
            atomic_write_text(cfg_dir / f"{p['run_id']}.toml", c.to_toml())
        status = {p["run_id"]: _status(out / p["run_id"]) for p in points}
        status.update({i: "done elsewhere" for i in done_elsewhere if status.get(i) == "new"})
        rows = {p["run_id"]: _row(p, dict(status=status[p["run_id"]]), out / p["run_id"]) for p in points}
        write_summary(out, list(rows.values()))
        # work already done (completed runs, checkpoints to resume), measured before any run starts: it takes none
        # of this sweep's time
        work_at_start = sum(work_fraction(out / p["run_id"]) for p in points
                            if status[p["run_id"]] in ("completed", "resumable")
                            and _same_config(str(cfg_dir / f"{p['run_id']}.toml"), out / p["run_id"]))

        where = scheduler or f"a local Dask cluster ({max(1, jobs)} at once)"
        elsewhere = [p for p in points if status[p["run_id"]] == "done elsewhere"]
        print(f"sweep {sweep['name']}: {len(points) - len(elsewhere)} runs on {where}"
              + (f" ({len(elsewhere)} more done elsewhere, not run again)" if elsewhere else ""), file=sys.stderr)
        futures = {}
        for p in points:
            if status[p["run_id"]] == "done elsewhere":
                continue
            f = client.submit(run_point, str(cfg_dir / f"{p['run_id']}.toml"), str(out / p["run_id"]), sys.executable,
                              str(PROJECT_ROOT), str(sweep["from_dir"]) if sweep["from_dir"] else None,
                              key=f"hidem-{sweep['name']}-{p['run_id']}-{time.time_ns()}", pure=False)
            futures[f] = p
        pending, t_start = set(futures), time.time()
        while pending:
            try:
                finished, pending = wait(pending, timeout=PROGRESS_EVERY, return_when="FIRST_COMPLETED")
            except DaskTimeout:
                finished = set()
            for fut in finished:
                p = futures[fut]
                try:
                    res = fut.result()
                except Exception as exc:  # a worker died: record it, go on
                    res = dict(status="failed", exit_code=-1, error=f"worker error: {exc}")
                rows[p["run_id"]] = _row(p, res, out / p["run_id"])
                write_summary(out, list(rows.values()))
                if res.get("status") != "completed":
                    failed += 1
                print(f"  {p['run_id']}: {res.get('status')}" + (f" ({res['error']})" if res.get("error") else ""),
                      file=sys.stderr)
            print(progress_line(sweep["name"], [futures[f] for f in pending], out, len(futures), failed,
                                time.time() - t_start, work_at_start), file=sys.stderr, flush=True)
    except KeyboardInterrupt:
        print("sweep interrupted: runs in progress write checkpoints; call hidem sweep again to resume",
              file=sys.stderr)
        return 130
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    print(f"sweep {sweep['name']}: {len(futures) - failed} of {len(futures)} runs completed"
          + (f" ({len(points) - len(futures)} done elsewhere)" if len(futures) < len(points) else "") + "; summary: "
          f"{out / 'summary.csv'}", file=sys.stderr)
    return 0 if failed == 0 else 1
