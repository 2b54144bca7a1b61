"""docs/performance.md from the runs of benchmarks/speed_accuracy.py and the results of the step benchmarks.

Every number and every conclusion in the report is computed here from the run
folders (through postprocess.compare_runs) and from
benchmarks/results/{step,packing}.csv; nothing is typed in by hand except the
explanation of the mechanisms, which names the checks of docs/validation.md
that measure them.

    .venv/bin/python benchmarks/perf_report.py [--runs runs/perf] [--out docs/performance.md]
"""
from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from glacier_setup.config import load_config  # noqa: E402
from postprocess.compare_runs import Ensemble, RunRecord, ensemble, errors  # noqa: E402
from postprocess.runfolder import atomic_write_text  # noqa: E402
from benchmarks.bench_demo import TARGETS, holder, needed, shares_line  # noqa: E402

STEP_CSV = ROOT / "glacier_setup" / "data" / "step_cost.csv"
PACKING_CSV = ROOT / "benchmarks" / "results" / "packing.csv"
K_NOISE = 2.0    # a setting is "within the noise" when its broken bonds lie within 2 noise sd of the reference


# --------------------------------------------------------------------------
# reading the runs
# --------------------------------------------------------------------------

def load(folder: Path) -> list[dict]:
    """plan.json with each run's record (None when it has not run)."""
    plan = json.loads((folder / "plan.json").read_text())
    for p in plan:
        p["record"] = RunRecord.from_folder(folder / p["id"])
    return plan


def noise_sd(groups: list[Ensemble], resolution: float = 0.0) -> float:
    """Pooled standard deviation of the ensembles (members differ only by a 0.1 % change of the step), in
    percentage points of broken bonds, and never below ``resolution`` (one bond's share, 100 / M % of M bonds:
    where fracture is not chaotic every member breaks the same bonds, and a pooled 0 would make any
    difference, even of one bond, "off")."""
    num = sum((e.n - 1) * e.sd ** 2 for e in groups if e.n >= 2)
    den = sum(e.n - 1 for e in groups if e.n >= 2)
    return max(float(np.sqrt(num / den)), resolution) if den else float("nan")


def verdict(value: float, ref: Ensemble, sd: float) -> str:
    """'within noise' when |value - ref mean| <= K sd sqrt(1 + 1/n_ref), else how far (in noise sd)."""
    if not (np.isfinite(value) and np.isfinite(sd) and sd > 0 and ref.n):
        return "-"
    z = abs(value - ref.mean) / (sd * np.sqrt(1.0 + 1.0 / ref.n))
    return "within noise" if z <= K_NOISE else f"{z:.1f} sd off"


# --------------------------------------------------------------------------
# charts
# --------------------------------------------------------------------------

def chart(path: Path, title: str, rows: list, ref: Ensemble, sd: float, ref_wall: float, has_tip: bool) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = [("broken_percent", "broken bonds at the end (%)"), ("ke_error_fracture", "fracture-phase KE error, L1 (%)"),
            ("crevasse_overlap", "broken-bond overlap with reference (1 = same)")]
    if has_tip:
        keys.append(("tip_error", "tip deflection error (%)"))
    fig, axes = plt.subplots(1, len(keys), figsize=(4.4 * len(keys), 3.8), constrained_layout=True, squeeze=False)
    for ax, (key, name) in zip(axes[0], keys):
        if key == "broken_percent" and ref.n:
            ax.axhspan(ref.mean - K_NOISE * sd, ref.mean + K_NOISE * sd, color="0.85",
                       label=f"reference {ref.mean:.2f} % +- {K_NOISE:g} noise sd")
            ax.axhline(ref.mean, color="0.4", lw=1)
            ax.legend(fontsize=7, loc="best")
        for r in rows:
            v = r.get(key)
            if v is None or not np.isfinite(v):
                continue
            y = v if key in ("broken_percent", "crevasse_overlap") else 100 * v
            ax.plot(r["wall"], y, "o", ms=6)
            ax.annotate(r["label"], (r["wall"], y), textcoords="offset points", xytext=(4, 3), fontsize=7)
        if np.isfinite(ref_wall):
            ax.axvline(ref_wall, color="0.5", ls=":", lw=1)
        ax.set_xscale("log")
        ax.set_xlabel("wall time of the time stepping (s)")
        ax.set_ylabel(name)
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fmt(v, nd=2, pct=False) -> str:
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "-"
    return f"{100 * v:.{nd}f} %" if pct else f"{v:.{nd}f}"


