"""Geometry -> particles and bonds (pure numpy/scipy, no YADE).

:func:`build_packing` fills the configured geometry with a close-packed
lattice of touching spheres of diameter d, removes undercut notches, finds the
bonds (every pair at the nearest-neighbour distance, 12 in the bulk) and
names the particle sets boundaries need. Masses come from the bulk density
and the cell volume d^3/sqrt(2), never from the sphere volume alone.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .config import HIDEM_SCALE_TO_DIAMETER, Config
from .geometry import Geometry, GeometryError, build_geometry
from .lattice import CELL_VOLUME_FACTOR, LAYER_SPACING, ROW_SPACING, X_PERIOD, fill_columns, find_bonds
from .physics import particle_mass


@dataclass
class Packing:
    """Particles and bonds of a scene (SI units).

    Attributes
    ----------
    positions : (N, 3) float64, m, sphere centres.
    diameter : float, m; every sphere has radius diameter / 2.
    mass : float, kg, the mass of every particle (rho d^3 / sqrt 2).
    bonds : (M, 2) int64, particle indices i < j of the beam bonds.
    length0 : (M,) float64, m, initial bond lengths.
    sets : dict name -> (N,) bool: ``fixed``, ``margin``, ``bed_layer``.
    geometry : the :class:`Geometry` it was built from.
    lattice : "hcp" | "fcc".
    timings : dict of build times (s).
    size : float, m, the configured particle size (``particles.diameter``): the
        sphere diameter, or HiDEM's Scale with ``size_convention = "hidem_scale"``;
        the lengths and areas that the model gives per particle size (drag per
        size^2, drag zones in sizes) use it. NaN: the same as ``diameter``.
    weak : (M,) bool, bonds made weak at set-up (``bonds.porosity``).
    """

    positions: np.ndarray
    diameter: float
    mass: float
    bonds: np.ndarray
    length0: np.ndarray
    sets: dict
    geometry: Geometry
    lattice: str
    timings: dict = field(default_factory=dict)
    size: float = math.nan
    weak: np.ndarray | None = None

    def __post_init__(self):
        if math.isnan(self.size):
            self.size = self.diameter
        if self.weak is None:
            self.weak = np.zeros(len(self.bonds), dtype=bool)

    @property
    def n_particles(self) -> int:
        return len(self.positions)

    @property
    def n_bonds(self) -> int:
        return len(self.bonds)

    @property
    def radius(self) -> float:
        return 0.5 * self.diameter

    @property
    def layer_spacing(self) -> float:
        return LAYER_SPACING[self.lattice] * self.diameter

    @property
    def total_mass(self) -> float:
        return self.mass * self.n_particles

    def coordination(self) -> np.ndarray:
        """Number of bonds of every particle."""
        return np.bincount(self.bonds.ravel(), minlength=self.n_particles)

    def layers_through_thickness(self) -> int:
        """Largest number of particles stacked in one column (layers)."""
        if self.n_particles == 0:
            return 0
        key = np.round(self.positions[:, :2] / (1e-3 * self.diameter)).astype(np.int64)
        _, counts = np.unique(key, axis=0, return_counts=True)
        return int(counts.max())


def hidem_cell(scale: float) -> float:
    """m, the edge b = 2^(2/3) s of HiDEM v2.1.1's cubic FCC cell at Scale ``scale`` (glas.f90); its planes are
    b/2 apart."""
    return 2.0 ** (2.0 / 3.0) * scale


def hidem_lattice_limits(scale: float, size: int) -> tuple[float, float]:
    """m, (lowest, highest) centre height of HiDEM v2.1.1's lattice at Scale ``scale`` and ``Size`` = ``size``.

    glas.f90 (Initializehcp, the candidate loop ``DO k=-2,l``, l = Size) puts
    its 4-site cubic cells of edge b = 2^(2/3) s at z = (k - 1) b and
    (k - 1) b + b/2: the lowest centre is z = -3 b (-4.762 s), the highest
    (l - 1/2) b (157.96 s at the default Size 100). Ice outside gets no particle.
    """
    b = hidem_cell(scale)
    return -3.0 * b, (size - 0.5) * b


def hidem_size_for(top: float, scale: float) -> int:
    """The smallest HiDEM ``Size`` whose lattice reaches height ``top`` (m): (Size - 1/2) b >= top."""
    return int(math.ceil(top / hidem_cell(scale) + 0.5))


def outside_hidem_limits(z: np.ndarray, scale: float, size: int) -> tuple[np.ndarray, np.ndarray]:
    """(below, above) bool masks of centre heights ``z`` (m) that HiDEM's lattice would not hold."""
    lo, hi = hidem_lattice_limits(scale, size)
    tol = 1e-6 * scale
    z = np.asarray(z, dtype=float)
    return z < lo - tol, z > hi + tol


