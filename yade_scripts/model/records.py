"""The scene's shared records: what one term writes and others read, without reaching into each other.

* :class:`BondLedger` (``sim.bonds``): which bonds are broken, when, by
  what (:data:`glacier_setup.physics.BREAK_CAUSES`) and at what load;
  written only by the breakage term (which emits ``bonds_broke``), read by
  the damping (the damped pairs), the output (frames, series) and the health
  checks (the last good state).
* ``sim.dissipated`` (:class:`EnergyLedger`, J): energy taken out by the
  model's own terms, one key per term (``viscous``: the pair damping;
  ``rotational_drag``; ``bed_dashpot``: the HiDEM bed spring's dashpot); each
  term registers a getter, so the compiled engines' accumulators are read when
  asked.
* :class:`Series` (``sim.series``): the time series of kinetic energy
  (seed eq. S3, sum 1/2 m v^2), broken bonds and largest speed; sampled by
  the output term on its schedule and by the phase switch at the switch.
"""
from __future__ import annotations

import numpy as np

from glacier_setup.physics import cause_code, cause_counts

SERIES_KEYS = ("time", "step", "kinetic_energy", "broken_bonds", "max_speed")


class BondLedger:
    """Per bond of the packing (M,): broken flags (bool), breaking times (s; NaN: intact), causes (int8 codes of
    :data:`glacier_setup.physics.BREAK_CAUSES`; 0: intact) and the load at breakage as (eps + w rot) / eps_c
    (1; NaN: intact, or a break by one of YADE's own limits, where the rule's load is not evaluated)."""

    def __init__(self, n_bonds: int, events):
        self.broken = np.zeros(n_bonds, dtype=bool)
        self.broken_time = np.full(n_bonds, np.nan)
        self.broken_cause = np.zeros(n_bonds, dtype=np.int8)
        self.broken_load_ratio = np.full(n_bonds, np.nan)
        self.events = events
        self.syncer = None   # a callable that brings the ledger up to date (the compiled law's drain)

    def sync(self) -> None:
        """Bring the ledger up to date now (the compiled engines record breaks inside YADE's loop)."""
        if self.syncer is not None:
            self.syncer()

    def mark(self, idx: np.ndarray, t, cause, ratio=np.nan) -> None:
        """Bonds ``idx`` broke at time ``t`` (s; one time, or one per bond) by ``cause`` (a name of
        :data:`glacier_setup.physics.BREAK_CAUSES`, or one code per bond) at load ``ratio`` ((eps + w rot) /
        eps_c; one, or one per bond; NaN: not evaluated); emits ``bonds_broke``."""
        idx = np.asarray(idx, dtype=np.int64)
        if not len(idx):
            return
        self.broken[idx] = True
        self.broken_time[idx] = t
        self.broken_cause[idx] = cause_code(cause) if isinstance(cause, str) else np.asarray(cause, dtype=np.int8)
        self.broken_load_ratio[idx] = ratio
        self.events.emit("bonds_broke", idx=idx)

    def cause_counts(self, idx=None) -> dict:
        """{cause name: number of broken bonds} over all bonds or the bond indices ``idx`` (causes with none left
        out)."""
        return cause_counts(self.broken_cause if idx is None else self.broken_cause[np.asarray(idx, dtype=np.int64)])

    def records(self) -> dict:
        """The per-bond arrays a run folder keeps (run.h5 /bonds): ``broken_time`` (s), ``broken_cause`` (code)
        and ``broken_load_ratio`` (1)."""
        return dict(broken_time=self.broken_time, broken_cause=self.broken_cause,
                    broken_load_ratio=self.broken_load_ratio)

    @property
    def n_broken(self) -> int:
        return int(self.broken.sum())

    def state_dict(self) -> dict:
        return dict(broken=self.broken, broken_time=self.broken_time, broken_cause=self.broken_cause,
                    broken_load_ratio=self.broken_load_ratio)

    def load_state_dict(self, state: dict) -> None:
        """Restore :meth:`state_dict`; a checkpoint written before causes were recorded gives its broken bonds the
        cause "unrecorded" and no load."""
        self.broken = np.array(state["broken"], dtype=bool)
        self.broken_time = np.array(state["broken_time"], dtype=float)
        if "broken_cause" in state:
            self.broken_cause = np.array(state["broken_cause"], dtype=np.int8)
            self.broken_load_ratio = np.array(state["broken_load_ratio"], dtype=float)
        else:
            self.broken_cause = np.where(self.broken, cause_code("unrecorded"), 0).astype(np.int8)
            self.broken_load_ratio = np.full(len(self.broken), np.nan)


class EnergyLedger:
    """Energies (J) dissipated by the terms, by name: a read-only mapping over the terms' getters."""

    def __init__(self):
        self._getters = {}

    def source(self, name: str, getter) -> None:
        """``getter()`` returns the energy (J) term ``name`` has taken out so far."""
        self._getters[name] = getter

    def __getitem__(self, name: str) -> float:
        return float(self._getters[name]())

    def get(self, name: str, default: float = 0.0) -> float:
        return self[name] if name in self._getters else default

    def __contains__(self, name: str) -> bool:
        return name in self._getters

    def items(self):
        return [(k, self[k]) for k in self._getters]


class Series:
    """Samples of the state's kinetic energy, broken bonds and largest speed over time (SI units)."""

    def __init__(self, sim):
        self.sim = sim
        self.data = {k: [] for k in SERIES_KEYS}
        self.last_time = -np.inf
        self.last_step = -1

    def sample(self) -> None:
        """A sample of the state now."""
        sim = self.sim
        v = sim.state.get().vel
        sim.bonds.sync()
        self.last_time = sim.time
        self.last_step = sim.iter
        self.data["time"].append(sim.time)
        self.data["step"].append(sim.iter)
        self.data["kinetic_energy"].append(0.5 * sim.mass * float(np.einsum("ij,ij->", v, v)))
        self.data["broken_bonds"].append(sim.bonds.n_broken)
        self.data["max_speed"].append(float(np.sqrt(np.max(np.einsum("ij,ij->i", v, v)))) if len(v) else 0.0)

    def sample_now(self) -> None:
        """A sample of the state now, unless this step has one."""
        if self.last_step != self.sim.iter:
            self.sample()

    def kinetic_energy_drop(self) -> float | None:
        """Peak kinetic energy of the series over its last sample (1); None with fewer than two samples.

        The one definition of the settling ratio (seed section 2.1: "after 10 s
        the kinetic energy is reduced by more than an order of magnitude"):
        the phase switch samples the state it switches in and takes this ratio;
        the summary recomputes it from the stored series with
        :func:`postprocess.metrics.kinetic_energy_drop` (the same numbers).
        """
        from postprocess.metrics import kinetic_energy_drop

        ke = self.data["kinetic_energy"]
        if len(ke) < 2:
            return None
        return kinetic_energy_drop(np.asarray(self.data["time"]), np.asarray(ke), self.data["time"][-1])

    def arrays(self) -> dict:
        out = {k: np.asarray(v) for k, v in self.data.items()}
        out["dissipated_viscous"] = np.asarray([self.sim.dissipated.get("viscous", 0.0)])
        return out

    def state_dict(self) -> dict:
        out = {f"series_{k}": np.asarray(v) for k, v in self.data.items()}
        out.update(last_series_time=np.array(self.last_time), last_series_step=np.array(self.last_step))
        return out

    def load_state_dict(self, state: dict) -> None:
        for k in SERIES_KEYS:
            self.data[k] = np.asarray(state[f"series_{k}"]).tolist()
        self.last_time = float(state["last_series_time"])
        self.last_step = int(state["last_series_step"])
