"""`make demo`'s stepping time against an earlier commit of this project, both run side by side here.

Checks out REF (default 819a179, main of 2026-12-16, the last commit before the
compiled engines) into a temporary git worktree, builds its small C helper,
and runs the demo (configs/demo.toml) with the reference code and with the
code of this checkout, alternating the two, at each thread count. The time
compared is the stepping wall time the runs write into their manifests
(``wall_time_s``: the time in YADE's loop, without set-up and post-processing).
Prints each run and the speed-up of this checkout (median over the repeats)
against the target of each thread count (TARGETS); where a target is missed it
names the engine that holds this checkout's stepping, from the seconds YADE's
timing gives each labelled engine (the manifest's ``engine_timings``), and the
share the reference's own engines had. Writes benchmarks/results/demo_vs_REF.csv
(with each run's engine seconds).

    .venv/bin/python benchmarks/bench_demo.py [--ref 819a179] [--threads 1 2] [--repeats 1] [--runs DIR]

About 4 + 2 x 2 minutes per repeat and thread count of the new code against ~4-5 of the old one: run it
alone on the machine (timings of two heavy processes at once mean nothing).
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import shutil
import statistics
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PY = sys.executable
#: the speed-ups over 819a179 the compiled engines were built for, by thread count
TARGETS = {1: 1.5, 2: 2.5}


def engine_shares(rows: list) -> dict:
    """Each labelled engine's median share of the stepping over ``rows`` (runs of one code): its seconds
    (the manifest's ``engine_timings``) over the run's stepping wall time."""
    shares = {}
    for r in rows:
        for k, v in json.loads(r["engine_seconds"]).items():
            shares.setdefault(k, []).append(v / r["wall_s"])
    return {k: statistics.median(v) for k, v in shares.items()}


def holder(rows: list) -> tuple[str, float]:
    """The engine with the largest median share of the stepping in ``rows`` (runs of one code), and that share."""
    shares = engine_shares(rows)
    if not shares:
        return "?", float("nan")
    name = max(shares, key=shares.get)
    return name, shares[name]


def needed(ref_rows: list, new_rows: list, target: float, name: str) -> str:
    """What reaching ``target`` would take of engine ``name``: the seconds it may use when every other engine of
    this checkout keeps its time (medians), against its seconds now and in the reference."""
    med = statistics.median
    ref_wall = med(r["wall_s"] for r in ref_rows)
    secs = lambda rows: [json.loads(r["engine_seconds"]).get(name, 0.0) for r in rows]  # noqa: E731
    others = med(r["wall_s"] for r in new_rows) - med(secs(new_rows))
    allowed = ref_wall / target - others
    return (f"the target needs {name} in <= {allowed:.0f} s (it took {med(secs(new_rows)):.0f} s here and "
            f"{med(secs(ref_rows)):.0f} s in the reference)")


def shares_line(rows: list) -> str:
    """Each engine's median share of the stepping (engines above 1 %), largest first."""
    return ", ".join(f"{k} {100 * v:.0f} %" for k, v in sorted(engine_shares(rows).items(), key=lambda kv: -kv[1])
                     if v >= 0.01)


def _ref_tree(ref: str, where: Path) -> Path:
    """A worktree of ``ref`` with its compiled state helper (old layouts kept it at yade_scripts/_bulkref.c)."""
    tree = where / f"ref-{ref}"
    if not tree.exists():
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(tree), ref], check=True,
                       capture_output=True)
    inc = sysconfig.get_paths()["include"]
    ext = sysconfig.get_config_var("EXT_SUFFIX")
    for src in list(tree.glob("yade_scripts/_bulkref.c")) + list(tree.glob("yade_scripts/model/_bulkref.c")):
        so = src.with_name(f"_bulkref{ext}")
        if not so.exists():
            subprocess.run(["gcc", "-O2", "-shared", "-fPIC", f"-I{inc}", str(src), "-o", str(so)], check=True)
    return tree


def _cli_module(tree: Path) -> str:
    return "yade_scripts.app.cli" if (tree / "yade_scripts" / "app" / "cli.py").exists() else "yade_scripts.cli"


def run_demo(tree: Path, out: Path, threads: int) -> dict:
    """Run the demo with the code of ``tree`` into ``out``; returns its manifest."""
    if out.exists():
        shutil.rmtree(out)
    env = dict(os.environ, PYTHONPATH=str(tree), HIDEM_PLUGIN_VENV=str(ROOT / ".venv"))
    cmd = [PY, "-m", _cli_module(tree), "run", str(tree / "configs" / "demo.toml"), "--out", str(out),
           "--no-progress", "--quiet", "--set", f"run.threads={threads}"]
    p = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"the demo failed with {tree.name} ({p.returncode}): {p.stderr[-2000:]}")
    return json.loads((out / "manifest.json").read_text())


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ref", default="819a179")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--runs", default=None, help="folder for the runs (default: a temporary folder)")
    a = ap.parse_args(argv)
    work = Path(a.runs) if a.runs else Path(tempfile.mkdtemp(prefix="bench_demo_"))
    work.mkdir(parents=True, exist_ok=True)
    ref = _ref_tree(a.ref, work)
    rows = []
    for th in a.threads:
        for rep in range(a.repeats):
            for label, tree in (("ref", ref), ("new", ROOT)):
                m = run_demo(tree, work / f"{label}_t{th}_{rep}", th)
                row = dict(code=label, commit=a.ref if label == "ref" else "this checkout", threads=th, repeat=rep,
                           wall_s=float(m["wall_time_s"]), steps=int(m["n_steps"]), particles=int(m["n_particles"]),
                           broken_percent=float(m["broken_percent"]), engines=m.get("engines", "python"),
                           engine_seconds=json.dumps(m.get("engine_timings") or {}))
                row["us_per_particle_step"] = 1e6 * row["wall_s"] / (row["steps"] * row["particles"])
                rows.append(row)
                print(f"{label} ({row['commit']}, {row['engines']} engines), {th} thread(s): {row['wall_s']:.1f} s "
                      f"stepping, {row['steps']} steps, {row['us_per_particle_step']:.2f} us/particle-step, "
                      f"{row['broken_percent']:.2f} % broken", flush=True)
        ref_w = statistics.median(r["wall_s"] for r in rows if r["threads"] == th and r["code"] == "ref")
        new_w = statistics.median(r["wall_s"] for r in rows if r["threads"] == th and r["code"] == "new")
        gain = ref_w / new_w
        print(f"{th} thread(s): this checkout steps the demo {gain:.2f} x faster than {a.ref} "
              f"({new_w:.0f} s against {ref_w:.0f} s)", flush=True)
        new_rows = [r for r in rows if r["threads"] == th and r["code"] == "new"]
        ref_rows = [r for r in rows if r["threads"] == th and r["code"] == "ref"]
        target = TARGETS.get(th)
        if target is not None:
            name, share = holder(new_rows)
            verdict = "met" if gain >= target else (f"MISSED: {name} holds {100 * share:.0f} % of this checkout's "
                                                    f"stepping; {needed(ref_rows, new_rows, target, name)}")
            print(f"  target >= {target:g} x: {verdict}", flush=True)
        print(f"  this checkout: {shares_line(new_rows)}", flush=True)
        print(f"  {a.ref}: {shares_line(ref_rows)}", flush=True)
    out = ROOT / "benchmarks" / "results" / f"demo_vs_{a.ref}.csv"
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {out}")
    subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(ref)], capture_output=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