def fill_geometry(geom: Geometry, d: float, lattice: str, anchor: str = "base", whole_rows: bool = False,
                  shift: float = 0.0, limits: tuple | None = None) -> np.ndarray:
    """Lattice centres inside the geometry (m, (N, 3)).

    ``anchor = "base"``: the lowest layer rests on the lowest point of the ice
    base; a column keeps the sites with base + R <= z < surface, spheres lie
    inside the xy window, and columns thinner than one diameter hold none.

    ``whole_rows`` (``scene.width_rows``; the width is then a whole, even number
    n of row spacings r, hcp sqrt(3)/2 d, fcc d/sqrt 2): the rows are placed
    symmetric to both sides instead of starting a radius inside y_min. HCP: the
    even (A) layers' rows at y_min + r/3 + k r, the odd (B) layers' at
    y_min + 2r/3 + k r (k = 0 .. n-1), so each side has the two layer types'
    outermost rows r/3 and 2r/3 inside it, and the strip's mirror image about
    its centre plane is the same lattice one layer up (HCP with rows along the
    flow has no mirror plane across flow; A and B swap); FCC: rows at y_min +
    r/2 + k r in every layer (a mirror about the centre plane swaps the two
    layer types, i.e. a shift of one site along x). Either way every row holds
    exactly r of the width and the strip tiles across flow with period n r.

    ``shift`` (m, :func:`origin_shift_distance`): the lattice origin moves by
    this much along x (a microstructure perturbation).

    ``anchor = "hidem_v2"`` (HiDEM v2.1.1, glas.f90; FCC only): planes at the
    absolute heights k h (h = d / sqrt 2 = b/2), an xy site at
    ``geom.anchor``; a column keeps the centres with base <= z < surface
    where surface - base > Scale (s = d / 2^(1/6)), over the whole raster.

    ``limits`` = (Scale, Size): keep only what HiDEM's lattice holds
    (:func:`hidem_lattice_limits`; ``particles.hidem_limits``).

    Notch volumes are removed afterwards.
    """
    R = 0.5 * d
    x0, x1 = geom.x_range
    y0, y1 = geom.y_range
    if x1 - x0 < d or y1 - y0 < d:
        raise GeometryError(f"{geom.source}: the domain ({x1 - x0:g} m x {y1 - y0:g} m) is smaller than one "
                            f"particle diameter ({d} m)")
    hidem = anchor == "hidem_v2"
    if hidem and (geom.anchor is None or lattice != "fcc"):
        raise GeometryError(f"{geom.source}: HiDEM's placement needs an fcc lattice on a grid (its anchor)")
    ice = geom.mask & (geom.surface > geom.base)
    base_min = float(np.min(geom.base[ice])) if ice.any() else float(np.min(geom.base))   # the ice's lowest base
    if hidem:
        h = LAYER_SPACING[lattice] * d
        z0 = 2.0 * h * math.floor(base_min / (2.0 * h))   # an even plane: its xy sites are the anchor's
        lift, min_thick = 0.0, d / HIDEM_SCALE_TO_DIAMETER
        window = (x0, x1 - 1e-9 * d, y0, y1 - 1e-9 * d)
        origin = (geom.anchor[0] + shift, geom.anchor[1])
    elif whole_rows:
        z0, lift, min_thick = base_min + R, R, d
        window = (x0 + R, x1 - R, y0, y1)
        first = ROW_SPACING[lattice] * d * (1.0 / 3.0 if lattice == "hcp" else 0.5)
        origin = (x0 + R + shift, y0 + first)
    else:
        z0, lift, min_thick = base_min + R, R, d
        window = (x0 + R, x1 - R, y0 + R, y1 - R)
        origin = (x0 + R + shift, y0 + R)

    def column_range(xy):
        b = geom.sample("base", xy[:, 0], xy[:, 1])
        s = geom.sample("surface", xy[:, 0], xy[:, 1])
        ok = ((s - b > min_thick) if hidem else (s - b >= min_thick - 1e-9)) & _mask_at(geom, xy)
        if geom.strict:
            ok &= _cell_has_ice(geom, xy)
        return b + lift, s, ok

    pts = fill_columns(lattice, d, *window, z0, column_range, origin=origin)
    if limits is not None and len(pts):
        below, above = outside_hidem_limits(pts[:, 2], *limits)
        pts = pts[~(below | above)]
    if geom.notches and len(pts):
        cut = np.zeros(len(pts), dtype=bool)
        for notch in geom.notches:
            cut |= notch.contains(pts)
        pts = pts[~cut]
    return pts


