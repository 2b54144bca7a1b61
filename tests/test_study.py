"""The seed block's report (yade_scripts.studies.seed_sizes) and the compute plan (plan): numbers, not sentences.

Ensembles are constructed with known means and spreads; the checks compare the report's numbers with
postprocess.stats computed here, the member counts and the parts reported missing."""
from __future__ import annotations

import math

import numpy as np
import pytest

from postprocess import stats
from yade_scripts.studies import bowdoin as study, plan as cplan, seed_sizes as ss

SPREAD = np.array([-0.1, -0.05, 0.0, 0.05, 0.1])
THREE = np.array([-0.1, 0.0, 0.1])


def member(broken, far=0.0, wall=0.0, seed=0, pre=None):
    c = np.arange(5.0, 400.0, 10.0)
    return dict(broken_percent=broken, front_share=2.0 * broken, far_per_100m=far, wall_per_100m=wall,
                bands={b: far for b in ss.BANDS}, furthest_broken=40.0 + seed, n_particles=20_000, n_steps=9000,
                wall_time_s=600.0, us_per_particle_step=3.3, seed=seed, prefracture_peak=pre,
                prefracture_peak_at=None if pre is None else 150.0, prefracture_over=None if pre is None else 0,
                prefracture_half_m=None if pre is None else 20.0, prefracture_full_m=None if pre is None else 0.0,
                prefracture_profile=None if pre is None else (c, np.where(c < 300.0, pre * np.exp(-c / 100.0), np.nan)),
                early_share=None if broken == 0 else 100.0, profile=(c, np.exp(-c / 30.0)))


def point(scale, means, arm="seed's words", planned=5, params=None, far=0.0):
    return dict(members=[member(m, far=far * (1 + d), seed=k) for k, (m, d) in enumerate(zip(means, SPREAD))],
                planned=planned, scale=scale, arm=arm, params=params or {"particles.diameter": scale})


def fake_plan():
    pcs = []
    for part in cplan.PARTS:
        pc = cplan.PartCost(part, [cplan.PointCost(part.sweeps[0], "p", 4.0, "seed's words", 5, 10_000, 1e4, 10.0,
                                                   1.5, 0.5)])
        pcs.append(pc)
    return pcs


def data_for_report():
    law = {s: 0.7 * (s / 4.0) ** ss.SEED_EXPONENT for s in (6.0, 5.0, 4.0, 3.5)}
    seed = {f"diameter={s:g}": point(s, [m * (1 + d) for d in SPREAD]) for s, m in law.items()}
    flat = {f"diameter={s:g}": point(s, [1.0 * (1 + d) for d in (THREE if s == 3.5 else SPREAD)],
                                     arm="HiDEM v2.1.1 (preset)") for s in law}
    weight = {f"diameter={s:g}": point(s, [0.5 * (s / 4.0) ** -1.0 * (1 + d) for d in SPREAD],
                                       arm="HiDEM preset, weight 0.011136 rad^-1 at every size") for s in law}
    notch = {f"front_depth={d:g}": point(5.0, [b * (1 + e) for e in SPREAD], params={"undercut.front_depth": d},
                                         far=f)
             for d, b, f in ((0.0, 0.1, 1.0), (10.0, 0.1, 1.0), (30.0, 2.0, 40.0))}
    notch["front_depth=0"]["members"][0]["prefracture_peak"] = 0.2
    c = np.arange(5.0, 400.0, 10.0)
    notch["front_depth=0"]["members"][0]["prefracture_profile"] = (c, 0.2 * np.exp(-c / 100.0))
    under = {"front_depth=40": dict(point(5.0, [0.1, 0.12]), planned=5)}           # incomplete: 2 of 5
    return dict(ens_sizes_seed=seed, ens_sizes_hidem=flat, ens_sizes_hidem_weight4=weight, ens_baseline_notch=notch,
                ens_baseline_undercuts=under, ens_sizes_fine={"diameter=3": point(3.0, [])}, ens_smoothed={}), law


