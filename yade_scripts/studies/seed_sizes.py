"""The seed's two findings tested in ensembles: the seed block of docs/study.md.

Part of ``make study-seed`` (``python -m yade_scripts.studies --part seed``). The seed (van Dongen et al.
2020, supplement) finds (i) more broken bonds as the particles shrink (0.7 % of the domain's bonds at
HiDEM Scale 4 m, 2.3 % at 1.75 m: broken % ~ Scale^-1.44) and (ii) more fracturing with melt undercutting,
fractures starting more than 100 m upstream of the front. Here each is tested so that the result can
decide (the compute plan and its parts: :mod:`.plan`):

* every study point is an ensemble of runs that differ by their seed: run.seed draws the lattice origin
  shift (particles.origin_shift) and, with porosity, the weak-bond pattern, and every member settles on
  its own (sweep replicates, configs/sweeps/ens_*.toml);
* the strip does not change with size (configs/study/fixed_strip.toml: 8 lattice rows symmetric to both
  slip sides, 400 m long), and HiDEM's model is one key (model.preset = "hidem_v2");
* the baseline of the undercut experiments (configs/study/baseline.toml) is not pre-broken, checked before
  fracture with the surface-stress map (postprocess.prefracture); every notch depth and undercut gets the
  same map per member (the ensemble's mean and range) and the share of its breaks in the first 0.1 s of
  the fracture phase (a burst of bonds overloaded when the scene settled, or fracture that spreads);
* every point reports its member count, mean and 95 % interval (Student); fits of broken % ~ Scale^b go
  through the ensemble means weighted by their standard errors (postprocess.stats.power_law_fit, with
  the right degrees of freedom); differences between points are Welch intervals; every verdict sentence
  is derived from an interval (postprocess.stats.relation), never from one run;
* a part without runs, or with too few members for an interval, is reported as missing, with why.

The section is written from the run folders (their summaries, configurations and results) and, for runs whose
folders are not on this machine, from the member archive the report keeps next to its charts
(docs/study/seed_members.json: each completed run's numbers with the sha256 of its configuration), so that
an ensemble can grow over sessions whose run folders do not survive them.
"""
from __future__ import annotations

import math
import sys
import warnings
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from ..model import revision
from . import plan as cplan

ROOT = Path(__file__).resolve().parents[2]
SEED_BROKEN = {4.0: 0.7, 1.75: 2.3}   # % broken bonds at HiDEM Scale 4 m and 1.75 m, seed section 2.1 (Fig. S2)
SEED_EXPONENT = math.log(SEED_BROKEN[1.75] / SEED_BROKEN[4.0]) / math.log(1.75 / 4.0)   # -1.44
FRONT = 100.0                         # m, the front zone: bonds within this distance of the front
FAR = 100.0                           # m, the seed's "more than 100 m upstream"
WALL = 50.0                           # m, the wall zone: the held upstream band and this much ice downstream of it
CLOSE_SHIFT = 0.02                    # 1, members whose lattice shifts differ by less (of a period): near-copies
BANDS = ((0.0, 50.0), (50.0, 100.0), (100.0, 200.0), (200.0, 320.0))   # m from the front: where fractures sit
#: s, the first moments of the fracture phase. The lattice's P wave, c = sqrt(E / rho) = sqrt(1 GPa / 930 kg
#: m^-3) = 1.04 km/s, crosses about 100 m in that time: a bond broken within EARLY of the switch broke under
#: the load the settled state put on it (or that of a break at most ~100 m away), not under load that
#: fracture redistributed over the scene. A scene whose breaks all fall within EARLY was over its strength
#: when it settled (a burst); progressive fracture breaks bonds later.
EARLY = 0.1
MARK_BEGIN, MARK_END = "<!-- BEGIN seed-sizes (generated) -->", "<!-- END seed-sizes -->"
#: the measures of broken bonds every table and fit reports: key -> words
MEASURES = {"broken_percent": "broken bonds, all bonds (%) (the seed's measure)",
            "front_share": f"broken bonds within {FRONT:.0f} m of the front (%)",
            "far_per_100m": f"broken bonds more than {FAR:.0f} m from the front, wall zone excluded, per 100 m of front"}


def run_experiments(runs: Path, jobs: int, parts=None, archive: Path | None = None) -> None:
    """Run the plan's sweeps in its order (resumable: completed runs are reused); ``parts``: keys to run.

    ``archive``: the member archive (see :func:`load_archive`); a run it holds for the point's present
    configuration is not run again where ``runs`` has no folder of it (a session's run folders do not outlive
    its machine; the archive is committed with the report). The guard is the configuration only: after a
    change of the physics that leaves the configuration as it was, delete the records to run them again.
    """
    from ..app.sweep import run_sweep

    held = load_archive(archive) if archive is not None else {}
    for part in cplan.PARTS:
        if parts and part.key not in parts:
            continue
        for name in part.sweeps:
            print(f"[study] part {part.key}: {name}", file=sys.stderr)
            done = [p["run_id"] for p, cfg in point_configs(name)
                    if archived_record(held, name, p["run_id"], cfg) is not None]
            run_sweep(cplan.SWEEP_DIR / f"{name}.toml", runs / name, jobs=jobs, done_elsewhere=done)


# --------------------------------------------------------------------------
# the member archive: what each completed run says, kept with the report
# --------------------------------------------------------------------------

ARCHIVE_NAME = "seed_members.json"   # next to the report's charts (docs/study/)
ARCHIVE_VERSION = 1


#: keys added to the configuration after members were archived, with the value that runs exactly what ran before
#: the key existed: at that value a key is left out of the digest, so that adding it does not orphan every member
#: (boundary.upstream = "held": the held band, the only upstream boundary there was)
DIGEST_NEUTRAL = {"boundary.upstream": "held"}


def config_digest(cfg) -> str:
    """sha256 of a validated configuration's TOML (Config.to_toml), without the keys of :data:`DIGEST_NEUTRAL` at
    their neutral value: an archived member stands for a point only while the point's configuration is the one it
    ran."""
    import hashlib

    from glacier_setup.config import dump_toml

    data = cfg.to_dict()
    for key, neutral in DIGEST_NEUTRAL.items():
        section, name = key.split(".")
        if data.get(section, {}).get(name) == neutral:
            data[section] = {k: v for k, v in data[section].items() if k != name}
    return hashlib.sha256(dump_toml(data).encode()).hexdigest()


def to_record(s: dict, cfg, git: dict | None = None, *, model_revision: int) -> dict:
    """A describe() result as JSON: the numbers only (no folder path), bands as [lo, hi, value] rows, the
    profile as two lists, with the configuration's digest, the commit it ran at and the model revision that
    stepped it (:mod:`yade_scripts.model.revision`; a run folder's manifest says which)."""
    out = {k: v for k, v in s.items() if k not in ("dir", "bands", "profile", "prefracture_profile")
           and (v is None or isinstance(v, (bool, int, float, str)))}
    out["bands"] = [[lo, hi, float(v)] for (lo, hi), v in s.get("bands", {}).items()]
    for key in ("profile", "prefracture_profile"):
        if s.get(key) is not None:   # JSON has no NaN: an empty bin is null
            out[key] = [np.asarray(s[key][0], float).round(6).tolist(),
                        [None if not math.isfinite(v) else round(float(v), 9) for v in np.asarray(s[key][1], float)]]
    out["config_sha256"] = config_digest(cfg)
    git = git or {}
    out["git_commit"] = str(git.get("commit", "unknown")) + (" (local changes)" if git.get("dirty") else "")
    out["model_revision"] = int(model_revision)
    return out


def record_stands(rec: dict, cfg) -> tuple[bool, str, str]:
    """Whether a member's record stands for a point of configuration ``cfg`` with this code: the same
    configuration (sha256) and a model revision whose later fixes cannot have changed it
    (:func:`yade_scripts.model.revision.still_valid`); else why not: (False, "configuration" or "revision",
    the reason in words)."""
    if rec.get("config_sha256") != config_digest(cfg):
        return False, "configuration", "its point's configuration has changed since it ran"
    ok, why = revision.still_valid(rec.get("model_revision", 1), rec)
    return (True, "", "") if ok else (False, "revision", why)


def from_record(r: dict) -> dict:
    """The describe()-shaped member of an archived record (flagged ``archived``)."""
    m = {k: v for k, v in r.items() if k not in ("bands", "profile", "prefracture_profile")}
    m["bands"] = {(lo, hi): v for lo, hi, v in r.get("bands", [])}
    for key in ("profile", "prefracture_profile"):
        if r.get(key) is not None:
            m[key] = (np.asarray(r[key][0], float), np.array([np.nan if v is None else v for v in r[key][1]], float))
    m["archived"] = True
    return m


def load_archive(path: Path | None) -> dict:
    """{"<sweep>/<run id>": record} from the archive file; {} when there is none. A file of another format
    version is an error naming the file (not silently ignored)."""
    import json

    if path is None or not Path(path).is_file():
        return {}
    data = json.loads(Path(path).read_text())
    if data.get("version") != ARCHIVE_VERSION:
        raise ValueError(f"{path}: member archive version {data.get('version')!r}, this code reads "
                         f"{ARCHIVE_VERSION}")
    return dict(data["members"])


def save_archive(path: Path, members: dict) -> None:
    """Write the archive (sorted keys, one member per line block) atomically."""
    import json

    from postprocess.runfolder import atomic_write_text

    path.parent.mkdir(parents=True, exist_ok=True)
    body = {"version": ARCHIVE_VERSION,
            "about": "one record per completed run of the seed study (yade_scripts/studies/seed_sizes.py): the "
                     "numbers the report reads, the sha256 of the run's configuration and its commit; written "
                     "by the report, read where the run folders are gone",
            "members": dict(sorted(members.items()))}
    atomic_write_text(path, json.dumps(body, indent=1, sort_keys=False) + "\n")


def archived_record(held: dict, sweep: str, run_id: str, cfg) -> dict | None:
    """The archived record of ``sweep/run_id`` if it stands for the configuration ``cfg`` (:func:`record_stands`),
    else None."""
    r = held.get(f"{sweep}/{run_id}")
    return r if r is not None and record_stands(r, cfg)[0] else None


