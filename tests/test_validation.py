"""Physics validation: the simulator against closed-form results (physics_reference.md, section 3).

Every test states the physical expectation, its formula and source, and the
tolerance; the numbers compared are produced by YADE runs of small blocks
(``yade_scripts.experiments``), never by the code under test itself.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import run_experiment
from glacier_setup import theory
from glacier_setup.physics import affine_moduli, hertz_force

pytestmark = pytest.mark.yade

E_TARGET = 1.0e9      # Pa, ice.young default (seed)
RHO = 930.0           # kg/m^3, ice.density (seed Table S1)
RHO_W = 1030.0        # kg/m^3, water.density
G = 9.81              # m/s^2


# ---------------------------------------------------------------- 1. calibration of E

@pytest.fixture(scope="module")
def cal_hcp():
    return run_experiment("calibration", lattice="hcp", relax_tol=1e-9)


@pytest.fixture(scope="module")
def cal_fcc():
    return run_experiment("calibration", lattice="fcc", reps=[4, 4, 4], relax_tol=1e-9)


def test_calibrated_young_modulus(cal_hcp, cal_fcc):
    """Lattice Young's modulus along the flow direction equals ice.young within 2 %.

    Expectation: E_x = sigma_xx / eps_xx under uniaxial stress = 1 GPa (seed
    section 1.1: "beams set such that E = 1 GPa"). Measured on a periodic cell
    (bulk, no free surfaces) from the 3x3 normal stiffness block; tolerance 2 %
    (issue 4). Guards glacier_setup.physics.MEASURED_CORRECTION.
    """
    for cal in (cal_hcp, cal_fcc):
        assert cal["E_x"] == pytest.approx(E_TARGET, rel=0.02)
        assert cal["E_y"] == pytest.approx(E_TARGET, rel=0.02)


def test_lattice_anisotropy_and_poisson_ratio(cal_hcp, cal_fcc):
    """Vertical modulus and Poisson's ratios follow the affine (Cauchy-Born) lattice theory.

    Expectation (physics reference 3.2, ks/kn = 0.389): HCP E_z/E_x = 1.044,
    nu_xy = 0.151, nu_zx = 0.113; FCC (cube axes) isotropic along x, y, z,
    nu = 0.180. Tolerance 1 % on E_z/E_x, 0.01 on nu. The seed quotes nu ~ 0.2;
    HiDEM's beam section gives 0.15 (reported in docs/validation.md).
    """
    aff = affine_moduli("hcp", 0.6236 ** 2)
    assert cal_hcp["E_z"] / cal_hcp["E_x"] == pytest.approx(aff["E_z"] / aff["E_x"], rel=0.01)
    assert cal_hcp["nu_xy"] == pytest.approx(aff["nu_xy"], abs=0.01)
    assert cal_hcp["nu_zx"] == pytest.approx(aff["nu_zx"], abs=0.01)
    assert cal_fcc["E_z"] == pytest.approx(cal_fcc["E_x"], rel=0.01)
    assert cal_fcc["nu_xy"] == pytest.approx(0.180, abs=0.01)


def test_calibration_is_independent_of_particle_size():
    """E is a material property: the same lattice at d = 4 m gives E_x = 1 GPa within 2 %.

    Beam stiffness kn = E d / c scales with d (seed section 1.1; Astrom et al. 2013).
    """
    cal = run_experiment("calibration", lattice="hcp", d=4.0)
    assert cal["E_x"] == pytest.approx(E_TARGET, rel=0.02)


def test_finite_block_modulus_close_to_bulk():
    """A finite block pulled along x by its end layers has E within 10 % of the bulk value.

    Expectation: E_block = F/A / eps_gauge ~ E (1 GPa); free side faces make a
    block of 8 x 8 particles across a few percent softer (reported). Tolerance 10 %.
    """
    r = run_experiment("uniaxial_block", size=[16, 8, 8], axis=0)
    assert r["E_block"] == pytest.approx(E_TARGET, rel=0.10)
    assert r["E_block"] < E_TARGET  # surface particles have fewer bonds


# ---------------------------------------------------------------- 2. wave speed

def test_bar_wave_speed():
    """A velocity step travels along a slender bar at c0 = sqrt(E/rho) = 1037 m/s within 5 %.

    Source: physics reference 3.3 (bar speed). Bar 160 d long, 6 x 6 particles
    across; arrival = mean slice velocity reaching v0/2 at six gauges.
    """
    r = run_experiment("wave", length=160, section=6)
    assert r["speed"] == pytest.approx(theory.bar_speed(E_TARGET, RHO), rel=0.05)


# ---------------------------------------------------------------- 3. floating block

@pytest.fixture(scope="module")
def floating():
    return run_experiment("floating")


def test_floating_block_freeboard(floating):
    """A free block floats with freeboard (1 - rho_i/rho_w) H within one particle layer.

    Expectation: Archimedes, freeboard fraction 1 - 930/1030 = 0.097 (physics
    reference 3.1). Tolerance: one layer spacing h. Also no horizontal drift
    (< 1 % of d) and at rest after settling under water drag.
    """
    f = floating
    assert abs(f["freeboard"] - theory.freeboard_fraction(RHO, RHO_W) * f["H_eff"]) < f["layer_spacing"]
    assert f["horizontal_drift"] < 0.01 * f["d"]
    assert f["residual_speed"] < 1e-3


def test_floating_block_heave_period(floating):
    """Free heave period T = 2 pi sqrt(rho_i H / (rho_w g)) within 10 %.

    Source: physics reference 3.1 (hydrostatic spring rho_w g A against mass rho_i H A).
    """
    f = floating
    T = theory.heave_period(f["H_eff"], RHO, RHO_W, G)
    assert f["heave_extrema"] >= 3
    assert f["heave_period"] == pytest.approx(T, rel=0.10)


# ---------------------------------------------------------------- 4. beam bending

def euler_bernoulli_tip(r: dict, plane_strain: bool) -> float:
    """theory.cantilever_tip_deflection for an experiment's beam (G = lattice G_xz, affine)."""
    nu = affine_moduli("hcp", theory.BEAM_WIDTH ** 2)["nu_xy"] if plane_strain else None
    return theory.cantilever_tip_deflection(r["load"], r["span_length"], r["width_eff"], r["n_layers"],
                                            r["depth_eff"] / r["n_layers"], E_TARGET,
                                            theory.lattice_shear_modulus_xz() * E_TARGET, nu)