def test_report_numbers_follow_the_ensembles(tmp_path):
    data, law = data_for_report()
    text = "\n".join(ss.section(data, tmp_path, tmp_path / "study", costed=fake_plan(), layout=[]))
    assert text.startswith(ss.MARK_BEGIN) and text.rstrip().endswith(ss.MARK_END)
    assert "| Scale (m) |" in text and "members (done of planned)" in text
    # the seed arm: exactly the seed's law through the means; the report's exponent and interval are stats'
    ens = [stats.mean_interval([m * (1 + d) for d in SPREAD]) for m in law.values()]
    f = stats.power_law_fit(list(law), ens)
    assert f.exponent == pytest.approx(ss.SEED_EXPONENT, abs=1e-9)
    assert f"seed's words, {ss.MEASURES['broken_percent']}: Scale^{f.interval.text(2)}" in text
    assert f"(95 %, {f.interval.dof:.1f} dof, 4 sizes, members 5/5/5/5" in text
    lo, hi = f.interval.lo, f.interval.hi
    assert hi < 0 and lo < ss.SEED_EXPONENT < hi                      # so the verdicts read: below 0, seed inside
    line = next(ln for ln in text.splitlines() if ln.startswith(f"* seed's words, {ss.MEASURES['broken_percent']}"))
    assert "whole 95 % interval lies below 0" in line and "lies inside it" in line
    # each point's mean and interval in its row, with its count
    e4 = stats.mean_interval([law[4.0] * (1 + d) for d in SPREAD])
    assert f"| 4 | seed's words | `diameter=4` | 5 of 5 | 20000 | {e4.mean:.3f} [{e4.interval.lo:.3f}, " \
           f"{e4.interval.hi:.3f}] |" in text
    # the HiDEM arm is flat (3 members at 3.5 m): its interval contains 0
    fh = stats.power_law_fit([6.0, 5.0, 4.0, 3.5], [stats.mean_interval(1 + (THREE if s == 3.5 else SPREAD))
                                                    for s in (6.0, 5.0, 4.0, 3.5)])
    assert f.exponent != fh.exponent and abs(fh.exponent) < 1e-9
    hl = next(ln for ln in text.splitlines() if ln.startswith(f"* HiDEM v2.1.1 (preset), {ss.MEASURES['broken_percent']}"))
    assert f"Scale^{fh.interval.text(2)}" in hl and "members 5/5/5/3" in hl and "contains 0" in hl
    assert "| 3.5 | HiDEM v2.1.1 (preset) | `diameter=3.5` | 3 of 5 |" in text
    # part 1b: the exponent difference (-1 for the fixed weight, 0 with the 1/L weight)
    fw = stats.power_law_fit(list(law), [stats.mean_interval([0.5 * (s / 4) ** -1.0 * (1 + d) for d in SPREAD])
                                         for s in law])
    d = ss.exponent_difference(fw, fh)
    assert d.value == pytest.approx(1.0, abs=1e-9)
    assert f"Exponent with the 1/L weight minus with the weight fixed: {d.text(2)}" in text
    # part 2: Welch differences of the notch depths against none
    a = stats.mean_interval([0.1 * (1 + e) for e in SPREAD])
    b = stats.mean_interval([2.0 * (1 + e) for e in SPREAD])
    w = stats.welch_interval(a, b)
    assert f"* notch 30 m against none, broken bonds (%): raises it, difference {w.text(2)} (Welch, {w.dof:.1f} dof)" in text
    assert "* notch 10 m against none, broken bonds (%): no difference at 95 %, difference 0.00 [" in text
    assert "| notch 0 m | 5 | 5 of 5 | 0.20 (1 member) |" in text     # the pre-fracture peak of the one checked member
    # missing and incomplete parts, with their costs from the plan
    assert "**Part 3 (the finer sizes, HiDEM Scale 3 and 2.5 m, both arms) is missing**: it waits for" in text
    assert "**Part 2b (the submarine undercuts on the baseline at Scale 5 m) is incomplete (2 of 5 runs)**" in text
    # the fake plan's part 2b is one point "p" of 5 runs at 1.5 h; its members are at another point, so all
    # 5 are left: 7.5 core-hours; with 2 of them at "p" 3 are left (4.5 core-hours, 1 session on 2 cores)
    assert "its 5 runs left need 7.5 core-hours (2 sessions of 3 h on 2 cores; 7.5 for all 5)" in text
    pc2b = next(pc for pc in fake_plan() if pc.part.key == "2b")
    assert ss.missing_line(pc2b.part, [{"p": dict(point(5.0, [0.1, 0.12]), planned=5)}], pc2b) == (
        f"**Part 2b ({pc2b.part.title}) is incomplete (2 of 5 runs)**: its remaining runs were not reached yet "
        "(`make study-seed` goes on with them); its 3 runs left need 4.5 core-hours (1 session of 3 h on 2 "
        "cores; 7.5 for all 5).")
    # at a measured 2 x the estimate the 3 runs left take 9 core-hours: 4.5 h of wall time on 2 cores, 2 sessions
    assert ss.missing_line(pc2b.part, [{"p": dict(point(5.0, [0.1, 0.12]), planned=5)}], pc2b,
                           (2.0, "its 2 runs done")).endswith(
        "7.5 for all 5); at the 2.00 x the estimate that its 2 runs done measured (median), 9.0 core-hours "
        "(2 sessions).")
    n_runs = sum(len(p["members"]) for pts in data.values() for p in pts.values())
    assert f"the runs done measured 3.30 us per particle-step over {n_runs} runs)" in text   # no point of the plan
    data["ens_baseline_notch"]["front_depth=30"]["est_us"] = 10.0                             # one that has one
    assert ss.measured_cost_words(data) == f"3.30 us per particle-step over {n_runs} runs, 0.33 x the estimate (median)"
    # the part's own runs give its ratio; a part without runs takes every run's
    notch = [data["ens_baseline_notch"]]
    n_notch = len(data["ens_baseline_notch"]["front_depth=30"]["members"])
    assert ss.part_cost_ratio(notch, data) == (pytest.approx(0.33), f"its {n_notch} run{'' if n_notch == 1 else 's'} done")
    assert ss.part_cost_ratio([{}], data) == (pytest.approx(0.33), f"all {n_notch} runs done")
    assert ss.part_cost_ratio([{}], {}) is None
    n = sum(len(p["members"]) for pts in data.values() for p in pts.values())
    assert f"All {n} runs: {n * 600 / 3600:.1f} core-hours of time stepping." in text
    for fig in ("seed_size_trend.png", "seed_notch_profile.png", "seed_notch_prefracture.png"):
        assert (tmp_path / "study" / fig).stat().st_size > 10_000


