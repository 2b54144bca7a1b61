"""Per-step cost of the full physics against a bare YADE cohesive step, same block, same process.

For each block size (about 2k, 10k and 60k particles by default) and thread
count (1, 2), one process builds a bonded block standing on a flat bed,
half under water (drag zones, buoyancy and bed zone all active), with
fracture enabled (the combined breakage check runs), and times:

* ``bare``: YADE's own step only (ForceResetter, collider, cohesive + Hertz
  laws, NewtonIntegrator; no drag engines, no Python);
* ``default``: the full physics with configs/defaults.toml settings (what
  ``hidem run`` does per step, incl. series sampling and health checks);
* ``viscous``, ``viscous5``, ``newton``, ``contact``: the damping variants.

Prints microseconds per particle-step and the ratio to ``bare`` (measured in
the same process), setup time, peak memory per particle and where the time
goes (YADE engines and the Python parts). Writes benchmarks/results/step.csv.

    .venv/bin/python benchmarks/bench_step.py [--sizes 2000 10000 60000] [--threads 1 2] [--steps 60]
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

MODES = {
    "default": {},
    "viscous": {"damping.mode": "viscous", "damping.interval": 1},
    "viscous5": {"damping.mode": "viscous", "damping.interval": 5},
    "newton": {"damping.mode": "newton"},
    "contact": {"damping.mode": "contact"},
}


def block_overrides(n: int, d: float = 2.0) -> list[str]:
    H = 40.0
    side = math.sqrt(n * d ** 3 / math.sqrt(2) / H)
    return [f"scene.length={side:.4f}", f"scene.width={side:.4f}", f"scene.height={H}", f"particles.diameter={d}",
            "water.sea_level=20.0", "bed.kind=flat", "bed.z=0.0", "fracture.after_time=0", "run.settle_ratio=0",
            "run.duration=1000"]


def worker(n: int, threads: int, steps: int) -> dict:
    from glacier_setup.config import load_config
    from glacier_setup.packing import build_packing

    t0 = time.perf_counter()
    cfg = load_config(None, block_overrides(n) + [f"run.threads={threads}"])
    pk = build_packing(cfg)
    from yade_scripts.simulation import Simulation

    sim = Simulation(cfg, pk)
    setup = time.perf_counter() - t0
    O = sim.O
    sim.enable_fracture()
    sim.advance(20)
    series_every = max(1, int(cfg.series_interval / sim.dt))
    lo, hi = pk.positions.min(axis=0) - 100, pk.positions.max(axis=0) + 100
    full_engines = list(O.engines)
    bare_engines = [e for e in full_engines if type(e).__name__ != "LinearDragEngine"]
    res = dict(n_particles=pk.n_particles, n_bonds=pk.n_bonds, threads=threads, setup_s=setup, dt=sim.dt,
               packing_s=pk.timings["total"], default_damping_interval=cfg.damping.interval)

    def run_full():
        for _ in range(steps):
            sim.advance()
            if sim.iter % series_every == 0:
                sim.kinetic_energy()
                sim.health_check(lo, hi)

    def timed(fn):
        t = time.perf_counter()
        fn()
        return (time.perf_counter() - t) / steps

    # interleave bare and full measurements (ratios from the same process, medians of 3)
    samples = {k: [] for k in ["bare", *MODES]}
    base_cfg = sim.cfg
    python_share = {}
    for _ in range(3):
        O.engines = bare_engines
        samples["bare"].append(timed(lambda: [O.step() for _ in range(steps)]))
        O.engines = full_engines
        for mode, over in MODES.items():
            sim.cfg = base_cfg.replace(**over) if over else base_cfg
            sim.newton.damping = sim.cfg.damping.newton if sim.cfg.damping.mode == "newton" else 0.0
            p0 = sim.timings["python"]
            samples[mode].append(timed(run_full))
            python_share[mode] = (sim.timings["python"] - p0) / steps
    sim.cfg = base_cfg
    med = {k: sorted(v)[1] for k, v in samples.items()}
    for k, v in med.items():
        res[f"{k}_us_per_particle_step"] = 1e6 * v / pk.n_particles
        res[f"{k}_ratio"] = v / med["bare"]
        if k in python_share:
            res[f"{k}_python_share"] = python_share[k] / v
    # where the time goes (YADE's own timers, full default physics)
    O.timingEnabled = True
    for e in O.engines:
        e.execTime = 0
    t = time.perf_counter()
    run_full()
    wall = time.perf_counter() - t
    parts = {}
    for e in O.engines:
        name = type(e).__name__
        parts[name] = parts.get(name, 0.0) + e.execTime * 1e-9
    parts["Python side (damping, zones, breakage, state I/O, checks)"] = max(wall - sum(parts.values()), 0.0)
    res["breakdown"] = {k: v / wall for k, v in parts.items()}
    res["peak_memory_MB"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    res["memory_bytes_per_particle"] = res["peak_memory_MB"] * 2 ** 20 / pk.n_particles
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[2000, 10000, 60000])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--steps", type=int, default=60)
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "step.csv"))
    ap.add_argument("--worker", nargs=3, type=int, metavar=("N", "THREADS", "STEPS"), help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.worker:
        print(json.dumps(worker(*a.worker)))
        return 0
    rows = []
    for n in a.sizes:
        for th in a.threads:
            steps = max(10, int(a.steps * min(1.0, 10000 / n) ** 0.5))
            p = subprocess.run([sys.executable, __file__, "--worker", str(n), str(th), str(steps)], capture_output=True,
                               text=True, env=dict(os.environ, OMP_NUM_THREADS=str(th)))
            if p.returncode != 0:
                print(p.stderr[-2000:], file=sys.stderr)
                return 1
            r = json.loads(p.stdout.strip().splitlines()[-1])
            rows.append(r)
            br = ", ".join(f"{k} {100 * v:.0f}%" for k, v in sorted(r["breakdown"].items(), key=lambda kv: -kv[1])
                           if v >= 0.01)
            print(f"{r['n_particles']:>7} particles, {r['n_bonds']:>7} bonds, {th} thread(s): bare "
                  f"{r['bare_us_per_particle_step']:.2f} us/particle-step; default x{r['default_ratio']:.2f}, "
                  f"viscous x{r['viscous_ratio']:.2f}, viscous every 5 x{r['viscous5_ratio']:.2f}, newton "
                  f"x{r['newton_ratio']:.2f}, contact x{r['contact_ratio']:.2f}; setup {r['setup_s']:.1f} s; "
                  f"{r['memory_bytes_per_particle'] / 1024:.1f} kB/particle\n    time in default: {br}")
    for th in a.threads:
        rs = sorted((r for r in rows if r["threads"] == th), key=lambda r: r["n_particles"])
        if len(rs) >= 2:
            marg = (rs[-1]["peak_memory_MB"] - rs[0]["peak_memory_MB"]) * 2 ** 20 / (rs[-1]["n_particles"] - rs[0]["n_particles"])
            spread = max(r["default_us_per_particle_step"] for r in rs) / min(r["default_us_per_particle_step"] for r in rs)
            print(f"{th} thread(s): memory {marg / 1024:.2f} kB per additional particle; default cost per "
                  f"particle-step varies x{spread:.2f} from {rs[0]['n_particles']} to {rs[-1]['n_particles']} particles")
            for r in rs:
                r["marginal_memory_bytes_per_particle"] = marg
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    keys = list(dict.fromkeys(k for r in rows for k in r if k != "breakdown"))
    with open(out, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys + ["breakdown"], restval="")
        w.writeheader()
        for r in rows:
            w.writerow({**{k: r.get(k, "") for k in keys}, "breakdown": json.dumps(r["breakdown"])})
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
