"""The model as labelled YADE engines, and the state layer under them.

Every term of the model is an engine in ``O.engines``, so anything that steps
YADE (``O.run``, ``O.step``, the GUI, a ``yade -x`` script) advances the whole
model; the bulk state transfers go through one layer whose writes do not leak.
"""
from __future__ import annotations

import numpy as np
import pytest

from conftest import hidem, run_experiment

pytestmark = pytest.mark.yade

def _engine_rows(stdout: str) -> list[list[str]]:
    lines = stdout.splitlines()
    head = next(i for i, ln in enumerate(lines) if ln.startswith("group"))
    return [ln.split() for ln in lines[head + 1:] if ln.strip()]


def _labels(*sets) -> list[str]:
    p = hidem("check", "configs/demo.toml", "--engines", *[x for s in sets for x in ("--set", s)], check=True)
    return [r[1] for r in _engine_rows(p.stdout)]


PYTHON = ("--set", "model.engines=python")


def test_check_prints_the_engine_list_of_the_scheme():
    """`hidem check --engines` lists the engines in the declared scheme's groups and order, with each class and
    period. Python engines at the default 0.5 x critical step: the pair damping's "auto" interval is the largest
    k with k x 0.5 <= 1.25, k = 2; the breakage check's "auto" is floor(dt_critical / dt) = 2."""
    p = hidem("check", "configs/demo.toml", "--engines", *PYTHON, check=True)
    rows = _engine_rows(p.stdout)
    groups = [r[0] for r in rows]
    assert groups == sorted(groups, key=["start", "monitors", "forces", "integrator"].index)
    by = {r[1]: r for r in rows}
    assert by["pair_damping"][2:4] == ["PyRunner", "2"] and by["breakage"][2:4] == ["PyRunner", "2"]
    assert by["contacts"][2] == "InteractionLoop" and by["newton"][2] == "NewtonIntegrator"
    assert rows[-1][1] == "newton"


def test_velocity_update_scheme_puts_the_pair_damping_first():
    """damping.scheme = "velocity_update": the pair damping changes the velocities before anything else."""
    p = hidem("check", "configs/demo.toml", "--engines", *PYTHON, "--set", "damping.scheme=velocity_update",
              "--set", "damping.interval=5", check=True)
    rows = _engine_rows(p.stdout)
    assert rows[0][1] == "pair_damping" and rows[0][3] == "5"
    labels = [r[1] for r in rows]
    assert labels.index("pair_damping") < labels.index("contacts")


def test_force_scheme_puts_the_pair_damping_before_the_integrator():
    """damping.scheme = "force": the pair damping runs after the forces, before the drag and NewtonIntegrator;
    the breakage rule runs before the interaction loop (a broken bond carries no force in that step)."""
    labels = _labels("damping.scheme=force", "model.engines=python")
    assert labels.index("breakage") < labels.index("contacts") < labels.index("pair_damping") \
        < labels.index("drag_###") < labels.index("newton")


def test_check_prints_the_compiled_engines():
    """With the compiled engines (the default where they are built) the pair damping is done by the contacts' law
    and buoyancy, drag and the bed spring are the plugin's engines, every step."""
    from yade_scripts.model import plugin

    if not plugin.status()[0]:
        pytest.skip(f"compiled engines not built here: {plugin.status()[1]}")
    rows = {r[1]: r for r in _engine_rows(hidem("check", "configs/demo.toml", "--engines", check=True).stdout)}
    assert rows["pair_damping"][2:4] == ["(in", "contacts)"]
    assert rows["zoned_drag"][2] == "HidemZonedDrag" and rows["buoyancy"][2] == "HidemBuoyancy"


def test_scene_engines_follow_the_printed_plan():
    """The built scene's O.engines, the printed plan and the checkpoint's term list all come from the one
    scheme: the labels of O.engines (drag levels as one) equal the plan's, in order."""
    r = run_experiment("engine_order", overrides=[])
    plan = [lab for lab, cls in zip(r["plan"], r["plan_classes"]) if not cls.startswith("(")]   # in-law rows
    scene = [("drag_###" if lab.startswith("drag_0") else lab) for lab in r["scene"]]
    assert list(dict.fromkeys(scene)) == plan
    assert r["checkpoint_terms"] == r["scheme_terms"]


@pytest.mark.parametrize("engines", ["compiled", "python"])
def test_o_run_and_o_step_advance_the_same_whole_model(engines):
    """O.run(n) and n x O.step() run the same engines: bit-identical state after the phase switch and breakage.

    The bench block settles 0.5 s, then fractures; 3000 steps cover both phases.
    """
    over = ["fracture.after_time=0.5", "run.duration=3", f"model.engines={engines}"]
    a = run_experiment("advance_path", overrides=over, steps=3000, path="run")
    b = run_experiment("advance_path", overrides=over, steps=3000, path="step")
    assert a["iter"] == b["iter"] == 3001  # step 0 (the bonds) + 3000
    assert a["fracture_on"] and b["fracture_on"]
    assert a["broken"] == b["broken"] > 0
    assert np.array_equal(np.array(a["position"]), np.array(b["position"]))
    assert a["fired"] == b["fired"]
    assert a["fired"]["breakage"] > 0 and a["fired"]["output"] > 0
    assert engines == "compiled" or a["fired"]["pair_damping"] > 0
    assert a["series_samples"] > 10


def test_an_engines_pause_returns_after_its_whole_step():
    """An engine that asks for a pause at step 300 of a 1000-step advance (YADE's own loop) ends the advance
    after that whole step: iter = 301, the last engine of the step (0.2 s long, after NewtonIntegrator) has
    finished when advance() returns, and nothing moves afterwards (0 m, exactly). YADE's O.pause() reports the
    loop stopped while the step is still running, which let the runner race the step at the phase switch."""
    r = run_experiment("engine_pause", at_step=300, slow_s=0.2, steps=1000)
    assert r["asked"] == 300
    assert r["iter"] == r["iter_later"] == 301 and r["slow_done_at_return"]
    assert r["moved_after_return"] == 0.0 and not r["running"]


@pytest.mark.slow   # a minute: 500 writes of 10,000 bodies (the Python engines' state layer)
def test_bulk_writes_do_not_leak():
    """500 bulk velocity writes of 10,000 bodies: resident memory grows < 20 MB, reference counts come back.

    Without the compensation YADE's setter keeps every value alive (>= 32 bytes per value per call): the plain
    writes measured here grow the memory by about 20 x 130,000 x 32 B = 80 MB or more.
    """
    r = run_experiment("state_layer_leak", n=10000, writes=500, plain_writes=20)
    assert r["write_path"] in ("bulk-released", "bulk"), r["reason"]
    assert r["growth_MB"] < 20.0
    assert r["refcounts_restored"]
    assert r["last_velocity"] == pytest.approx(r["expected_last_velocity"])  # the last write arrived
    if r["write_path"] == "bulk-released":
        assert r["plain_growth_MB"] > 50.0  # the leak the helper compensates is real