def test_no_runs_reports_every_part_missing(tmp_path):
    data = {name: {} for part in cplan.PARTS for name in part.sweeps}
    text = "\n".join(ss.section(data, tmp_path, tmp_path / "study", costed=fake_plan(), layout=[]))
    assert "0 of 0 planned runs" in text and "No run of the plan has been made yet." in text
    assert text.count(" is missing**") == len(cplan.PARTS)
    assert "Scale^" not in text.split("### Compute plan")[1].split("### Cost")[0].replace("Scale^b", "")


def test_compute_plan_arithmetic_and_table():
    pc = cplan.PartCost(cplan.PARTS[0], [cplan.PointCost("s", "a", 6.0, "seed's words", 5, 20_000, 6000, 10.0, 0.4, 0.5),
                                         cplan.PointCost("s", "b", 3.5, "seed's words", 5, 60_000, 11000, 10.0, 2.0, 1.1)])
    assert pc.runs == 10 and pc.core_hours == pytest.approx(12.0) and pc.longest_run_hours == 2.0
    assert pc.wall_hours() == pytest.approx(6.0) and pc.sessions() == 2
    left = pc.left({("s", "a"): 2, ("other sweep", "b"): 5})          # the other sweep's "b" is not this "b"
    assert left.runs == pc.runs - 2 and left.core_hours == pytest.approx(pc.core_hours - 2 * pc.points[0].hours)
    assert pc.minimum_core_hours == pytest.approx(5 * 0.4 + 3 * 2.0)           # 3 members where a run > 1 h
    t = "\n".join(cplan.table([pc]))
    assert "| 1 | the present size trend on the fixed strip, both arms | 10 | 12.0 | 2.0 | 2 | 8.0 | nothing |" in t
    assert "| 1 | `s` | `b` | 3.5 | seed's words | 5 | 60000 | 1.1e+04 | 10.00 | 2.00 | 1.10 |" in t


def test_compute_plan_of_a_sweep_uses_the_time_step_plan_and_hidem_checks_estimate(tmp_path):
    from glacier_setup import costs, timeplan
    from glacier_setup.config import load_config
    from glacier_setup.packing import build_packing

    (tmp_path / "tiny.toml").write_text(
        '[sweep]\nbase = "%s"\nmode = "product"\nreplicates = 3\n[axes]\n"particles.diameter" = [20.0, 16.0]\n'
        % str(cplan.ROOT / "configs" / "study" / "fixed_strip.toml"))
    got = cplan.sweep_costs("tiny", tmp_path)
    assert [p.members for p in got] == [3, 3] and [p.point for p in got] == ["diameter=20", "diameter=16"]
    cfg = load_config(cplan.ROOT / "configs" / "study" / "fixed_strip.toml", ["particles.diameter=16", "run.seed=0"])
    pk = build_packing(cfg)
    tp = timeplan.plan(cfg, pk)
    e = costs.estimate(cfg, pk.n_particles, tp)
    assert got[1].particles == pk.n_particles and got[1].steps == pytest.approx(tp.total_steps)
    assert got[1].hours == pytest.approx(e.wall_s / 3600.0) and got[1].us == pytest.approx(e.us_per_particle_step)


def test_verdicts_are_read_from_intervals_only():
    iv = stats.mean_interval([-2.0, -1.9, -2.1, -2.05, -1.95]).interval
    assert "lies below 0" in ss.trend_words(iv) and "lies outside it (the exponent is steeper)" in ss.seed_words(iv)
    wide = stats.mean_interval([-3.0, 0.5, -1.0]).interval
    assert "contains 0" in ss.trend_words(wide) and "inside it" in ss.seed_words(wide)
    assert "no interval" in ss.trend_words(stats.mean_interval([-2.0]).interval)
    assert math.isclose(ss.SEED_EXPONENT, math.log(2.3 / 0.7) / math.log(1.75 / 4.0))


def test_each_study_part_keeps_the_other_parts_sections(tmp_path):
    doc = tmp_path / "study.md"
    doc.write_text("# The Bowdoin study, run here\n\nintro\n\n## Particle size\n\nold coarse text\n")
    block = f"{ss.MARK_BEGIN}\n## The seed's particle sizes\n\nfirst\n{ss.MARK_END}\n"
    first = ss.replace_block(doc.read_text(), block)
    assert first.index(ss.MARK_BEGIN) < first.index("## Particle size") and "old coarse text" in first
    second = ss.replace_block(first, block.replace("first", "second"))
    assert "second" in second and "first" not in second and second.count(ss.MARK_BEGIN) == 1
    doc.write_text(second)
    study.write_doc(doc, {}, tmp_path / "study")          # the coarse part, with no coarse runs at hand
    out = doc.read_text()
    assert "second" in out and out.count(ss.MARK_BEGIN) == 1 and "## Comparison with the seed" in out


