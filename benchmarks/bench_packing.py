"""Packing benchmark: geometry -> particles -> bonds for about a million particles.

Prints the time of each stage and the peak memory; appends a row to
benchmarks/results/packing.csv. Target: 1e6 particles with bonds in
under 60 s and 4 GB on the 2-core machine.

    .venv/bin/python benchmarks/bench_packing.py [--particles 1000000] [--lattice hcp]
"""
from __future__ import annotations

import argparse
import csv
import math
import resource
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from glacier_setup.config import load_config  # noqa: E402
from glacier_setup.packing import build_packing  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--particles", type=int, default=1_000_000)
    ap.add_argument("--lattice", default="hcp", choices=["hcp", "fcc"])
    ap.add_argument("--kind", default="terminus", choices=["block", "terminus"])
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "packing.csv"))
    a = ap.parse_args(argv)
    d = 2.0
    cell = d ** 3 / math.sqrt(2)
    if a.kind == "block":
        H = 100.0
        side = math.sqrt(a.particles * cell / H)
        over = [f"scene.length={side:.3f}", f"scene.width={side:.3f}", f"scene.height={H}"]
    else:  # a Bowdoin-like terminus (~262 m thick on average) whose length gives the particle count
        width = 100.0
        length = a.particles * cell / (width * 262.0)
        over = ["scene.kind=terminus", f"scene.length={length:.3f}", f"scene.width={width}",
                "terminus.grid_spacing=2.0", "undercut.front_depth=40", "undercut.front_height=60"]
    cfg = load_config(None, over + [f"particles.diameter={d}", f'particles.lattice="{a.lattice}"'])
    if a.kind == "terminus":  # a first, smaller build fixes the length that gives the requested count
        probe = build_packing(cfg.replace(**{"scene.length": cfg.scene.length / 2}))
        cfg = cfg.replace(**{"scene.length": cfg.scene.length / 2 * a.particles / probe.n_particles})
        del probe
    t0 = time.perf_counter()
    pk = build_packing(cfg)
    total = time.perf_counter() - t0
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    row = dict(date=datetime.now(timezone.utc).isoformat(timespec="seconds"), kind=a.kind, lattice=a.lattice,
               particles=pk.n_particles, bonds=pk.n_bonds, total_s=round(total, 3),
               geometry_s=round(pk.timings["geometry"], 3), lattice_s=round(pk.timings["lattice"], 3),
               bonds_s=round(pk.timings["bonds"], 3), sets_s=round(pk.timings["sets"], 3),
               peak_memory_MB=round(peak_mb, 1), bytes_per_particle=round(peak_mb * 2 ** 20 / pk.n_particles, 1))
    print(f"{row['particles']} particles, {row['bonds']} bonds in {total:.2f} s "
          f"(geometry {row['geometry_s']} s, lattice {row['lattice_s']} s, bonds {row['bonds_s']} s, "
          f"sets {row['sets_s']} s); peak memory {peak_mb:.0f} MB ({row['bytes_per_particle']} B/particle)")
    print(f"targets: < 60 s -> {'met' if total < 60 else 'MISSED'}; < 4 GB -> {'met' if peak_mb < 4096 else 'MISSED'}")
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    new = not out.exists()
    with open(out, "a", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(row))
        if new:
            w.writeheader()
        w.writerow(row)
    return 0


if __name__ == "__main__":
    sys.exit(main())
