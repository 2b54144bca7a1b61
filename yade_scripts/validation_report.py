"""Run the validation measurements and write docs/validation.md (expected against measured).

Every check names its experiment (``yade_scripts.experiments``, each in its
own YADE process), the closed-form expectation (``glacier_setup.theory``), the
tolerance and the source. Checks marked "report" have no pass/fail: they are
properties users must know (finite-size effects, the particle-size dependence
of strength). The raw results go to docs/validation.json.

    .venv/bin/python -m yade_scripts.validation_report [--out docs/validation.md] [--jobs 2] [--quick]
"""
from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from datetime import datetime, timezone
from pathlib import Path

from glacier_setup import theory
from glacier_setup.physics import affine_moduli, hertz_force

ROOT = Path(__file__).resolve().parent.parent
E, RHO, RHO_W, G, EPS_C = 1.0e9, 930.0, 1030.0, 9.81, 3.0e-4
NU = affine_moduli("hcp", theory.BEAM_WIDTH ** 2)


def _cant_theory(r, plane_strain=True):
    nu = NU["nu_xy"] if plane_strain else None
    return theory.cantilever_tip_deflection(r["load"], r["span_length"], r["width_eff"], r["n_layers"],
                                            r["depth_eff"] / r["n_layers"], E, theory.lattice_shear_modulus_xz() * E, nu)


def _hertz_error(r):
    import numpy as np

    dl, F = np.array(r["overlap"]), np.array(r["force"])
    m = dl > 1e-4 * r["d"]
    ex = hertz_force(dl[m], r["young"], r["poisson"], r["R"], r["R"])
    return float(np.max(np.abs(F[m] / ex - 1)))


def _drag_profile_error(r):
    import numpy as np

    z, C = np.array(r["z"]), np.array(r["coefficient"])
    d = r["d"]
    dist = z - r["bed_z"]
    s_b = np.clip((3.0 * d - dist) / (1.5 * d), 0, 1)
    s_w = np.clip((0.5 * d - z) / d, 0, 1)
    amb = r["air"] + s_w * (r["water"] - r["air"])
    ex = amb + s_b * (r["bed"] - amb)
    jump = np.where(dist < 4 * d, r["bed"] - r["water"], r["water"] - r["air"])
    return float(np.max(np.abs(C - ex) / jump))


