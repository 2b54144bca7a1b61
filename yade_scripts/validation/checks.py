"""The registry of validation checks: the simulator against closed-form physics, in one place.

Each :class:`Check` names its experiment runs (:mod:`yade_scripts.validation.experiments`,
each in its own YADE process), what is measured, the expected value from a
closed form (:mod:`glacier_setup.theory`, or a formula written here) with its
source, the tolerance and the tier. ``tests/test_validation.py`` is
parametrised over :data:`CHECKS`; ``python -m yade_scripts.validation.report``
renders the same checks into ``docs/validation.md``; the experiments get their
settings from here and nowhere else. Checks marked ``report`` are properties a
user must know (finite-size effects, a model difference), not targets: they
pass or fail against a plausible range and are shown as "report".

The material constants come from ``configs/defaults.toml`` (the seed's values),
read once (:data:`DEFAULTS`). No YADE import here.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from glacier_setup import theory
from glacier_setup.config import load_config
from glacier_setup.physics import affine_moduli, hertz_force

DEFAULTS = load_config(None)
E = DEFAULTS.ice.young                       # Pa, lattice Young's modulus (seed: 1 GPa)
RHO, RHO_W = DEFAULTS.ice.density, DEFAULTS.water.density   # kg m^-3 (seed Table S1)
G = DEFAULTS.gravity.g                       # m s^-2
EPS_C = DEFAULTS.fracture.strain_threshold   # 1 (seed Table S1)
W_BEND = DEFAULTS.fracture.bending_weight    # rad^-1 (seed eq. S2)
NU = affine_moduli("hcp", DEFAULTS.bonds.beam_width ** 2)   # affine moduli of the HCP lattice


@dataclass(frozen=True)
class Tolerance:
    """How a measured value m is judged against the expected value x.

    ``rel``: |m/x - 1| <= value; ``abs``: |m - x| <= value; ``layers``: |m - x|
    <= value layer spacings (from the run); ``below``: m < x + value (at most ``value``
    above the expected x); ``range``: lo <= m <= hi (``value`` = (lo, hi), in units of x
    when ``scaled``).
    """

    kind: str
    value: object
    scaled: bool = False

    def text(self) -> str:
        if self.kind == "rel":
            return f"{100 * self.value:g} %"
        if self.kind == "abs":
            return f"+/- {self.value:g}"
        if self.kind == "layers":
            return f"{self.value:g} layer"
        if self.kind == "below":
            return f"< expected + {self.value:g}" if self.value else "< expected"
        lo, hi = self.value
        return f"{lo:g}..{hi:g}" + (" x expected" if self.scaled else "")


@dataclass(frozen=True)
class Check:
    """One validation check (see the module docstring).

    ``runs``: ((experiment, params), ...); ``measure(rs)`` and ``expect(rs)``
    take the list of their results. ``d``: particle diameter shown in the report.
    """

    id: str
    section: str
    title: str
    runs: tuple
    measure: Callable
    expect: Callable
    tolerance: Tolerance
    formula: str
    source: str
    tier: str = "yade"          # "yade" (make test) | "slow" (make validate, CI when time allows)
    report: bool = False
    d: float | None = None
    doc: str = field(default="", compare=False)


@dataclass
class Verdict:
    measured: float
    expected: float
    passed: bool
    tolerance: str

    @property
    def message(self) -> str:
        return f"measured {self.measured!r} against expected {self.expected!r} (tolerance {self.tolerance})"


def judge(check: Check, rs: list) -> Verdict:
    """Measured, expected and pass/fail of ``check`` on its run results ``rs``."""
    m = float(check.measure(rs))
    x = float(check.expect(rs))
    t = check.tolerance
    if t.kind == "rel":
        ok = abs(m / x - 1.0) <= t.value
    elif t.kind == "abs":
        ok = abs(m - x) <= t.value
    elif t.kind == "layers":
        ok = abs(m - x) <= t.value * rs[0]["layer_spacing"]
    elif t.kind == "below":
        ok = m < x + t.value
    elif t.kind == "range":
        lo, hi = t.value
        lo, hi = (lo * x, hi * x) if t.scaled else (lo, hi)
        ok = lo <= m <= hi
    else:
        raise ValueError(f"unknown tolerance kind {t.kind!r}")
    return Verdict(m, x, bool(ok) and math.isfinite(m), t.text())


# ---------------------------------------------------------------- closed forms of several runs

def cantilever_theory(r: dict, plane_strain: bool = True) -> float:
    """Tip deflection of the experiment's beam: P L^3/(3 E' I) + P L/(kappa G A), G = lattice G_xz (affine)."""
    nu = NU["nu_xy"] if plane_strain else None
    return theory.cantilever_tip_deflection(r["load"], r["span_length"], r["width_eff"], r["n_layers"],
                                            r["depth_eff"] / r["n_layers"], E, theory.lattice_shear_modulus_xz() * E,
                                            nu)


def _hertz_error(rs) -> float:
    r = rs[0]
    dl, F = np.array(r["overlap"]), np.array(r["force"])
    keep = dl > 1e-4 * r["d"]
    if keep.sum() < 100:
        return float("inf")
    return float(np.max(np.abs(F[keep] / hertz_force(dl[keep], r["young"], r["poisson"], r["R"], r["R"]) - 1)))


def _drag_profile_error(rs) -> float:
    """Largest |C - C_zoned| / local jump; the zoned profile written out independently of glacier_setup.physics."""
    r = rs[0]
    z, C = np.array(r["z"]), np.array(r["coefficient"])
    d = r["d"]
    dist = z - r["bed_z"]
    s_b = np.clip((3.0 * d - dist) / (1.5 * d), 0, 1)       # bed zone 1.5 d, transition 1.5 d
    s_w = np.clip((0.5 * d - z) / d, 0, 1)                  # waterline transition 1 d centred on sea level
    amb = r["air"] + s_w * (r["water"] - r["air"])
    expected = amb + s_b * (r["bed"] - amb)
    jump = np.where(dist < 4 * d, r["bed"] - r["water"], r["water"] - r["air"])
    if not (np.any((s_b > 0.1) & (s_b < 0.9)) and np.any((s_w > 0.1) & (s_w < 0.9))):
        return float("inf")  # the transitions were not sampled
    return float(np.max(np.abs(C - expected) / np.abs(jump)))


RESOLUTION = ((1.0, 5, 32), (0.7, 7, 46), (0.5, 10, 64))   # (d, layers, span in d) of one 32 m x 4 m strip
NOTCH = (2.0, 1.0, 0.5)                                    # notched plate: particle sizes (m)


def resolution_runs():
    return tuple(("cantilever", dict(d=d, periodic_width=True, width=2, depth=layers, span=span, load=5e4 * d))
                 for d, layers, span in RESOLUTION)


def _resolution_trend(rs) -> float:
    """|error| at the finest d minus |error| at the coarsest (negative: converging towards beam theory)."""
    errs = [abs(r["deflection"] / cantilever_theory(r) - 1) for r in rs]
    return errs[-1] - errs[0] if errs[-1] < 0.10 else float("inf")


# ---------------------------------------------------------------- the registry

_CAL_HCP = ("calibration", dict(lattice="hcp", relax_tol=1e-9))
_CAL_FCC = ("calibration", dict(lattice="fcc", reps=[4, 4, 4], relax_tol=1e-9))
_FLOAT = ("floating", {})
_CAL_POROUS = ("calibration", dict(lattice="hcp", reps=[8, 4, 3], relax_tol=1e-9, porosity=0.1))
_CAL_INTACT = ("calibration", dict(lattice="hcp", reps=[8, 4, 3], relax_tol=1e-9))
_TENSION_POROUS = ("tension_periodic", dict(lattice="hcp", reps=[8, 4, 3], strain_rate=1e-3, porosity=0.1))
_TENSION_INTACT = ("tension_periodic", dict(lattice="hcp", reps=[8, 4, 3], strain_rate=1e-3))


def _emt_central(q: float) -> float:
    """Effective-medium modulus ratio of a diluted central-force lattice over the affine value (1).

    Bond fraction q kept of a lattice of coordination z = 12 in 3-D: E/E0 = (q - q*)/(1 - q*), q* = 2 x 3 / z
    = 1/2 (Feng, Thorpe and Garboczi 1985, Phys. Rev. B 31, 276); over the affine E/E0 = q. Beams add bending
    stiffness, so this is the soft end of the expected range.
    """
    return (q - 0.5) / 0.5 / q

_TENSION = ("tension", dict(size=[20, 6, 6], strain_rate=6e-4))
_EARLY = ("tension", dict(size=[20, 6, 6], strain_rate=6e-4, after_time=0.8, duration=1.0))
_CANT = ("cantilever", dict(periodic_width=True, width=2, depth=6, span=48))
_CANT4 = ("cantilever", dict(periodic_width=True, width=2, depth=4, span=32, load=5e4))
_CANT4_HALF = ("cantilever", dict(periodic_width=True, width=2, depth=4, span=32, load=5e4, dt_factor=0.5))
_LONG = ("long_stability", dict(steps=100000, dt_safety=0.9))

CHECKS: list[Check] = [
    # ---- elastic constants
    Check("cal_Ex", "Elastic constants (calibration)", "Young's modulus along flow, HCP", (_CAL_HCP,),
          lambda rs: rs[0]["E_x"], lambda rs: E, Tolerance("rel", 0.02),
          "E_x = sigma_xx / eps_xx, uniaxial stress, periodic cell (bulk)", "seed 1.1 (E = 1 GPa)", d=1.0),
    Check("cal_Ey", "Elastic constants (calibration)", "Young's modulus across flow, HCP", (_CAL_HCP,),
          lambda rs: rs[0]["E_y"], lambda rs: E, Tolerance("rel", 0.02), "E_y, as above", "seed 1.1", d=1.0),
    Check("cal_Ex_fcc", "Elastic constants (calibration)", "Young's modulus along flow, FCC (cube axes)", (_CAL_FCC,),
          lambda rs: rs[0]["E_x"], lambda rs: E, Tolerance("rel", 0.02), "as above", "seed 1.1", d=1.0),
    Check("cal_Ex_d4", "Elastic constants (calibration)", "Young's modulus, HCP, d = 4 m",
          (("calibration", dict(lattice="hcp", d=4.0)),), lambda rs: rs[0]["E_x"], lambda rs: E,
          Tolerance("rel", 0.02), "E independent of d (kn = E d / c)", "seed 1.1", d=4.0),
    Check("cal_Ez", "Elastic constants (calibration)", "Vertical/horizontal anisotropy E_z / E_x, HCP", (_CAL_HCP,),
          lambda rs: rs[0]["E_z"] / rs[0]["E_x"], lambda rs: NU["E_z"] / NU["E_x"], Tolerance("rel", 0.01),
          "affine (Cauchy-Born) lattice theory, ks/kn = 0.389", "lattice theory", d=1.0),
    Check("cal_nu_xy", "Elastic constants (calibration)", "Poisson's ratio nu_xy, HCP", (_CAL_HCP,),
          lambda rs: rs[0]["nu_xy"], lambda rs: NU["nu_xy"], Tolerance("abs", 0.01),
          "affine theory; the seed quotes ~0.2", "lattice theory; seed 1.1", d=1.0),
    Check("cal_nu_zx", "Elastic constants (calibration)", "Poisson's ratio nu_zx, HCP", (_CAL_HCP,),
          lambda rs: rs[0]["nu_zx"], lambda rs: NU["nu_zx"], Tolerance("abs", 0.01),
          "affine theory; the seed quotes ~0.2", "lattice theory; seed 1.1", d=1.0),
    Check("cal_iso_fcc", "Elastic constants (calibration)", "FCC E_z / E_x (cubic symmetry)", (_CAL_FCC,),
          lambda rs: rs[0]["E_z"] / rs[0]["E_x"], lambda rs: 1.0, Tolerance("rel", 0.01),
          "cube axes along x, y, z: E_x = E_y = E_z", "lattice symmetry", d=1.0),
    Check("cal_nu_fcc", "Elastic constants (calibration)", "Poisson's ratio, FCC (cube axes)", (_CAL_FCC,),
          lambda rs: rs[0]["nu_xy"], lambda rs: affine_moduli("fcc", DEFAULTS.bonds.beam_width ** 2)["nu_xy"],
          Tolerance("abs", 0.01), "C12 / (C11 + C12), affine theory", "lattice theory", d=1.0),
    Check("porous_E", "Elastic constants (calibration)",
          "HCP with 10 % weak bonds (bonds.porosity): E_x / E_x of the intact lattice", (_CAL_POROUS, _CAL_INTACT),
          lambda rs: rs[0]["E_x"] / rs[1]["E_x"], lambda rs: 1.0 - rs[0]["weak_fraction"],
          Tolerance("range", (round(_emt_central(0.9), 3), 1.0), scaled=True),
          "between the affine bound 1 - f (f: weak fraction) and the central-force effective medium "
          "(q - 1/2)/(1/2), q = 1 - f", "Voigt bound; Feng, Thorpe & Garboczi 1985", report=True, d=1.0),
    Check("porous_nu", "Elastic constants (calibration)", "HCP with 10 % weak bonds: nu_xy - nu_xy intact",
          (_CAL_POROUS, _CAL_INTACT), lambda rs: rs[0]["nu_xy"] - rs[1]["nu_xy"], lambda rs: 0.0,
          Tolerance("abs", 0.03), "random dilution of all bond directions alike keeps nu (to first order in f)",
          "effective-medium theory (isotropic dilution)", d=1.0),
    Check("block_E", "Elastic constants (calibration)", "Finite 16 x 8 x 8 block, E along x",
          (("uniaxial_block", dict(size=[16, 8, 8], axis=0)),), lambda rs: rs[0]["E_block"], lambda rs: E,
          Tolerance("range", (0.90, 1.0), scaled=True),
          "F / A over the gauge strain; free faces have fewer bonds: softer than the bulk",
          "finite-size effect", report=True, d=1.0),
    # ---- waves
    Check("wave", "Waves", "Bar wave speed (160 d long, 6 x 6 across)", (("wave", dict(length=160, section=6)),),
          lambda rs: rs[0]["speed"], lambda rs: theory.bar_speed(E, RHO), Tolerance("rel", 0.05),
          "c0 = sqrt(E / rho) = 1037 m/s", "1-D wave equation", d=1.0),
    # ---- floating
    Check("freeboard", "Floating", "Freeboard of a free block (6 layers, d = 4 m)", (_FLOAT,),
          lambda rs: rs[0]["freeboard"], lambda rs: theory.freeboard_fraction(RHO, RHO_W) * rs[0]["H_eff"],
          Tolerance("layers", 1.0), "(1 - rho_i/rho_w) H, within one layer spacing", "Archimedes", d=4.0,
          tier="slow"),   # minutes: a column settling afloat
    Check("float_drift", "Floating", "Horizontal drift of the floating block / d", (_FLOAT,),
          lambda rs: rs[0]["horizontal_drift"] / rs[0]["d"], lambda rs: 0.0, Tolerance("below", 0.01),
          "no horizontal force on a symmetric block", "symmetry", d=4.0, tier="slow"),   # the same settling
    Check("float_rest", "Floating", "Largest speed after settling under water drag (m/s)", (_FLOAT,),
          lambda rs: rs[0]["residual_speed"], lambda rs: 0.0, Tolerance("below", 1e-3),
          "drag brings the block to rest", "seed 1.2", d=4.0, tier="slow"),
    Check("heave", "Floating", "Heave period of a free block", (_FLOAT,),
          lambda rs: rs[0]["heave_period"] if rs[0]["heave_extrema"] >= 3 else float("nan"),
          lambda rs: theory.heave_period(rs[0]["H_eff"], RHO, RHO_W, G), Tolerance("rel", 0.10),
          "2 pi sqrt(rho_i H / (rho_w g))", "hydrostatic spring rho_w g A on mass rho_i H A", d=4.0, tier="slow"),
    # ---- bending
    Check("cantilever", "Bending", "Cantilever plate strip, span/depth 9.3, 6 layers", (_CANT,),
          lambda rs: rs[0]["deflection"] if rs[0]["span_length"] / rs[0]["depth_eff"] >= 8 else float("nan"),
          lambda rs: cantilever_theory(rs[0]), Tolerance("rel", 0.10),
          "P L^3 / (3 E' I) + P L / (kappa G A), E' = E/(1-nu^2)", "Euler-Bernoulli + Timoshenko shear",
          tier="slow", d=1.0),
    Check("cantilever_w8", "Bending", "Cantilever beam 8 rows wide (free side faces)",
          (("cantilever", dict(width=8, depth=6, span=48)),), lambda rs: rs[0]["deflection"],
          lambda rs: cantilever_theory(rs[0], False), Tolerance("range", (0.9, 1.2), scaled=True),
          "as above with E' = E; free faces soften the section", "finite-size effect", tier="slow", report=True, d=1.0),
    Check("dt_half", "Bending", "Static deflection at dt/2 against dt", (_CANT4_HALF, _CANT4),
          lambda rs: rs[0]["deflection"] if abs(rs[0]["dt"] / rs[1]["dt"] - 0.5) < 1e-9 else float("nan"),
          lambda rs: rs[1]["deflection"], Tolerance("rel", 0.01),
          "a static answer does not depend on the step", "consistency of the integrator", tier="slow", d=1.0),
    Check("resolution", "Bending", "32 m x 4 m strip at d = 1, 0.7, 0.5 m: error change, finest - coarsest",
          resolution_runs(), _resolution_trend, lambda rs: 0.0, Tolerance("below", 0.0),
          "the error against beam theory shrinks as d falls (and is < 10 % at the finest)",
          "convergence to the continuum", tier="slow", d=0.5),
    # ---- strength
    Check("tension_hcp", "Strength", "Uniaxial tensile strength, HCP bulk",
          (("tension_periodic", dict(lattice="hcp", reps=[8, 4, 3], strain_rate=1e-3)),),
          lambda rs: rs[0]["peak_stress"] if rs[0]["broken_at_end"] > 0 else float("nan"),
          lambda rs: theory.lattice_failure_stress(E, EPS_C, "hcp"), Tolerance("rel", 0.10),
          "E eps_c / max_b(n.eps_hat.n): the most loaded bond reaches eps_c", "seed eq. S2; lattice geometry", d=1.0),
    Check("tension_hcp_lateral", "Strength", "Lateral stress at peak / peak stress, HCP bulk",
          (("tension_periodic", dict(lattice="hcp", reps=[8, 4, 3], strain_rate=1e-3)),),
          lambda rs: rs[0]["lateral_stress_at_peak"] / rs[0]["peak_stress"], lambda rs: 0.0, Tolerance("below", 0.01),
          "uniaxial stress: lateral stresses ~ 0", "test set-up", d=1.0),
    Check("tension_fcc", "Strength", "Uniaxial tensile strength, FCC bulk (cube axis)",
          (("tension_periodic", dict(lattice="fcc", reps=[4, 4, 4], strain_rate=1e-3)),),
          lambda rs: rs[0]["peak_stress"] if rs[0]["broken_at_end"] > 0 else float("nan"),
          lambda rs: theory.lattice_failure_stress(E, EPS_C, "fcc"), Tolerance("rel", 0.10),
          "as above ((1 - nu)/2 per bond)", "seed eq. S2; lattice geometry", d=1.0),
    Check("tension_porous", "Strength",
          "HCP with 10 % weak bonds: (strength / intact strength) / (E / intact E)",
          (_TENSION_POROUS, _TENSION_INTACT, _CAL_POROUS, _CAL_INTACT),
          lambda rs: (rs[0]["peak_stress"] / rs[1]["peak_stress"]) / (rs[2]["E_x"] / rs[3]["E_x"]),
          lambda rs: 1.0, Tolerance("below", 0.0),
          "bonds next to a weak bond carry more than the mean strain: the strength falls by more than the modulus",
          "strain concentration at defects (HiDEM's porosity weakens the ice)", report=True, d=1.0),
    Check("tension_block", "Strength", "Finite 20 x 6 x 6 block pulled by its ends", (_TENSION,),
          lambda rs: rs[0]["peak_stress"], lambda rs: E * EPS_C, Tolerance("range", (0.75, 1.02), scaled=True),
          "E eps_c (bulk); corners at the grips concentrate strain", "finite-size effect", report=True, d=1.0,
          tier="slow"),   # the pulled block at pair ratio 0.5 (its explicit damping limits the step)
    Check("no_early_break", "Strength", "Bonds broken before fracture.after_time = 0.8 s", (_EARLY,),
          lambda rs: rs[0]["broken_before_after_time"] if rs[0]["broken_at_end"] > 0 and
          (rs[0]["first_break_time"] or 0) >= 0.8 else float("nan"), lambda rs: 0, Tolerance("abs", 0),
          "none before, some after (the block is pulled past eps_c)", "seed 2.1, Table S1", d=1.0, tier="slow"),
    Check("notch", "Strength", "Notched plate: failure stress ratio per halving of d (2 -> 1 m and 1 -> 0.5 m)",
          tuple(("notched_plate", dict(d=d)) for d in NOTCH),
          lambda rs: math.sqrt(rs[0]["peak_stress"] / rs[2]["peak_stress"]), lambda rs: math.sqrt(2.0),
          Tolerance("rel", 0.15), "sigma_f ~ K_c / sqrt(a), K_c ~ sqrt(E E_b eps_c^2 d): ratio sqrt(2)",
          "LEFM, HiDEM-type lattice toughness", tier="slow", d=1.0),
    # ---- contacts
    Check("hertz", "Contacts", "Hertz force law, largest relative error", (("hertz", dict(restitution=1.0)),),
          _hertz_error, lambda rs: 0.0, Tolerance("abs", 0.01), "F = 4/3 E* sqrt(R*) delta^1.5",
          "Hertz (1882); seed 1.2", d=1.0),
    *[Check(f"restitution_{en}", "Contacts", f"Coefficient of restitution (configured {en})",
            (("collision", dict(restitution=en)),), lambda rs: rs[0]["measured_restitution"],
            lambda rs, en=en: en, Tolerance("rel", 0.02), "rebound / impact speed", "Mindlin law", d=1.0)
      for en in (0.3, 0.5, 0.9)],
    # ---- drag and buoyancy
    Check("drag", "Drag and buoyancy", "Drag decay rate in water, d = 2 m", (("drag_decay", dict(d=2.0)),),
          lambda rs: rs[0]["rate"],
          lambda rs: theory.drag_decay_rate(DEFAULTS.drag.water * 4.0, RHO * 8.0 / math.sqrt(2)),
          Tolerance("rel", 0.02), "C / m, C = 1e3 kg s^-1 m^-2 d^2, m = rho d^3 / sqrt 2", "seed 1.2", d=2.0),
    Check("buoyancy", "Drag and buoyancy", "Buoyant acceleration of a submerged particle", (("buoyancy_rise", {}),),
          lambda rs: rs[0]["acceleration"], lambda rs: theory.buoyant_acceleration(RHO, RHO_W, G),
          Tolerance("rel", 0.01), "g (rho_w / rho_i - 1)", "seed eq. S1", d=2.0),
    Check("bed_spring_rest", "Bed", "HiDEM's bed spring, critically damped (f = 1): rest penetration / (m g / k)",
          (("bed_spring", dict(damping=1.0)),), lambda rs: rs[0]["final_penetration"],
          lambda rs: rs[0]["mass"] * rs[0]["g"] / rs[0]["stiffness"], Tolerance("rel", 0.01),
          "p = m g / k (statics)", "HiDEM v2.1.1 wave2.f90 bed spring", d=2.0),
    Check("bed_spring_overshoot", "Bed", "The same: largest penetration / rest penetration (no overshoot)",
          (("bed_spring", dict(damping=1.0)),), lambda rs: rs[0]["max_penetration"] / rs[0]["final_penetration"],
          lambda rs: 1.0, Tolerance("rel", 0.01), "critical damping: p(t) = p_s (1 - (1 + omega t) e^(-omega t))",
          "damped oscillator", d=2.0),
    Check("bed_spring_period", "Bed", "Undamped bed spring (f = 0): period", (("bed_spring", dict(damping=0.0)),),
          lambda rs: rs[0]["period"], lambda rs: rs[0]["period_expected"], Tolerance("rel", 0.01),
          "T = 2 pi sqrt(m / k)", "harmonic oscillator", d=2.0),
    Check("bed_spring_drop", "Bed", "Undamped bed spring: largest penetration / (2 m g / k)",
          (("bed_spring", dict(damping=0.0)),), lambda rs: rs[0]["max_penetration"],
          lambda rs: 2 * rs[0]["mass"] * rs[0]["g"] / rs[0]["stiffness"], Tolerance("rel", 0.01),
          "released at the onset from rest: p_max = 2 m g / k", "energy conservation", d=2.0),
    Check("drag_profile", "Drag and buoyancy", "Drag profile across bed zone and waterline (error / jump)",
          (("drag_profile", dict(d=2.0, bed_z=-30.0, friction=1.0e9)),), _drag_profile_error, lambda rs: 0.0,
          Tolerance("abs", 0.05), "piecewise linear zones", "seed 1.2", d=2.0),
    # ---- energy
    Check("energy_none", "Energy", "W_gravity vs kinetic + elastic (no damping)", (("energy", dict(mode="none")),),
          lambda rs: rs[0]["kinetic"] + rs[0]["elastic"], lambda rs: rs[0]["gravity_work"], Tolerance("rel", 0.02),
          "energy conservation", "mechanics", d=1.0),
    *[Check(f"energy_{mode}", "Energy", f"W_gravity vs kinetic + elastic + dissipated ({what})",
            (("energy", dict(mode=mode)),),
            lambda rs: (rs[0]["kinetic"] + rs[0]["elastic"] + rs[0]["dissipated"])
            if rs[0]["dissipated"] > 0.1 * rs[0]["gravity_work"] else float("nan"),
            lambda rs: rs[0]["gravity_work"], Tolerance("rel", 0.02),
            "energy balance (and the damping dissipates > 10 % of W_g)", "mechanics", d=1.0)
      for mode, what in (("viscous", "viscous"), ("newton", "non-viscous"))],
    # ---- damping
    Check("shear_slip", "Damping", "Static lateral offset of a damped bond under F = ks u0 (force scheme), / u0",
          (("shear_slip", dict(scheme="force", dt_safety=0.5)),), lambda rs: rs[0]["loaded_offset"] / rs[0]["u0"],
          lambda rs: 1.0, Tolerance("rel", 1e-3),
          "u = F / ks: YADE's incremental shear spring must move with the positions",
          "consistency with the integrator", d=1.0),
    Check("shear_slip_vu", "Damping", "The same with damping.scheme = \"velocity_update\" at 0.5 x critical, / u0",
          (("shear_slip", dict(scheme="velocity_update", dt_safety=0.5)),),
          lambda rs: rs[0]["loaded_offset"] / rs[0]["u0"], lambda rs: 1.0, Tolerance("range", (1.001, 1.1)),
          "velocities damped after the positions moved: the spring slips by ~ dt C'/m per step",
          "why the default scheme is \"force\"", report=True, d=1.0),
    Check("rigid_rotation", "Damping", "Angular momentum of a freely spinning bonded block after 2 s (bond_rate)",
          (("rigid_rotation", dict(form="bond_rate")),), lambda rs: rs[0]["L_ratio"], lambda rs: 1.0,
          Tolerance("rel", 1e-6), "no external torque: L conserved; rigid motion deforms no bond",
          "Newton's laws (objective damping)", d=1.0),
    Check("rigid_rotation_rv", "Damping", "The same with damping.form = \"relative_velocity\" (seed, HiDEM)",
          (("rigid_rotation", dict(form="relative_velocity")),), lambda rs: rs[0]["L_ratio"], lambda rs: 1.0,
          Tolerance("range", (-1e-9, 0.999)), "C'(v_i - v_j) also acts on rigid rotation: L decays (to round-off "
          "within the 2 s)",
          "model difference", report=True, d=1.0),
    # ---- stability
    Check("long_stable", "Stability", "1e5 steps at 0.9 x critical with the full physics: largest speed (m/s)",
          (_LONG,), lambda rs: rs[0]["max_speed"] if rs[0]["stable"] and rs[0]["steps"] >= 100000 else float("inf"),
          lambda rs: 0.0, Tolerance("below", 1.0), "stays bounded (a block settling on its bed)",
          "stability of the explicit scheme below the critical step", tier="slow", d=2.0),
]

BY_ID = {c.id: c for c in CHECKS}
if len(BY_ID) != len(CHECKS):
    raise RuntimeError("duplicate check ids")


def runs_of(checks) -> dict:
    """The distinct experiment runs of ``checks``: key -> (experiment, params)."""
    out = {}
    for c in checks:
        for name, params in c.runs:
            out[run_key(name, params)] = (name, params)
    return out


def run_key(name: str, params: dict) -> str:
    import json

    return f"{name} {json.dumps(params, sort_keys=True)}"
