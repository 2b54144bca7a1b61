"""Output: the kinetic-energy series and the frames, sampled by simulated time.

PyRunner ``output``, which plans its own next call from the simulated time
(it fires at the step where something falls due; see ``base.schedule_in``):

* a **series** sample (``sim.series``, :class:`~yade_scripts.model.records.Series`:
  time, step, kinetic energy sum 1/2 m v^2 of seed eq. S3, broken bonds,
  largest speed) at least every ``run.series_interval`` s (default
  ``run.output_interval`` / 10);
* a **frame** at the nominal times k x ``run.output_interval`` (the first step
  within half a step of it): positions, velocities, orientations (unit
  quaternions w, x, y, z: the rotation since bonding, which the breakage
  rule's 0.05 |theta_i - theta_j| reads), bond strains and broken flags.
  Before it the term emits ``before_frame``: the breakage term reconciles
  its ledger with YADE's bonds and the health term checks the
  state. With ``output.frames = false`` only the first and the last frame are
  written.

Frames go to the scene's *sink* (``sim.sink``: the run folder's writer, see
:class:`postprocess.runfolder.RunWriter`); without one (a plain YADE session,
a validation experiment) the series is kept in memory and frames are skipped.
The last frame of a run is written by :meth:`Output.finish` after the last
step (no engine sees the state after the final step). The term re-plans when
the step changes (event ``step_changed``).
"""
from __future__ import annotations

import numpy as np

from glacier_setup import physics as ph

from ..records import Series
from .base import EngineInfo, Term, py_runner, schedule_in, steps_until


class Output(Term):
    name = "output"
    labels = ("output",)

    def __init__(self, sim):
        super().__init__(sim)
        self.series = sim.series = Series(sim)
        self.frame_index = 0
        self.last_frame_step = -1
        self.status = "running"

    def build(self) -> None:
        self.engine = py_runner(self.sim.w, "output", 1)

    def relink(self, by_label: dict) -> None:
        self.engine = by_label["output"]

    def subscribe(self, events) -> None:
        events.on("step_changed", lambda dt: self.replan_soon())

    def engines_for(self, group: str, slot: str) -> list:
        return [self.engine] if (group, slot) == ("monitors", "output") else []

    def info_for(self, group: str, slot: str) -> list[EngineInfo]:
        if (group, slot) != ("monitors", "output"):
            return []
        r = self.cfg.run
        frames = f"frames every {r.output_interval} s" if self.cfg.output.frames else "first and last frame only"
        return [EngineInfo("output", "PyRunner", 0,
                           f"kinetic energy and broken bonds every {self.cfg.series_interval:g} s; {frames}", group)]

    # ---- schedule
    def next_frame_time(self) -> float:
        """Nominal time of the next regular frame (frame k at k output_interval)."""
        return self.frame_index * self.cfg.run.output_interval

    def _series_due_time(self) -> float:
        """A sample is due at the first step whose time t has t + dt > last sample + series_interval."""
        si = self.cfg.series_interval
        return self.series.last_time + si + 1e-12 * si - self.sim.dt

    def _frames_on(self) -> bool:
        return self.sim.sink is not None and self.cfg.output.frames

    def run(self) -> None:
        sim = self.sim
        sampled = False
        if sim.time > self._series_due_time():
            self.series.sample()
            sampled = True
        if self._frames_on() and sim.time >= self.next_frame_time() - 0.5 * sim.dt:
            self.frame(sampled)
        self.plan()

    def plan(self) -> None:
        """Fire next at the step where a sample or frame falls due (see base.schedule_in)."""
        sim = self.sim
        k = steps_until(sim.time, sim.dt, self._series_due_time())
        if self._frames_on():
            k = min(k, steps_until(sim.time, sim.dt, self.next_frame_time() - 0.5 * sim.dt))
        schedule_in(self.engine, k, sim.iter)

    def replan_soon(self) -> None:
        """Check again at the next step (the step or the sink changed)."""
        self.engine.iterPeriod = 1

    def frame(self, sampled: bool = False, kind: str = "regular") -> None:
        """Bring the bookkeeping up to date and check the state (``before_frame``), sample (unless done at this
        step) and write a frame of the current state."""
        sim = self.sim
        sim.events.emit("before_frame")
        if not sampled:
            self.series.sample_now()
        self.write(self.arrays(), sim.time, kind)

    def arrays(self) -> dict:
        sim = self.sim
        s = sim.state.get()
        return dict(position=s.pos.copy(), velocity=s.vel.copy(), orientation=s.ori.copy(),
                    bond_strain=sim.bond_strain(), bond_broken=sim.bonds.broken.copy())

    def write(self, arrays: dict, t: float, kind: str = "regular") -> None:
        sink = self.sim.sink
        sink.write_frame(self.frame_index, t, arrays, kind)
        self.frame_index += 1
        self.last_frame_step = self.sim.iter
        sink.publish(self.series.arrays(), self.sim.bonds.records(), self.status)

    def finish(self) -> None:
        """After the last step: a series sample and a frame of the final state (unless this step has them)."""
        sim = self.sim
        self.series.sample_now()
        if sim.sink is not None and self.last_frame_step != sim.iter:
            self.frame(sampled=True)

    def write_last_good(self) -> None:
        """After a failure: the last healthy state (``sim.last_good``) as the last frame (kind "last_good")."""
        good = self.sim.last_good
        if good is None or self.sim.sink is None:
            return
        t, pos, vel, broken = good
        pk = self.sim.pk
        arrays = dict(position=pos, velocity=vel, bond_strain=ph.bond_strain(pos, pk.bonds, pk.length0, self.sim.box),
                      bond_broken=broken)
        self.write(arrays, t, "last_good")

    def series_arrays(self) -> dict:
        return self.series.arrays()

    # ---- checkpoints
    def state_dict(self) -> dict:
        out = self.series.state_dict()
        out.update(frame_index=np.array(self.frame_index), last_frame_step=np.array(self.last_frame_step))
        return out

    def load_state_dict(self, state: dict) -> None:
        self.series.load_state_dict(state)
        self.frame_index = int(state["frame_index"])
        self.last_frame_step = int(state["last_frame_step"])


TERM = Output
