"""One validated configuration: defaults file -> scene file -> ``--set`` overrides.

The flow is one-way (file -> validated typed config -> scene): ``configs/defaults.toml``
holds every key with its default and unit; a scene file overrides what it
changes; ``--set section.key=value`` overrides last. The merged mapping is
validated once into the frozen dataclasses below. Anything wrong (unknown
key, wrong type, out-of-range value, inconsistent combination) raises
:class:`ConfigError`, whose message names the key, the value given, where it
came from and what is allowed.

The dataclasses carry no defaults on purpose: the defaults live only in
``configs/defaults.toml`` (a test checks that both describe the same keys).
"""
from __future__ import annotations

import dataclasses
import json
import math
import tomllib
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

DEFAULTS_PATH = Path(__file__).resolve().parent / "defaults.toml"   # also at configs/defaults.toml (a link)
#: HiDEM's nearest-neighbour distance over its Scale, 2^(1/6) (v2.1.1 wave2.f90: LNN = 1.1225 SCL)
HIDEM_SCALE_TO_DIAMETER = 2.0 ** (1.0 / 6.0)


class ConfigError(ValueError):
    """A configuration problem; ``errors`` holds one line per problem."""

    def __init__(self, errors: list[str] | str):
        self.errors = [errors] if isinstance(errors, str) else list(errors)
        super().__init__("\n".join(self.errors))


# --------------------------------------------------------------------------
# Field metadata helpers
# --------------------------------------------------------------------------

def num(unit: str = "", gt=None, ge=None, lt=None, le=None, why: str = ""):
    """Metadata for a numeric key with optional bounds (unit for messages; ``why``: what the bounds stand for,
    e.g. the range of real ice, named in the error)."""
    return field(metadata=dict(unit=unit, gt=gt, ge=ge, lt=lt, le=le, why=why))


def choice(*options: str):
    """Metadata for a string key restricted to ``options``."""
    return field(metadata=dict(choices=options))


def text():
    """Metadata for a free string key (e.g. a path)."""
    return field(metadata=dict())


def flag():
    """Metadata for a boolean key."""
    return field(metadata=dict())


def num_list(unit: str = "", length: tuple[int, ...] | None = None, ge=None, le=None, why: str = ""):
    """Metadata for a list of numbers (optionally of given allowed lengths and bounds on every entry)."""
    return field(metadata=dict(unit=unit, length=length, ge=ge, le=le, why=why))


def num_or_auto(unit: str = "", gt=None, ge=None, le=None, integer: bool = False, why: str = ""):
    """Metadata for a key that is a number (an integer with ``integer``) or the string "auto"."""
    return field(metadata=dict(unit=unit, gt=gt, ge=ge, le=le, auto=True, integer=integer, why=why))


# Physical bounds: values no glacier, ice sheet or laboratory ice can have are errors (the softer ranges of the
# seed and HiDEM are warnings, glacier_setup.sanity.plausibility).
#: m, the largest horizontal extent (an ice sheet is at most ~4500 km across)
SIZE_MAX = 1.0e7
WHY_SIZE = "no ice mass is larger than 10,000 km"
#: m, the largest ice thickness or height (the thickest ice on Earth is ~4.8 km)
THICK_MAX = 1.0e4
WHY_THICK = "no ice is thicker than 10 km"
#: m, elevations: from below the deepest ocean to above the highest mountain
ELEV_MIN, ELEV_MAX = -1.2e4, 1.0e4
WHY_ELEV = "an elevation on Earth, m above sea level"
#: the most frames and series samples one run may write (each frame holds every particle and bond)
MAX_FRAMES, MAX_SAMPLES = 1.0e6, 1.0e8
#: s, the longest simulated time span a run can mean (DEM calving runs last seconds to hours)
TIME_MAX = 1.0e7
WHY_TIME = "about 116 days of simulated time"


# --------------------------------------------------------------------------
# Sections (keys and meanings: configs/defaults.toml)
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class ModelCfg:
    engines: str = choice("compiled", "python")
    preset: str = choice("none", "hidem_v2")


@dataclass(frozen=True)
class SceneCfg:
    kind: str = choice("block", "terminus", "grid")
    length: float = num("m", gt=0, le=SIZE_MAX, why=WHY_SIZE)
    width: float = num("m", gt=0, le=SIZE_MAX, why=WHY_SIZE)
    height: float = num("m", gt=0, le=THICK_MAX, why=WHY_THICK)
    base_z: float = num("m", ge=ELEV_MIN, le=ELEV_MAX, why=WHY_ELEV)
    width_rows: int = num("rows", ge=0, le=100000)