def point_configs(name: str) -> list:
    """[(expanded sweep point, validated Config)] of one sweep of the plan, in the sweep's order."""
    from glacier_setup.config import load_config

    from ..app.sweep import expand, load_sweep

    sw = load_sweep(cplan.SWEEP_DIR / f"{name}.toml")
    return [(p, load_config(sw["base"], [], extra=p["overrides"])) for p in expand(sw)]


# --------------------------------------------------------------------------
# what each run says
# --------------------------------------------------------------------------

def describe(run_dir: Path) -> dict | None:
    """The numbers of one completed run (summary, front-relative counts, the pre-fracture check; ``folder``:
    its postprocess.runfolder.RunFolder, read once), or None when it is not completed. Post-processes the run
    (no VTK) when it has no summary yet."""
    from postprocess import metrics as mt
    from postprocess import prefracture
    from postprocess.post import post_run
    from postprocess.runfolder import RunFolder

    folder = RunFolder(run_dir)
    if not (folder.path / "manifest.json").is_file() or not folder.completed:
        return None
    if folder.summary is None:
        post_run(folder.path, vtk=False, gis=False)
    s = dict(folder.reload().summary)
    cfg = folder.config
    with folder.data() as rd:
        pairs, x0 = rd.pairs, rd.position0
        broken = np.asarray(rd.frame(-1)["bond_broken"], bool)
        front = float(rd.attrs.get("front_x", np.nan))
        broken_time = np.asarray(rd.broken_time, float)
        switch = float(rd.attrs.get("fracture_after_time", cfg.fracture.after_time))
        weak = np.asarray(rd.weak, bool)
        held = np.asarray(rd.fixed, bool)   # the particles the run held (x < the domain's x_min + fix_upstream)
        cause, load = rd.broken_cause, rd.broken_load_ratio   # None: a run written before causes were kept
    try:
        pre = prefracture.check(folder.path)
    except ValueError:
        pre = None
    width = cfg.scene.width
    xm = 0.5 * (x0[pairs[:, 0], 0] + x0[pairs[:, 1], 0])
    dist = front - xm
    wall = xm - x0[:, 0].min() <= cfg.boundary.fix_upstream + WALL
    free = broken & ~wall
    far = free & (dist > FAR)
    in_wall = broken & wall
    s.update(
        dir=folder.path, folder=folder, id=folder.path.name, seed=cfg.run.seed, scale=cfg.hidem_scale, width=width,
        n_rows=cfg.scene.width_rows, front_share=mt.share_broken_near_front(x0, pairs, broken, front, FRONT),
        front_per_100m=100.0 * int(np.sum(broken & (dist <= FRONT))) / width,
        far_per_100m=100.0 * int(far.sum()) / width,
        far_broken=int(far.sum()), far_weak_broken=int(np.sum(far & weak)),
        wall_per_100m=100.0 * int(in_wall.sum()) / width,
        wall_broken=int(in_wall.sum()),
        wall_held_broken=int(np.sum(in_wall & held[pairs[:, 0]] & held[pairs[:, 1]])),
        wall_edge_broken=int(np.sum(in_wall & (held[pairs[:, 0]] != held[pairs[:, 1]]))),
        wall_weak_broken=int(np.sum(in_wall & weak)),
        **break_causes(cause, load, broken, in_wall),
        shift_fraction=shift_fraction(cfg),
        bands={b: 100.0 * int(np.sum(free & (dist >= b[0]) & (dist < b[1]))) / width for b in BANDS},
        furthest_broken=float(dist[free].max()) if free.any() else None,
        prefracture_peak=None if pre is None else pre["peak_ratio"],
        prefracture_peak_at=None if pre is None else pre["peak_distance"],
        prefracture_over=None if pre is None else pre["bonds_at_or_above_eps_c"],
        prefracture_over_rule=None if pre is None else pre.get("bonds_at_or_above_eps_c_by_rule"),
        prefracture_half_m=None if pre is None else pre["zones"]["0.5"]["extent_m"],
        prefracture_full_m=None if pre is None else pre["zones"]["1"]["extent_m"],
        prefracture_profile=None if pre is None else (
            np.asarray(pre["distance"], float),
            np.array([np.nan if v is None else v for v in pre["surface_sxx_max"]], float) / pre["strength"]),
        early_share=early_share(broken_time[free], switch),
        us_per_particle_step=cost_per_particle_step(s),
        profile=mt.broken_by_distance(x0, pairs, broken, front, width, 10.0, min(cfg.scene.length, 400.0)),
    )
    return s


def shift_fraction(cfg) -> float:
    """The run's lattice origin shift along the flow as a fraction of the lattice's period there (1; u x
    particles.origin_shift, :func:`glacier_setup.packing.origin_shift_distance`): shifts that differ by a whole
    period place the same lattice, so two members are alike when their fractions are close on a circle."""
    from glacier_setup.lattice import X_PERIOD
    from glacier_setup.packing import origin_shift_distance

    return origin_shift_distance(cfg) / (X_PERIOD[cfg.particles.lattice] * cfg.sphere_diameter)


def break_causes(cause: np.ndarray | None, load: np.ndarray | None, broken: np.ndarray, in_wall: np.ndarray) -> dict:
    """What broke a run's bonds (codes of :data:`glacier_setup.physics.BREAK_CAUSES`): over all its broken bonds
    and over those in the wall zone, the counts by the breakage rule, by YADE's own limits (tension or shear
    cohesion) and unrecorded, and the largest load at breakage in the wall zone ((eps + w rot) / eps_c); every
    value None for a run written before causes were kept."""
    keys = ("broken_by_rule", "broken_by_yade_limits", "broken_unrecorded", "wall_by_rule", "wall_by_yade_limits",
            "wall_unrecorded", "wall_load_max")
    if cause is None:
        return dict.fromkeys(keys)
    from glacier_setup.physics import cause_code, cause_counts

    counts = [cause_counts(cause[broken]), cause_counts(cause[in_wall])]
    w_load = load[in_wall & (cause == cause_code("rule"))] if load is not None else np.zeros(0)
    return dict(zip(keys, [n for c in counts for n in (c.get("rule", 0), c.get("tension", 0) + c.get("shear", 0),
                                                       c.get("unrecorded", 0))]
                    + [float(np.nanmax(w_load)) if len(w_load) else None]))


def early_share(broken_time: np.ndarray, switch: float, early: float = EARLY) -> float | None:
    """% of the broken bonds whose break time (s) lies within ``early`` s of the switch to fracture (s); None
    when none broke (see :data:`EARLY`)."""
    t = np.asarray(broken_time, float)
    t = t[np.isfinite(t)]
    return None if not len(t) else 100.0 * float(np.mean(t - switch <= early))


def collect(runs: Path, archive: dict | None = None) -> dict:
    """{sweep: {point id: {"members": [describe(...)], "planned": n, "scale": m, "arm": str, "params": {...}}}}
    for every sweep of the plan, its points taken from the sweep file (so a point without runs is there too).

    A member comes from its run folder under ``runs`` when that is completed, else from ``archive`` ({key:
    record}, :func:`load_archive`) when the archive holds it for the point's present configuration (flagged
    ``archived``). Each member carries ``key`` ("<sweep>/<run id>") and ``record`` (its archive record).
    """
    archive = archive or {}
    out = {}
    for part in cplan.PARTS:
        for name in part.sweeps:
            points: dict = {}
            for p, cfg in point_configs(name):
                rid = p["run_id"]
                pid = cplan.point_id(rid)
                if pid not in points:
                    points[pid] = dict(members=[], planned=0, scale=cfg.hidem_scale, arm=cplan.arm_of(cfg),
                                       params=p["params"], cfg=cfg, stale=0, stale_revision=0,
                                       stale_reasons=[])
                points[pid]["planned"] += 1
                key = f"{name}/{rid}"
                d = runs / name / rid
                got = describe(d) if (d / "manifest.json").is_file() else None
                why = reason = ""
                if got is not None:
                    folder = got.pop("folder")
                    got["record"] = to_record(got, folder.config, folder.manifest.get("git"),
                                              model_revision=revision.of_manifest(folder.manifest))
                    ok, why, reason = record_stands(got["record"], cfg)   # another configuration, or an older model
                    if not ok:
                        got = None
                if got is None:
                    rec = archive.get(key)
                    ok, why_archived, reason_archived = record_stands(rec, cfg) if rec is not None else (False, "", "")
                    if not ok:
                        why, reason = (why, reason) if why else (why_archived, reason_archived)
                        if why:
                            points[pid]["stale_revision" if why == "revision" else "stale"] += 1
                            if why == "revision":
                                points[pid]["stale_reasons"].append(reason)
                        continue
                    got = from_record(rec)
                    got["record"] = rec
                got["key"] = key
                points[pid]["members"].append(got)
            out[name] = points
    return out


# --------------------------------------------------------------------------
# ensembles, fits and the verdicts read from their intervals
# --------------------------------------------------------------------------

def member_values(point: dict, key: str) -> list:
    """One measure's finite values over a point's members (None and non-finite values skipped)."""
    return [m[key] for m in point["members"] if m.get(key) is not None and math.isfinite(m[key])]


def ensemble(point: dict, key: str):
    """postprocess.stats.Ensemble of one measure over a point's members (None values skipped), or None."""
    from postprocess import stats

    vals = member_values(point, key)
    return stats.mean_interval(vals) if vals else None


def band_ensemble(point: dict, band) -> object:
    from postprocess import stats

    vals = [m["bands"][band] for m in point["members"] if "bands" in m]
    return stats.mean_interval(vals) if vals else None


def size_fit(points: list[dict], key: str):
    """The weighted power-law fit of ``key`` against Scale over the points that can carry one (two or more
    members, a positive mean and spread), or None with fewer than two such points."""
    from postprocess import stats

    xs, es = [], []
    for p in points:
        e = ensemble(p, key)
        if e is not None and e.n >= 2 and e.mean > 0 and e.se > 0:
            xs.append(p["scale"])
            es.append(e)
    if len(set(xs)) < 2:
        return None
    return stats.power_law_fit(xs, es)


