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


def test_the_commands_run_numpy_on_one_blas_thread_unless_asked():
    """`hidem` and `python -m yade_scripts.studies` set OPENBLAS_NUM_THREADS=1 before numpy loads OpenBLAS (the
    seed report took 13.6 min instead of 42 s beside two runs with OpenBLAS's own threads), and keep a value the
    user set."""
    import os

    probe = ("import os, runpy, sys\nsys.argv = ['x', '--help']\n"
             "try:\n    runpy.run_module(MOD, run_name='__main__')\n"
             "except SystemExit:\n    pass\nprint('BLAS', os.environ.get('OPENBLAS_NUM_THREADS'))")
    for mod in ("yade_scripts.app.cli", "yade_scripts.studies"):
        for given, expected in ((None, "1"), ("2", "2")):
            env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
            if given is not None:
                env["OPENBLAS_NUM_THREADS"] = given
            p = subprocess.run([sys.executable, "-c", f"MOD = {mod!r}\n" + probe], cwd=ROOT, capture_output=True,
                               text=True, env=env, timeout=120)
            assert f"BLAS {expected}" in p.stdout, (mod, given, p.stdout[-500:], p.stderr[-2000:])