@dataclass(frozen=True)
class TerminusCfg:
    front_thickness: float = num("m", gt=0, le=THICK_MAX, why=WHY_THICK)
    front_bed: float = num("m", ge=ELEV_MIN, le=ELEV_MAX, why=WHY_ELEV)
    surface_slope: float = num("m/m", ge=-1, le=1)
    bed_slope: float = num("m/m", ge=-1, le=1)
    groove_depth: float = num("m", ge=0, le=THICK_MAX, why=WHY_THICK)
    groove_spacing: float = num("m", gt=0, le=SIZE_MAX, why=WHY_SIZE)
    groove_width: float = num("m", gt=0, le=SIZE_MAX, why=WHY_SIZE)
    grid_spacing: float = num("m", gt=0, le=1.0e5, why="a raster of the ice needs nodes closer than 100 km")


@dataclass(frozen=True)
class UndercutCfg:
    shape: str = choice("box", "wedge")
    front_depth: float = num("m", ge=0, le=SIZE_MAX, why=WHY_SIZE)
    front_height: float = num("m", ge=0, le=THICK_MAX, why=WHY_THICK)
    front_base: float = num("m", ge=0, le=THICK_MAX, why=WHY_THICK)
    plume_y: tuple = num_list("m", ge=0, le=SIZE_MAX, why=WHY_SIZE)
    plume_width: float = num("m", ge=0, le=SIZE_MAX, why=WHY_SIZE)
    plume_depth: float = num("m", ge=0, le=SIZE_MAX, why=WHY_SIZE)
    plume_height: float = num("m", ge=0, le=THICK_MAX, why=WHY_THICK)
    plume_base: float = num("m", ge=0, le=THICK_MAX, why=WHY_THICK)


@dataclass(frozen=True)
class GridCfg:
    file: str = text()
    format: str = choice("auto", "hidem", "netcdf", "hdf5")
    surface_file: str = text()
    base_file: str = text()
    bed_file: str = text()
    friction_file: str = text()
    crop: tuple = num_list("m", length=(0, 4))
    flow_along: str = choice("x", "y")
    strict_domain: bool = flag()


@dataclass(frozen=True)
class SmoothingCfg:
    surface_kernel: int = num("cells", ge=0, le=10001)


@dataclass(frozen=True)
class ParticlesCfg:
    diameter: float = num("m", gt=0, le=THICK_MAX, why=WHY_THICK)
    size_convention: str = choice("diameter", "hidem_scale")
    lattice: str = choice("hcp", "fcc")
    anchor: str = choice("base", "hidem_v2")
    min_layers: int = num("layers", ge=1, le=100000)
    origin_shift: float = num("1", ge=0, le=1)
    hidem_limits: bool = flag()
    hidem_size: int = num("1", ge=1, le=1000000)


@dataclass(frozen=True)
class IceCfg:
    density: float = num("kg m^-3", ge=100, le=2000, why="snow, firn and ice: 100-917 kg m^-3, debris-laden ice up to 2000")
    young: float = num("Pa", ge=1.0e6, le=1.0e11, why="from soft firn (1 MPa) to ten times lab ice (9 GPa)")
    modulus_of: str = choice("lattice", "beam")


@dataclass(frozen=True)
class BondsCfg:
    beam_width: float = num("1", gt=0, le=2)
    porosity: float = num("1", ge=0, lt=1)
    weak_young: float = num("Pa", ge=0, le=1.0e11, why="not stiffer than any ice")
    weak_file: str = text()
    shear_line: float = num("m", ge=0, le=THICK_MAX, why=WHY_THICK)


@dataclass(frozen=True)
class ContactCfg:
    young: float = num("Pa", ge=1.0e6, le=1.0e11, why="from soft firn (1 MPa) to ten times lab ice (9 GPa)")
    poisson: float = num("1", ge=0, lt=0.5)
    friction_angle: float = num("deg", ge=0, lt=90)
    restitution: float = num("1", gt=0, le=1)
    bed_young: float = num("Pa", ge=1.0e6, le=1.0e12, why="from soft till (1 MPa) to stiffer than any rock")
    law: str = choice("hertz_mindlin", "hidem_v2")
    attraction_force: float = num("N m^-3", ge=0, le=1.0e12)
    attraction_distance: float = num("Scale", ge=0, le=1)


@dataclass(frozen=True)
class DampingCfg:
    mode: str = choice("viscous", "newton", "contact")
    pair_ratio: float = num("1", ge=0, le=2)
    newton: float = num("1", ge=0, lt=1)
    interval: Any = num_or_auto("steps", ge=1, le=1000, integer=True)
    scheme: str = choice("velocity_update", "force")
    form: str = choice("relative_velocity", "bond_rate")
    pairs_interval: int = num("steps", ge=1, le=100000)
    pair_rotational: Any = num_or_auto("N m s", ge=0, le=1.0e30)


@dataclass(frozen=True)
class GravityCfg:
    g: float = num("m s^-2", ge=0, le=1000, why="up to 100 g, a laboratory centrifuge")