def _cell_has_ice(geom: Geometry, xy: np.ndarray) -> np.ndarray:
    """True where all four nodes of the grid cell holding xy have ice (HiDEM v2.1.1 glas.f90, StrictDomain)."""
    thick = geom.surface - geom.base
    nx, ny = len(geom.x), len(geom.y)
    dx = geom.x[1] - geom.x[0]
    dy = geom.y[1] - geom.y[0]
    i = np.clip(np.floor((xy[:, 0] - geom.x[0]) / dx).astype(np.int64), 0, nx - 2)
    j = np.clip(np.floor((xy[:, 1] - geom.y[0]) / dy).astype(np.int64), 0, ny - 2)
    ice = (thick > 0) & geom.mask
    return ice[j, i] & ice[j, i + 1] & ice[j + 1, i] & ice[j + 1, i + 1]


def _mask_at(geom: Geometry, xy: np.ndarray) -> np.ndarray:
    """Nearest-node ice mask at xy (a column exists where the nearest node has ice)."""
    if geom.mask.all():
        return np.ones(len(xy), dtype=bool)
    dx = geom.x[1] - geom.x[0]
    dy = geom.y[1] - geom.y[0]
    i = np.clip(np.rint((xy[:, 0] - geom.x[0]) / dx).astype(np.int64), 0, len(geom.x) - 1)
    j = np.clip(np.rint((xy[:, 1] - geom.y[0]) / dy).astype(np.int64), 0, len(geom.y) - 1)
    return geom.mask[j, i]


def particle_sets(pos: np.ndarray, geom: Geometry, d: float, lattice: str, fix_upstream: float) -> dict:
    """Named boolean sets: ``fixed`` (x < x_min + fix_upstream), ``margin``
    (within one diameter of the domain's y edges), ``bed_layer`` (bottom within
    half a layer of the bed)."""
    if len(pos) == 0:
        z = np.zeros(0, dtype=bool)
        return dict(fixed=z, margin=z, bed_layer=z)
    x0, _ = geom.x_range
    y0, y1 = geom.y_range
    fixed = pos[:, 0] < x0 + fix_upstream
    margin = (pos[:, 1] < y0 + d) | (pos[:, 1] > y1 - d)
    bed = geom.sample("bed", pos[:, 0], pos[:, 1])
    h = LAYER_SPACING[lattice] * d
    bed_layer = (pos[:, 2] - 0.5 * d - bed) < 0.5 * h
    return dict(fixed=fixed, margin=margin, bed_layer=bed_layer)


def upstream_face(pos: np.ndarray, lattice: str, d: float, tol: float = 0.01) -> np.ndarray:
    """Indices of the particles that end the lattice's rows at the upstream face (the lowest x of each row).

    A row is the particles of one layer at one y (rows run along x, to ``tol``
    x d). The face is the rows' first particles that lie within one lattice
    period along x (:data:`~glacier_setup.lattice.X_PERIOD` x d) of the most
    upstream particle: a row that starts further downstream (it begins at a
    notch or a cut, not at the face) is not part of it. Every face particle
    stands for the cross-section of its row (:func:`glacier_setup.physics.face_area`).
    """
    pos = np.asarray(pos, dtype=float).reshape(-1, 3)
    if not len(pos):
        return np.zeros(0, dtype=np.int64)
    key = np.rint(pos[:, 1:3] / (tol * d)).astype(np.int64)
    order = np.lexsort((pos[:, 0], key[:, 1], key[:, 0]))
    k = key[order]
    first = np.ones(len(order), bool)
    first[1:] = np.any(k[1:] != k[:-1], axis=1)
    heads = order[first]
    x_face = pos[:, 0].min()
    return np.sort(heads[pos[heads, 0] < x_face + X_PERIOD[lattice] * d * (1.0 - 1e-9)])


