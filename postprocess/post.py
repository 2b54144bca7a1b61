"""``hidem post``: figures, ParaView files and summary.json from a run folder.

Reads only the run folder (``run.h5``, ``manifest.json``), so it can be
re-run at any time; writes into ``DIR/post/``:

* ``energy.png``: kinetic energy (log axis) against time, fracture onset
  marked, broken bonds on a second axis (seed Fig. S1);
* ``crevasse_map.png``: plan view of bonds above sea level with strain above
  the threshold (default 0.01), coloured by strain; the percentage of broken
  bonds in the whole domain in the title (seed Figs. S2/S4);
* ``velocity_map.png``: surface velocity over the last second (m/day, seed Fig. S3);
* ``vtk/``: particles and bonds per frame plus ``run.pvd`` and a ParaView script (postprocess.vtk);
* ``gis/``: GeoTIFFs of crevasse density, largest strain and surface speed on the input grid, in its CRS
  (``--gis``; always for grid scenes; postprocess.gis);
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
        # the settling ratio: the peak kinetic energy up to the switch to fracture over that at the switch (seed
        # section 2.1: "reduced by more than an order of magnitude"); fast settling drives it to 1e16 and more
        settling_kinetic_energy_ratio=mt.kinetic_energy_drop(
            s["time"], s["kinetic_energy"], float(m.get("fracture_start_time", t_frac) or t_frac)),
        crevasse_threshold=threshold, crevasse_bonds=int(len(crev)),
        max_crevasse_strain=float(strain[crev].max()) if len(crev) else 0.0,
        max_strain_above_sea_level=float(np.max(strain[mt.crevasse_bonds(last["position"], pairs, strain, sea,
                                                                         -np.inf, water)], initial=0.0)),
        furthest_upstream_crevasse_from_front=mt.furthest_upstream_crevasse(
            last["position"], pairs, crev, float(a.get("front_x", np.nan))),
        wall_time_s=float(m.get("wall_time_s", np.nan)), n_steps=int(m.get("n_steps", 0)),
        setup_time_s=float(m.get("setup_time_s", np.nan)),
    )
    from glacier_setup.sanity import health_summary

    geometry = rd.geometry()   # the scene's rasters, written by the run (older runs: the manifest's health)
    if geometry is not None or cfg.bed.kind != "grid":
        health, _ = health_summary(cfg, geometry, last["position"], rd.broken_time)
    else:
        health = m.get("health", {})
    out["health"] = health
    v = mt.surface_velocity(rd, window)
    if v is not None:
        speed = mt.horizontal_speed_per_day(v["velocity"])
        out.update(surface_speed_median_m_per_day=float(np.median(speed)),
                   surface_speed_max_m_per_day=float(np.max(speed)), velocity_window=v["window"])
    # strict JSON: a quantity that does not exist (no open crevasse, no front) is null, never NaN
    return {k: (None if isinstance(v, float) and not np.isfinite(v) else v) for k, v in out.items()}


# --------------------------------------------------------------------------
# figures
# --------------------------------------------------------------------------

def legend_columns(labels: list[str], width_in: float, most: int = 4) -> int:
    """Columns for a legend above the axes that fits in ``width_in`` inches of 8-point text (about 14
    characters per inch, plus a handle of ~4 characters per entry): at most ``most``, at least 1."""
    if not labels:
        return 1
    col = max(len(t) for t in labels) + 6
    return max(1, min(most, len(labels), int(14.0 * width_in // col)))


def _legend_above(ax) -> float:
    """The legend just above the axes (between them and the title), in as many columns as fit: it never
    hides data and never pushes the axes aside. Returns the title's pad (points) that clears its rows
    (8-point text: about 11 points a row)."""
    h, lab = ax.get_legend_handles_labels()
    if not h:
        return 6.0
    ncol = legend_columns(lab, ax.get_position().width * ax.figure.get_figwidth(), 3)
    ax.legend(h, lab, loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=ncol, fontsize=8,
              frameon=False, borderaxespad=0.2)
    return legend_title_pad(len(lab), ncol)


def legend_title_pad(n_entries: int, ncol: int) -> float:
    """Title pad (points) above a legend of ``n_entries`` in ``ncol`` columns of 8-point text: 11 points a row
    plus 6 of margin."""
    rows = -(-n_entries // max(ncol, 1))
    return 6.0 + 11.0 * rows


def _colorbar(ax, mappable, label: str):
    """A colour bar glued to the right edge of ``ax`` (also for equal-aspect maps, where a normal one floats)."""
    cax = ax.inset_axes([1.015, 0.0, 0.022, 1.0])
    cb = ax.figure.colorbar(mappable, cax=cax)
    cb.set_label(label)
    return cb


def plot_energy(runs: list[RunData], path: Path, labels=None) -> None:
    """Kinetic energy (log) against time for each run; with one run, its broken bonds on a second axis."""
    plt = _plt()
    from matplotlib.ticker import MaxNLocator

    fig, ax = plt.subplots(figsize=(7.5, 4.8), constrained_layout=True)
    ax2 = ax.twinx() if len(runs) == 1 else None
    top = 0
    for k, rd in enumerate(runs):
        s = rd.series()
        lab = labels[k] if labels else _label(rd.dir)
        ke = np.maximum(s["kinetic_energy"], 1e-30)
        ax.semilogy(s["time"], ke, lw=1.6, label="kinetic energy" if ax2 is not None else lab)
        if ax2 is not None:
            ax2.step(s["time"], s["broken_bonds"], where="post", color="0.3", lw=1.0, ls="--", label="broken bonds")
            top = max(top, int(np.max(s["broken_bonds"], initial=0)))
    t_frac = runs[0].config.fracture.after_time
    if np.isfinite(t_frac):
        ax.axvline(t_frac, color="crimson", lw=1.0, ls=":", label="fracture switched on")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("kinetic energy  $\\sum \\frac{1}{2} m v^2$  (J)")
    ax.grid(True, which="both", alpha=0.3)
    handles, names = ax.get_legend_handles_labels()
    if ax2 is not None:
        ax2.set_ylabel("broken bonds (cumulative)")
        ax2.yaxis.set_major_locator(MaxNLocator(integer=True))
        ax2.set_ylim(0, max(top, 1) * 1.05)
        h2, l2 = ax2.get_legend_handles_labels()
        handles, names = handles + h2, names + l2
        title = f"Kinetic energy and broken bonds: {_label(runs[0].dir)}"
    else:
        title = "Kinetic energy"
    # the legend above the axes: it never hides a curve
    ax.legend(handles, names, loc="lower left", bbox_to_anchor=(0.0, 1.01),
              ncol=legend_columns(names, 0.8 * fig.get_figwidth()), fontsize=8, frameon=False, borderaxespad=0.0)
    fig.suptitle(title)
    fig.savefig(path, dpi=130)
    plt.close(fig)


def front_line(position0: np.ndarray, d: float) -> tuple[np.ndarray, np.ndarray]:
    """The ice front at t = 0 in plan view (m): for each strip of width d across flow, the furthest x + d/2,
    drawn as a step line over the strip's full width (so the line spans the ice from side to side).

    Works for every scene (synthetic or gridded, straight or curved fronts). Returns (x, y) of the line.
    """
    y = position0[:, 1]
    y0 = y.min() - 0.5 * d
    k = np.floor((y - y0) / d).astype(int)
    xs = np.full(k.max() + 1, -np.inf)
    np.maximum.at(xs, k, position0[:, 0])
    lx, ly = [], []
    for i in np.flatnonzero(np.isfinite(xs)):
        lo, hi = max(y0 + i * d, y.min() - 0.5 * d), min(y0 + (i + 1) * d, y.max() + 0.5 * d)
        lx += [xs[i] + 0.5 * d, xs[i] + 0.5 * d]
        ly += [lo, hi]
    return np.array(lx), np.array(ly)


def profile_lines(position0: np.ndarray, d: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Side view at t = 0: for each bin of width d along flow, the ice surface (max z + d/2) and the ice base
    (min z - d/2, the bed where the ice is grounded) (m). Returns (x, surface, base)."""
    x = position0[:, 0]
    k = np.floor((x - x.min()) / d).astype(int)
    top = np.full(k.max() + 1, -np.inf)
    bot = np.full(k.max() + 1, np.inf)
    np.maximum.at(top, k, position0[:, 2])
    np.minimum.at(bot, k, position0[:, 2])
    ok = np.isfinite(top)
    xc = x.min() + (np.arange(len(top)) + 0.5) * d
    return xc[ok], top[ok] + 0.5 * d, bot[ok] - 0.5 * d


