"""``hidem post``: figures, ParaView files and summary.json from a run folder.

Reads only the run folder (``run.h5``, ``manifest.json``), so it can be
re-run at any time; writes into ``DIR/post/``:

* ``energy.png``: kinetic energy (log axis) against time, fracture onset
  marked, broken bonds on a second axis (seed Fig. S1);
* ``crevasse_map.png``: plan view of bonds above sea level with strain above
  the threshold (default 0.01), coloured by strain; the percentage of broken
  bonds in the whole domain in the title (seed Figs. S2/S4);
* ``velocity_map.png``: surface velocity over the last second (m/day, seed Fig. S3);
* ``vtk/``: particles and bonds per frame plus ``run.pvd`` (ParaView);
* ``summary.json``: the numbers the study tables use.
"""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from . import metrics as mt
from .runfolder import RunData, RunFolder


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _label(run_dir: Path) -> str:
    return run_dir.resolve().name


# --------------------------------------------------------------------------
# summary
# --------------------------------------------------------------------------

def summarize(run, threshold: float = 0.01, window: float = 1.0) -> dict:
    """Study numbers of one run (a RunFolder or an open RunData; see module docstring)."""
    if isinstance(run, (str, Path)):
        run = RunFolder(run)
    if isinstance(run, RunFolder):
        with run.require(results=True).data() as rd:
            return summarize(rd, threshold, window)
    rd = run
    a = rd.attrs
    cfg = rd.config
    s = rd.series()
    pairs = rd.pairs
    last = rd.frame(-1)
    sea = cfg.water.sea_level
    water = cfg.water.enabled
    strain = last["bond_strain"]
    crev = mt.crevasse_bonds(last["position"], pairs, strain, sea, threshold, water)
    broken = last["bond_broken"]
    weak = rd.weak
    t_frac = cfg.fracture.after_time
    m = rd.manifest
    out = dict(
        run=_label(rd.dir), status=str(a.get("status", m.get("status", "?"))), completed=bool(a["completed"]),
        n_particles=int(len(rd.position0)), n_bonds=int(len(pairs)), particle_diameter=float(a["particle_diameter"]),
        dt=float(a["dt"]), time_end=float(last["time"]),
        broken_bonds=int(broken.sum()), broken_percent=100.0 * float(broken.mean()) if len(broken) else 0.0,
        weak_bonds=int(weak.sum()), broken_weak_bonds=int((broken & weak).sum()),
        broken_sound_bonds=int((broken & ~weak).sum()),
        particle_size=float(a.get("particle_size", a["particle_diameter"])),
        size_convention=str(a.get("size_convention", "diameter")),
        hidem_scale=float(a.get("hidem_scale", float(a["particle_diameter"]) / 2 ** (1 / 6))),
        kinetic_energy_end=float(s["kinetic_energy"][-1]),
        kinetic_energy_drop_by_fracture=mt.kinetic_energy_drop(s["time"], s["kinetic_energy"], t_frac),
        crevasse_threshold=threshold, crevasse_bonds=int(len(crev)),
        max_crevasse_strain=float(strain[crev].max()) if len(crev) else 0.0,
        max_strain_above_sea_level=float(np.max(strain[mt.crevasse_bonds(last["position"], pairs, strain, sea,
                                                                         -np.inf, water)], initial=0.0)),
        furthest_upstream_crevasse_from_front=mt.furthest_upstream_crevasse(
            last["position"], pairs, crev, float(a.get("front_x", np.nan))),
        wall_time_s=float(m.get("wall_time_s", np.nan)), n_steps=int(m.get("n_steps", 0)),
        setup_time_s=float(m.get("setup_time_s", np.nan)),
    )
    v = surface_velocity(rd, window)
    if v is not None:
        speed = np.linalg.norm(v["velocity"][:, :2], axis=1) * mt.SECONDS_PER_DAY
        out.update(surface_speed_median_m_per_day=float(np.median(speed)),
                   surface_speed_max_m_per_day=float(np.max(speed)), velocity_window=v["window"])
    # strict JSON: a quantity that does not exist (no open crevasse, no front) is null, never NaN
    return {k: (None if isinstance(v, float) and not np.isfinite(v) else v) for k, v in out.items()}


def surface_velocity(rd: RunData, window: float = 1.0):
    """Mean velocity of the surface particles over the last ``window`` s (between frames)."""
    times = rd.frame_times()
    if len(times) < 2:
        return None
    t_end = times[-1]
    k0 = int(np.argmin(np.abs(times - (t_end - window))))
    if k0 == len(times) - 1:
        k0 = len(times) - 2
    a, b = rd.frame(k0), rd.frame(-1)
    idx = mt.surface_particles(rd.position0, float(rd.attrs["particle_diameter"]))
    vel = mt.window_velocity(a["position"][idx], b["position"][idx], a["time"], b["time"])
    return dict(index=idx, velocity=vel, position=b["position"][idx], window=float(b["time"] - a["time"]),
                t0=a["time"], t1=b["time"])