def trend_words(interval) -> str:
    """What the exponent's interval says about the trend with size."""
    from postprocess.stats import relation

    return {"below": "more broken bonds at smaller sizes (the whole 95 % interval lies below 0)",
            "above": "fewer broken bonds at smaller sizes (the whole 95 % interval lies above 0)",
            "contains": "no trend resolved (the 95 % interval contains 0)",
            "unknown": "no interval"}[relation(interval, 0.0)]


def seed_words(interval, seed: float = SEED_EXPONENT) -> str:
    """Where the seed's exponent lies against the fitted exponent's interval."""
    from postprocess.stats import relation

    r = relation(interval, seed)
    if r == "contains":
        return f"the seed's {seed:.2f} lies inside it"
    if r == "unknown":
        return "no interval to compare with the seed's"
    return f"the seed's {seed:.2f} lies outside it (the exponent is {'steeper' if r == 'below' else 'shallower'})"


#: an interval against its reference (postprocess.stats.relation) in the verdict's words
INTERVAL_VERDICT = {"above": "raises it", "below": "lowers it", "contains": "no difference at 95 %"}


def difference_words(iv, what: str, unit: str = "", members: tuple | None = None) -> str:
    """A Welch difference (b - a) read from its interval.

    ``members``: the two sides' member values (a, b). Where every member of both sides is 0 (no bond broke
    in any run), the Welch interval has zero width, which is no evidence of "no difference"; what the runs do
    bound is how often a run breaks any bond at all: k = 0 of n runs, Clopper-Pearson's 95 % upper end
    1 - 0.025^(1/n) on each side.
    """
    from postprocess.stats import clopper_pearson, relation

    r = relation(iv, 0.0)
    if r == "unknown":
        return f"{what}: no interval (fewer than two members on a side)"
    if math.isinf(iv.dof):   # no spread on either side: the members of each ensemble are all equal
        out = (f"{what}: every member of each side gives the same value (difference {iv.value:.2f}{unit}): no "
               "spread to build an interval from, so no verdict on a difference")
        if members is not None and all(v == 0 for side in members for v in side):
            na, nb = (len(side) for side in members)
            out += (f"; no run of either side gave a non-zero value (0 of {nb} and 0 of {na}), so a run with any "
                    f"is rarer than {100 * clopper_pearson(0, nb)[1]:.0f} % with the change and "
                    f"{100 * clopper_pearson(0, na)[1]:.0f} % without it (95 %, Clopper-Pearson)")
        return out
    verdict = INTERVAL_VERDICT[r]
    return f"{what}: {verdict}, difference {iv.text(2)}{unit} (Welch, {iv.dof:.1f} dof)"


def paired_values(base: dict, point: dict, key: str) -> tuple[list, list]:
    """One measure's values of the members of ``base`` and ``point`` that share their run.seed, in pairs
    (ordered by seed). The seed draws the lattice origin shift and the weak-bond pattern, and a sweep's
    replicate k runs with the base seed + k at every point, so the same seed is the same microstructure in
    both scenarios. Members without a finite value give no pair."""
    def by_seed(p: dict) -> dict:
        return {m["seed"]: m[key] for m in p["members"]
                if m.get("seed") is not None and m.get(key) is not None and math.isfinite(m[key])}

    a, b = by_seed(base), by_seed(point)
    common = sorted(set(a) & set(b))
    return [a[k] for k in common], [b[k] for k in common]


def paired_words(a: list, b: list, welch=None) -> str | None:
    """The paired difference b - a (postprocess.stats.paired_interval) read from its interval, as a clause to
    follow a Welch sentence; None with fewer than two pairs, when every pair differs alike (no spread of the
    differences to build an interval from), or when it prints as the Welch interval ``welch`` does (one side
    without spread: pairing changes nothing)."""
    from postprocess.stats import paired_interval, relation

    if len(a) < 2 or len({round(y - x, 12) for x, y in zip(a, b)}) < 2:
        return None
    iv = paired_interval(a, b)
    if welch is not None and welch.text(2) == iv.text(2):
        return None
    return (f"paired by seed ({len(a)} pairs): {INTERVAL_VERDICT[relation(iv, 0.0)]}, difference {iv.text(2)} "
            f"({iv.dof:.0f} dof)")


def welch_with_paired(base: dict, point: dict, key: str, what: str) -> str | None:
    """``point`` against ``base`` in one measure: the Welch sentence (:func:`difference_words`), with the paired
    clause (:func:`paired_words`) where members of the two pair by seed and pairing narrows the interval; None
    when either side has no member with the measure."""
    from postprocess import stats

    a, b = member_values(base, key), member_values(point, key)
    if not (a and b):
        return None
    w = stats.welch_interval(a, b)
    line = difference_words(w, what, members=(a, b))
    pw = paired_words(*paired_values(base, point, key), welch=w)
    return f"{line}; {pw}" if pw else line


def difference_lines(base: dict, point: dict) -> list[str]:
    """``point`` against ``base`` in the measures every scenario is compared in (all broken bonds, and those
    more than 100 m from the front): one difference_words line per measure both sides have members of."""
    out = []
    for key, words in (("broken_percent", "broken bonds (%)"), ("far_per_100m", MEASURES["far_per_100m"])):
        a, b = member_values(base, key), member_values(point, key)
        if a and b:
            out.append(welch_with_paired(base, point, key, words))
            if key == "broken_percent":
                line = any_break_words(a, b)
                if line:
                    out.append(line)
                line = ratio_words(a, b, words)
                if line:
                    out.append(line)
    return out


def ratio_words(a: list, b: list, what: str) -> str | None:
    """b against a as the ratio of their geometric means with its interval (postprocess.stats.ratio_interval),
    read from the interval; None unless both sides have two or more members, all positive (every run broke
    bonds: the counts then carry no verdict and the share's spread is a factor). One member gives no interval."""
    from postprocess.stats import ratio_interval, relation

    if min(a) <= 0 or min(b) <= 0:
        return None
    iv = ratio_interval(a, b)
    r = relation(iv, 1.0)
    if r == "unknown":
        return None
    verdict = INTERVAL_VERDICT[r]
    return (f"{what}, ratio of the geometric means (every run of both sides broke bonds): {verdict}, "
            f"{iv.value:.3g} [{iv.lo:.3g}, {iv.hi:.3g}] x (Welch on the logs, {iv.dof:.1f} dof)")


def any_break_words(a: list, b: list) -> str | None:
    """How often a run breaks any bond, b against a: counts of members with a non-zero value and the exact
    conditional odds-ratio interval (postprocess.stats.odds_ratio_interval), read from the interval. None when
    no member of either side broke any (difference_words bounds that case) or every member of both did."""
    from postprocess.stats import odds_ratio_interval

    ka, kb = sum(v > 0 for v in a), sum(v > 0 for v in b)
    if ka + kb == 0 or (ka == len(a) and kb == len(b)):
        return None
    orat, lo, hi = odds_ratio_interval(ka, len(a), kb, len(b))
    verdict = ("a run with the change breaks bonds more often" if lo > 1 else
               "a run with the change breaks bonds less often" if hi < 1 else "no difference at 95 %")
    return (f"runs that broke any bond: {kb} of {len(b)} with the change against {ka} of {len(a)} without it, odds "
            f"ratio {orat:.3g} [{lo:.3g}, {hi:.3g}] (exact conditional, 95 %): {verdict}")


def exponent_difference(a, b):
    """b - a of two fitted exponents' reported intervals, with Satterthwaite's degrees of freedom."""
    from postprocess.stats import Interval, satterthwaite_dof, t_quantile

    ia, ib = a.interval, b.interval
    se = math.hypot(ia.se, ib.se)
    dof = satterthwaite_dof([1.0, -1.0], [ib.se ** 2, ia.se ** 2], [ib.dof, ia.dof])
    t = t_quantile(dof)
    d = ib.value - ia.value
    return Interval(d, se, dof, t, d - t * se, d + t * se, ia.level, ia.n + ib.n)


# --------------------------------------------------------------------------
# formatting
# --------------------------------------------------------------------------

