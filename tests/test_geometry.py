"""Geometry sources, undercuts, smoothing, grid readers and their errors (no YADE)."""
from __future__ import annotations

import h5py
import numpy as np
import pytest

from glacier_setup.geometry import GeometryError, build_geometry, median_smooth
from glacier_setup.gridio import GridError, bilinear, read_grid, read_hdf5, read_hidem, read_netcdf, read_raster
from glacier_setup.packing import build_packing, fill_geometry, ice_volume


def terminus(make_config, *extra):
    return make_config("scene.kind=terminus", "scene.length=300", "scene.width=60", "particles.diameter=10",
                       "terminus.grid_spacing=5", *extra)


def test_terminus_dimensions(make_config):
    cfg = terminus(make_config)
    g = build_geometry(cfg)
    front = g.x == 300.0
    np.testing.assert_allclose(g.surface[:, front], -225 + 250)
    np.testing.assert_allclose(g.bed[:, front], -225)
    # surface rises upstream at surface_slope
    np.testing.assert_allclose(g.surface[0, 0] - g.surface[0, -1], 0.02 * 300)
    p = build_packing(cfg)
    assert p.positions[:, 0].max() <= 300 - 5 + 1e-9
    # near flotation: the front's ice column (surface - bed) in its water depth (sea level - bed) is within 1 %
    # of floating, rho_w x depth / (rho_i x thickness) = 1030 x 225 / (930 x 250) = 0.997
    thick = float(g.surface[0, front][0] - g.bed[0, front][0])
    depth = float(cfg.water.sea_level - g.bed[0, front][0])
    assert cfg.water.density * depth / (cfg.ice.density * thick) == pytest.approx(0.997, abs=1e-3)


def boundary_area(L, W, H):
    return 2 * (L * W + L * H + W * H)


def test_terminus_mass_is_density_times_volume_within_one_layer(make_config):
    """Discretisation: every boundary face of the ice gains or loses at most half a particle layer."""
    cfg = terminus(make_config)
    p = build_packing(cfg)
    vol = ice_volume(p.geometry)
    H = vol / (300 * 60)
    assert abs(p.total_mass - 930 * vol) < 930 * boundary_area(300, 60, H) * 0.5 * 10


def test_grooves_are_cosine_troughs(make_config):
    cfg = terminus(make_config, "terminus.groove_depth=5", "terminus.groove_spacing=40", "terminus.groove_width=10")
    g = build_geometry(cfg)
    smooth = build_geometry(terminus(make_config))
    dz = (smooth.surface - g.surface)[0]
    up = 300 - g.x
    assert dz.max() == pytest.approx(5.0)
    np.testing.assert_allclose(dz[np.isclose(np.mod(up, 40), 20)], 5.0)
    assert np.all(dz[np.abs(np.mod(up, 40) - 20) >= 5] == 0)


@pytest.mark.parametrize("shape", ["box", "wedge"])
def test_front_undercut_removes_exactly_the_notch(make_config, shape):
    base = terminus(make_config)
    cut = terminus(make_config, "undercut.front_depth=40", "undercut.front_height=60", f'undercut.shape="{shape}"')
    full = fill_geometry(build_geometry(base), 10, "hcp")
    kept = fill_geometry(build_geometry(cut), 10, "hcp")
    x, z = full[:, 0], full[:, 2]
    rel = (z + 225) / 60
    depth = 40 * (1 - rel) if shape == "wedge" else 40
    inside = (rel >= 0) & (rel < 1) & (x > 300 - depth)
    assert inside.sum() > 0
    expect = {tuple(r) for r in np.round(full[~inside], 6)}
    got = {tuple(r) for r in np.round(kept, 6)}
    assert got == expect


