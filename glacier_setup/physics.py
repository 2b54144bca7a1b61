"""The model's physics as plain numpy: beams, calibration, drag, buoyancy, breakage.

Everything here is independent of YADE so that it can be unit-tested in
milliseconds; ``yade_scripts`` turns these numbers into YADE objects.
SI units throughout. Sources: seed = van Dongen et al. (2020) supplement
(eqs. S1-S3, Table S1); HiDEM = the public Fortran code v2.1.1 (github joeatodd/HiDEM).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .lattice import CELL_VOLUME_FACTOR, LAYER_SPACING, X_PERIOD, neighbour_vectors

# --------------------------------------------------------------------------
# Calibration of the beam stiffness (the one number the simulator cannot guess)
# --------------------------------------------------------------------------
#: Ratio between the lattice's Young's modulus along x measured in YADE and
#: the affine (Cauchy-Born) estimate computed by :func:`affine_moduli`, per
#: lattice. Measured on 2026-12-14 by
#: ``python -m yade_scripts.validation.experiments calibration`` (periodic cell of 288
#: hcp / 256 fcc particles, d = 1 m and 4 m, beam_width 0.6236, strain 2e-5,
#: relaxed to an unbalanced force < 1e-9): E_x = 0.995266 x affine for hcp (its
#: two-site basis relaxes internally), 1.0000167 x affine for fcc (a Bravais
#: lattice: affine is exact). Independent of d and of the cell size (640
#: particles gave the same 7 digits). The test
#: ``tests/test_validation.py::test_calibrated_young_modulus`` fails if the
#: measured modulus drifts more than 2 % from ``ice.young``.
MEASURED_CORRECTION = {"hcp": 0.995266, "fcc": 1.0000167}


@dataclass(frozen=True)
class BeamStiffness:
    """Stiffness of one Euler-Bernoulli beam bond between touching spheres.

    Attributes (SI): ``kn`` axial (N/m), ``ks`` transverse (N/m), ``kr``
    bending (N m/rad), ``ktw`` torsion (N m/rad), ``length`` L = d (m),
    ``beam_modulus`` E_b (Pa) of the beam material.
    """

    kn: float
    ks: float
    kr: float
    ktw: float
    length: float
    beam_modulus: float

    @property
    def shear_ratio(self) -> float:
        """ks / kn = 12 I / (A L^2) (1)."""
        return self.ks / self.kn


def beam_stiffness(young: float, diameter: float, beam_width: float, lattice: str,
                   modulus_of: str = "lattice") -> BeamStiffness:
    """Beam bond stiffness calibrated so that the lattice has modulus ``young``.

    With ``modulus_of = "beam"`` ``young`` is the beams' own modulus E_b
    instead (HiDEM v2.1.1, kmat.f: the beam material gets "Youngs Modulus");
    the lattice is then softer, E_x = c E_b W^2/L^2 (0.70 E_b for HiDEM's
    FCC and section).

    The beam has length L = d and a square section of side W = beam_width * d
    (HiDEM: W = 0.7 s, L = 1.1225 s, i.e. beam_width = 0.6236). Euler-Bernoulli
    12-DOF frame element (HiDEM v2.1.1, kmat.f; W = 0.7 SCL, L = 1.1225 SCL)::

        kn  = E_b A / L,  A = W^2
        ks  = 12 E_b I / L^3 = kn (W/L)^2,  I = W^4 / 12
        kr  = E_b I / L          (YADE's bending spring; with the shear spring it
                                  reproduces 4EI/L and 2EI/L end moments)
        ktw = G J / L,  G = E_b / 2,  J = W^4 / 6   (HiDEM's torsion)

    E_b follows from the calibration: the lattice modulus along x is
    E_x = c(lattice, ks/kn) kn / d, with c the affine coefficient times
    :data:`MEASURED_CORRECTION`, so kn = young d / c.

    Parameters
    ----------
    young : float
        Lattice Young's modulus E (Pa), ``ice.young`` (or E_b, see ``modulus_of``).
    diameter : float
        Particle diameter d (m).
    beam_width : float
        W / L (1).
    lattice : {"hcp", "fcc"}
    """
    L = diameter
    shear_ratio = beam_width ** 2
    W = beam_width * L
    A = W * W
    if modulus_of == "beam":
        Eb = young
        kn = Eb * A / L
    elif modulus_of == "lattice":
        coef = lattice_modulus_coefficient(lattice, shear_ratio)
        kn = young * diameter / coef
        Eb = kn * L / A
    else:
        raise ValueError(f"modulus_of must be 'lattice' or 'beam', got {modulus_of!r}")
    I = W ** 4 / 12.0
    J = W ** 4 / 6.0
    ks = 12.0 * Eb * I / L ** 3
    kr = Eb * I / L
    ktw = 0.5 * Eb * J / L
    return BeamStiffness(kn=kn, ks=ks, kr=kr, ktw=ktw, length=L, beam_modulus=Eb)


def affine_stiffness(lattice: str, kn: float, ks: float, diameter: float) -> np.ndarray:
    """Affine (Cauchy-Born) 6x6 Voigt stiffness of a bonded close-packed lattice (Pa).

    For bonds of length d along unit vectors n with normal and shear springs,
    the energy density under a uniform strain eps is
    W = 1/(2V) sum_b [ks |d eps n|^2 + (kn - ks)(d n.eps.n)^2], summing each
    bond once per particle and V = d^3/sqrt(2) the cell volume, hence
    C_ijkl = d^2/V sum_b [(kn-ks) n_i n_j n_k n_l + ks sym(delta_ik n_j n_l)]
    (affine, Cauchy-Born elasticity of a bonded lattice). Rotations play no part in a uniform strain.
    """
    V = CELL_VOLUME_FACTOR * diameter ** 3
    C4 = np.zeros((3, 3, 3, 3))
    vecs = neighbour_vectors(lattice)
    # average over the sublattices (HCP has two with mirrored neighbour sets); half of each shell
    for nb in vecs:
        for n in nb:
            C4 += 0.5 / len(vecs) * ((kn - ks) * np.einsum("i,j,k,l->ijkl", n, n, n, n)
                                     + ks * np.einsum("ik,j,l->ijkl", np.eye(3), n, n))
    C4 = 0.5 * (C4 + C4.transpose(1, 0, 2, 3))
    C4 = 0.5 * (C4 + C4.transpose(0, 1, 3, 2))
    C4 *= diameter ** 2 / V
    voigt = [(0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1)]
    C = np.empty((6, 6))
    for a, (i, j) in enumerate(voigt):
        for b, (k, l) in enumerate(voigt):
            C[a, b] = C4[i, j, k, l]
    return C


def moduli_from_normal_block(C3: np.ndarray) -> dict:
    """Uniaxial-stress moduli from the 3x3 normal block of a stiffness matrix.

    S = inv(C3); E_i = 1/S_ii; nu_ij = -S_ij/S_ii (lateral strain j under
    stress along i). Valid for orthotropic media whose normal and shear parts
    decouple (HCP with layers in xy; FCC with cube axes along x, y, z).
    """
    S = np.linalg.inv(np.asarray(C3, dtype=float))
    return dict(E_x=1 / S[0, 0], E_y=1 / S[1, 1], E_z=1 / S[2, 2],
                nu_xy=-S[0, 1] / S[0, 0], nu_xz=-S[0, 2] / S[0, 0], nu_zx=-S[2, 0] / S[2, 2])


def affine_moduli(lattice: str, shear_ratio: float) -> dict:
    """Affine uniaxial moduli in units of kn/d and Poisson's ratios (1)."""
    C = affine_stiffness(lattice, 1.0, shear_ratio, 1.0)
    return moduli_from_normal_block(C[:3, :3])


def lattice_modulus_coefficient(lattice: str, shear_ratio: float) -> float:
    """c = E_x / (kn / d) of the lattice: affine estimate x measured correction."""
    if lattice not in MEASURED_CORRECTION:
        raise ValueError(f"unknown lattice {lattice!r}")
    return affine_moduli(lattice, shear_ratio)["E_x"] * MEASURED_CORRECTION[lattice]


# --------------------------------------------------------------------------
# Particles
# --------------------------------------------------------------------------

def particle_mass(density: float, diameter: float) -> float:
    """m = rho V_cell = rho d^3 / sqrt(2) (kg): bulk density times the cell volume.

    Never from the sphere volume alone (the solid fraction is 0.7405): the
    the seed's rho is the density of the material (mass per cell volume): with the sphere volume the ice
    would be denser than water and sink.
    """
    return density * CELL_VOLUME_FACTOR * diameter ** 3


def sphere_inertia(mass: float, diameter: float) -> float:
    """I = 2/5 m R^2 (kg m^2), the moment of inertia YADE gives a sphere."""
    return 0.4 * mass * (diameter / 2) ** 2


def critical_time_step(stiff: BeamStiffness, mass: float, diameter: float, lattice: str) -> float:
    """Critical time step of a bulk particle (s), YADE's convention plus the moment springs.

    GlobalStiffnessTimeStepper (YADE) takes dt_c = sqrt(2) min(sqrt(m/K_t), sqrt(I/K_r))
    with the diagonal stiffness of one particle summed over its contacts:
    K_t,i = sum_b [kn n_i^2 + ks (1 - n_i^2)] and K_r,i = sum_b ks R^2 (1 - n_i^2).
    YADE's own stepper leaves out the bending and torsion springs of the
    cohesive moment law; here they are added,
    K_r,i = sum_b [(ks R^2 + kr)(1 - n_i^2) + ktw n_i^2], against I = 2/5 m R^2.
    The bulk particle (12 bonds) has the largest stiffness, so this is the
    minimum over the lattice. The seed's rule of thumb (section 1.3) gives
    ~1e-4 s for 1 m radius, a few times below this value.
    """
    R = diameter / 2
    inertia = sphere_inertia(mass, diameter)
    best = math.inf
    for nb in neighbour_vectors(lattice):
        n2 = nb ** 2
        kt = (stiff.kn * n2 + stiff.ks * (1 - n2)).sum(axis=0)
        kr = ((stiff.kr + stiff.ks * R * R) * (1 - n2) + stiff.ktw * n2).sum(axis=0)
        best = min(best, float(np.sqrt(mass / kt.max())), float(np.sqrt(inertia / kr.max())))
    return math.sqrt(2.0) * best


def spring_critical_time_step(mass: float, stiffness: float, damping_factor: float = 0.0) -> float:
    """Critical step (s) of the leapfrog/central-difference scheme for a mass on a linear spring and dashpot.

    dt_c = (2 / omega) (sqrt(1 + f^2) - f), omega = sqrt(k / m), f the damping
    factor (1 = critical; Belytschko, Liu & Moran, Nonlinear Finite Elements,
    section 6.3, the stable step with viscous damping). For f = 0 it is 2 / omega.
    Used for HiDEM's bed spring (bed.contact = "spring").
    """
    omega = math.sqrt(stiffness / mass)
    return 2.0 / omega * (math.sqrt(1.0 + damping_factor ** 2) - damping_factor)


def drag_time_step_limit(mass: float, max_coefficient: float) -> float:
    """Largest step (s) for explicit linear drag: C dt / m <= 1 (no overshoot, stable)."""
    return math.inf if max_coefficient <= 0 else mass / max_coefficient


#: Largest product of the pair-damping interval k (steps) and the step ratio s = dt / dt_critical that
#: "auto" chooses. The damping samples the fastest lattice mode (period about pi / s steps) every k steps;
#: below the Nyquist limit k s < pi / 2 it damps it, above it pumps it: on the benchmark block broken bonds
#: converge for k s <= 1.5 and fragment spuriously from k s = 1.8 (docs/performance.md, "Why fracture
#: needs the step it needs"). 1.25 keeps a margin of 20 % below pi / 2.
DAMPING_AUTO_KS = 1.25


def damping_interval_auto(dt_ratio: float) -> int:
    """Pair-damping interval (steps) for a step dt = dt_ratio x critical: floor(1.25 / dt_ratio), at least 1."""
    return max(1, int(math.floor(DAMPING_AUTO_KS / dt_ratio + 1e-9)))


def check_interval_auto(dt_ratio: float) -> int:
    """Breakage-check interval (steps) for dt = dt_ratio x critical: floor(1 / dt_ratio), at least 1.

    About one check per critical step of simulated time, the time a bond needs
    to go from rest to its peak load in the fastest lattice mode; at
    0.1 x critical that is the 10 steps whose median overload stays within
    3 eps_c on the demo (docs/performance.md).
    """
    return max(1, int(math.floor(1.0 / dt_ratio + 1e-9)))


def pair_damping_coefficient(ratio: float, kn: float, mass: float) -> float:
    """C' = 2 ratio sqrt(kn m / 2) (kg/s): a fraction of a bonded pair's critical damping.

    A pair of masses m joined by a spring kn has reduced mass m/2 and critical
    damping 2 sqrt(kn m/2). HiDEM uses C' = 1e4 s^3 (s in m), i.e. a ratio of
    about 0.011 s (0.03-0.05 at the seed's 2.5-4 m particles).
    """
    return 2.0 * ratio * math.sqrt(kn * mass / 2.0)


def pair_rotational_damping(ratio: float, kr: float, inertia: float) -> float:
    """C'_rot = 2 ratio sqrt(kr I / 2) (N m s/rad), the rotational counterpart."""
    return 2.0 * ratio * math.sqrt(kr * inertia / 2.0)


def rotational_pair_damping_of(setting, ratio: float, kr: float, inertia: float) -> float:
    """C'_rot (N m s/rad) of ``damping.pair_rotational``: ``"auto"`` derives it from the translational ratio
    (:func:`pair_rotational_damping`), a number is C'_rot itself (HiDEM: Rotational Damping x Scale^3)."""
    return pair_rotational_damping(ratio, kr, inertia) if setting == "auto" else float(setting)


# --------------------------------------------------------------------------
# Hertz contact
# --------------------------------------------------------------------------

def hertz_force(delta, young: float, poisson: float, radius1: float, radius2: float = math.inf,
                young2: float | None = None, poisson2: float | None = None):
    """Hertz normal force F = 4/3 E* sqrt(R*) delta^1.5 (N).

    1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2, 1/R* = 1/R1 + 1/R2 (R2 = inf: a
    plane). This is the law of YADE's Ip2_FrictMat_FrictMat_MindlinPhys.
    """
    E2 = young if young2 is None else young2
    n2 = poisson if poisson2 is None else poisson2
    Es = 1.0 / ((1 - poisson ** 2) / young + (1 - n2 ** 2) / E2)
    Rs = 1.0 / (1.0 / radius1 + (0.0 if math.isinf(radius2) else 1.0 / radius2))
    d = np.maximum(np.asarray(delta, dtype=float), 0.0)
    return 4.0 / 3.0 * Es * np.sqrt(Rs) * d ** 1.5


# --------------------------------------------------------------------------
# Gravity, buoyancy and drag (seed eq. S1, section 1.2)
# --------------------------------------------------------------------------

def submerged_fraction(z, sea_level: float, layer_spacing: float, profile: str = "layer"):
    """Fraction of a particle's cell below sea level (1).

    ``profile = "layer"``: each particle stands for a horizontal slab of height
    h (the layer spacing) centred on it; the fraction is
    clip((sea - (z - h/2)) / h, 0, 1). This linear smoothing over one layer
    makes the summed buoyancy of a column exactly proportional to its
    submerged depth. ``"step"``: HiDEM v2.1.1's (wave2.f90), 1 where the centre
    is below sea level (z < sea), else 0.
    """
    z = np.asarray(z, dtype=float)
    if profile == "step":
        return (z < sea_level).astype(float)
    return np.clip((sea_level - (z - 0.5 * layer_spacing)) / layer_spacing, 0.0, 1.0)


def buoyancy_force(fraction, mass: float, g: float, rho_ice: float, rho_water: float):
    """Upward buoyancy F_b = f m g rho_w / rho_i (N) added to gravity -m g.

    Fully submerged (f = 1) the net vertical force is (rho_w - rho_i) g V with
    V = m / rho_i, the cell volume: seed eq. S1, F_b = (rho_i - rho_w) g V.
    """
    return np.asarray(fraction) * mass * g * rho_water / rho_ice


@dataclass(frozen=True)
class DragProfile:
    """Position-zoned linear drag C (kg/s) on absolute velocity (seed section 1.2).

    Coefficients per particle are the per-m^2 values times d^2. Zones: air
    above sea level, water below, a linear transition of ``waterline_width``
    centred on sea level; within ``bed_zone`` of the bed (vertical distance
    of the centre) the bed value friction_scale * friction(x, y) * d^2, then a
    linear transition over ``bed_transition`` to the air/water value.
    Lengths in m (already multiplied by d).
    """

    air: float
    water: float
    sea_level: float
    waterline_width: float
    bed_zone: float
    bed_transition: float
    water_enabled: bool = True
    has_bed: bool = True

    def fractions(self, z, bed_z):
        """(s_w, s_b): water fraction of the ambient value and bed weight (1)."""
        z = np.asarray(z, dtype=float)
        if self.water_enabled:
            s_w = np.clip((self.sea_level + 0.5 * self.waterline_width - z) / self.waterline_width, 0.0, 1.0)
        else:
            s_w = np.zeros_like(z)
        if self.has_bed:
            dist = z - np.asarray(bed_z, dtype=float)
            s_b = np.clip((self.bed_zone + self.bed_transition - dist) / self.bed_transition, 0.0, 1.0)
        else:
            s_b = np.zeros_like(z)
        return s_w, s_b

    def coefficient(self, z, bed_z, bed_coefficient):
        """Exact C = C_amb + s_b (C_bed - C_amb), C_amb = C_air + s_w (C_water - C_air)."""
        s_w, s_b = self.fractions(z, bed_z)
        amb = self.air + s_w * (self.water - self.air)
        return amb + s_b * (np.asarray(bed_coefficient, dtype=float) - amb)

    def quantized(self, z, bed_z, bed_coefficient, levels: int):
        """C with s_w, s_b rounded to multiples of 1/levels and C_bed to a log ladder.

        Rounding the two weights costs at most 1/(2 levels) of the local jump
        each; the bed value is rounded to the ladder (1 + 1/levels)^k (relative
        error <= 1/(2 levels)). With the default 20 levels the error is <= 2.5 %
        of the jump (the validation allows 5 %).
        """
        s_w, s_b = self.fractions(z, bed_z)
        s_w = np.rint(s_w * levels) / levels
        s_b = np.rint(s_b * levels) / levels
        cb = np.asarray(bed_coefficient, dtype=float)
        ratio = 1.0 + 1.0 / levels
        with np.errstate(divide="ignore"):
            k = np.rint(np.log(np.maximum(cb, 1e-300)) / math.log(ratio))
        cbq = np.where(cb > 0, ratio ** k, 0.0)
        amb = self.air + s_w * (self.water - self.air)
        return amb + s_b * (cbq - amb)


# --------------------------------------------------------------------------
# Breakage (seed eq. S2)
# --------------------------------------------------------------------------

def bond_vectors(pos: np.ndarray, pairs: np.ndarray, box=None) -> np.ndarray:
    """x_j - x_i of every bond (m); with an orthogonal periodic ``box`` (3,), the nearest image."""
    d = pos[pairs[:, 1]] - pos[pairs[:, 0]]
    if box is not None:
        box = np.asarray(box, dtype=float)
        d -= np.round(d / box) * box
    return d


def bond_strain(pos: np.ndarray, pairs: np.ndarray, length0: np.ndarray, box=None) -> np.ndarray:
    """Axial strain eps = (|x_j - x_i| - L0) / L0 of every bond (1), positive in tension."""
    d = bond_vectors(pos, pairs, box)
    return np.sqrt(np.einsum("ij,ij->i", d, d)) / length0 - 1.0


def quat_conj_mul(qa: np.ndarray, qb: np.ndarray) -> np.ndarray:
    """conj(qa) * qb for arrays of unit quaternions (w, x, y, z)."""
    wa, va = qa[:, 0], -qa[:, 1:]
    wb, vb = qb[:, 0], qb[:, 1:]
    w = wa * wb - np.einsum("ij,ij->i", va, vb)
    v = wa[:, None] * vb + wb[:, None] * va + np.cross(va, vb)
    return np.column_stack([w, v])


def rotation_vectors(q: np.ndarray) -> np.ndarray:
    """Rotation vectors theta = angle * axis (rad) of unit quaternions (w, x, y, z)."""
    w = np.clip(q[:, 0], -1.0, 1.0)
    v = q[:, 1:]
    s = np.sqrt(np.einsum("ij,ij->i", v, v))
    sign = np.where(w < 0, -1.0, 1.0)
    angle = 2.0 * np.arctan2(s, np.abs(w))
    with np.errstate(invalid="ignore", divide="ignore"):
        factor = np.where(s > 1e-12, angle / np.maximum(s, 1e-300), 2.0) * sign
    return v * factor[:, None]


def rotation_angles(q: np.ndarray) -> np.ndarray:
    """Rotation angle (rad, in [0, pi]) of each unit quaternion (w, x, y, z): 2 atan2(|v|, |w|)."""
    v = q[:, 1:]
    return 2.0 * np.arctan2(np.sqrt(np.einsum("ij,ij->i", v, v)), np.abs(q[:, 0]))


def relative_rotation(q: np.ndarray, pairs: np.ndarray, measure: str = "angle") -> np.ndarray:
    """|theta_i - theta_j| of every bond (rad), rotations since bonding.

    ``angle``: angle of the relative rotation conj(q_i) q_j (frame-invariant;
    equals |theta_i - theta_j| for small rotations). ``max_component``: the
    largest component of the difference of the two rotation vectors in the
    global frame (HiDEM develop-anna's MAXV). Particles start unrotated.
    """
    qi = q[pairs[:, 0]]
    qj = q[pairs[:, 1]]
    if measure == "angle":
        rel = quat_conj_mul(qi, qj)
        s = np.sqrt(np.einsum("ij,ij->i", rel[:, 1:], rel[:, 1:]))
        return 2.0 * np.arctan2(s, np.abs(rel[:, 0]))
    if measure == "max_component":
        return np.max(np.abs(rotation_vectors(qi) - rotation_vectors(qj)), axis=1)
    raise ValueError(f"unknown rotation measure {measure!r}")


#: what broke a bond, by code (the run's bond ledger and run.h5 ``/bonds/broken_cause``):
#: 0 intact; 1 "rule": the breakage rule eps + w rot >= eps_c (seed eq. S2, or HiDEM's length form);
#: 2 "tension": YADE's tension limit (normalAdhesion; with the Python engines the rule's pure-tension part);
#: 3 "shear": YADE's shear cohesion limit (shearAdhesion; the pair stays a frictional contact);
#: 4 "cut": removed before the run (a validation specimen's notch);
#: 5 "unrecorded": broken before causes were recorded (a run resumed from an older checkpoint), or erased by
#: YADE without a record
BREAK_CAUSES = ("intact", "rule", "tension", "shear", "cut", "unrecorded")


def cause_code(name: str) -> int:
    """The code of a break cause named as in :data:`BREAK_CAUSES`."""
    if name not in BREAK_CAUSES[1:]:
        raise ValueError(f"unknown break cause {name!r}; allowed: {', '.join(BREAK_CAUSES[1:])}")
    return BREAK_CAUSES.index(name)


def cause_counts(codes: np.ndarray) -> dict:
    """{cause name: number of bonds} of an array of :data:`BREAK_CAUSES` codes, intact bonds and causes with no
    bond left out (``{"rule": 3, "tension": 1}``)."""
    n = np.bincount(np.asarray(codes, dtype=np.int64), minlength=len(BREAK_CAUSES))
    return {name: int(n[k]) for k, name in enumerate(BREAK_CAUSES) if k and n[k]}


def breakage_load(strain: np.ndarray, rotation: np.ndarray, bending_weight) -> np.ndarray:
    """HiDEM's bond load eps + w |theta_i - theta_j| (1), seed eq. S2 (w a number or one per bond)."""
    return strain + bending_weight * rotation


def bending_weights(rule: str, bending_weight: float, length0: np.ndarray):
    """Weight of the rotation term per bond, in strain per radian.

    ``seed`` (eq. S2: eps + w |dtheta| >= eps_c): None, meaning w for every
    bond. ``hidem_v2`` (HiDEM v2.1.1, wave2.f90: (DL - L) + 0.05 MAXV >
    SCL x MaxLoad, lengths in metres, rotations in radians): dividing by the
    bond length L gives eps + (w x 1 m / L) MAXV >= eps_c, so the weight is
    w / L (L in m): 0.05 / 11.2 m = 0.0045 at Scale 10 m, 0.022 at Scale 2 m.
    """
    if rule == "seed":
        return None
    if rule == "hidem_v2":
        return bending_weight * 1.0 / np.asarray(length0, dtype=float)
    raise ValueError(f"unknown fracture.rule {rule!r}")


def layer_spacing(lattice: str, diameter: float) -> float:
    """Vertical distance between particle layers (m): sqrt(2/3) d (hcp), d/sqrt(2) (fcc)."""
    return LAYER_SPACING[lattice] * diameter


# --------------------------------------------------------------------------
# HiDEM v2.1.1's bed spring (wave2.f90, the bed block of the particle loop)
# --------------------------------------------------------------------------

def bed_normal(x: np.ndarray, y: np.ndarray, bed: np.ndarray | None, xq, yq) -> np.ndarray:
    """(k, 3) upward unit normals of the bilinear bed at (xq, yq).

    HiDEM v2.1.1 (utils.f90, BIPINTN; wave2.f90 l.825-831): on the raster cell
    holding the point, with B the bilinear interpolant of the four nodes,
    n = (-dB/dx, -dB/dy, 1) / sqrt(1 + |grad B|^2); outside the raster (HiDEM:
    ``InDomain`` false) n = (0, 0, 1). ``bed = None`` is a flat bed: (0, 0, 1).
    The cell and the weights are those of :func:`glacier_setup.gridio.bilinear`.
    """
    xq = np.atleast_1d(np.asarray(xq, dtype=float))
    yq = np.atleast_1d(np.asarray(yq, dtype=float))
    out = np.zeros((len(xq), 3))
    out[:, 2] = 1.0
    if bed is None:
        return out
    nx, ny = len(x), len(y)
    dx, dy = x[1] - x[0], y[1] - y[0]
    fx = (xq - x[0]) / dx
    fy = (yq - y[0]) / dy
    inside = (fx >= 0) & (fy >= 0) & (fx <= nx - 1.0) & (fy <= ny - 1.0)
    i = np.minimum(np.clip(fx, 0, nx - 1).astype(np.int64), nx - 2)
    j = np.minimum(np.clip(fy, 0, ny - 1).astype(np.int64), ny - 2)
    tx, ty = fx - i, fy - j
    v00, v01 = bed[j, i], bed[j, i + 1]
    v10, v11 = bed[j + 1, i], bed[j + 1, i + 1]
    gx = ((v01 - v00) * (1 - ty) + (v11 - v10) * ty) / dx
    gy = ((v10 - v00) * (1 - tx) + (v11 - v01) * tx) / dy
    norm = np.sqrt(gx * gx + gy * gy + 1.0)
    n = np.column_stack([-gx / norm, -gy / norm, 1.0 / norm])
    out[inside] = n[inside]
    return out


def bed_spring_top(zb, normal, rest: float, direction: str, onset: str) -> np.ndarray:
    """m, the centre height below which the bed spring acts.

    HiDEM v2.1.1 (wave2.f90 l.838) tests ``Z < ZB + (SCL/2)/DIZ`` in both of
    its modes: z_b + a / n_z with the rest distance a (``Scale/2``) and n_z the
    normal's vertical component (``onset = "hidem_v2"``). ``"force_zero"``
    starts the spring where its force is zero: z_b + a along z, z_b + a / n_z
    along the normal (where both conventions agree).
    """
    zb = np.asarray(zb, dtype=float)
    nz = np.asarray(normal, dtype=float)[:, 2]
    if direction == "normal" or onset == "hidem_v2":
        return zb + rest / nz
    return zb + rest


def bed_spring_force(pos, vel, zb, normal, rest: float, stiffness: float, damping, direction: str, onset: str):
    """HiDEM v2.1.1's bed force on centres at ``pos`` (k, 3) m with velocities ``vel`` (k, 3) m/s.

    ``zb`` (k,) m: the bed height under each centre (bilinear, HiDEM's BIPINT);
    ``normal`` (k, 3): its upward unit normal (:func:`bed_normal`); ``rest`` m:
    the rest distance a (HiDEM: Scale/2); ``stiffness`` k N/m (``Bed Stiffness
    Constant``); ``damping`` c kg/s, scalar or (k,) (HiDEM: 2 f sqrt(m k),
    ``Bed Damping Factor`` f). Below :func:`bed_spring_top`:

    * ``direction = "z"`` (``Bed Z Only = T``, wave2.f90 l.849-853):
      F = (0, 0, k (z_b + a - z) - c v_z);
    * ``direction = "normal"`` (``Bed Z Only = F``, l.855-867):
      F = n (k (z_b + a/n_z - z) n_z - c n.v), the overlap being a minus the
      centre's distance from the bed's tangent plane along n.

    With ``direction = "z"`` and ``onset = "hidem_v2"`` a centre between
    z_b + a and z_b + a / n_z (a band of a (1/n_z - 1): 0.005 m on a 5 %
    slope at Scale 8, 0.08 m on 20 %) is pulled down, as in HiDEM.
    Returns (F (k, 3) N, on (k,) bool, power (k,) W: the dashpot's c v_n^2).
    HiDEM's velocity is the backward difference (u^n - u^(n-1))/dt, which is the
    half-step velocity the force sees here.
    """
    pos = np.asarray(pos, dtype=float).reshape(-1, 3)
    vel = np.asarray(vel, dtype=float).reshape(-1, 3)
    zb = np.asarray(zb, dtype=float)
    normal = np.asarray(normal, dtype=float).reshape(-1, 3)
    c = np.broadcast_to(np.asarray(damping, dtype=float), zb.shape)
    on = pos[:, 2] < bed_spring_top(zb, normal, rest, direction, onset)
    F = np.zeros_like(pos)
    if direction == "z":
        fz = stiffness * (zb + rest - pos[:, 2]) - c * vel[:, 2]
        F[:, 2] = np.where(on, fz, 0.0)
        power = np.where(on, c * vel[:, 2] ** 2, 0.0)
    elif direction == "normal":
        nz = normal[:, 2]
        vn = np.einsum("ij,ij->i", normal, vel)
        f = stiffness * ((zb + rest / nz - pos[:, 2]) * nz) - c * vn
        F = np.where(on[:, None], normal * f[:, None], 0.0)
        power = np.where(on, c * vn * vn, 0.0)
    else:
        raise ValueError(f"unknown bed spring direction {direction!r}")
    return F, on, power


def bed_spring_lowering(pos, zb, normal, rest: float, direction: str, onset: str) -> np.ndarray:
    """m, per centre: how far to lower the bed under it (negative: raise) so that its spring exerts no force.

    The quiet start (``bed.spring_start = "quiet"``): every centre that starts
    below :func:`bed_spring_top` gets the bed under it moved to where its
    spring's force is zero at the placed position, lambda = z_b + a - z along z
    (``direction = "z"``) or z_b + a / n_z - z along the normal; the others
    keep their bed (lambda = 0). A centre of HiDEM's attraction band
    (``onset = "hidem_v2"`` along z) gets a negative lambda: the bed rises to it.
    """
    pos = np.asarray(pos, dtype=float).reshape(-1, 3)
    zb = np.asarray(zb, dtype=float)
    normal = np.asarray(normal, dtype=float).reshape(-1, 3)
    on = pos[:, 2] < bed_spring_top(zb, normal, rest, direction, onset)
    zero = zb + rest - pos[:, 2] if direction == "z" else zb + rest / normal[:, 2] - pos[:, 2]
    return np.where(on, zero, 0.0)


# --------------------------------------------------------------------------
# The absorbing upstream boundary
# --------------------------------------------------------------------------

def lattice_impedance(lattice: str, kn: float, ks: float, diameter: float, density: float) -> np.ndarray:
    """Plane-wave impedances of the bonded lattice for waves travelling along x (Pa s/m): (Z_xx, Z_xy, Z_xz).

    Z = rho c = sqrt(rho C) with C the lattice's modulus of that wave: C_11 for
    the P wave (motion along x), C_66 and C_55 for the S waves polarised along y
    and z (Voigt, :func:`affine_stiffness` times :data:`MEASURED_CORRECTION`,
    the measured E_x of the calibration). rho is the bulk density (the
    particles' mass per cell volume, :func:`particle_mass`). For long waves the
    rotations of the particles play no part (a uniform strain).
    """
    C = affine_stiffness(lattice, kn, ks, diameter) * MEASURED_CORRECTION[lattice]
    return np.sqrt(density * np.array([C[0, 0], C[5, 5], C[4, 4]]))


def face_area(lattice: str, diameter: float) -> float:
    """m^2, the cross-section one row of the lattice (along x) carries: V_cell / a_x.

    V_cell = d^3 / sqrt(2) per particle, a_x = the sites' spacing along a row
    (:data:`~glacier_setup.lattice.X_PERIOD` x d): HCP d^2 / sqrt(2) (row spacing
    sqrt(3)/2 d x layer spacing sqrt(2/3) d), FCC d^2 / 2.
    """
    return CELL_VOLUME_FACTOR * diameter ** 3 / (X_PERIOD[lattice] * diameter)


def face_dashpots(lattice: str, kn: float, ks: float, diameter: float, density: float) -> np.ndarray:
    """kg/s, the dashpot coefficients (c_x, c_y, c_z) of one particle of an absorbing face normal to x.

    Lysmer and Kuhlemeyer (1969, J. Eng. Mech. Div. ASCE 95, 859-877), the
    viscous boundary: tractions sigma = -rho c_p v_n and tau = -rho c_s v_t on
    the face replace the medium beyond it, absorbing a normally incident wave
    exactly. For the lattice, each row ending at the face carries the area
    :func:`face_area`, so its end particle gets F_i = -c_i v_i with
    c = Z A (:func:`lattice_impedance`). The same holds for a chain of masses
    m on springs k a apart: the force of the missing semi-infinite chain on
    its end is -sqrt(k m) v = -(m c / a) v, and m c / a = rho c A.
    """
    return lattice_impedance(lattice, kn, ks, diameter, density) * face_area(lattice, diameter)


def reflection_coefficient(impedance: float, dashpot: float) -> float:
    """1, velocity reflection of a wave in a medium of impedance Z at a dashpot boundary of c (same units).

    R = (Z - c) / (Z + c): +1 at a free end (c = 0), -1 at a fixed end
    (c -> infinity), 0 when matched (c = Z); an elastic bar's end condition
    (e.g. Graff, Wave Motion in Elastic Solids, 1975, section 1.2).
    """
    return (impedance - dashpot) / (impedance + dashpot)


# --------------------------------------------------------------------------
# HiDEM v2.1.1's contact law (glas.f90, FindCollisions)
# --------------------------------------------------------------------------

#: HiDEM's contact distance over its Scale, LNN / SCL (wave2.f90 l.167: LNN = 1.1225 SCL); the lattice's
#: nearest-neighbour distance is 2^(1/6) SCL = 1.122462 SCL, so every bonded pair starts 3.8e-5 SCL inside it
HIDEM_LNN = 1.1225


def hidem_pair_force(r, scale: float, young: float, attraction_force: float, attraction_distance: float):
    """N, HiDEM v2.1.1's pair force along the line of centres (positive: repulsive) at centre distance ``r`` m.

    glas.f90, FindCollisions (l.2005-2047), for every pair, bonded or not, with
    LNN = 1.1225 s (s = Scale):

    * r < LNN: f = s E (LNN - r)^1.5 (EFC = SCL x Youngs Modulus, wave2.f90
      l.525; E the beams' modulus), and the pair is damped (FXF);
    * LNN < r < LNN + D s: f = s^2 F_v (LNN - r) < 0 (``Viscous Force`` F_v
      N m^-3, ``Viscous Distance`` D), undamped; at most s^3 F_v D just inside
      the cut-off, then zero;
    * beyond: 0.

    Returns (f, zone): zone 1 in contact, 2 in the attraction band, 0 beyond.
    """
    r = np.asarray(r, dtype=float)
    lnn = HIDEM_LNN * scale
    contact = r < lnn
    band = ~contact & (r < lnn + attraction_distance * scale)
    f = np.where(contact, scale * young * np.maximum(lnn - r, 0.0) ** 1.5,
                 np.where(band, scale * scale * attraction_force * (lnn - r), 0.0))
    zone = np.where(contact, 1, np.where(band, 2, 0))
    return f, zone


def hidem_contact_stiffness(overlap: float, scale: float, young: float) -> float:
    """N/m, the tangent stiffness df/d(overlap) = 1.5 s E overlap^0.5 of HiDEM's repulsion at ``overlap`` m."""
    return 1.5 * scale * young * math.sqrt(max(overlap, 0.0))