def build_packing(cfg: Config, geometry: Geometry | None = None) -> Packing:
    """Build particles and bonds for a validated configuration.

    Raises :class:`GeometryError` for geometries that give no or too few
    particles (``particles.min_layers`` through the thickest column).
    """
    t0 = time.perf_counter()
    geom = geometry if geometry is not None else build_geometry(cfg)
    t1 = time.perf_counter()
    d = cfg.sphere_diameter
    lattice = cfg.particles.lattice
    given = f"particles.diameter = {cfg.particles.diameter} m" + (
        f" (HiDEM Scale; sphere diameter {d:.4g} m)" if cfg.particles.size_convention == "hidem_scale" else "")
    whole = cfg.scene.width_rows > 0 and cfg.scene.kind in ("block", "terminus")
    limits = (cfg.hidem_scale, cfg.particles.hidem_size) if cfg.particles.hidem_limits else None
    pos = fill_geometry(geom, d, lattice, cfg.particles.anchor, whole_rows=whole, shift=origin_shift_distance(cfg),
                        limits=limits)
    t2 = time.perf_counter()
    if len(pos) == 0:
        raise GeometryError(f"{geom.source}: no particle fits the ice (thickness below {given} "
                            "everywhere, or everything is cut away): no ice at all")
    h = LAYER_SPACING[lattice] * d
    max_layers = int(math.floor((float(geom.thickness.max()) - d) / h)) + 1
    if max_layers < cfg.particles.min_layers:
        limit = _diameter_for_layers(float(geom.thickness.max()), cfg.particles.min_layers, lattice)
        limit *= cfg.particles.diameter / d
        raise GeometryError(
            f"{given} is too coarse for the geometry: the thickest ice "
            f"({float(geom.thickness.max()):.3g} m) holds only {max_layers} particle layers, fewer than "
            f"particles.min_layers = {cfg.particles.min_layers}; use particles.diameter <= {limit:.3g} m")
    bonds = find_bonds(pos, d)
    t3 = time.perf_counter()
    dv = pos[bonds[:, 1]] - pos[bonds[:, 0]]
    length0 = np.sqrt(np.einsum("ij,ij->i", dv, dv))
    sets = particle_sets(pos, geom, d, lattice, cfg.boundary.fix_upstream)
    mass = particle_mass(cfg.ice.density, d)
    t4 = time.perf_counter()
    return Packing(pos, d, mass, bonds, length0, sets, geom, lattice,
                   timings=dict(geometry=t1 - t0, lattice=t2 - t1, bonds=t3 - t2, sets=t4 - t3, total=t4 - t0),
                   size=cfg.particles.diameter, weak=_weak(cfg, pos, bonds, d, geom))


#: entropy added to run.seed for the lattice origin's stream (independent of the weak bonds', numpy's
#: default_rng(run.seed))
ORIGIN_STREAM = 1


def origin_shift_distance(cfg: Config) -> float:
    """m, how far the lattice origin moves along x: u x particles.origin_shift x P, with P the lattice's period
    along x (hcp d, fcc sqrt(2) d; :data:`glacier_setup.lattice.X_PERIOD`) and u uniform in [0, 1) from numpy's
    PCG64 seeded with SeedSequence([run.seed, ORIGIN_STREAM]). 0 when origin_shift = 0.

    A member of an ensemble (a sweep's replicate, run.seed = base + k) so gets its own placement of the
    lattice relative to the geometry (the front, the surface, the notch, the upstream band): a sample of the
    microstructure, as the weak-bond pattern is when bonds.porosity > 0.
    """
    f = cfg.particles.origin_shift
    if f <= 0:
        return 0.0
    u = float(np.random.default_rng(np.random.SeedSequence([cfg.run.seed, ORIGIN_STREAM])).random())
    return u * f * X_PERIOD[cfg.particles.lattice] * cfg.sphere_diameter