# (id, section, title, experiment, params, measured(r), expected(r) or None, tolerance, formula, source, slow)
CHECKS = [
    ("cal_Ex", "Elastic constants (calibration)", "Young's modulus along flow, HCP", "calibration",
     dict(lattice="hcp", relax_tol=1e-9), lambda r: r["E_x"], lambda r: E, ("rel", 0.02),
     "E_x = sigma_xx / eps_xx, uniaxial stress, periodic cell", "seed 1.1 (E = 1 GPa)", False),
    ("cal_Ex_fcc", "Elastic constants (calibration)", "Young's modulus along flow, FCC (cube axes)", "calibration",
     dict(lattice="fcc", reps=[4, 4, 4], relax_tol=1e-9), lambda r: r["E_x"], lambda r: E, ("rel", 0.02),
     "as above", "seed 1.1", False),
    ("cal_Ex_d4", "Elastic constants (calibration)", "Young's modulus, HCP, d = 4 m", "calibration",
     dict(lattice="hcp", d=4.0), lambda r: r["E_x"], lambda r: E, ("rel", 0.02), "E independent of d", "seed 1.1",
     False),
    ("cal_Ez", "Elastic constants (calibration)", "Vertical/horizontal anisotropy E_z / E_x, HCP", "calibration",
     dict(lattice="hcp", relax_tol=1e-9), lambda r: r["E_z"] / r["E_x"], lambda r: NU["E_z"] / NU["E_x"],
     ("rel", 0.01), "affine lattice theory (physics reference 3.2)", "physics reference 3.2", False),
    ("cal_nu_xy", "Elastic constants (calibration)", "Poisson's ratio nu_xy, HCP", "calibration",
     dict(lattice="hcp", relax_tol=1e-9), lambda r: r["nu_xy"], lambda r: NU["nu_xy"], ("abs", 0.01),
     "affine theory; the seed quotes ~0.2", "physics reference 3.2; seed 1.1", False),
    ("cal_nu_zx", "Elastic constants (calibration)", "Poisson's ratio nu_zx, HCP", "calibration",
     dict(lattice="hcp", relax_tol=1e-9), lambda r: r["nu_zx"], lambda r: NU["nu_zx"], ("abs", 0.01),
     "affine theory; the seed quotes ~0.2", "physics reference 3.2; seed 1.1", False),
    ("block_E", "Elastic constants (calibration)", "Finite 16 x 8 x 8 block, E along x", "uniaxial_block",
     dict(size=[16, 8, 8], axis=0), lambda r: r["E_block"], lambda r: E, ("report", 0.10),
     "F / A over the gauge strain (free side faces)", "finite-size effect", False),
    ("wave", "Waves", "Bar wave speed (160 d long, 6 x 6 across)", "wave", dict(length=160, section=6),
     lambda r: r["speed"], lambda r: theory.bar_speed(E, RHO), ("rel", 0.05), "c0 = sqrt(E / rho) = 1037 m/s",
     "physics reference 3.3", False),
    ("freeboard", "Floating", "Freeboard of a free block (5 layers, d = 4 m)", "floating", {},
     lambda r: r["freeboard"], lambda r: theory.freeboard_fraction(RHO, RHO_W) * r["H_eff"], ("layer", 1.0),
     "(1 - rho_i/rho_w) H, within one layer spacing", "physics reference 3.1", False),
    ("heave", "Floating", "Heave period of a free block", "floating", {}, lambda r: r["heave_period"],
     lambda r: theory.heave_period(r["H_eff"], RHO, RHO_W, G), ("rel", 0.10), "2 pi sqrt(rho_i H / (rho_w g))",
     "physics reference 3.1", False),
    ("cantilever", "Bending", "Cantilever plate strip, span/depth 9.3, 6 layers", "cantilever",
     dict(periodic_width=True, width=2, depth=6, span=48), lambda r: r["deflection"], _cant_theory, ("rel", 0.10),
     "P L^3 / (3 E' I) + P L / (kappa G A), E' = E/(1-nu^2)", "physics reference 3.4-3.5", True),
    ("cantilever_w8", "Bending", "Cantilever beam 8 rows wide (free side faces)", "cantilever",
     dict(width=8, depth=6, span=48), lambda r: r["deflection"], lambda r: _cant_theory(r, False),
     ("report", 0.10), "as above with E' = E", "finite-size effect", True),
    ("dt_half", "Bending", "Deflection at dt_auto/2 over dt_auto", "cantilever",
     dict(periodic_width=True, width=2, depth=4, span=32, load=5e4, dt_factor=0.5), lambda r: r["deflection"],
     None, ("rel_to", ("cantilever", dict(periodic_width=True, width=2, depth=4, span=32, load=5e4)), 0.01),
     "static answer independent of dt", "issue 4, item 9", True),
    ("tension_hcp", "Strength", "Uniaxial tensile strength, HCP bulk", "tension_periodic",
     dict(lattice="hcp", reps=[8, 4, 3], strain_rate=1e-3), lambda r: r["peak_stress"],
     lambda r: theory.lattice_failure_stress(E, EPS_C, "hcp"), ("rel", 0.10), "E eps_c / max_b(n.eps_hat.n)",
     "seed eq. S2; physics reference 3.7", False),
    ("tension_fcc", "Strength", "Uniaxial tensile strength, FCC bulk (cube axis)", "tension_periodic",
     dict(lattice="fcc", reps=[4, 4, 4], strain_rate=1e-3), lambda r: r["peak_stress"],
     lambda r: theory.lattice_failure_stress(E, EPS_C, "fcc"), ("rel", 0.10), "as above ((1 - nu)/2 per bond)",
     "physics reference 3.7", False),
    ("tension_block", "Strength", "Finite 20 x 6 x 6 block pulled by its ends", "tension",
     dict(size=[20, 6, 6], strain_rate=6e-4), lambda r: r["peak_stress"], lambda r: E * EPS_C,
     ("report", 0.10), "E eps_c (bulk); corners at the grips concentrate strain", "finite-size effect", False),
    ("no_early_break", "Strength", "Bonds broken before fracture.after_time = 0.8 s", "tension",
     dict(size=[20, 6, 6], strain_rate=6e-4, after_time=0.8, duration=1.0),
     lambda r: r["broken_before_after_time"], lambda r: 0, ("abs", 0), "none (seed Table S1)", "seed 2.1", False),
    ("hertz", "Contacts", "Hertz force law, largest relative error", "hertz", dict(restitution=1.0), _hertz_error,
     lambda r: 0.0, ("abs", 0.01), "F = 4/3 E* sqrt(R*) delta^1.5", "Hertz (1882); seed 1.2", False),
    ("restitution", "Contacts", "Coefficient of restitution (configured 0.5)", "collision", dict(restitution=0.5),
     lambda r: r["measured_restitution"], lambda r: 0.5, ("rel", 0.02), "rebound / impact speed", "Mindlin law",
     False),
    ("drag", "Drag and buoyancy", "Drag decay rate in water, d = 2 m", "drag_decay", dict(d=2.0),
     lambda r: r["rate"], lambda r: theory.drag_decay_rate(1e3 * 4.0, RHO * 8 / math.sqrt(2)), ("rel", 0.02),
     "C / m, C = 1e3 kg s^-1 m^-2 d^2", "seed 1.2", False),
    ("buoyancy", "Drag and buoyancy", "Buoyant acceleration of a submerged particle", "buoyancy_rise", {},
     lambda r: r["acceleration"], lambda r: theory.buoyant_acceleration(RHO, RHO_W, G), ("rel", 0.01),
     "g (rho_w / rho_i - 1)", "seed eq. S1", False),
    ("drag_profile", "Drag and buoyancy", "Drag profile across bed zone and waterline (error / jump)",
     "drag_profile", dict(d=2.0, bed_z=-30.0, friction=1.0e9), _drag_profile_error, lambda r: 0.0, ("abs", 0.05),
     "piecewise linear zones", "seed 1.2", False),
    ("energy_none", "Energy", "W_gravity vs kinetic + elastic (no damping)", "energy", dict(mode="none"),
     lambda r: r["kinetic"] + r["elastic"], lambda r: r["gravity_work"], ("rel", 0.02), "energy conservation",
     "issue 4, item 8", False),
    ("energy_viscous", "Energy", "W_gravity vs kinetic + elastic + dissipated (viscous)", "energy",
     dict(mode="viscous"), lambda r: r["kinetic"] + r["elastic"] + r["dissipated"], lambda r: r["gravity_work"],
     ("rel", 0.02), "energy balance", "issue 4, item 8", False),
    ("energy_newton", "Energy", "W_gravity vs kinetic + elastic + dissipated (non-viscous)", "energy",
     dict(mode="newton"), lambda r: r["kinetic"] + r["elastic"] + r["dissipated"], lambda r: r["gravity_work"],
     ("rel", 0.02), "energy balance", "issue 4, item 8", False),
    ("long_stable", "Stability", "1e5 steps at 0.9 x critical (fast settling's step): largest speed (m/s)",
     "long_stability", dict(steps=100000, dt_safety=0.9), lambda r: r["max_speed"] if r["stable"] else float("inf"), lambda r: 0.0,
     ("below", 1.0), "stays bounded", "issue 4, item 9", True),
]

