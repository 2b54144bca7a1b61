"""Sweeps: Dask on loopback, resume, failure isolation, yade-batch table."""
from __future__ import annotations

import csv
import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import ROOT, hidem

TINY = {"scene.length": 20.0, "scene.width": 10.0, "scene.height": 8.0, "particles.min_layers": 3,
        "run.duration": 0.3, "fracture.after_time": 0.1, "run.output_interval": 0.1,
        "run.settle_ratio": 0.0}


def write_sweep(path: Path, axes: dict, fixed: dict = TINY, mode: str = "product", base: str | None = None):
    base = base or str(ROOT / "configs" / "defaults.toml")
    lines = ["[sweep]", f'base = "{base}"', f'mode = "{mode}"', "", "[axes]"]
    lines += [f'"{k}" = {json.dumps(v)}' for k, v in axes.items()]
    lines += ["", "[set]"] + [f'"{k}" = {json.dumps(v)}' for k, v in fixed.items()]
    path.write_text("\n".join(lines) + "\n")
    return path


def read_summary(out: Path) -> dict:
    with open(out / "summary.csv") as fh:
        return {r["run_id"]: r for r in csv.DictReader(fh)}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def dask_cluster():
    """A Dask scheduler and one worker on 127.0.0.1 (no dashboards; their HTTP servers, which Dask starts even
    without one, on 127.0.0.1 too); stopped afterwards. Yields (address, [scheduler, worker] processes)."""
    port = free_port()
    addr = f"tcp://127.0.0.1:{port}"
    sched = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                              "--port", str(port), "--no-dashboard", "--dashboard-address", "127.0.0.1:0"],
                             stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, cwd=ROOT)
    worker = None
    try:
        for _ in range(100):
            try:
                socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
                break
            except OSError:
                time.sleep(0.1)
        worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", addr, "--nthreads", "2",
                                   "--host", "127.0.0.1", "--no-dashboard", "--dashboard-address", "127.0.0.1:0",
                                   "--nworkers", "1"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT)
        yield addr, [sched, worker]
    finally:
        for p in (worker, sched):
            if p is not None:
                p.terminate()
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    p.kill()


@pytest.mark.yade
def test_two_point_sweep_through_a_loopback_dask_scheduler(tmp_path, dask_cluster):
    sw = write_sweep(tmp_path / "s.toml", {"particles.diameter": [2.0, 2.5]})
    out = tmp_path / "out"
    addr, procs = dask_cluster
    p = hidem("sweep", sw, "--out", out, "--scheduler", addr, timeout=600)
    assert p.returncode == 0, p.stderr
    psutil = pytest.importorskip("psutil")
    listening = {c.laddr.ip for proc in procs for c in psutil.Process(proc.pid).net_connections(kind="inet")
                 if c.status == psutil.CONN_LISTEN}
    assert listening and listening <= {"127.0.0.1", "::1"}, listening
    rows = read_summary(out)
    assert set(rows) == {"diameter=2", "diameter=2.5"}
    for rid, r in rows.items():
        assert r["status"] == "completed"
        assert float(r["wall_time_s"]) > 0 and r["broken_percent"] != ""
        m = json.loads((out / rid / "manifest.json").read_text())
        assert m["completed"] and (out / rid / "post" / "summary.json").exists()  # the one summary location
    d2 = json.loads((out / "diameter=2.5" / "manifest.json").read_text())
    assert "particles.diameter" in (out / "configs" / "diameter=2.5.toml").read_text() or d2