def lateral_layout(packing: Packing, layer_tol: float = 1e-3) -> dict:
    """How the strip's particles sit against its two sides y_min, y_max (the slip sides): per layer type
    (hcp A/B, fcc even/odd, from the layer index above the lowest centre) the number of rows, the distance (m)
    of the outermost row's centres from each side, and the gap between the outermost sphere's surface and each
    side (m; negative: the sphere reaches over the side); the share of particles in the ``margin`` set (within
    one diameter of a side and outside the held upstream band: the particles a slip side constrains).

    Returns {"rows": {type: n}, "near": {type: (d_low, d_high)}, "gap": (low, high), "constrained": fraction,
    "y_range": (y_min, y_max)}.
    """
    pos, d = packing.positions, packing.diameter
    y0, y1 = packing.geometry.y_range
    h = LAYER_SPACING[packing.lattice] * d
    k = np.rint((pos[:, 2] - pos[:, 2].min()) / h).astype(np.int64)
    rows, near = {}, {}
    for t in (0, 1):
        y = pos[k % 2 == t, 1]
        if len(y) == 0:
            continue
        rows[t] = int(len(np.unique(np.round(y / (layer_tol * d)))))
        near[t] = (float(y.min() - y0), float(y1 - y.max()))
    R = 0.5 * d
    margin = packing.sets["margin"] & ~packing.sets["fixed"]   # the upstream band is held anyway (scene.py)
    return dict(rows=rows, near=near, gap=(float(pos[:, 1].min() - R - y0), float(y1 - pos[:, 1].max() - R)),
                constrained=float(margin.mean()) if len(margin) else 0.0, y_range=(y0, y1))


def _weak(cfg: Config, pos: np.ndarray, bonds: np.ndarray, d: float, geom: Geometry | None = None) -> np.ndarray:
    if cfg.bonds.weak_file:
        weak = weak_bonds_from_file(cfg.bonds.weak_file, pos, bonds, d)
    else:
        weak = weak_bonds(len(bonds), cfg.bonds.porosity, cfg.run.seed)
    if cfg.bonds.shear_line > 0 and geom is not None and len(bonds):
        weak = weak | below_shear_line(pos, bonds, geom, cfg.bonds.shear_line)
    return weak


def below_shear_line(pos: np.ndarray, bonds: np.ndarray, geom: Geometry, shear_line: float) -> np.ndarray:
    """(M,) bool: the bonds whose midpoint lies ``shear_line`` m or more from the ice surface above it.

    HiDEM v2.1.1 (wave2.f90, the bond set-up loop; key ``Shear Line``, on when
    present) makes a bond weak (E = 0.1 Pa) when |z_1 - surf(x_1, y_1)| >=
    Shear Line for the bond's first particle (the order of its partition's
    bond list); here the bond's midpoint decides, so bonds straddling the line
    may differ.
    """
    mid = 0.5 * (pos[bonds[:, 0]] + pos[bonds[:, 1]])
    surf = geom.sample("surface", mid[:, 0], mid[:, 1])
    return np.abs(mid[:, 2] - surf) >= shear_line


def weak_bonds_from_file(path: str, pos: np.ndarray, bonds: np.ndarray, d: float) -> np.ndarray:
    """(M,) bool: the bonds whose midpoints (m) are listed in the text file ``path`` (rows "x y z").

    Every listed midpoint must be within 1e-3 d of one bond's midpoint of this
    packing, else GeometryError (the file belongs to another lattice).
    """
    from scipy.spatial import cKDTree

    try:
        mids = np.loadtxt(path, comments="#", ndmin=2)
    except (OSError, ValueError) as exc:
        raise GeometryError(f"bonds.weak_file {path}: cannot be read ({exc})") from None
    if mids.size == 0:
        return np.zeros(len(bonds), dtype=bool)
    if mids.shape[1] != 3:
        raise GeometryError(f"bonds.weak_file {path}: rows of 3 numbers (x y z of a bond midpoint) expected, "
                            f"found {mids.shape[1]}")
    own = 0.5 * (pos[bonds[:, 0]] + pos[bonds[:, 1]])
    dist, idx = cKDTree(own).query(mids)
    bad = dist > 1e-3 * d
    if bad.any():
        k = int(np.argmax(dist))
        raise GeometryError(f"bonds.weak_file {path}: {int(bad.sum())} of {len(mids)} midpoints match no bond of "
                            f"this packing (e.g. {mids[k].tolist()}, {dist[k]:.3g} m from the nearest): "
                            "the file belongs to another lattice")
    weak = np.zeros(len(bonds), dtype=bool)
    weak[idx] = True
    return weak


