"""The pre-fracture stress check: is a scene loaded, and is it pre-broken? (numpy and matplotlib, no YADE)

A scene's fracture should be decided by the physics, not by one overstressed spot that fails at any size
(the waterline notch's overhang: 1.23 MPa at its root against HCP's 0.30 MPa). This check reads the
settled state, the last frame at or before ``fracture.after_time`` (every bond is intact then), and maps
the along-flow tension at the ice surface against the distance from the front:

* the stress of each particle from its bonds' forces (:func:`postprocess.metrics.bond_fitted_stress`:
  the strain tensor that fits its bonds' elongations, times the lattice's isotropic stiffness);
* the surface: the top particle of every lattice column that lies above sea level, outside the held
  upstream band (:func:`postprocess.metrics.surface_particles`);
* per 10 m bin of distance from the front (initial positions), the largest along-flow stress sigma_xx
  there, against the perfect lattice's tensile strength along the flow, sigma_f = E eps_c / max_b
  (n_x^2 - nu_xy n_y^2 - nu_xz n_z^2) (:func:`glacier_setup.theory.lattice_failure_stress`; HCP 0.30 MPa,
  FCC 0.73 MPa at E = 1 GPa, eps_c = 3e-4; weak bonds lower it, to 0.57 x on the porous HCP bulk,
  docs/hidem.md);
* the bonds at or above eps_c in that frame anywhere (they break in the first steps of the fracture phase):
  by their strain alone, and, where the frame holds the particles' orientations, by the breakage rule's
  load eps + w |theta_i - theta_j| (:func:`postprocess.metrics.rule_load`), with the most loaded bond's
  load and its rotation term w |theta_i - theta_j| over eps_c.

A scene passes as "loaded, not pre-broken" when a zone of the surface, not one bin, carries a sizeable
fraction of the strength (:data:`ZONE`) while no bond starts above eps_c; the numbers are written, the
judgement is the reader's (``summary`` below carries them).

``python -m postprocess.prefracture RUN [--out DIR]`` writes ``RUN/post/prefracture.png`` and ``.json``.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from . import metrics as mt
from .runfolder import RunFolder

#: fractions of the strength whose zones are reported (the extent of the surface at or above each)
ZONE = (0.5, 0.7, 1.0)
BIN = 10.0   # m, bins of distance from the front


def lattice_constants(cfg) -> dict:
    """E (Pa) and nu of the lattice (not the beams'), and its tensile strength along the flow (Pa)."""
    from glacier_setup import physics as ph
    from glacier_setup import theory

    w = cfg.bonds.beam_width
    lat = cfg.particles.lattice
    if cfg.ice.modulus_of == "lattice":
        young = cfg.ice.young
    else:   # E = c kn / d with kn = E_b W^2 / L = E_b w^2 d
        young = ph.lattice_modulus_coefficient(lat, w * w) * cfg.ice.young * w * w
    nu = ph.affine_moduli(lat, w * w)["nu_xy"]
    eps_c = cfg.fracture.strain_threshold
    return dict(young=young, poisson=nu, eps_c=eps_c, strength=theory.lattice_failure_stress(young, eps_c, lat, w),
                lattice=lat, porosity=cfg.bonds.porosity)


def settled_frame_index(times: np.ndarray, after_time: float) -> int | None:
    """Index of the last frame at or before ``after_time`` (s), or None."""
    k = np.flatnonzero(np.asarray(times) <= after_time + 1e-9)
    return int(k[-1]) if len(k) else None


def check(run_dir, bin_width: float = BIN, max_distance: float | None = None) -> dict:
    """The numbers of the check for one run folder (see the module docstring); raises ValueError without a
    frame before fracture."""
    folder = RunFolder(run_dir).require(results=True)
    cfg = folder.config
    lc = lattice_constants(cfg)
    with folder.data() as rd:
        times = rd.frame_times()
        k = settled_frame_index(times, cfg.fracture.after_time if cfg.fracture.enabled else math.inf)
        if k is None:
            raise ValueError(f"{run_dir}: no frame at or before fracture.after_time = {cfg.fracture.after_time} s")
        fr = rd.frame(k)
        pairs, x0, length0 = rd.pairs, rd.position0, rd.length0
        fixed = rd.fixed
        d = float(rd.attrs["particle_diameter"])
        front = float(rd.attrs.get("front_x", np.nan))
        if not math.isfinite(front):
            front = float(x0[:, 0].max() + 0.5 * d)
    strain = fr["bond_strain"]
    intact = ~np.asarray(fr["bond_broken"], bool)
    sig = mt.bond_fitted_stress(fr["position"], pairs, strain, lc["young"], lc["poisson"], intact)
    top = mt.surface_particles(x0, d)
    sea = cfg.water.sea_level if cfg.water.enabled else -math.inf
    top = top[(fr["position"][top, 2] > sea) & ~fixed[top]]
    dist = front - x0[top, 0]
    L = max_distance or float(min(np.max(dist) + bin_width, 400.0))
    sxx = sig[top, 0]
    centres, peak = mt.largest_by_distance(dist, sxx, bin_width, L)
    ratio = peak / lc["strength"]
    valid = np.isfinite(ratio)
    j = int(np.nanargmax(ratio)) if valid.any() else -1
    zones = {}
    for z in ZONE:
        hot = valid & (ratio >= z)
        zones[f"{z:g}"] = dict(extent_m=float(hot.sum() * bin_width),
                               first_m=float(centres[hot].min() - 0.5 * bin_width) if hot.any() else None,
                               last_m=float(centres[hot].max() + 0.5 * bin_width) if hot.any() else None,
                               surface_share=float(np.mean(sxx >= z * lc["strength"])) if len(sxx) else 0.0)
    over = intact & (strain >= lc["eps_c"])
    load = mt.rule_load(fr, pairs, length0, cfg.fracture)
    rule = {}
    if load is not None and intact.any():
        top_bond = np.flatnonzero(intact)[int(np.argmax(load[intact]))]
        end_a, end_b = pairs[top_bond]
        rule = dict(bonds_at_or_above_eps_c_by_rule=int(np.sum(intact & (load >= lc["eps_c"]))),
                    largest_load_ratio=float(load[top_bond] / lc["eps_c"]),
                    largest_load_rotation_ratio=float((load[top_bond] - strain[top_bond]) / lc["eps_c"]),
                    largest_load_distance=float(front - 0.5 * (x0[end_a, 0] + x0[end_b, 0])))
    return dict(
        run=str(Path(run_dir)), time=float(fr["time"]), lattice=lc["lattice"], young=lc["young"],
        poisson=lc["poisson"], eps_c=lc["eps_c"], strength=lc["strength"], porosity=lc["porosity"],
        n_surface=int(len(top)), bin_width=bin_width, distance=centres.tolist(),
        surface_sxx_max=[None if not math.isfinite(v) else float(v) for v in peak],
        peak_ratio=float(ratio[j]) if j >= 0 else None, peak_distance=float(centres[j]) if j >= 0 else None,
        peak_stress=float(peak[j]) if j >= 0 else None, zones=zones,
        bonds_at_or_above_eps_c=int(over.sum()), largest_strain_ratio=float(np.max(strain[intact]) / lc["eps_c"])
        if intact.any() else None,
        largest_strain_distance=float(front - 0.5 * (x0[pairs[intact][np.argmax(strain[intact]), 0], 0]
                                                     + x0[pairs[intact][np.argmax(strain[intact]), 1], 0]))
        if intact.any() else None,
        surface_horizontal_max=float(np.nanmax(mt.horizontal_principal_stress(sig[top]))) if len(top) else None,
        bonds_at_or_above_eps_c_by_rule=rule.get("bonds_at_or_above_eps_c_by_rule"),
        largest_load_ratio=rule.get("largest_load_ratio"),
        largest_load_rotation_ratio=rule.get("largest_load_rotation_ratio"),
        largest_load_distance=rule.get("largest_load_distance"),
    )


def plot(result: dict, path: Path, title: str | None = None) -> Path:
    """Largest along-flow surface stress per bin against distance from the front, with the strength."""
    from .post import _plt

    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.0, 3.8), constrained_layout=True)
    x = np.asarray(result["distance"])
    y = np.array([np.nan if v is None else v for v in result["surface_sxx_max"]]) / 1e6
    sf = result["strength"] / 1e6
    ax.step(x, y, where="mid", color="C0", label="largest sigma_xx at the surface (above sea level)")
    ax.axhline(sf, color="C3", lw=1.2, label=f"lattice strength along the flow {sf:.2f} MPa ({result['lattice'].upper()})")
    for z, ls in zip(ZONE[:2], (":", "--")):
        ax.axhline(z * sf, color="C3", lw=0.8, ls=ls, label=f"{z:g} x strength")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel("distance from the front (m), initial position")
    ax.set_ylabel("along-flow stress (MPa)")
    ax.set_xlim(0, float(x.max() + 0.5 * result["bin_width"]) if len(x) else 1.0)
    extra = (f"; porosity {result['porosity']:g}: weak bonds lower the strength" if result["porosity"] else "")
    ax.set_title(title or f"settled state at t = {result['time']:g} s: peak {result['peak_ratio']:.2f} x strength at "
                 f"{result['peak_distance']:.0f} m; {result['bonds_at_or_above_eps_c']} bonds stretched to eps_c"
                 + ("" if result.get("bonds_at_or_above_eps_c_by_rule") is None else
                    f", {result['bonds_at_or_above_eps_c_by_rule']} at it by the rule") + extra,
                 fontsize=8)
    ax.legend(fontsize=7, loc="lower center", bbox_to_anchor=(0.5, 1.06), ncol=2, frameon=False)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write(run_dir, out: Path | None = None) -> dict:
    """Run the check, write ``prefracture.json`` and ``prefracture.png`` into ``out`` (default RUN/post)."""
    res = check(run_dir)
    out = Path(out) if out else Path(run_dir) / "post"
    out.mkdir(parents=True, exist_ok=True)
    (out / "prefracture.json").write_text(json.dumps(res, indent=1))
    plot(res, out / "prefracture.png")
    return res


def main(argv=None) -> int:
    import argparse

    ap = argparse.ArgumentParser(prog="python -m postprocess.prefracture", description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    r = write(a.run, a.out)
    z = r["zones"]
    print(f"{a.run}: t = {r['time']:g} s; largest surface sigma_xx {r['peak_stress'] / 1e6:.3f} MPa = "
          f"{r['peak_ratio']:.2f} x the strength {r['strength'] / 1e6:.3f} MPa at {r['peak_distance']:.0f} m from the "
          f"front; surface at >= 0.5 x: {z['0.5']['extent_m']:.0f} m, >= 0.7 x: {z['0.7']['extent_m']:.0f} m, "
          f">= 1 x: {z['1']['extent_m']:.0f} m; {r['bonds_at_or_above_eps_c']} bonds at or above eps_c (largest "
          f"strain {r['largest_strain_ratio']:.2f} eps_c at {r['largest_strain_distance']:.0f} m)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