@pytest.mark.yade
def test_sweep_isolates_failures_and_resumes(tmp_path):
    """One run fails on purpose (unstable dt, exit 3), one is killed: the others finish; a second call
    skips completed runs and re-runs only what did not complete."""
    sw = write_sweep(tmp_path / "s.toml", {"run.dt": ["auto", 0.004, "auto"],
                                           "run.duration": [0.3, 0.3, 30.0]},
                     fixed=dict(TINY, **{"run.allow_unstable_dt": True}), mode="zip")
    # the long point (run.duration 30 s) is killed by this test while it runs
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "yade_scripts.app.cli", "sweep", str(sw), "--out", str(out),
                             "--jobs", "3"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    long_id = "dt=auto_duration=30"
    t0 = time.time()
    while not (out / long_id / "run.h5").exists():
        assert time.time() - t0 < 300, "the long run never started"
        time.sleep(0.2)
    pids = subprocess.run(["pgrep", "-f", "--", f"--out {out / long_id}"], capture_output=True, text=True).stdout.split()
    assert pids
    for pid in pids:
        os.kill(int(pid), signal.SIGKILL)
    _, err = proc.communicate(timeout=600)
    assert proc.returncode == 1, err  # not every run completed
    rows = read_summary(out)
    assert rows["dt=auto_duration=0.3"]["status"] == "completed"
    assert rows["dt=0.004_duration=0.3"]["status"] == "failed"
    assert rows["dt=0.004_duration=0.3"]["exit_code"] == "3"
    assert "unstable" in rows["dt=0.004_duration=0.3"]["error"]
    assert rows[long_id]["status"] != "completed"
    assert json.loads((out / long_id / "manifest.json").read_text())["completed"] is False
    done = json.loads((out / "dt=auto_duration=0.3" / "manifest.json").read_text())
    # second call: the completed run is skipped (its files untouched)
    sw2 = write_sweep(tmp_path / "s.toml", {"run.dt": ["auto", 0.004, "auto"],
                                            "run.duration": [0.3, 0.3, 0.5]},
                      fixed=dict(TINY, **{"run.allow_unstable_dt": True}), mode="zip")
    p = hidem("sweep", sw2, "--out", out, "--jobs", "2", timeout=600)
    rows = read_summary(out)
    assert rows["dt=auto_duration=0.3"]["skipped"] == "True"
    assert json.loads((out / "dt=auto_duration=0.3" / "manifest.json").read_text())["finished"] == done["finished"]
    assert rows["dt=auto_duration=0.5"]["status"] == "completed"
    assert rows["dt=0.004_duration=0.3"]["status"] == "failed" and p.returncode == 1


def test_sweep_with_unknown_key_is_refused(tmp_path):
    sw = write_sweep(tmp_path / "s.toml", {"particles.diamter": [2.0]})
    p = hidem("sweep", sw, "--out", tmp_path / "out")
    assert p.returncode == 2 and "axes key 'particles.diamter' is not a configuration key" in p.stderr
    assert "did you mean 'particles.diameter'" in p.stderr and "Traceback" not in p.stderr
    assert not (tmp_path / "out").exists()


def test_sweep_with_bad_value_is_refused_before_running(tmp_path):
    sw = write_sweep(tmp_path / "s.toml", {"particles.diameter": [2.0, -1.0]})
    p = hidem("sweep", sw, "--out", tmp_path / "out")
    assert p.returncode == 2 and "sweep point diameter=-1" in p.stderr and "must be > 0" in p.stderr


def test_yade_batch_table(tmp_path):
    sw = write_sweep(tmp_path / "s.toml", {"particles.diameter": [2.0, 2.5], "undercut.shape": ["box"]})
    table = tmp_path / "table.txt"
    p = hidem("sweep", sw, "--out", tmp_path / "out", "--yade-batch-table", table)
    assert p.returncode == 0, p.stderr
    lines = [ln for ln in table.read_text().splitlines() if ln and not ln.startswith("#")]
    header = lines[0].split()
    assert header[:3] == ["description", "config", "out"] and "particles__diameter" in header
    assert len(lines) == 3
    # the logs go under the sweep's folder, not into the working directory
    assert f"--log '{tmp_path / 'out' / 'yade-batch-logs'}/@.log'" in p.stdout
    assert (tmp_path / "out" / "yade-batch-logs").is_dir()


