"""Speed-accuracy charts, stability maps and shortcut charts -> docs/performance.md.

Every knob is run on two scenes, the demo terminus (configs/demo.toml) and
the small block (configs/bench_block.toml), and compared with a reference
run of the same scene at the seed's fixed dt = 1e-4 s, the breakage check
every step, drag re-binned every step and the viscous pair damping every
step. Runs are ordinary run folders under --runs (default runs/perf); a run
that already completed is reused, so the command can be re-run or resumed.

Errors against the reference:

* kinetic energy: mean KE in 0.5 s windows; in the settling phase the
  largest relative difference of a window (fast settling changes this curve
  on purpose), in the fracture phase the relative L1 difference of the curve
  (sum |KE - KE_ref| / sum KE_ref) and the shift of its peak (calving is a
  threshold event: its timing is what moves);
* broken bonds: relative difference of the broken-bond percentage at the end;
* crevasse map: Jaccard overlap of the sets of broken bonds (1 = identical);
* block: relative error of the tip deflection (mean vertical displacement of
  the free end) at the fracture time.

Stability maps run the failure cases (dt beyond the critical step, a very
long breakage-check interval, too little damping to settle) and record how
the code stops (exit code 3 and its reason).

    .venv/bin/python benchmarks/speed_accuracy.py [--runs runs/perf] [--jobs 2] [--only demo|block] [--out docs/performance.md]
"""
from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from glacier_setup.config import load_config  # noqa: E402
from postprocess.runfolder import RunData, atomic_write_text  # noqa: E402

REF = {"run.dt": 1e-4, "fracture.check_interval": 1, "drag.update_interval": 1, "damping.mode": "viscous",
       "damping.interval": 1}
EXACT = {"fracture.check_interval": 1, "drag.update_interval": 1, "damping.mode": "viscous", "damping.interval": 1}
#: The demo's reference is everything exact at 0.1 x the critical step (4.8e-4 s at d = 10 m): the seed's
#: 1e-4 s is 0.02 x critical there and needs ~150k steps (about 2.5 h here). On the block (d = 2 m) 1e-4 s is
#: 0.10 x critical, and 1e-4 s and 5e-5 s give the same broken bonds, so 0.1 x critical is converged.
REFS = {"block": REF, "demo": dict(EXACT, **{"run.dt": "auto", "run.dt_safety": 0.1})}
#: Runs listed in the charts but too expensive to run here: reported from their (resumable) folders if present,
#: with the wall time extrapolated from the simulated time reached ("hidem run --resume DIR" finishes them).
NOT_RUN_HERE = {"demo_time_step_dt_1e-4_seed"}

SCENES = {"demo": ROOT / "configs" / "demo.toml", "block": ROOT / "configs" / "bench_block.toml"}


def knob_runs(scene: str) -> dict:
    """{knob: [(label, overrides)]} for the speed-accuracy charts of one scene."""
    first = [("dt 1e-4 (ref)", REF)] if scene == "block" else [("auto x0.1 (ref)", REFS[scene]),
                                                               ("dt 1e-4 (seed)", REF)]
    return {
        "time step": first + [
            (f"auto x{s}", dict(EXACT, **{"run.dt": "auto", "run.dt_safety": s})) for s in (0.25, 0.5, 0.8)],
        "breakage check interval": [
            (f"k={k}", dict(EXACT, **{"fracture.check_interval": k})) for k in (1, 2, 5, 10, 50)],
        "damping model": [
            ("viscous every step", dict(EXACT, **{"fracture.check_interval": 10, "drag.update_interval": 10})),
            ("viscous every 5 steps", {"fracture.check_interval": 10, "drag.update_interval": 10,
                                       "damping.mode": "viscous", "damping.interval": 5}),
            ("viscous every 10 steps", {"fracture.check_interval": 10, "drag.update_interval": 10,
                                        "damping.mode": "viscous", "damping.interval": 10}),
            ("non-viscous (newton 0.2)", {"fracture.check_interval": 10, "drag.update_interval": 10,
                                          "damping.mode": "newton"}),
            ("contact damping only", {"fracture.check_interval": 10, "drag.update_interval": 10,
                                      "damping.mode": "contact"}),
        ],
        "drag/buoyancy update interval": [
            (f"every {n}", dict(EXACT, **{"drag.update_interval": n})) for n in (1, 10, 50)],
        "fast settling": [
            ("physical settling", dict(EXACT, **{"fracture.check_interval": 10, "drag.update_interval": 10})),
            ("fast settling", dict(EXACT, **{"fracture.check_interval": 10, "drag.update_interval": 10,
                                             "settle.mode": "fast"})),
        ],
        # broken bonds converge only for dt <~ 0.1 x critical (time-step chart of the block), while settling
        # needs no such step: settle fast at 0.9 x critical, then fracture at a small step
        "two-phase step (fast settling, small fracture step)": [
            (f"fast settle, then auto x{s}", {"fracture.check_interval": 10, "drag.update_interval": 10,
                                              "damping.mode": "viscous", "damping.interval": 5,
                                              "settle.mode": "fast", "run.dt": "auto", "run.dt_safety": s})
            for s in (0.25, 0.1)],
    }