# --------------------------------------------------------------------------
# sections
# --------------------------------------------------------------------------

def scene_sections(scene: str, plan: list, img: Path) -> tuple[list, dict]:
    """The charts and tables of one scene, and the numbers the summary needs."""
    runs = [p for p in plan if p["scene"] == scene]
    refs = [p["record"] for p in runs if p["group"] == "reference" and p["record"] is not None]
    defs = [p["record"] for p in runs if p["group"] == "defaults" and p["record"] is not None]
    if not refs:
        return [f"## {scene}: the reference has not run yet", ""], {}
    ref_ens, def_ens = ensemble(refs), ensemble(defs)
    ref0 = refs[0]
    one_bond = 100.0 / max(len(ref0.broken), 1)
    sd = noise_sd([ref_ens, def_ens], one_bond)
    ref_wall = float(np.mean([r.wall for r in refs]))
    def_wall = float(np.mean([r.wall for r in defs])) if defs else float("nan")
    members = ", ".join(f"{v:.2f}" for v in ref_ens.values)
    out = [f"## Speed against accuracy: {scene} ({ref0.n_particles} particles)", "",
           f"Reference: everything exact at {ref0.dt:.3g} s, {ref_ens.n} members (broken bonds {members} %; "
           f"{ref_wall:.0f} s of stepping each). Defaults: {def_ens.n} members, broken bonds "
           + ", ".join(f"{v:.2f}" for v in def_ens.values) + f" % ({def_wall:.0f} s each). Noise: the members of "
           f"each ensemble differ only by a 0.1 % change of the step; their pooled standard deviation, and at "
           f"least one bond's share ({one_bond:.3g} points of {len(ref0.broken)} bonds), is "
           f"{sd:.3g} percentage points of broken bonds ({100 * sd / ref_ens.mean:.0f} % of the reference's "
           f"mean). A setting is *within noise* when its broken bonds lie within {K_NOISE:g} noise sd of the "
           "reference mean. *Settling KE error*: the largest relative difference of the windowed kinetic energy "
           "before fracture.after_time; fast settling (YADE's non-viscous damping at its own step) only has to "
           "reach the settled state, not follow the physical settling's path, so it reads about 100 %.", ""]
    groups = {}
    for p in runs:
        if p["group"] in ("reference", "stability"):
            continue
        groups.setdefault(p["group"], []).append(p)
    numbers = dict(ref=ref_ens, defaults=def_ens, sd=sd, ref_wall=ref_wall, def_wall=def_wall, rows={})
    has_tip = ref0.tip_deflection is not None and scene == "block"
    for group, items in groups.items():
        rows = []
        for p in items:
            r = p["record"]
            if r is None:
                continue
            e = errors(r, ref0) if r.status == "completed" else {}
            row = dict(label=p["label"], status=r.status, dt=r.dt, wall=r.wall, speedup=ref_wall / r.wall,
                       **e)
            row["verdict"] = verdict(row.get("broken_percent", np.nan), ref_ens, sd) if r.status == "completed" \
                else (f"{r.status} ({r.failure.get('kind')})" if r.failure else r.status)
            rows.append(row)
            numbers["rows"][(group, p["label"])] = row
        if not rows:
            continue
        png = img / (f"{scene}_" + "".join(c if c.isalnum() else "_" for c in group).strip("_") + ".png")
        chart(png, f"{scene}: {group}", rows, ref_ens, sd, ref_wall, has_tip)
        out += [f"### {group}", "", f"![{scene}: {group}](performance/{png.name})", "",
                "| setting | dt (s) | wall (s) | speed-up | broken % | verdict | fracture KE error (L1) | KE peak shift (s) "
                "| settling KE error | overlap |" + (" tip error |" if has_tip else ""),
                "|---|---|---|---|---|---|---|---|---|---|" + ("---|" if has_tip else "")]
        for r in rows:
            out.append(f"| {r['label']} | {r['dt']:.3g} | {r['wall']:.0f} | {r['speedup']:.1f}x | "
                       f"{fmt(r.get('broken_percent'))} | {r['verdict']} | {fmt(r.get('ke_error_fracture'), 1, True)} | "
                       f"{fmt(r.get('peak_shift'), 1)} | {fmt(r.get('ke_error'), 1, True)} | "
                       f"{fmt(r.get('crevasse_overlap'))} |" + (f" {fmt(r.get('tip_error'), 2, True)} |" if has_tip else ""))
        out.append("")
    out += stability_section([p for p in runs if p["group"] == "stability"], ref_ens)
    return out, numbers