class PlanFrame:
    """How plan views are drawn: the model frame in metres (synthetic scenes), or the input grid's own map
    frame in km for grid scenes (easting / northing when the input carried a CRS), turned back when the model
    frame was turned from it (postprocess.gis.to_map)."""

    def __init__(self, rd: RunData):
        a = rd.attrs
        self.map = a.get("map_grid") is not None
        self.turned = bool(a.get("map_turned", False))
        crs = str(a.get("crs", "") or "")
        self.scale = 1e-3 if self.map else 1.0
        if not self.map:
            self.labels = ("x, along flow (m)", "y, across flow (m)")
        elif crs:
            self.labels = ("easting (km)", "northing (km)")
        else:
            self.labels = ("x of the input grid (km)", "y of the input grid (km)")
        self.d = float(a["particle_diameter"]) * self.scale

    def __call__(self, pts: np.ndarray) -> np.ndarray:
        """(N, 2+) model-frame points (m) -> (N, 2) plotted coordinates."""
        if not self.map:
            return np.asarray(pts)[:, :2]
        from .gis import to_map

        return to_map(np.asarray(pts)[:, :2], self.turned) * self.scale


def _plan_axes(ax, rd: RunData, pos: np.ndarray, limits=None, frame: "PlanFrame | None" = None):
    """Front line, labels, equal aspect and limits of a plan view; ``pos`` already in the plotted frame."""
    frame = frame or PlanFrame(rd)
    fx, fy = front_line(rd.position0, float(rd.attrs["particle_diameter"]))
    f = frame(np.column_stack([fx, fy]))
    ax.plot(f[:, 0], f[:, 1], color="k", lw=1.0, ls="--", label="front at t = 0", zorder=4)
    ax.set_xlabel(frame.labels[0])
    ax.set_ylabel(frame.labels[1])
    ax.set_aspect("equal")
    if frame.map:   # whole map coordinates, never an offset ("-1.2e3" above the axis)
        ax.ticklabel_format(useOffset=False, style="plain")
    if limits is None:
        limits = _extent([pos], frame.d)
    ax.set_xlim(*limits[0])
    ax.set_ylim(*limits[1])


