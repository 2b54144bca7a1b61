"""The run folder: the results contract every tool relies on (no YADE here).

A run folder ``DIR`` holds::

    config.resolved.toml   the validated configuration, every key
    manifest.json          status, completed flag, sizes, dt, timings, versions, git commit, seed
    log.txt                the run's log
    run.h5                 results (HDF5), see below
    checkpoint.json        names the newest checkpoint_NNNNNNNNN/ and the one before it (resumable runs)

``run.h5`` (SI units, every dataset has a ``units`` attribute):

* root attributes ``completed``, ``status``, ``dt``, ``sea_level``,
  ``particle_diameter``, ``config`` (resolved TOML text), ``n_frames``;
* ``/particles/position0`` (N,3) m, ``radius`` (N) m, ``mass`` (N) kg,
  ``fixed`` (N) bool;
* ``/bonds/pairs`` (M,2), ``length0`` (M) m, ``broken_time`` (M) s (NaN: intact),
  ``weak`` (M) bool (made weak at set-up, ``bonds.porosity``), ``broken_cause``
  (M) int8 (0 intact, 1 the breakage rule, 2 YADE's tension limit, 3 its shear
  cohesion, 4 cut before the run, 5 unrecorded; attribute ``codes``) and
  ``broken_load_ratio`` (M) float32, (eps + w rot) / eps_c at breakage (NaN:
  intact or a break by YADE's own limits; runs written before 2026-12-24 have
  neither);
* ``/geometry/x`` (nx) m, ``y`` (ny) m and the (ny, nx) rasters ``surface``,
  ``base``, ``bed`` (m), ``friction`` (Pa s m^-1) and ``mask`` (1: ice) of the
  scene the particles were placed in (post-processing reads the bed from here,
  it never rebuilds the scene from the configuration);
* ``/series/time`` s, ``kinetic_energy`` J, ``broken_bonds`` (cumulative
  count), ``max_speed`` m/s, ``step``;
* ``/frames/NNNNNN`` (time order) with attribute ``time`` and datasets
  ``position`` (N,3) m, ``velocity`` (N,3) m/s, ``orientation`` (N,4) 1
  (unit quaternions w, x, y, z, the rotation since bonding; frames written
  before 2026-12-24 and a failed run's last-good frame have none),
  ``bond_strain`` (M) 1, ``bond_broken`` (M) bool.

Crash safety: while a run is going, frames are written as separate files
``frames/NNNNNN.h5`` and the static arrays as ``static.h5``, each created
under a temporary name and renamed into place; ``run.h5`` is then a small
index (series, attributes and HDF5 external links to those files) that is
itself replaced atomically after every frame. A SIGKILL at any moment
therefore leaves a readable ``run.h5`` up to its last published frame. A
finished run (completed or failed) is consolidated into one self-contained
``run.h5`` (again written aside and renamed), and the helper files are
removed. ``manifest.json`` is replaced atomically too and says
``completed: true`` only after the consolidated file is in place.
"""
from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import numpy as np

from glacier_setup.physics import BREAK_CAUSES, cause_counts

UNITS = {
    "position0": "m", "radius": "m", "mass": "kg", "fixed": "1", "pairs": "1", "length0": "m",
    "broken_time": "s", "time": "s", "kinetic_energy": "J", "broken_bonds": "1", "max_speed": "m s^-1",
    "step": "1", "position": "m", "velocity": "m s^-1", "orientation": "1", "bond_strain": "1", "bond_broken": "1",
    "dissipated_viscous": "J", "weak": "1", "x": "m", "y": "m", "surface": "m", "base": "m", "bed": "m",
    "friction": "Pa s m^-1", "mask": "1", "broken_cause": "1", "broken_load_ratio": "1",
}

SERIES_KEYS = ("time", "step", "kinetic_energy", "broken_bonds", "max_speed")

