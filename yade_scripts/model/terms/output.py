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
  written. A run continued from a checkpoint keeps that schedule; where it no
  longer fits (a branch with another ``run.output_interval``, or an extension
  of a run that ended between two nominal times) the frames go on at the
  multiples of the interval after the checkpoint's time.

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
        # the schedule's origin: frame k is due at anchor_time + (k - anchor_index) x output_interval
        self.anchor_time, self.anchor_index = 0.0, 0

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
        """Nominal time of the next regular frame (s): frame k at anchor_time + (k - anchor_index) x
        output_interval, i.e. k x output_interval unless :meth:`reanchor` moved the origin."""
        return self.anchor_time + (self.frame_index - self.anchor_index) * self.cfg.run.output_interval

    def reanchor(self, interval_before: float | None) -> bool:
        """After a checkpoint is loaded: keep the frame schedule if it fits this configuration, else go on at the
        multiples of run.output_interval after the current time. It fits when the interval is the one the
        checkpoint ran with (``interval_before``, s; None for checkpoints that do not say) and the next frame is
        due within one interval of now (neither already past nor skipped). Returns whether it moved."""
        sim, dt_out = self.sim, self.cfg.run.output_interval
        if self.frame_index == 0:
            return False
        nxt, half = self.next_frame_time(), 0.5 * sim.dt
        same = interval_before is None or interval_before == dt_out
        if same and sim.time - half <= nxt <= sim.time + dt_out + half:
            return False
        self.anchor_index = self.frame_index
        self.anchor_time = (np.floor((sim.time + half) / dt_out) + 1.0) * dt_out
        return True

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
        out.update(frame_index=np.array(self.frame_index), last_frame_step=np.array(self.last_frame_step),
                   frame_interval=np.array(self.cfg.run.output_interval), anchor_time=np.array(self.anchor_time),
                   anchor_index=np.array(self.anchor_index))
        return out

    def load_state_dict(self, state: dict) -> None:
        self.series.load_state_dict(state)
        self.frame_index = int(state["frame_index"])
        self.last_frame_step = int(state["last_frame_step"])
        self.anchor_time = float(state.get("anchor_time", 0.0))
        self.anchor_index = int(state.get("anchor_index", 0))
        before = float(state["frame_interval"]) if "frame_interval" in state else None
        if self.reanchor(before):
            why = ("the checkpoint's frames had another interval" if before not in (None, self.cfg.run.output_interval)
                   else "the checkpoint's next frame was not within one interval of its time")
            self.sim.log(f"frames: after t = {self.sim.time:.4g} s every {self.cfg.run.output_interval:g} s, from "
                         f"t = {self.anchor_time:.6g} s ({why})")


TERM = Output