def fmt(v, nd=2) -> str:
    """A float with ``nd`` decimals, other values as they print, "-" for None or a non-finite float."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return f"{v:.{nd}f}" if isinstance(v, float) else str(v)


def fmt_g(v) -> str:
    """Three significant digits, "-" for None or a non-finite value."""
    return "-" if v is None or not math.isfinite(v) else f"{v:.3g}"


def fmt_e(e, nd=3) -> str:
    """An ensemble as "mean [lo, hi]" ("mean (1 member)" without an interval, "-" without members)."""
    if e is None:
        return "-"
    if not e.interval.finite:
        return f"{e.mean:.{nd}f} (1 member)"
    return f"{e.mean:.{nd}f} [{e.interval.lo:.{nd}f}, {e.interval.hi:.{nd}f}]"


def fmt_range(values: list, nd=0) -> str:
    """Members' mean and range, "mean (lo-hi)" ("mean (1 member)", "-" without values): for a share bounded by
    0 and 100 %, whose Student interval would run past its bounds."""
    if not values:
        return "-"
    m = float(np.mean(values))
    if len(values) == 1:
        return f"{m:.{nd}f} (1 member)"
    return f"{m:.{nd}f} ({min(values):.{nd}f}-{max(values):.{nd}f})"


def cost_per_particle_step(s: dict) -> float:
    """Microseconds per particle-step of a run summary (stepping wall time / (steps x particles))."""
    return 1e6 * s["wall_time_s"] / max(s["n_steps"] * s["n_particles"], 1)


def _shown(path: Path) -> str:
    """``path`` relative to the project when it lies inside it (docs name no machine's absolute paths)."""
    try:
        return str(Path(path).resolve().relative_to(ROOT))
    except ValueError:
        return f".../{Path(path).parent.name}/{Path(path).name}"


def members_text(p: dict) -> str:
    return f"{len(p['members'])} of {p['planned']}"


POINT_HEAD = ["| Scale (m) | arm | point | members (done of planned) | particles | broken (%) mean [95 %] "
              f"| within {FRONT:.0f} m of the front: broken (%) mean [95 %] "
              f"| more than {FAR:.0f} m from the front: broken per 100 m of front mean [95 %] "
              "| wall zone: broken per 100 m of front, mean (largest member) "
              "| furthest broken bond from the front (m), wall zone excluded, mean [95 %] |",
              "|---|---|---|---|---|---|---|---|---|---|"]


def point_row(pid: str, p: dict) -> str:
    wall = [m["wall_per_100m"] for m in p["members"]]
    n = [m["n_particles"] for m in p["members"]]
    return (f"| {p['scale']:g} | {p['arm']} | `{pid}` | {members_text(p)} | {int(np.mean(n)) if n else '-'} | "
            f"{fmt_e(ensemble(p, 'broken_percent'))} | {fmt_e(ensemble(p, 'front_share'))} | "
            f"{fmt_e(ensemble(p, 'far_per_100m'), 1)} | "
            + (f"{np.mean(wall):.1f} ({max(wall):.1f})" if wall else "-")
            + f" | {fmt_e(ensemble(p, 'furthest_broken'), 0)} |")


def _done(points: dict) -> tuple[int, int]:
    return sum(len(p["members"]) for p in points.values()), sum(p["planned"] for p in points.values())


def missing_line(part, points_by_sweep: list[dict], cost, measured: tuple[float, str] | None = None) -> str | None:
    """"missing" / "incomplete" and why, for a part whose points lack members; None when complete.
    ``points_by_sweep``: the collected points of each of ``part.sweeps``, in that order; ``measured``: (the
    runs done's cost over the estimate, which runs measured it), to give the runs left at that cost too."""
    done = sum(_done(p)[0] for p in points_by_sweep)
    planned = sum(_done(p)[1] for p in points_by_sweep)
    if planned and done >= planned:
        return None
    if part.when and done == 0:
        why = f"it waits for {part.when}"
    elif done == 0:
        why = "not run yet (it can run now: `make study-seed`; completed runs are kept across sessions)"
    else:
        why = "its remaining runs were not reached yet (`make study-seed` goes on with them)"
    cost_txt = ""
    if cost is not None:
        left = cost.left({(sweep, pid): len(p["members"])
                          for sweep, pts in zip(part.sweeps, points_by_sweep) for pid, p in pts.items()})
        cost_txt = (f"; its {left.runs} runs left need {cplan.fmt_h(left.core_hours)} core-hours "
                    f"({left.sessions()} session{'' if left.sessions() == 1 else 's'} of {cplan.SESSION_HOURS:g} h "
                    f"on {cplan.MACHINE_CORES} cores; "
                    f"{cplan.fmt_h(cost.core_hours)} for all {cost.runs})")
        if measured is not None and left.runs:
            ratio, who = measured
            at = left.scaled(ratio)
            cost_txt += (f"; at the {ratio:.2f} x the estimate that {who} measured (median), "
                         f"{cplan.fmt_h(at.core_hours)} core-hours ({at.sessions()} "
                         f"session{'' if at.sessions() == 1 else 's'})")
    state = "missing" if done == 0 else f"incomplete ({done} of {planned} runs)"
    return f"**Part {part.key} ({part.title}) is {state}**: {why}{cost_txt}."


# --------------------------------------------------------------------------
# figures
# --------------------------------------------------------------------------

def plot_trend(series: list[tuple[str, list[dict], object]], key: str, path: Path) -> None:
    """Ensemble means with their 95 % intervals against Scale (log-log), each arm's fit, the seed's end points."""
    from postprocess.post import _plt

    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.2, 4.8), constrained_layout=True)
    for k, (name, pts, fit) in enumerate(series):
        xs, ms, lo, hi = [], [], [], []
        for p in pts:
            e = ensemble(p, key)
            if e is None or e.mean <= 0:
                continue
            xs.append(p["scale"])
            ms.append(e.mean)
            lo.append(e.mean - e.interval.lo if e.interval.finite else 0.0)
            hi.append(e.interval.hi - e.mean if e.interval.finite else 0.0)
        if not xs:
            continue
        ax.errorbar(xs, ms, yerr=[lo, hi], fmt="o", color=f"C{k}", capsize=3, label=f"{name} (mean, 95 %)")
        below = [x for x, m, d in zip(xs, ms, lo) if m - d <= 0]   # intervals that reach 0: no end on a log axis
        if below:
            ax.plot(below, [min(ms) / 3.0] * len(below), "v", color=f"C{k}", ms=5,
                    label=f"{name}: interval reaches below 0")
        if fit is not None:
            iv = fit.interval
            fx = [float(v) for v in fit.x]   # the sizes the fit used (two or more members each)
            inside = np.geomspace(min(fx), max(fx), 30)
            ax.plot(inside, fit(inside), "-", color=f"C{k}", lw=1, label=f"{name} fit: Scale^{iv.text(2)}")
            for a, b in ((min(min(fx), 1.75), min(fx)), (max(fx), max(max(fx), 6.0))):   # beyond the fitted sizes
                if b > a:
                    out = np.geomspace(a, b, 20)
                    ax.plot(out, fit(out), ":", color=f"C{k}", lw=1)
    sx = np.array(sorted(SEED_BROKEN))
    if key == "broken_percent":
        ax.plot(sx, [SEED_BROKEN[v] for v in sx], "k--", marker="s", label="seed (Fig. S2): 0.7 % at 4 m, 2.3 % at 1.75 m")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xticks([1.75, 2.5, 3, 4, 5, 6])
    ax.set_xticklabels(["1.75", "2.5", "3", "4", "5", "6"])
    ax.minorticks_off()
    lo_y, hi_y = ax.get_ylim()
    ticks = [t for t in (0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100) if lo_y <= t <= hi_y]
    ax.set_yticks(ticks)
    ax.set_yticklabels([f"{t:g}" for t in ticks])
    ax.set_xlabel("HiDEM Scale (m)")
    ax.set_ylabel(MEASURES[key] + "\n(fits dotted beyond the sizes they fit)", fontsize=9)
    ax.legend(fontsize=7, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=2, frameon=False)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_profiles(rows: list[tuple[str, dict]], path: Path, title: str) -> None:
    """Mean broken bonds per metre of front against distance from the front, one line per point."""
    from postprocess.post import _plt

    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 3.8), constrained_layout=True)
    xmax = 0.0
    for k, (lab, p) in enumerate(rows):
        if not p["members"]:
            continue
        c = p["members"][0]["profile"][0]
        dens = np.mean([m["profile"][1] for m in p["members"] if len(m["profile"][1]) == len(c)], axis=0)
        ax.step(c, dens, where="mid", color=f"C{k}", label=f"{lab} ({len(p['members'])} members)")
        xmax = max(xmax, float(c[-1]) + 5.0)
    _finish_distance_plot(plt, fig, ax, path, xmax, "initial bond midpoint",
                          "broken bonds per m of front\n(10 m bins, ensemble mean)", title)


def _finish_distance_plot(plt, fig, ax, path: Path, xmax: float, what: str, ylabel: str, title: str) -> None:
    """Axes, the seed's 100 m mark and the legend above of a plot against distance from the front; saved, closed."""
    ax.axvline(FAR, color="0.5", ls=":", lw=1)
    ax.set_xlabel(f"distance from the front (m), {what}")
    ax.set_ylabel(ylabel)
    ax.set_xlim(0, xmax or 400.0)
    ax.legend(fontsize=8, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=2, frameon=False, title=title,
              title_fontsize=9)
    fig.savefig(path, dpi=110)
    plt.close(fig)


# --------------------------------------------------------------------------
# the report section
# --------------------------------------------------------------------------

#: one exploratory measurement (not an ensemble) of the seed's-words Scale 4 m edge breaks, by hand: run.seed 0
#: run again to 12.95 s (its frames at 5 and 10 s bit for bit those of the study's member), then branched with
#: run.output_interval = 0.005 s to 13.12 s; the causes from run.h5 /bonds/broken_cause
EDGE_REPRODUCTION = (
    "*The Scale 4 m edge breaks, reproduced* (exploratory, one member: the seed's-words member of run.seed 0 run "
    "again to 12.95 s, its frames at 5 and 10 s bit for bit the study's, then branched with a frame every step to "
    "13.12 s): the same 4 surface bonds across the held band's edge broke at the same times (13.062-13.064 s), "
    "each by the breakage rule at a load of 1.001-1.009 x eps_c, reached smoothly, not jumped. From 12.955 s their "
    "axial strain climbs from -0.31 to +1.0 x eps_c in 0.11 s (the rotation term adds under 0.02 x eps_c): the top "
    "particle of the free column at the edge moves downstream at 20 mm/s while the column's middle and bottom move "
    "upstream at 7-10 mm/s, and it rises at 72 mm/s. The band holds x only and had settled with the ice: the held "
    "and free ends of those bonds sank 52.6 and 52.4 mm by 12.95 s, so the edge carried no static step. That "
    "follows the calving burst at the notch (1,792 bonds "
    "between 12.4 and 12.7 s, within 33 m of the front) by about the time the lattice's P wave (1.04 km/s) takes to "
    "cross the 366 m to the band: the unloading wave arriving at a rigid boundary (where its reflection doubles the "
    "stress, a fixed end of an elastic bar). The members of run.seed 0 and 2 (lattice shifts 0.005 of a period "
    "apart) show it; those of run.seed 1 (0.33, resumed 4 times) and 3 (0.25, run in one go) do not: whether the "
    "edge breaks depends on where the lattice sits against the band. Part 1's runs keep the held band; an "
    "absorbing boundary is an option now (next paragraph).")