@pytest.mark.slow
def test_cantilever_tip_deflection():
    """A cantilever plate strip (span/depth 9.3, 6 layers) deflects as Euler-Bernoulli within 10 %.

    Source: physics reference 3.4/3.5 (beam theory, Timoshenko shear term).
    Tolerance 10 % (issue 4). The strip is periodic across flow (no side faces).
    """
    r = run_experiment("cantilever", periodic_width=True, width=2, depth=6, span=48)
    assert r["span_length"] / r["depth_eff"] >= 8
    assert r["deflection"] == pytest.approx(euler_bernoulli_tip(r, True), rel=0.10)


# ---------------------------------------------------------------- 5. strength

@pytest.mark.parametrize("lattice,reps", [("hcp", [8, 4, 3]), ("fcc", [4, 4, 4])])
def test_tensile_strength_of_the_lattice(lattice, reps):
    """Slow uniaxial tension fails at the stress predicted from lattice geometry and eps_c, within 10 %.

    Bulk lattice (periodic cell, lateral stresses kept ~0), strain rate 1e-3/s
    (quasi-static). Prediction: theory.lattice_failure_stress (0.3 MPa for HCP rows
    along x, ~0.73 MPa for FCC cube axes).
    """
    r = run_experiment("tension_periodic", lattice=lattice, reps=reps, strain_rate=1e-3)
    assert r["peak_stress"] == pytest.approx(theory.lattice_failure_stress(E_TARGET, 3e-4, lattice), rel=0.10)
    assert r["lateral_stress_at_peak"] < 0.01 * r["peak_stress"]
    assert r["broken_at_end"] > 0