@dataclass(frozen=True)
class WaterCfg:
    enabled: bool = flag()
    sea_level: float = num("m", ge=ELEV_MIN, le=ELEV_MAX, why=WHY_ELEV)
    density: float = num("kg m^-3", ge=900, le=1300, why="fresh water 1000, sea water 1030, dense brine 1300")


@dataclass(frozen=True)
class BuoyancyCfg:
    profile: str = choice("layer", "step")
    update_interval: int = num("steps", ge=1, le=100000)


@dataclass(frozen=True)
class DragCfg:
    air: float = num("kg s^-1 m^-2", ge=0, le=1.0e9, why="a million times the seed's water drag")
    water: float = num("kg s^-1 m^-2", ge=0, le=1.0e9, why="a million times the seed's water drag")
    friction_scale: float = num("1", ge=0, le=1.0e6)
    waterline_width: float = num("d", gt=0, le=1000)
    bed_zone: float = num("d", ge=0, le=1000)
    bed_transition: float = num("d", gt=0, le=1000)
    levels: int = num("1", ge=1, le=1000)
    update_interval: int = num("steps", ge=1, le=100000)
    rotational: bool = flag()


@dataclass(frozen=True)
class BedCfg:
    kind: str = choice("flat", "grid", "none")
    z: float = num("m", ge=ELEV_MIN, le=ELEV_MAX, why=WHY_ELEV)
    friction: float = num("Pa s m^-1", ge=0, le=1.0e16, why="a million times a frozen bed's")
    contact_offset: float = num("m")
    contact: str = choice("hertz", "spring")
    spring_stiffness: float = num("N m^-1", gt=0, le=1.0e16)
    spring_damping: float = num("1", ge=0, le=1000)
    update_interval: int = num("steps", ge=1, le=100000)
    spring_direction: str = choice("z", "normal")
    spring_onset: str = choice("force_zero", "hidem_v2")
    spring_start: str = choice("hidem", "quiet")


@dataclass(frozen=True)
class FractureCfg:
    enabled: bool = flag()
    after_time: float = num("s", ge=0, le=TIME_MAX, why=WHY_TIME)
    rule: str = choice("seed", "hidem_v2")
    strain_threshold: float = num("1", gt=0, lt=1)
    bending_weight: float = num("rad^-1", ge=0, le=1000)
    rotation_measure: str = choice("angle", "max_component")
    check_interval: Any = num_or_auto("steps", ge=1, le=1000000, integer=True)
    max_overload: float = num("1", ge=0, le=1.0e6)


@dataclass(frozen=True)
class RunCfg:
    duration: float = num("s", gt=0, le=TIME_MAX, why=WHY_TIME)
    dt: Any = num_or_auto("s", gt=0, le=1.0)
    dt_safety: float = num("1", gt=0, le=1)
    allow_unstable_dt: bool = flag()
    output_interval: float = num("s", gt=0, le=TIME_MAX, why=WHY_TIME)
    series_interval: float = num("s", ge=0, le=TIME_MAX, why=WHY_TIME)
    threads: int = num("threads", ge=1, le=256)
    seed: int = num("1", ge=0, le=2 ** 32 - 1, why="YADE's and numpy's seeds are 32-bit")
    checkpoint_interval: float = num("s", ge=0, le=TIME_MAX, why=WHY_TIME)
    keep_final_checkpoint: bool = flag()
    settle_ratio: float = num("1", ge=0, le=1.0e12)


@dataclass(frozen=True)
class SettleCfg:
    mode: str = choice("physical", "fast")
    dt_safety: float = num("1", gt=0, le=1)
    newton: float = num("1", ge=0, lt=1)


@dataclass(frozen=True)
class BoundaryCfg:
    fix_upstream: float = num("m", ge=0, le=SIZE_MAX, why=WHY_SIZE)
    upstream_dofs: str = field(metadata=dict(pattern="xyzXYZ"))
    upstream: str = choice("held", "dashpot")
    lateral: str = choice("free", "slip", "fixed")


@dataclass(frozen=True)
class HealthCfg:
    interval: int = num("steps", ge=1, le=100000)
    max_speed: float = num("m s^-1", gt=0, le=1.0e6)


@dataclass(frozen=True)
class OutputCfg:
    frames: bool = flag()


