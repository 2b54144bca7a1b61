"""The example scripts in examples/ run to the end (they are the API's documentation); the VTK they leave."""
from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT

EXAMPLES = sorted((ROOT / "examples").glob("*.py"))
_DONE: dict = {}


def _run_example(script, out):
    p = subprocess.run([sys.executable, str(script), str(out)], cwd=ROOT, capture_output=True, text=True,
                       timeout=600)
    assert p.returncode == 0, f"{script.name} failed ({p.returncode}):\n{p.stdout[-2000:]}\n{p.stderr[-3000:]}"
    return p


@pytest.fixture(scope="module")
def example_out(tmp_path_factory):
    """Run each example once into its own folder (shared by the tests of this module)."""
    def get(script):
        if script not in _DONE:
            out = tmp_path_factory.mktemp(script.stem)
            _DONE[script] = (_run_example(script, out), out)
        return _DONE[script]
    return get


@pytest.mark.yade
@pytest.mark.parametrize("script", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_example_runs(script, example_out):
    p, out = example_out(script)
    assert "wrote" in p.stdout
    assert list(out.rglob("*.png")), "the example drew no figure"


def test_broken_per_particle_counts_both_ends():
    from postprocess.vtk import broken_per_particle

    pairs = np.array([[0, 1], [1, 2], [2, 3], [0, 2]])
    broken = np.array([True, False, True, True])
    assert broken_per_particle(pairs, broken, 5).tolist() == [2, 1, 2, 1, 0]


@pytest.mark.yade
def test_vtk_has_the_paraview_fields(example_out):
    """The tour's post folder: per-particle id, speed, fixed, broken-bond count, the bonds' load in the breakage
    rule; a ParaView script that compiles."""
    import pyvista as pv

    _, out = example_out(ROOT / "examples" / "api_tour.py")
    vtk = out / "overhang" / "post" / "vtk"
    last = sorted(vtk.glob("particles_*.vtp"))[-1]
    pts = pv.read(last)
    bonds = pv.read(vtk / last.name.replace("particles_", "bonds_"))
    for name in ("id", "speed", "fixed", "broken_bonds", "radius", "velocity", "displacement"):
        assert name in pts.point_data, name
    assert np.array_equal(pts.point_data["id"], np.arange(pts.n_points))
    assert np.allclose(pts.point_data["speed"], np.linalg.norm(pts.point_data["velocity"], axis=1))
    n_broken = int(bonds.cell_data["broken"].sum())
    assert n_broken > 0 and int(pts.point_data["broken_bonds"].sum()) == 2 * n_broken
    assert pts.point_data["fixed"].sum() > 0   # the block is held at its upstream end
    # the bonds' load in the breakage rule over eps_c, from the frame's strains and orientations: the compiled
    # law breaks every bond that reaches 1, so no intact bond of the last frame (fracture on) is above it (one
    # step's growth allowed: 5 %); quaternions read in the wrong order (x, y, z, w) would turn the unturned
    # state into half a turn, 0.05 x pi / 3e-4 = 520 x eps_c
    ratio, broken = bonds.cell_data["load_ratio"], bonds.cell_data["broken"].astype(bool)
    assert np.all(np.isfinite(ratio)) and ratio[~broken].max() <= 1.05, ratio[~broken].max()
    for pvd in ("run.pvd", "particles.pvd", "bonds.pvd"):
        assert (vtk / pvd).is_file()
    compile((vtk / "open_in_paraview.py").read_text(), "open_in_paraview.py", "exec")