def test_strip_table_reports_rows_and_constrained_share(tmp_path):
    rows = ss.strip_layout(sizes=(6.0, 3.5))
    fixed = [r for r in rows if r["strip"].startswith("the fixed strip")]
    assert all(r["rows"] == {0: 8, 1: 8} for r in fixed)
    old = [r for r in rows if r["strip"].startswith("the previous")]
    assert [r["rows"][0] for r in old] == [4, 8] and old[0]["gap"][1] == pytest.approx(3.82, abs=0.01)
    text = "\n".join(ss.strip_lines(rows, tmp_path))
    assert "| the previous strip, 30 m | 6 | HCP | 30.00 | 5266 | 4, 4 |" in text
    assert f"| {100 * fixed[0]['constrained']:.1f} |" in text


def test_a_difference_without_spread_gets_no_verdict():
    """Two ensembles whose members all agree (e.g. no bond broke in any member of either) give a Welch interval
    of zero width: that is no evidence of "no difference", so the report says there is no spread and no verdict."""
    iv = stats.welch_interval([0.0, 0.0], [0.0, 0.0])
    line = ss.difference_words(iv, "notch 10 m against none, broken bonds (%)")
    assert "no verdict" in line and "no difference" not in line and "raises" not in line


def test_no_bond_broken_on_either_side_bounds_how_often_a_run_breaks_any():
    """Five members on each side, none with a broken bond: still no verdict on a difference, but the runs bound
    the chance that a run breaks any bond: below 1 - 0.025^(1/5) = 52 % on each side (Clopper-Pearson 95 %).
    With a non-zero but equal value on both sides there is no such bound (it is not a count of zeros)."""
    iv = stats.welch_interval([0.0] * 5, [0.0] * 5)
    line = ss.difference_words(iv, "notch 10 m against none, broken bonds (%)", members=([0.0] * 5, [0.0] * 5))
    assert "no verdict" in line and "rarer than 52 % with the change and 52 % without it" in line
    line = ss.difference_words(iv, "x", members=([0.0] * 3, [0.0] * 5))
    assert "0 of 5 and 0 of 3" in line and "rarer than 52 % with the change and 71 % without it" in line
    same = ss.difference_words(stats.welch_interval([2.0] * 5, [2.0] * 5), "x", members=([2.0] * 5, [2.0] * 5))
    assert "rarer" not in same and "no verdict" in same


def test_member_archive_round_trip_and_configuration_guard(tmp_path):
    """A member written to the archive comes back with the same numbers (bands and profile included) and
    flagged archived; collect() uses an archived record only for the point's present configuration
    (sha256 of its TOML): a record of another configuration is left out and counted, and a run already
    held is not run again (run_experiments passes it as done elsewhere)."""
    cfg30, = [c for p, c in ss.point_configs("ens_baseline_notch") if p["run_id"] == "front_depth=30_r0"]
    m = member(0.45, far=3.0, seed=0, pre=1.6)
    rec = ss.to_record(m, cfg30, {"commit": "abc1234def"}, model_revision=2)
    path = tmp_path / "study" / ss.ARCHIVE_NAME
    ss.save_archive(path, {"ens_baseline_notch/front_depth=30_r0": rec,
                           "ens_baseline_notch/front_depth=20_r0": dict(rec, config_sha256="0" * 64)})
    held = ss.load_archive(path)
    back = ss.from_record(held["ens_baseline_notch/front_depth=30_r0"])
    assert back["archived"] and back["broken_percent"] == 0.45 and back["prefracture_peak"] == 1.6
    assert back["bands"] == m["bands"] and np.allclose(back["profile"][1], m["profile"][1], rtol=1e-6)
    # the settled state's stress profile keeps its empty bins (NaN in, null in JSON, NaN back)
    assert np.array_equal(np.isnan(back["prefracture_profile"][1]), np.isnan(m["prefracture_profile"][1]))
    assert np.allclose(back["prefracture_profile"][1], m["prefracture_profile"][1], rtol=1e-6, equal_nan=True)
    assert "NaN" not in path.read_text()
    running = tmp_path / "runs" / "ens_baseline_notch" / "front_depth=10_r0"   # a run in progress: not stale
    running.mkdir(parents=True)
    (running / "manifest.json").write_text('{"status": "running", "completed": false}')
    data = ss.collect(tmp_path / "runs", held)
    notch = data["ens_baseline_notch"]
    assert notch["front_depth=10"]["members"] == [] and notch["front_depth=10"]["stale"] == 0
    assert [x["broken_percent"] for x in notch["front_depth=30"]["members"]] == [0.45]
    assert notch["front_depth=20"]["members"] == [] and notch["front_depth=20"]["stale"] == 1
    text = "\n".join(ss.provenance_lines(data))
    assert "from the member archive" in text and ": 1;" in text and "abc1234" in text and "1 archived" in text
    assert ss.archived_record(held, "ens_baseline_notch", "front_depth=30_r1", cfg30) is None   # another key
    path.write_text('{"version": 99, "members": {}}')
    with pytest.raises(ValueError, match="version 99"):
        ss.load_archive(path)