@dataclass(frozen=True)
class Config:
    """The validated configuration (one attribute per TOML section)."""

    model: ModelCfg
    scene: SceneCfg
    terminus: TerminusCfg
    undercut: UndercutCfg
    grid: GridCfg
    smoothing: SmoothingCfg
    particles: ParticlesCfg
    ice: IceCfg
    bonds: BondsCfg
    contact: ContactCfg
    damping: DampingCfg
    gravity: GravityCfg
    water: WaterCfg
    buoyancy: BuoyancyCfg
    drag: DragCfg
    bed: BedCfg
    fracture: FractureCfg
    run: RunCfg
    settle: SettleCfg
    boundary: BoundaryCfg
    health: HealthCfg
    output: OutputCfg

    # ---- derived helpers -------------------------------------------------
    @property
    def sphere_diameter(self) -> float:
        """m, diameter of the spheres = the lattice's nearest-neighbour distance d.

        particles.diameter itself with size_convention = "diameter"; with
        "hidem_scale" particles.diameter is HiDEM's Scale s and d = 2^(1/6) s
        = 1.1225 s (HiDEM v2.1.1, wave2.f90: LNN = 1.1225 SCL), which makes the
        particle mass rho d^3 / sqrt 2 = rho s^3, HiDEM's MN.
        """
        d = self.particles.diameter
        return d * HIDEM_SCALE_TO_DIAMETER if self.particles.size_convention == "hidem_scale" else d

    @property
    def hidem_scale(self) -> float:
        """m, the same particles in HiDEM's convention: Scale s = d / 2^(1/6)."""
        return self.sphere_diameter / HIDEM_SCALE_TO_DIAMETER

    @property
    def series_interval(self) -> float:
        """s, sampling interval of /series (run.series_interval or output_interval/10)."""
        si = self.run.series_interval
        return si if si > 0 else self.run.output_interval / 10.0

    def to_dict(self) -> dict:
        """Plain nested dict (lists for tuples), the resolved configuration."""
        out = {}
        for sec in dataclasses.fields(self):
            obj = getattr(self, sec.name)
            out[sec.name] = {f.name: _plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
        return out

    def to_toml(self) -> str:
        """The resolved configuration as TOML text (round-trips through load)."""
        return dump_toml(self.to_dict())

    def replace(self, **dotted: Any) -> "Config":
        """A new validated Config with ``{"section.key": value}`` overrides."""
        raw = self.to_dict()
        origins = {}
        for k, v in dotted.items():
            _set_dotted(raw, k, v, origins, "replace()")
        return validate(raw, origins)


def _plain(v):
    return list(v) if isinstance(v, tuple) else v


SECTIONS: dict[str, type] = {f.name: typing.get_type_hints(Config)[f.name] for f in dataclasses.fields(Config)}


def schema_keys() -> list[str]:
    """All dotted keys known to the schema, e.g. ``"scene.length"``."""
    return [f"{s}.{f.name}" for s, cls in SECTIONS.items() for f in dataclasses.fields(cls)]


# --------------------------------------------------------------------------
# Loading and merging
# --------------------------------------------------------------------------

def _read_toml(path: Path) -> dict:
    from .gridio import open_problem

    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: not valid TOML: {exc}") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: not a text (UTF-8) TOML file") from None
    except OSError as exc:
        raise ConfigError(open_problem(exc, path, "config file")) from None


def _close_matches(name: str, options) -> str:
    import difflib

    m = difflib.get_close_matches(name, list(options), n=1)
    return f" (did you mean '{m[0]}'?)" if m else ""


#: keys that moved to a term's own section: old dotted key -> new dotted key (the error names the new one)
MOVED = {"water.buoyancy": "buoyancy.profile", "run.max_speed": "health.max_speed"}


def _set_dotted(raw: dict, key: str, value: Any, origins: dict, origin: str) -> None:
    parts = key.split(".")
    if len(parts) != 2 or not all(parts):
        raise ConfigError(f"{origin}: '{key}' is not of the form section.key")
    if key in MOVED:
        raise ConfigError(f"{origin}: '{key}' is now '{MOVED[key]}' (each term of the model has its own section); "
                          f"write {MOVED[key]} = {_fmt(value)}")
    sec, name = parts
    if sec not in SECTIONS:
        raise ConfigError(f"{origin}: unknown section '{sec}' in '{key}'{_close_matches(sec, SECTIONS)}")
    names = [f.name for f in dataclasses.fields(SECTIONS[sec])]
    if name not in names:
        raise ConfigError(f"{origin}: unknown key '{key}'{_close_matches(name, names)}; "
                          f"keys of [{sec}]: {', '.join(names)}")
    raw.setdefault(sec, {})[name] = value
    origins[key] = origin


def parse_override(text: str) -> tuple[str, Any]:
    """Parse ``section.key=value``; the value is TOML (bare words are strings)."""
    if "=" not in text:
        raise ConfigError(f"--set '{text}': expected section.key=value")
    key, _, val = text.partition("=")
    key, val = key.strip(), val.strip()
    try:
        value = tomllib.loads(f"v = {val}")["v"]
    except tomllib.TOMLDecodeError:
        if val and all(c.isalnum() or c in "_-./" for c in val):
            value = val  # a bare word such as terminus or configs/x.txt
        else:
            raise ConfigError(f"--set '{text}': value '{val}' is not a TOML value "
                              "(quote strings, e.g. scene.kind=\"grid\")") from None
    return key, value


