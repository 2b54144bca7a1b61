"""Inputs checked before a run, runs that say when they went wrong, and the restarts users expect."""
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
from yade_scripts.model.revision import MODEL_REVISION

pytestmark = pytest.mark.yade

BLOCK = "configs/bench_block.toml"
QUICK = ["fracture.after_time=1.0", "run.output_interval=0.5"]



def final(run_dir: Path) -> dict:
    with h5py.File(run_dir / "run.h5", "r") as f:
        names = sorted(f["frames"])
        g = f["frames"][names[-1]]
        return dict(time=float(g.attrs["time"]), position=g["position"][()], broken=g["bond_broken"][()],
                    frames=len(names), cause=f["bonds/broken_cause"][()], load=f["bonds/broken_load_ratio"][()])


# ---------------------------------------------------------------- checks before any run

@pytest.mark.parametrize("case,args,expected", [
    ("flat bed through the ice", ["--set", "bed.kind=flat"], "start inside or below the bed"),
    ("diameter in cm", ["--set", "particles.diameter=800"], "larger than the thickest ice"),
])
def test_scenes_that_cannot_be_meant_are_refused_by_check_and_run(tmp_path, case, args, expected):
    """`hidem check` (no flag) and `hidem run` both exit 2 with one line naming the problem; no run folder."""
    c = hidem("check", "configs/demo.toml", *args)
    assert c.returncode == 2 and expected in c.stderr and "Traceback" not in c.stderr, c.stderr
    out = tmp_path / "r"
    r = hidem("run", "configs/demo.toml", "--out", out, "--no-progress", *args)
    assert r.returncode == 2 and expected in r.stderr and not out.exists()


def test_values_far_from_physical_are_warned_about():
    """A strain threshold of 0.03 (a percentage) passes validation but is named as such, with the seed's value."""
    c = hidem("check", "configs/demo.toml", "--set", "fracture.strain_threshold=0.03", check=True)
    assert "warning" in c.stderr and "percentage" in c.stderr and "3e-4" in c.stderr


def test_a_run_without_fracture_needs_no_fracture_phase(tmp_path):
    """fracture.enabled = false with run.duration < fracture.after_time is a valid (settling-only) run."""
    out = tmp_path / "r"
    hidem("run", BLOCK, "--out", out, "--no-progress", "--quiet",
          *sets("fracture.enabled=false", "run.duration=2.0"), check=True)
    m = json.loads((out / "manifest.json").read_text())
    assert m["completed"] and m["broken_bonds"] == 0


# ---------------------------------------------------------------- runs that say when they went wrong

def test_health_summary_and_one_settling_ratio(tmp_path):
    """After the run: a health summary in manifest and summary.json, and one definition of the settling ratio."""
    out = tmp_path / "r"
    hidem("run", BLOCK, "--out", out, "--no-progress", "--quiet", *sets(*QUICK, "run.duration=2.5"), check=True)
    hidem("post", out, "--no-vtk", check=True)
    m = json.loads((out / "manifest.json").read_text())
    s = json.loads((out / "post" / "summary.json").read_text())
    for h in (m["health"], s["health"]):
        assert {"broken_first_second_percent", "below_bed", "isolated"} <= set(h)
    assert s["health"]["broken_first_second"] == m["health"]["broken_first_second"] > 0  # the overhang breaks
    assert s["settling_kinetic_energy_ratio"] == pytest.approx(m["kinetic_energy_drop_at_fracture"], rel=1e-9)


# ---------------------------------------------------------------- restarts

def test_sigkill_in_the_first_second_resumes_from_zero_to_the_same_end(tmp_path):
    """Killed before its first checkpoint: --resume restarts from t = 0 (and says so) and ends where an
    uninterrupted run ends (single thread: same broken bonds, positions within 1e-8 m)."""
    ref = tmp_path / "ref"
    hidem("run", BLOCK, "--out", ref, "--no-progress", "--quiet", *sets(*QUICK, "run.duration=2.0"), check=True)
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "yade_scripts.app.cli", "run", BLOCK, "--out", str(out), "--no-progress", "--quiet",
           *sets(*QUICK, "run.duration=2.0")]
    p = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.time()
    while not (out / "run.h5").exists() and time.time() - t0 < 60:
        time.sleep(0.05)
    p.send_signal(signal.SIGKILL)
    p.wait(timeout=30)
    assert not (out / "checkpoint.json").exists()
    m = json.loads((out / "manifest.json").read_text())
    assert m["status"] in ("building", "running") and not m["completed"]
    r = hidem("run", "--resume", out, "--no-progress")
    assert r.returncode == 0, r.stderr
    assert "restarting from t = 0" in (out / "log.txt").read_text()
    a, b = final(out), final(ref)
    assert a["time"] == pytest.approx(b["time"]) and np.array_equal(a["broken"], b["broken"])
    np.testing.assert_allclose(a["position"], b["position"], rtol=0, atol=1e-8)


