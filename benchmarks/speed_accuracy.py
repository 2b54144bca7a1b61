"""Speed against accuracy: what to run, and running it (the report is benchmarks/perf_report.py).

Every knob is run on two scenes, the demo terminus (configs/demo.toml) and the
small block (configs/bench_block.toml), and compared with a reference run of the
same scene with everything exact: a small step (0.05 x the critical step on the
block, 0.1 x on the demo), the pair damping and the breakage check every step,
the drag zones re-binned every step, physical settling. Each knob is one change
from the shipped defaults (configs/defaults.toml, read when the plan is made and
written into every run's configuration, so a run keeps its meaning when the
defaults change; a run folder holding another configuration is run again).

Fracture in the demo is chaotic (a 0.1 % change of the step changes the broken
bonds by tens of percent), so the reference and the defaults are run as small
ensembles whose members differ only by such a perturbation of the step
(``ensemble`` runs); their spread is the noise floor every other setting is
judged against (postprocess.compare_runs).

The shipped engines are the compiled ones, which apply the pair damping, the
breakage rule, buoyancy and drag every step, so the plan charts what changes
there (the step, the settling, the damping's form, the particle size, the
domain). The Python engines (the readable reference) apply those terms every k
steps; their intervals are charted as a group of their own, each run setting
``model.engines = "python"``, and so is the earlier damping placement, which
only they have.

Stability maps run the failure cases on the block (a step beyond the critical
one, a very long breakage-check interval of the Python engines, too little
damping to settle) and record how the code stops.

    .venv/bin/python benchmarks/speed_accuracy.py [--runs runs/perf] [--jobs 1] [--only demo|block] [--dry-run]
    .venv/bin/python benchmarks/perf_report.py [--runs runs/perf] [--out docs/performance.md]
"""
from __future__ import annotations

import argparse
import json
import re
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from glacier_setup.config import load_config  # noqa: E402
from postprocess.runfolder import atomic_write_text  # noqa: E402

SCENES = {"demo": ROOT / "configs" / "demo.toml", "block": ROOT / "configs" / "bench_block.toml"}

#: everything exact: the damping, the breakage check and the zones every step, physical settling
EXACT = {"damping.mode": "viscous", "damping.interval": 1, "fracture.check_interval": 1, "drag.update_interval": 1,
         "buoyancy.update_interval": 1, "settle.mode": "physical"}
#: the reference step, a fraction of the critical step (the seed's 1e-4 s is 0.1 x critical at d = 2 m, the
#: block's size, and 0.02 x at the demo's d = 10 m, which would take about 2.5 h here)
REF_STEP = {"block": 0.05, "demo": 0.1}
#: relative perturbations of the step that make an ensemble (0.1 % each: the same physics, another trajectory)
PERTURB = (1.0, 1.001, 1.002, 1.003)
REF_MEMBERS = {"block": 2, "demo": 3}
#: the Python engines (the compiled ones, shipped, act every step and have no intervals)
PYTHON = {"model.engines": "python"}
DEFAULT_MEMBERS = 4


@dataclass
class Run:
    """One planned run: scene, group (a chart), label (a point), the overrides on top of the defaults."""

    scene: str
    group: str
    label: str
    over: dict = field(default_factory=dict)

    @property
    def id(self) -> str:
        return re.sub(r"[^A-Za-z0-9.=+-]+", "_", f"{self.scene}_{self.group}_{self.label}").strip("_")


def defaults_step() -> float:
    """The shipped run.dt_safety."""
    return load_config(None).run.dt_safety


def plan_scene(scene: str) -> list[Run]:
    """Every run of one scene (see the module docstring)."""
    s0 = defaults_step()
    ref = dict(EXACT, **{"run.dt": "auto", "run.dt_safety": REF_STEP[scene]})
    runs = [Run(scene, "reference", f"member {k}", dict(ref, **{"run.dt_safety": round(REF_STEP[scene] * PERTURB[k], 6)}))
            for k in range(REF_MEMBERS[scene])]
    runs += [Run(scene, "defaults", f"member {k}", {"run.dt_safety": round(s0 * PERTURB[k], 6)})
             for k in range(DEFAULT_MEMBERS)]
    steps = sorted({0.1, 0.25, 0.5, 0.9} - {s0})
    runs += [Run(scene, "time step", f"x{s}", {"run.dt_safety": s}) for s in steps]
    runs += [Run(scene, "time step, damping at the start of the step (the earlier scheme, Python engines)", f"x{s}",
                 dict(PYTHON, **{"run.dt_safety": s, "damping.scheme": "velocity_update", "damping.interval": 5}))
             for s in (0.1, 0.25, 0.5)]
    runs += [Run(scene, "Python engines and their intervals", label, dict(PYTHON, **over)) for label, over in (
        ("auto intervals (their default)", {}),
        ("everything every step", {"damping.interval": 1, "fracture.check_interval": 1, "drag.update_interval": 1,
                                   "buoyancy.update_interval": 1, "damping.pairs_interval": 1}),
        ("pair damping every 2", {"damping.interval": 2}),
        ("breakage check every 10", {"fracture.check_interval": 10}),
        ("breakage check every 50", {"fracture.check_interval": 50}),
        ("drag/buoyancy every 50", {"drag.update_interval": 50, "buoyancy.update_interval": 50}))]
    runs += [Run(scene, "settling", "physical", {"settle.mode": "physical"}),
             Run(scene, "damping form", "bond_rate", {"damping.form": "bond_rate"})]
    if scene == "block":
        runs += [Run(scene, "particle size", f"d={d:g} m", {"particles.diameter": d}) for d in (2.5, 1.5, 1.0)]
        runs += stability_runs()
    else:
        runs += [Run(scene, "domain (model no more than needed)", label, over) for label, over in (
            ("cropped upstream (300 m)", {"scene.length": 300.0}),
            ("narrow strip (40 m, slip sides)", {"scene.width": 40.0}),
            ("strip with free sides (60 m)", {"boundary.lateral": "free"}))]
    return runs