def merge_file(raw: dict, data: dict, origins: dict, origin: str, base_dir: Path | None) -> None:
    """Merge a parsed TOML mapping into ``raw``, rejecting unknown sections/keys."""
    errors = []
    for sec, table in data.items():
        if not isinstance(table, dict):
            errors.append(f"{origin}: '{sec}' must be a [section] table, got {table!r}")
            continue
        for name, value in table.items():
            if isinstance(value, dict):
                errors.append(f"{origin}: {sec}.{name} is a nested table; only [section] key = value is allowed")
                continue
            try:
                if base_dir is not None and sec in ("grid", "bonds") and name.endswith("file") and isinstance(value, str) and value:
                    p = Path(value)
                    value = str(p if p.is_absolute() else (base_dir / p).resolve())
                _set_dotted(raw, f"{sec}.{name}", value, origins, origin)
            except ConfigError as exc:
                errors.extend(exc.errors)
    if errors:
        raise ConfigError(errors)


def load_raw(path: str | Path | None = None, overrides: list[str] | tuple = (),
             extra: dict[str, Any] | None = None, extra_origin: str = "sweep") -> tuple[dict, dict]:
    """Merge defaults, the scene file, ``extra`` (dotted keys, named ``extra_origin`` in messages) and the
    overrides into a raw nested dict.

    Returns ``(raw, origins)`` where ``origins`` maps dotted keys to where the
    value came from (for error messages).
    """
    raw: dict = {}
    origins: dict = {}
    merge_file(raw, _read_toml(DEFAULTS_PATH), origins, "defaults.toml", None)
    if path is not None:
        p = Path(path)
        merge_file(raw, _read_toml(p), origins, str(p), p.resolve().parent)
    for k, v in (extra or {}).items():
        _set_dotted(raw, k, v, origins, extra_origin)
    for item in overrides:
        k, v = parse_override(item)
        if k.startswith("grid.") and k.endswith("file") and isinstance(v, str) and v:
            v = str(Path(v).resolve())
        _set_dotted(raw, k, v, origins, f"--set {item}")
    from .presets import apply_preset   # model.preset: fills the keys no source set (glacier_setup/presets.py)

    apply_preset(raw, origins)
    return raw, origins


def override(cfg: "Config", overrides: list[str] | tuple, base_origin: str) -> "Config":
    """``cfg`` with ``--set``-style ``overrides``, validated again. Messages name each override as ``--set k=v``
    and every other key as coming from ``base_origin`` (e.g. a run folder's config.resolved.toml)."""
    raw = cfg.to_dict()
    origins = {k: base_origin for k in schema_keys()}
    for item in overrides:
        k, v = parse_override(item)
        _set_dotted(raw, k, v, origins, f"--set {item}")
    return validate(raw, origins)


def load_config(path: str | Path | None = None, overrides: list[str] | tuple = (),
                extra: dict[str, Any] | None = None, extra_origin: str = "sweep") -> Config:
    """Load, merge and validate a configuration (see module docstring)."""
    raw, origins = load_raw(path, overrides, extra, extra_origin)
    return validate(raw, origins)


# --------------------------------------------------------------------------
# Validation
# --------------------------------------------------------------------------

def _fmt(v) -> str:
    return json.dumps(v) if isinstance(v, str) else repr(v)


