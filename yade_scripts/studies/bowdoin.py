"""The Bowdoin study: run the experiments' sweeps and write docs/study.md from the runs.

Experiments (sweep files under configs/sweeps/):

* ``particle_size``: the demo terminus at 14, 12, 10 and 8 m (the seed's Figs. S1-S3
  in miniature; the seed's own sizes on a full front are ``seed_particle_size``, for a
  large machine, with cost estimates from the scaling measured here);
* ``smoothing``: grooved surface against its 51 x 51 median-filtered version (Fig. S4);
* ``undercuts``: no undercut, a front-wide undercut, two plume undercuts, both.

The seed's two findings tested in ensembles (HiDEM's Scale 6-2.5 m on a strip that does not
change with size, both arms, the baseline and its undercuts) are the part ``seed``
(yade_scripts/studies/seed_sizes.py; its compute plan, part by part, in
yade_scripts/studies/plan.py and docs/study.md; sweeps configs/sweeps/ens_*.toml).

Each sweep runs through ``hidem sweep`` (resumable: completed runs are reused),
every run is post-processed (``hidem post``), the runs of each experiment are
compared side by side, and the report collects the figures and numbers. Each part
rewrites only its own sections of docs/study.md: the other part's sections stay.

    .venv/bin/python -m yade_scripts.studies [--part coarse|seed] [--runs DIR] [--doc docs/study.md] [--jobs 1] [--report-only]
        [--seed-parts 1,1b,2,2b,3,3b] [--plan]
"""
from __future__ import annotations

import argparse
import math
import shutil
import sys
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from . import seed_sizes as study_seed
from .seed_sizes import cost_per_particle_step as _cost, fmt as _fmt, fmt_g as _fmt_g

ROOT = Path(__file__).resolve().parents[2]
SWEEPS = ("particle_size", "smoothing", "undercuts")
SEED_BROKEN = study_seed.SEED_BROKEN   # % broken bonds at 4 m and 1.75 m, seed section 2.1 (Fig. S2)


def _rows(out: Path) -> list[dict]:
    import csv

    p = out / "summary.csv"
    if not p.exists():
        return []
    with open(p) as fh:
        return list(csv.DictReader(fh))


def run_experiments(runs: Path, jobs: int) -> None:
    from ..app.sweep import run_sweep

    for name in SWEEPS:
        print(f"[study] {name}", file=sys.stderr)
        run_sweep(ROOT / "configs" / "sweeps" / f"{name}.toml", runs / name, jobs=jobs)


def post_all(runs: Path, doc_dir: Path) -> dict:
    """Post-process every completed run and compare each experiment's runs; copy the side-by-side figures
    to doc_dir (each run's own figures stay in its folder, runs/study/<experiment>/<run>/post/)."""
    from postprocess.post import compare_runs, post_run
    from postprocess.runfolder import RunFolder

    out = {}
    doc_dir.mkdir(parents=True, exist_ok=True)
    for name in SWEEPS:
        rows = [r for r in _rows(runs / name) if r.get("status") == "completed"]
        dirs = [runs / name / r["run_id"] for r in rows]
        summaries = {}
        for r, d in zip(rows, dirs):
            folder = RunFolder(d)
            if folder.summary is None:
                post_run(d, vtk=False)
            summaries[r["run_id"]] = folder.summary
        if len(dirs) >= 2:
            cmp_dir = compare_runs(dirs, runs / name / "compare", labels=[r["run_id"] for r in rows])
            for fig in ("energy_compare.png", "crevasse_compare.png", "velocity_compare.png"):
                shutil.copy(cmp_dir / fig, doc_dir / f"{name}_{fig}")
        out[name] = dict(rows=rows, summaries=summaries)
    return out


def _bench_largest(column: str, threads: str | None = None) -> float | None:
    """``column`` of benchmarks/bench_step.py's largest block (default physics, optionally at one thread count)."""
    from glacier_setup.costs import step_rows

    rows = [r for r in step_rows() if threads is None or r["threads"] == threads]
    if not rows:
        return None
    return float(max(rows, key=lambda r: int(r["n_particles"]))[column])


