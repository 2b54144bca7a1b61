"""Ensemble statistics (postprocess.stats) against textbook values and by their coverage."""
from __future__ import annotations

import math

import numpy as np
import pytest

from postprocess import stats


def test_t_quantiles_are_the_tables():
    """Two-sided 95 % Student quantiles (any t table): 12.706 (1), 4.303 (2), 2.776 (4), 2.262 (9), 1.960 (inf)."""
    for dof, t in ((1, 12.706), (2, 4.303), (4, 2.776), (9, 2.262), (1e9, 1.960)):
        assert stats.t_quantile(dof) == pytest.approx(t, abs=1e-3)


def test_mean_interval_of_one_to_five():
    """1..5: mean 3, s = sqrt(2.5) = 1.5811, se = 0.7071, half-width 2.776 x 0.7071 = 1.963 (4 dof)."""
    e = stats.mean_interval([1, 2, 3, 4, 5])
    assert e.n == 5 and e.mean == 3.0 and e.sd == pytest.approx(1.58114, rel=1e-5)
    assert e.interval.dof == 4 and e.se == pytest.approx(0.707107, rel=1e-5)
    assert (e.interval.lo, e.interval.hi) == pytest.approx((1.0368, 4.9632), abs=1e-4)
    one = stats.mean_interval([2.5])
    assert one.mean == 2.5 and not one.interval.finite      # one run carries no interval


def test_welch_degrees_of_freedom_of_the_textbook_example():
    """n_a = 8, s_a = 4; n_b = 9, s_b = 3: nu = (2 + 1)^2 / (2^2/7 + 1^2/8) = 12.923, se = sqrt(3)."""
    a = 4.0 * (np.array([-1.0, 1.0] * 4)) * math.sqrt(7.0 / 8.0)          # sd exactly 4 (ddof 1), mean 0
    b = 10.0 + 3.0 * np.array([-1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, 0.0]) * math.sqrt(1.0)
    b = 10.0 + (b - b.mean()) * 3.0 / b.std(ddof=1)                          # sd exactly 3, mean 10
    d = stats.welch_interval(a, b)
    assert d.value == pytest.approx(10.0) and d.se == pytest.approx(math.sqrt(3.0))
    assert d.dof == pytest.approx(9.0 / (4.0 / 7.0 + 1.0 / 8.0), rel=1e-9)
    assert d.dof == pytest.approx(12.923, abs=1e-3)
    assert d.half == pytest.approx(stats.t_quantile(12.923) * math.sqrt(3.0), rel=1e-4)


def test_welch_with_equal_sizes_and_variances_is_students_pooled_interval():
    """Equal n and s: nu = 2 (n - 1) and the pooled se, as the two-sample t test."""
    rng = np.random.default_rng(3)
    a = rng.normal(0.0, 1.0, 6)
    b = a[::-1] + 1.0                                  # the same spread
    d = stats.welch_interval(a, b)
    assert d.dof == pytest.approx(10.0) and d.value == pytest.approx(1.0)


def test_paired_interval_is_students_interval_of_the_differences():
    """Pairs (1, 2), (2, 3.5), (3, 4), (4, 6), (5, 6.5): differences 1, 1.5, 1, 2, 1.5, mean 1.4, s = 0.41833,
    se = 0.18708, half-width 2.776 x 0.18708 = 0.5194 (4 dof). Welch on the same values (side sds 1.58
    and 1.85, mostly the seed's common share; 7.8 dof) is 4.85 x wider."""
    a, b = [1.0, 2.0, 3.0, 4.0, 5.0], [2.0, 3.5, 4.0, 6.0, 6.5]
    d = stats.paired_interval(a, b)
    assert d.value == pytest.approx(1.4) and d.dof == 4 and d.se == pytest.approx(0.187083, rel=1e-5)
    assert (d.lo, d.hi) == pytest.approx((0.8806, 1.9194), abs=1e-4)
    w = stats.welch_interval(a, b)
    assert w.value == pytest.approx(d.value) and w.half / d.half == pytest.approx(4.85, abs=0.01)
    assert not stats.paired_interval([1.0], [2.0]).finite
    with pytest.raises(ValueError, match="3 and 2 members"):
        stats.paired_interval([1, 2, 3], [1, 2])