def _extent(positions: list[np.ndarray], pad: float):
    allp = np.concatenate(positions)
    return ((allp[:, 0].min() - pad, allp[:, 0].max() + pad), (allp[:, 1].min() - pad, allp[:, 1].max() + pad))


def _strain_top(crevasse_strains: np.ndarray, threshold: float) -> float:
    """Top of the strain colour scale: the 98th percentile of the crevasse strains, at least 1.5 x threshold."""
    return max(float(np.percentile(crevasse_strains, 98)) if len(crevasse_strains) else 0.0, threshold * 1.5)


def crevasse_scale(rd: RunData, threshold: float) -> float:
    """Top of the strain colour scale (:func:`_strain_top`) of a run's last frame."""
    last = rd.frame(-1)
    cfg = rd.config
    crev = mt.crevasse_bonds(last["position"], rd.pairs, last["bond_strain"], cfg.water.sea_level, threshold,
                             cfg.water.enabled)
    return _strain_top(last["bond_strain"][crev], threshold)


def plot_crevasses(rd: RunData, path: Path, threshold: float = 0.01, ax=None, title=None, vmax=None,
                   limits=None) -> None:
    """Plan view of crevasse bonds (above sea level, strain > threshold) coloured by strain, broken
    bonds marked; with its own figure also a side view (x-z) of where bonds broke, with the ice surface,
    the ice base and sea level at t = 0. ``vmax``: strain at the top of the colour scale (shared across
    the panels of a comparison); ``limits``: ((x0, x1), (y0, y1)) of the map (m)."""
    plt = _plt()
    from matplotlib.collections import LineCollection

    last = rd.frame(-1)
    pos, strain, broken = last["position"], last["bond_strain"], last["bond_broken"]
    pairs = rd.pairs
    d = float(rd.attrs["particle_diameter"])
    sea = rd.config.water.sea_level
    water = rd.config.water.enabled
    crev = mt.crevasse_bonds(pos, pairs, strain, sea, threshold, water)
    own = ax is None
    if own:
        fig, (ax, ax2) = plt.subplots(2, 1, figsize=(9, 8), constrained_layout=True,
                                      gridspec_kw=dict(height_ratios=[1, 1.2]))
    above = pos[:, 2] > sea if water else np.ones(len(pos), bool)
    frame = PlanFrame(rd)
    p2 = frame(pos)
    ax.scatter(p2[above, 0], p2[above, 1], s=5, c="0.72", lw=0, zorder=1)
    pct = 100.0 * broken.mean() if len(broken) else 0.0
    mid = 0.5 * (pos[pairs[:, 0]] + pos[pairs[:, 1]])
    bb = np.flatnonzero(broken)
    bb_above = bb[mid[bb, 2] > sea] if water else bb
    vmax = vmax if vmax is not None else _strain_top(strain[crev], threshold)
    seg = np.stack([p2[pairs[crev, 0]], p2[pairs[crev, 1]]], axis=1) if len(crev) else np.zeros((0, 2, 2))
    lc = LineCollection(seg, array=strain[crev], cmap="plasma", linewidths=2.0, zorder=2)
    lc.set_clim(threshold, vmax)
    ax.add_collection(lc)
    _colorbar(ax, lc, "bond strain (1)")
    if not len(crev):
        ax.text(0.5, 0.92, f"no bond above sea level with strain > {threshold:g}", transform=ax.transAxes,
                ha="center", va="top", color="0.3", fontsize=9, zorder=5,
                bbox=dict(facecolor="white", edgecolor="none", alpha=0.85))
    if len(bb_above):
        m2 = frame(mid[bb_above])
        ax.plot(m2[:, 0], m2[:, 1], "x", color="k", ms=4, mew=0.8, zorder=3,
                label=f"broken bonds above sea level ({len(bb_above)})")
    _plan_axes(ax, rd, p2, limits, frame)
    pad = _legend_above(ax)
    ax.set_title(title or f"Crevasses (strain > {threshold:g}, above sea level) at t = {last['time']:.1f} s\n"
                 f"broken bonds: {pct:.2f} % of {len(broken)}", pad=pad)
    if own:
        # map scenes: along-flow distance from the modelled ice's upstream edge (map coordinates would need an
        # offset on this equal-aspect metre axis)
        x0 = float(rd.position0[:, 0].min()) if frame.map else 0.0
        ax2.scatter(pos[:, 0] - x0, pos[:, 2], s=5, c="0.72", lw=0, zorder=1)
        xs, top, base = profile_lines(rd.position0, d)
        ax2.plot(xs - x0, top, color="0.25", lw=1.0, label="ice surface at t = 0")
        grounded = rd.config.bed.kind != "none"
        ax2.plot(xs - x0, base, color="saddlebrown" if grounded else "0.25", lw=1.2,
                 label="ice base at t = 0 (the bed where grounded)" if grounded else "ice base at t = 0")
        if len(bb):
            sc = ax2.scatter(mid[bb, 0] - x0, mid[bb, 2], c=rd.broken_time[bb], s=10, marker="x", cmap="viridis",
                             zorder=3, lw=0.8)
            _colorbar(ax2, sc, "time the bond broke (s)")
        if water:
            ax2.axhline(sea, color="tab:blue", lw=1.0, label="sea level")
        ax2.set_xlabel("along flow from the upstream edge of the ice (m)" if frame.map else "x, along flow (m)")
        ax2.set_ylabel("z (m)")
        ax2.set_aspect("equal")
        ax2.set_title(f"Side view: where bonds broke ({len(bb)} of {len(broken)})", pad=_legend_above(ax2))
        fig.savefig(path, dpi=130)
        plt.close(fig)