def measured_memory_per_particle() -> float | None:
    """Marginal memory per particle (bytes) measured by benchmarks/bench_step.py at its largest block, or None."""
    return _bench_largest("marginal_memory_bytes_per_particle")


def measured_step_cost() -> float | None:
    """us per particle-step of the default physics (1 thread) at bench_step.py's largest block, or None."""
    return _bench_largest("full_us_per_particle_step", threads="1")


def seed_size_estimates(us_per_particle_step: float) -> list[dict]:
    """Particles and cost of the seed's sizes on configs/study/bowdoin_full.toml, from the measured scaling and
    each size's time-step plan (glacier_setup.timeplan)."""
    from types import SimpleNamespace

    from glacier_setup import timeplan
    from glacier_setup.config import load_config
    from glacier_setup.packing import build_packing
    from glacier_setup.physics import particle_mass

    base = load_config(ROOT / "configs" / "study" / "bowdoin_full.toml", ["particles.diameter=10"])
    pk10 = build_packing(base)
    n10 = pk10.n_particles  # built at 10 m, scaled by (10/d)^3
    mem = measured_memory_per_particle()
    out = []
    for d in (4.0, 3.5, 3.0, 2.5, 1.75):
        cfg = base.replace(**{"particles.diameter": d})
        n = n10 * (10.0 / d) ** 3
        ds = cfg.sphere_diameter
        sized = SimpleNamespace(diameter=ds, mass=particle_mass(cfg.ice.density, ds), lattice=cfg.particles.lattice,
                                size=d, geometry=pk10.geometry)
        tp = timeplan.plan(cfg, sized)
        T = cfg.run.duration
        for label, dt, steps in (("auto", tp.dt_fracture, tp.total_steps), ("seed 1e-4 s", 1e-4, T / 1e-4)):
            core_h = n * steps * us_per_particle_step * 1e-6 / 3600.0
            out.append(dict(d=d, particles=n, dt_label=label, dt=dt, steps=steps, core_hours=core_h,
                            memory_GB=None if mem is None else n * mem / 2 ** 30))
    return out


#: Readable names of the undercut scenarios (configs/sweeps/undercuts.toml), by run id.
UNDERCUT_NAMES = {"front_depth=0_front_height=0_plume_y=none": "no undercut",
                  "front_depth=40_front_height=60_plume_y=none": "front-wide undercut (40 m x 60 m)",
                  "front_depth=0_front_height=0_plume_y=30-90": "two plume undercuts",
                  "front_depth=40_front_height=60_plume_y=30-90": "front-wide + plumes",
                  "front_depth=80_front_height=120_plume_y=none": "strong front-wide undercut (80 m x 120 m)"}

#: Spread (1 s.d., relative) of the demo's broken-bond percentage between runs whose settings should not
#: change the answer (docs/performance.md, "noise floor"); differences below ~2 s.d. are not significant.
NOISE = 0.11


def _summaries(data: dict, name: str) -> list[tuple[dict, dict]]:
    exp = data.get(name, {})
    return [(r, exp["summaries"][r["run_id"]]) for r in exp.get("rows", [])]


