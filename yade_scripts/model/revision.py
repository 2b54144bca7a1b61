"""Revisions of what the model computes: a number that changes when a fix changes trajectories.

A configuration's sha256 says what a run was asked to compute; this number says which version of the model's
stepping computed it. Every run folder's manifest carries it (``model_revision``; a folder without it is
revision 1), a resumed run keeps the oldest revision that stepped it, and a branch takes its parent's when older.
Results kept beyond their folders (the seed study's member archive) are compared with it: a run of an older
revision stands only where :data:`UNAFFECTED` of every later revision says the change could not alter it.

Revisions
---------
1. Everything before the fix of revision 2.
2. An engine's pause (the settle -> fracture switch, for the runner) ends Simulation.advance after its whole
   step. Before, YADE's ``O.pause()`` let advance() return while the switch step was still running, and the
   runner drained the beam law's break records while that step appended to them: bonds broken in that step
   could be lost from the damped pairs (their contacts went undamped) and the trajectory depended on timing.
   A run in which no bond ever broke had no records to lose: it is unaffected.
"""
from __future__ import annotations

#: the model revision of this code
MODEL_REVISION = 2

#: revision -> (what it changed, in a few words; which earlier results it leaves alone, in words; the test of
#: that on a result's numbers: a dict with at least ``broken_bonds``)
UNAFFECTED = {
    2: ("the pause at the phase switch raced the switch step's bond breaks", "the runs that broke no bond",
        lambda rec: rec.get("broken_bonds") == 0),
}


def of_manifest(manifest: dict) -> int:
    """The revision a run folder's manifest records (1 when it predates the key)."""
    return int(manifest.get("model_revision", 1))


def still_valid(revision: int, result: dict) -> tuple[bool, str]:
    """Whether a result computed at ``revision`` stands for this code, and why not (or what carried it)."""
    revision = int(revision)
    if revision == MODEL_REVISION:
        return True, ""
    if revision > MODEL_REVISION:
        return False, f"computed at model revision {revision}, newer than this code's {MODEL_REVISION}"
    for r in range(revision + 1, MODEL_REVISION + 1):
        what, _, unaffected = UNAFFECTED[r]
        if not unaffected(result):
            return False, f"computed at model revision {revision}, before revision {r} ({what})"
    return True, f"computed at model revision {revision}; later revisions cannot have changed it"
