"""Glacier geometry, lattices, bonds, configuration and the model's numpy physics.

No YADE import anywhere in this package: YADE is imported only in yade_scripts,
so everything here runs and is unit-tested in plain Python.
"""
from .config import Config, ConfigError, load_config  # noqa: F401  (the public entry points)

__version__ = "0.2.0"
