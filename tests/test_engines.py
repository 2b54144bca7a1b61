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

LABELS = ["pair_damping", "buoyancy", "drag_zones", "damped_pairs", "breakage", "health", "output", "phase",
          "force_reset", "collider", "contacts", "newton"]


def test_check_prints_the_engine_list():
    """`hidem check --engines` lists every labelled engine, its YADE class and period, in O.engines order."""
    p = hidem("check", "configs/demo.toml", "--engines", check=True)
    lines = p.stdout.splitlines()
    labels = [ln.split()[0] for ln in lines[2:]]
    assert labels == LABELS[:-1] + ["drag_###", "newton"]
    rows = {ln.split()[0]: ln.split() for ln in lines[2:]}
    assert rows["pair_damping"][1:3] == ["PyRunner", "5"] and rows["breakage"][1:3] == ["PyRunner", "10"]
    assert rows["contacts"][1] == "InteractionLoop" and rows["newton"][1] == "NewtonIntegrator"


def test_force_scheme_puts_the_pair_damping_before_the_integrator():
    """damping.scheme = "force": the pair damping runs after the forces, right before the drag and NewtonIntegrator."""
    p = hidem("check", "configs/demo.toml", "--engines", "--set", "damping.scheme=force", check=True)
    labels = [ln.split()[0] for ln in p.stdout.splitlines()[2:]]
    assert labels.index("contacts") < labels.index("pair_damping") < labels.index("drag_###") < labels.index("newton")


def test_o_run_and_o_step_advance_the_same_whole_model():
    """O.run(n) and n x O.step() run the same engines: bit-identical state after the phase switch and breakage.

    The bench block settles 1 s, then fractures (fracture.after_time = 1 s); 3000 steps cover both phases.
    """
    over = ["fracture.after_time=0.5", "run.duration=3"]
    a = run_experiment("advance_path", overrides=over, steps=3000, path="run")
    b = run_experiment("advance_path", overrides=over, steps=3000, path="step")
    assert a["iter"] == b["iter"] == 3001  # step 0 (the bonds) + 3000
    assert a["fracture_on"] and b["fracture_on"]
    assert a["broken"] == b["broken"] > 0
    assert np.array_equal(np.array(a["position"]), np.array(b["position"]))
    assert a["fired"] == b["fired"]
    assert a["fired"]["breakage"] > 0 and a["fired"]["pair_damping"] > 0 and a["fired"]["output"] > 0
    assert a["series_samples"] > 10


def test_bulk_writes_do_not_leak():
    """5,000 bulk velocity writes of 10,000 bodies: resident memory grows < 20 MB, reference counts come back.

    Without the compensation YADE's setter keeps every value alive (>= 32 bytes per value per call): the plain
    writes measured here grow the memory by about 20 x 130,000 x 32 B = 80 MB or more.
    """
    r = run_experiment("state_layer_leak", n=10000, writes=5000, plain_writes=20)
    assert r["write_path"] in ("bulk-released", "bulk"), r["reason"]
    assert r["growth_MB"] < 20.0
    assert r["refcounts_restored"]
    assert r["last_velocity"] == pytest.approx(r["expected_last_velocity"])  # the last write arrived
    if r["write_path"] == "bulk-released":
        assert r["plain_growth_MB"] > 50.0  # the leak the helper compensates is real