@pytest.mark.parametrize("engines", ["compiled", pytest.param("python", marks=pytest.mark.slow)])
def test_an_extended_run_equals_a_run_to_the_longer_duration(tmp_path, engines):
    """--resume DIR --set run.duration=T continues a finished run from its final checkpoint, with either kind of
    engines (the checkpoint records its kind and the resumed scene runs the same engines)."""
    short, long_ = tmp_path / "short", tmp_path / "long"
    kind = f"model.engines={engines}"
    hidem("run", BLOCK, "--out", short, "--no-progress", "--quiet", *sets(*QUICK, kind, "run.duration=2.0"),
          check=True)
    hidem("run", "--resume", short, "--no-progress", "--quiet", "--set", "run.duration=3.0", check=True)
    hidem("run", BLOCK, "--out", long_, "--no-progress", "--quiet", *sets(*QUICK, kind, "run.duration=3.0"),
          check=True)
    assert json.loads((short / "manifest.json").read_text())["engines"] == engines
    a, b = final(short), final(long_)
    assert a["frames"] == b["frames"] and a["time"] == pytest.approx(3.0, abs=1e-3)
    assert np.array_equal(a["broken"], b["broken"]) and np.array_equal(a["cause"], b["cause"])
    # what broke the overhang's bonds: with the compiled law the rule alone (YADE's limits are 1e30 Pa); with the
    # Python engines the rule or YADE's tension limit, its pure-tension part (normalAdhesion = kn eps_c L)
    broke = a["cause"][a["cause"] > 0]
    assert len(broke) and set(broke) <= ({1} if engines == "compiled" else {1, 2})
    assert np.all(a["load"][a["cause"] == 1] >= 1.0 - 1e-6)
    np.testing.assert_allclose(a["position"], b["position"], rtol=0, atol=1e-8)
    m = json.loads((short / "manifest.json").read_text())
    assert m["completed"] and m["resumed"][-1]["set"] == ["run.duration=3.0"]
    r = hidem("run", "--resume", short, "--set", "fracture.strain_threshold=1e-4")
    assert r.returncode == 2 and "--from" in r.stderr  # would change the past


def test_the_dashpot_boundary_resumes_bit_for_bit(tmp_path):
    """boundary.upstream = "dashpot" (the compiled HidemDashpot, saved with the scene): a run extended from its
    final checkpoint equals the run to the longer duration, and its face is not held (its particles move)."""
    short, long_ = tmp_path / "short", tmp_path / "long"
    dash = "boundary.upstream=dashpot"
    hidem("run", BLOCK, "--out", short, "--no-progress", "--quiet", *sets(*QUICK, dash, "run.duration=1.5"),
          check=True)
    hidem("run", "--resume", short, "--no-progress", "--quiet", "--set", "run.duration=2.0", check=True)
    hidem("run", BLOCK, "--out", long_, "--no-progress", "--quiet", *sets(*QUICK, dash, "run.duration=2.0"),
          check=True)
    a, b = final(short), final(long_)
    assert a["frames"] == b["frames"] and np.array_equal(a["broken"], b["broken"])
    np.testing.assert_allclose(a["position"], b["position"], rtol=0, atol=1e-8)
    with h5py.File(short / "run.h5", "r") as f:
        x0, fixed = f["particles/position0"][()], f["particles/fixed"][()]
    face = x0[:, 0] < x0[:, 0].min() + 1.0
    assert not fixed.any() and np.abs(a["position"][face] - x0[face]).max() > 1e-3


def test_a_branch_starts_from_another_runs_checkpoint(tmp_path):
    """Settle once, then fracture with another threshold: the branch equals that run made in one go."""
    settled, branch, one = tmp_path / "settled", tmp_path / "branch", tmp_path / "one"
    hidem("run", BLOCK, "--out", settled, "--no-progress", "--quiet", *sets(*QUICK, "run.duration=1.0"), check=True)
    hidem("run", BLOCK, "--from", settled, "--out", branch, "--no-progress", "--quiet",
          *sets(*QUICK, "run.duration=2.0", "fracture.strain_threshold=2e-4"), check=True)
    hidem("run", BLOCK, "--out", one, "--no-progress", "--quiet",
          *sets(*QUICK, "run.duration=2.0", "fracture.strain_threshold=2e-4"), check=True)
    a, b = final(branch), final(one)
    assert a["frames"] == b["frames"] and np.array_equal(a["broken"], b["broken"])
    np.testing.assert_allclose(a["position"], b["position"], rtol=0, atol=1e-8)
    m = json.loads((branch / "manifest.json").read_text())
    assert m["parent"]["folder"] == str(settled.resolve()) and "fracture.strain_threshold" in m["parent"]["changed"]
    assert m["model_revision"] == MODEL_REVISION   # the parent ran this code too
    r = hidem("run", BLOCK, "--from", settled, "--out", tmp_path / "other", "--set", "particles.diameter=2.5")
    assert r.returncode == 2 and "particles.diameter" in r.stderr


