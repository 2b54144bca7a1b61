"""Glacier geometry, lattices, bonds, configuration and the model's numpy physics.

No YADE import anywhere in this package: everything here runs and is tested
in plain Python: YADE is imported only in yade_scripts, so everything here is unit-testable without it.
"""
from .config import Config, ConfigError, load_config  # noqa: F401  (the public entry points)

__version__ = "0.1.0"