def _check_value(key: str, value: Any, hint: Any, meta: dict, where: str) -> tuple[Any, list[str]]:
    unit = meta.get("unit", "")
    u = f" {unit}" if unit and unit != "1" else ""
    given = value
    bad = lambda what: [f"{key} = {_fmt(given)} ({where}): {what}"]  # noqa: E731

    if meta.get("auto"):
        if value == "auto":
            return value, []
        if meta.get("integer"):
            if isinstance(value, bool) or not (isinstance(value, int) or (isinstance(value, float) and value.is_integer())):
                return None, bad(f'must be "auto" or an integer number of{u or " steps"}')
            value = int(value)
        else:
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                return None, bad(f'must be "auto" or a number in{u or " s"}')
            value = float(value)
    elif hint is bool:
        if not isinstance(value, bool):
            return None, bad("must be true or false")
        return value, []
    elif hint is str and meta.get("pattern"):
        if not isinstance(value, str) or not value or any(c not in meta["pattern"] for c in value) \
                or len(set(value)) != len(value):
            return None, bad(f"must be a non-empty set of the letters {meta['pattern']} "
                             "(x y z: translations, X Y Z: rotations)")
        return value, []
    elif hint is str:
        if not isinstance(value, str):
            return None, bad("must be a string" + (f": one of {', '.join(map(_fmt, meta['choices']))}" if meta.get("choices") else ""))
        if meta.get("choices") and value not in meta["choices"]:
            return None, bad(f"must be one of {', '.join(map(_fmt, meta['choices']))}")
        return value, []
    elif hint is tuple:
        if not isinstance(value, list) or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in value):
            return None, bad(f"must be a list of numbers{u and ' in' + u}")
        n = meta.get("length")
        if n and len(value) not in n:
            return None, bad(f"must have {' or '.join(map(str, n))} entries, got {len(value)}")
        if any(not math.isfinite(x) for x in value):
            return None, bad("entries must be finite")
        if meta.get("ge") is not None and any(x < meta["ge"] for x in value):
            return None, bad(f"entries must be >= {meta['ge']}{u}")
        if meta.get("le") is not None and any(x > meta["le"] for x in value):
            return None, bad(f"entries must be <= {_num(meta['le'])}{u}" + (f" ({meta['why']})" if meta.get("why") else ""))
        return tuple(float(x) for x in value), []
    elif hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                value = int(value)
            else:
                return None, bad("must be an integer")
    elif hint is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return None, bad(f"must be a number{u and ' in' + u}")
        try:
            value = given = float(value)
        except OverflowError:
            value = math.inf
    if isinstance(value, float) and not math.isfinite(value):
        return None, bad("must be finite" + (f", {_allowed(meta, u)}" if _allowed(meta, u) else ""))
    tests = {"gt": lambda a, b: a > b, "ge": lambda a, b: a >= b, "lt": lambda a, b: a < b, "le": lambda a, b: a <= b}
    if any(meta.get(op) is not None and not test(value, meta[op]) for op, test in tests.items()):
        return None, bad("must be " + _allowed(meta, u))
    return value, []


def _num(v) -> str:
    """A bound as people read it: integers in full (a seed's 4294967295), other numbers with %g."""
    return str(v) if isinstance(v, int) else f"{v:g}"


def _allowed(meta: dict, u: str) -> str:
    """The allowed range of a numeric key, e.g. "> 0 m and <= 10000 m (no ice is thicker than 10 km)"."""
    words = {"gt": ">", "ge": ">=", "lt": "<", "le": "<="}
    parts = [f"{words[op]} {_num(meta[op])}{u}" for op in ("gt", "ge", "lt", "le") if meta.get(op) is not None]
    if not parts:
        return ""
    return " and ".join(parts) + (f" ({meta['why']})" if meta.get("why") else "")


def validate(raw: dict, origins: dict | None = None) -> Config:
    """Validate a merged raw mapping into a :class:`Config` (all errors at once)."""
    origins = origins or {}
    errors: list[str] = []
    sections = {}
    for sec, cls in SECTIONS.items():
        table = raw.get(sec, {})
        hints = typing.get_type_hints(cls)
        values = {}
        for f in dataclasses.fields(cls):
            key = f"{sec}.{f.name}"
            if f.name not in table:
                errors.append(f"{key}: missing (it has no default in {DEFAULTS_PATH.name})")
                continue
            v, errs = _check_value(key, table[f.name], hints[f.name], dict(f.metadata), origins.get(key, "given"))
            errors.extend(errs)
            values[f.name] = v
        known = {f.name for f in dataclasses.fields(cls)}
        for name in table:
            if name not in known:
                errors.append(f"{sec}.{name}: unknown key{_close_matches(name, known)}")
        if not errors:
            sections[sec] = cls(**values)
    for sec in raw:
        if sec not in SECTIONS:
            errors.append(f"[{sec}]: unknown section{_close_matches(sec, SECTIONS)}")
    if errors:
        raise ConfigError(errors)
    errors = _resolve_width_rows(sections, origins)
    if errors:
        raise ConfigError(errors)
    cfg = Config(**sections)
    errors = consistency_errors(cfg, origins)
    if errors:
        raise ConfigError(errors)
    return cfg