def test_plume_undercuts_are_local(make_config):
    cut = terminus(make_config, "undercut.plume_y=[15.0, 45.0]", "undercut.plume_width=10",
                   "undercut.plume_depth=30", "undercut.plume_height=50")
    full = fill_geometry(build_geometry(terminus(make_config)), 10, "hcp")
    kept = fill_geometry(build_geometry(cut), 10, "hcp")
    removed = {tuple(r) for r in np.round(full, 6)} - {tuple(r) for r in np.round(kept, 6)}
    removed = np.array(sorted(removed))
    assert len(removed) > 0
    assert np.all(np.minimum(np.abs(removed[:, 1] - 15), np.abs(removed[:, 1] - 45)) < 5)
    assert np.all(removed[:, 0] > 270) and np.all(removed[:, 2] < -225 + 50)


def test_median_filter_on_a_known_grid():
    a = np.zeros((7, 7))
    a[3, 3] = 100.0           # a single spike disappears under a 3x3 median
    a[:, 5:] = 10.0           # a step edge survives
    out = median_smooth(a, 3)
    assert out[3, 3] == 0.0
    np.testing.assert_array_equal(out[:, 6], 10.0)
    np.testing.assert_array_equal(out[:, 0], 0.0)
    assert median_smooth(a, 1) is a


def test_smoothing_applies_to_the_surface(make_config):
    cfg = terminus(make_config, "terminus.groove_depth=5", "terminus.groove_spacing=40",
                   "terminus.groove_width=10", "smoothing.surface_kernel=5")
    g = build_geometry(cfg)
    smooth = build_geometry(terminus(make_config))
    resid = np.abs(g.surface - smooth.surface)[:, 2:-2]  # away from the edges (nearest-value padding)
    assert resid.max() < 0.25  # 5 x 5 cells (25 m) wipe out the 5 m deep, 10 m wide grooves


# ---------------------------------------------------------------- grid files

def synthetic_fields(nx=12, ny=9, dx=25.0):
    x = 1000 + dx * np.arange(nx)
    y = 5000 + dx * np.arange(ny)
    X, Y = np.meshgrid(x, y)
    bed = -50 + 0.01 * (X - 1000)
    surf = bed + 120 - 0.05 * (X - 1000)
    fric = 1e8 + 1e5 * (Y - 5000)
    return x, y, surf, bed, fric


def write_hidem_text(path, x, y, surf, base, bed, fric, mask=None, drop=None):
    rows = []
    for j in range(len(y)):
        for i in range(len(x)):
            if drop is not None and (j, i) == drop:
                continue
            r = [x[i], y[j], surf[j, i], base[j, i], bed[j, i], fric[j, i]]
            if mask is not None:
                r.append(mask[j, i])
            rows.append(r)
    np.savetxt(path, rows)


def test_read_hidem_text(tmp_path):
    x, y, surf, bed, fric = synthetic_fields()
    p = tmp_path / "geom.dat"
    write_hidem_text(p, x, y, surf, bed, bed, fric)
    g = read_hidem(p)
    np.testing.assert_allclose(g.x, x)
    np.testing.assert_allclose(g.y, y)
    np.testing.assert_allclose(g.fields["surface"], surf)
    np.testing.assert_allclose(g.fields["friction"], fric)


def test_read_netcdf_classic_and_netcdf4(tmp_path):
    from scipy.io import netcdf_file

    x, y, surf, bed, fric = synthetic_fields()
    p = tmp_path / "geom.nc"
    with netcdf_file(p, "w") as nc:
        nc.createDimension("x", len(x))
        nc.createDimension("y", len(y))
        for name, data, dims in (("x", x, ("x",)), ("y", y[::-1], ("y",)),
                                 ("usurf", surf[::-1], ("y", "x")), ("topg", bed[::-1], ("y", "x")),
                                 ("friction", fric[::-1], ("y", "x"))):
            v = nc.createVariable(name, "d", dims)
            v[:] = data
    g = read_netcdf(p)  # y stored descending: returned ascending
    np.testing.assert_allclose(g.y, y)
    np.testing.assert_allclose(g.fields["surface"], surf)
    np.testing.assert_allclose(g.fields["bed"], bed)
    p4 = tmp_path / "geom4.nc"
    with h5py.File(p4, "w") as f:
        f["x"], f["y"], f["surf"], f["thk"], f["bed"] = x, y, surf, surf - bed, bed
    g4 = read_grid(p4)
    np.testing.assert_allclose(g4.fields["base"], bed)


