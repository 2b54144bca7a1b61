"""The YADE side: scene builder, engines, the two-phase run, CLI and sweeps.

Only this package imports yade, and only lazily (inside functions), so that
``hidem check`` / ``hidem post`` and the unit tests never load YADE.
"""
