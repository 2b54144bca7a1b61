"""Closed-form results the simulator is checked against (textbook mechanics and lattice theory).

Only textbook formulas live here (no simulation): the validation tests and
``docs/validation.md`` compare YADE runs with these numbers. SI units.
"""
from __future__ import annotations

import math

import numpy as np

from .lattice import neighbour_vectors
from .physics import affine_moduli

#: HiDEM's beam width (0.7 s over 1.1225 s), the default bonds.beam_width.
BEAM_WIDTH = 0.6236


def bar_speed(young: float, density: float) -> float:
    """Bar wave speed c0 = sqrt(E / rho) (m/s)."""
    return math.sqrt(young / density)


def freeboard_fraction(rho_ice: float, rho_water: float) -> float:
    """Archimedes: the fraction of a floating block above water, 1 - rho_i / rho_w."""
    return 1.0 - rho_ice / rho_water


def heave_period(height: float, rho_ice: float, rho_water: float, g: float) -> float:
    """Free heave period of a floating block T = 2 pi sqrt(rho_i H / (rho_w g)) (s)."""
    return 2 * math.pi * math.sqrt(rho_ice * height / (rho_water * g))


def buoyant_acceleration(rho_ice: float, rho_water: float, g: float) -> float:
    """Upward acceleration of a free submerged particle, g (rho_w / rho_i - 1) (m/s^2)."""
    return g * (rho_water / rho_ice - 1.0)


def drag_decay_rate(coefficient: float, mass: float) -> float:
    """v(t) = v0 exp(-C t / m): the decay rate C / m (1/s)."""
    return coefficient / mass


def cantilever_tip_deflection(load: float, span: float, width: float, n_layers: int, layer: float,
                              young: float, shear_modulus: float, plane_strain_nu: float | None = None) -> float:
    """Tip deflection of a cantilever under a tip load, Euler-Bernoulli + Timoshenko shear (m).

    delta = P L^3 / (3 E' I) + P L / (kappa G A), kappa = 5/6. The section is
    n discrete particle layers of spacing h: I = W h^3 n (n^2 - 1) / 12 (the
    second moment of n equal layers about their centre), A = W n h. With
    ``plane_strain_nu`` the modulus is E' = E / (1 - nu^2) (a wide plate strip).
    """
    E = young / (1 - plane_strain_nu ** 2) if plane_strain_nu is not None else young
    I = width * layer ** 3 * n_layers * (n_layers ** 2 - 1) / 12.0
    A = width * n_layers * layer
    return load * span ** 3 / (3 * E * I) + load * span / (5.0 / 6.0 * shear_modulus * A)


def lattice_shear_modulus_xz(lattice: str = "hcp", beam_width: float = BEAM_WIDTH) -> float:
    """G_xz of the bonded lattice in units of E_x (affine theory): C55 / E_x."""
    from .physics import affine_stiffness

    C = affine_stiffness(lattice, 1.0, beam_width ** 2, 1.0)
    S = np.linalg.inv(C)
    return float((1 / S[4, 4]) / (1 / S[0, 0]))


def lattice_failure_stress(young: float, eps_c: float, lattice: str, beam_width: float = BEAM_WIDTH) -> float:
    """Uniaxial tensile strength along x of a perfect bonded lattice (Pa).

    Under uniaxial stress sigma the affine strain is sigma/E diag(1, -nu_xy,
    -nu_xz); a bond along unit vector n stretches by n.eps.n, so the first bond
    reaches eps_c at sigma_f = E eps_c / max_b (n_x^2 - nu_xy n_y^2 - nu_xz n_z^2)
    (seed eq. S2 without rotations). HCP with rows along x: E eps_c; FCC with
    cube axes: E eps_c / ((1 - nu)/2) ~ 2.4 E eps_c.
    """
    m = affine_moduli(lattice, beam_width ** 2)
    worst = max(float(np.max(nb[:, 0] ** 2 - m["nu_xy"] * nb[:, 1] ** 2 - m["nu_xz"] * nb[:, 2] ** 2))
                for nb in neighbour_vectors(lattice))
    return young * eps_c / worst


def edge_crack_factor(a_over_w: float) -> float:
    """Geometry factor Y of a single edge crack in a plate in tension, K = Y sigma sqrt(pi a).

    Tada's fit Y = 1.12 - 0.231 r + 10.55 r^2 - 21.72 r^3 + 30.39 r^4, r = a/W <= 0.6.
    """
    r = a_over_w
    return 1.12 - 0.231 * r + 10.55 * r ** 2 - 21.72 * r ** 3 + 30.39 * r ** 4


def hidem_toughness(beam_modulus: float, eps_c: float, diameter: float, young: float) -> float:
    """Fracture toughness K_c = sqrt(E G_c) with G_c ~ 0.76 E_b eps_c^2 s (one broken beam of
    energy 1/2 kn (eps_c L)^2 per area ~ s^2 of crack; LEFM, Astrom et al. 2013).

    Grows as sqrt(particle size) at fixed eps_c.
    """
    return math.sqrt(young * 0.76 * beam_modulus * eps_c ** 2 * diameter)


def overhang_root_stress(length: float, thickness: float, rho: float, g: float) -> float:
    """Largest bending stress (Pa) at the root of an overhang: a cantilever of length L (m) and thickness h (m)
    under its own weight rho g h per unit area of plan (Euler-Bernoulli).

    The root moment per unit width is exact from statics, M = rho g h L^2 / 2; the linear stress profile gives
    sigma = 6 M / h^2 = 3 rho g L^2 / h at the top (tension) and bottom (compression) faces. For a deep
    overhang (L / h of order 1) the profile is not linear and this is an estimate.
    """
    return 3.0 * rho * g * length ** 2 / thickness


def critical_overhang(strength: float, thickness: float, rho: float, g: float) -> float:
    """Longest self-supporting overhang sqrt(sigma_c h / (3 rho g)) (m): the root stress
    :func:`overhang_root_stress` equal to sigma_c."""
    return math.sqrt(strength * thickness / (3 * rho * g))