def test_read_hdf5(tmp_path):
    x, y, surf, bed, fric = synthetic_fields()
    p = tmp_path / "geom.h5"
    with h5py.File(p, "w") as f:
        for k, v in dict(x=x, y=y, surf=surf, base=bed, bed=bed, friction=fric).items():
            f[k] = v
    g = read_hdf5(p)
    np.testing.assert_allclose(g.fields["base"], bed)


def test_read_geotiff(tmp_path):
    rasterio = pytest.importorskip("rasterio", reason="rasterio is installed by make setup")
    from rasterio.transform import from_origin

    x, y, surf, bed, fric = synthetic_fields()
    p = tmp_path / "surf.tif"
    with rasterio.open(p, "w", driver="GTiff", height=len(y), width=len(x), count=1, dtype="float64",
                       transform=from_origin(x[0] - 12.5, y[-1] + 12.5, 25, 25), nodata=-9999) as ds:
        ds.write(surf[::-1], 1)  # north-up: first row is the largest y
    g = read_raster(p)
    np.testing.assert_allclose(g.x, x)
    np.testing.assert_allclose(g.y, y)
    np.testing.assert_allclose(g.fields["surface"], surf)


def test_grid_scene_end_to_end(tmp_path, make_config):
    x, y, surf, bed, fric = synthetic_fields()
    p = tmp_path / "geom.dat"
    write_hidem_text(p, x, y, surf, bed, bed, fric)
    cfg = make_config("scene.kind=grid", f'grid.file="{p}"', "particles.diameter=8", "bed.kind=grid")
    pk = build_packing(cfg)
    assert pk.n_particles > 100
    z_base = bilinear(x, y, bed, pk.positions[:, 0], pk.positions[:, 1])
    assert np.all(pk.positions[:, 2] - 4 >= z_base - 1e-9)
    z_surf = bilinear(x, y, surf, pk.positions[:, 0], pk.positions[:, 1])
    assert np.all(pk.positions[:, 2] < z_surf)


def test_grid_crop(tmp_path, make_config):
    x, y, surf, bed, fric = synthetic_fields()
    p = tmp_path / "geom.dat"
    write_hidem_text(p, x, y, surf, bed, bed, fric)
    cfg = make_config("scene.kind=grid", f'grid.file="{p}"', "particles.diameter=8",
                      "grid.crop=[1000.0, 1150.0, 5000.0, 5100.0]")
    g = build_geometry(cfg)
    assert g.x[0] == 1000 and g.x[-1] == 1150 and g.y[-1] == 5100


# ---------------------------------------------------------------- bad input

def test_missing_columns(tmp_path):
    p = tmp_path / "g.dat"
    np.savetxt(p, [[0, 0, 10, 0, 0], [1, 0, 10, 0, 0]])
    with pytest.raises(GridError, match="5 columns.*missing: friction"):
        read_hidem(p)


def test_irregular_grid(tmp_path):
    x, y, surf, bed, fric = synthetic_fields()
    x = x.copy()
    x[5] += 3.0
    p = tmp_path / "g.dat"
    write_hidem_text(p, x, y, surf, bed, bed, fric)
    with pytest.raises(GridError, match="irregular grid"):
        read_hidem(p)


def test_missing_nodes_are_an_irregular_grid(tmp_path):
    x, y, surf, bed, fric = synthetic_fields()
    p = tmp_path / "g.dat"
    write_hidem_text(p, x, y, surf, bed, bed, fric, drop=(3, 4))
    with pytest.raises(GridError, match="1 of 108 nodes .* missing"):
        read_hidem(p)


def test_nan_in_geometry(tmp_path, make_config):
    x, y, surf, bed, fric = synthetic_fields()
    surf = surf.copy()
    surf[2, 3] = np.nan
    p = tmp_path / "g.dat"
    write_hidem_text(p, x, y, surf, bed, bed, fric)
    with pytest.raises(GeometryError, match="surface has 1 NaN"):
        build_geometry(make_config("scene.kind=grid", f'grid.file="{p}"', "particles.diameter=8"))