def _resolve_width_rows(sections: dict, origins: dict) -> list[str]:
    """scene.width_rows = n > 0: scene.width becomes n row spacings of the lattice across flow (m).

    Row spacing (:data:`glacier_setup.lattice.ROW_SPACING`): hcp sqrt(3)/2 d, fcc d/sqrt 2, with d the sphere
    diameter. n must be even (the strip then tiles across flow and its mirror image is the same lattice, see
    :func:`glacier_setup.packing.fill_geometry`). A scene.width given explicitly (not from defaults.toml) must
    agree with it to 1e-6 m. Replaces ``sections["scene"]`` in place; returns the errors.
    """
    from .lattice import ROW_SPACING

    scene, part = sections["scene"], sections["particles"]
    n = scene.width_rows
    if n == 0:
        return []
    where = origins.get("scene.width_rows", "given")
    if n < 2 or n % 2:
        return [f"scene.width_rows = {n} ({where}): must be 0 (scene.width as given) or an even number >= 2 "
                "of lattice rows (an even number tiles across flow and keeps both sides alike)"]
    if scene.kind == "grid":
        return [f"scene.width_rows = {n} ({where}): only block and terminus scenes take their width from "
                "scene.width; a grid scene's width is its file's (use grid.crop)"]
    d = part.diameter * (HIDEM_SCALE_TO_DIAMETER if part.size_convention == "hidem_scale" else 1.0)
    width = n * ROW_SPACING[part.lattice] * d
    given = origins.get("scene.width", "defaults.toml")
    if given != "defaults.toml" and abs(scene.width - width) > 1e-6:
        return [f"scene.width = {scene.width} m ({given}) disagrees with scene.width_rows = {n} ({where}), which "
                f"makes the strip {width:.6g} m wide ({n} {part.lattice} rows of d = {d:.6g} m): set only one of "
                "them (scene.width_rows = 0 keeps scene.width)"]
    sections["scene"] = dataclasses.replace(scene, width=width)
    return []


