"""What broke each bond, and at what load: the bond ledger's causes, kept in checkpoints and in run.h5."""
from __future__ import annotations

import h5py
import numpy as np
import pytest

from glacier_setup.physics import BREAK_CAUSES, cause_code, cause_counts
from postprocess.runfolder import RunData, RunWriter
from yade_scripts.model.events import Events
from yade_scripts.model.records import BondLedger


def ledger(n=6) -> BondLedger:
    return BondLedger(n, Events())


def test_cause_codes_and_counts():
    assert BREAK_CAUSES[0] == "intact" and cause_code("rule") == 1 and cause_code("tension") == 2
    with pytest.raises(ValueError, match="allowed: rule, tension, shear, cut, unrecorded"):
        cause_code("intact")
    with pytest.raises(ValueError, match="'bending'"):
        cause_code("bending")
    assert cause_counts(np.array([0, 1, 1, 2, 0, 5], np.int8)) == {"rule": 2, "tension": 1, "unrecorded": 1}
    assert cause_counts(np.zeros(3, np.int8)) == {}


def test_the_ledger_marks_cause_and_load_per_bond():
    b = ledger()
    b.mark(np.array([1, 3]), np.array([10.5, 10.6]), np.array([1, 2], np.int8), np.array([1.02, np.nan]))
    b.mark(np.array([4]), 11.0, "cut")
    assert b.cause_counts() == {"rule": 1, "tension": 1, "cut": 1}
    assert b.cause_counts([0, 1]) == {"rule": 1}
    r = b.records()
    assert list(r["broken_cause"]) == [0, 1, 0, 2, 4, 0]
    np.testing.assert_array_equal(r["broken_load_ratio"], [np.nan, 1.02, np.nan, np.nan, np.nan, np.nan])
    # intact bonds and only intact bonds have no time and cause 0
    assert np.array_equal(np.isfinite(r["broken_time"]), r["broken_cause"] > 0)


def test_a_checkpoint_without_causes_marks_its_broken_bonds_unrecorded():
    """A run resumed from a checkpoint written before causes were kept: its earlier breaks are "unrecorded",
    never guessed; breaks after the resume get their own cause."""
    b = ledger()
    b.load_state_dict(dict(broken=np.array([0, 1, 1, 0, 0, 0], bool),
                           broken_time=np.array([np.nan, 10.1, 10.2, np.nan, np.nan, np.nan])))
    assert b.cause_counts() == {"unrecorded": 2} and np.isnan(b.broken_load_ratio).all()
    b.mark(np.array([5]), 12.0, "rule", 1.1)
    c = ledger()
    c.load_state_dict(b.state_dict())
    assert c.cause_counts() == {"rule": 1, "unrecorded": 2} and c.broken_load_ratio[5] == pytest.approx(1.1)


def test_run_h5_keeps_causes_and_old_files_have_none(tmp_path):
    static = dict(position0=np.zeros((3, 3)), radius=np.ones(3), mass=np.ones(3), fixed=np.zeros(3, bool),
                  pairs=np.array([[0, 1], [1, 2]]), length0=np.ones(2))
    arrays = dict(position=np.zeros((3, 3)), velocity=np.zeros((3, 3)), bond_strain=np.zeros(2),
                  bond_broken=np.array([True, False]))
    series = {k: np.zeros(1) for k in ("time", "step", "kinetic_energy", "broken_bonds", "max_speed")}
    b = ledger(2)
    b.mark(np.array([0]), 10.25, "rule", 1.0625)
    w = RunWriter(tmp_path / "new", dict(dt=1e-3), static)
    w.write_frame(0, 0.0, arrays)
    w.publish(series, b.records(), "running")      # the index file while the run goes
    with h5py.File(tmp_path / "new" / "run.h5", "r") as f:
        assert list(f["bonds/broken_cause"][()]) == [1, 0]
        assert f["bonds/broken_cause"].attrs["codes"].startswith("0 intact, 1 rule, 2 tension")
    w.finalize(series, b.records(), "completed", True)
    rd = RunData(tmp_path / "new")
    assert rd.cause_counts() == {"rule": 1} and rd.broken_cause.dtype == np.int8
    assert rd.broken_load_ratio[0] == pytest.approx(1.0625) and np.isnan(rd.broken_load_ratio[1])
    # a run folder written before causes were kept: only broken_time
    old = RunWriter(tmp_path / "old", dict(dt=1e-3), static)
    old.write_frame(0, 0.0, arrays)
    old.finalize(series, dict(broken_time=b.broken_time), "completed", True)
    rd = RunData(tmp_path / "old")
    assert rd.broken_cause is None and rd.broken_load_ratio is None and rd.cause_counts() is None
    assert rd.broken_time[0] == pytest.approx(10.25)
