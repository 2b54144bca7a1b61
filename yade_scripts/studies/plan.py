"""The seed study's compute plan: core-hours per part, from each sweep's runs (no YADE is imported).

Each part of the study is a set of sweep files (configs/sweeps/ens_*.toml) that answers one question on
its own once it has finished; the parts are ordered so. For every point of every sweep, one member's
configuration is built into particles (glacier_setup.packing.build_packing; members differ only by their
seed, whose lattice origin shift changes the count by at most a column), its steps come from the time-step
plan (glacier_setup.timeplan.plan: settling to fracture.after_time at its step, then the fracture phase)
and its wall time from the measured cost per particle-step (glacier_setup.costs.estimate, the estimate
``hidem check`` prints: data/step_cost.csv, default physics, one thread). Core-hours per part follow
as sum over points of members x particles x steps x cost (the cost measured with the compiled engines,
the default).

The machine: MACHINE_CORES cores, working sessions of SESSION_HOURS hours. A completed run outlasts its
session in the report's member archive (docs/study/seed_members.json, seed_sizes.load_archive), so a part
longer than a session grows over several; an interrupted run resumes from its checkpoint (every
run.checkpoint_interval s of wall time, ``hidem sweep`` resumes it) on the machine that holds its folder.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SWEEP_DIR = ROOT / "configs" / "sweeps"
MACHINE_CORES = 2
SESSION_HOURS = 3.0
#: a point whose one run costs more than this (hours) may stand with 3 members instead of 5
COSTLY_RUN_HOURS = 1.0


@dataclass(frozen=True)
class Part:
    """One part of the plan: ``key`` ("1", "2b", ...), ``title``, its ``sweeps`` (file stems), the
    ``question`` it answers, and ``when`` (what it waits for, "" when it can run now)."""

    key: str
    title: str
    sweeps: tuple
    question: str
    when: str = ""


PARTS = (
    Part("1", "the present size trend on the fixed strip, both arms", ("ens_sizes_seed", "ens_sizes_hidem"),
         "does fracture rise as the particles shrink (HiDEM Scale 6, 5, 4, 3.5 m), in the seed's words and in "
         "HiDEM's model, with intervals?"),
    Part("1b", "HiDEM's 1/L bending weight held at its Scale 4 m value", ("ens_sizes_hidem_weight4",),
         "how much of HiDEM's size trend is its bending weight 0.05 m / L rather than the size?"),
    Part("2", "the baseline and the waterline notch 0, 10, 20, 30 m deep at Scale 5 m", ("ens_baseline_notch",),
         "does a notch raise fracturing on a scene that is not pre-broken, from which depth, and where?"),
    Part("2b", "the submarine undercuts on the baseline at Scale 5 m", ("ens_baseline_undercuts",),
         "do undercuts below the waterline raise fracturing when the ice is grounded above flotation?"),
    Part("3", "the finer sizes, HiDEM Scale 3 and 2.5 m, both arms", ("ens_sizes_fine",),
         "does the size trend of part 1 continue towards the seed's 1.75 m?",
         when="part 1 (it extends part 1's trend)"),
    Part("3b", "the smoothed surface (51 x 51 median filter) at Scale 2.5 m", ("ens_smoothed",),
         "do the fractures follow the grooves (the seed's Fig. S4)?",
         when="part 3's finest size"),
)


@dataclass
class PointCost:
    """One sweep point: its ``point`` id, ``scale`` (m), ``arm``, ``members``, ``particles``, ``steps``,
    ``us`` (per particle-step), ``hours`` (one member), ``memory_gb`` (one member)."""

    sweep: str
    point: str
    scale: float
    arm: str
    members: int
    particles: int
    steps: float
    us: float
    hours: float
    memory_gb: float


@dataclass
class PartCost:
    part: Part
    points: list = field(default_factory=list)

    @property
    def runs(self) -> int:
        return sum(p.members for p in self.points)

    @property
    def core_hours(self) -> float:
        return sum(p.members * p.hours for p in self.points)

    @property
    def longest_run_hours(self) -> float:
        return max((p.hours for p in self.points), default=0.0)

    def wall_hours(self) -> float:
        """Hours of the machine's wall time: the runs spread over its cores, never shorter than the longest."""
        return max(self.core_hours / MACHINE_CORES, self.longest_run_hours)

    def sessions(self) -> int:
        return int(math.ceil(self.wall_hours() / SESSION_HOURS - 1e-9))

    def left(self, done: dict) -> "PartCost":
        """The part's runs still to make, with ``done`` {(sweep, point id): members completed} (a point not in
        it has none)."""
        pts = [PointCost(**{**p.__dict__, "members": max(0, p.members - done.get((p.sweep, p.point), 0))})
               for p in self.points]
        return PartCost(self.part, [p for p in pts if p.members])

    def scaled(self, ratio: float) -> "PartCost":
        """The same runs with every run's hours times ``ratio`` (a measured cost over the estimate)."""
        return PartCost(self.part, [PointCost(**{**p.__dict__, "hours": p.hours * ratio, "us": p.us * ratio})
                                    for p in self.points])

    @property
    def minimum_core_hours(self) -> float:
        """With 3 members at the points whose one run costs more than COSTLY_RUN_HOURS (the study's floor)."""
        return sum((min(p.members, 3) if p.hours > COSTLY_RUN_HOURS else p.members) * p.hours for p in self.points)


