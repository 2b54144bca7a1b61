"""Glacier geometry, lattices, bonds, configuration and the model's numpy physics.

No YADE import anywhere in this package: everything here runs and is tested
in plain Python (see the developers' guide, "Keep YADE at the edge").
"""
from .config import Config, ConfigError, load_config  # noqa: F401  (the public entry points)

__version__ = "0.1.0"
