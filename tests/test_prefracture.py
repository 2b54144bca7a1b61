"""The pre-fracture stress check on a real (tiny) run folder."""
from __future__ import annotations

import json

import numpy as np
import pytest

from conftest import hidem, sets

pytestmark = pytest.mark.yade


def test_prefracture_check_maps_the_settled_surface_stress(tmp_path):
    run = tmp_path / "run"
    hidem("run", "configs/study/baseline.toml", "--out", run, "--quiet", "--no-progress",
          *sets("particles.diameter=20", "scene.length=200", "scene.width_rows=2", "fracture.enabled=false",
                "run.duration=1.0", "run.output_interval=0.5", "run.settle_ratio=0"), check=True)
    from postprocess import prefracture

    r = prefracture.write(run)
    assert (run / "post" / "prefracture.png").stat().st_size > 10_000
    assert json.loads((run / "post" / "prefracture.json").read_text())["n_surface"] == r["n_surface"] > 10
    assert r["time"] == pytest.approx(1.0, abs=0.05) and r["strength"] == pytest.approx(0.30e6, rel=0.02)
    assert r["peak_ratio"] is not None and 0 <= r["peak_distance"] <= 200
    assert set(r["zones"]) == {"0.5", "0.7", "1"} and r["bonds_at_or_above_eps_c"] >= 0
    assert len(r["distance"]) == len(r["surface_sxx_max"])
    # the frames hold the orientations (unit quaternions), so the check also counts by the breakage rule, whose
    # load eps + 0.05 |dtheta| is never below the strain alone (the rotation term is >= 0)
    from postprocess.runfolder import RunFolder

    with RunFolder(run).data() as rd:
        q = rd.frame(-1)["orientation"]
    assert q.ndim == 2 and q.shape[1] == 4
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    assert r["bonds_at_or_above_eps_c_by_rule"] >= r["bonds_at_or_above_eps_c"]
    assert r["largest_load_ratio"] >= r["largest_strain_ratio"] - 1e-12
    assert r["largest_load_rotation_ratio"] >= 0.0 and 0 <= r["largest_load_distance"] <= 200