#: the per-bond arrays the run writes with every frame (the bond ledger), with their dtypes: when each bond broke
#: (s, NaN: intact), what broke it (codes of :data:`glacier_setup.physics.BREAK_CAUSES`) and its load at breakage
#: ((eps + w rot) / eps_c, NaN: intact or not evaluated)
BOND_RECORDS = {"broken_time": float, "broken_cause": np.int8, "broken_load_ratio": np.float32}


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and rename (atomic on POSIX)."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    with open(tmp, "w", encoding="utf-8") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def write_manifest(run_dir: Path, manifest: dict) -> None:
    atomic_write_text(Path(run_dir) / "manifest.json", json.dumps(manifest, indent=2, sort_keys=True, default=_json))


def read_manifest(run_dir: Path) -> dict:
    p = Path(run_dir) / "manifest.json"
    with open(p, encoding="utf-8") as fh:
        return json.load(fh)


def _json(o):
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, (np.floating,)):
        return float(o)
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"not JSON serialisable: {type(o)}")


def _dataset(group, name, data, **kw):
    ds = group.create_dataset(name, data=data, **kw)
    ds.attrs["units"] = UNITS.get(name, "1")
    return ds


def _h5_atomic(path: Path, fill) -> None:
    """Create an HDF5 file by ``fill(h5file)`` under a temporary name, then rename it into place."""
    import h5py

    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    with h5py.File(tmp, "w") as f:
        fill(f)
    with open(tmp, "rb+") as fh:
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def _copy_group(src):
    """A filler for _h5_atomic that copies HDF5 group ``src`` (attributes and members) into the new file."""
    def fill(g):
        for k, v in src.attrs.items():
            g.attrs[k] = v
        for k in src:
            src.copy(k, g)
    return fill