#: exploratory single runs (not ensembles) of the two configurations whose held band broke bonds, run again from
#: the start with boundary.upstream = "dashpot" and nothing else changed (folders outside runs/, by hand); the
#: numbers from their run.h5 against the study's members of the same configuration
DASHPOT_CHECK = (
    "*An absorbing upstream boundary* (`boundary.upstream = \"dashpot\"`: nothing is held; the particles ending the "
    "lattice's rows at the upstream face get Lysmer and Kuhlemeyer's dashpots, F = -c v with c = sqrt(rho C) A, the "
    "lattice's plane-wave impedance times a row's cross-section; a pulse in a slender bar reflects -0.96 at a held "
    "end, +0.94 at a free one and -0.044 at the dashpots, `tests/test_boundary.py`). Exploratory, one run each of "
    "the members whose held band broke bonds, run again from the start with only this key changed. The seed's "
    "words, Scale 4 m, run.seed 0: no bond broke in the wall zone (held: 4, and 4 in the near-copy of run.seed 2); "
    "the wall zone's largest axial strain in the frames stayed 0.16-0.25 x eps_c through the fracture phase (its "
    "settled 0.18), where the held band's edge reached 0.58; 3264 bonds broke in all (1.213 %; 1.405 % held, and "
    "0.97-1.41 % for the five held members), all within 60 m of the front. The strip drifted upstream as a "
    "whole, 3.5 mm by 10 s and 13.9 mm by 15 s at the face (11-14 mm along the strip: a translation, the strain "
    "along the flow as held): the recoil of the calving that the held band took up. The dashpots cost 0.04 % of "
    "the stepping. HiDEM's preset, Scale 3.5 m, run.seed 1: 16 bonds broke in the wall zone (held: 1, across the "
    "band's edge), every one a weak bond near the surface (bonds.porosity), by the rule at 1.00-1.02 x eps_c, "
    "between 12.89 and 12.98 s in order from 77 m to 25 m from the upstream end: a wave running upstream at about "
    "670 m/s, not the boundary; the held member's one bond was a weak bond too. Beyond 100 m from the front 120 "
    "bonds broke (86 weak; held: 43, all weak), 6159 in all (2.200 %; held 2.076 %); the face drifted 12.6 mm "
    "upstream by 15 s. So the dashpots remove the seed's-words edge breaks in the one member tried, while in "
    "HiDEM's arm the wall zone's breaks are weak bonds that a passing wave breaks anywhere, which no boundary "
    "removes: the check there counts bonds of full strength (above). Single runs, chaotic: no verdict on the "
    "totals. Part 1 would switch to the dashpots only after a check at every size, and then all its runs again.")


def size_section(data: dict, sweeps: tuple, doc_dir: Path, stem: str) -> tuple[list[str], dict]:
    """Tables, fits and verdicts of the size trend over ``sweeps`` (one arm per sweep or per preset value);
    returns (lines, {arm: fit of broken_percent})."""
    L: list[str] = []
    arms: dict[str, list] = {}
    for name in sweeps:
        for pid, p in data.get(name, {}).items():
            arms.setdefault(p["arm"], []).append((name, pid, p))
    arms = {arm: sorted(a, key=lambda t: -t[2]["scale"]) for arm, a in arms.items()}   # largest Scale first
    L += [*POINT_HEAD, *(point_row(pid, p) for a in arms.values() for _, pid, p in a), ""]
    bl = [ln for arm, a in arms.items() for pts in [[p for _, _, p in a]]
          for ln in boundary_lines(arm, pts) + far_weak_lines(arm, pts) + shift_lines(arm, pts)]
    L += bl + [""] if bl else []
    fits: dict = {}
    for key, words in MEASURES.items():
        series = []
        for arm, pts in arms.items():
            pts_only = [p for _, _, p in pts]
            f = size_fit(pts_only, key)
            series.append((arm, pts_only, f))
            if key == "broken_percent":
                fits[arm] = f
            if f is None:
                L.append(f"* {arm}, {words}: no fit (fewer than two sizes with two or more members and broken bonds).")
                continue
            iv = f.interval
            L.append(f"* {arm}, {words}: Scale^{iv.text(2)} (95 %, {iv.dof:.1f} dof, {f.k} sizes, members "
                     f"{'/'.join(map(str, f.members))}; reduced chi^2 {fmt(f.chi2_red)}): {trend_words(iv)}; "
                     f"{seed_words(iv)}.")
        if key == "broken_percent" and any(f is not None for _, _, f in series):
            plot_trend(series, key, doc_dir / f"{stem}_trend.png")
            L += ["", f"![size trend]({doc_dir.name}/{stem}_trend.png)", ""]
    return L + [""], fits


def boundary_lines(arm: str, pts: list[dict]) -> list[str]:
    """The upstream boundary's check for one arm (``pts``: its points, largest Scale first): per size the runs
    that broke any bond in the wall zone, those bonds split into the ones with both ends held, the ones across
    the held band's edge (one end held) and the rest, and how often a run breaks any there (Clopper-Pearson,
    95 %)."""
    from postprocess.stats import clopper_pearson

    per = [(p["scale"], member_values(p, "wall_per_100m")) for p in pts]
    runs = [v for _, vals in per for v in vals]
    if not runs:
        return []
    k = sum(v > 0 for v in runs)
    lo, hi = clopper_pearson(k, len(runs))
    sizes = ", ".join(f"{s:g} m {sum(v > 0 for v in vals)} of {len(vals)}" for s, vals in per if vals)
    head = f"* {arm}, the upstream boundary: runs that broke any bond in the wall zone: {sizes}"
    if k == 0:
        return [f"{head}: none at any size; a run that breaks any there is rarer than {100 * hi:.0f} % (95 %, "
                "Clopper-Pearson)."]
    ms = [m for p in pts for m in p["members"] if (m.get("wall_per_100m") or 0) > 0]
    n_b = [m.get("wall_broken") for m in ms]
    n_h = [m.get("wall_held_broken") for m in ms]
    n_e = [m.get("wall_edge_broken") for m in ms]
    split = ""
    if all(v is not None for v in n_b + n_h + n_e):
        split = (f"; of their {sum(n_b)} bonds {sum(n_h)} have both ends in the held band (held along the flow, "
                 f"free to rotate), {sum(n_e)} cross its edge (one end held) and {sum(n_b) - sum(n_h) - sum(n_e)} "
                 "lie downstream of it")
    n_w = [m.get("wall_weak_broken") for m in ms]
    weak, verdict = "", "the boundary is not clear of breaks at every size"
    if all(v is not None for v in n_w) and sum(n_w):
        k_i = sum(b > w for b, w in zip(n_b, n_w))
        weak = (f"; weak bonds (bonds.porosity: they carry next to no load and break wherever the lattice around "
                f"them stretches): {sum(n_w)} of them, and {k_i} of the {len(runs)} runs broke a bond of full "
                "strength there")
        if k_i == 0:
            verdict = "the boundary broke no bond of full strength at any size"
    return [f"{head}: {k} of {len(runs)} runs ({100 * lo:.2g}-{100 * hi:.0f} % of runs, 95 %, Clopper-Pearson){split}"
            f"{wall_cause_words(ms)}{weak}; {verdict}."]


def wall_cause_words(ms: list[dict]) -> str:
    """What broke the wall-zone bonds of the members ``ms`` (:func:`break_causes`): by the breakage rule (with
    the largest load at breakage) or by YADE's own limits; how many members do not say (run before causes were
    kept); "" when none says."""
    known = [m for m in ms if m.get("wall_by_rule") is not None]
    if not known:
        return ""
    rule = sum(m["wall_by_rule"] for m in known)
    yade = sum(m["wall_by_yade_limits"] for m in known)
    lost = sum(m["wall_unrecorded"] for m in known)
    loads = [m["wall_load_max"] for m in known if m.get("wall_load_max") is not None]
    words = f"; what broke them ({len(known)} of {len(ms)} runs say): {rule} by the breakage rule"
    if loads:
        words += f" (load at breakage up to {max(loads):.3g} x eps_c)"
    words += f", {yade} by YADE's tension or shear limit"
    if lost:
        words += f", {lost} unrecorded (broken before a resume from an older checkpoint)"
    return words


def shift_lines(arm: str, pts: list[dict], close: float = CLOSE_SHIFT) -> list[str]:
    """The lattice shifts of one arm's members by run.seed (fractions of the period along the flow, the same at
    every size for a seed) and the pairs of seeds closer than ``close`` of a period (on a circle: a whole period
    places the same lattice), whose members are close to copies of one microstructure; nothing when a member
    lacks its shift (archived before it was recorded) or no member has a shift."""
    ms = [m for p in pts for m in p["members"]]
    if not ms or any(m.get("shift_fraction") is None for m in ms):
        return []
    by_seed: dict[int, set] = {}
    for m in ms:
        by_seed.setdefault(int(m["seed"]), set()).add(round(float(m["shift_fraction"]), 6))
    if all(v == {0.0} for v in by_seed.values()):
        return []
    if any(len(v) > 1 for v in by_seed.values()):   # another origin_shift per size: no per-seed list
        return []
    u = {k: next(iter(v)) for k, v in sorted(by_seed.items())}
    pairs = [(a, b, min(abs(u[a] - u[b]), 1.0 - abs(u[a] - u[b]))) for a in u for b in u if a < b]
    near = [(a, b, d) for a, b, d in pairs if d < close]
    words = (f"* {arm}, the members' lattice shifts (fraction of the lattice period along the flow, by run.seed, "
             f"the same at every size): " + ", ".join(f"seed {k} {v:.3f}" for k, v in u.items()))
    if near:
        words += ("; " + ", ".join(f"seeds {a} and {b} lie {d:.3f} of a period apart" for a, b, d in near)
                  + f" (under {close:g}), so their members are close to copies of one microstructure: drawn "
                  "independently, as the interval assumes, but fewer distinct lattices than members")
    return [words + "."]


def far_weak_lines(arm: str, pts: list[dict]) -> list[str]:
    """How many of one arm's breaks more than :data:`FAR` m from the front (wall zone excluded) are weak bonds
    (``bonds.porosity``: beam modulus ``bonds.weak_young``, 0.1 Pa, so they carry next to no load and break
    where the lattice around them stretches to eps_c, not by fracture of loaded ice); nothing when no run of the
    arm broke any there, or when a member lacks the split (archived before it was recorded)."""
    ms = [m for p in pts for m in p["members"]]
    far = [m.get("far_broken") for m in ms]
    weak = [m.get("far_weak_broken") for m in ms]
    if not ms or any(v is None for v in far + weak) or sum(far) == 0:
        return []
    k = sum(v > 0 for v in far)
    return [f"* {arm}, the breaks more than {FAR:.0f} m from the front (wall zone excluded): {sum(far)} bonds in {k} "
            f"of {len(ms)} runs, {sum(weak)} of them weak bonds (bonds.porosity: they carry next to no load, so "
            "they break where the lattice around them stretches, not by fracture of loaded ice)."]