#: Above this horizontal speed (m/day) the map shows moving pieces, not flow (fast outlet glaciers: ~10-50 m/day).
FLOW_LIKE_SPEED = 100.0


def _speed_range(speed: np.ndarray) -> tuple[float, float]:
    """(lo, hi) of a log speed scale (m/day): 2nd percentile to maximum, both above 1e-6 x the maximum."""
    hi = max(float(speed.max()), 1e-6)
    return max(float(np.percentile(speed, 2)), hi * 1e-6, 1e-6), hi


def speed_scale(rd: RunData, window: float) -> tuple[float, float] | None:
    """(lo, hi) of the horizontal surface speed (m/day) of a run (:func:`_speed_range`); None without frames."""
    v = mt.surface_velocity(rd, window)
    return None if v is None else _speed_range(mt.horizontal_speed_per_day(v["velocity"]))


def plot_velocity(rd: RunData, path: Path, window: float = 1.0, ax=None, title=None, clim=None,
                  limits=None) -> None:
    """Horizontal speed of the surface particles, mean over the last ``window`` s (m/day, log colour scale).

    The model is brittle-elastic (no creep), so these are the motions of settling, breaking and calved
    ice over the window, not glacier flow; the caption says so. ``clim``: (lo, hi) m/day shared across
    the panels of a comparison.
    """
    plt = _plt()
    v = mt.surface_velocity(rd, window)
    own = ax is None
    if own:
        fig, ax = plt.subplots(figsize=(8, 5.2), constrained_layout=True)
    if v is None:
        ax.text(0.5, 0.5, "needs at least two frames", transform=ax.transAxes, ha="center")
    else:
        from matplotlib.colors import LogNorm

        speed = mt.horizontal_speed_per_day(v["velocity"])
        lo, hi = clim if clim is not None else _speed_range(speed)
        frame = PlanFrame(rd)
        p2 = frame(v["position"])
        sc = ax.scatter(p2[:, 0], p2[:, 1], c=np.clip(speed, lo, hi), s=14, cmap="viridis",
                        lw=0, norm=LogNorm(vmin=lo, vmax=max(hi, lo * 1.01)))
        _colorbar(ax, sc, "horizontal surface speed (m/day, log scale)")
        _plan_axes(ax, rd, p2, limits, frame)
        pad = _legend_above(ax)
        ax.set_title(title or f"Surface speed, mean over t = {v['t0']:.1f}-{v['t1']:.1f} s "
                     f"({v['window']:.2g} s window)", pad=pad)
        fast = float(np.mean(speed > FLOW_LIKE_SPEED))
        note = ("motion over the window of a brittle-elastic model (settling, fracture, calved pieces), not flow")
        if fast > 0:
            note += f"; {100 * fast:.0f} % of the surface moves faster than {FLOW_LIKE_SPEED:g} m/day"
        import textwrap

        ax.set_xlabel(frame.labels[0] + "\n" + "\n".join(textwrap.wrap(f"({note})", 95)), fontsize=9)
    if own:
        fig.savefig(path, dpi=130)
        plt.close(fig)