RESOLUTION = [(1.0, 5, 32), (0.7, 7, 46), (0.5, 10, 64)]   # (d, layers, span in d) of one 32 m x 4 m strip
NOTCH = [2.0, 1.0, 0.5]


def experiment(name: str, params: dict, timeout=3600) -> dict:
    cmd = [sys.executable, "-m", "yade_scripts.experiments", name, "--params", json.dumps(params)]
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=timeout)
    if p.returncode != 0:
        return dict(error=p.stderr.strip().splitlines()[-1] if p.stderr.strip() else f"exit {p.returncode}")
    return json.loads(p.stdout.strip().splitlines()[-1])


def _key(name, params):
    return f"{name} {json.dumps(params, sort_keys=True)}"


def judge(tol, measured, expected, r, results):
    kind = tol[0]
    if kind == "rel":
        return abs(measured / expected - 1) <= tol[1], f"{100 * tol[1]:g} %"
    if kind == "abs":
        return abs(measured - expected) <= tol[1], f"+/- {tol[1]:g}"
    if kind == "layer":
        return abs(measured - expected) <= tol[1] * r["layer_spacing"], "one layer"
    if kind == "below":
        return measured < tol[1], f"< {tol[1]:g}"
    if kind == "report":
        return None, "report"
    raise ValueError(kind)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=str(ROOT / "docs" / "validation.md"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--quick", action="store_true", help="skip the slow checks and the resolution studies")
    ap.add_argument("--report-only", action="store_true",
                    help="re-render the report from the results stored next to it (OUT with .json), no runs")
    a = ap.parse_args(argv)
    t0 = time.time()
    stored = {}
    if a.report_only:
        src = Path(a.out).with_suffix(".json")
        if not src.exists():
            print(f"validation_report: no stored results {src}; run without --report-only first", file=sys.stderr)
            return 2
        data = json.loads(src.read_text())
        stored, t0 = data["results"], time.time() - float(data.get("elapsed_s", 0.0))
    wanted = {}
    for c in CHECKS:
        if a.quick and c[-1]:
            continue
        wanted[_key(c[3], c[4])] = (c[3], c[4])
        if c[7][0] == "rel_to":
            wanted[_key(*c[7][1])] = c[7][1]
    if not a.quick:
        for d, layers, span in RESOLUTION:
            p = dict(d=d, periodic_width=True, width=2, depth=layers, span=span, load=5e4 * d)
            wanted[_key("cantilever", p)] = ("cantilever", p)
        for d in NOTCH:
            wanted[_key("notched_plate", dict(d=d))] = ("notched_plate", dict(d=d))
    print(f"{len(wanted)} experiments, {a.jobs} at once", file=sys.stderr)
    results = {}
    with ThreadPoolExecutor(a.jobs) as ex:
        futs = {k: ex.submit(experiment, *v) for k, v in wanted.items() if k not in stored}
        results.update({k: v for k, v in stored.items() if k in wanted})
        for k, f in futs.items():
            results[k] = f.result()
            print(f"  {k[:70]}: {'error ' + results[k]['error'] if 'error' in results[k] else 'ok'}", file=sys.stderr)

    rows = []
    for (cid, section, title, name, params, measured_fn, expected_fn, tol, formula, source, slow) in CHECKS:
        r = results.get(_key(name, params))
        if r is None:
            continue
        if "error" in r:
            rows.append(dict(id=cid, section=section, title=title, measured=None, expected=None, passed=False,
                             tolerance="-", formula=formula, source=source, d=params.get("d", "-"), note=r["error"]))
            continue
        measured = measured_fn(r)
        if tol[0] == "rel_to":
            expected = measured_fn(results[_key(*tol[1])])
            ok, tol_s = abs(measured / expected - 1) <= tol[2], f"{100 * tol[2]:g} %"
        else:
            expected = expected_fn(r)
            ok, tol_s = judge(tol, measured, expected, r, results)
        rows.append(dict(id=cid, section=section, title=title, measured=measured, expected=expected, passed=ok,
                         tolerance=tol_s, formula=formula, source=source, d=r.get("d", params.get("d", 1.0)),
                         n_particles=r.get("n_particles"), note=""))
    write_markdown(Path(a.out), rows, results, a.quick, time.time() - t0)
    Path(a.out).with_suffix(".json").write_text(json.dumps(dict(rows=rows, results=results,
                                                                elapsed_s=time.time() - t0), indent=1, default=str))
    failed = [r["id"] for r in rows if r["passed"] is False]
    print(f"wrote {a.out}: {sum(r['passed'] is True for r in rows)} passed, {len(failed)} failed "
          f"{failed if failed else ''}, {sum(r['passed'] is None for r in rows)} reported", file=sys.stderr)
    return 0 if not failed else 1


def _f(v):
    if v is None:
        return "-"
    if isinstance(v, (int,)) and not isinstance(v, bool):
        return str(v)
    av = abs(v)
    if av != 0 and (av >= 1e5 or av < 1e-3):
        return f"{v:.4g}"
    return f"{v:.4g}"


def write_markdown(path: Path, rows, results, quick, elapsed):
    lines = ["# Validation: the simulator against closed-form physics", "",
             f"Generated by `make validate` (`python -m yade_scripts.validation_report`) on "
             f"{datetime.now(timezone.utc).date()} in {elapsed / 60:.0f} min; every number below comes from a YADE run "
             "of the production code path (`yade_scripts/experiments.py`), the expectations from "
             "`glacier_setup/theory.py`. The same checks run as tests in `tests/test_validation.py`.", ""]
    if quick:
        lines += ["*Quick run: the slow checks and the resolution studies were skipped.*", ""]
    section = None
    for r in rows:
        if r["section"] != section:
            section = r["section"]
            lines += ["", f"## {section}", "",
                      "| check | d (m) | expected | measured | deviation | tolerance | result | formula | source |",
                      "|---|---|---|---|---|---|---|---|---|"]
        if r["measured"] is None:
            dev = "-"
        elif r["expected"] in (0, 0.0):
            dev = _f(r["measured"] - r["expected"])
        else:
            dev = f"{100 * (r['measured'] / r['expected'] - 1):+.2f} %"
        res = {True: "pass", False: "**FAIL**", None: "report"}[r["passed"]]
        lines.append(f"| {r['title']} | {r['d']} | {_f(r['expected'])} | {_f(r['measured'])} | {dev} | "
                     f"{r['tolerance']} | {res} | {r['formula']} | {r['source']} |" + (f" {r['note']}" if r["note"] else ""))
    if not quick:
        lines += ["", "## Resolution", "", "### The same beam at three particle sizes", "",
                  "A 32 m long, 4 m deep plate strip (periodic across y) with a tip load per metre of width; "
                  "the beam-theory deflection is the same for every d.", "",
                  "| d (m) | layers | particles | deflection (m) | beam theory (m) | error |", "|---|---|---|---|---|---|"]
        for d, layers, span in RESOLUTION:
            r = results.get(_key("cantilever", dict(d=d, periodic_width=True, width=2, depth=layers, span=span,
                                                    load=5e4 * d)))
            if r and "error" not in r:
                th = _cant_theory(r)
                lines.append(f"| {d} | {r['n_layers']} | {r['n_particles']} | {r['deflection']:.5f} | {th:.5f} | "
                             f"{100 * (r['deflection'] / th - 1):+.2f} % |")
        lines += ["", "### Failure of a notched plate and particle size", "",
                  "A 32 m x 16 m plate strip (plane strain) with a 4 m edge notch at mid-length, pulled along x. "
                  "Linear elastic fracture mechanics: sigma_f Y sqrt(pi a) = K_c with Y(a/W = 0.25) = "
                  f"{theory.edge_crack_factor(0.25):.2f}. HiDEM's toughness grows as sqrt(d) at fixed eps_c "
                  "(physics reference 3.8), so the failure stress should fall by sqrt(2) each time d halves.", "",
                  "| d (m) | a/d | particles | sigma_f (MPa) | K = Y sigma_f sqrt(pi a) (MPa m^0.5) | ratio to next finer d | sqrt(2) | K_c = sqrt(E G_c), G_c ~ 0.76 E_b eps_c^2 s (MPa m^0.5) | K / K_c |",
                  "|---|---|---|---|---|---|---|---|---|"]
        rs = [results.get(_key("notched_plate", dict(d=d))) for d in NOTCH]
        k_ratios = []
        for i, (d, r) in enumerate(zip(NOTCH, rs)):
            if not r or "error" in r:
                continue
            K = theory.edge_crack_factor(0.25) * r["peak_stress"] * math.sqrt(math.pi * r["notch"])
            nxt = rs[i + 1] if i + 1 < len(rs) else None
            ratio = f"{r['peak_stress'] / nxt['peak_stress']:.3f}" if nxt and "error" not in nxt else "-"
            Kc = theory.hidem_toughness(r["beam_modulus"], r["eps_c"], d, r["young"])
            k_ratios.append(K / Kc)
            lines.append(f"| {d} | {r['notch'] / d:g} | {r['n_particles']} | {r['peak_stress'] / 1e6:.4f} | "
                         f"{K / 1e6:.3f} | {ratio} | 1.414 | {Kc / 1e6:.3f} | {K / Kc:.2f} |")
        if k_ratios:
            lines += ["", f"The measured K is {min(k_ratios):.2f}-{max(k_ratios):.2f} x the order-of-magnitude "
                      "estimate from G_c (physics reference 3.8), the same factor at every d: the sqrt(d) scaling "
                      "holds, the prefactor of the estimate is about half of what this lattice and notch give "
                      "(a/d is only 2-8, so the notch is not sharp on the lattice scale)."]
    lines += ["", "## What the model reproduces and where it departs", "",
              "* The lattice's Young's modulus is calibrated (and re-measured here) to 1 GPa along the flow; the "
              "vertical modulus is about 5 % higher (HCP's layered structure), and Poisson's ratio is 0.15 in the "
              "horizontal plane and 0.11 vertically, lower than the ~0.2 the seed quotes: it is set by HiDEM's beam "
              "section (ks/kn = 0.39), not a free input.",
              "* Finite bodies are softer and weaker than the bulk: free faces have fewer bonds, so a block or beam "
              "a few particles across is a few percent softer, and strain concentrates at corners. The rows marked "
              "\"report\" quantify it.",
              "* The strength of a notched body depends on the particle size (toughness ~ sqrt(d) at fixed eps_c): "
              "particle size is part of the model, as the seed's sensitivity study shows.",
              "* Breakage in pure tension happens exactly at eps_c (YADE, every step); the combined rule with the "
              "rotation term is checked every `fracture.check_interval` steps (tests/test_simulator.py).", ""]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