@pytest.mark.yade
def test_batch_script_runs_one_table_line_under_yade(tmp_path):
    """yade_scripts/app/batch.py reads its line the way yade-batch passes it (YADE_BATCH=table:line)."""
    sw = write_sweep(tmp_path / "s.toml", {"particles.diameter": [2.5]})
    table = tmp_path / "table.txt"
    hidem("sweep", sw, "--out", tmp_path / "out", "--yade-batch-table", table, check=True)
    n = next(i for i, ln in enumerate(table.read_text().splitlines(), 1) if ln.startswith("diameter="))
    from yade_scripts.model import plugin

    env = dict(os.environ, YADE_BATCH=f"{table}:{n}")
    if plugin.prefix():   # as the printed yade-batch command sets it
        env["YADE_PREFIX"] = plugin.prefix()
    p = subprocess.run(["/usr/bin/yade", "-n", "-x", str(ROOT / "yade_scripts" / "app" / "batch.py")], cwd=ROOT, env=env,
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    m = json.loads((tmp_path / "out" / "diameter=2.5" / "manifest.json").read_text())
    assert m["completed"] and m["n_particles"] > 0
    assert m["engines"] == ("compiled" if plugin.prefix() else "python")


def test_sweep_progress_line_counts_and_estimates(tmp_path, make_config):
    """done / running / failed / waiting, and an ETA from the work done (a running run counts its fraction)."""
    from postprocess.runfolder import write_manifest
    from yade_scripts.app.sweep import progress_line

    cfg = make_config("run.duration=10")
    for rid, status, t in (("a", "running", 5.0), ("b", "building", 0.0)):
        d = tmp_path / rid
        d.mkdir()
        (d / "config.resolved.toml").write_text(cfg.to_toml())
        write_manifest(d, dict(status=status, simulated_time=t, completed=False))
    pending = [dict(run_id="a"), dict(run_id="b"), dict(run_id="c")]   # c: no folder yet
    line = progress_line("s", pending, tmp_path, total=5, failed=1, elapsed=100.0)
    # 2 finished (1 of them failed) + 0.5 of a: 2.5 of 5 runs in 100 s -> 100 s left
    assert "1 done, 1 running, 1 failed, 2 waiting" in line and "ETA 1 min 40 s" in line


def test_sweep_progress_eta_ignores_work_done_before_the_sweep(tmp_path, make_config):
    """A resumed sweep: runs completed earlier and the resumed checkpoint's part took none of the elapsed time,
    so the ETA comes only from the work done since the start."""
    from postprocess.runfolder import write_manifest
    from yade_scripts.app.sweep import progress_line, work_fraction

    cfg = make_config("run.duration=10")
    d = tmp_path / "a"
    d.mkdir()
    (d / "config.resolved.toml").write_text(cfg.to_toml())
    write_manifest(d, dict(status="running", simulated_time=9.0, completed=False))
    assert work_fraction(d) == pytest.approx(0.9)
    assert work_fraction(tmp_path / "nothing") == 0.0
    # 4 runs done before the sweep, a resumed at 8 s of 10: 4.8 of 5 at the start; after 60 s it is at 9 s,
    # so 0.1 run per minute and 0.1 run left -> 1 min (without the baseline the ETA would be ~1 s)
    line = progress_line("s", [dict(run_id="a")], tmp_path, total=5, failed=0, elapsed=60.0, work_at_start=4.8)
    assert "4 done, 1 running, 0 failed, 0 waiting" in line and "ETA 1 min 00 s" in line
    # nothing done yet since the start: no estimate rather than a wrong one
    line = progress_line("s", [dict(run_id="a")], tmp_path, total=5, failed=0, elapsed=5.0, work_at_start=4.9)
    assert line.endswith("ETA ?")


def test_local_sweep_cluster_listens_on_loopback_only():
    """The in-process cluster of ``hidem sweep`` opens no socket beyond 127.0.0.1 (Dask starts HTTP
    servers even without a dashboard; left to itself it binds 0.0.0.0:8787), and runs a task."""
    psutil = pytest.importorskip("psutil")
    from distributed import Client

    from yade_scripts.app.sweep import local_cluster

    def listening():
        return {(c.laddr.ip, c.laddr.port) for c in psutil.Process().net_connections(kind="inet")
                if c.status == psutil.CONN_LISTEN}

    before = listening()
    cluster = local_cluster(2)
    try:
        with Client(cluster) as client:
            assert client.submit(lambda x: x + 1, 1).result() == 2
            opened = listening() - before
    finally:
        cluster.close()
    assert opened, "expected Dask's HTTP servers to be listening"
    assert all(ip in ("127.0.0.1", "::1") for ip, _ in opened), opened


def test_points_done_elsewhere_are_not_run_and_say_so(tmp_path, capsys):
    """A point the caller holds from another session (the seed study's member archive) is not run while the
    sweep folder has no folder of it: the dry run and the summary row say "done elsewhere", and with every
    point held the sweep completes without starting a run."""
    from yade_scripts.app.sweep import run_sweep

    sw = write_sweep(tmp_path / "s.toml", {"particles.diameter": [6.0, 5.0]})
    out = tmp_path / "out"
    assert run_sweep(sw, out, dry_run=True, done_elsewhere=["diameter=6"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "diameter=6: done elsewhere" in lines and "diameter=5: new" in lines
    assert run_sweep(sw, out, done_elsewhere=["diameter=6", "diameter=5"]) == 0
    rows = read_summary(out)
    assert {r["status"] for r in rows.values()} == {"done elsewhere"}
    assert not (out / "diameter=6").exists() and not (out / "diameter=5").exists()
    assert "0 of 0 runs completed (2 done elsewhere)" in capsys.readouterr().err