def test_no_bond_breaks_before_fracture_time():
    """A block strained past eps_c before fracture.after_time keeps every bond until that time.

    Seed section 2.1 / Table S1: "fracture after time"; bonds break right after it.
    """
    r = run_experiment("tension", size=[20, 6, 6], strain_rate=6e-4, after_time=0.8, duration=1.0)
    assert r["peak_strain"] > 3e-4 or r["first_break_time"] is not None
    assert r["broken_before_after_time"] == 0
    assert r["first_break_time"] is not None and r["first_break_time"] >= 0.8
    assert r["broken_at_end"] > 0


def test_finite_block_fails_near_the_lattice_strength():
    """A finite 20 x 6 x 6 block pulled by its end layers fails at 0.75-1.0 x E eps_c.

    Corners next to the grips concentrate strain (reported in docs/validation.md);
    the lattice prediction E eps_c = 0.3 MPa bounds it from above.
    """
    r = run_experiment("tension", size=[20, 6, 6], strain_rate=6e-4)
    assert 0.75 * E_TARGET * 3e-4 < r["peak_stress"] <= 1.02 * E_TARGET * 3e-4


# ---------------------------------------------------------------- 6. Hertz contact

def test_hertz_force_law():
    """Two unbonded spheres pressed together: F = 4/3 E* sqrt(R*) delta^1.5 within 1 %.

    E* = E/(2(1 - nu^2)), R* = R/2 (Hertz 1882; seed section 1.2), elastic
    contact (restitution 1). Checked at every step with overlap > 1e-4 d.
    """
    r = run_experiment("hertz", restitution=1.0)
    delta, F = np.array(r["overlap"]), np.array(r["force"])
    m = delta > 1e-4 * r["d"]
    assert m.sum() > 100
    expected = hertz_force(delta[m], r["young"], r["poisson"], r["R"], r["R"])
    np.testing.assert_allclose(F[m], expected, rtol=0.01)


@pytest.mark.parametrize("en", [0.3, 0.5, 0.9])
def test_collision_restitution(en):
    """A head-on collision rebounds with the configured coefficient of restitution within 2 %."""
    r = run_experiment("collision", restitution=en)
    assert r["measured_restitution"] == pytest.approx(en, rel=0.02)


# ---------------------------------------------------------------- 7. drag and buoyancy

def test_drag_decay_in_water():
    """A free particle in water slows as exp(-C t / m) within 2 %, C = 1e3 kg s^-1 m^-2 x d^2.

    Seed section 1.2 (water drag of a 1 m^2 object, 10^3 kg/s); m = rho d^3/sqrt 2.
    """
    r = run_experiment("drag_decay", d=2.0)
    C = 1.0e3 * 2.0 ** 2
    m = RHO * 2.0 ** 3 / math.sqrt(2)
    assert r["rate"] == pytest.approx(theory.drag_decay_rate(C, m), rel=0.02)


def test_submerged_particle_rises_with_buoyant_acceleration():
    """A submerged free particle accelerates upwards at g (rho_w/rho_i - 1) = 1.055 m/s^2 (no drag), within 1 %.

    Seed eq. S1: F_b = (rho_i - rho_w) g V with V = m / rho_i.
    """
    r = run_experiment("buoyancy_rise")
    assert r["acceleration"] == pytest.approx(theory.buoyant_acceleration(RHO, RHO_W, G), rel=0.01)


def test_drag_profile_across_bed_zone_and_waterline():
    """The drag YADE applies follows the zoned profile within 5 % of the local jump.

    Zones (seed section 1.2): bed value friction_scale x friction x d^2 up to
    1.5 d above the bed, linear to water over the next 1.5 d, water below sea
    level, linear to air over 1 d centred on sea level. The expectation is
    written out here independently of glacier_setup.physics.
    """
    r = run_experiment("drag_profile", d=2.0, bed_z=-30.0, friction=1.0e9)
    z, C = np.array(r["z"]), np.array(r["coefficient"])
    d = r["d"]
    air, water, bed = 10.0 * d * d, 1e3 * d * d, 1e-5 * 1e9 * d * d
    dist = z - r["bed_z"]
    s_b = np.clip((3.0 * d - dist) / (1.5 * d), 0, 1)
    s_w = np.clip((0.5 * d - z) / d, 0, 1)
    amb = air + s_w * (water - air)
    expected = amb + s_b * (bed - amb)
    jump_bed = bed - water
    jump_wl = water - air
    in_bed = dist < 4 * d
    assert np.all(np.abs(C - expected)[in_bed] <= 0.05 * jump_bed)
    near_wl = np.abs(z) < 2 * d
    assert np.all(np.abs(C - expected)[near_wl] <= 0.05 * jump_wl)
    assert np.any((s_b > 0.1) & (s_b < 0.9)) and np.any((s_w > 0.1) & (s_w < 0.9))  # transitions sampled


