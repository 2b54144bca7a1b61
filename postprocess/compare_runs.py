"""One run against a reference run of the same scene, and the spread of an ensemble (numpy only).

Used by the speed-accuracy benchmark (``benchmarks/speed_accuracy.py``) and
its report (``benchmarks/perf_report.py``); it reads run folders through
:class:`~postprocess.runfolder.RunFolder` only.

Errors of a run against a reference (:func:`errors`):

* ``ke_error``: settling phase, the largest relative difference of the mean
  kinetic energy in 0.5 s windows (fast settling changes this curve on
  purpose);
* ``ke_error_fracture``: fracture phase, the relative L1 difference of the
  windowed curve, sum |KE - KE_ref| / sum KE_ref, and ``peak_shift`` (s), the
  shift of its largest window (calving is a threshold event: its timing is
  what moves);
* ``broken_percent``, ``broken_error``: broken bonds at the end (%), and their
  relative difference from the reference's;
* ``crevasse_overlap``: Jaccard overlap of the two sets of broken bonds
  (1 = identical; NaN when the packings differ);
* ``tip_error``: relative error of the tip deflection (mean vertical
  displacement of the particles within half a diameter of the largest x) at
  the fracture time, for scenes with a free end.

Fracture in a glacier scene is chaotic: two runs whose steps differ by 0.1 %
can break 30 % different numbers of bonds. :func:`ensemble` gives the mean
and the standard deviation of such a set, the noise floor a setting's error
is judged against (:func:`within_noise`).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .runfolder import RunFolder

WINDOW = 0.5   # s, width of the kinetic-energy windows


@dataclass
class RunRecord:
    """What the comparisons need of one run folder (SI units)."""

    name: str
    status: str
    time: np.ndarray          # s, series times
    ke: np.ndarray            # J, kinetic energy series
    broken: np.ndarray        # (M,) bool at the last frame
    t_end: float              # s, time of the last frame
    t_frac: float             # s, fracture.after_time (inf without fracture)
    dt: float                 # s, the run's (fracture-phase) step
    wall: float               # s, wall time of the time stepping
    n_particles: int
    t_sim: float              # s, simulated time reached
    duration: float           # s, configured
    tip_deflection: float | None = None   # m, at the fracture time
    failure: dict | None = None
    max_overload: float | None = None
    median_overload: float | None = None
    ke_drop: float | None = None

    @property
    def broken_percent(self) -> float:
        return 100.0 * float(self.broken.mean()) if len(self.broken) else 0.0

    @classmethod
    def from_folder(cls, path: str | Path) -> "RunRecord | None":
        """The record of a run folder, or None when it has no results yet."""
        rf = RunFolder(path)
        if not (rf.path / "run.h5").is_file() or not (rf.path / "manifest.json").is_file():
            return None
        cfg = rf.config
        m = rf.manifest
        with rf.data() as rd:
            names = rd.frame_names()
            if not names:
                return None
            s = rd.series()
            last = rd.frame(len(names) - 1)
            t_frac = cfg.fracture.after_time if cfg.fracture.enabled else np.inf
            tip = None
            times = rd.frame_times()
            if np.isfinite(t_frac) and len(times):
                fr = rd.frame(int(np.argmin(np.abs(times - t_frac))))
                x0 = rd.position0
                sel = x0[:, 0] > x0[:, 0].max() - 0.5 * cfg.sphere_diameter
                tip = float(-(fr["position"][sel, 2] - x0[sel, 2]).mean())
            return cls(name=rf.path.name, status=rf.status, time=s["time"], ke=s["kinetic_energy"],
                       broken=np.asarray(last["bond_broken"], dtype=bool), t_end=float(last["time"]),
                       t_frac=float(t_frac), dt=float(m.get("dt", np.nan)),
                       wall=float(m.get("wall_time_s", np.nan)), n_particles=int(m.get("n_particles", 0)),
                       t_sim=float(m.get("simulated_time") or 0.0), duration=cfg.run.duration,
                       tip_deflection=tip, failure=m.get("failure"), max_overload=m.get("max_overload"),
                       median_overload=m.get("median_overload"), ke_drop=m.get("kinetic_energy_drop_at_fracture"))


def windowed(time_: np.ndarray, ke: np.ndarray, width: float, t_end: float) -> np.ndarray:
    """Mean of ``ke`` in consecutive windows [k w, (k+1) w) up to ``t_end`` (NaN for an empty window)."""
    edges = np.arange(0.0, t_end + 1e-9, width)
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        sel = (time_ >= a) & (time_ < b)
        out.append(ke[sel].mean() if sel.any() else np.nan)
    return np.array(out)


def errors(run: RunRecord, ref: RunRecord) -> dict:
    """The errors of ``run`` against ``ref`` (see the module docstring)."""
    T = min(run.t_end, ref.t_end)
    a = windowed(run.time, run.ke, WINDOW, T)
    b = windowed(ref.time, ref.ke, WINDOW, T)
    ok = np.isfinite(a) & np.isfinite(b) & (b > 0)
    t0 = np.arange(len(a)) * WINDOW
    early = ok & (t0 < ref.t_frac - 1e-9)
    late = ok & (t0 >= ref.t_frac - 1e-9)
    out = dict(
        ke_error=float(np.max(np.abs(a[early] / b[early] - 1))) if early.any() else np.nan,
        ke_error_fracture=float(np.sum(np.abs(a[late] - b[late])) / np.sum(b[late])) if late.any() else np.nan,
        peak_shift=float(t0[late][np.argmax(a[late])] - t0[late][np.argmax(b[late])]) if late.any() else np.nan,
        broken_percent=run.broken_percent)
    pb = ref.broken_percent
    out["broken_error"] = abs(run.broken_percent - pb) / pb if pb > 0 else np.nan
    if run.broken.shape == ref.broken.shape:
        union = np.sum(run.broken | ref.broken)
        out["crevasse_overlap"] = float(np.sum(run.broken & ref.broken) / union) if union else 1.0
    else:
        out["crevasse_overlap"] = np.nan
    if run.tip_deflection is not None and ref.tip_deflection:
        out["tip_error"] = abs(run.tip_deflection / ref.tip_deflection - 1)
    return out


@dataclass
class Ensemble:
    """Broken-bond percentages of runs that differ only by a negligible perturbation."""

    values: np.ndarray   # %, one per member

    @property
    def n(self) -> int:
        return len(self.values)

    @property
    def mean(self) -> float:
        return float(np.mean(self.values))

    @property
    def sd(self) -> float:
        """Sample standard deviation (ddof = 1); NaN for fewer than 2 members."""
        return float(np.std(self.values, ddof=1)) if self.n >= 2 else np.nan

    @property
    def sem(self) -> float:
        """Standard error of the mean."""
        return self.sd / np.sqrt(self.n) if self.n >= 2 else np.nan


def ensemble(records: list) -> Ensemble:
    """The broken-bond ensemble of completed records (others are left out)."""
    vals = [r.broken_percent for r in records if r is not None and r.status == "completed"]
    return Ensemble(np.array(vals, dtype=float))


def within_noise(a: Ensemble, b: Ensemble, k: float = 2.0) -> bool:
    """True when the two ensemble means differ by at most k combined standard errors (pooled sd for one-member
    sides: a single run is judged against the other side's spread)."""
    sd_a = a.sd if a.n >= 2 else b.sd
    sd_b = b.sd if b.n >= 2 else a.sd
    if not (np.isfinite(sd_a) and np.isfinite(sd_b)):
        return False
    se = np.sqrt(sd_a ** 2 / a.n + sd_b ** 2 / b.n)
    return abs(a.mean - b.mean) <= k * se


@dataclass
class PowerLaw:
    """A fit y = a x^b in log-log space (see :func:`power_law_fit`)."""

    exponent: float        # b
    prefactor: float       # a (units of y at x = 1)
    se_residual: float     # standard error of b from the residuals (NaN for fewer than 3 points)
    se_noise: float        # standard error of b from a known relative noise of y (NaN when not given)
    n: int

    @property
    def se(self) -> float:
        """The larger of the two standard errors that exist (NaN if neither does)."""
        v = [e for e in (self.se_residual, self.se_noise) if np.isfinite(e)]
        return max(v) if v else np.nan

    def __call__(self, x):
        return self.prefactor * np.asarray(x, dtype=float) ** self.exponent

    def sigmas_from(self, exponent: float) -> float:
        """How many standard errors ``exponent`` lies from the fitted one (NaN without an s.e.)."""
        return abs(exponent - self.exponent) / self.se if np.isfinite(self.se) and self.se > 0 else np.nan


def power_law_fit(x, y, rel_noise: float | None = None) -> PowerLaw:
    """Least-squares fit of log y = log a + b log x over the points with x > 0 and y > 0.

    Standard errors of the exponent b (ordinary least squares, Sxx = sum (log x - mean)^2):

    * from the residuals, se = sqrt(sum r^2 / (n - 2) / Sxx), needs n >= 3;
    * from a known relative noise s of every y (e.g. an ensemble's sd / mean), se = s / sqrt(Sxx)
      (for small s the noise of log y is s).

    Parameters
    ----------
    x, y : array_like
        Positive abscissae (e.g. particle sizes, m) and values (e.g. broken bonds, %).
    rel_noise : float, optional
        Relative standard deviation of each y.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = (x > 0) & (y > 0) & np.isfinite(x) & np.isfinite(y)
    lx, ly = np.log(x[ok]), np.log(y[ok])
    n = int(ok.sum())
    if n < 2 or np.ptp(lx) == 0:
        raise ValueError(f"power_law_fit: needs two points with distinct positive x and positive y, got {n}")
    sxx = float(np.sum((lx - lx.mean()) ** 2))
    b = float(np.sum((lx - lx.mean()) * (ly - ly.mean())) / sxx)
    a = float(np.exp(ly.mean() - b * lx.mean()))
    resid = ly - (np.log(a) + b * lx)
    se_r = float(np.sqrt(np.sum(resid ** 2) / (n - 2) / sxx)) if n >= 3 else np.nan
    se_n = float(rel_noise / np.sqrt(sxx)) if rel_noise is not None and np.isfinite(rel_noise) else np.nan
    return PowerLaw(b, a, se_r, se_n, n)


__all__ = ["RunRecord", "errors", "windowed", "Ensemble", "ensemble", "within_noise", "WINDOW", "PowerLaw", "power_law_fit"]