def test_member_archive_leaves_out_runs_an_older_model_revision_may_have_computed_differently(tmp_path):
    """Model revision 2 fixed the race of the phase switch's pause with that step's bond breaks. A record of
    revision 1 (or of none: records before the key) stands only if no bond broke in it; one that broke bonds
    is left out, counted apart from a changed configuration, and named in the provenance line; a record of the
    present revision stands whatever it broke; a record of a revision newer than the code does not."""
    from yade_scripts.model import revision

    assert revision.MODEL_REVISION == 2
    configs = {p["run_id"]: c for p, c in ss.point_configs("ens_baseline_notch")}
    old_broke = ss.to_record(dict(member(0.45), broken_bonds=790), configs["front_depth=30_r0"], {"commit": "a1"},
                              model_revision=1)
    old_broke.pop("model_revision")          # written before the key existed: revision 1
    old_none = ss.to_record(dict(member(0.0), broken_bonds=0), configs["front_depth=10_r0"], {"commit": "a1"},
                             model_revision=1)
    old_none["model_revision"] = 1
    new_broke = ss.to_record(dict(member(0.5), broken_bonds=800), configs["front_depth=30_r1"], {"commit": "b2"},
                             model_revision=2)
    future = dict(new_broke, model_revision=3)
    held = {"ens_baseline_notch/front_depth=30_r0": old_broke, "ens_baseline_notch/front_depth=10_r0": old_none,
            "ens_baseline_notch/front_depth=30_r1": new_broke, "ens_baseline_notch/front_depth=20_r0":
            dict(future, config_sha256=ss.config_digest(configs["front_depth=20_r0"]))}
    data = ss.collect(tmp_path / "runs", held)["ens_baseline_notch"]
    assert [m["broken_bonds"] for m in data["front_depth=30"]["members"]] == [800]
    assert data["front_depth=30"]["stale_revision"] == 1 and data["front_depth=30"]["stale"] == 0
    assert [m["broken_bonds"] for m in data["front_depth=10"]["members"]] == [0]
    assert data["front_depth=20"]["members"] == [] and data["front_depth=20"]["stale_revision"] == 1
    text = "\n".join(ss.provenance_lines({"ens_baseline_notch": data}))
    assert ("2 archived or present runs were left out because the model's stepping has changed for them (they "
            "run again): 1 computed at model revision 1, before revision 2 (the pause at the phase switch raced "
            "the switch step's bond breaks); 1 computed at model revision 3, newer than this code's 2.") in text
    assert "1 members ran at an older model revision" in text and "runs that broke no bond" in text
    ok, why = revision.still_valid(3, {"broken_bonds": 0})
    assert not ok and "newer" in why


def test_how_often_a_run_breaks_any_bond_is_read_from_the_odds_ratio_interval():
    """4 of 4 runs with the notch broke bonds, 0 of 4 without: Fisher's exact p = 2/70 < 0.05, so the report
    says a run with the change breaks bonds more often; 1 of 4 against 0 of 4 gives no verdict; every run of
    both sides breaking (or none) adds no such line."""
    line = ss.any_break_words([0.0] * 4, [0.47, 0.42, 0.46, 2.46])
    assert "4 of 4 with the change against 0 of 4 without it" in line and "breaks bonds more often" in line
    assert "no difference at 95 %" in ss.any_break_words([0.0] * 4, [0.01, 0.0, 0.0, 0.0])
    assert ss.any_break_words([0.0] * 4, [0.0] * 4) is None and ss.any_break_words([1.0] * 3, [2.0] * 3) is None
    lines = ss.difference_lines(dict(members=[member(0.0)] * 4), dict(members=[member(0.5)] * 4))
    assert any("runs that broke any bond" in ln for ln in lines)


def test_where_every_run_broke_bonds_the_share_is_compared_as_a_ratio():
    """The 30 m notch's five members (0.42-2.46 % broken; sd of the logs 0.74) against the same ensemble scaled:
    the ratio of the geometric means is the scale, with the interval scale x exp(+- t(8) 0.74 sqrt(2/5)) =
    scale x [0.34, 2.9] (Welch on the logs, 8 dof). Four times over lies above 1: the change raises it; twice
    over does not resolve (no difference at 95 %); a side with a zero (a run that broke nothing) or a single
    member gets no ratio line."""
    a = [0.467, 0.418, 0.466, 2.464, 0.493]
    line = ss.ratio_words(a, [4 * x for x in a], "broken bonds (%)")
    assert "raises it, 4 [1.3" in line and "8.0 dof" in line
    assert "no difference at 95 %, 2 [0.667, 6]" in ss.ratio_words(a, [2 * x for x in a], "x")
    assert ss.ratio_words([0.0] + a[1:], a, "x") is None and ss.ratio_words(a[:1], a, "x") is None
    lines = ss.difference_lines(dict(members=[member(x) for x in a]), dict(members=[member(4 * x) for x in a]))
    assert any("ratio of the geometric means" in ln and "raises it" in ln for ln in lines)


