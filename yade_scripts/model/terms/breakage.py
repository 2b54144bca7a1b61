"""The HiDEM breakage rule (seed eq. S2): a beam breaks when eps + w |theta_i - theta_j| >= eps_c.

Two parts, both only after fracture is enabled (``fracture.after_time``):

* **pure tension**, exactly, every step, by YADE itself: every bond gets
  ``normalAdhesion = kn eps_c L`` with ``fragile``, so the cohesive law erases
  it the step its tension exceeds kn eps_c L, i.e. eps >= eps_c;
* **the combined rule** with the relative rotation (PyRunner ``breakage``,
  every ``fracture.check_interval`` steps): eps from the bond vector,
  |theta_i - theta_j| from the particles' orientations
  (:func:`glacier_setup.physics.relative_rotation`), bonds at or beyond eps_c
  are erased. Bonds YADE broke since the last check are recorded too (they are
  among the bonds loaded to >= eps_c / 2); :meth:`Breakage.reconcile` compares
  the bookkeeping with YADE's bonds in full before every frame.

A broken bond carries no force and never heals; the pair becomes a
Hertz-Mindlin contact while it touches (see :mod:`.contacts`). The breakage
term owns the bond ledger ``sim.bonds`` (which bonds broke, when, by what
and at what load, :data:`glacier_setup.physics.BREAK_CAUSES`; it emits
``bonds_broke``), switches fracture on when the fracture phase begins (event
``phase_changed``) and reconciles its ledger with YADE's bonds before every
frame (event ``before_frame``).

With the compiled engines the whole rule (tension included) is evaluated for
every bond every step inside YADE's interaction loop, before the bond's forces
(the contacts' law ``sim.laws["beam"]``), so there is no check interval and no
overload; the PyRunner ``breakage`` then only records the bonds the law broke
(with the time they broke) every :data:`DRAIN_PERIOD` steps, and whenever the
ledger is read (``sim.bonds.sync``).

Overload check (Python engines): bonds that were below eps_c at one check and far beyond it at
the next mean the check interval is too long. If >= 5 bonds break at one check
with a median load above ``fracture.max_overload`` x eps_c the run stops (exit 3).
"""
from __future__ import annotations

import numpy as np

from glacier_setup import physics as ph
from glacier_setup.physics import cause_code

from .base import EngineInfo, Term, py_runner, revive

#: steps between the compiled law's break records being taken into the ledger (the breaks keep their own times)
DRAIN_PERIOD = 20


