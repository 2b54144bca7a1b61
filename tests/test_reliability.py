"""Reliability: bad input, numerical failure, checkpoints, crash safety, determinism."""
from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from conftest import ROOT, hidem, sets

# The small overhang of the benchmarks (227 particles) breaking at its root soon after 1 s.
KILL = ["fracture.after_time=1.0", "run.output_interval=0.5"]



def start_run(out: Path, *extra, duration=6.0, checkpoint=0.0):
    cmd = [sys.executable, "-m", "yade_scripts.app.cli", "run", "configs/bench_block.toml", "--out", str(out), "--no-progress",
           "--quiet", *sets(*KILL, *[f"run.duration={duration}", f"run.checkpoint_interval={checkpoint}", *extra])]
    return subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def final_frame(run_dir: Path) -> dict:
    with h5py.File(run_dir / "run.h5", "r") as f:
        names = sorted(f["frames"])
        g = f["frames"][names[-1]]
        return dict(n=len(names), time=g.attrs["time"], position=g["position"][()], broken=g["bond_broken"][()],
                    series=f["series/kinetic_energy"][()], completed=bool(f.attrs["completed"]),
                    cause=f["bonds/broken_cause"][()], load=f["bonds/broken_load_ratio"][()],
                    broken_time=f["bonds/broken_time"][()])


def wait_for(path: Path, timeout: float = 120.0):
    t0 = time.time()
    while not path.exists():
        if time.time() - t0 > timeout:
            raise AssertionError(f"{path} did not appear within {timeout} s")
        time.sleep(0.05)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The uninterrupted run every restart is compared with (its final frame, and its folder as "dir")."""
    out = tmp_path_factory.mktemp("ref") / "run"
    p = start_run(out)
    _, err = p.communicate(timeout=600)
    assert p.returncode == 0, err
    return dict(final_frame(out), dir=out)


# ---------------------------------------------------------------- checkpoints and resume

@pytest.mark.yade
def test_writing_checkpoints_leaves_the_trajectory_bit_for_bit(tmp_path, reference):
    """A run that writes a checkpoint between every chunk of O.run (run.checkpoint_interval = 1e-6 s of wall
    time) ends bit for bit where the uninterrupted run without checkpoints ends: O.save and the terms'
    state_dict read the scene and change nothing in it (same positions, broken bonds, energy series)."""
    out = tmp_path / "run"
    p = start_run(out, checkpoint=1e-6)
    _, err = p.communicate(timeout=600)
    assert p.returncode == 0, err
    n_written = (out / "log.txt").read_text().count("checkpoint at t = ")
    assert n_written >= 5, f"only {n_written} checkpoints were written"
    got = final_frame(out)
    assert got["time"] == reference["time"] and np.array_equal(got["broken"], reference["broken"])
    assert np.array_equal(got["position"], reference["position"])
    assert np.array_equal(got["series"], reference["series"])


@pytest.mark.yade
def test_every_broken_bond_records_what_broke_it(reference):
    """The compiled law breaks a bond when its load eps + w |theta_i - theta_j| reaches eps_c (seed eq. S2),
    and YADE's own limits are out of reach (normalCohesion and shearCohesion 1e30 Pa): so every break of the
    overhang is the rule's, at a load ratio (eps + w rot) / eps_c >= 1, and only intact bonds have no cause."""
    cause, load, t = reference["cause"], reference["load"], reference["broken_time"]
    assert np.array_equal(cause > 0, np.isfinite(t)) and (cause > 0).sum() == reference["broken"].sum() > 0
    assert set(np.unique(cause[cause > 0])) == {1}          # "rule"
    assert np.all(load[cause > 0] >= 1.0 - 1e-6) and np.isnan(load[cause == 0]).all()