@pytest.mark.parametrize("n", [3, 5])
def test_paired_interval_covers_the_truth_with_a_shared_seed_effect(n):
    """1000 synthetic pairs with a seed effect shared by both sides (sd 1) and each side's own noise
    (sd 0.3): the paired interval covers the true difference 95 % (+- 2 %) of the time."""
    rng = np.random.default_rng(20261224 + n)
    hits = 0
    for _ in range(1000):
        shared = rng.normal(0.0, 1.0, n)
        a = 1.0 + shared + rng.normal(0.0, 0.3, n)
        b = 1.5 + shared + rng.normal(0.0, 0.3, n)
        hits += stats.paired_interval(a, b).contains(0.5)
    assert abs(hits / 1000 - 0.95) < 0.02, hits


def test_power_law_through_exact_means_recovers_the_exponent_and_the_textbook_se():
    """Means exactly 2 x^-1.5 at x = e^0, e^1, e^2, each with a relative se of 0.1 (n = 5): weights 100, so
    S = 100 x 2 = 200 and se(b) = 1/sqrt(200) = 0.0707; c = (-1, 0, 1)/2 gives nu = 2 (n - 1) = 8."""
    xs = np.exp([0.0, 1.0, 2.0])
    ens = []
    for x in xs:
        m = 2.0 * x ** -1.5
        unit = np.array([-2.0, -1.0, 0.0, 1.0, 2.0])
        v = m + unit / unit.std(ddof=1) * (0.1 * m) * math.sqrt(5.0)        # se = sd / sqrt(5) = 0.1 m
        ens.append(stats.mean_interval(v))
    f = stats.power_law_fit(xs, ens)
    assert f.exponent == pytest.approx(-1.5, abs=1e-9) and f.prefactor == pytest.approx(2.0, rel=1e-9)
    assert f.stat.se == pytest.approx(1.0 / math.sqrt(200.0), rel=1e-9) and f.stat.dof == pytest.approx(8.0)
    assert f.chi2_red == pytest.approx(0.0, abs=1e-12) and f.interval is f.stat
    assert f.members == (5, 5, 5) and f.k == 3


def test_power_law_with_equal_weights_is_ordinary_least_squares():
    x = np.array([6.0, 5.0, 4.0, 3.5])
    means = np.array([1.0, 1.3, 2.1, 2.4])
    ens = [stats.mean_interval(m * np.array([0.9, 1.0, 1.1])) for m in means]   # the same relative se
    f = stats.power_law_fit(x, ens)
    b, _ = np.polyfit(np.log(x), np.log(means), 1)
    assert f.exponent == pytest.approx(b, rel=1e-12)
    # the points scatter about the line: the residual interval (k - 2 = 2 dof) is the one reported
    assert f.resid.dof == 2 and f.interval.half >= f.stat.half


def test_power_law_refuses_points_without_weight():
    with pytest.raises(ValueError, match="members"):
        stats.power_law_fit([6.0, 4.0], [[1.0], [2.0, 2.2]])
    with pytest.raises(ValueError, match="positive"):
        stats.power_law_fit([6.0, 4.0], [[0.0, 0.0], [2.0, 2.2]])


@pytest.mark.parametrize("n", [3, 5])
def test_intervals_cover_the_truth_95_percent_of_the_time(n):
    """Coverage over 1000 synthetic studies (4 sizes, normal members, 15 % relative sd): the mean's and the
    difference's intervals 95 % (+- 2 %, three binomial s.d.); the exponent's reported interval (the wider of
    the ensemble and the residual one) at least 93 % and at most 99 % (conservative: with weights estimated
    from 2-4 dof each, the ensemble interval alone covers only 88-92 %)."""
    rng = np.random.default_rng(20261218 + n)
    x = np.array([6.0, 5.0, 4.0, 3.5])
    b_true, rel = -1.44, 0.15
    hits = dict(mean=0, welch=0, slope=0)
    trials = 1000
    for _ in range(trials):
        ens = [rng.normal(0.7 * (xi / 4.0) ** b_true, rel * 0.7 * (xi / 4.0) ** b_true, n) for xi in x]
        hits["mean"] += stats.mean_interval(ens[0]).interval.contains(0.7 * 1.5 ** b_true)
        hits["welch"] += stats.welch_interval(ens[0], ens[3]).contains(0.7 * ((3.5 / 4) ** b_true - 1.5 ** b_true))
        hits["slope"] += stats.power_law_fit(x, ens).interval.contains(b_true)
    assert abs(hits["mean"] / trials - 0.95) < 0.02 and abs(hits["welch"] / trials - 0.95) < 0.02, hits
    assert 0.93 <= hits["slope"] / trials <= 0.99, hits


