"""GIS outputs: the CRS of a GeoTIFF input is kept, rasters come back on the input grid in its frame."""
from __future__ import annotations

import json

import numpy as np
import pytest

from conftest import hidem

rasterio = pytest.importorskip("rasterio", reason="rasterio is installed by make setup")

EPSG = 3413   # NSIDC polar stereographic north, the usual frame of Greenland DEMs


def _fields(nx=6, ny=5, dx=20.0):
    x = 480000.0 + dx * np.arange(nx)
    y = -1200000.0 + dx * np.arange(ny)
    X, Y = np.meshgrid(x, y)
    bed = 5.0 + 0.0 * X
    surf = bed + 60.0 - 0.05 * (X - x[0])
    return x, y, surf, bed


def _write_tif(path, x, y, data, crs=EPSG):
    from rasterio.transform import from_origin

    dx = x[1] - x[0]
    with rasterio.open(path, "w", driver="GTiff", height=len(y), width=len(x), count=1, dtype="float64",
                       crs=rasterio.crs.CRS.from_epsg(crs) if crs else None,
                       transform=from_origin(x[0] - dx / 2, y[-1] + dx / 2, dx, dx)) as ds:
        ds.write(data[::-1], 1)


@pytest.fixture
def rasters(tmp_path):
    x, y, surf, bed = _fields()
    _write_tif(tmp_path / "surf.tif", x, y, surf)
    _write_tif(tmp_path / "bed.tif", x, y, bed)
    return tmp_path, x, y


def _grid_sets(d, flow="x"):
    return ["scene.kind=grid", f'grid.surface_file="{d / "surf.tif"}"', f'grid.bed_file="{d / "bed.tif"}"',
            f'grid.flow_along="{flow}"', "bed.kind=grid", "particles.diameter=10", "water.enabled=false"]


def test_geotiff_crs_reaches_the_geometry(rasters, make_config):
    from glacier_setup.geometry import build_geometry

    d, x, y = rasters
    for flow in ("x", "y"):
        g = build_geometry(make_config(*_grid_sets(d, flow)))
        assert rasterio.crs.CRS.from_wkt(g.crs) == rasterio.crs.CRS.from_epsg(EPSG)
        assert g.map_turned == (flow == "y")
        (x0, dx, nx), (y0, dy, ny) = g.map_grid
        assert (x0, dx, nx, y0, dy, ny) == (x[0], 20.0, len(x), y[0], 20.0, len(y))


def test_to_map_undoes_the_turn():
    from glacier_setup.geometry import Geometry, turn_flow_to_x
    from postprocess.gis import to_map

    x, y, surf, bed = _fields()
    g = Geometry(x, y, surf, bed, bed, np.ones_like(surf), np.ones_like(surf, bool))
    t = turn_flow_to_x(g)
    # a model-frame node of the turned grid maps back onto the input's node with the same surface value
    X, Y = np.meshgrid(t.x, t.y)
    back = to_map(np.column_stack([X.ravel(), Y.ravel()]), True)
    assert np.allclose(bilinear_at(x, y, surf, back), t.surface.ravel())


def bilinear_at(x, y, f, pts):
    from glacier_setup.gridio import bilinear

    return bilinear(x, y, f, pts[:, 0], pts[:, 1])


@pytest.mark.yade
@pytest.mark.parametrize("flow", ["x", "y"])
def test_grid_run_writes_geotiffs_in_the_input_crs_and_grid(rasters, tmp_path, flow):
    d, x, y = rasters
    out = tmp_path / f"run_{flow}"
    sets = _grid_sets(d, flow) + ["run.duration=0.3", "fracture.after_time=0.2", "run.output_interval=0.1", "run.settle_ratio=0"]
    p = hidem("run", "configs/defaults.toml", "--out", out, "--no-progress", "--quiet",
              *[a for s in sets for a in ("--set", s)])
    assert p.returncode == 0, p.stderr[-3000:]
    hidem("post", out, "--no-vtk", check=True)   # a grid scene: GeoTIFFs without asking
    with rasterio.open(d / "surf.tif") as src:
        ref_transform, ref_shape = src.transform, src.shape
    for name in ("crevasse_density", "max_strain_above_sea_level", "surface_speed"):
        with rasterio.open(out / "post" / "gis" / f"{name}.tif") as ds:
            assert ds.crs == rasterio.crs.CRS.from_epsg(EPSG)
            assert ds.transform.almost_equals(ref_transform) and ds.shape == ref_shape
            a = ds.read(1)
        assert np.isfinite(a).sum() >= 0.5 * a.size, name   # the ice covers the grid
    # the particles' cells: the ice is thickest at the low-x edge (the surface falls along x); the top
    # strain raster has values there in both frames (the model frame turned back onto the map)
    with rasterio.open(out / "post" / "gis" / "max_strain_above_sea_level.tif") as ds:
        a = ds.read(1)[::-1]   # y ascending
    assert np.isfinite(a[:, 0]).all()
    m = json.loads((out / "manifest.json").read_text())
    assert m["completed"]