def test_surface_below_base(tmp_path, make_config):
    x, y, surf, bed, fric = synthetic_fields()
    surf = surf.copy()
    surf[4, 4] = bed[4, 4] - 10
    p = tmp_path / "g.dat"
    write_hidem_text(p, x, y, surf, bed, bed, fric)
    with pytest.raises(GeometryError, match="surface below base at 1 nodes"):
        build_geometry(make_config("scene.kind=grid", f'grid.file="{p}"', "particles.diameter=8"))


def test_zero_thickness_everywhere(tmp_path, make_config):
    x, y, surf, bed, fric = synthetic_fields()
    p = tmp_path / "g.dat"
    write_hidem_text(p, x, y, bed, bed, bed, fric)
    with pytest.raises(GeometryError, match="zero ice thickness everywhere"):
        build_geometry(make_config("scene.kind=grid", f'grid.file="{p}"', "particles.diameter=8"))


def test_particle_larger_than_thickness(make_config):
    with pytest.raises(GeometryError, match="larger than the thickest ice"):
        build_geometry(terminus(make_config, "terminus.front_thickness=5", "terminus.surface_slope=0"))


def test_particle_too_coarse_for_min_layers(make_config):
    cfg = make_config("scene.height=20", "particles.diameter=8", "scene.length=80", "scene.width=80")
    with pytest.raises(GeometryError, match="too coarse.*holds only 2 particle layers.*use particles.diameter"):
        build_packing(cfg)


def test_missing_and_unreadable_files(tmp_path, make_config):
    with pytest.raises(GeometryError, match="geometry file not found"):
        build_geometry(make_config("scene.kind=grid", f'grid.file="{tmp_path / "nope.dat"}"'))
    bad = tmp_path / "bad.nc"
    bad.write_bytes(b"CDF\x01garbage-not-netcdf")
    with pytest.raises(GridError, match="cannot read NetCDF"):
        read_netcdf(bad)
    binary = tmp_path / "bin.dat"
    binary.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(GridError):
        read_hidem(binary)


def _stepped_bed(nx=31, h=5.0, step_at=20):
    """A flat bed at 1 m with a 1 m step up from grid node ``step_at`` on (a HiDEM-style ice-free edge)."""
    from glacier_setup.geometry import Geometry

    x = np.arange(nx) * h
    y = np.arange(11) * h
    X, _ = np.meshgrid(x, y)
    bed = np.where(X >= x[step_at], 2.0, 1.0)
    ones = np.ones_like(bed)
    return Geometry(x, y, bed + 50.0, bed, bed, ones, ones.astype(bool), kind="grid")


@pytest.mark.parametrize("d", [5.0, 5.6125, 7.0])
def test_bed_mesh_keeps_a_step_of_the_raster_where_the_raster_has_it(d):
    """The facets of the bed use the raster's own nodes, so the bed rises only inside the raster cell of the step
    (a mesh of particle spacing put the rise up to a facet early and pushed the particles next to it into the bed)."""
    from glacier_setup.geometry import bed_mesh

    g = _stepped_bed()
    X, Y, Z = bed_mesh(g, d)
    inside = (X[0] > g.x[0]) & (X[0] < g.x[-1])
    assert set(np.round(X[0][inside], 9)) <= set(np.round(g.x, 9))      # raster nodes only
    xs = X[0]
    k = int(np.searchsorted(xs, g.x[20]))                               # the node where the step is
    assert Z[0, k] == 2.0 and Z[0, k - 1] == 1.0 and xs[k - 1] >= g.x[20] - max(d, 5.0)
    step = max(1, int(np.floor(d / 5.0)))
    assert np.allclose(np.diff(xs[1:-1])[:-1], step * 5.0)               # every k-th node, k = floor(d / spacing)
    assert xs[0] == pytest.approx(g.x[0] - 2 * d) and xs[-1] == pytest.approx(g.x[-1] + 2 * d)   # the pad ring
    assert Z[0, 0] == 1.0 and Z[0, -1] == 2.0                           # it continues the edge values