def size_runs(scene: str) -> list:
    """Particle size on the block (the demo terminus's size sweep is part of the study, docs/study.md)."""
    if scene == "demo":
        return []
    return [(f"d={d:g} m", {"particles.diameter": d}) for d in (2.5, 2.0, 1.5, 1.0)]


def domain_runs(scene: str) -> list:
    if scene != "demo":
        return []
    return [("full (400 m x 60 m)", {}),
            ("cropped upstream (300 m)", {"scene.length": 300.0}),
            ("narrow strip (40 m, slip sides)", {"scene.width": 40.0}),
            ("strip with free sides (60 m)", {"boundary.lateral": "free"})]


def stability_runs(scene: str) -> list:
    """(label, overrides, what it probes) on the small block; each may fail on purpose."""
    out = []
    if scene != "block":
        return out
    for r in (0.8, 1.0, 1.2, 1.41, 1.6, 2.0):
        out.append((f"dt = {r} x critical", {"run.dt_safety": 1.0, "run.dt": f"critical*{r}",
                                              "run.allow_unstable_dt": True}, "time step"))
    for k in (10, 50, 200, 1000):
        out.append((f"check every {k}", {"fracture.check_interval": k, "fracture.max_overload": 3.0},
                    "check interval"))
    for ratio in (0.0, 0.01, 0.05):
        over = {"damping.pair_ratio": ratio, "drag.air": 0.0, "drag.water": 0.0, "bed.friction": 0.0,
                "run.settle_ratio": 10.0}
        out.append((f"pair damping {ratio}, no drag", over, "damping"))
    return out


# --------------------------------------------------------------------------
# running
# --------------------------------------------------------------------------

#: Every run states these knobs explicitly (the values the runs were made with), so that the
#: runs keep their meaning when configs/defaults.toml later changes its defaults.
PINNED = {"run.dt": "auto", "run.dt_safety": 0.5, "fracture.check_interval": 10, "drag.update_interval": 10,
          "damping.mode": "viscous", "damping.interval": 1, "damping.pair_ratio": 0.05, "settle.mode": "physical",
          "fracture.max_overload": 10.0}


def resolve(scene: str, over: dict) -> dict:
    """Pinned knobs, then the run's own; symbolic values (dt = "critical*r") become numbers."""
    over = dict(PINNED, **over)
    dt = over.get("run.dt")
    if isinstance(dt, str) and dt.startswith("critical*"):
        from yade_scripts.runner import prepare

        cfg = load_config(SCENES[scene], [], extra={k: v for k, v in over.items() if k != "run.dt"})
        _, info = prepare(cfg)
        over["run.dt"] = float(dt.split("*")[1]) * info["dt_critical"]
    return over


def run_id(scene: str, group: str, label: str) -> str:
    import re

    if group == "ref":
        return f"{scene}_ref"
    return re.sub(r"[^A-Za-z0-9.=+-]+", "_", f"{scene}_{group}_{label}").strip("_")


def plan(jobs: list, runs: Path):
    """Write each distinct configuration once; returns (todo, aliases) and merges runs/aliases.json."""
    cfg_dir = runs / "configs"
    cfg_dir.mkdir(parents=True, exist_ok=True)
    todo, seen, aliases = [], {}, {}
    for scene, rid, over in jobs:
        text = load_config(SCENES[scene], [], extra=resolve(scene, over)).to_toml()
        if text in seen:  # the same configuration under another label: run it once
            aliases[rid] = seen[text]
            continue
        seen[text] = rid
        path = cfg_dir / f"{rid}.toml"
        atomic_write_text(path, text)
        todo.append((scene, rid, path))
    alias_file = runs / "aliases.json"
    old = json.loads(alias_file.read_text()) if alias_file.exists() else {}
    old.update(aliases)
    atomic_write_text(alias_file, json.dumps(old, indent=1))
    return todo, aliases


