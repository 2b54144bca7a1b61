"""Ensemble statistics: t intervals for means, Welch intervals for differences, a weighted power-law fit.

Fracture in these runs is chaotic: one run is one draw from the distribution of outcomes of a scene, so
every claim of the study rests on ensembles (runs that differ by their seed: the lattice origin shift and
the weak-bond pattern, each settling on its own) and on 95 % intervals from them. Plain numpy and
scipy.stats.t; the textbook formulas, each with its degrees of freedom:

* **mean of one ensemble** (Student): n members x_k, mean m, sample sd s (ddof 1), se = s / sqrt(n),
  interval m +- t(1 - a/2; n - 1) se.
* **difference of two ensembles** (Welch 1947, Satterthwaite 1946): d = m_b - m_a,
  se = sqrt(s_a^2/n_a + s_b^2/n_b), nu = se^4 / [(s_a^2/n_a)^2/(n_a - 1) + (s_b^2/n_b)^2/(n_b - 1)],
  interval d +- t(1 - a/2; nu) se.
* **difference of paired ensembles** (Student's paired t): where member k of both sides shares what varies
  between members (the same seed: the same lattice shift, weak-bond pattern and settling draw), the
  differences d_k = b_k - a_k form one ensemble, interval mean(d) +- t(1 - a/2; n - 1) s_d / sqrt(n). The
  share of the spread the two sides have in common cancels, so it is narrower than Welch's when the seed
  moves both sides alike, and valid whether or not it does.
* **power law y = A x^b through ensemble means** (weighted least squares on logs): y_i = ln m_i with
  variance v_i = (se_i / m_i)^2 (the delta method), weights w_i = 1 / v_i, u_i = ln x_i,
  b = sum w (u - u_w)(y - y_w) / S, S = sum w (u - u_w)^2, so b = sum c_i y_i with c_i = w_i (u_i - u_w) / S
  and var(b) = sum c_i^2 v_i = 1 / S. The v_i are estimated from n_i - 1 degrees of freedom each, so b's
  interval takes Satterthwaite's nu = (sum c_i^2 v_i)^2 / sum (c_i^2 v_i)^2 / (n_i - 1). When the points
  scatter about the line more than their ensembles say (a reduced chi^2 = sum w r^2 / (k - 2) above 1:
  the law is not exact), the residual-scaled se sqrt(chi^2_red / S) with k - 2 degrees of freedom gives
  the wider interval. The wider of the two is reported (:attr:`PowerLawFit.interval`): with weights
  estimated from 2-4 degrees of freedom per point the ensemble interval alone covers the true exponent
  in only 88-92 % of synthetic studies (4 sizes, 3-8 members), the wider one in 96-98 %
  (tests/test_stats.py): conservative, as a verdict needs.

Verdicts are read from intervals only (:func:`relation`): an interval that lies wholly on one side of a
reference value is "above" / "below" it, otherwise it "contains" it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

LEVEL = 0.95


def t_quantile(dof: float, level: float = LEVEL) -> float:
    """The two-sided Student t quantile t(1 - (1 - level)/2; dof) (scipy.stats.t.ppf); inf for dof <= 0."""
    from scipy.stats import t

    if not dof > 0:
        return math.inf
    return float(t.ppf(0.5 + 0.5 * level, dof))


@dataclass(frozen=True)
class Interval:
    """An estimate with its two-sided interval: ``value``, ``se`` (its standard error), ``dof`` (degrees of
    freedom of the t quantile), ``t`` (the quantile), ``lo``, ``hi``, ``level``, ``n`` (members or points)."""

    value: float
    se: float
    dof: float
    t: float
    lo: float
    hi: float
    level: float
    n: int

    @property
    def half(self) -> float:
        """Half-width of the interval, t se."""
        return self.t * self.se

    @property
    def finite(self) -> bool:
        return math.isfinite(self.lo) and math.isfinite(self.hi)

    def contains(self, x: float) -> bool:
        return self.finite and self.lo <= x <= self.hi

    def text(self, nd: int = 2) -> str:
        """"v [lo, hi]" with ``nd`` decimals ("v [no interval]" when it is not finite)."""
        if not self.finite:
            return f"{self.value:.{nd}f} [no interval]"
        return f"{self.value:.{nd}f} [{self.lo:.{nd}f}, {self.hi:.{nd}f}]"


def _interval(value: float, se: float, dof: float, n: int, level: float) -> Interval:
    t = t_quantile(dof, level)
    half = t * se if math.isfinite(se) else math.nan
    lo, hi = (value - half, value + half) if math.isfinite(half) else (math.nan, math.nan)
    return Interval(float(value), float(se), float(dof), float(t), float(lo), float(hi), level, int(n))


@dataclass(frozen=True)
class Ensemble:
    """One study point's members: ``values`` (one per run), their ``mean``, sample ``sd`` (ddof 1) and the
    Student interval of the mean (:func:`mean_interval`)."""

    values: tuple
    mean: float
    sd: float
    interval: Interval

    @property
    def n(self) -> int:
        return len(self.values)

    @property
    def se(self) -> float:
        return self.interval.se


def mean_interval(values, level: float = LEVEL) -> Ensemble:
    """Mean of an ensemble with its Student interval m +- t(n - 1) s / sqrt(n).

    One member gives the mean with no interval (se, lo, hi NaN): one run carries no verdict.
    """
    v = np.asarray([float(x) for x in values], dtype=float)
    if len(v) == 0:
        raise ValueError("mean_interval: an ensemble needs at least one member")
    m = float(v.mean())
    if len(v) < 2:
        return Ensemble(tuple(v), m, math.nan, _interval(m, math.nan, 0, 1, level))
    sd = float(v.std(ddof=1))
    return Ensemble(tuple(v), m, sd, _interval(m, sd / math.sqrt(len(v)), len(v) - 1, len(v), level))


def welch_interval(a, b, level: float = LEVEL) -> Interval:
    """The difference mean(b) - mean(a) of two ensembles with Welch's interval (unequal variances).

    se = sqrt(s_a^2/n_a + s_b^2/n_b), degrees of freedom from the Welch-Satterthwaite equation. NaN interval
    when either ensemble has fewer than two members; with both spreads zero the se is 0 and so is the
    interval's width (dof inf).
    """
    ea, eb = (x if isinstance(x, Ensemble) else mean_interval(x, level) for x in (a, b))
    d = eb.mean - ea.mean
    if ea.n < 2 or eb.n < 2:
        return _interval(d, math.nan, 0, ea.n + eb.n, level)
    va, vb = ea.sd ** 2 / ea.n, eb.sd ** 2 / eb.n
    se2 = va + vb
    if se2 == 0:
        return _interval(d, 0.0, math.inf, ea.n + eb.n, level)
    dof = se2 ** 2 / (va ** 2 / (ea.n - 1) + vb ** 2 / (eb.n - 1))
    return _interval(d, math.sqrt(se2), dof, ea.n + eb.n, level)


def paired_interval(a, b, level: float = LEVEL) -> Interval:
    """The mean of the paired differences b_k - a_k with its Student interval (n - 1 dof): member k of ``a``
    and of ``b`` must share their seed. NaN interval with fewer than two pairs; raises ValueError when the
    sides differ in length."""
    a, b = (np.asarray([float(x) for x in v], dtype=float) for v in (a, b))
    if a.shape != b.shape:
        raise ValueError(f"paired_interval: {len(a)} and {len(b)} members cannot be paired one to one")
    return mean_interval(b - a, level).interval if len(a) else _interval(math.nan, math.nan, 0, 0, level)


def ratio_interval(a, b, level: float = LEVEL) -> Interval:
    """The ratio of the geometric means of two ensembles of positive values, gm(b) / gm(a), with its interval:
    Welch's interval of mean(ln b) - mean(ln a) (:func:`welch_interval`), exponentiated.

    For a share that cannot be negative and whose members spread over a factor (broken bonds: 0.42-2.46 % in
    one ensemble) the log scale keeps the interval positive and weighs a large member as a factor, not as an
    offset. ``value``, ``lo``, ``hi`` are ratios (1: no change); ``se`` and ``dof`` are those of the log
    difference. Raises ValueError if a value is not positive (a ratio of a zero has no log scale).
    """
    va, vb = (np.asarray([float(x) for x in side], dtype=float) for side in (a, b))
    if (va <= 0).any() or (vb <= 0).any() or not (np.isfinite(va).all() and np.isfinite(vb).all()):
        raise ValueError("ratio_interval needs positive finite values on both sides")
    d = welch_interval(np.log(va), np.log(vb), level)   # exp keeps a NaN end (too few members) NaN
    return Interval(math.exp(d.value), d.se, d.dof, d.t, math.exp(d.lo), math.exp(d.hi), level, d.n)


def clopper_pearson(k: int, n: int, level: float = LEVEL) -> tuple[float, float]:
    """The exact (Clopper-Pearson) two-sided interval of a probability seen k times in n trials.

    lo = B^-1(alpha/2; k, n - k + 1), hi = B^-1(1 - alpha/2; k + 1, n - k) with B^-1 the beta quantile and
    alpha = 1 - level; lo = 0 when k = 0, hi = 1 when k = n (Clopper & Pearson 1934, Biometrika 26, 404).
    With k = 0 the upper end is 1 - (alpha/2)^(1/n): 0.52 for 5 trials at 95 %.
    """
    from scipy.stats import beta

    if not (0 <= k <= n and n >= 1):
        raise ValueError(f"clopper_pearson needs 0 <= k <= n and n >= 1, got k = {k}, n = {n}")
    alpha = 1.0 - level
    lo = 0.0 if k == 0 else float(beta.ppf(alpha / 2, k, n - k + 1))
    hi = 1.0 if k == n else float(beta.ppf(1 - alpha / 2, k + 1, n - k))
    return lo, hi


def odds_ratio_interval(k_a: int, n_a: int, k_b: int, n_b: int, level: float = LEVEL) -> tuple[float, float, float]:
    """(odds ratio, lo, hi) of "b happens more often than a", from k_a of n_a and k_b of n_b trials.

    The conditional maximum-likelihood odds ratio of the 2 x 2 table [[k_b, n_b - k_b], [k_a, n_a - k_a]] and
    its exact conditional interval (the one that inverts Fisher's exact test; Fisher 1935, J. R. Stat. Soc. 98,
    39; scipy.stats.contingency.odds_ratio). The interval excludes 1 where Fisher's two-sided test rejects
    "equally often" at 1 - level: 4 of 4 against 0 of 4 does (p = 2/70), 1 of 4 against 0 of 4 does not.
    """
    from scipy.stats.contingency import odds_ratio

    for k, n, side in ((k_a, n_a, "a"), (k_b, n_b, "b")):
        if not (0 <= k <= n and n >= 1):
            raise ValueError(f"odds_ratio_interval needs 0 <= k <= n and n >= 1 on side {side}, got k = {k}, n = {n}")
    r = odds_ratio([[k_b, n_b - k_b], [k_a, n_a - k_a]])
    ci = r.confidence_interval(level)
    return float(r.statistic), float(ci.low), float(ci.high)


def satterthwaite_dof(coefficients, variances, dofs) -> float:
    """nu = (sum c_i^2 v_i)^2 / sum (c_i^2 v_i)^2 / nu_i: the degrees of freedom of a linear combination
    sum c_i y_i of independent estimates with estimated variances v_i on nu_i degrees of freedom each."""
    c, v, nu = (np.asarray(x, dtype=float) for x in (coefficients, variances, dofs))
    parts = c ** 2 * v
    den = float(np.sum(parts ** 2 / nu))
    return float(np.sum(parts)) ** 2 / den if den > 0 else math.inf


@dataclass(frozen=True)
class PowerLawFit:
    """y = prefactor x^exponent fitted through ensemble means by weighted least squares on logs.

    ``stat``: the exponent's interval from the ensembles' own standard errors (Satterthwaite dof);
    ``resid``: from the scatter of the points about the line (k - 2 dof; None for k = 2);
    ``interval``: the wider of the two (the one verdicts use); ``chi2_red``: the reduced chi^2 of the fit;
    ``k``: points; ``members``: members per point; ``x``: the abscissae used.
    """

    exponent: float
    prefactor: float
    stat: Interval
    resid: Interval | None
    chi2_red: float
    k: int
    members: tuple
    x: tuple

    @property
    def interval(self) -> Interval:
        if self.resid is not None and self.resid.finite and (not self.stat.finite or self.resid.half > self.stat.half):
            return self.resid
        return self.stat

    def __call__(self, x):
        return self.prefactor * np.asarray(x, dtype=float) ** self.exponent


def power_law_fit(x, ensembles, level: float = LEVEL) -> PowerLawFit:
    """Fit y = A x^b through the means of ``ensembles`` (one :class:`Ensemble` or list of values per x).

    Points need a positive mean and at least two members with a positive spread (their standard error is
    the weight); at least two distinct x. Raises ValueError otherwise (the message says which point).
    """
    xs, es = [], []
    for xi, e in zip(x, ensembles):
        e = e if isinstance(e, Ensemble) else mean_interval(e, level)
        if not (xi > 0 and e.mean > 0):
            raise ValueError(f"power_law_fit: the point at x = {xi:g} has mean {e.mean:g}; a power law needs "
                             "positive x and means")
        if e.n < 2 or not e.se > 0:
            raise ValueError(f"power_law_fit: the point at x = {xi:g} has {e.n} member(s) and se {e.se:g}; its "
                             "weight needs two or more members with some spread")
        xs.append(float(xi))
        es.append(e)
    if len(set(xs)) < 2:
        raise ValueError(f"power_law_fit: needs two distinct x, got {xs}")
    u = np.log(xs)
    y = np.log([e.mean for e in es])
    v = np.array([(e.se / e.mean) ** 2 for e in es])
    nu = np.array([e.n - 1 for e in es], dtype=float)
    w = 1.0 / v
    uw = float(np.sum(w * u) / np.sum(w))
    yw = float(np.sum(w * y) / np.sum(w))
    S = float(np.sum(w * (u - uw) ** 2))
    b = float(np.sum(w * (u - uw) * (y - yw)) / S)
    a = math.exp(yw - b * uw)
    c = w * (u - uw) / S
    se = math.sqrt(1.0 / S)
    stat = _interval(b, se, satterthwaite_dof(c, v, nu), len(xs), level)
    k = len(xs)
    r = y - (math.log(a) + b * u)
    chi2_red = float(np.sum(w * r ** 2) / (k - 2)) if k > 2 else math.nan
    resid = _interval(b, se * math.sqrt(chi2_red), k - 2, k, level) if k > 2 else None
    return PowerLawFit(b, a, stat, resid, chi2_red, k, tuple(e.n for e in es), tuple(xs))


def relation(interval: Interval, reference: float) -> str:
    """Where an interval lies against a reference value: "below" (its upper end is below the reference: the
    estimate is smaller at the interval's level), "above", "contains", or "unknown" (no finite interval)."""
    if not interval.finite:
        return "unknown"
    if interval.hi < reference:
        return "below"
    if interval.lo > reference:
        return "above"
    return "contains"


__all__ = ["LEVEL", "Interval", "Ensemble", "PowerLawFit", "t_quantile", "mean_interval", "welch_interval",
           "satterthwaite_dof", "power_law_fit", "relation", "ratio_interval"]