def comparison_section(data: dict) -> list:
    """What matches the seed and what does not, written from the measured numbers."""
    L = ["## Comparison with the seed", "",
         f"Noise floor: runs of the demo that differ only in settings that should not matter (breakage-check "
         f"interval, drag re-binning) scatter by about {100 * NOISE:.0f} % (1 s.d.) in their broken-bond "
         "percentage (docs/performance.md): calving is a threshold process, and a slightly different history "
         "breaks a different set of bonds. Differences smaller than about twice that are not significant.", ""]
    ps = sorted(((float(r["particles.diameter"]), s) for r, s in _summaries(data, "particle_size")),
                key=lambda t: -t[0])
    if len(ps) >= 2:
        first, last = ps[0], ps[-1]
        change = last[1]["broken_percent"] / first[1]["broken_percent"] if first[1]["broken_percent"] else math.nan
        seed = SEED_BROKEN[1.75] / SEED_BROKEN[4.0]
        seed_at = (last[0] / first[0]) ** (math.log(seed) / math.log(1.75 / 4.0))
        verdict = ("rises, as in the seed" if change > 1 + 2 * NOISE else
                   "falls, unlike the seed" if change < 1 - 2 * NOISE else "does not change beyond the noise")
        L.append(f"* **Particle size.** From d = {first[0]:g} m to {last[0]:g} m the broken-bond percentage goes "
                 f"from {first[1]['broken_percent']:.2f} % to {last[1]['broken_percent']:.2f} % (x{change:.2f}): "
                 f"it {verdict}. The seed's trend (0.7 % at 4 m to 2.3 % at 1.75 m) would give x{seed_at:.2f} over "
                 f"this range. Two effects compete: the same set of cracks cuts a share of the bonds that scales "
                 "as d (bonds across a surface ~ (L/d)^2, all bonds ~ (L/d)^3), while the lattice's toughness "
                 "grows as sqrt(d) (docs/validation.md), so finer lattices open more cracks. Here the damage is "
                 "one calving event at the notch plus a crevasse behind it, and the sizes are 2.5-8 times the "
                 "seed's (the 30 m deep notch and the 20 m thick overhang above it are only 1.5-4 particles "
                 "across); the seed's rise comes from the distributed crevasse field that only fine lattices "
                 "resolve.")
    sm = _summaries(data, "smoothing")
    if len(sm) == 2:
        ctl = [s for r, s in sm if str(r["smoothing.surface_kernel"]) in ("0", "0.0")]
        smo = [s for r, s in sm if str(r["smoothing.surface_kernel"]) not in ("0", "0.0")]
        if ctl and smo:
            c, m = ctl[0], smo[0]
            ratio = m["broken_percent"] / c["broken_percent"] if c["broken_percent"] else math.nan
            L.append(f"* **Smoothed surface.** Control (grooved) {c['broken_percent']:.2f} % broken, "
                     f"{c['crevasse_bonds']} crevasse bonds; median-filtered {m['broken_percent']:.2f} %, "
                     f"{m['crevasse_bonds']} crevasse bonds (x{ratio:.2f}). The seed (Fig. S4) finds fewer, "
                     "straighter fractures on the smoothed surface because its fractures follow the DSM's grooves; "
                     + ("the same direction here." if ratio < 1 - 2 * NOISE else
                        "here the difference is within the noise: 5 m grooves are half a particle deep at d = 10 m, "
                        "so the lattice barely resolves them."))
    uc = {r["run_id"]: s for r, s in _summaries(data, "undercuts")}
    if uc:
        base = uc.get("front_depth=0_front_height=0_plume_y=none")
        parts = []
        eps_c = 3.0e-4  # the seed's critical strain (Table S1), for the strain ratios below
        for rid, name in UNDERCUT_NAMES.items():
            if rid in uc and rid != "front_depth=0_front_height=0_plume_y=none":
                s = uc[rid]
                far = s.get("furthest_upstream_crevasse_from_front")
                far = far if far is not None and math.isfinite(far) else None
                parts.append(f"{name}: {s['broken_percent']:.2f} %, {s['max_strain_above_sea_level'] / eps_c:.2f} "
                             + ("eps_c" if far is None else f"eps_c, furthest open crevasse {far:.0f} m"))
        if base is not None:
            fars = [s.get("furthest_upstream_crevasse_from_front") for s in uc.values()]
            fars = [f for f in fars if f is not None and math.isfinite(f)]
            strains = [s["max_strain_above_sea_level"] for s in uc.values()]
            gain = max(strains) / base["max_strain_above_sea_level"] if base["max_strain_above_sea_level"] else math.nan
            L.append(f"* **Undercuts.** Broken bonds and the largest bond strain above sea level (in units of "
                     f"eps_c) at 15 s: no undercut {base['broken_percent']:.2f} %, "
                     f"{base['max_strain_above_sea_level'] / eps_c:.2f} eps_c; " + "; ".join(parts) + ". "
                     f"Undercutting raises the strain above sea level (up to x{gain:.1f}), the paper's mechanism, "
                     "but the paper's wider fractures starting more than 100 m upstream of the front are "
                     + ("reproduced here." if any(f > 100.0 for f in fars) else
                        ("not reproduced here: the open crevasses stay within 100 m of the front. " if fars else
                         "not reproduced here: no crevasse opens in 5 s. ")
                        + "A 10 m lattice is tough (docs/validation.md), the strip is grounded 28 m above "
                          "flotation, and the unstressed lattice carries no flow stresses; the seed used 2.5-4 m "
                          "particles on the whole front."))
    L += ["* **Why the numbers differ.** Particles 2.5-8 times coarser than the seed's (the seed needed a "
          "supercomputer for 1.75-4 m), narrow strips with symmetry sides instead of the 3 km terminus, and a "
          "synthetic geometry (no real DSM, bed or friction field). The elastic lattice starts unstressed, with no "
          "memory of the glacier's flow, so the stresses at 15 s are the elastic response to gravity, buoyancy "
          "and the geometry. Settling here uses the fast mode (docs/performance.md), so the kinetic energy at the "
          "fracture time is far lower than in HiDEM's physical settling; the fracture phase is physical.",
          "* **Velocity maps** (Fig. S3) show the elastic settling and the motion of broken pieces over the last "
          "second, in m/day; they are not comparable to Bowdoin's observed flow, which the seed matched with "
          "2.5-4 m particles and the real friction field.", ""]
    return L