class RunWriter:
    """Writes ``run.h5`` crash-safely (see the module docstring).

    Parameters
    ----------
    run_dir : folder of the run
    attrs : root attributes (dt, sea_level, particle_diameter, config, ...)
    static : dict with position0, radius, mass, fixed (particles) and pairs, length0 (bonds)
    """

    def __init__(self, run_dir: Path, attrs: dict, static: dict | None = None):
        self.dir = Path(run_dir)
        self.attrs = dict(attrs)
        self.frames_dir = self.dir / "frames"
        self.frames: list[tuple[int, float]] = []
        if static is not None:
            self.frames_dir.mkdir(parents=True, exist_ok=True)
            self._write_static(static)

    def _write_static(self, static: dict) -> None:
        def fill(f):
            p = f.create_group("particles")
            for k in ("position0", "radius", "mass", "fixed"):
                _dataset(p, k, static[k])
            b = f.create_group("bonds")
            for k in ("pairs", "length0", "weak"):
                if k in static:
                    _dataset(b, k, static[k])
            if "geometry" in static:
                g = f.create_group("geometry")
                for k, v in static["geometry"].items():
                    _dataset(g, k, v)

        _h5_atomic(self.dir / "static.h5", fill)

    def write_frame(self, index: int, time: float, arrays: dict, kind: str = "regular") -> None:
        """Write frame ``index`` (datasets position, velocity, orientation, bond_strain, bond_broken)."""
        def fill(f):
            f.attrs["time"] = float(time)
            f.attrs["kind"] = kind
            for k, v in arrays.items():
                _dataset(f, k, v, compression="gzip", compression_opts=1, shuffle=True)

        _h5_atomic(self.frames_dir / f"{index:06d}.h5", fill)
        self.frames = [fr for fr in self.frames if fr[0] < index] + [(index, float(time))]

    def unpack(self) -> list:
        """Make the folder writable again after consolidation (a run that goes on: extended or branched).

        A consolidated ``run.h5`` (a finished run) is split back into
        ``static.h5`` and ``frames/NNNNNN.h5`` (each written aside and renamed);
        an index ``run.h5`` is left as it is. Returns [(index, time)] of the frames.
        """
        import h5py

        self.frames_dir.mkdir(parents=True, exist_ok=True)
        path = self.dir / "run.h5"
        if (self.dir / "static.h5").exists() or not path.exists():
            self.frames = existing_frames(self.dir)
            return self.frames
        with h5py.File(path, "r") as f:
            def fill_static(g):
                f.copy("particles", g)
                if "geometry" in f:
                    f.copy("geometry", g)
                b = g.create_group("bonds")
                for k in f["bonds"]:
                    if k not in BOND_RECORDS:
                        f.copy(f"bonds/{k}", b)

            _h5_atomic(self.dir / "static.h5", fill_static)
            frames = []
            for name in sorted(f["frames"]):
                src = f["frames"][name]
                _h5_atomic(self.frames_dir / f"{name}.h5", _copy_group(src))
                frames.append((int(name), float(src.attrs["time"])))
        self.frames = frames
        return frames

    def copy_frames_from(self, parent: "RunData", count: int) -> None:
        """Take the first ``count`` frames of another run (a branch starts with its parent's history)."""
        names = parent.frame_names()[:count]
        for name in names:
            _h5_atomic(self.frames_dir / f"{int(name):06d}.h5", _copy_group(parent.h5["frames"][name]))
        self.frames = [(int(n), float(parent.h5["frames"][n].attrs["time"])) for n in names]

    def publish(self, series: dict, bonds: dict, status: str) -> None:
        """Replace run.h5 by an index linking static.h5 and the frames written so far (``bonds``: the ledger's
        per-bond arrays, :data:`BOND_RECORDS`)."""
        import h5py

        def fill(f):
            self._root(f, series, bonds, status, completed=False)
            f["particles"] = h5py.ExternalLink("static.h5", "/particles")
            with h5py.File(self.dir / "static.h5", "r") as st:
                names = list(st["bonds"])
                if "geometry" in st:
                    f["geometry"] = h5py.ExternalLink("static.h5", "/geometry")
            for k in names:
                f["bonds"][k] = h5py.ExternalLink("static.h5", f"/bonds/{k}")
            fr = f.create_group("frames")
            for idx, _ in self.frames:
                fr[f"{idx:06d}"] = h5py.ExternalLink(f"frames/{idx:06d}.h5", "/")

        _h5_atomic(self.dir / "run.h5", fill)

    def _root(self, f, series, bonds, status, completed):
        for k, v in self.attrs.items():
            f.attrs[k] = v
        f.attrs["completed"] = bool(completed)
        f.attrs["status"] = status
        f.attrs["n_frames"] = len(self.frames)
        s = f.create_group("series")
        for k, v in series.items():
            _dataset(s, k, np.asarray(v))
        b = f.require_group("bonds")
        for k in BOND_RECORDS:
            if k in bonds:
                _dataset(b, k, np.asarray(bonds[k], dtype=BOND_RECORDS[k]))
        if "broken_cause" in b:
            b["broken_cause"].attrs["codes"] = ", ".join(f"{k} {name}" for k, name in enumerate(BREAK_CAUSES))

    def finalize(self, series: dict, bonds: dict, status: str, completed: bool) -> None:
        """Consolidate everything into one self-contained run.h5 and remove the helper files."""
        import h5py

        def fill(f):
            self._root(f, series, bonds, status, completed)
            with h5py.File(self.dir / "static.h5", "r") as st:
                st.copy("particles", f)
                if "geometry" in st:
                    st.copy("geometry", f)
                for k in st["bonds"]:
                    st.copy(f"bonds/{k}", f["bonds"])
            fr = f.create_group("frames")
            for idx, _ in self.frames:
                with h5py.File(self.frames_dir / f"{idx:06d}.h5", "r") as src:
                    g = fr.create_group(f"{idx:06d}")
                    for k, v in src.attrs.items():
                        g.attrs[k] = v
                    for k in src:
                        src.copy(k, g)

        _h5_atomic(self.dir / "run.h5", fill)
        shutil.rmtree(self.frames_dir, ignore_errors=True)
        try:
            (self.dir / "static.h5").unlink()
        except FileNotFoundError:
            pass