def test_early_share_counts_breaks_within_the_first_tenth_of_a_second():
    """% of the broken bonds that broke within EARLY = 0.1 s of the switch (the time the lattice's P wave,
    sqrt(1 GPa / 930 kg m^-3) = 1.04 km/s, needs to cross ~100 m); intact bonds (NaN) are not counted."""
    assert ss.EARLY == 0.1 and math.sqrt(1e9 / 930.0) * ss.EARLY == pytest.approx(103.7, abs=0.1)
    t = np.array([10.002, 10.05, 10.1, 10.4, 12.0, np.nan, np.nan])
    assert ss.early_share(t, 10.0) == pytest.approx(60.0)
    assert ss.early_share(np.array([np.nan]), 10.0) is None


def test_before_fracture_section_compares_each_scenario_with_the_baseline(tmp_path):
    """The undercut table before fracture: each point's settled peak (mean and Student interval), the runs that
    broke any bond, the share broken early; the peak's Welch and paired differences against the baseline; the map."""
    base = dict(members=[member(0.0, seed=k, pre=0.21 + d) for k, d in enumerate(SPREAD * 0.1)], planned=5,
                scale=5.0, arm="seed's words", params={})
    strong = dict(members=[dict(member(0.01, seed=k, pre=1.2 + d), prefracture_over_rule=k + 1)
                           for k, d in enumerate(THREE)], planned=5, scale=5.0, arm="seed's words", params={})
    text = "\n".join(ss.prefracture_section([("baseline", base), ("`strong`", strong)], tmp_path, "pre", "t"))
    e = stats.mean_interval([1.2 + d for d in THREE])
    assert (f"| `strong` | 5 | 3 of 5 | {e.mean:.2f} [{e.interval.lo:.2f}, {e.interval.hi:.2f}] | 150 [150, 150] | "
            "20 [20, 20] | 0 [0, 0] | 0 | 3 | 3 of 3 | 100 (100-100) |") in text   # by the rule: the largest of 1, 2, 3
    assert ss.fmt_range([97.1, 100.0, 100.0]) == "99 (97-100)" and ss.fmt_range([80.0]) == "80 (1 member)"
    assert "| baseline | 5 | 5 of 5 |" in text and "| 0 | - | 0 of 5 | - |" in text   # no orientations: no rule count
    w = stats.welch_interval([0.21 + d for d in SPREAD * 0.1], [1.2 + d for d in THREE])
    # the strong point's 3 members share seeds 0-2 with the baseline's first 3: 3 pairs, 2 dof
    pw = stats.paired_interval([0.21 + d for d in SPREAD[:3] * 0.1], [1.2 + d for d in THREE])
    assert (f"* `strong` against baseline, largest surface stress before fracture / strength: raises it, "
            f"difference {w.text(2)} (Welch, {w.dof:.1f} dof); paired by seed (3 pairs): raises it, difference "
            f"{pw.text(2)} (2 dof).") in text
    assert (tmp_path / "pre.png").stat().st_size > 10_000


def test_undercut_labels_name_the_scenario():
    assert ss.undercut_label({"undercut.front_depth": 80.0, "undercut.front_height": 120.0,
                              "undercut.plume_y": []}) == "undercut 80 x 120 m"
    assert ss.undercut_label({"undercut.front_depth": 0.0, "undercut.plume_y": [0.0]}) == "plume at y = 0 m"
    assert ss.undercut_label({}) == "no undercut"


def test_members_pair_by_seed_and_the_paired_interval_follows_welch():
    """Members with the same run.seed draw the same microstructure, so member k of two points is a pair. A seed
    effect shared by both sides (0.0-0.4) and a constant rise of 0.1 (+- 0.01): Welch cannot tell the rise
    from the spread, the paired interval (the differences' Student interval, 3 dof) can."""
    shared = [0.0, 0.4, 0.1, 0.3]
    rise = [0.11, 0.09, 0.10, 0.10]

    def pt(vals, seeds):
        return dict(members=[member(v, seed=k) for v, k in zip(vals, seeds)], planned=5, scale=5.0,
                    arm="seed's words", params={})

    base = pt([1.0 + s for s in shared], [0, 1, 2, 3])
    order = [3, 1, 0, 2]                                                  # members in another order
    up = pt([1.0 + shared[k] + rise[k] for k in order], order)
    a, b = ss.paired_values(base, up, "broken_percent")
    assert a == pytest.approx([1.0 + s for s in shared]) and b == pytest.approx([x + r for x, r in zip(a, rise)])
    assert ss.paired_values(base, pt(b, [10, 11, 12, 13]), "broken_percent") == ([], [])   # other seeds
    iv = stats.paired_interval(a, b)
    w = stats.welch_interval(a, b)
    assert stats.relation(w, 0.0) == "contains" and stats.relation(iv, 0.0) == "above"
    assert ss.difference_lines(base, up)[0] == (
        f"broken bonds (%): no difference at 95 %, difference {w.text(2)} (Welch, {w.dof:.1f} dof); "
        f"paired by seed (4 pairs): raises it, difference {iv.text(2)} (3 dof)")
    # pairs that all differ alike carry no spread, one pair no interval: no paired clause
    assert ss.paired_words([1.0, 2.0], [1.5, 2.5]) is None and ss.paired_words([1.0], [2.0]) is None
    # a side without spread: pairing prints the Welch interval again, so it is left out
    flat = [0.0, 0.0, 0.0, 0.0]
    assert ss.paired_words(flat, b, stats.welch_interval(flat, b)) is None