def run_all(todo: list, runs: Path, n_jobs: int) -> dict:
    """Run (or reuse) every planned (scene, id, config file); returns {id: result row}.

    Runs one by one (or ``n_jobs`` at once); see yade_scripts.sweep.run_point.
    """
    from yade_scripts.sweep import run_point

    results = {}

    def one(item):
        scene, rid, path = item
        t = time.time()
        res = run_point(str(path), str(runs / rid), sys.executable, str(ROOT))
        print(f"  {rid}: {res['status']}{' (reused)' if res.get('skipped') else ''} in {time.time() - t:.0f} s"
              + (f" - {res['error']}" if res.get("error") else ""), file=sys.stderr, flush=True)
        return rid, res

    with ThreadPoolExecutor(max_workers=n_jobs) as ex:
        for rid, res in ex.map(one, todo):
            results[rid] = res
    return results


# --------------------------------------------------------------------------
# metrics
# --------------------------------------------------------------------------

def load_run(run_dir: Path) -> dict | None:
    alias_file = run_dir.parent / "aliases.json"
    if alias_file.exists():
        alias = json.loads(alias_file.read_text()).get(run_dir.name)
        if alias:
            run_dir = run_dir.parent / alias
    if not (run_dir / "run.h5").exists():
        return None
    with RunData(run_dir) as rd:
        s = rd.series()
        m = rd.manifest
        last = rd.frame(-1)
        out = dict(time=s["time"], ke=s["kinetic_energy"], broken=last["bond_broken"], t_end=last["time"],
                   wall=float(m.get("wall_time_s", np.nan)), setup=float(m.get("setup_time_s", np.nan)),
                   status=m.get("status"), failure=m.get("failure"), n_particles=rd.manifest.get("n_particles"),
                   dt=float(rd.attrs["dt"]), max_overload=m.get("max_overload"),
                   median_overload=m.get("median_overload"),
                   ke_drop=m.get("kinetic_energy_drop_at_fracture"),
                   t_sim=float(m.get("simulated_time") or 0.0), duration=rd.config.run.duration)
        t_frac = float(rd.attrs.get("fracture_after_time", np.nan))
        out["t_frac"] = t_frac
        times = rd.frame_times()
        if len(times):
            k = int(np.argmin(np.abs(times - t_frac)))
            fr = rd.frame(k)
            x0 = rd.position0
            tip = x0[:, 0] > x0[:, 0].max() - 0.5 * float(rd.attrs["particle_diameter"])
            out["tip_deflection"] = float(-(fr["position"][tip, 2] - x0[tip, 2]).mean())
    return out


def windowed(time_: np.ndarray, ke: np.ndarray, width: float, t_end: float) -> np.ndarray:
    edges = np.arange(0.0, t_end + 1e-9, width)
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        m = (time_ >= a) & (time_ < b)
        out.append(ke[m].mean() if m.any() else np.nan)
    return np.array(out)