# --------------------------------------------------------------------------
# Reading
# --------------------------------------------------------------------------

def existing_frames(run_dir: Path) -> list:
    """[(index, time)] of the frame files frames/NNNNNN.h5 that can be read."""
    import h5py

    out = []
    for p in sorted((Path(run_dir) / "frames").glob("*.h5")):
        try:
            with h5py.File(p, "r") as f:
                out.append((int(p.stem), float(f.attrs["time"])))
        except (OSError, ValueError, KeyError):
            continue
    return out


class FolderError(ValueError):
    """A folder that is not a usable run folder (missing, empty, foreign, incomplete); one line, exit 2."""


#: what ``hidem run`` writes at the top of a run folder (glob patterns): ``--force`` removes only these
RUN_FOLDER_ENTRIES = ("config.resolved.toml", "manifest.json", "log.txt", "run.h5", "static.h5", "checkpoint.json",
                      "checkpoint_*", "frames", "post", ".pid", ".*.tmp*")


def _foreign_entries(path: Path, patterns) -> list[str]:
    """Names in folder ``path`` that match none of ``patterns``."""
    from fnmatch import fnmatch

    return sorted(e.name for e in path.iterdir() if not any(fnmatch(e.name, pat) for pat in patterns))


def _describe(names: list[str]) -> str:
    shown = ", ".join(names[:5]) + (f" and {len(names) - 5} more" if len(names) > 5 else "")
    return f"{len(names)} entr{'y' if len(names) == 1 else 'ies'} this tool did not write ({shown})"


def check_replaceable(path: Path, what: str, patterns=RUN_FOLDER_ENTRIES, marker=None) -> bool:
    """May this tool write (and, for a run folder, delete) ``path`` as a ``what`` folder?

    Allowed: ``path`` does not exist, is an empty folder, or is a folder whose
    every top-level entry matches ``patterns`` (what the tool itself writes
    there) and, if ``marker(path)`` is given, that says the folder is one of
    its own (a run folder: its manifest is a run manifest). Anything else
    raises :class:`FolderError` with one line naming what is in it; nothing is
    deleted that the tool did not write. Returns True when the folder exists
    and holds something (so the caller replaces it).
    """
    path = Path(path)
    if not path.exists() and not path.is_symlink():
        return False
    if not path.is_dir():
        raise FolderError(f"{path}: exists and is not a folder; give a new or empty folder for the {what}")
    try:
        entries = list(path.iterdir())
    except OSError as exc:
        raise FolderError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    if not entries:
        return False
    foreign = _foreign_entries(path, patterns)
    if foreign:
        raise FolderError(f"{path}: not a {what} of this tool, refusing to overwrite it: it holds "
                          f"{_describe(foreign)}; give a new or empty folder")
    if marker is not None and not marker(path):
        raise FolderError(f"{path}: not a {what} of this tool (its manifest.json is not a run manifest), "
                          "refusing to overwrite it; give a new or empty folder")
    return True


def check_writable(path: Path, what: str, folder: bool = True) -> None:
    """Raise FolderError (one line) unless ``path`` can be written as a ``what``: a folder to create or write into
    (``folder``) or a file to create or replace.

    The nearest existing ancestor must be a folder this process may write into (``os.access``; a read-only
    mount is refused even for root); an existing ``path`` must be a folder (``folder``) or not one.
    """
    path = Path(path)
    if path.exists():
        if folder and not path.is_dir():
            raise FolderError(f"{path}: exists and is not a folder; give a new or empty folder for the {what}")
        if not folder and path.is_dir():
            raise FolderError(f"{path}: is a folder; give a file name for the {what}")
        target = path if folder else path.parent
    else:
        target = path.parent
    while not target.exists() and target != target.parent:
        target = target.parent
    if not target.is_dir():
        raise FolderError(f"{path}: cannot be created for the {what}: {target} is a file, not a folder; "
                          "give a path in a folder")
    if not os.access(target, os.W_OK | os.X_OK):
        raise FolderError(f"{path}: cannot write the {what} there: {target} is read-only or not writable for this "
                          "user; give a path in a writable folder")
    if not folder and path.exists() and not os.access(path, os.W_OK):
        raise FolderError(f"{path}: cannot replace the {what}: the file is read-only; give another file name")