def test_the_upstream_boundary_check_counts_runs_and_splits_the_held_band():
    """Per size the runs with any wall-zone break; 1 of 4 runs gives Clopper-Pearson's [0.6 %, 80.6 %]
    (lower end 1 - 0.975^(1/4); upper end the 97.5 % quantile of Beta(2, 3), 0.8059 in the tables); the bonds
    split into held-band, edge (one end held) and downstream ones."""
    def pt(scale, walls, held=None):
        ms = [dict(member(0.1, wall=w, seed=k), wall_broken=int(w > 0) * 4,
                   wall_held_broken=None if held is None else int(w > 0) * held,
                   wall_edge_broken=None if held is None else int(w > 0) * (3 - held)) for k, w in enumerate(walls)]
        return dict(members=ms, planned=5, scale=scale, arm="seed's words", params={})

    lines = ss.boundary_lines("seed's words", [pt(6.0, [0.0, 0.0]), pt(4.0, [12.9, 0.0], held=1)])
    assert stats.clopper_pearson(1, 4) == pytest.approx((1 - 0.975 ** 0.25, 0.8059), abs=1e-4)   # 0.63 %, 81 %
    assert lines == ["* seed's words, the upstream boundary: runs that broke any bond in the wall zone: 6 m 0 of 2, "
                     "4 m 1 of 2: 1 of 4 runs (0.63-81 % of runs, 95 %, Clopper-Pearson); of "
                     "their 4 bonds 1 have both ends in the held band (held along the flow, free to rotate), 2 cross "
                     "its edge (one end held) and 1 lie downstream of it; the boundary is not clear of breaks at every "
                     "size."]
    # archived members without the split: the counts stand, the split is left out
    assert "held band" not in ss.boundary_lines("a", [pt(4.0, [12.9, 0.0])])[0]
    none = ss.boundary_lines("a", [pt(6.0, [0.0] * 5)])[0]
    assert none.endswith(f"none at any size; a run that breaks any there is rarer than "
                         f"{100 * (1 - 0.025 ** 0.2):.0f} % (95 %, Clopper-Pearson).")
    assert ss.boundary_lines("a", [dict(members=[], planned=5, scale=6.0)]) == []


def test_the_boundary_check_counts_weak_bonds_apart():
    """Members that recorded their weak wall-zone breaks: how many of the bonds are weak (porosity) and how many
    runs broke a bond of full strength there (a run of 4 weak of 4 does not; one of 1 weak of 4 does); with none
    of full strength the verdict says so."""
    def m(seed, weak):
        return dict(member(0.1, wall=12.9, seed=seed), wall_broken=4, wall_held_broken=0, wall_edge_broken=1,
                    wall_weak_broken=weak)

    pts = [dict(members=[m(0, 4), m(1, 1)], planned=5, scale=3.5, arm="a", params={})]
    line = ss.boundary_lines("a", pts)[0]
    assert ("; weak bonds (bonds.porosity: they carry next to no load and break wherever the lattice around them "
            "stretches): 5 of them, and 1 of the 2 runs broke a bond of full strength there; the boundary is not "
            "clear of breaks at every size.") in line
    pts[0]["members"] = [m(0, 4), m(1, 4)]
    assert ss.boundary_lines("a", pts)[0].endswith(
        "0 of the 2 runs broke a bond of full strength there; the boundary broke no bond of full strength at any size.")
    pts[0]["members"] = [m(0, 0), m(1, None)]
    assert "weak bonds" not in ss.boundary_lines("a", pts)[0]