class Breakage(Term):
    name = "breakage"
    labels = ("breakage",)

    def __init__(self, sim):
        super().__init__(sim)
        # steps between checks (glacier_setup.timeplan), or between drains of the compiled law's records
        self.period = DRAIN_PERIOD if self.compiled else sim.plan.check_interval
        self.ledger = sim.bonds
        if self.compiled:
            self.ledger.syncer = self.drain
            pk = sim.pk
            keys = pk.bonds[:, 0].astype(np.int64) * sim.N + pk.bonds[:, 1]
            self._order = np.argsort(keys)
            self._keys = keys[self._order]
        self.fracture_on = False
        self.below_at_last_check = None   # (M,) bool or None: bonds below eps_c at the previous check
        self.median_overload = 0.0        # largest median overload of >= 5 bonds broken at one check
        self.max_overload = 0.0           # largest (eps + w theta) / eps_c of a bond broken by the combined rule
        # fracture.rule = "hidem_v2": HiDEM's weight multiplies radians into metres of elongation, so per unit
        # strain it is w x 1 m / L for a bond of length L (the seed's rule: w itself for every bond)
        self.weights = ph.bending_weights(self.cfg.fracture.rule, self.cfg.fracture.bending_weight,
                                          sim.pk.length0)

    @property
    def broken(self) -> np.ndarray:
        return self.ledger.broken

    @property
    def broken_time(self) -> np.ndarray:
        return self.ledger.broken_time

    def build(self) -> None:
        self.engine = py_runner(self.sim.w, "breakage", self.period, dead=True)
        if self.compiled:
            self.sim.laws["beam"].fracture = False   # the phase switch enables it
            self._configure()

    def _configure(self) -> None:
        """The compiled law's rule from this configuration (a branch may change it)."""
        f, law = self.cfg.fracture, self.sim.laws["beam"]
        law.strainThreshold, law.bendingWeight = f.strain_threshold, f.bending_weight
        law.rule, law.rotationMeasure = f.rule, f.rotation_measure

    def relink(self, by_label: dict) -> None:
        self.engine = by_label["breakage"]
        if self.compiled:
            self._configure()

    def periods(self) -> dict:
        return {"breakage": self.period}

    def subscribe(self, events) -> None:
        events.on("phase_changed", self._on_phase)
        events.on("before_frame", self.reconcile)

    def _on_phase(self, settling: bool, fast: bool, switch: bool) -> None:
        if not settling and self.cfg.fracture.enabled:
            self.enable()

    def engines_for(self, group: str, slot: str) -> list:
        return [self.engine] if (group, slot) == ("start", "breakage") else []

    def handler(self, label: str):
        return self.drain if self.compiled else self.run

    def info_for(self, group: str, slot: str) -> list[EngineInfo]:
        if (group, slot) != ("start", "breakage"):
            return []
        f = self.cfg.fracture
        if not f.enabled:
            return [EngineInfo("breakage", "PyRunner", self.period, "off (fracture.enabled = false)", group)]
        if f.rule == "hidem_v2":
            rule = (f"HiDEM v2.1.1 rule (DL - L) + {f.bending_weight} m/rad x max|dtheta_k| >= {f.strain_threshold} L "
                    f"({f.rotation_measure})")
        else:
            rule = (f"combined rule eps + {f.bending_weight} |theta_i - theta_j| >= {f.strain_threshold} "
                    f"(seed eq. S2, {f.rotation_measure})")
        if self.compiled:
            return [EngineInfo("breakage", "PyRunner", self.period,
                               f"{rule} for every bond every step inside the interaction loop (compiled) after t = "
                               f"{f.after_time} s; this PyRunner records the broken bonds", group)]
        return [EngineInfo("breakage", "PyRunner", self.period,
                           f"{rule} after t = {f.after_time} s; pure tension is YADE's, every step", group)]

    # ---- switching
    def enable(self) -> None:
        """From now on bonds may break: tension by YADE (exact), the combined rule by this term (idempotent)."""
        if self.fracture_on:
            return
        sim = self.sim
        eps_c = self.cfg.fracture.strain_threshold
        if self.compiled:
            sim.laws["beam"].fracture = True
            n = self.sim.pk.n_bonds - self.ledger.n_broken
        else:
            n = self.apply_adhesion()
        self.fracture_on = True
        self.below_at_last_check = None
        revive(self.engine, self.period, sim.iter)
        sim.log(f"t = {sim.time:.4g} s: fracture enabled on {n} bonds (eps_c = {eps_c:g})")

    def apply_adhesion(self) -> int:
        """normalAdhesion = kn eps_c L on every intact bond: YADE then breaks pure tension at eps_c, every step."""
        sim = self.sim
        eps_c = self.cfg.fracture.strain_threshold
        CohFrictPhys = sim.w.CohFrictPhys
        n = 0
        for inter in sim.O.interactions:
            if isinstance(inter.phys, CohFrictPhys):
                inter.phys.normalAdhesion = inter.phys.kn * eps_c * sim.pk.diameter
                n += 1
        return n

    # ---- work
    def drain(self) -> int:
        """Take the compiled law's break records (id1, id2, t, load ratio, cause) into the ledger; returns their
        number."""
        if not self.compiled:
            return 0
        recs = self.sim.laws["beam"].drainBroken(True)
        if not recs:
            return 0
        ids = np.array([(min(r[0], r[1]), max(r[0], r[1])) for r in recs], dtype=np.int64)
        keys = ids[:, 0] * self.sim.N + ids[:, 1]
        pos = np.searchsorted(self._keys, keys)
        ok = (pos < len(self._keys)) & (self._keys[np.minimum(pos, len(self._keys) - 1)] == keys)
        idx = self._order[pos[ok]]
        times = np.array([r[2] for r in recs], dtype=float)[ok]
        ratio = np.array([float(r[3]) for r in recs], dtype=float)[ok]
        cause = np.array([cause_code(r[4]) for r in recs], dtype=np.int8)[ok]
        rule = cause == cause_code("rule")
        if rule.any():
            self.max_overload = max(self.max_overload, float(ratio[rule].max()))
        fresh = ~self.ledger.broken[idx]
        if fresh.any():
            self.ledger.mark(idx[fresh], times[fresh], cause[fresh], ratio[fresh])
        return int(fresh.sum())

    def run(self) -> int:
        """Apply the combined rule to the intact bonds; returns the number found broken now."""
        if not self.fracture_on:
            return 0
        sim = self.sim
        cfg = self.cfg.fracture
        s = sim.state.get()
        bonds = sim.pk.bonds
        intact = np.flatnonzero(~self.broken)
        pairs = bonds[intact]
        eps = ph.bond_strain(s.pos, pairs, sim.pk.length0[intact], sim.box)
        # the relative rotation is needed only where it could matter: it never exceeds the sum of the two
        # particles' own rotation angles, so bonds whose strain plus w x that sum stays below eps_c / 2 are
        # neither broken nor candidates (the result is exactly that of evaluating every bond)
        w = self.weights[intact] if self.weights is not None else cfg.bending_weight
        own = ph.rotation_angles(s.ori)
        load = eps + w * (own[pairs[:, 0]] + own[pairs[:, 1]])
        near = np.flatnonzero(load >= 0.5 * cfg.strain_threshold)
        load[near] = ph.breakage_load(eps[near], ph.relative_rotation(s.ori, pairs[near], cfg.rotation_measure),
                                      w[near] if self.weights is not None else w)
        over = load >= cfg.strain_threshold
        cand = intact[(load >= 0.5 * cfg.strain_threshold) & ~over]
        # overload: bonds that were below eps_c at the previous check and are far above it now
        # (bonds already beyond eps_c when fracture is switched on simply break: not an overload)
        fresh = over & self.below_at_last_check[intact] if self.below_at_last_check is not None else None
        self.below_at_last_check = np.zeros(len(bonds), dtype=bool)
        self.below_at_last_check[intact[~over]] = True
        if fresh is not None and fresh.any():
            self._overload(load[fresh] / cfg.strain_threshold)
        O, CohFrictPhys = sim.O, sim.w.CohFrictPhys
        newly, causes, ratios = [], [], []
        rule, tension = cause_code("rule"), cause_code("tension")
        for k, r in zip(intact[over].tolist(), (load[over] / cfg.strain_threshold).tolist()):
            i, j = int(bonds[k, 0]), int(bonds[k, 1])
            inter = O.interactions[i, j] if O.interactions.has(i, j) else None
            # a bond YADE erased since the last check broke by its tension limit (the rule's pure-tension part)
            mine = inter is not None and isinstance(inter.phys, CohFrictPhys)
            if mine:
                O.interactions.erase(i, j)
            newly.append(k)
            causes.append(rule if mine else tension)
            ratios.append(r if mine else np.nan)
        for k in cand.tolist():
            i, j = int(bonds[k, 0]), int(bonds[k, 1])
            if not O.interactions.has(i, j) or not isinstance(O.interactions[i, j].phys, CohFrictPhys):
                newly.append(k)
                causes.append(tension)
                ratios.append(np.nan)
        if newly:
            self.ledger.mark(np.array(newly, dtype=np.int64), sim.time, np.array(causes, dtype=np.int8),
                             np.array(ratios, dtype=float))
        return len(newly)

    def _overload(self, loads: np.ndarray) -> None:
        from ..errors import UnstableError

        sim, cfg = self.sim, self.cfg.fracture
        self.max_overload = max(self.max_overload, float(loads.max()))
        # a lone bond hit by an impact can jump far past eps_c within one interval; a check interval
        # that is too long shows as a typical (median) overload of many bonds breaking at one check
        if len(loads) < 5:
            return
        typical = float(np.median(loads))
        self.median_overload = max(self.median_overload, typical)
        if cfg.max_overload > 0 and typical > cfg.max_overload:
            if sim.dt > sim.dt_critical:
                # bonds stretched far past eps_c within a few steps at a step above the critical one:
                # the integration is blowing up; say so rather than blame the check interval
                raise UnstableError(
                    f"{len(loads)} bonds were stretched to {typical:.3g} x eps_c (median) within "
                    f"{self.period} steps at t = {sim.time:.6g} s (step {sim.iter})", sim.hint())
            raise UnstableError(
                f"{len(loads)} bonds were loaded to {typical:.2f} x eps_c (median) before the breakage check "
                f"at t = {sim.time:.6g} s (step {sim.iter}): a check every {self.period} steps "
                f"(fracture.check_interval = {cfg.check_interval}) is too long",
                f"use a smaller fracture.check_interval (1 checks every step), or raise "
                f"fracture.max_overload = {cfg.max_overload}", kind="bonds overloaded")

    def cut(self, mask: np.ndarray) -> None:
        """Remove bonds before a run (a notch of a validation specimen): erased in YADE, counted as broken."""
        sim = self.sim
        idx = np.flatnonzero(mask)
        for k in idx.tolist():
            sim.O.interactions.erase(int(sim.pk.bonds[k, 0]), int(sim.pk.bonds[k, 1]))
        if self.compiled:   # their contacts stay damped, as broken bonds' do
            law = sim.laws["beam"]
            law.brokenPairs = list(law.brokenPairs) + [(int(sim.pk.bonds[k, 0]), int(sim.pk.bonds[k, 1]))
                                                       for k in idx.tolist()]
        self.ledger.mark(idx, sim.time, "cut")

    def reconcile(self) -> int:
        """Compare the bookkeeping with YADE's intact bonds (a full loop); returns the bonds found broken."""
        if not self.fracture_on:
            return 0
        sim = self.sim
        self.drain()
        pairs = sim.yade_bond_pairs()
        bonds = sim.pk.bonds
        key = bonds[:, 0] * sim.N + bonds[:, 1]
        alive = np.isin(key, pairs[:, 0] * sim.N + pairs[:, 1])
        missing = np.flatnonzero(~alive & ~self.broken)
        if len(missing):
            # the Python engines' pure tension is YADE's (normalAdhesion, erased between checks); the compiled law
            # records every break it makes, so a bond erased without a record is unaccounted for
            self.ledger.mark(missing, sim.time, "unrecorded" if self.compiled else "tension")
        return len(missing)

    # ---- checkpoints
    def state_dict(self) -> dict:
        below = self.below_at_last_check
        return dict(**self.ledger.state_dict(), fracture_on=np.array(self.fracture_on),
                    below_known=np.array(below is not None),
                    below_at_last_check=below if below is not None else np.zeros(0, dtype=bool),
                    max_overload=np.array(self.max_overload), median_overload=np.array(self.median_overload))

    def load_state_dict(self, state: dict) -> None:
        self.ledger.load_state_dict(state)
        self.fracture_on = bool(state["fracture_on"])
        self.below_at_last_check = np.array(state["below_at_last_check"], dtype=bool) \
            if bool(state.get("below_known", False)) else None
        self.max_overload = float(state.get("max_overload", 0.0))
        self.median_overload = float(state.get("median_overload", 0.0))


TERM = Breakage
