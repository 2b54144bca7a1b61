"""The upstream boundary: a held face reflects a wave, Lysmer-Kuhlemeyer dashpots absorb it.

Closed form (an elastic bar's end, e.g. Graff 1975, section 1.2): a wave of
particle velocity v_i meeting an end with a dashpot c per unit of the bar's
impedance Z reflects with v_r / v_i = (Z - c) / (Z + c): +1 at a free end,
-1 at a fixed end, 0 at the matched dashpot (Lysmer and Kuhlemeyer 1969).
The energy a one-way pulse v(t) carries is Z A integral(v^2 dt); with
v = v0 sin^2(pi t / T) for t < T that is 3/8 Z A v0^2 T, all of which the
matched dashpots take out.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import run_experiment
from glacier_setup import physics as ph
from glacier_setup.packing import upstream_face

#: the slender bar's own impedance is sqrt(rho E) (bar waves), the dashpots' sqrt(rho C_11) (plane waves): for the
#: HCP lattice C_11 / E_x = 1.04, so the matched end still reflects (1 - 1.02) / (1 + 1.02) = -0.01
DASHPOT_TOL = 0.08      # |R| at the dashpot end (the lattice's dispersion and the bar-plane mismatch: -0.044 measured)
END_TOL = 0.1           # |R -+ 1| at the free and held ends (dispersion over 100 d of travel: 0.94-0.96 measured)


def _stiff(d=1.0, lattice="hcp"):
    return ph.beam_stiffness(1.0e9, d, 0.6236, lattice)


def test_reflection_coefficient_limits():
    """R = (Z - c)/(Z + c): free end +1, fixed end -> -1, matched 0."""
    assert ph.reflection_coefficient(2.0, 0.0) == 1.0
    assert ph.reflection_coefficient(2.0, 2.0) == 0.0
    assert ph.reflection_coefficient(2.0, 2.0e12) == pytest.approx(-1.0, abs=1e-11)


@pytest.mark.parametrize("lattice", ["hcp", "fcc"])
def test_face_rows_tile_the_cross_section(lattice):
    """The face particles' areas add up to the box's cross-section: n_face x face_area = W x H (edge rows aside:
    a box of sites spaced like the lattice holds W/row_spacing x H/layer_spacing rows, to one row each way)."""
    from glacier_setup.lattice import LAYER_SPACING, ROW_SPACING, fill_columns

    d = 1.0
    L, W, H = 12.0, 10.0, 10.0
    pos = fill_columns(lattice, d, 0.5, L - 0.5, 0.5, W - 0.5, 0.5,
                       lambda xy: (np.full(len(xy), 0.5), np.full(len(xy), H - 0.5 + 1e-6), np.ones(len(xy), bool)))
    face = upstream_face(pos, lattice, d)
    rows = len(np.unique(np.round(pos[:, 1:3], 6), axis=0))
    assert len(face) == rows                            # one particle per row
    assert np.all(pos[face, 0] < pos[:, 0].min() + 1.5 * d)
    area = len(face) * ph.face_area(lattice, d)
    n_y, n_z = (W - d) / (ROW_SPACING[lattice] * d) + 1, (H - d) / (LAYER_SPACING[lattice] * d) + 1
    assert area == pytest.approx(n_y * n_z * ROW_SPACING[lattice] * LAYER_SPACING[lattice] * d * d, rel=0.25)
    assert ph.face_area(lattice, d) == pytest.approx(ROW_SPACING[lattice] * LAYER_SPACING[lattice] * d * d)


def test_a_row_that_starts_downstream_is_not_face():
    """A row whose first particle lies more than one period downstream of the face (it starts at a cut) is not
    part of the face."""
    pos = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [5.0, 2.0, 0.0], [6.0, 2.0, 0.0], [0.5, 4.0, 0.0]])
    assert upstream_face(pos, "hcp", 1.0).tolist() == [0, 4]


def test_dashpot_is_the_impedance_of_a_row():
    """c = sqrt(rho C) A: along x, rho c_p A with C_11 from the calibrated lattice; per row of cross-section
    d^2/sqrt(2) (HCP). C_11 exceeds the calibrated E = 1 GPa by the lattice's lateral stiffness (Poisson
    0.15 / 0.11): 1.0 < C_11 / E < 1.1, and the S impedances are below the P one."""
    d, rho = 4.0, 930.0
    st = _stiff(d)
    Z = ph.lattice_impedance("hcp", st.kn, st.ks, d, rho)
    c11 = Z[0] ** 2 / rho
    assert 1.0 < c11 / 1.0e9 < 1.1
    assert Z[1] < Z[0] and Z[2] < Z[0]
    c = ph.face_dashpots("hcp", st.kn, st.ks, d, rho)
    assert c[0] == pytest.approx(Z[0] * d * d / math.sqrt(2.0))
    # per particle: m c_p / a_x (a_x = d for HCP), the end force per velocity of a semi-infinite chain of
    # particles m spaced a_x, sqrt(k m) with c_p = a_x sqrt(k / m)
    m = ph.particle_mass(rho, d)
    assert c[0] == pytest.approx(m * math.sqrt(c11 / rho) / d)


def test_the_dashpot_key_is_validated(make_config):
    from glacier_setup.config import ConfigError

    with pytest.raises(ConfigError, match=r"boundary.upstream.*held.*dashpot"):
        make_config("boundary.upstream=absorbing")
    assert make_config("boundary.upstream=dashpot").boundary.upstream == "dashpot"


@pytest.mark.yade
@pytest.mark.parametrize("engines", ["compiled", pytest.param("python", marks=pytest.mark.slow)])
def test_dashpot_end_absorbs_the_pulse(engines):
    """|R| <= 0.08 at the dashpot end (closed form -0.01 for the bar against the plane-wave dashpot), and the
    dashpots take out the pulse's energy 3/8 Z A v0^2 T to 10 % (the dispersed tail arrives later)."""
    r = run_experiment("reflection", end="dashpot", engines=engines)
    if engines == "compiled" and r["engines"] != "compiled":
        pytest.skip("the compiled engines are not built here")
    assert abs(r["ratio"]) <= DASHPOT_TOL, r
    rho, E, d = r["density"], r["young"], r["d"]
    Z = math.sqrt(rho * E)
    A = r["n_face"] * ph.face_area("hcp", d)
    T = r["pulse"] * d / math.sqrt(E / rho)
    energy = 3.0 / 8.0 * Z * A * r["v0"] ** 2 * T
    assert r["dissipated"] == pytest.approx(energy, rel=0.1), (r["dissipated"], energy)


@pytest.mark.slow
@pytest.mark.yade
def test_held_end_reflects_the_pulse_inverted():
    """R = -1 at an end held along x (to 0.1: the lattice's dispersion)."""
    r = run_experiment("reflection", end="held")
    assert r["ratio"] == pytest.approx(-1.0, abs=END_TOL), r
    assert r["dissipated"] == 0.0


@pytest.mark.slow
@pytest.mark.yade
def test_free_end_reflects_the_pulse_upright():
    """R = +1 at a free end (to 0.1)."""
    r = run_experiment("reflection", end="free")
    assert r["ratio"] == pytest.approx(1.0, abs=END_TOL), r