def is_run_manifest(path: Path) -> bool:
    """True if ``path`` has no manifest.json yet (a run that stopped while building) or a run manifest:
    a JSON object with ``status`` and ``completed``, as every run writes."""
    p = Path(path) / "manifest.json"
    if not p.exists():
        return True
    try:
        m = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(m, dict) and "status" in m and "completed" in m


def remove_run_folder(path: Path) -> None:
    """Empty a run folder written by this tool (``hidem run --force``), after :func:`check_replaceable`."""
    path = Path(path)
    if not check_replaceable(path, "run folder", RUN_FOLDER_ENTRIES, is_run_manifest):
        return
    for e in path.iterdir():
        if e.is_dir() and not e.is_symlink():
            shutil.rmtree(e)
        else:
            e.unlink()


def write_pid(run_dir: Path) -> None:
    """Mark the folder as being run by this process (see run_alive)."""
    atomic_write_text(Path(run_dir) / ".pid", f"{os.getpid()}\n")


def run_alive(run_dir: Path) -> bool:
    """True if another live process is running this folder right now (its ``.pid``)."""
    try:
        pid = int((Path(run_dir) / ".pid").read_text().strip())
    except (OSError, ValueError):
        return False
    if pid == os.getpid():
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:  # a recycled pid belongs to another program: only count hidem/python processes
        cmd = Path(f"/proc/{pid}/cmdline").read_bytes().decode(errors="replace")
        return "yade_scripts" in cmd or "hidem" in cmd or "batch.py" in cmd
    except OSError:
        return True


