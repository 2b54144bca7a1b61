"""The breakage rule's load read from a frame (postprocess.metrics.rule_load) against seed eq. S2 and HiDEM
v2.1.1's length form, worked by hand (no YADE, milliseconds)."""
from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from postprocess import metrics as mt


def quat(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    return np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * axis])


#: three particles in a row: 0 unturned, 1 turned 4e-3 rad about y, 2 turned -2e-3 rad about y
ORI = np.array([quat((0, 1, 0), 0.0), quat((0, 1, 0), 4e-3), quat((0, 1, 0), -2e-3)])
PAIRS = np.array([[0, 1], [1, 2]])
STRAIN = np.array([1e-4, 0.0])
L0 = np.array([2.0, 4.0])


def fracture(rule="seed", w=0.05, measure="angle"):
    return SimpleNamespace(rule=rule, bending_weight=w, rotation_measure=measure, strain_threshold=3e-4)


def test_the_seeds_rule_adds_005_per_radian_of_relative_rotation():
    """Seed eq. S2: bond 0-1 has eps = 1e-4 and |dtheta| = 4e-3 rad: 1e-4 + 0.05 x 4e-3 = 3e-4, exactly eps_c;
    bond 1-2 has no stretch and turns 6e-3 rad: 0.05 x 6e-3 = 3e-4 (pure bending breaks at eps_c / w)."""
    load = mt.rule_load(dict(bond_strain=STRAIN, orientation=ORI), PAIRS, L0, fracture())
    np.testing.assert_allclose(load, [3e-4, 3e-4], rtol=1e-9)


def test_hidems_length_form_weighs_the_rotation_by_one_metre_over_the_bond_length():
    """HiDEM v2.1.1 (wave2.f90): (DL - L) + 0.05 MAXV >= eps_c L in metres, so per unit strain the weight is
    0.05 x 1 m / L: bond 0-1 (L = 2 m) 1e-4 + 0.025 x 4e-3 = 2e-4, bond 1-2 (L = 4 m) 0.0125 x 6e-3 = 7.5e-5."""
    load = mt.rule_load(dict(bond_strain=STRAIN, orientation=ORI), PAIRS, L0,
                        fracture("hidem_v2", measure="max_component"))
    np.testing.assert_allclose(load, [2e-4, 7.5e-5], rtol=1e-9)


def test_a_frame_without_orientations_gives_no_load():
    assert mt.rule_load(dict(bond_strain=STRAIN), PAIRS, L0, fracture()) is None


def test_an_unturned_frame_loads_each_bond_by_its_strain():
    load = mt.rule_load(dict(bond_strain=STRAIN, orientation=np.tile([1.0, 0, 0, 0], (3, 1))), PAIRS, L0, fracture())
    assert load == pytest.approx(STRAIN, abs=1e-15)