def notch_section(points: dict, doc_dir: Path) -> list[str]:
    """The notch-depth series: per depth the ensembles, where the fractures sit, the pre-fracture peak, and
    Welch differences against depth 0."""
    order = sorted(((p["params"].get("undercut.front_depth", 0.0), p) for p in points.values()), key=lambda t: t[0])
    rows = [(f"notch {depth:g} m", p) for depth, p in order]
    L = prefracture_section(rows, doc_dir, "seed_notch_prefracture", "waterline notch: the settled state")
    L += ["| notch depth (m) | Scale (m) | members (done of planned) | broken (%) mean [95 %] | "
          + " | ".join(f"{a:.0f}-{b:.0f} m: broken per 100 m of front mean [95 %]" for a, b in BANDS) + " |",
          "|---|---|---|---|" + "---|" * len(BANDS)]
    for depth, p in order:
        L.append(f"| {depth:g} | {p['scale']:g} | {members_text(p)} | {fmt_e(ensemble(p, 'broken_percent'))} | "
                 + " | ".join(fmt_e(band_ensemble(p, b), 1) for b in BANDS) + " |")
    L.append("")
    base = order[0][1] if order else None
    if base is not None and base["members"]:
        for lab, p in rows[1:]:
            L += [f"* {lab} against none, {line}." for line in difference_lines(base, p)]
        L.append("")
    if any(p["members"] for _, p in order):
        plot_profiles(rows, doc_dir / "seed_notch_profile.png", "baseline: where the bonds break")
        L += [f"![notch profiles]({doc_dir.name}/seed_notch_profile.png)", ""]
    return L


PRE_HEAD = ["| point | Scale (m) | members (done of planned) | largest surface stress / strength, mean [95 %] | "
            "at (m from the front), mean [95 %] | surface at >= 0.5 x strength (m along the flow), mean [95 %] | "
            "surface at >= 1 x strength (m), mean [95 %] | bonds stretched to eps_c before fracture (the strain "
            "alone), largest member | bonds at eps_c by the breakage rule (eps + w abs(dtheta); frames with "
            "orientations), largest member | runs "
            f"that broke any bond | broken within {EARLY:g} s of the switch (% of the broken, wall zone excluded), "
            "mean (members' range) |", "|---|---|---|---|---|---|---|---|---|---|---|"]


def prefracture_section(rows: list[tuple[str, dict]], doc_dir: Path, stem: str, title: str) -> list[str]:
    """Before fracture, per point (``rows``: [(label, point)], the reference first): the settled state's
    surface stress against the lattice's strength (postprocess.prefracture: the largest along-flow stress at
    the surface above sea level, the extent of the surface at 0.5 and 1 x the strength, the bonds at eps_c),
    how many runs broke any bond, and the share of their breaks within :data:`EARLY` of the switch; Welch
    (and paired) differences of the peak against the reference; the map ``doc_dir/<stem>.png``."""
    L = [*PRE_HEAD]
    for lab, p in rows:
        over = member_values(p, "prefracture_over")
        over_rule = member_values(p, "prefracture_over_rule")
        broke = member_values(p, "broken_percent")
        L.append(f"| {lab} | {p['scale']:g} | {members_text(p)} | {fmt_e(ensemble(p, 'prefracture_peak'), 2)} | "
                 f"{fmt_e(ensemble(p, 'prefracture_peak_at'), 0)} | {fmt_e(ensemble(p, 'prefracture_half_m'), 0)} | "
                 f"{fmt_e(ensemble(p, 'prefracture_full_m'), 0)} | {max(over) if over else '-'} | "
                 f"{max(over_rule) if over_rule else '-'} | "
                 f"{sum(v > 0 for v in broke)} of {len(broke)} | {fmt_range(member_values(p, 'early_share'), 0)} |")
    L.append("")
    if rows and rows[0][1]["members"]:
        ref_lab, ref = rows[0]
        for lab, p in rows[1:]:
            line = welch_with_paired(ref, p, "prefracture_peak", f"{lab} against {ref_lab}, largest surface stress "
                                     "before fracture / strength")
            if line:
                L.append(f"* {line}.")
        L.append("")
    if any(m.get("prefracture_profile") is not None for _, p in rows for m in p["members"]):
        plot_prefracture(rows, doc_dir / f"{stem}.png", title)
        L += [f"![{title}]({doc_dir.name}/{stem}.png)", ""]
    return L


def undercut_label(params: dict) -> str:
    """A submarine undercut point in words: "plume at y = 0 m" or "undercut 40 x 60 m" (front-wide: depth into
    the ice x height above the bed); "no undercut" without either."""
    if params.get("undercut.plume_y"):
        return f"plume at y = {', '.join(f'{y:g}' for y in params['undercut.plume_y'])} m"
    d, h = params.get("undercut.front_depth", 0.0), params.get("undercut.front_height", 0.0)
    return f"undercut {d:g} x {h:g} m" if d > 0 else "no undercut"


def plot_prefracture(rows: list[tuple[str, dict]], path: Path, title: str) -> None:
    """The settled state's largest along-flow surface stress over the strength per 10 m of distance from the
    front: the ensemble mean per point, its members' range shaded, the strength at 1."""
    from postprocess.post import _plt

    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 3.8), constrained_layout=True)
    xmax = 0.0
    for k, (lab, p) in enumerate(rows):
        prof = [m["prefracture_profile"] for m in p["members"] if m.get("prefracture_profile") is not None]
        if not prof:
            continue
        c = prof[0][0]
        ys = np.array([y for x, y in prof if len(x) == len(c)])
        with warnings.catch_warnings():   # a bin empty in every member (no surface there) stays empty
            warnings.simplefilter("ignore", RuntimeWarning)
            mean, lo, hi = np.nanmean(ys, axis=0), np.nanmin(ys, axis=0), np.nanmax(ys, axis=0)
        ax.fill_between(c, lo, hi, step="mid", color=f"C{k}", alpha=0.2, lw=0)
        ax.step(c, mean, where="mid", color=f"C{k}", label=f"{lab} ({len(ys)} members)")
        xmax = max(xmax, float(c[-1]) + 5.0)
    ax.axhline(1.0, color="C3", lw=1.2, ls="--", label="lattice strength along the flow")
    ax.axhline(0.5, color="C3", lw=0.8, ls=":")
    _finish_distance_plot(plt, fig, ax, path, xmax, "initial position",
                          "largest surface sigma_xx / strength\n(10 m bins; members' range shaded)", title)


def scenario_section(points: dict, base: dict | None, label) -> list[str]:
    """Scenarios (undercuts, smoothing) against a reference point with Welch differences."""
    L = [*POINT_HEAD]
    for pid, p in points.items():
        L.append(point_row(pid, p))
    L.append("")
    if base is not None and base["members"]:
        for pid, p in points.items():
            L += [f"* {label(pid, p)}: {line}." for line in difference_lines(base, p)]
        L.append("")
    return L


STRIPS = (("the previous strip, 30 m", "configs/study/seed_strip.toml", []),
          ("the fixed strip, seed's words", "configs/study/fixed_strip.toml", []),
          ("the fixed strip, HiDEM preset", "configs/study/fixed_strip.toml", ["model.preset=hidem_v2"]))


def strip_layout(sizes=(6.0, 5.0, 4.0, 3.5)) -> list[dict]:
    """How each strip's particles sit against its slip sides at each size (glacier_setup.packing.lateral_layout)."""
    from glacier_setup.config import load_config
    from glacier_setup.packing import build_packing, lateral_layout

    out = []
    for name, path, extra in STRIPS:
        for s in sizes:
            cfg = load_config(ROOT / path, [f"particles.diameter={s}", *extra])
            pk = build_packing(cfg)
            out.append(dict(strip=name, scale=s, width=cfg.scene.width, particles=pk.n_particles,
                            lattice=cfg.particles.lattice, **lateral_layout(pk)))
    return out