def arm_of(cfg) -> str:
    """"seed's words", "HiDEM v2.1.1 (preset)" or the preset with a fixed bending weight."""
    if cfg.model.preset == "hidem_v2":
        if cfg.fracture.rule == "seed":
            return f"HiDEM preset, weight {cfg.fracture.bending_weight:g} rad^-1 at every size"
        return "HiDEM v2.1.1 (preset)"
    return "seed's words"


def point_id(run_id: str) -> str:
    """A sweep run id without its replicate suffix ``_rK``."""
    head, _, tail = run_id.rpartition("_r")
    return head if head and tail.isdigit() else run_id


def sweep_costs(name: str, sweep_dir: Path = SWEEP_DIR) -> list[PointCost]:
    """The cost of every point of one sweep (one member built per point)."""
    from glacier_setup import costs, timeplan
    from glacier_setup.config import load_config
    from glacier_setup.packing import build_packing

    from ..app.sweep import expand, load_sweep

    sw = load_sweep(sweep_dir / f"{name}.toml")
    groups: dict[str, list[dict]] = {}
    for p in expand(sw):
        groups.setdefault(point_id(p["run_id"]), []).append(p)
    out = []
    for pid, members in groups.items():
        cfg = load_config(sw["base"], [], extra=members[0]["overrides"])
        pk = build_packing(cfg)
        tp = timeplan.plan(cfg, pk)
        e = costs.estimate(cfg, pk.n_particles, tp)
        us = e.us_per_particle_step if e else math.nan
        hours = e.wall_s / 3600.0 if e else math.nan
        mem = e.memory_bytes / 2 ** 30 if e else math.nan
        out.append(PointCost(name, pid, cfg.hidem_scale, arm_of(cfg), len(members), pk.n_particles, tp.total_steps,
                             us, hours, mem))
    return out


def plan(parts=PARTS, sweep_dir: Path = SWEEP_DIR) -> list[PartCost]:
    """Every part's points with their costs, in the plan's order."""
    return [PartCost(p, [c for s in p.sweeps for c in sweep_costs(s, sweep_dir)]) for p in parts]


def fmt_h(h: float) -> str:
    return "-" if not math.isfinite(h) else f"{h:.1f}" if h < 100 else f"{h:.0f}"


def table(costed: list[PartCost]) -> list[str]:
    """Markdown: the parts (core-hours; sessions on this machine), then every point."""
    L = ["| part | what | runs | core-hours | longest run (h) | sessions of 3 h on 2 cores "
         "| with 3 members where a run > 1 h: core-hours | waits for |",
         "|---|---|---|---|---|---|---|---|"]
    total = total_min = 0.0
    for pc in costed:
        total += pc.core_hours
        total_min += pc.minimum_core_hours
        L.append(f"| {pc.part.key} | {pc.part.title} | {pc.runs} | {fmt_h(pc.core_hours)} | "
                 f"{fmt_h(pc.longest_run_hours)} | {pc.sessions()} | {fmt_h(pc.minimum_core_hours)} | "
                 f"{pc.part.when or 'nothing'} |")
    L.append(f"| all | | {sum(pc.runs for pc in costed)} | {fmt_h(total)} | | "
             f"{sum(pc.sessions() for pc in costed)} | {fmt_h(total_min)} | |")
    L += ["", "| part | sweep | point | Scale (m) | arm | members | particles | steps | us per particle-step "
              "| one run (h) | memory per run (GB) |",
          "|---|---|---|---|---|---|---|---|---|---|---|"]
    for pc in costed:
        for p in pc.points:
            L.append(f"| {pc.part.key} | `{p.sweep}` | `{p.point}` | {p.scale:g} | {p.arm} | {p.members} | "
                     f"{p.particles} | {p.steps:.4g} | {p.us:.2f} | {p.hours:.2f} | {p.memory_gb:.2f} |")
    return L


def main(argv=None) -> int:
    print("\n".join(table(plan())))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
