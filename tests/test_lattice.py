"""Lattices and packings: geometry facts of close packing (no YADE)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

from glacier_setup.lattice import LAYER_SPACING, SOLID_FRACTION, fill_columns, find_bonds, neighbour_vectors
from glacier_setup.packing import build_packing, ice_volume
from glacier_setup.physics import affine_moduli

LATTICES = ["hcp", "fcc"]


def block(lattice, d=1.0, L=12.0, W=12.0, H=12.0):
    return fill_columns(lattice, d, 0, L, 0, W, 0.0, lambda xy: (np.zeros(len(xy)), np.full(len(xy), H),
                                                                  np.ones(len(xy), bool)))


@pytest.mark.parametrize("lattice", LATTICES)
def test_neighbour_vectors_are_twelve_unit_vectors(lattice):
    for nb in neighbour_vectors(lattice):
        assert nb.shape == (12, 3)
        np.testing.assert_allclose(np.linalg.norm(nb, axis=1), 1.0, atol=1e-12)
        np.testing.assert_allclose(nb.sum(axis=0), 0.0, atol=1e-12)  # centro-symmetric shell


@pytest.mark.parametrize("lattice", LATTICES)
@pytest.mark.parametrize("d", [1.0, 2.5])
def test_nearest_neighbour_distance_is_d(lattice, d):
    pts = block(lattice, d, 10 * d, 10 * d, 10 * d)
    dist, _ = cKDTree(pts).query(pts, k=2)
    np.testing.assert_allclose(dist[:, 1], d, rtol=1e-12)


@pytest.mark.parametrize("lattice", LATTICES)
def test_bulk_coordination_is_twelve_and_next_shell_is_sqrt2(lattice):
    d = 1.0
    pts = block(lattice, d)
    bonds = find_bonds(pts, d)
    coord = np.bincount(bonds.ravel(), minlength=len(pts))
    interior = np.all((pts > 2 * d) & (pts < 10 * d), axis=1)
    assert interior.sum() > 100
    assert np.all(coord[interior] == 12)
    dist, _ = cKDTree(pts).query(pts[interior], k=14)
    np.testing.assert_allclose(dist[:, 13], math.sqrt(2) * d, rtol=1e-9)


@pytest.mark.parametrize("lattice", LATTICES)
def test_solid_fraction_is_0_7405(lattice):
    """pi/(3 sqrt 2) = 0.74048: sphere volume per interior window volume."""
    d = 1.0
    pts = block(lattice, d, 30, 30, 30)
    # a window of whole lattice periods (counts are then exact), offset off the sites
    period = {"hcp": (d, math.sqrt(3) * d, 2 * math.sqrt(2 / 3) * d), "fcc": (math.sqrt(2) * d,) * 3}[lattice]
    lo = np.array([5.123, 5.217, 5.311])
    hi = lo + 8 * np.array(period)
    n = np.sum(np.all((pts >= lo) & (pts < hi), axis=1))
    frac = n * math.pi * d ** 3 / 6 / np.prod(hi - lo)
    assert SOLID_FRACTION == pytest.approx(0.74048, abs=1e-5)
    assert frac == pytest.approx(SOLID_FRACTION, rel=1e-9)


@pytest.mark.parametrize("lattice", LATTICES)
def test_layer_spacing(lattice):
    zs = np.unique(np.round(block(lattice)[:, 2], 9))
    np.testing.assert_allclose(np.diff(zs), LAYER_SPACING[lattice], rtol=1e-6)


def test_hcp_is_abab_and_fcc_has_cube_axes():
    hcp = block("hcp", 1.0, 6, 6, 4)
    layers = [hcp[np.isclose(hcp[:, 2], z)] for z in np.unique(np.round(hcp[:, 2], 9))]
    # layers 0 and 2 stack exactly on top of each other (A B A), layer 1 does not
    assert np.allclose(np.sort(layers[0][:, :2], axis=0)[:5], np.sort(layers[2][:, :2], axis=0)[:5])
    assert not np.allclose(layers[0][0, :2], layers[1][0, :2])
    fcc = block("fcc", 1.0, 6, 6, 6)
    a = math.sqrt(2.0)  # cube edge
    np.testing.assert_allclose(np.mod(fcc / (a / 2), 1.0) * (np.mod(fcc / (a / 2), 1.0) < 0.5), 0, atol=1e-9)


@pytest.mark.parametrize("lattice", LATTICES)
def test_block_mass_equals_density_times_volume_within_one_layer(make_config, lattice):
    cfg = make_config("scene.length=200", "scene.width=160", "scene.height=40", "particles.diameter=2",
                      f'particles.lattice="{lattice}"')
    p = build_packing(cfg)
    vol = ice_volume(p.geometry)
    # discretisation: at most half a particle layer gained or lost on every boundary face
    half_layer = cfg.ice.density * 2 * (200 * 160 + 200 * 40 + 160 * 40) * 0.5 * 2
    assert abs(p.total_mass - cfg.ice.density * vol) < half_layer
    assert p.mass == pytest.approx(930 * 8 / math.sqrt(2))


def test_packing_bonds_and_lengths(make_config):
    p = build_packing(make_config("scene.length=20", "scene.width=20", "scene.height=20"))
    assert p.bonds.shape[1] == 2 and np.all(p.bonds[:, 0] < p.bonds[:, 1])
    np.testing.assert_allclose(p.length0, 2.0, rtol=1e-12)
    assert p.coordination().max() == 12
    assert len(np.unique(p.bonds, axis=0)) == len(p.bonds)


def test_particle_sets(make_config):
    p = build_packing(make_config("scene.length=40", "scene.width=20", "scene.height=10", "boundary.fix_upstream=6"))
    x, y, z = p.positions.T
    assert np.array_equal(p.sets["fixed"], x < 6.0)
    assert np.array_equal(p.sets["margin"], (y < 2.0) | (y > 18.0))
    assert np.array_equal(p.sets["bed_layer"], np.isclose(z, 1.0))


def test_affine_moduli_match_the_lattice_theory_table():
    """Affine (Cauchy-Born) moduli of bonded close-packed lattices, E in units of kn/d (tabulated values)."""
    ref = {("hcp", 0.0): (1.515, 1.697, 0.29, 0.20), ("hcp", 0.389): (2.095, 2.187, 0.15, 0.11),
           ("hcp", 0.75): (2.550, 2.583, 0.06, 0.04)}
    for (lat, r), (ex, ez, nxy, nzx) in ref.items():
        m = affine_moduli(lat, r)
        assert m["E_x"] == pytest.approx(ex, abs=2e-3)
        assert m["E_z"] == pytest.approx(ez, abs=2e-3)
        assert m["nu_xy"] == pytest.approx(nxy, abs=6e-3)
        assert m["nu_zx"] == pytest.approx(nzx, abs=6e-3)
    # HiDEM's FCC with beam E_b: E ~ 0.70 E_b along a cube axis (kn = E_b W^2 / L, ks/kn = W^2/L^2 = 0.389)
    assert affine_moduli("fcc", 0.389)["E_x"] * 0.389 == pytest.approx(0.70, abs=0.01)