# --------------------------------------------------------------------------
# entry points
# --------------------------------------------------------------------------

def post_run(run_dir: Path, window: float = 1.0, threshold: float = 0.01, vtk: bool = True,
             gis: bool | None = None) -> Path:
    """Write DIR/post/ (figures, VTK, summary.json; GeoTIFFs in post/gis when ``gis``, by default for grid
    scenes); returns that folder."""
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

            write_vtk(rd, out / "vtk", rd.config.fracture)
        if gis or (gis is None and rd.config.scene.kind == "grid"):
            from .gis import write_gis

            write_gis(rd, out / "gis", threshold, window)
    folder.write_summary(summary)
    return out


#: what compare_runs writes into its folder (``post --compare`` replaces only such a folder)
COMPARE_ENTRIES = ("energy_compare.png", "crevasse_compare.png", "velocity_compare.png", "summary.csv")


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
        # one colour scale and one map extent per quantity across the panels, so they can be compared
        vmax = max(crevasse_scale(rd, threshold) for rd in runs)
        scales = [sc for sc in (speed_scale(rd, window) for rd in runs) if sc is not None]
        clim = (min(sc[0] for sc in scales), max(sc[1] for sc in scales)) if scales else None
        frames = [PlanFrame(rd) for rd in runs]
        pad = max(f.d for f in frames)
        limits = _extent([f(rd.frame(-1)["position"]) for f, rd in zip(frames, runs)]
                         + [f(rd.position0) for f, rd in zip(frames, runs)], pad)
        for name, fn in (("crevasse_compare.png",
                          lambda rd, ax, lab: plot_crevasses(rd, None, threshold, ax, _crev_title(rd, lab), vmax,
                                                             limits)),
                         ("velocity_compare.png",
                          lambda rd, ax, lab: plot_velocity(rd, None, window, ax, lab, clim, limits))):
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