def stability_section(items: list, ref: Ensemble | None = None) -> list:
    """The failure cases: how each run ended, the bonds it broke against the reference's, the overload of the
    bonds broken at one check, and the settling's kinetic-energy drop (peak / value at fracture.after_time)."""
    rows = [p for p in items if p["record"] is not None]
    if not rows:
        return []
    out = ["### Stability map", "",
           "Physical settling (the case's step and damping from the start). A run that completes may still be "
           "wrong: compare its broken bonds with the reference's"
           + (f" ({ref.mean:.2f} %)" if ref is not None and ref.n else "") + ".", "",
           "| case | outcome | how the code stopped | broken bonds (%) | median / max bond overload (x eps_c) "
           "| KE drop by the fracture time |", "|---|---|---|---|---|---|"]
    for p in rows:
        r = p["record"]
        how = "-" if not r.failure else f"exit 3: {r.failure.get('kind')}: {r.failure.get('reason')}"
        out.append(f"| {p['label']} | {r.status} | {how} | {fmt(r.broken_percent)} | {fmt(r.median_overload)} / "
                   f"{fmt(r.max_overload)} | " + (f"{r.ke_drop:.3g}" if r.ke_drop and np.isfinite(r.ke_drop) else "-")
                   + " |")
    return out + [""]


def why_section(numbers: dict) -> list:
    """Why fracture needs the step it needs: the time-step charts of both damping placements, with the verdicts."""
    out = ["## Why fracture needs the step it needs", "",
           "Two numerical effects made broken bonds depend on the step, and the shipped scheme removes both:", "",
           "* **Where the pair damping acts in the step.** Applied as a velocity update at the start of the step, "
           "after YADE had integrated the previous forces, it meets YADE's incremental shear spring out of phase: a "
           "damped bond under a constant shear force settles at a lateral offset that grows with the step (check "
           "`shear_slip_vu` in docs/validation.md). Applied as a force on the half-step velocities right before "
           "NewtonIntegrator (`damping.scheme = \"force\"`), the offset is the static F / ks at any step "
           "(`shear_slip`).",
           "* **Applying it every k steps at once** (the Python engines). The lumped impulse samples the fastest "
           "lattice mode (period about pi / s steps at s = dt / dt_critical) every k steps; once k s exceeds about "
           "1.5 it aliases and stops damping that mode, and bonds overshoot and break. There "
           "`damping.interval = \"auto\"` keeps k s <= 1.25 and `fracture.check_interval = \"auto\"` checks the "
           "combined rule about once per critical step (a bond's load cannot change much faster). The compiled "
           "engines (shipped) damp and check every step inside YADE's interaction loop, so neither applies.", ""]
    s0 = load_config(None).run.dt_safety    # the shipped step: the defaults' ensemble
    for scene, nb in numbers.items():
        if not nb:
            continue
        cur = {k[1]: v for k, v in nb["rows"].items() if k[0] == "time step"}
        old = {k[1]: v for k, v in nb["rows"].items() if k[0].startswith("time step, damping at the start")}
        if not (cur or old):
            continue
        if nb["defaults"].n:
            cur.setdefault(f"x{s0:g}", dict(broken_percent=nb["defaults"].mean,
                                            verdict=verdict(nb["defaults"].mean, nb["ref"], nb["sd"])))
        steps = sorted({*cur, *old}, key=lambda s: float(s[1:]))
        out += [f"**{scene}** (reference {nb['ref'].mean:.2f} % +- {nb['sd']:.2f} noise sd; defaults "
                f"{nb['defaults'].mean:.2f} %):", "",
                "| step / critical | damping as a force, every step (compiled engines, shipped) | damping at the "
                "start of the step, every 5 (earlier; Python engines) |", "|---|---|---|"]
        for s in steps:
            a, b = cur.get(s), old.get(s)
            out.append(f"| {s[1:]} | " + (f"{fmt(a.get('broken_percent'))} % ({a['verdict']})" if a else "-")
                       + " | " + (f"{fmt(b.get('broken_percent'))} % ({b['verdict']})" if b else "-") + " |")
        bad_old = [s for s in old if old[s]["verdict"] != "within noise"]
        bad_cur = [s for s in cur if cur[s]["verdict"] != "within noise"]
        out += ["", f"Computed: with the shipped scheme {len(cur) - len(bad_cur)} of {len(cur)} steps are within "
                f"the noise of the reference" + (f" (not: {', '.join(bad_cur)})" if bad_cur else "")
                + f"; with the earlier one {len(old) - len(bad_old)} of {len(old)}"
                + (f" (not: {', '.join(bad_old)})" if bad_old else "") + ".", ""]
    return out