def frame_times(run_dir: Path) -> list[float]:
    with h5py.File(run_dir / "run.h5", "r") as f:
        return [float(f["frames"][n].attrs["time"]) for n in sorted(f["frames"])]


def test_frames_keep_their_interval_across_extensions_and_branches(tmp_path):
    """Frames fall at the multiples of run.output_interval: a run that ended between two of them (1.25 s with
    0.5 s) and is extended goes on at 1.5 s, not one interval after its final frame; a branch with another
    interval (0.1 s) writes a frame every 0.1 s after its start, not one every step until the old frame count
    catches up with the new interval."""
    a, b = tmp_path / "a", tmp_path / "b"
    hidem("run", BLOCK, "--out", a, "--no-progress", "--quiet", *sets(*QUICK, "run.duration=1.25"), check=True)
    hidem("run", "--resume", a, "--no-progress", "--quiet", "--set", "run.duration=1.6", check=True)
    np.testing.assert_allclose(frame_times(a), [0.0, 0.5, 1.0, 1.25, 1.5, 1.6], atol=2e-3)
    hidem("run", BLOCK, "--from", a, "--out", b, "--no-progress", "--quiet",
          *sets(*QUICK, "run.duration=1.85", "run.output_interval=0.1"), check=True)
    np.testing.assert_allclose(frame_times(b), [0.0, 0.5, 1.0, 1.25, 1.5, 1.6, 1.7, 1.8, 1.85], atol=2e-3)
    assert "frames: after t = 1.6 s every 0.1 s, from t = 1.7 s" in (b / "log.txt").read_text()


# ---------------------------------------------------------------- every subcommand on every bad folder

def _bad_folder(kind: str, tmp_path: Path) -> tuple[Path, object]:
    d = tmp_path / kind.replace(" ", "_")
    proc = None
    if kind == "missing":
        return d, None
    d.mkdir()
    if kind == "foreign":
        (d / "notes.txt").write_text("not a run")
    elif kind == "broken manifest":
        (d / "manifest.json").write_text("{not json")
    elif kind == "no results yet":
        (d / "manifest.json").write_text(json.dumps(dict(status="building", completed=False)))
    elif kind == "running elsewhere":
        (d / "manifest.json").write_text(json.dumps(dict(status="running", completed=False)))
        proc = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)  # hidem"])
        (d / ".pid").write_text(f"{proc.pid}\n")
    return d, proc


KINDS = ["missing", "empty", "foreign", "broken manifest", "no results yet", "running elsewhere"]
# (resume of a folder without results and without a process restarts it: tested above, not an error)
BAD = [(c, k) for c in ("resume", "branch", "post", "compare") for k in KINDS
       if (c, k) != ("resume", "no results yet")]


@pytest.mark.parametrize("command,kind", BAD)
def test_every_subcommand_on_every_bad_folder_gives_one_line_and_exit_2(tmp_path, command, kind):
    d, proc = _bad_folder(kind, tmp_path)
    try:
        args = {"resume": ["run", "--resume", d], "branch": ["run", BLOCK, "--from", d, "--out", tmp_path / "new"],
                "post": ["post", d], "compare": ["post", d, d, "--compare", tmp_path / "cmp"]}[command]
        p = hidem(*args, timeout=120)
        lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
        assert p.returncode == 2, p.stderr
        assert len(lines) == 1 and lines[0].startswith("hidem: error: ") and "Traceback" not in p.stderr, p.stderr
    finally:
        if proc is not None:
            proc.kill()
            proc.wait()


def test_a_run_whose_process_is_gone_is_reported_as_died(tmp_path):
    """A manifest left at "running" by a process that no longer exists reads as "died" (post, sweep, resume)."""
    from postprocess.runfolder import RunFolder

    d = tmp_path / "r"
    d.mkdir()
    (d / "manifest.json").write_text(json.dumps(dict(status="running", completed=False)))
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    (d / ".pid").write_text(f"{p.pid}\n")
    assert RunFolder(d).status == "died"
    r = hidem("post", d)
    assert r.returncode == 2 and "died" in r.stderr
