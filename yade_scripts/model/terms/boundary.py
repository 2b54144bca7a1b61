"""The upstream boundary: a held band, or Lysmer-Kuhlemeyer dashpots that absorb the waves arriving there.

``boundary.upstream = "held"`` (the default): the particles of the band
x < x_min + ``boundary.fix_upstream`` have the degrees of freedom of
``boundary.upstream_dofs`` blocked (the scene does it; this term has no
engine). A held face reflects a wave as the fixed end of an elastic bar:
velocity reflection R = -1, the stress doubled at the face.

``boundary.upstream = "dashpot"``: nothing is held. The particles that end
the lattice's rows at the upstream face
(:func:`glacier_setup.packing.upstream_face`) get the viscous boundary of
Lysmer and Kuhlemeyer (1969, J. Eng. Mech. Div. ASCE 95, 859-877), which
stands in for the ice beyond the face:

    F = -(c_x v_x, c_y v_y, c_z v_z),   c = Z A   (kg/s)

with Z = sqrt(rho C) the lattice's plane-wave impedances (C_11 for the P
wave, C_66 and C_55 for the S waves; :func:`glacier_setup.physics.lattice_impedance`)
and A the cross-section of one row (:func:`glacier_setup.physics.face_area`).
A normally incident long wave is absorbed: R = (Z - c) / (Z + c) = 0
(:func:`glacier_setup.physics.reflection_coefficient`). The face holds no
static load, and nothing takes up the strip's momentum: on the fixed strip at
Scale 4 m (frictionless bed) the whole strip drifted upstream, 3.5 mm by the
end of settling (10 s) and 13.9 mm by 15 s, the recoil of its calving. The velocity is
the absolute one of the step's force evaluation (leapfrog's v_(n-1/2), as the
drag). The energy the dashpots take out, sum c v^2 dt, is
``sim.dissipated["boundary"]`` (J).

Engines: the PyRunner ``boundary_dashpot`` (every step, after the drag, with
``O.forces.addF``), or with the compiled engines the plugin's ``HidemDashpot``
with the same label; none with a held band.
"""
from __future__ import annotations

import numpy as np

from glacier_setup import physics as ph
from glacier_setup.packing import upstream_face

from .base import EngineInfo, Term, py_runner

LABEL = "boundary_dashpot"


class Boundary(Term):
    name = "boundary"
    labels = (LABEL,)

    def __init__(self, sim):
        super().__init__(sim)
        self.enabled = self.cfg.boundary.upstream == "dashpot"
        pk = sim.pk
        if self.enabled:
            st = sim.stiff
            self.coef = ph.face_dashpots(pk.lattice, st.kn, st.ks, pk.diameter, self.cfg.ice.density)   # kg/s
            face = upstream_face(pk.positions, pk.lattice, pk.diameter)
            self.face = face[np.any(sim.dof_free[face, :3] > 0, axis=1)]
        else:
            self.coef = np.zeros(3)
            self.face = np.zeros(0, dtype=np.int64)
        self.free_axes = sim.dof_free[self.face, :3] > 0   # blocked axes get no force (as HidemDashpot)
        self.engine = None
        self.dissipated = 0.0   # J, taken out by the Python engine's dashpots

    def build(self) -> None:
        if not self.enabled:
            return
        sim = self.sim
        if self.compiled:
            self.engine = sim.w.HidemDashpot(ids=self.face.tolist(), coefficients=sim.Vector3(*self.coef.tolist()),
                                             label=LABEL)
        else:
            self.engine = py_runner(sim.w, LABEL, 1, first_step=True)
        sim.dissipated.source("boundary", self._dissipated)

    def relink(self, by_label: dict) -> None:
        if not self.enabled:
            return
        self.engine = by_label[LABEL]
        self.sim.dissipated.source("boundary", self._dissipated)

    def _dissipated(self) -> float:
        return float(self.engine.dissipated) if self.compiled else self.dissipated

    def engines_for(self, group: str, slot: str) -> list:
        return [self.engine] if self.enabled and (group, slot) == ("forces", "boundary") else []

    def info_for(self, group: str, slot: str) -> list[EngineInfo]:
        if not self.enabled or (group, slot) != ("forces", "boundary"):
            return []
        c = self.coef
        return [EngineInfo(LABEL, "HidemDashpot" if self.compiled else "PyRunner", 1,
                           f"Lysmer-Kuhlemeyer dashpots on the {len(self.face)} particles of the upstream face: "
                           f"F = -(c_x v_x, c_y v_y, c_z v_z), c = ({c[0]:.4g}, {c[1]:.4g}, {c[2]:.4g}) kg/s",
                           group)]

    def run(self) -> None:
        """F = -c v on the face's particles (see the module docstring)."""
        sim = self.sim
        if not len(self.face):
            return
        v = sim.state.get().vel[self.face] * self.free_axes
        F = -v * self.coef
        self.dissipated += float(np.sum(self.coef * v * v)) * sim.dt
        V, forces = sim.Vector3, sim.O.forces
        for i, f in zip(self.face.tolist(), F.tolist()):
            forces.addF(i, V(*f))

    def state_dict(self) -> dict:
        return dict(dissipated=np.array(self.dissipated)) if self.enabled else {}

    def load_state_dict(self, state: dict) -> None:
        self.dissipated = float(state["dissipated"])


TERM = Boundary