def summary_section(numbers: dict, steps: list) -> list:
    cfg = load_config(None)
    out = ["## Summary", "",
           f"Shipped defaults (`configs/defaults.toml`): model.engines = \"{cfg.model.engines}\", run.dt_safety = "
           f"{cfg.run.dt_safety:g} x the critical step (settle.mode = \"{cfg.settle.mode}\", "
           f"settle.dt_safety = {cfg.settle.dt_safety:g}), damping.scheme = \"{cfg.damping.scheme}\", "
           f"damping.form = \"{cfg.damping.form}\". The intervals (damping.interval = {cfg.damping.interval!r}, "
           f"fracture.check_interval = {cfg.fracture.check_interval!r}, drag.update_interval = "
           f"{cfg.drag.update_interval}) are the Python engines' only; the compiled ones act every step.", ""]
    for scene, nb in numbers.items():
        if not nb or not nb["defaults"].n:
            continue
        d, r, sd = nb["defaults"], nb["ref"], nb["sd"]
        z = abs(d.mean - r.mean) / (sd * np.sqrt(1 / d.n + 1 / r.n)) if np.isfinite(sd) and sd > 0 else np.nan
        ok = np.isfinite(z) and z <= K_NOISE
        out.append(f"* **{scene}**: the defaults run {nb['ref_wall'] / nb['def_wall']:.1f} x faster than the "
                   f"exact reference; broken bonds {d.mean:.2f} +- {d.sd:.2f} % ({d.n} members) against "
                   f"{r.mean:.2f} +- {r.sd:.2f} % ({r.n}): "
                   + ("within the noise" if ok else f"NOT within the noise ({z:.1f} standard errors apart)") + ".")
    if steps:
        for th in sorted({r["threads"] for r in steps}):
            rows = sorted((r for r in steps if r["threads"] == th and r["variant"] == "default"),
                          key=lambda r: int(r["n_particles"]))
            if rows:
                out.append(f"* **Cost per step** ({th} thread(s), shipped defaults): "
                           + ", ".join(f"{int(r['n_particles'])} particles x{float(r['ratio']):.2f} the bare YADE "
                                       f"step ({float(r['full_us_per_particle_step']):.2f} us/particle-step)"
                                       for r in rows) + ".")
    return out + [""]