def strip_lines(layout: list[dict], doc_dir: Path) -> list[str]:
    """The fixed strip's effect per size, and the check of its upstream boundary (docs/study/upstream_check.json)."""
    import json

    L = ["### The strip, per size", "",
         "Each slip side holds y and the rotations about x and z of the particles within one diameter of it "
         "(outside the held upstream band): *constrained*. The previous strip's 30 m held a different number of "
         "rows at each size and its two sides saw different rows; the fixed strip is 8 rows wide at every size "
         "(`scene.width_rows = 8`), its rows placed symmetric to both sides: HCP's outermost rows of the two layer "
         "types lie 1/3 and 2/3 of a row spacing inside each side (the strip's mirror image is the same lattice "
         "one layer up: HCP with rows along the flow has no mirror plane across it), FCC's half a spacing; the "
         "strip tiles across flow.", "",
         "| strip | Scale (m) | lattice | width (m) | particles | rows per layer (A, B) | outermost centres from "
         "y = 0 (m, A, B) | from y = width (m, A, B) | gap sphere surface to side (m, y = 0, y = width) "
         "| constrained (%) |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in layout:
        near = r["near"]
        L.append(f"| {r['strip']} | {r['scale']:g} | {r['lattice'].upper()} | {r['width']:.2f} | {r['particles']} | "
                 f"{r['rows'].get(0, 0)}, {r['rows'].get(1, 0)} | {near[0][0]:.2f}, {near[1][0]:.2f} | "
                 f"{near[0][1]:.2f}, {near[1][1]:.2f} | {r['gap'][0]:.2f}, {r['gap'][1]:.2f} | "
                 f"{100 * r['constrained']:.1f} |")
    L.append("")
    p = doc_dir / "upstream_check.json"
    if p.is_file():
        u = json.loads(p.read_text())
        L += ["The upstream boundary: the fixed strip is 400 m long (its held band and wall zone 320-400 m behind "
              "the front, beyond the seed's 100 m). Check runs (" + u["note"] + "):", "",
              "| run | Scale (m) | members | rows | length (m) | particles | broken bonds | in the wall zone | more "
              "than 150 m from the front | furthest broken bond from the front (m) |",
              "|---|---|---|---|---|---|---|---|---|---|"]
        for r in u["runs"]:
            L.append(f"| {r['what']} | {r['scale']:g} | 1 | {r['rows']} | {r['length']:g} | {r['particles']} | {r['broken']} | "
                     f"{'-' if r['wall_zone'] is None else r['wall_zone']} | {r['beyond_150m']} | {fmt(r['furthest'], 0)} |")
        L += ["", "With 4 rows the held band broke nothing. With 2 rows (every row a constrained slip-side row) every "
                  "upstream end of the 400 m strip broke bonds 4.8 s after fracture was switched on (held: in the "
                  "wall zone; free or pinned: 110-130 m from the end); the 800 m strip broke none beyond 61 m, and a "
                  "sticky bed ramp changed nothing. Single runs: each size's ensembles count the wall zone's breaks "
                  "(part 1's table), the check at the study's sizes.", ""]
    return L


def section(data: dict, runs: Path, doc_dir: Path, costed: list | None = None,
            layout: list | None = None) -> list[str]:
    """The markdown of the seed block (figures to ``doc_dir``); ``costed``: the compute plan (computed when
    None, :func:`yade_scripts.studies.plan.plan`); ``layout``: the strips per size (:func:`strip_layout` when
    None; [] leaves the table out)."""
    doc_dir.mkdir(parents=True, exist_ok=True)
    costed = cplan.plan() if costed is None else costed
    layout = strip_layout() if layout is None else layout
    cost_of = {pc.part.key: pc for pc in costed}

    def missing(k: int) -> list[str]:
        """Part k's "missing" / "incomplete" line (and a blank line), or nothing when it is complete."""
        part = cplan.PARTS[k]
        pts = [data.get(s, {}) for s in part.sweeps]
        line = missing_line(part, pts, cost_of.get(part.key), part_cost_ratio(pts, data))
        return [line, ""] if line else []

    for pc in costed:   # each point's estimated cost, for the measured-against-estimate words
        for pt in pc.points:
            if pt.point in data.get(pt.sweep, {}):
                data[pt.sweep][pt.point]["est_us"] = pt.us
    n_done = sum(_done(pts)[0] for pts in data.values())
    n_planned = sum(_done(pts)[1] for pts in data.values())
    L = [MARK_BEGIN, "## The seed's two findings, tested in ensembles", "",
         f"Generated by `make study-seed` (`python -m yade_scripts.studies --part seed`) on "
         f"{datetime.now(timezone.utc).date()} from the runs in `{_shown(runs)}`: {n_done} of {n_planned} planned runs "
         "completed.", "",
         "The seed finds (i) more broken bonds as the particles shrink, 0.7 % of its domain's bonds at HiDEM Scale "
         f"4 m and 2.3 % at 1.75 m (broken % ~ Scale^{SEED_EXPONENT:.2f}), and (ii) more fracturing with melt "
         "undercutting, wider fractures starting more than 100 m upstream of the front. Each is tested so that "
         "the result can decide: every point is an ensemble of runs whose seed draws the lattice origin shift "
         "(`particles.origin_shift`: a fraction of the lattice period along the flow) and, with porosity, the "
         "weak-bond pattern, each member settling on its own; the strip does not change with size "
         "(`configs/study/fixed_strip.toml`: 8 lattice rows symmetric to both slip sides, 400 m long); HiDEM "
         "v2.1.1's model is one key (`model.preset = \"hidem_v2\"`); the undercut experiments stand on a baseline "
         "that is not pre-broken (`configs/study/baseline.toml`). Every table gives each point's members, mean "
         "and 95 % interval (Student); fits of broken % ~ Scale^b run through the ensemble means weighted by "
         "their standard errors (the interval is the wider of the ensembles' own, Satterthwaite degrees of "
         "freedom, and the residual one, k - 2 degrees of freedom); differences are Welch intervals and, where "
         "the two points' members share their seeds (the same run.seed: the same lattice shift and weak-bond "
         "pattern), also the paired Student interval of the differences; how often a run breaks any bond is "
         "compared by Fisher's exact odds-ratio interval and, where every run of both sides broke bonds, the "
         "broken share also as the ratio of the geometric means (Welch on the logs); every verdict below is read "
         "from an interval. The previous block, one run per point on a 30 m strip with the notch, is in git "
         "history (commit 0cc67fa).", ""]
    # ------------------------------------------------------------ compute plan
    L += ["### Compute plan", "",
          f"Core-hours per part from each sweep's runs: particles from the configuration, steps from the time-step "
          f"plan (`glacier_setup.timeplan.plan`), cost per particle-step from the step benchmark "
          f"(`glacier_setup.costs.estimate`, the estimate `hidem check` prints, compiled engines; the runs done "
          f"measured {measured_cost_words(data)}), one thread per run. The machine: {cplan.MACHINE_CORES} "
          f"cores, working sessions of about {cplan.SESSION_HOURS:g} h; a completed run is kept across sessions "
          f"in the member archive (`docs/study/{ARCHIVE_NAME}`), an interrupted one resumes from its checkpoint "
          "(every 300 s of wall time) where its folder is. The parts are ordered so that each finished part "
          "answers its question on its own.", ""]
    L += [f"* Part {pc.part.key}: {pc.part.question}" for pc in costed] + [""]
    L += cplan.table(costed) + [""]
    if layout:
        L += strip_lines(layout, doc_dir)
    # ------------------------------------------------------------ part 1 and 1b: sizes
    L += ["### Part 1: broken bonds against particle size, both arms", "",
          "The present size trend's scene (the waterline notch, 30 m deep, 15 m high) on the fixed strip, "
          "HiDEM Scale 6, 5, 4, 3.5 m, in the seed's words (HCP, eps + 0.05 |dtheta| >= 3e-4, fast settling, "
          "porosity 0) and with HiDEM v2.1.1's model (`model.preset = \"hidem_v2\"`). *Wall zone*: the held "
          f"upstream band and the {WALL:.0f} m of free ice downstream of it (320-400 m from the front); the fixed "
          "strip's upstream boundary should break none there at every size.", ""]
    L += missing(0)
    part1 = ("ens_sizes_seed", "ens_sizes_hidem", "ens_sizes_fine")
    lines, fits = size_section(data, part1, doc_dir, "seed_size")
    L += lines + [EDGE_REPRODUCTION, "", DASHPOT_CHECK, ""]
    L += ["### Part 1b: HiDEM's bending weight held at one size", "",
          "HiDEM v2.1.1's rule weighs the rotation by 0.05 m / L (L = 1.1225 Scale): "
          + ", ".join(f"{0.05 / (s * 2 ** (1 / 6)):.4f} rad^-1 at Scale {s:g} m" for s in (6.0, 5.0, 4.0, 3.5, 1.75))
          + ". The control keeps HiDEM's model and holds the weight at its Scale 4 m value (0.0111 rad^-1) at every "
          "size: the difference of the two exponents is the part of HiDEM's size trend that its 1/L weight makes.", ""]
    L += missing(1)
    lines, fits_w = size_section(data, ("ens_sizes_hidem_weight4",), doc_dir, "seed_weight")
    L += lines
    f_h = fits.get("HiDEM v2.1.1 (preset)")
    f_w = next(iter(fits_w.values()), None)
    if f_h is not None and f_w is not None:
        d = exponent_difference(f_w, f_h)
        from postprocess.stats import relation

        r = relation(d, 0.0)
        L += [f"* Exponent with the 1/L weight minus with the weight fixed: {d.text(2)} (95 %, {d.dof:.1f} dof): "
              + ("the 1/L weight makes the trend steeper" if r == "below" else
                 "the 1/L weight makes the trend shallower" if r == "above" else
                 "the two exponents do not differ at 95 %: the 1/L weight's share is not resolved") + ".", ""]
    # ------------------------------------------------------------ part 2: baseline and notch depths
    L += ["### Part 2: the baseline and the waterline notch as a series of depths", "",
          "The baseline (`configs/study/baseline.toml`): 250 m of ice in 200 m of water (25.7 m above flotation, "
          "a 50 m dry cliff), the seed's grooves (5 m deep, 12 m wide, every 40 m), the fixed strip, Scale 5 m; "
          "the notch 0, 10, 20, 30 m deep and 15 m high across sea level. The ice above the notch is 45 m thick: "
          "its root stress 3 rho g L^2 / h is 0.06, 0.24, 0.55 MPa at 10, 20, 30 m against HCP's 0.30 MPa "
          "(glacier_setup.theory.overhang_root_stress), so the series crosses the lattice's strength between 20 "
          "and 30 m. *Before fracture*: the largest along-flow stress at the ice surface over the lattice's "
          "tensile strength (`python -m postprocess.prefracture`, the settled frame).", ""]
    L += baseline_check_lines(doc_dir)
    L += missing(2)
    notch = data.get("ens_baseline_notch", {})
    L += notch_section(notch, doc_dir)
    # ------------------------------------------------------------ part 2b: undercuts
    L += ["### Part 2b: submarine undercuts on the baseline", "",
          "A front-wide undercut at the bed (wedge 40 m deep, 60 m high), a strong one (80 m x 120 m), and a plume "
          "(30 m wide, 80 m x 120 m) centred on the side y = 0, against the baseline (the notch series' depth 0), "
          "Scale 5 m.", ""]
    L += missing(3)
    base0 = next((p for p in notch.values() if p["params"].get("undercut.front_depth", 0.0) == 0.0), None)
    under = data.get("ens_baseline_undercuts", {})
    L += ["*Before fracture and at the switch*: each member's settled state, as in part 2, against the baseline, "
          f"and the share of its breaks within {EARLY:g} s of the switch to fracture (the lattice's P wave, "
          "sqrt(E / rho) = 1.04 km/s, crosses ~100 m in that time: a share near 100 % is a burst of bonds the "
          "settled state had already overloaded, not fracture that spreads as the load redistributes). The bed "
          "holds no along-flow force at rest (its drag is viscous, the contacts frictionless), and neither does "
          "the held upstream band: buoyancy as a body force is the water's pressure on the whole submerged "
          "surface, so nothing outside the ice pushes along the flow and the front's imbalance is carried inside "
          "the ice (measured on the settled baseline, Scale 5 m: 12.7 kN per m of width on the held band, 4.5e-5 "
          "of 1/2 rho_i g H^2); a single exploratory settling pair of the strong undercut at "
          "Scale 6 m (2 rows, `contact.friction_angle` 0 and 30 degrees) gave a peak of 1.05 and 0.98 x the "
          "strength, every 10 m bin within 7 %: its far-field tension does not hinge on the frictionless bed.", ""]
    L += prefracture_section(([("baseline", base0)] if base0 is not None else [])
                             + [(undercut_label(p["params"]), p) for p in under.values()],
                             doc_dir, "seed_undercut_prefracture", "submarine undercuts: the settled state")
    L += ["*After fracture*:", ""]
    L += scenario_section(under, base0,
                          lambda pid, p: f"{undercut_label(p['params'])} against the baseline")
    # ------------------------------------------------------------ part 3
    L += ["### Part 3: the finer sizes", "",
          "HiDEM Scale 3 and 2.5 m on the fixed strip, both arms; their points join part 1's table and fits above "
          "once they exist.", ""]
    L += missing(4)
    L += ["### Part 3b: the smoothed surface", "",
          "The baseline with the 30 m notch, grooved against median-filtered 51 x 51 (the seed's Fig. S4), at "
          "Scale 2.5 m.", ""]
    L += missing(5)
    sm = data.get("ens_smoothed", {})
    ctrl = next((p for p in sm.values() if p["params"].get("smoothing.surface_kernel", 0) == 0), None)
    L += scenario_section({k: v for k, v in sm.items() if v is not ctrl}, ctrl,
                          lambda pid, p: "the smoothed surface against the grooved one")
    # ------------------------------------------------------------ cost of the runs done
    every = [m for pts in data.values() for p in pts.values() for m in p["members"]]
    L += ["### Cost of the runs done", ""]
    if every:
        L += ["| sweep | point | Scale (m) | members | particles | steps | wall time per run (s), mean | "
              "us per particle-step, mean |", "|---|---|---|---|---|---|---|---|"]
        for name, pts in data.items():
            for pid, p in pts.items():
                ms = p["members"]
                if ms:
                    L.append(f"| {name} | `{pid}` | {p['scale']:g} | {len(ms)} | {int(np.mean([m['n_particles'] for m in ms]))} "
                             f"| {int(np.mean([m['n_steps'] for m in ms]))} | {np.mean([m['wall_time_s'] for m in ms]):.0f} "
                             f"| {np.mean([m['us_per_particle_step'] for m in ms]):.2f} |")
        L += ["", f"All {len(every)} runs: {sum(m['wall_time_s'] for m in every) / 3600:.1f} core-hours of time "
                  "stepping.", ""]
        L += provenance_lines(data)
    else:
        L += ["No run of the plan has been made yet.", ""]
    L += [MARK_END, ""]
    return L


def cost_ratios(points: list[dict]) -> list[float]:
    """Each member's measured cost per particle-step over its point's estimate (``est_us``)."""
    return [m["us_per_particle_step"] / p["est_us"] for p in points
            for m in p["members"] if p.get("est_us") and m.get("us_per_particle_step")]


def part_cost_ratio(part_points: list[dict], data: dict) -> tuple[float, str] | None:
    """(median measured / estimated cost, whose runs): the part's own runs where it has any, else all runs
    done; None when no run measured one."""
    own = cost_ratios([p for pts in part_points for p in pts.values()])
    if own:
        return float(np.median(own)), f"its {len(own)} run{'' if len(own) == 1 else 's'} done"
    every = cost_ratios([p for pts in data.values() for p in pts.values()])
    return (float(np.median(every)), f"all {len(every)} runs done") if every else None


def measured_cost_words(data: dict) -> str:
    """The runs done's cost per particle-step against the estimate of their points, as words."""
    ratios = cost_ratios([p for pts in data.values() for p in pts.values()])
    us = [m["us_per_particle_step"] for pts in data.values() for p in pts.values() for m in p["members"]
          if m.get("us_per_particle_step")]
    if not us:
        return "nothing yet"
    span = f"{min(us):.2f}" if f"{min(us):.2f}" == f"{max(us):.2f}" else f"{min(us):.2f}-{max(us):.2f}"
    out = f"{span} us per particle-step over {len(us)} runs"
    if ratios:
        out += f", {np.median(ratios):.2f} x the estimate (median)"
    return out


def short_commit(text: str) -> str:
    """"4ca9311" of "4ca9311f... (local changes)", keeping the words after the hash."""
    h, _, rest = str(text).partition(" ")
    return h[:7] + (f" {rest}" if rest else "")


def provenance_lines(data: dict) -> list[str]:
    """Where the members come from: run folders on this machine or the member archive, the commits they ran
    at, and archived runs left out because their point's configuration has changed since."""
    every = [m for pts in data.values() for p in pts.values() for m in p["members"]]
    stale = sum(p.get("stale", 0) for pts in data.values() for p in pts.values())
    stale_rev = sum(p.get("stale_revision", 0) for pts in data.values() for p in pts.values())
    carried = sum(m.get("record", {}).get("model_revision", 1) != revision.MODEL_REVISION for m in every)
    n_arch = sum(bool(m.get("archived")) for m in every)
    commits = sorted({short_commit(m["record"].get("git_commit", "unknown")) for m in every if "record" in m})
    out = [f"Members read from run folders on this machine: {len(every) - n_arch}; from the member archive "
           f"(`docs/study/{ARCHIVE_NAME}`, runs of earlier sessions whose folders are gone): {n_arch}; "
           f"commits they ran at: {', '.join(commits) or '-'}."]
    if stale:
        out[0] += (f" {stale} archived or present runs were left out: their point's configuration has changed "
                   "since they ran (they run again).")
    if stale_rev:
        from collections import Counter

        reasons = Counter(r for pts in data.values() for p in pts.values() for r in p.get("stale_reasons", []))
        out[0] += (f" {stale_rev} archived or present runs were left out because the model's stepping has changed "
                   "for them (they run again): " + "; ".join(f"{n} {why}" for why, n in sorted(reasons.items())) + ".")
    if carried:
        leaves = "; ".join(f"revision {r} leaves {lv}" for r, (_, lv, _) in revision.UNAFFECTED.items())
        out[0] += (f" {carried} members ran at an older model revision that the later fixes cannot have changed "
                   f"({leaves}).")
    return out + [""]


def baseline_check_lines(doc_dir: Path) -> list[str]:
    """The baseline's pre-fracture check at Scale 6 m (docs/study/baseline_prefracture_scale6.json), if present."""
    import json

    p = doc_dir / "baseline_prefracture_scale6.json"
    if not p.is_file():
        return []
    r = json.loads(p.read_text())
    z = r["zones"]
    return [f"Check of the baseline at Scale 6 m (one settling run, `{r['run']}`; a y-uniform strip's settled state "
            "does not depend on its number of rows): the largest along-flow stress at the surface is "
            f"{r['peak_stress'] / 1e6:.3f} MPa = {r['peak_ratio']:.2f} x the lattice's strength "
            f"({r['strength'] / 1e6:.2f} MPa, {r['lattice'].upper()}) at {r['peak_distance']:.0f} m from the front; "
            f"the surface at or above 0.5 x the strength: {z['0.5']['extent_m']:.0f} m; "
            f"{r['bonds_at_or_above_eps_c']} bonds at or above eps_c (the largest strain "
            f"{r['largest_strain_ratio']:.2f} eps_c, {r['largest_strain_distance']:.0f} m from the front, in the held "
            "band). Not pre-broken, and loaded only to a fifth of the strength: an unstressed elastic lattice on a "
            "grounded front without an overhang carries little more than the Poisson spreading of its dry cliff "
            "(single exploratory settling runs at Scale 10 m, not ensembles: a frictional bed of 30 degrees moved the "
            "peak from 0.17 to 0.19 x, a front afloat in 230 m of water gave 0.05 x), so this baseline alone will "
            "break nothing, and the notch series shows from which depth its overhang does.", "",
            f"![baseline before fracture]({doc_dir.name}/baseline_prefracture_scale6.png)", ""]


def replace_block(doc_text: str, block: str) -> str:
    """``doc_text`` with the seed block replaced by ``block`` (inserted before the first '## ' heading after
    the title when the document has none yet)."""
    if MARK_BEGIN in doc_text and MARK_END in doc_text:
        a = doc_text.index(MARK_BEGIN)
        b = doc_text.index(MARK_END) + len(MARK_END)
        return doc_text[:a] + block.rstrip("\n") + doc_text[b:]
    lines = doc_text.splitlines()
    for k, line in enumerate(lines):
        if k > 0 and line.startswith("## "):
            return "\n".join(lines[:k] + block.rstrip("\n").splitlines() + [""] + lines[k:]) + "\n"
    return doc_text.rstrip("\n") + "\n\n" + block


def archive_path(doc: Path) -> Path:
    """The member archive of the report ``doc``: next to its charts (docs/study/seed_members.json)."""
    return doc.parent / "study" / ARCHIVE_NAME


def write(doc: Path, runs: Path) -> None:
    """Write (or replace) the seed block of ``doc`` from the runs under ``runs`` and the member archive next to
    it, and add every completed run under ``runs`` to that archive (an archived record of a configuration no
    point has any more is kept, and reported, not deleted)."""
    path = archive_path(doc)
    held = load_archive(path)
    data = collect(runs, held)
    for pts in data.values():
        for p in pts.values():
            for m in p["members"]:
                held[m["key"]] = m["record"]
    if held:
        save_archive(path, held)
    block = "\n".join(section(data, runs, doc.parent / "study")) + "\n"
    text = doc.read_text() if doc.exists() else "# The Bowdoin study, run here\n\n"
    doc.write_text(replace_block(text, block))


__all__ = ["run_experiments", "describe", "collect", "load_archive", "save_archive", "to_record", "from_record",
           "config_digest", "section", "write", "replace_block", "size_fit",
           "trend_words", "seed_words", "difference_words", "exponent_difference", "SEED_EXPONENT"]