def stability_runs() -> list[Run]:
    """Failure cases on the block; each may fail on purpose (the report shows how the code stopped).

    They settle physically: with fast settling (non-viscous damping at its own step) a step beyond the
    critical one would act only after the settling, and too little pair damping would still settle."""
    phys = {"settle.mode": "physical"}
    out = [Run("block", "stability", f"dt = {r} x critical", dict(phys, **{"run.dt": f"critical*{r}",
                                                                           "run.allow_unstable_dt": True}))
           for r in (0.9, 1.0, 1.2, 1.41, 1.6, 2.0)]
    out += [Run("block", "stability", f"check every {k} (Python engines)",
                dict(PYTHON, **phys, **{"fracture.check_interval": k, "fracture.max_overload": 3.0}))
            for k in (10, 50, 200, 1000)]
    out += [Run("block", "stability", f"pair damping {r}, no drag",
                dict(phys, **{"damping.pair_ratio": r, "drag.air": 0.0, "drag.water": 0.0, "bed.friction": 0.0,
                              "run.settle_ratio": 10.0})) for r in (0.0, 0.01, 0.05)]
    return out


def resolve(scene: str, over: dict) -> dict:
    """Symbolic values (run.dt = "critical*r") as numbers."""
    over = dict(over)
    dt = over.get("run.dt")
    if isinstance(dt, str) and dt.startswith("critical*"):
        from yade_scripts.app.runner import prepare

        cfg = load_config(SCENES[scene], [], extra={k: v for k, v in over.items() if k != "run.dt"})
        _, info = prepare(cfg)
        over["run.dt"] = float(dt.split("*")[1]) * info["dt_critical"]
    return over


def write_plan(runs: list[Run], folder: Path) -> list[tuple[Run, Path]]:
    """Each run's full configuration under folder/configs, and plan.json (what the report reads)."""
    cfg_dir = folder / "configs"
    cfg_dir.mkdir(parents=True, exist_ok=True)
    out = []
    for r in runs:
        path = cfg_dir / f"{r.id}.toml"
        atomic_write_text(path, load_config(SCENES[r.scene], [], extra=resolve(r.scene, r.over)).to_toml())
        out.append((r, path))
    atomic_write_text(folder / "plan.json", json.dumps(
        [dict(id=r.id, scene=r.scene, group=r.group, label=r.label, over=r.over) for r in runs], indent=1))
    return out


def run_all(todo: list[tuple[Run, Path]], folder: Path, n_jobs: int) -> None:
    """Run (or reuse) every planned run, ``n_jobs`` at once, with a progress line per run."""
    from yade_scripts.app.sweep import run_point

    done = [0]

    def one(item):
        r, path = item
        t = time.time()
        res = run_point(str(path), str(folder / r.id), sys.executable, str(ROOT))
        done[0] += 1
        print(f"[{done[0]}/{len(todo)}] {r.id}: {res['status']}{' (reused)' if res.get('skipped') else ''} in "
              f"{time.time() - t:.0f} s" + (f" - {res['error']}" if res.get("error") else ""), file=sys.stderr,
              flush=True)

    with ThreadPoolExecutor(max_workers=n_jobs) as ex:
        list(ex.map(one, todo))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", default=str(ROOT / "runs" / "perf"))
    ap.add_argument("--jobs", type=int, default=1, help="runs at once (each uses run.threads cores)")
    ap.add_argument("--only", choices=sorted(SCENES), action="append")
    ap.add_argument("--dry-run", action="store_true", help="write the plan and list the runs, run nothing")
    a = ap.parse_args(argv)
    folder = Path(a.runs)
    # plan.json always holds every scene's runs (the report reads it); --only restricts what runs now
    planned = write_plan([r for scene in sorted(SCENES) for r in plan_scene(scene)], folder)
    todo = [(r, path) for r, path in planned if r.scene in (a.only or SCENES)]
    if a.dry_run:
        for r, _ in todo:
            print(f"{r.id}: {r.over}")
        return 0
    print(f"{len(todo)} runs ({a.jobs} at once) into {folder}; then: benchmarks/perf_report.py --runs {folder}",
          file=sys.stderr)
    run_all(todo, folder, a.jobs)
    return 0


if __name__ == "__main__":
    sys.exit(main())