def step_section(steps: list, img: Path) -> list:
    out = ["## Cost per step", ""]
    if not steps:
        return out + ["(run `make bench`)", ""]
    (img / "step.csv").write_text(STEP_CSV.read_text())
    out += ["Medians of 3 interleaved measurements in one process (`benchmarks/bench_step.py`): a bonded block "
            "half under water on a bed, fracture on. `bare` is the project's YADE-only baseline (ForceResetter, "
            "collider, an InteractionLoop with YADE's stock cohesive and Hertz-Mindlin laws, NewtonIntegrator); "
            "`full` every engine of the model, `default` on the compiled engines, `python` on the Python ones. "
            "Ratios are the robust number (timings on a shared 2-core machine vary).", "",
            "| particles | bonds | threads | variant | bare (us/particle-step) | full (us/particle-step) | full / bare | "
            "state reads per step |", "|---|---|---|---|---|---|---|---|"]
    for r in steps:
        out.append(f"| {r['n_particles']} | {r['n_bonds']} | {r['threads']} | {r['variant']} | "
                   f"{float(r['bare_us_per_particle_step']):.2f} | {float(r['full_us_per_particle_step']):.2f} | "
                   f"x{float(r['ratio']):.2f} | {float(r['reads_per_step']):.2f} |")
    out.append("")
    big = [r for r in steps if r["variant"] == "default"]
    if big:
        r = max(big, key=lambda r: (int(r["n_particles"]), int(r["threads"])))
        per = json.loads(r["engine_us_per_particle_step"])
        out += [f"Where the time goes ({r['n_particles']} particles, {r['threads']} thread(s), defaults), us per "
                "particle-step: " + ", ".join(f"{k} {v:.2f}" for k, v in sorted(per.items(), key=lambda kv: -kv[1])
                                               if v >= 0.01), ""]
        mem = [x for x in big if x.get("marginal_memory_bytes_per_particle")]
        if mem:
            out += [f"Memory: {float(mem[-1]['marginal_memory_bytes_per_particle']) / 1024:.1f} kB per additional "
                    f"particle (peak RSS of the YADE process with its bonds).", ""]
    if PACKING_CSV.exists():
        out += ["Building the packing alone (`benchmarks/bench_packing.py`):", "",
                "| packing | particles | bonds | time (s) | peak memory (MB) |", "|---|---|---|---|---|"]
        for r in csv.DictReader(open(PACKING_CSV)):
            out.append(f"| {r['kind']} {r['lattice']} | {r['particles']} | {r['bonds']} | {r['total_s']} | "
                       f"{r['peak_memory_MB']} |")
        out.append("")
    return out


def engines_section() -> list:
    """The compiled engines against the Python ones and against an earlier commit (benchmarks/bench_demo.py)."""
    out = ["## Compiled and Python engines", ""]
    files = sorted((ROOT / "benchmarks" / "results").glob("demo_vs_*.csv"))
    if not files:
        return out + ["(run `benchmarks/bench_demo.py`)", ""]
    rows = list(csv.DictReader(open(files[-1])))
    ref = rows[0]["commit"] if rows[0]["code"] == "ref" else "?"
    out += [f"`make demo` (configs/demo.toml) stepped with the code of commit {ref} and with this checkout, "
            "alternately, on the same machine (`benchmarks/bench_demo.py`; stepping wall time from the manifests):",
            "", "| code | engines | threads | stepping (s) | us per particle-step | broken bonds (%) |",
            "|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['commit']} | {r['engines']} | {r['threads']} | {float(r['wall_s']):.1f} | "
                   f"{float(r['us_per_particle_step']):.2f} | {float(r['broken_percent']):.2f} |")
    for r in rows:
        r["wall_s"] = float(r["wall_s"])
    for th in sorted({r["threads"] for r in rows}):
        old = [r for r in rows if r["threads"] == th and r["code"] == "ref"]
        new = [r for r in rows if r["threads"] == th and r["code"] == "new"]
        if not (old and new):
            continue
        gain = np.median([r["wall_s"] for r in old]) / np.median([r["wall_s"] for r in new])
        line = f"\n{th} thread(s): this checkout steps the demo {gain:.2f} x faster than {ref} (medians)"
        target = TARGETS.get(int(th))
        if "engine_seconds" in new[0]:
            if target is not None:
                name, share = holder(new)
                line += (f"; target >= {target:g} x " + ("met" if gain >= target else
                         f"missed: `{name}` holds {100 * share:.0f} % of the stepping, and "
                         + needed(old, new, target, name)))
            line += f". Shares of the stepping, this checkout: {shares_line(new)}; {ref}: {shares_line(old)}"
        out.append(line + ".")
    return out + [""]


