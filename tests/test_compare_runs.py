"""Comparisons of runs against a reference (postprocess.compare_runs): each error on constructed series whose
answer is known by hand (no YADE)."""
from __future__ import annotations

import numpy as np
import pytest

from postprocess.compare_runs import Ensemble, RunRecord, ensemble, errors, windowed, within_noise


def record(ke, broken, t_frac=2.0, dt=1e-3, tip=None, status="completed", name="r"):
    t = np.arange(len(ke)) * 0.01
    return RunRecord(name=name, status=status, time=t, ke=np.asarray(ke, float), broken=np.asarray(broken, bool),
                     t_end=float(t[-1]) + 0.01, t_frac=t_frac, dt=dt, wall=1.0, n_particles=10, t_sim=float(t[-1]),
                     duration=float(t[-1]), tip_deflection=tip)


def test_windowed_means_are_the_means_of_each_half_second():
    t = np.arange(100) * 0.01                      # 0 ... 0.99 s
    assert np.allclose(windowed(t, t, 0.5, 1.0), [np.mean(t[:50]), np.mean(t[50:])])


def test_a_run_against_itself_has_no_error():
    ke = np.linspace(1, 5, 400)
    r = record(ke, [True, False, True, False], tip=0.2)
    e = errors(r, r)
    assert e["ke_error"] == 0 and e["ke_error_fracture"] == 0 and e["peak_shift"] == 0
    assert e["broken_error"] == 0 and e["crevasse_overlap"] == 1.0 and e["tip_error"] == 0


def test_errors_of_a_scaled_curve_a_shifted_peak_and_other_broken_bonds():
    """KE 10 % higher after the fracture time -> L1 error 0.10; settling 20 % higher -> 0.20; a peak moved by one
    0.5 s window -> shift +0.5 s; broken {0, 1} against {1, 2} -> Jaccard 1/3, broken % the same -> error 0."""
    n = 400                                        # 4 s at 0.01 s; fracture from 2 s
    base = np.ones(n)
    base[250:300] = 5.0                            # peak in the window 2.5-3.0 s
    run = base.copy()
    run[:200] *= 1.2
    run[200:] *= 1.1
    run_shift = base.copy()
    run_shift[250:300] = 1.0
    run_shift[300:350] = 5.0
    ref = record(base, [True, True, False, False])
    e = errors(record(run, [False, True, True, False]), ref)
    assert e["ke_error"] == pytest.approx(0.2) and e["ke_error_fracture"] == pytest.approx(0.1)
    assert e["crevasse_overlap"] == pytest.approx(1 / 3) and e["broken_error"] == 0
    assert errors(record(run_shift, [True, True, False, False]), ref)["peak_shift"] == pytest.approx(0.5)


def test_bond_overlap_is_undefined_for_another_packing():
    assert np.isnan(errors(record(np.ones(300), [True, False, False]), record(np.ones(300), [True, False]))[
        "crevasse_overlap"])


def test_ensemble_statistics_and_the_noise_test():
    """Members 1, 2, 3 %: mean 2, sample sd 1, standard error 1/sqrt 3; a single run at 2.5 lies within two
    standard errors of it, one at 6 does not. Failed members are left out."""
    rs = [record(np.ones(300), np.arange(100) < k, name=str(k)) for k in (1, 2, 3)]
    rs.append(record(np.ones(300), np.arange(100) < 50, status="failed"))
    e = ensemble(rs)
    assert (e.n, e.mean, e.sd) == (3, pytest.approx(2.0), pytest.approx(1.0))
    assert e.sem == pytest.approx(1 / np.sqrt(3))
    assert within_noise(Ensemble(np.array([2.5])), e) and not within_noise(Ensemble(np.array([6.0])), e)
    assert not within_noise(Ensemble(np.array([2.0])), Ensemble(np.array([2.0])))   # no spread known: no verdict
