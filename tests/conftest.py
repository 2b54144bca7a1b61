"""Shared test helpers.

Tiers: plain unit tests (no YADE, milliseconds); ``yade`` tests run small
blocks in YADE subprocesses (seconds); ``slow`` validation (minutes, run by
``make validate``).
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


@pytest.fixture
def make_config():
    """load_config with --set style overrides: make_config("scene.length=10", ...)."""
    from glacier_setup.config import load_config

    def _make(*overrides, path=None):
        return load_config(path, list(overrides))

    return _make