class RunFolder:
    """One run folder, as every tool reads it: config, manifest, status, results, summary.

    ``config`` is the validated :class:`~glacier_setup.config.Config` of
    ``config.resolved.toml`` (no tool re-reads the TOML or re-encodes
    defaults); ``status`` is the manifest's, except that a run whose manifest
    still says "building"/"running" while no process runs it is "died";
    ``data()`` opens ``run.h5`` (:class:`RunData`); ``summary`` is
    ``post/summary.json`` (written by ``hidem post`` and by sweeps).
    Problems are :class:`FolderError` with one clear line.
    """

    SUMMARY = Path("post") / "summary.json"

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self._manifest = None
        self._config = None

    def __repr__(self) -> str:
        return f"RunFolder({str(self.path)!r})"

    # ---- what kind of folder
    def require(self, results: bool = False) -> "RunFolder":
        """Raise FolderError unless this is a run folder (with readable results if ``results``)."""
        p = self.path
        if not p.exists():
            raise FolderError(f"{p}: no such folder")
        if not p.is_dir():
            raise FolderError(f"{p}: not a folder")
        if not any(p.iterdir()):
            raise FolderError(f"{p}: empty folder, not a run folder")
        if not (p / "manifest.json").is_file():
            raise FolderError(f"{p}: not a run folder (no manifest.json)")
        self.manifest  # noqa: B018  (readable JSON)
        if results:
            if not (p / "run.h5").is_file():
                raise FolderError(f"{p}: the run has written no results yet (no run.h5; status {self.status!r})")
            try:
                with self.data() as rd:
                    if not rd.frame_names():
                        raise FolderError(f"{p}: run.h5 has no frames yet (status {self.status!r})")
            except OSError as exc:
                raise FolderError(f"{p}: run.h5 cannot be read ({exc})") from None
        return self

    @property
    def manifest(self) -> dict:
        if self._manifest is None:
            try:
                m = read_manifest(self.path)
            except FileNotFoundError:
                raise FolderError(f"{self.path}: not a run folder (no manifest.json)") from None
            except (OSError, ValueError) as exc:
                raise FolderError(f"{self.path}: manifest.json cannot be read ({exc})") from None
            if not isinstance(m, dict):
                raise FolderError(f"{self.path}: manifest.json holds a JSON {type(m).__name__}, not the object a run "
                                  "writes: not a run folder of this tool (or its manifest was overwritten)")
            self._manifest = m
        return self._manifest

    def reload(self) -> "RunFolder":
        self._manifest = None
        return self

    @property
    def config(self):
        """The run's validated configuration (raises FolderError if config.resolved.toml is missing or invalid)."""
        if self._config is None:
            from glacier_setup.config import ConfigError, load_config

            path = self.path / "config.resolved.toml"
            if not path.is_file():
                raise FolderError(f"{self.path}: no config.resolved.toml (not a run folder of this program)")
            try:
                self._config = load_config(path)
            except ConfigError as exc:
                raise FolderError(f"{self.path}: its configuration is not valid for this version: "
                                  f"{exc.errors[0]}") from None
        return self._config

    @property
    def alive(self) -> bool:
        return run_alive(self.path)

    @property
    def status(self) -> str:
        """completed | failed | interrupted | running | building | died (nobody runs it, it did not finish)."""
        st = str(self.manifest.get("status", "unknown"))
        if st in ("running", "building") and not self.alive:
            return "died"
        return st

    @property
    def completed(self) -> bool:
        return bool(self.manifest.get("completed"))

    @property
    def has_checkpoint(self) -> bool:
        """True if a checkpoint folder with both its files is there (see :meth:`checkpoints`)."""
        return bool(self.checkpoints()[0])

    def checkpoints(self) -> tuple[list[str], str]:
        """The checkpoint folders to resume from, newest first, and a note on ``checkpoint.json``.

        ``checkpoint.json`` names the newest (``latest``) and the one before it (``previous``); any other
        ``checkpoint_NNNNNNNNN`` folder present follows by step, newest first. Only folders holding both
        ``scene.yade`` and ``python.npz`` are listed (whether they are intact is for the loader to say). The
        note is "" when checkpoint.json was read, else what is wrong with it ("checkpoint.json is missing", ...).
        """
        names, note = [], ""
        ptr = self.path / "checkpoint.json"
        try:
            meta = json.loads(ptr.read_text(encoding="utf-8"))
            if not isinstance(meta, dict):
                raise ValueError("not a JSON object")
            names += [meta[k] for k in ("latest", "previous") if isinstance(meta.get(k), str)]
        except FileNotFoundError:
            note = "checkpoint.json is missing"
        except (OSError, ValueError) as exc:
            note = f"checkpoint.json cannot be read ({exc})"
        others = sorted((p.name for p in self.path.glob("checkpoint_*") if p.is_dir()), reverse=True)
        names += [n for n in others if n not in names]
        ok = [n for n in names if "/" not in n and (self.path / n / "scene.yade").is_file()
              and (self.path / n / "python.npz").is_file()]
        return ok, note

    def data(self) -> "RunData":
        return RunData(self.path)

    @property
    def summary_path(self) -> Path:
        return self.path / self.SUMMARY

    @property
    def summary(self) -> dict | None:
        try:
            return json.loads(self.summary_path.read_text())
        except (OSError, ValueError):
            return None

    def write_summary(self, summary: dict) -> Path:
        self.summary_path.parent.mkdir(exist_ok=True)
        atomic_write_text(self.summary_path, json.dumps(summary, indent=2))
        return self.summary_path


