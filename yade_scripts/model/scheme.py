"""The model's declared scheme: which engine runs where in a YADE step, in one literal list.

:data:`SCHEME` is the only place the engine order is written. The scene
(``O.engines``), ``hidem check --engines``, the engine table in docs/model.md
and the checkpoint's list of terms are all derived from it. Each row is
``(group, slot, term)``: the term (a module of :mod:`yade_scripts.model.terms`
whose ``TERM`` is its class) puts zero or more labelled engines into that slot
(:meth:`~yade_scripts.model.terms.base.Term.engines_for`), depending on the
configuration. Adding a term is one module and its rows here.

The groups follow a YADE step (``Scene::moveToNextTimeStep`` runs
``O.engines`` in order, then advances ``O.iter`` and ``O.time``):

* ``start``: updaters that change the state the step starts from (velocity
  damping in the "velocity_update" scheme, the combined breakage rule). They
  see positions x_n, half-step velocities v_(n-1/2), t_n = ``O.time``.
* ``monitors``: the health checks, the output (series and frames) and the
  phase switch; they read the same state and change no force.
* ``forces``: YADE's force reset, collider and interaction loop, then the
  force terms (pair damping as a force, buoyancy, the bed spring, drag).
* ``integrator``: NewtonIntegrator (leapfrog, gravity, non-viscous damping).
"""
from __future__ import annotations

import importlib

#: (group, slot, term): the engine order of a step (see the module docstring)
SCHEME = (
    ("start", "pair_damping", "damping"),          # damping.scheme = "velocity_update"
    ("start", "rotational_drag", "drag"),          # drag.rotational, after a start-of-step damping
    ("start", "damped_pairs", "damping"),
    ("start", "breakage", "breakage"),
    ("monitors", "health", "health"),
    ("monitors", "output", "output"),
    ("monitors", "phase", "phase"),
    ("forces", "force_reset", "contacts"),
    ("forces", "collider", "contacts"),
    ("forces", "contacts", "contacts"),
    ("forces", "contact_law", "contacts"),       # contact.law = "hidem_v2": HiDEM's pair force (Python engines)
    ("forces", "pair_damping", "damping"),         # damping.scheme = "force"
    ("forces", "rotational_drag", "drag"),         # drag.rotational, after the damping force (or alone)
    ("forces", "buoyancy", "buoyancy"),
    ("forces", "bed_spring", "bed"),
    ("forces", "drag_zones", "drag"),
    ("forces", "drag_levels", "drag"),
    ("forces", "boundary", "boundary"),            # boundary.upstream = "dashpot": the absorbing upstream face
    ("integrator", "newton", "integrator"),
)

GROUPS = ("start", "monitors", "forces", "integrator")


def term_names() -> list[str]:
    """The terms in the order of their first slot (the checkpoint's term list)."""
    return list(dict.fromkeys(term for _, _, term in SCHEME))


def term_class(name: str):
    """The class of term ``name`` (``yade_scripts.model.terms.<name>.TERM``)."""
    return importlib.import_module(f"{__package__}.terms.{name}").TERM


def slots() -> list[tuple[str, str, str]]:
    """The rows of :data:`SCHEME` (a copy)."""
    return list(SCHEME)


def table_markdown(rows) -> str:
    """A markdown table of engine rows (``EngineInfo`` with ``group``): the docs' engine table."""
    out = ["| group | label | YADE class | every | what it does |", "|---|---|---|---|---|"]
    for e in rows:
        every = "time" if not e.period else str(e.period)
        what = e.what.replace("|", "\\|")
        out.append(f"| {e.group} | `{e.label}` | {e.cls} | {every} | {what} |")
    return "\n".join(out)
