"""The compiled engines of HiDEM on YADE (``libhidemEngines.so``) and how YADE finds them.

``build.sh VENV`` (run by ``setup.sh`` as ``yade_scripts/model/plugin/build.sh .venv``) compiles the C++ classes
against Debian's YADE 2023.02a and installs a YADE *prefix*, ``VENV/yade-prefix``, whose plugin folder
``lib/x86_64-linux-gnu/yade-double/`` mirrors Debian's with symlinks and holds ``hidem/libhidemEngines.so``. YADE
computes its plugin folder from the environment variable ``YADE_PREFIX`` when it is imported and loads every
``lib*.so`` below it, so with the variable set the classes are ordinary YADE classes:

* a plain YADE user::

      YADE_PREFIX=/path/to/repo/.venv/yade-prefix yade script.py

  (``yade -x script.py`` to exit after it); the script then uses ``Law2_ScGeom6D_CohFrictPhys_HidemBeam``,
  ``Law2_ScGeom_MindlinPhys_HidemMindlin``, ``HidemBedGrid``, ``HidemBuoyancy``, ``HidemZonedDrag`` and
  ``HidemBedSpring`` like any YADE class (see README.md in this folder);
* from Python, before anything imports yade::

      from yade_scripts.model import plugin
      ok, why = plugin.status()
      if ok:
          plugin.activate()        # sets os.environ["YADE_PREFIX"]
      import yade                  # (or yade_scripts.model.yadeenv.load_yade)

A scene saved with these classes (``O.save``) loads only in a process where the plugin is loaded.

Nothing here imports yade.
"""
from __future__ import annotations

import json
import os
import sys
from pathlib import Path

#: this folder, and the project's root (yade_scripts/model/plugin -> root)
HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
LIBPATH = "lib/x86_64-linux-gnu/yade-double"
LIBRARY = "libhidemEngines.so"
YADE_LIB = Path("/usr/lib/x86_64-linux-gnu/yade-double")
#: the classes the library registers
CLASSES = ("Law2_ScGeom6D_CohFrictPhys_HidemBeam", "Law2_ScGeom_MindlinPhys_HidemMindlin",
           "Law2_ScGeom_FrictPhys_HidemContact", "HidemBedGrid",
           "HidemBuoyancy", "HidemZonedDrag", "HidemBedSpring", "HidemDashpot")


def _venv_candidates() -> list[Path]:
    out = []
    env = os.environ.get("HIDEM_PLUGIN_VENV")
    if env:
        out.append(Path(env))
    out.append(ROOT / ".venv")
    out.append(Path(sys.prefix))
    return out


def _venv() -> Path | None:
    """The folder build.sh was given (the one with yade-plugin/stamp.json): $HIDEM_PLUGIN_VENV, ROOT/.venv, sys.prefix."""
    for v in _venv_candidates():
        if (v / "yade-plugin" / "stamp.json").is_file():
            return v
    return None


def stamp() -> dict | None:
    """build.sh's stamp (YADE version, compiler, flags, ABI result), or None if the plugin was never built."""
    v = _venv()
    if v is None:
        return None
    try:
        return json.loads((v / "yade-plugin" / "stamp.json").read_text())
    except (OSError, ValueError):
        return None


def status() -> tuple[bool, str]:
    """(ok, reason): whether the plugin is built, passed its ABI check and still matches the installed YADE."""
    st = stamp()
    if st is None:
        return False, "not built (run yade_scripts/model/plugin/build.sh .venv)"
    if not st.get("ok"):
        return False, str(st.get("reason", "not built"))
    lib = Path(st["plugin"])
    if not lib.exists():
        return False, f"{lib} is missing (run yade_scripts/model/plugin/build.sh again)"
    for name, (size, mtime) in st.get("yade_libs", {}).items():
        try:
            s = (YADE_LIB / name).stat()
        except OSError:
            return False, f"{YADE_LIB / name} is missing"
        if s.st_size != size or int(s.st_mtime) != mtime:
            return False, f"YADE changed since the plugin was built ({name}); run build.sh again"
    return True, (f"built for YADE {st.get('yade_version')} ({st.get('yade_deb')}) with {st.get('compiler')}, "
                  f"ABI check passed on {st.get('abi', {}).get('classes')} classes")


def prefix() -> str | None:
    """The YADE prefix that loads the plugin (for YADE_PREFIX), or None when the plugin is not usable."""
    ok, _ = status()
    return str(stamp()["prefix"]) if ok else None


def activate() -> str:
    """Point YADE at the plugin: set os.environ["YADE_PREFIX"] (before yade is imported); returns the prefix.

    Raises RuntimeError when the plugin is not usable (the reason from :func:`status`), or when yade is already
    imported in this process without this prefix (YADE reads its plugin folder once, at import).
    """
    ok, why = status()
    if not ok:
        raise RuntimeError(f"the HiDEM plugin is not usable: {why}")
    pre = str(stamp()["prefix"])
    if "yade" in sys.modules:
        lib_dir = getattr(getattr(sys.modules["yade"], "config", None), "libDir", None)
        if lib_dir is None or os.path.realpath(lib_dir) != os.path.realpath(os.path.join(pre, LIBPATH)):
            raise RuntimeError("yade is already imported without the HiDEM plugin's prefix (plugin folder "
                               f"{lib_dir}); call plugin.activate() before anything imports yade")
        return pre
    os.environ["YADE_PREFIX"] = pre
    return pre


def loaded() -> bool:
    """Whether the plugin's classes are registered in this process (only meaningful after import yade)."""
    mod = sys.modules.get("yade")
    if mod is None:
        return False
    wrapper = getattr(mod, "wrapper", None)
    return all(hasattr(wrapper, c) for c in CLASSES) if wrapper is not None else False