class RunData:
    """Read access to a run folder (run.h5 + manifest), linked or consolidated.

    Use as a context manager; ``frame(k)`` returns a dict of arrays.
    """

    def __init__(self, run_dir: str | Path):
        import h5py

        self.dir = Path(run_dir)
        self._config = None
        path = self.dir / "run.h5"
        if not path.exists():
            raise FileNotFoundError(f"{self.dir}: no run.h5 (is this a run folder?)")
        self.h5 = h5py.File(path, "r")
        try:
            m = read_manifest(self.dir)
            self.manifest = m if isinstance(m, dict) else {}
        except FileNotFoundError:
            self.manifest = {}

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        self.h5.close()

    @property
    def attrs(self) -> dict:
        return dict(self.h5.attrs)

    @property
    def config(self):
        """The run's validated configuration (see RunFolder.config)."""
        if self._config is None:
            self._config = RunFolder(self.dir).config
        return self._config

    def _bonds(self, name):
        return self.h5["bonds"][name][()]

    @property
    def pairs(self) -> np.ndarray:
        return self._bonds("pairs")

    @property
    def length0(self) -> np.ndarray:
        return self._bonds("length0")

    @property
    def broken_time(self) -> np.ndarray:
        return self.h5["bonds"]["broken_time"][()]

    @property
    def broken_cause(self) -> np.ndarray | None:
        """(M,) int8, what broke each bond (codes of :data:`glacier_setup.physics.BREAK_CAUSES`: 0 intact, 1 the
        breakage rule, 2 YADE's tension limit, 3 its shear cohesion, 4 cut before the run, 5 unrecorded); None
        in runs written before causes were recorded."""
        b = self.h5["bonds"]
        return b["broken_cause"][()] if "broken_cause" in b else None

    @property
    def broken_load_ratio(self) -> np.ndarray | None:
        """(M,) 1, each broken bond's load at breakage, (eps + w rot) / eps_c (NaN: intact, or broken by YADE's
        own limits); None in runs written before it was recorded."""
        b = self.h5["bonds"]
        return b["broken_load_ratio"][()].astype(float) if "broken_load_ratio" in b else None

    def cause_counts(self, idx=None) -> dict | None:
        """{cause name: broken bonds} over all bonds or the bond indices ``idx`` (causes with none left out); None
        in runs written before causes were recorded."""
        c = self.broken_cause
        if c is None:
            return None
        return cause_counts(c if idx is None else c[np.asarray(idx, dtype=np.int64)])

    @property
    def weak(self) -> np.ndarray:
        """(M,) bool, bonds made weak at set-up (bonds.porosity); all False in runs without porosity."""
        b = self.h5["bonds"]
        return b["weak"][()] if "weak" in b else np.zeros(len(self.pairs), dtype=bool)

    @property
    def position0(self) -> np.ndarray:
        return self.h5["particles"]["position0"][()]

    def geometry(self):
        """The scene's rasters (/geometry) as a :class:`glacier_setup.geometry.Geometry`; None in runs written
        before the group existed."""
        if "geometry" not in self.h5:
            return None
        from glacier_setup.geometry import Geometry

        g = {k: v[()] for k, v in self.h5["geometry"].items()}
        return Geometry(x=g["x"], y=g["y"], surface=g["surface"], base=g["base"], bed=g["bed"],
                        friction=g["friction"], mask=g["mask"].astype(bool))

    @property
    def fixed(self) -> np.ndarray:
        return self.h5["particles"]["fixed"][()]

    @property
    def mass(self) -> np.ndarray:
        return self.h5["particles"]["mass"][()]

    @property
    def radius(self) -> np.ndarray:
        return self.h5["particles"]["radius"][()]

    def series(self) -> dict:
        return {k: v[()] for k, v in self.h5["series"].items()}

    def frame_names(self) -> list[str]:
        return sorted(self.h5["frames"].keys()) if "frames" in self.h5 else []

    def frame_times(self) -> np.ndarray:
        return np.array([self.h5["frames"][n].attrs["time"] for n in self.frame_names()])

    def frame(self, k: int) -> dict:
        """Frame number ``k`` in time order (negative counts from the end)."""
        names = self.frame_names()
        g = self.h5["frames"][names[k]]
        out = {key: g[key][()] for key in g}
        out["time"] = float(g.attrs["time"])
        out["kind"] = str(g.attrs.get("kind", "regular"))
        return out
