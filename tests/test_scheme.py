"""The declared scheme (yade_scripts.model.scheme): one literal engine order, everything else derived from it.

No YADE here: the model's plan (:class:`yade_scripts.model.scene.ModelPlan`) describes its engines without
building a scene; the built scene's O.engines is compared with the same plan in tests/test_engines.py.
"""
from __future__ import annotations

import pytest

from glacier_setup.packing import build_packing
from yade_scripts.model import scheme
from yade_scripts.model.events import Events
from yade_scripts.model.scene import TABLE_BEGIN, TABLE_END, ModelPlan, engine_table_markdown

from conftest import ROOT


def _plan(make_config, *sets, compiled=None):
    cfg = make_config("scene.length=40", "scene.width=20", "scene.height=20", "particles.diameter=4", *sets)
    return ModelPlan(cfg, build_packing(cfg), compiled=compiled)


def test_docs_engine_table_is_generated_from_the_scheme():
    """docs/model.md shows the engine table of configs/demo.toml as the scheme derives it (regenerate with
    yade_scripts.model.scene.write_engine_table)."""
    text = (ROOT / "docs" / "model.md").read_text()
    block = text[text.index(TABLE_BEGIN) + len(TABLE_BEGIN):text.index(TABLE_END)].strip()
    assert block == engine_table_markdown(ROOT / "configs" / "demo.toml")


def test_every_scheme_term_is_a_module_with_its_class_and_name():
    for name in scheme.term_names():
        cls = scheme.term_class(name)
        assert cls.name == name, (name, cls)


@pytest.mark.parametrize("sets, first, where", [
    (["damping.scheme=force"], "pair_damping", "forces"),
    (["damping.scheme=velocity_update"], "pair_damping", "start"),
])
def test_a_slot_follows_the_configuration(make_config, sets, first, where):
    """The pair damping fills the start slot with the velocity-update scheme and the force slot otherwise;
    every other label appears once, in the order of the scheme's groups."""
    rows = _plan(make_config, *sets).engine_plan()
    labels = [r.label for r in rows]
    assert len(labels) == len(set(labels))
    assert next(r.group for r in rows if r.label == first) == where
    order = [scheme.GROUPS.index(r.group) for r in rows]
    assert order == sorted(order)


def test_rotational_drag_sits_right_after_the_pair_damping(make_config):
    """Python engines: HiDEM's rotational drag is applied right after the pair damping, in the same group."""
    for sets in (["damping.scheme=force"], ["damping.scheme=velocity_update"]):
        labels = [r.label for r in _plan(make_config, "drag.rotational=true", *sets, compiled=False).engine_plan()]
        assert labels.index("rotational_drag") == labels.index("pair_damping") + 1


def test_events_refuse_unknown_names():
    ev = Events()
    with pytest.raises(ValueError, match="unknown event"):
        ev.on("bond_broke", lambda **kw: None)
    seen = []
    ev.on("step_changed", lambda dt: seen.append(dt))
    ev.emit("step_changed", dt=0.5)
    assert seen == [0.5]


def test_compiled_engines_put_the_bond_physics_in_the_interaction_loop(make_config):
    """Compiled engines: no PyRunner damps pairs or re-bins drag zones; the pair damping is a row of the contacts'
    law, buoyancy, drag and the bed spring are the plugin's engines, every step."""
    rows = {r.label: r for r in _plan(make_config, 'bed.contact="spring"', compiled=True).engine_plan()}
    assert rows["pair_damping"].cls == "(in contacts)"
    assert {"damped_pairs", "drag_zones", "drag_###", "rotational_drag"}.isdisjoint(rows)
    assert (rows["buoyancy"].cls, rows["zoned_drag"].cls, rows["bed_spring"].cls) == \
        ("HidemBuoyancy", "HidemZonedDrag", "HidemBedSpring")
    assert all(rows[k].period == 1 for k in ("buoyancy", "zoned_drag", "bed_spring", "contacts"))


@pytest.mark.parametrize("compiled, cls", [(True, "HidemDashpot"), (False, "PyRunner")])
def test_the_dashpot_boundary_is_one_engine_after_the_drag(make_config, compiled, cls):
    """boundary.upstream = "dashpot": one engine every step after the drag, before the integrator; with a held
    band no boundary engine at all (old checkpoints hold none)."""
    rows = _plan(make_config, "boundary.upstream=dashpot", compiled=compiled).engine_plan()
    labels = [r.label for r in rows]
    k = labels.index("boundary_dashpot")
    assert rows[k].cls == cls and rows[k].period == 1 and rows[k].group == "forces"
    assert labels[k + 1:] == ["newton"]
    held = _plan(make_config, compiled=compiled).engine_plan()
    assert "boundary_dashpot" not in [r.label for r in held]


def test_velocity_update_scheme_falls_back_to_the_python_engines(make_config):
    """damping.scheme = "velocity_update" exists only in the Python engines: the choice says so."""
    from yade_scripts.model.scene import engines_choice

    cfg = make_config("damping.scheme=velocity_update")
    compiled, note = engines_choice(cfg)
    assert not compiled and "velocity_update" in note
    assert engines_choice(make_config("model.engines=python")) == (False, "")