def step_rows() -> list:
    """The step benchmark's rows (glacier_setup/data/step_cost.csv; none when it was not run)."""
    if not STEP_CSV.exists():
        return []
    with open(STEP_CSV) as fh:
        return list(csv.DictReader(fh))


def cost_sections(steps: list, img: Path) -> list:
    """The page's cost sections: the step benchmark's table, then the engines' comparison."""
    return step_section(steps, img) + engines_section()


def update_costs(out_md: Path) -> None:
    """Rewrite only the cost sections of an existing page (``--costs-only``): the step benchmark's table and
    the engines' comparison, between their headings and the next section."""
    img = out_md.parent / "performance"
    img.mkdir(parents=True, exist_ok=True)
    text = out_md.read_text()
    new = "\n".join(cost_sections(step_rows(), img))
    a = text.index("## Cost per step")
    b = text.index("\n## ", a + 5)
    rest = text[b + 1:]
    if rest.startswith("## Compiled and Python engines"):
        rest = rest[rest.index("\n## ") + 1:]
    atomic_write_text(out_md, text[:a] + new + "\n" + rest)


ROW_FIELDS = ("label", "status", "verdict", "dt", "wall", "speedup", "broken_percent", "ke_error_fracture",
              "peak_shift", "ke_error", "crevasse_overlap", "tip_error")


def write_rows_csv(path: Path, numbers: dict) -> None:
    """Every chart's rows (scene, group, then ROW_FIELDS; SI units, errors as fractions) as one CSV file."""
    import io

    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(("scene", "group") + ROW_FIELDS)
    for scene, nb in numbers.items():
        for (group, _), row in (nb or {}).get("rows", {}).items():
            w.writerow((scene, group) + tuple(row.get(k, "") for k in ROW_FIELDS))
    atomic_write_text(path, buf.getvalue())


def report(folder: Path, out_md: Path) -> None:
    img = out_md.parent / "performance"
    img.mkdir(parents=True, exist_ok=True)
    plan = load(folder)
    steps = step_rows()
    body, numbers = [], {}
    for scene in dict.fromkeys(p["scene"] for p in plan):
        sec, numbers[scene] = scene_sections(scene, plan, img)
        body += sec
    write_rows_csv(img / "speed_accuracy.csv", numbers)
    lines = ["# Performance: speed, accuracy and stability", "",
             "Generated by `make perf` (`benchmarks/speed_accuracy.py` runs, `benchmarks/perf_report.py` writes this "
             "page; `benchmarks/bench_step.py` and `benchmarks/bench_packing.py` the cost tables) on the 2-core "
             "development machine, two runs at a time on one core each (`--jobs 2`, run.threads = 1). Wall times "
             "are of the time stepping, measured in the runs themselves; compare the points of one chart, which "
             "shared the machine alike. The numbers of every chart are in `docs/performance/speed_accuracy.csv`, "
             "the step table's in `docs/performance/step.csv`.", ""]
    lines += summary_section(numbers, steps) + why_section(numbers) + cost_sections(steps, img) + body
    atomic_write_text(out_md, "\n".join(lines) + "\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", default=str(ROOT / "runs" / "perf"))
    ap.add_argument("--out", default=str(ROOT / "docs" / "performance.md"))
    ap.add_argument("--costs-only", action="store_true",
                    help="rewrite only the cost sections of the existing page (no speed-accuracy runs needed)")
    a = ap.parse_args(argv)
    if a.costs_only:
        update_costs(Path(a.out))
    else:
        report(Path(a.runs), Path(a.out))
    print(f"wrote {a.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