def errors(run: dict, ref: dict) -> dict:
    T = min(run["t_end"], ref["t_end"])
    a = windowed(run["time"], run["ke"], 0.5, T)
    b = windowed(ref["time"], ref["ke"], 0.5, T)
    ok = np.isfinite(a) & np.isfinite(b) & (b > 0)
    t0 = np.arange(len(a)) * 0.5  # window starts
    t_frac = ref.get("t_frac", np.inf)
    # settling: the largest relative difference of a 0.5 s window (fast settling differs on purpose)
    early = ok & (t0 < t_frac - 1e-9)
    ke_settle = float(np.max(np.abs(a[early] / b[early] - 1))) if early.any() else np.nan
    # fracture phase: relative L1 difference of the curve (sum |a - b| / sum b over the windows), and the
    # shift of its peak: calving is a threshold event, and its timing is what moves between settings
    late = ok & (t0 >= t_frac - 1e-9)
    ke_frac = float(np.sum(np.abs(a[late] - b[late])) / np.sum(b[late])) if late.any() else np.nan
    shift = float(t0[late][np.argmax(a[late])] - t0[late][np.argmax(b[late])]) if late.any() else np.nan
    pa, pb = 100 * run["broken"].mean(), 100 * ref["broken"].mean()
    if run["broken"].shape == ref["broken"].shape:
        union = np.sum(run["broken"] | ref["broken"])
        jac = float(np.sum(run["broken"] & ref["broken"]) / union) if union else 1.0
    else:  # another packing (particle size, domain): bond-by-bond overlap is undefined
        jac = np.nan
    out = dict(ke_error=ke_settle, ke_error_fracture=ke_frac, peak_shift=shift, broken_percent=pa, broken_error=abs(pa - pb) / pb if pb > 0 else np.nan,
               crevasse_overlap=jac)
    if "tip_deflection" in run and "tip_deflection" in ref and ref["tip_deflection"]:
        out["tip_error"] = abs(run["tip_deflection"] / ref["tip_deflection"] - 1)
    return out


# --------------------------------------------------------------------------
# charts and the report
# --------------------------------------------------------------------------

def chart(path: Path, title: str, rows: list, ref_wall: float, err_keys) -> None:
    import matplotlib
    import matplotlib.ticker

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(err_keys), figsize=(4.6 * len(err_keys), 3.8), constrained_layout=True,
                             squeeze=False)
    for ax, (key, name) in zip(axes[0], err_keys):
        for r in rows:
            if r.get(key) is None or not np.isfinite(r.get(key, np.nan)):
                continue
            y = 100 * r[key] if key != "crevasse_overlap" else r[key]
            ax.plot(r["wall"], y, "o", ms=7)
            ax.annotate(r.get("chart_label", r["label"]), (r["wall"], y), textcoords="offset points", xytext=(5, 4),
                        fontsize=8)
        if np.isfinite(ref_wall):
            ax.axvline(ref_wall, color="0.5", ls=":", lw=1)
            ax.text(ref_wall, 0.98, " reference", transform=ax.get_xaxis_transform(), fontsize=7, va="top")
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel("wall time of time stepping (s)")
        ax.set_ylabel(name)
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fmt(v, pct=False, nd=1):
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "-"
    return f"{100 * v:.{nd}f} %" if pct else (f"{v:.{nd}f}" if isinstance(v, float) else str(v))