def write_doc(doc: Path, data: dict, doc_dir: Path) -> None:
    rel = doc_dir.name
    L = ["# The Bowdoin study, run here", "",
         f"The sections on 8-14 m particles were generated by `make study` (`python -m yade_scripts.studies`) on "
         f"{datetime.now(timezone.utc).date()}; the block on the seed's sizes by `make study-seed` (its own date "
         "inside). Every number and figure comes from runs made on the 2-core development machine; the run folders "
         "(`runs/study/<experiment>/<run>`, `runs/seed/<sweep>/<run>`) hold the full results and can be "
         "post-processed again at any time.", "",
         "Seed: van Dongen et al. (2020), supplement, sections 2.1-2.2 and Figs. S1-S4. The real UAV DSM and bed "
         "of Bowdoin Glacier are not available here: every scene is a synthetic Bowdoin-like terminus (250 m thick "
         "at the front, near flotation, surface slope 0.02), and the domains are narrow strips of the 3 km front "
         "with symmetry (slip) sides and an upstream wall, so that runs finish in minutes.", ""]
    costs = []
    # ---------------------------------------------------------------- particle size
    ps = data.get("particle_size", {})
    if ps.get("rows"):
        L += ["## Particle size", "",
              "The demo terminus (`configs/demo.toml`: 60 m wide strip, waterline melt notch 30 m deep) at four "
              "particle sizes; same geometry, same physics, the seed's two-phase protocol (settle 10 s, fracture "
              "5 s).", "",
              "| d (m) | particles | bonds | dt (s) | broken bonds (%) | KE drop by 10 s | crevasse bonds (strain > 0.01) | furthest crevasse from the front (m) | wall time (s) | us per particle-step |",
              "|---|---|---|---|---|---|---|---|---|---|"]
        pts = []
        for r in sorted(ps["rows"], key=lambda r: -float(r["particles.diameter"])):
            s = ps["summaries"][r["run_id"]]
            if "settling_kinetic_energy_ratio" not in s:   # summaries written before 2026-12-24 name it so
                s = dict(s, settling_kinetic_energy_ratio=s["kinetic_energy_drop_by_fracture"])
            c = _cost(s)
            costs.append(c)
            pts.append((float(r["particles.diameter"]), s["broken_percent"]))
            L.append(f"| {float(r['particles.diameter']):g} | {s['n_particles']} | {s['n_bonds']} | {s['dt']:.3g} | "
                     f"{s['broken_percent']:.3f} | {_fmt_g(s['settling_kinetic_energy_ratio'])} x | "
                     f"{s['crevasse_bonds']} | {_fmt(s['furthest_upstream_crevasse_from_front'], 0)} | "
                     f"{s['wall_time_s']:.0f} | {c:.2f} |")
        L += ["", f"![energy]({rel}/particle_size_energy_compare.png)", "",
              f"![crevasses]({rel}/particle_size_crevasse_compare.png)", "",
              f"![velocity]({rel}/particle_size_velocity_compare.png)", ""]
        good = [(d, b) for d, b in pts if b > 0]
        seed_exp = math.log(SEED_BROKEN[1.75] / SEED_BROKEN[4.0]) / math.log(1.75 / 4.0)
        if len(good) >= 2:
            from postprocess.compare_runs import power_law_fit

            fit = power_law_fit([g[0] for g in good], [g[1] for g in good])
            exp, se = fit.exponent, fit.se_residual
            significant = math.isfinite(se) and abs(exp) > 2 * se
            trend = "rises" if exp < 0 else "falls"
            L += [f"**Trend.** A power-law fit over the sizes gives broken % ~ d^({exp:.2f} +- {_fmt(se)}) "
                  f"(1 s.e.); the seed's two end points (0.7 % at 4 m, 2.3 % at 1.75 m) give d^{seed_exp:.2f}. "
                  + (f"The broken-bond density {trend} as the particles get smaller"
                     + (", as in the seed." if exp < 0 else ", unlike the seed.")
                     if significant else
                     "The fitted exponent is not significantly different from zero at these coarse sizes. ")
                  + (f"The seed's exponent lies {abs(exp - seed_exp) / se:.1f} standard errors from this fit: its "
                     "trend is not reproduced at these sizes in this scene (see the comparison below)."
                     if math.isfinite(se) and abs(exp - seed_exp) > 2 * se else
                     "The seed's exponent is within two standard errors of this fit." if math.isfinite(se) else ""),
                  ""]
        else:
            L += [f"**Trend.** Too few runs broke bonds to fit a trend (seed: d^{seed_exp:.2f}).", ""]
    # ---------------------------------------------------------------- smoothing
    sm = data.get("smoothing", {})
    if sm.get("rows"):
        L += ["## Smoothed surface", "",
              "The demo terminus with 5 m deep, 12 m wide grooves parallel to the front every 40 m, rasterised on "
              "a 1 m grid (control), against the same surface median-filtered with a 51 x 51 kernel (the seed's "
              "Fig. S4 filter on its 1 m DSM).", "",
              "| surface | broken bonds (%) | crevasse bonds | max crevasse strain | furthest crevasse from the front (m) |",
              "|---|---|---|---|---|"]
        for r in sm["rows"]:
            s = sm["summaries"][r["run_id"]]
            name = "control (grooved)" if str(r["smoothing.surface_kernel"]) in ("0", "0.0") else "median 51 x 51"
            L.append(f"| {name} | {s['broken_percent']:.3f} | {s['crevasse_bonds']} | {_fmt(s['max_crevasse_strain'], 3)} | "
                     f"{_fmt(s['furthest_upstream_crevasse_from_front'], 0)} |")
        L += ["", f"![crevasses]({rel}/smoothing_crevasse_compare.png)", ""]
    # ---------------------------------------------------------------- undercuts
    uc = data.get("undercuts", {})
    if uc.get("rows"):
        L += ["## Undercut scenarios", "",
              "A 120 m wide strip (`configs/study/undercut_base.toml`): 250 m of ice grounded 28 m above "
              "flotation (200 m of water, a 50 m cliff), 10 m particles. Scenarios (`configs/sweeps/undercuts.toml`): "
              "no undercut; a moderate front-wide undercut (wedge 40 m deep and 60 m high at the bed); strong local "
              "undercuts at two plumes (30 m wide, 80 m deep, 120 m high); both together; a strong front-wide "
              "undercut (80 m deep, 120 m high).", "",
              "| scenario | broken bonds (%) | crevasse bonds | largest strain above sea level | furthest crevasse from the front (m) |",
              "|---|---|---|---|---|"]
        names = UNDERCUT_NAMES
        for r in uc["rows"]:
            s = uc["summaries"][r["run_id"]]
            L.append(f"| {names.get(r['run_id'], r['run_id'])} | {s['broken_percent']:.3f} | {s['crevasse_bonds']} | "
                     f"{s['max_strain_above_sea_level']:.2e} | {_fmt(s['furthest_upstream_crevasse_from_front'], 0)} |")
        L += ["", f"![crevasses]({rel}/undercuts_crevasse_compare.png)", "",
              f"![energy]({rel}/undercuts_energy_compare.png)", ""]
    # ---------------------------------------------------------------- seed sizes on a large machine
    if costs:
        bench, mem = measured_step_cost(), measured_memory_per_particle()
        c, where = ((bench, "measured by benchmarks/bench_step.py at its largest block, one thread, default "
                     "physics, idle machine") if bench else
                    (float(np.median(costs)), "the median of the runs above, one thread, default physics"))
        L += ["## The seed's particle sizes on a full front (for a large machine)", "",
              "`configs/study/bowdoin_full.toml` is a 1 km x 1 km section of the front with two plumes, grooves and "
              "the waterline notch; `configs/sweeps/seed_particle_size.toml` runs it at the seed's sizes. Cost "
              f"estimated as {c:.2f} us per particle-step ({where}) times particles times steps, assuming linear "
              "scaling (docs/performance.md), on one core; memory at "
              + (f"{mem / 1024:.1f} kB per particle (the marginal memory measured by "
                 "benchmarks/bench_step.py: YADE's bodies, bonds and contacts plus the Python arrays)."
                 if mem else "memory not estimated (run benchmarks/bench_step.py)."), "",
              "| d (m) | particles | dt (fracture phase) | steps for 15 s | core-hours | memory (GB) |", "|---|---|---|---|---|---|"]
        for e in seed_size_estimates(c):
            L.append(f"| {e['d']:g} | {e['particles'] / 1e6:.1f} M | {e['dt_label']} ({e['dt']:.2g} s) | "
                     f"{e['steps']:.3g} | {e['core_hours']:.3g} | {_fmt(e['memory_GB'], 0)} |")
        L += ["", "HiDEM's Fortran/MPI code ran its 111,719-particle test case at about 1.4 us per particle-step per "
              "core on this machine (measured with its own test case); YADE's cohesive step is of the same order "
              "(docs/performance.md), and its OpenMP parallelism stays within one node.", ""]
    L += comparison_section(data)
    text = "\n".join(L) + "\n"
    old = doc.read_text() if doc.exists() else ""
    if study_seed.MARK_BEGIN in old and study_seed.MARK_END in old:   # keep the seed-size part's block
        a, b = old.index(study_seed.MARK_BEGIN), old.index(study_seed.MARK_END) + len(study_seed.MARK_END)
        text = study_seed.replace_block(text, old[a:b])
    doc.write_text(text)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--part", choices=("coarse", "seed"), default="coarse",
                    help="coarse: 8-14 m particles on the demo strips; seed: the seed's findings in ensembles "
                         "(the compute plan in docs/study.md)")
    ap.add_argument("--seed-parts", default="", help="with --part seed: run only these parts of the plan, e.g. 1,2 "
                                                     "(default: all, in the plan's order)")
    ap.add_argument("--plan", action="store_true", help="print the seed study's compute plan and stop")
    ap.add_argument("--runs", default=None, help="runs folder (default runs/study or runs/seed)")
    ap.add_argument("--doc", default=str(ROOT / "docs" / "study.md"))
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--report-only", action="store_true")
    a = ap.parse_args(argv)
    doc = Path(a.doc)
    if a.plan:
        from . import plan

        return plan.main([])
    if a.part == "seed":
        runs = Path(a.runs or ROOT / "runs" / "seed")
        if not a.report_only:
            study_seed.run_experiments(runs, a.jobs, [p for p in a.seed_parts.split(",") if p] or None,
                                       archive=study_seed.archive_path(doc))
        study_seed.write(doc, runs)
        print(f"wrote {doc}", file=sys.stderr)
        return 0
    runs = Path(a.runs or ROOT / "runs" / "study")
    if not a.report_only:
        run_experiments(runs, a.jobs)
    data = post_all(runs, doc.parent / "study")
    write_doc(doc, data, doc.parent / "study")
    print(f"wrote {doc}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