def test_the_boundary_check_says_what_broke_the_wall_zone_bonds():
    """Members that kept their causes say how many wall-zone bonds the breakage rule broke (and at what load) and
    how many YADE's own limits did; members run before causes were kept are counted as not saying."""
    def m(seed, rule=None, yade=0, lost=0, load=None):
        return dict(member(0.1, wall=12.9, seed=seed), wall_broken=4, wall_held_broken=0, wall_edge_broken=4,
                    wall_by_rule=rule, wall_by_yade_limits=None if rule is None else yade,
                    wall_unrecorded=None if rule is None else lost, wall_load_max=load)

    pts = [dict(members=[m(0, rule=3, yade=1, load=1.0712), m(1)], planned=5, scale=4.0, arm="a", params={})]
    line = ss.boundary_lines("a", pts)[0]
    assert ("; what broke them (1 of 2 runs say): 3 by the breakage rule (load at breakage up to 1.07 x eps_c), 1 by "
            "YADE's tension or shear limit; the boundary") in line
    pts[0]["members"][1] = m(1, rule=2, lost=2)
    assert "(2 of 2 runs say): 5 by the breakage rule" in ss.boundary_lines("a", pts)[0]
    assert "2 unrecorded (broken before a resume from an older checkpoint)" in ss.boundary_lines("a", pts)[0]
    assert ss.wall_cause_words([m(0), m(1)]) == ""
    # from the run's per-bond codes (0 intact, 1 rule, 2 tension, 3 shear, 5 unrecorded)
    cause = np.array([1, 1, 2, 0, 3, 5], np.int8)
    load = np.array([1.2, 1.01, np.nan, np.nan, np.nan, np.nan])
    broken, wall = cause > 0, np.array([False, True, True, False, False, True])
    assert ss.break_causes(cause, load, broken, wall) == dict(
        broken_by_rule=2, broken_by_yade_limits=2, broken_unrecorded=1, wall_by_rule=1, wall_by_yade_limits=1,
        wall_unrecorded=1, wall_load_max=1.01)
    assert set(ss.break_causes(None, None, broken, wall).values()) == {None}


def test_members_with_near_equal_lattice_shifts_are_named():
    """run.seed draws u in [0, 1), the lattice shift along the flow as a fraction of its period: seeds 0 and 2
    draw 0.8897 and 0.8946 (numpy PCG64, SeedSequence([seed, 1])), 0.005 of a period apart, so at every size their
    members are near-copies; 0.001 and 0.99 are 0.011 apart on the circle (a whole period places the same
    lattice)."""
    from conftest import ROOT
    from glacier_setup.config import load_config

    cfg = load_config(ROOT / "configs" / "study" / "fixed_strip.toml")
    u = [ss.shift_fraction(cfg.replace(**{"run.seed": k})) for k in range(5)]
    assert u[0] == pytest.approx(0.8897, abs=1e-4) and u[2] == pytest.approx(0.8946, abs=1e-4)
    assert ss.shift_fraction(cfg.replace(**{"particles.origin_shift": 0.0})) == 0.0

    def pts(us):
        return [dict(members=[dict(member(0.5, seed=k), shift_fraction=v) for k, v in enumerate(us)], planned=5,
                     scale=s, arm="a", params={}) for s in (6.0, 4.0)]

    line = ss.shift_lines("a", pts(u[:3]))[0]
    assert line.startswith("* a, the members' lattice shifts (fraction of the lattice period along the flow, by "
                           "run.seed, the same at every size): seed 0 0.890, seed 1 0.332, seed 2 0.895; seeds 0 "
                           "and 2 lie 0.005 of a period apart (under 0.02)")
    assert "seeds 0 and 1" in ss.shift_lines("a", pts([0.001, 0.99]))[0]      # 0.011 on the circle
    assert "apart" not in ss.shift_lines("a", pts([0.1, 0.5]))[0]
    assert ss.shift_lines("a", pts([0.0, 0.0])) == []                         # no shift drawn
    assert ss.shift_lines("a", [dict(members=[member(0.5)], planned=5, scale=5.0, arm="a", params={})]) == []


def test_far_field_breaks_name_how_many_are_weak_bonds():
    """HiDEM's porosity makes 10 % of the bonds weak (0.1 Pa): 11 far-field breaks in one of two runs, all weak;
    an arm without far-field breaks, or with a member archived before the split, gets no line."""
    def pt(far, weak):
        return dict(members=[dict(member(0.5, seed=k), far_broken=f, far_weak_broken=w)
                             for k, (f, w) in enumerate(zip(far, weak))], planned=5, scale=5.0, arm="a", params={})

    assert ss.far_weak_lines("HiDEM", [pt([11, 0], [11, 0])]) == [
        "* HiDEM, the breaks more than 100 m from the front (wall zone excluded): 11 bonds in 1 of 2 runs, 11 of "
        "them weak bonds (bonds.porosity: they carry next to no load, so they break where the lattice around them "
        "stretches, not by fracture of loaded ice)."]
    assert ss.far_weak_lines("a", [pt([0, 0], [0, 0])]) == []
    assert ss.far_weak_lines("a", [dict(members=[member(0.5)], planned=5, scale=5.0, arm="a", params={})]) == []


def test_a_key_added_at_its_neutral_value_keeps_archived_members():
    """A member archived before boundary.upstream existed (its digest over a TOML without the key) still stands
    for its point while the point's boundary is the held band it ran with; with the dashpots it does not."""
    import hashlib

    from glacier_setup.config import dump_toml

    cfg = next(c for _, c in ss.point_configs("ens_sizes_seed"))
    before = cfg.to_dict()
    before["boundary"] = {k: v for k, v in before["boundary"].items() if k != "upstream"}
    rec = {"config_sha256": hashlib.sha256(dump_toml(before).encode()).hexdigest(), "model_revision": 2}
    assert ss.record_stands(rec, cfg)[0]
    changed = cfg.replace(**{"boundary.upstream": "dashpot"})
    assert ss.record_stands(rec, changed)[:2] == (False, "configuration")