def report(out_md: Path, runs: Path, scenes: list) -> None:
    img_dir = out_md.parent / "performance"
    img_dir.mkdir(parents=True, exist_ok=True)
    lines = ["# Performance: speed, accuracy and stability", "",
             "Generated by `make perf` (`benchmarks/speed_accuracy.py`, `benchmarks/bench_step.py`, "
             "`benchmarks/bench_packing.py`) on the 2-core development machine. Wall times are of the time stepping "
             "(YADE plus the Python-side physics), measured in the runs themselves; timings on a shared machine "
             "vary by up to 2x, so compare points within one chart. CSV files of every table are in "
             "`docs/performance/`.", ""]
    summary_at = len(lines)
    lines += step_section(img_dir)
    csv_rows = []
    for scene in scenes:
        ref = load_run(runs / run_id(scene, "ref", "ref"))
        ref_over = REFS[scene]
        if ref is None:
            lines += [f"## {scene}: reference run missing", ""]
            continue
        lines += [f"## Speed against accuracy: {scene} ({ref['n_particles']} particles)", "",
                  f"Reference: dt = {ref['dt']:.3g} s"
                  + (" (0.1 x the critical step; the seed's 1e-4 s is 0.02 x critical here, see the time-step "
                     "chart)" if scene == "demo" else " (the seed's)")
                  + f", breakage check every step, zones every step, viscous pair damping every "
                  f"step; {ref['wall']:.0f} s of stepping, broken bonds {100 * ref['broken'].mean():.2f} %"
                  + (f", tip deflection at the fracture time {ref['tip_deflection']:.4f} m" if scene == "block" else "")
                  + ".", ""]
        groups = dict(knob_runs(scene))
        groups["particle size"] = size_runs(scene)
        if domain_runs(scene):
            groups["domain (model no more than needed)"] = domain_runs(scene)
        for group, items in groups.items():
            rows = []
            for label, over in items:
                rid = run_id(scene, "ref", "ref") if over is ref_over else run_id(scene, group, label)
                r = load_run(runs / rid)
                if r is None:
                    continue
                partial = r["status"] != "completed" and rid in NOT_RUN_HERE and r["t_sim"] > 0
                if partial:
                    # not finished here: cost extrapolated from the simulated time reached, errors up to there
                    label = f"{label}: {r['t_sim']:.1f} of {r['duration']:g} s run, cost extrapolated"
                    r = dict(r, wall=r["wall"] * r["duration"] / r["t_sim"])
                row = dict(scene=scene, group=group, label=label, wall=r["wall"], status=r["status"],
                           speedup=ref["wall"] / r["wall"] if r["wall"] else np.nan, dt=r["dt"],
                           n_particles=r["n_particles"], **errors(r, ref))
                if partial:  # the end state does not exist yet
                    row.update(broken_percent=np.nan, broken_error=np.nan, crevasse_overlap=np.nan,
                               chart_label=label.split(":")[0] + " (extrapolated)")
                rows.append(row)
            if not rows:
                continue
            csv_rows += rows
            err_keys = [("ke_error", "settling KE error, worst 0.5 s window (%)"),
                        ("ke_error_fracture", "fracture-phase KE curve error, L1 (%)"),
                        ("broken_error", "broken-bond % error (%)"),
                        ("crevasse_overlap", "broken-bond overlap (1 = same)")]
            if scene == "block":
                err_keys.append(("tip_error", "tip deflection error (%)"))
            png = img_dir / f"{scene}_{run_id('', '', group).strip('_')}.png"
            chart(png, f"{scene}: {group}", rows, ref["wall"], err_keys)
            lines += [f"### {group}", "", f"![{scene} {group}](performance/{png.name})", "",
                      "| setting | dt (s) | wall (s) | speed-up vs ref | settling KE error | fracture KE error (L1) | "
                      "KE peak shift (s) | broken % | broken error | overlap |" + (" tip error |" if scene == "block" else ""),
                      "|---|---|---|---|---|---|---|---|---|---|" + ("---|" if scene == "block" else "")]
            for r in rows:
                lines.append(f"| {r['label']} | {r['dt']:.3g} | {r['wall']:.0f} | {r['speedup']:.1f}x | "
                             f"{fmt(r['ke_error'], True)} | {fmt(r['ke_error_fracture'], True)} | "
                             f"{fmt(r['peak_shift'], nd=1)} | {fmt(r['broken_percent'], nd=2)} | {fmt(r['broken_error'], True)} | "
                             f"{fmt(r['crevasse_overlap'], nd=2)} |" + (f" {fmt(r.get('tip_error'), True, 2)} |"
                                                                   if scene == "block" else ""))
            lines.append("")
        lines += stability_section(scene, runs)
    if csv_rows:
        keys = list(dict.fromkeys(k for r in csv_rows for k in r))
        with open(img_dir / "speed_accuracy.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=keys)
            w.writeheader()
            w.writerows(csv_rows)
    lines[summary_at:summary_at] = summary_section(csv_rows)
    atomic_write_text(out_md, "\n".join(lines) + "\n")


#: The shipped defaults (configs/defaults.toml) as a row of the charts.
DEFAULT_ROW = ("two-phase step (fast settling, small fracture step)", "fast settle, then auto x0.1")
#: Rows at one dt whose settings should not change the answer: their spread is the run-to-run noise floor.
NOISE_ROWS = [("breakage check interval", f"k={k}") for k in (1, 2, 5, 10)] + [
    ("drag/buoyancy update interval", f"every {n}") for n in (1, 10, 50)]


#: benchmarks/bench_step.py's results (per-step cost and memory).
STEP_CSV = ROOT / "benchmarks" / "results" / "step.csv"


def step_rows() -> list[dict]:
    """Rows of STEP_CSV, or [] if the step benchmark has not been run."""
    return list(csv.DictReader(open(STEP_CSV))) if STEP_CSV.exists() else []


def summary_section(rows: list) -> list:
    """The targets of the speed-accuracy work, as measured (from the chart rows and step.csv)."""
    out = ["## Summary: defaults and targets", "",
           "Shipped defaults (`configs/defaults.toml`), chosen from the charts below: settle fast (0.9 x the "
           "critical step, non-viscous damping 0.5) until `fracture.after_time`, then the physical settings at "
           "0.1 x the critical step, viscous pair damping every 5 steps, combined breakage check every 10 steps, "
           "drag zones re-binned every 10 steps. Why: on the block, broken bonds converge only for dt <= 0.1 x "
           "critical (0.25 x breaks 1.6 x and 0.5 x 2.7 x as many bonds: spurious fragmentation of the falling "
           "piece), while settling needs no small step; damping every 5 steps and k = 10 are within the noise.",
           ""]
    by = {(r["scene"], r["group"], r["label"].split(":")[0]): r for r in rows}
    srows = step_rows()
    if srows:
        near = [r for r in srows if r["threads"] == "2"]
        if near:
            r10 = min(near, key=lambda r: abs(int(r["n_particles"]) - 10000))
            out.append(f"* **Cost per step** ({r10['n_particles']} particles, 2 threads, same process): default "
                       f"physics x{float(r10['viscous5_ratio']):.2f} the bare YADE cohesive step (target <= 1.3: "
                       f"{'met' if float(r10['viscous5_ratio']) <= 1.3 else 'missed'}); non-viscous damping "
                       f"x{float(r10['newton_ratio']):.2f}, viscous damping every step x{float(r10['viscous_ratio']):.2f}. "
                       f"The excess is the Python side (velocity write-back body by body, because YADE's bulk setter "
                       f"leaks memory) and does not use the second thread.")
        for th in ("1", "2"):
            t = sorted((r for r in srows if r["threads"] == th), key=lambda r: int(r["n_particles"]))
            if len(t) >= 2:
                c = [float(r["viscous5_us_per_particle_step"]) for r in t]
                b = [float(r["bare_us_per_particle_step"]) for r in t]
                out.append(f"* **Scaling** ({th} thread(s), {t[0]['n_particles']} to {t[-1]['n_particles']} "
                           f"particles): default {' / '.join(f'{x:.2f}' for x in c)} us per particle-step "
                           f"(max/min x{max(c) / min(c):.2f}; target within 30 %); bare YADE "
                           f"{' / '.join(f'{x:.2f}' for x in b)} (x{max(b) / min(b):.2f}).")
        out.append(f"* **Memory**: {float(srows[-1]['marginal_memory_bytes_per_particle']) / 1024:.1f} kB per "
                   f"additional particle (peak RSS {float(srows[-1]['peak_memory_MB']):.0f} MB at "
                   f"{srows[-1]['n_particles']} particles).")
    for scene in ("demo", "block"):
        d = by.get((scene, *DEFAULT_ROW))
        if d is None:
            continue
        seed = by.get((scene, "time step", "dt 1e-4 (seed)")) or by.get((scene, "time step", "dt 1e-4 (ref)"))
        line = (f"* **{scene}, shipped defaults** ({d['wall']:.0f} s of stepping): {d['speedup']:.1f} x faster than "
                f"the reference, broken bonds {d['broken_percent']:.2f} % ({100 * d['broken_error']:.0f} % from "
                f"the reference), fracture-phase KE curve within {100 * d['ke_error_fracture']:.0f} % (L1), peak "
                f"shifted {d['peak_shift']:+.1f} s, broken-bond overlap {d['crevasse_overlap']:.2f}")
        if seed is not None and seed["label"].startswith("dt 1e-4 (seed)"):
            line += (f"; {seed['wall'] / d['wall']:.0f} x faster than the seed's fixed 1e-4 s (its cost extrapolated "
                     f"from {seed['label'].split(': ')[1].split(' run')[0]} run here)")
        noise = [by[(scene, g, l)]["broken_percent"] for g, l in NOISE_ROWS if (scene, g, l) in by]
        if len(noise) >= 3:
            m, sd = float(np.mean(noise)), float(np.std(noise, ddof=1))
            line += (f". Noise floor: settings that should not matter (k = 1-10, drag interval 1-50, same dt) "
                     f"give {m:.2f} +- {sd:.2f} % broken ({100 * sd / m:.0f} % s.d.)")
        out.append(line + ".")
    return out + [""]


def step_section(img_dir: Path) -> list:
    out = ["## Cost per step", ""]
    rows = step_rows()
    if not rows:
        return out + ["(run `benchmarks/bench_step.py`)", ""]
    (img_dir / "step.csv").write_text(STEP_CSV.read_text())
    out += ["Same block, same process, medians of 3 interleaved measurements "
            "(`benchmarks/bench_step.py`). `bare` is YADE's own cohesive step (no drag engines, no Python).", "",
            "| particles | bonds | threads | bare (us/particle-step) | viscous every step | viscous every 5 (default) | newton | contact | setup (s) |",
            "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['n_particles']} | {r['n_bonds']} | {r['threads']} | {float(r['bare_us_per_particle_step']):.2f} | "
                   f"x{float(r['viscous_ratio']):.2f} | x{float(r['viscous5_ratio']):.2f} | "
                   f"x{float(r['newton_ratio']):.2f} | x{float(r['contact_ratio']):.2f} | {float(r['setup_s']):.1f} |")
    out.append("")
    br = json.loads(rows[-1]["breakdown"])
    out += [f"Where the time goes (the bench's `default` mode, {rows[-1]['n_particles']} particles, "
            f"{rows[-1]['threads']} thread(s); damping.interval = "
            f"{rows[-1].get('default_damping_interval', '1 (the default when it ran)')}): " + ", ".join(f"{k} {100 * v:.0f} %" for k, v in sorted(br.items(), key=lambda kv: -kv[1])),
            ""]
    mem = [r for r in rows if r.get("marginal_memory_bytes_per_particle")]
    if mem:
        out += [f"Memory: {float(mem[-1]['marginal_memory_bytes_per_particle']) / 1024:.1f} kB per additional particle "
                f"(peak RSS, YADE with its bonds); packing alone (`benchmarks/bench_packing.py`): see below.", ""]
    pk = ROOT / "benchmarks" / "results" / "packing.csv"
    if pk.exists():
        prow = list(csv.DictReader(open(pk)))
        out += ["| packing | particles | bonds | time (s) | peak memory (MB) |", "|---|---|---|---|---|"]
        for r in prow:
            out.append(f"| {r['kind']} {r['lattice']} | {r['particles']} | {r['bonds']} | {r['total_s']} | "
                       f"{r['peak_memory_MB']} |")
        out.append("")
    return out


def stability_section(scene: str, runs: Path) -> list:
    out = [f"### Stability map: {scene}", "",
           "| case | probes | outcome | how the code stopped | median / max bond overload (x eps_c) | KE drop before fracture |",
           "|---|---|---|---|---|---|"]
    n = 0
    for label, over, what in stability_runs(scene):
        r = load_run(runs / run_id(scene, "stability", label))
        if r is None:
            continue
        n += 1
        how = "-" if not r["failure"] else f"exit 3: {r['failure'].get('kind')}: {r['failure']['reason']}"
        out.append(f"| {label} | {what} | {r['status']} | {how} | {fmt(r.get('median_overload'), nd=2)} / "
                   f"{fmt(r['max_overload'], nd=2)} | "
                   f"{fmt(r['ke_drop'], nd=3) if r['ke_drop'] is not None else '-'} |")
    return (out + [""]) if n else []


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", default=str(ROOT / "runs" / "perf"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", choices=sorted(SCENES), action="append")
    ap.add_argument("--out", default=str(ROOT / "docs" / "performance.md"))
    ap.add_argument("--report-only", action="store_true", help="only regenerate the report from existing runs")
    a = ap.parse_args(argv)
    runs = Path(a.runs)
    scenes = a.only or sorted(SCENES)
    jobs = []
    for scene in scenes:
        jobs.append((scene, run_id(scene, "ref", "ref"), REFS[scene]))
        groups = dict(knob_runs(scene))
        groups["particle size"] = size_runs(scene)
        groups["domain (model no more than needed)"] = domain_runs(scene)
        for group, items in groups.items():
            for label, over in items:
                if over is not REFS[scene] and run_id(scene, group, label) not in NOT_RUN_HERE:
                    jobs.append((scene, run_id(scene, group, label), over))
        for label, over, _ in stability_runs(scene):
            jobs.append((scene, run_id(scene, "stability", label), over))
    todo, _ = plan(jobs, runs)
    if not a.report_only:
        print(f"{len(todo)} runs ({a.jobs} at once) into {runs}", file=sys.stderr)
        run_all(todo, runs, a.jobs)
    report(Path(a.out), runs, scenes)
    print(f"wrote {a.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