# --------------------------------------------------------------------------
# figures
# --------------------------------------------------------------------------

def plot_energy(runs: list[RunData], path: Path, labels=None) -> None:
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.5, 4.5), constrained_layout=True)
    ax2 = ax.twinx() if len(runs) == 1 else None
    for k, rd in enumerate(runs):
        s = rd.series()
        lab = labels[k] if labels else _label(rd.dir)
        ke = np.maximum(s["kinetic_energy"], 1e-30)
        line, = ax.semilogy(s["time"], ke, lw=1.6, label=f"{lab}")
        if ax2 is not None:
            ax2.plot(s["time"], s["broken_bonds"], color="0.35", lw=1.0, ls="--", label="broken bonds")
    t_frac = runs[0].config.fracture.after_time
    if np.isfinite(t_frac):
        ax.axvline(t_frac, color="crimson", lw=1.0, ls=":")
        ax.text(t_frac, 0.98, " fracture on", color="crimson", transform=ax.get_xaxis_transform(), va="top")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("kinetic energy  $\\sum \\frac{1}{2} m v^2$  (J)")
    ax.grid(True, which="both", alpha=0.3)
    if ax2 is not None:
        ax2.set_ylabel("broken bonds (cumulative)")
        ax.set_title(f"Kinetic energy: {_label(runs[0].dir)}")
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(h1 + h2, ["kinetic energy"] + l2, loc="lower left")
    else:
        ax.set_title("Kinetic energy")
        ax.legend(loc="lower left", fontsize=8)
    fig.savefig(path, dpi=130)
    plt.close(fig)


def _plan_axes(ax, rd: RunData, pos: np.ndarray):
    a = rd.attrs
    front = float(a.get("front_x", np.nan))
    if np.isfinite(front):
        ax.axvline(front, color="k", lw=1.0, ls="--")
        ax.text(front, 1.0, " front", transform=ax.get_xaxis_transform(), va="bottom", fontsize=8)
    ax.set_xlabel("x, along flow (m)")
    ax.set_ylabel("y, across flow (m)")
    ax.set_aspect("equal")
    pad = float(a["particle_diameter"])
    ax.set_xlim(pos[:, 0].min() - pad, pos[:, 0].max() + pad)
    ax.set_ylim(pos[:, 1].min() - pad, pos[:, 1].max() + pad)


def plot_crevasses(rd: RunData, path: Path, threshold: float = 0.01, ax=None, title=None) -> None:
    """Plan view of crevasse bonds (above sea level, strain > threshold) coloured by strain, broken
    bonds marked; with its own figure also a side view (x-z) of where bonds broke."""
    plt = _plt()
    from matplotlib.collections import LineCollection

    a = rd.attrs
    last = rd.frame(-1)
    pos, strain, broken = last["position"], last["bond_strain"], last["bond_broken"]
    pairs = rd.pairs
    sea = rd.config.water.sea_level
    water = rd.config.water.enabled
    crev = mt.crevasse_bonds(pos, pairs, strain, sea, threshold, water)
    own = ax is None
    if own:
        fig, (ax, ax2) = plt.subplots(2, 1, figsize=(9, 7.5), constrained_layout=True,
                                      gridspec_kw=dict(height_ratios=[1, 1.2]))
    above = pos[:, 2] > sea if water else np.ones(len(pos), bool)
    ax.scatter(pos[above, 0], pos[above, 1], s=2, c="0.85", lw=0, zorder=1)
    pct = 100.0 * broken.mean() if len(broken) else 0.0
    mid = 0.5 * (pos[pairs[:, 0]] + pos[pairs[:, 1]])
    bb = np.flatnonzero(broken)
    bb_above = bb[mid[bb, 2] > sea] if water else bb
    if len(crev):
        seg = np.stack([pos[pairs[crev, 0], :2], pos[pairs[crev, 1], :2]], axis=1)
        vmax = max(float(np.percentile(strain[crev], 98)), threshold * 1.5)
        lc = LineCollection(seg, array=strain[crev], cmap="plasma", linewidths=2.0, zorder=2)
        lc.set_clim(threshold, vmax)
        ax.add_collection(lc)
        cb = ax.figure.colorbar(lc, ax=ax, shrink=0.8)
        cb.set_label("bond strain (1)")
    else:
        ax.text(0.5, 0.92, f"no bond above sea level with strain > {threshold:g}", transform=ax.transAxes,
                ha="center", va="top", color="0.3", fontsize=9)
    if len(bb_above):
        ax.plot(mid[bb_above, 0], mid[bb_above, 1], "x", color="k", ms=4, mew=0.8, zorder=3,
                label=f"broken bonds above sea level ({len(bb_above)})")
        ax.legend(loc="lower left", fontsize=8)
    _plan_axes(ax, rd, pos)
    ax.set_title(title or f"Crevasses (strain > {threshold:g}, above sea level) at t = {last['time']:.1f} s\n"
                 f"broken bonds: {pct:.2f} % of {len(broken)}")
    if own:
        ax2.scatter(pos[:, 0], pos[:, 2], s=2, c="0.85", lw=0, zorder=1)
        if len(bb):
            sc = ax2.scatter(mid[bb, 0], mid[bb, 2], c=rd.broken_time[bb], s=10, marker="x", cmap="viridis",
                             zorder=3, lw=0.8)
            cb2 = fig.colorbar(sc, ax=ax2, shrink=0.8)
            cb2.set_label("time the bond broke (s)")
        if water:
            ax2.axhline(sea, color="tab:blue", lw=1.0)
            ax2.text(pos[:, 0].min(), sea, " sea level", color="tab:blue", va="bottom", fontsize=8)
        front = float(a.get("front_x", np.nan))
        if np.isfinite(front):
            ax2.axvline(front, color="k", lw=1.0, ls="--")
        ax2.set_xlabel("x, along flow (m)")
        ax2.set_ylabel("z (m)")
        ax2.set_aspect("equal")
        ax2.set_title(f"Side view: where bonds broke ({len(bb)} of {len(broken)})")
        fig.savefig(path, dpi=130)
        plt.close(fig)