def write_weak_file(path, midpoints: np.ndarray, source: str) -> None:
    """Write bond midpoints (m, (n, 3), model frame) as a bonds.weak_file."""
    np.savetxt(path, np.asarray(midpoints, dtype=float), fmt="%.6f",
               header=f"weak bonds (porosity): x y z of each bond's midpoint, m, model frame; from {source}")


def weak_bonds(n_bonds: int, porosity: float, seed: int) -> np.ndarray:
    """(M,) bool: each bond weak independently with probability ``porosity`` (HiDEM's "Porosity").

    HiDEM v2.1.1 (wave2.f90) draws one uniform number per bond at set-up and
    makes the bond weak (Young's modulus 0.1 Pa) when it exceeds 1 - POR. Here
    numpy's PCG64 generator seeded with ``run.seed`` draws them in bond order,
    so the pattern is reproducible and independent of the thread count.
    """
    if porosity <= 0 or n_bonds == 0:
        return np.zeros(n_bonds, dtype=bool)
    return np.random.default_rng(seed).random(n_bonds) < porosity


def packing_from_positions(cfg: Config, positions: np.ndarray, bonds: np.ndarray | None = None,
                           boxsize=None, fixed: np.ndarray | None = None,
                           length0: np.ndarray | None = None) -> Packing:
    """A Packing of given sphere centres (validation scenes): bonds between touching spheres.

    The geometry is the bounding box of the centres (padded by d), flat at its
    lowest particle, with the configured uniform bed friction. ``length0``
    (m, one per bond) sets the bonds' rest lengths for their strain (default:
    the initial distances), e.g. a bond that starts pre-stretched.
    """
    from .geometry import Geometry

    d = cfg.sphere_diameter
    pos = np.ascontiguousarray(positions, dtype=float)
    if bonds is None:
        bonds = find_bonds(pos, d, boxsize=boxsize) if len(pos) > 1 else np.zeros((0, 2), np.int64)
    lo = pos.min(axis=0) - d
    hi = pos.max(axis=0) + d
    x = np.array([lo[0], hi[0]])
    y = np.array([lo[1], hi[1]])
    one = np.ones((2, 2))
    bed_z = cfg.bed.z if cfg.bed.kind == "flat" else lo[2]
    geom = Geometry(x, y, one * hi[2], one * lo[2], one * bed_z, one * cfg.bed.friction, one.astype(bool),
                    kind="custom", source="custom")
    if boxsize is not None:
        dv = pos[bonds[:, 1]] - pos[bonds[:, 0]]
        dv -= np.round(dv / np.asarray(boxsize)) * np.asarray(boxsize)
    else:
        dv = pos[bonds[:, 1]] - pos[bonds[:, 0]]
    if length0 is None:
        length0 = np.sqrt(np.einsum("ij,ij->i", dv, dv))
    else:
        length0 = np.asarray(length0, dtype=float).copy()
        if length0.shape != (len(bonds),):
            raise ValueError(f"length0 has shape {length0.shape}, expected ({len(bonds)},)")
    sets = particle_sets(pos, geom, d, cfg.particles.lattice, 0.0)
    if fixed is not None:
        sets["fixed"] = np.asarray(fixed, dtype=bool)
    return Packing(pos, d, particle_mass(cfg.ice.density, d), bonds, length0, sets, geom, cfg.particles.lattice,
                   size=cfg.particles.diameter, weak=_weak(cfg, pos, bonds, d))


def _diameter_for_layers(thickness: float, layers: int, lattice: str) -> float:
    """Largest d that stacks ``layers`` layers in ``thickness``: d + (layers-1) h <= thickness."""
    return thickness / (1.0 + (layers - 1) * LAYER_SPACING[lattice])


def ice_volume(geom: Geometry) -> float:
    """Ice volume of the geometry minus its notches (m^3), trapezoidal on the grid."""
    from numpy import trapz

    thick = np.where(geom.mask, np.maximum(geom.surface - geom.base, 0.0), 0.0)
    vol = trapz(trapz(thick, geom.x, axis=1), geom.y)
    W = geom.y[-1] - geom.y[0]
    return float(vol - sum(n.volume(W) for n in geom.notches))


__all__ = ["hidem_cell", "hidem_lattice_limits", "hidem_size_for", "outside_hidem_limits", "Packing",
           "build_packing", "packing_from_positions", "fill_geometry", "particle_sets", "ice_volume",
           "lateral_layout", "origin_shift_distance", "CELL_VOLUME_FACTOR"]