def consistency_errors(cfg: Config, origins: dict | None = None) -> list[str]:
    """Checks that involve several keys; returns one message per problem."""
    o = origins or {}
    e = []

    def where(*keys):
        return ", ".join(f"{k} from {o.get(k, 'given')}" for k in keys)

    if cfg.fracture.enabled and cfg.fracture.after_time > cfg.run.duration:
        e.append(f"fracture.after_time = {cfg.fracture.after_time} s is beyond run.duration = {cfg.run.duration} s "
                 f"({where('fracture.after_time', 'run.duration')}): no fracture phase would run; "
                 "make after_time <= duration")
    if cfg.run.output_interval > cfg.run.duration:
        e.append(f"run.output_interval = {cfg.run.output_interval} s exceeds run.duration = {cfg.run.duration} s: "
                 "at most one frame would be written; choose output_interval <= duration")
    frames = cfg.run.duration / cfg.run.output_interval
    if frames > MAX_FRAMES:
        e.append(f"run.output_interval = {cfg.run.output_interval:g} s with run.duration = {cfg.run.duration:g} s would "
                 f"write {frames:.3g} frames (at most {MAX_FRAMES:g}); choose a longer run.output_interval")
    if cfg.run.series_interval > 0 and cfg.run.duration / cfg.run.series_interval > MAX_SAMPLES:
        e.append(f"run.series_interval = {cfg.run.series_interval:g} s with run.duration = {cfg.run.duration:g} s would "
                 f"sample the series {cfg.run.duration / cfg.run.series_interval:.3g} times (at most "
                 f"{MAX_SAMPLES:g}); choose a longer run.series_interval")
    if cfg.run.series_interval > cfg.run.output_interval:
        e.append(f"run.series_interval = {cfg.run.series_interval} s exceeds run.output_interval = "
                 f"{cfg.run.output_interval} s: series must be sampled at least once per frame")
    d = cfg.particles.diameter
    if cfg.scene.kind == "block":
        for k in ("length", "width", "height"):
            if getattr(cfg.scene, k) < d:
                e.append(f"scene.{k} = {getattr(cfg.scene, k)} m is smaller than particles.diameter = {d} m: "
                         "no particle fits")
    if cfg.scene.kind == "grid" and not (cfg.grid.file or cfg.grid.surface_file):
        e.append('scene.kind = "grid" needs grid.file (or grid.surface_file with grid.bed_file)')
    if cfg.scene.kind == "grid" and not cfg.grid.file and cfg.grid.surface_file and not (cfg.grid.bed_file or cfg.grid.base_file):
        e.append("grid.surface_file without grid.file needs grid.bed_file or grid.base_file (the ice base)")
    if cfg.scene.kind == "block" and cfg.bed.kind == "flat" and cfg.bed.z > cfg.scene.base_z + 1e-6:
        e.append(f"bed.z = {cfg.bed.z:g} m lies above the block's base (scene.base_z = {cfg.scene.base_z:g} m, "
                 f"{where('bed.z', 'scene.base_z')}): the bed would cut into the ice; make bed.z <= scene.base_z")
    if cfg.bed.kind == "grid" and cfg.scene.kind == "block":
        e.append('bed.kind = "grid" needs a gridded bed: scene.kind = "terminus" or "grid" (use bed.kind = "flat" for a block)')
    if cfg.scene.kind == "terminus":
        t = cfg.terminus
        if t.grid_spacing > d:
            e.append(f"terminus.grid_spacing = {t.grid_spacing} m is coarser than particles.diameter = {d} m: "
                     "the rasterised surface would be coarser than the particles")
        u = cfg.undercut
        if u.front_depth > 0 and u.front_height <= 0:
            e.append("undercut.front_depth > 0 needs undercut.front_height > 0 (the notch's height above the bed)")
        if u.front_depth >= cfg.scene.length:
            e.append(f"undercut.front_depth = {u.front_depth} m reaches the upstream edge (scene.length = {cfg.scene.length} m)")
        if u.front_base + u.front_height >= t.front_thickness and u.front_depth > 0:
            e.append(f"undercut.front_base + front_height = {u.front_base + u.front_height} m cuts through the whole "
                     f"front (terminus.front_thickness = {t.front_thickness} m)")
        if u.plume_y and (u.plume_width <= 0 or u.plume_depth <= 0 or u.plume_height <= 0):
            e.append("undercut.plume_y is set: plume_width, plume_depth and plume_height must all be > 0")
        for y in u.plume_y:
            if not (0 <= y <= cfg.scene.width):
                e.append(f"undercut.plume_y entry {y} m lies outside the domain 0..scene.width = {cfg.scene.width} m")
        if u.plume_base + u.plume_height >= t.front_thickness and u.plume_y:
            e.append(f"undercut.plume_base + plume_height = {u.plume_base + u.plume_height} m cuts through the whole front")
        if t.groove_depth > 0 and t.groove_width > t.groove_spacing:
            e.append(f"terminus.groove_width = {t.groove_width} m exceeds terminus.groove_spacing = {t.groove_spacing} m")
    if cfg.boundary.fix_upstream >= _domain_length(cfg):
        e.append(f"boundary.fix_upstream = {cfg.boundary.fix_upstream} m fixes the whole domain (length {_domain_length(cfg)} m)")
    if cfg.particles.anchor == "hidem_v2" and (cfg.scene.kind != "grid" or cfg.particles.lattice != "fcc"):
        e.append(f"particles.anchor = \"hidem_v2\" places HiDEM v2.1.1's FCC lattice on its raster: it needs "
                 f"scene.kind = \"grid\" and particles.lattice = \"fcc\", not {cfg.scene.kind!r} and "
                 f"{cfg.particles.lattice!r}")
    if abs(cfg.bed.contact_offset) >= 0.5 * cfg.sphere_diameter:
        e.append(f"bed.contact_offset = {cfg.bed.contact_offset} m: allowed |offset| < the particle radius "
                 f"({0.5 * cfg.sphere_diameter:g} m, half of particles.diameter)")
    if cfg.particles.hidem_limits and cfg.particles.anchor != "hidem_v2":
        e.append(f"particles.hidem_limits = true cuts the lattice where HiDEM v2.1.1's ends (below -3 b, above "
                 f"(hidem_size - 1/2) b): it needs particles.anchor = \"hidem_v2\" (HiDEM's planes), not "
                 f"{cfg.particles.anchor!r} ({where('particles.hidem_limits', 'particles.anchor')})")
    if cfg.contact.law == "hidem_v2" and cfg.bed.kind != "none" and cfg.bed.contact != "spring":
        e.append(f"contact.law = \"hidem_v2\" (HiDEM's pair force) has no particle-bed form: it needs bed.contact = "
                 f"\"spring\" (HiDEM's bed) or bed.kind = \"none\", not bed.contact = {cfg.bed.contact!r} "
                 f"({where('contact.law', 'bed.contact')})")
    if cfg.bonds.weak_file and cfg.bonds.porosity > 0:
        e.append(f"bonds.weak_file = {cfg.bonds.weak_file!r} lists the weak bonds and bonds.porosity = "
                 f"{cfg.bonds.porosity} would draw them at random: set one of them (porosity = 0 with a file)")
    if (cfg.bonds.porosity > 0 or cfg.bonds.weak_file) and cfg.bonds.weak_young >= cfg.ice.young:
        e.append(f"bonds.weak_young = {cfg.bonds.weak_young:g} Pa is not weaker than ice.young = {cfg.ice.young:g} Pa")
    if cfg.damping.mode == "viscous" and cfg.damping.pair_ratio > 1.0:
        e.append(f"damping.pair_ratio = {cfg.damping.pair_ratio} is overdamped (> 1); the seed asks for slightly underdamped pairs")
    return e


def _domain_length(cfg: Config) -> float:
    return cfg.scene.length if cfg.scene.kind != "grid" else math.inf


# --------------------------------------------------------------------------
# TOML output
# --------------------------------------------------------------------------

def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {v!r} as TOML")


def dump_toml(data: dict) -> str:
    """Write a ``{section: {key: scalar or list}}`` mapping as TOML text."""
    lines = []
    for sec, table in data.items():
        lines.append(f"[{sec}]")
        for k, v in table.items():
            lines.append(f"{k} = {_toml_value(v)}")
        lines.append("")
    return "\n".join(lines)