def plot_velocity(rd: RunData, path: Path, window: float = 1.0, ax=None, title=None) -> None:
    plt = _plt()
    v = surface_velocity(rd, window)
    own = ax is None
    if own:
        fig, ax = plt.subplots(figsize=(8, 4.8), constrained_layout=True)
    if v is None:
        ax.text(0.5, 0.5, "needs at least two frames", transform=ax.transAxes, ha="center")
    else:
        from matplotlib.colors import LogNorm

        speed = np.linalg.norm(v["velocity"][:, :2], axis=1) * mt.SECONDS_PER_DAY
        # a log scale: the slowly settling ice and fast broken-off pieces are both readable
        hi = max(float(speed.max()), 1e-6)
        lo = max(float(np.percentile(speed, 2)), hi * 1e-6, 1e-6)
        sc = ax.scatter(v["position"][:, 0], v["position"][:, 1], c=np.clip(speed, lo, hi), s=12, cmap="viridis",
                        lw=0, norm=LogNorm(vmin=lo, vmax=max(hi, lo * 1.01)))
        cb = ax.figure.colorbar(sc, ax=ax, shrink=0.8)
        cb.set_label("horizontal surface speed (m/day, log scale)")
        _plan_axes(ax, rd, v["position"])
        ax.set_title(title or f"Surface velocity, mean over {v['t0']:.1f}-{v['t1']:.1f} s")
    if own:
        fig.savefig(path, dpi=130)
        plt.close(fig)


# --------------------------------------------------------------------------
# entry points
# --------------------------------------------------------------------------

def post_run(run_dir: Path, window: float = 1.0, threshold: float = 0.01, vtk: bool = True) -> Path:
    """Write DIR/post/ (figures, VTK, summary.json); returns that folder."""
    folder = RunFolder(run_dir).require(results=True)
    out = folder.path / "post"
    out.mkdir(exist_ok=True)
    with folder.data() as rd:
        plot_energy([rd], out / "energy.png")
        plot_crevasses(rd, out / "crevasse_map.png", threshold)
        plot_velocity(rd, out / "velocity_map.png", window)
        summary = summarize(rd, threshold, window)
        if vtk:
            from .vtk import write_vtk

            write_vtk(rd, out / "vtk")
    folder.write_summary(summary)
    return out


def compare_runs(run_dirs: list[Path], out: Path, labels=None, threshold: float = 0.01, window: float = 1.0) -> Path:
    """Energy curves on one plot, crevasse and velocity maps side by side, summary.csv."""
    plt = _plt()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    runs = [RunFolder(d).require(results=True).data() for d in run_dirs]
    try:
        labels = labels or [_label(r.dir) for r in runs]
        plot_energy(runs, out / "energy_compare.png", labels)
        n = len(runs)
        for name, fn in (("crevasse_compare.png", lambda rd, ax, lab: plot_crevasses(rd, None, threshold, ax,
                                                                                      _crev_title(rd, lab))),
                         ("velocity_compare.png", lambda rd, ax, lab: plot_velocity(rd, None, window, ax, lab))):
            fig, axes = plt.subplots(n, 1, figsize=(8, 3.2 * n), constrained_layout=True, squeeze=False)
            for rd, ax, lab in zip(runs, axes[:, 0], labels):
                fn(rd, ax, lab)
            fig.savefig(out / name, dpi=110)
            plt.close(fig)
        rows = [summarize(rd, threshold, window) for rd in runs]
    finally:
        for r in runs:
            r.close()
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with open(out / "summary.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    return out


def _crev_title(rd: RunData, label: str) -> str:
    b = rd.frame(-1)["bond_broken"]
    return f"{label}: {100.0 * b.mean():.2f} % broken"