# ---------------------------------------------------------------- 8. energy

@pytest.mark.parametrize("mode", ["none", "viscous", "newton"])
def test_energy_balance(mode):
    """Gravity work = kinetic + elastic (+ dissipated) energy within 2 %.

    Cantilever sagging from rest under gravity for 4000 steps. "none": only
    conservative forces; "viscous": the seed's pair damping, whose dissipation
    is counted by the velocity update; "newton": YADE's non-viscous damping.
    """
    r = run_experiment("energy", mode=mode)
    total = r["kinetic"] + r["elastic"] + r["dissipated"]
    assert total == pytest.approx(r["gravity_work"], rel=0.02)
    if mode == "none":
        assert r["dissipated"] == 0.0
    else:
        assert r["dissipated"] > 0.1 * r["gravity_work"]


# ---------------------------------------------------------------- 9. stability

@pytest.mark.slow
def test_automatic_step_is_stable_for_1e5_steps():
    """At 0.9 x the critical step (the largest automatic step: fast settling) a block with the full physics
    runs 1e5 steps without blowing up (the explicit scheme is stable below 1 x critical)."""
    r = run_experiment("long_stability", steps=100000, dt_safety=0.9)
    assert r["dt"] == pytest.approx(0.9 * r["dt_critical"])
    assert r["stable"], r["reason"]
    assert r["steps"] >= 100000
    assert r["max_speed"] < 1.0  # a block settling on its bed: no runaway


@pytest.mark.slow
def test_halving_the_step_changes_the_deflection_by_under_1_percent():
    """The static tip deflection of a cantilever strip at dt_auto and dt_auto / 2 agree within 1 %."""
    a = run_experiment("cantilever", periodic_width=True, width=2, depth=4, span=32, load=5e4)
    b = run_experiment("cantilever", periodic_width=True, width=2, depth=4, span=32, load=5e4, dt_factor=0.5)
    assert b["dt"] == pytest.approx(0.5 * a["dt"])
    assert b["deflection"] == pytest.approx(a["deflection"], rel=0.01)


# ---------------------------------------------------------------- 10. resolution

@pytest.mark.slow
def test_beam_converges_to_beam_theory_with_particle_size():
    """The same 32 m x 4 m plate strip at d = 1, 0.7, 0.5 m: the error against Euler-Bernoulli shrinks.

    Fewer particle layers make the surface layers (with fewer bonds) a larger
    share of the section; the deflection approaches beam theory as d falls.
    """
    errs = []
    for d in (1.0, 0.7, 0.5):
        r = run_experiment("cantilever", d=d, periodic_width=True, width=2, depth=int(round(4.0 / (0.8165 * d))),
                           span=int(round(32.0 / d)), load=5e4 * d)
        errs.append(r["deflection"] / euler_bernoulli_tip(r, True) - 1)
    assert abs(errs[-1]) < abs(errs[0])
    assert abs(errs[-1]) < 0.10


@pytest.mark.slow
def test_notched_plate_strength_scales_as_inverse_sqrt_of_particle_size():
    """Fracture toughness grows as sqrt(d) at fixed eps_c (physics reference 3.8): with the same notched
    plate, halving d lowers the failure stress by ~sqrt(2) (within 15 %)."""
    big = run_experiment("notched_plate", d=2.0)
    small = run_experiment("notched_plate", d=1.0)
    ratio = big["peak_stress"] / small["peak_stress"]
    assert ratio == pytest.approx(math.sqrt(2.0), rel=0.15)