@pytest.mark.yade
def test_sigkill_then_resume_matches_uninterrupted_run(tmp_path, reference):
    """SIGKILL in the middle, --resume to the end: same broken bonds, positions equal to round-off.

    Not bit-identical: YADE rebuilds its interaction container in a different
    order on O.load, so force sums differ in the last bit (measured ~1e-13 m
    after ~2000 steps); broken bonds and every frame time are identical.
    """
    out = tmp_path / "run"
    p = start_run(out, checkpoint=0.5)
    wait_for(out / "checkpoint.json")
    time.sleep(1.0)
    p.send_signal(signal.SIGKILL)
    p.communicate(timeout=60)
    assert p.returncode == -signal.SIGKILL
    m = json.loads((out / "manifest.json").read_text())
    assert m["completed"] is False
    r = hidem("run", "--resume", out, "--no-progress", "--quiet")
    assert r.returncode == 0, r.stderr
    got = final_frame(out)
    assert got["completed"] and got["n"] == reference["n"] and got["time"] == reference["time"]
    assert np.array_equal(got["broken"], reference["broken"]) and got["broken"].any()
    # the checkpoint keeps what broke each bond and at what load (bonds broken before the kill included)
    assert np.array_equal(got["cause"], reference["cause"])
    np.testing.assert_allclose(got["load"], reference["load"], rtol=1e-6)
    np.testing.assert_allclose(got["position"], reference["position"], rtol=0, atol=1e-8)
    np.testing.assert_allclose(got["series"], reference["series"], rtol=1e-6)
    m = json.loads((out / "manifest.json").read_text())
    assert m["completed"] is True and m["resumed"]
    # a completed run keeps the checkpoint of its final state (run.keep_final_checkpoint, to extend or branch it)
    # and the one before it (a damaged newest checkpoint falls back to it), no other
    left = sorted(p.name for p in out.glob("checkpoint_*"))
    ck = json.loads((out / "checkpoint.json").read_text())
    assert ck["latest"] == left[-1] and ck["reason"] == "final" and len(left) <= 2
    assert left[:-1] == ([ck["previous"]] if ck["previous"] else [])
    with h5py.File(out / "run.h5", "r") as f:
        assert ck["iter"] == int(f["series/step"][-1])


@pytest.mark.yade
def test_sigterm_writes_checkpoint_and_exits(tmp_path):
    """SIGTERM (a cluster's wall-time limit) writes a checkpoint, marks the run interrupted, exits 128+15."""
    out = tmp_path / "run"
    p = start_run(out)
    wait_for(out / "run.h5")
    time.sleep(1.5)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 128 + signal.SIGTERM, err
    assert "hidem run --resume" in (out / "log.txt").read_text()
    ck = json.loads((out / "checkpoint.json").read_text())
    assert (out / ck["latest"] / "scene.yade").is_file() and ck["reason"] == "SIGTERM"
    m = json.loads((out / "manifest.json").read_text())
    assert m["status"] == "interrupted" and m["completed"] is False
    with h5py.File(out / "run.h5", "r") as f:
        assert not f.attrs["completed"] and len(f["frames"]) >= 1


@pytest.mark.yade
def test_resume_refuses_complete_or_foreign_folders(tmp_path, reference):
    """--resume of a folder that is no run folder, or of a completed run without anything to extend: exit 2,
    one clear line, and the completed run's files are untouched."""
    r = hidem("run", "--resume", tmp_path)
    assert r.returncode == 2 and "not a run folder" in r.stderr and "Traceback" not in r.stderr
    before = (reference["dir"] / "run.h5").stat().st_mtime_ns
    r = hidem("run", "--resume", reference["dir"])
    assert r.returncode == 2 and "already complete" in r.stderr and "Traceback" not in r.stderr
    assert (reference["dir"] / "run.h5").stat().st_mtime_ns == before


# ---------------------------------------------------------------- crash-safe results

@pytest.mark.yade
def test_run_h5_is_readable_after_sigkill_at_any_moment(tmp_path):
    """Kill -9 at several moments: run.h5 always opens, frames read, manifest never says completed."""
    rng = np.random.default_rng(7)
    for k, delay in enumerate(rng.uniform(0.3, 8.0, size=6)):
        out = tmp_path / f"run{k}"
        p = start_run(out, duration=600.0)   # far longer than the 8 s: the kill always comes first
        time.sleep(delay)
        p.send_signal(signal.SIGKILL)
        p.communicate(timeout=60)
        if not (out / "manifest.json").exists():
            continue  # killed before the folder was made: nothing to read, nothing claimed
        m = json.loads((out / "manifest.json").read_text())
        assert m["completed"] is False
        if (out / "run.h5").exists():
            with h5py.File(out / "run.h5", "r") as f:
                assert not f.attrs["completed"]
                for name in f["frames"]:
                    assert f["frames"][name]["position"].shape[1] == 3
                assert f["series/time"].shape == f["series/kinetic_energy"].shape
        # a half-written file only ever exists under a hidden temporary name
        assert all(t.name.startswith(".") for t in out.rglob("*.tmp*"))


@pytest.mark.yade
def test_same_config_and_seed_give_identical_results(tmp_path, reference):
    """Determinism: the same config single-threaded gives bit-identical final state."""
    out = tmp_path / "again"
    p = start_run(out)
    _, err = p.communicate(timeout=600)
    assert p.returncode == 0, err
    got = final_frame(out)
    assert np.array_equal(got["position"], reference["position"])
    assert np.array_equal(got["broken"], reference["broken"])
    m = json.loads((out / "manifest.json").read_text())
    for key in ("seed", "threads", "dt", "git", "versions", "config_file", "overrides"):
        assert key in m