def test_relation_reads_the_interval_only():
    iv = stats.mean_interval([1.0, 1.2, 0.8, 1.1, 0.9]).interval
    assert stats.relation(iv, 0.0) == "above" and stats.relation(iv, 1.0) == "contains"
    assert stats.relation(iv, 5.0) == "below" and stats.relation(stats.mean_interval([1.0]).interval, 0) == "unknown"


def test_clopper_pearson_matches_its_closed_forms_and_tables():
    """Clopper-Pearson (1934): with k = 0 of n the upper end is 1 - (alpha/2)^(1/n) (0.5218 for n = 5 at
    95 %), with k = n the lower end is (alpha/2)^(1/n); the textbook interval for 1 of 10 is
    [0.00253, 0.4450]; and the interval of k of n mirrors that of n - k (lo(k) = 1 - hi(n - k))."""
    assert stats.clopper_pearson(0, 5) == (0.0, pytest.approx(1 - 0.025 ** 0.2, rel=1e-9))
    assert stats.clopper_pearson(5, 5) == (pytest.approx(0.025 ** 0.2, rel=1e-9), 1.0)
    lo, hi = stats.clopper_pearson(1, 10)
    assert lo == pytest.approx(0.00253, abs=1e-5) and hi == pytest.approx(0.4450, abs=1e-4)
    for k in range(8):
        assert stats.clopper_pearson(k, 7)[0] == pytest.approx(1 - stats.clopper_pearson(7 - k, 7)[1], abs=1e-12)
    with pytest.raises(ValueError, match="k = 3, n = 2"):
        stats.clopper_pearson(3, 2)


def test_odds_ratio_interval_excludes_one_exactly_where_fishers_test_rejects():
    """Fisher's exact test of 4 of 4 against 0 of 4: the only tables as extreme are the two all-or-none ones,
    p = 2 / C(8, 4) = 2/70 = 0.029 < 0.05, so the 95 % interval of the odds ratio lies above 1; 1 of 4 against
    0 of 4 has p = 1 and its interval contains 1; swapping the sides inverts the interval."""
    from math import comb

    from scipy.stats import fisher_exact

    assert fisher_exact([[4, 0], [0, 4]]).pvalue == pytest.approx(2 / comb(8, 4))
    o, lo, hi = stats.odds_ratio_interval(0, 4, 4, 4)
    assert o == float("inf") and lo > 1 and hi == float("inf")
    o, lo, hi = stats.odds_ratio_interval(0, 4, 1, 4)
    assert lo < 1 < hi
    o2, lo2, hi2 = stats.odds_ratio_interval(1, 4, 0, 4)
    assert lo2 == pytest.approx(1 / hi, rel=1e-6) if hi != float("inf") else lo2 == 0.0
    with pytest.raises(ValueError, match="side b, got k = 5, n = 4"):
        stats.odds_ratio_interval(0, 4, 5, 4)


def test_ratio_of_geometric_means_is_welch_on_the_logs():
    """a = (1, 2, 4), b = (2, 4, 8): the logs differ by ln 2 with equal spreads s = ln 2, so the ratio is 2 with
    interval exp(ln 2 +- t(4) sqrt(2 s^2 / 3)) (Welch's dof for equal variances and sizes: 2 (n - 1) = 4); a
    share with a zero has no log scale and is refused."""
    from scipy.stats import t

    iv = stats.ratio_interval([1.0, 2.0, 4.0], [2.0, 4.0, 8.0])
    half = t.ppf(0.975, 4) * math.sqrt(2 * math.log(2) ** 2 / 3)
    assert iv.value == pytest.approx(2.0) and iv.dof == pytest.approx(4.0)
    assert iv.lo == pytest.approx(2.0 * math.exp(-half)) and iv.hi == pytest.approx(2.0 * math.exp(half))
    assert iv.lo > 0
    with pytest.raises(ValueError, match="positive"):
        stats.ratio_interval([0.0, 1.0], [1.0, 2.0])
