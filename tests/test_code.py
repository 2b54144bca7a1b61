"""Static checks of the code itself (no YADE): names that do not exist, imports nobody uses."""
from __future__ import annotations

import subprocess
import sys

from conftest import ROOT


def test_pyflakes_finds_no_undefined_or_unused_names():
    """pyflakes over every package, the benchmarks and the tests: undefined names are bugs waiting for the branch
    that reaches them (re-exports of the package interfaces in __init__ files are intended)."""
    paths = [d for d in ("glacier_setup", "yade_scripts", "postprocess", "benchmarks", "tests", "examples")
             if (ROOT / d).is_dir()]
    p = subprocess.run([sys.executable, "-m", "pyflakes", *paths], cwd=ROOT, capture_output=True, text=True)
    assert not p.stderr.strip(), p.stderr
    intended = ("__init__.py", "yadeenv.py")  # package re-exports; importing yade.wrapper to load YADE
    problems = [ln for ln in p.stdout.splitlines()
                if not (ln.split(":")[0].endswith(intended) and "imported but unused" in ln)]
    assert not problems, "\n".join(problems)
