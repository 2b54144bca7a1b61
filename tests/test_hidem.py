"""HiDEM v2.1.1's own files in and out, porosity, its particle-size convention and its breakage rule."""
from __future__ import annotations

import math
import re

import numpy as np
import pytest

from conftest import hidem
from glacier_setup.config import HIDEM_SCALE_TO_DIAMETER, load_config
from glacier_setup.gridio import read_hidem
from glacier_setup.hidem import HidemError, config_from_inp, read_inp
from glacier_setup.packing import build_packing
from glacier_setup import physics as ph


def write_slab(path, nx=21, ny=41, h=5.0, count=True, count_value=None):
    """A 100 m x 200 m slab 60 m thick on a flat bed in HiDEM's format (flow along +y), 20 m ice-free buffer."""
    rows = []
    for j in range(ny):
        for i in range(nx):
            x, y = i * h, j * h
            ice = 20 <= x <= 80 and 20 <= y <= 180
            bed = 1.0
            rows.append((x, y, 64.0 if ice else bed, 4.0 if ice else bed, bed, 1000.0))
    with open(path, "w") as fh:
        if count:
            fh.write(f"{len(rows) if count_value is None else count_value}\n")
        for r in rows:
            fh.write(" ".join(f"{v:.3f}" for v in r) + "\n")
    return len(rows)


def test_geometry_file_with_hidems_count_line_is_read(tmp_path):
    """HiDEM's reader takes the first line for the number of rows (wave2.f90: READ NM2); so does this one."""
    n = write_slab(tmp_path / "g.dat")
    g = read_hidem(tmp_path / "g.dat")
    assert g.fields["surface"].shape == (41, 21) and not g.notes
    assert len(g.x) * len(g.y) == n


def test_a_count_that_disagrees_with_the_rows_is_reported(tmp_path):
    write_slab(tmp_path / "g.dat", count_value=900)
    g = read_hidem(tmp_path / "g.dat")
    assert len(g.notes) == 1 and "announces 900 rows" in g.notes[0] and "861 follow" in g.notes[0]


def test_hidem_geometry_with_count_line_builds_a_scene_with_flow_along_y(tmp_path, make_config):
    """grid.flow_along = "y" turns HiDEM's frame (flow along +y) into the model's (flow along +x)."""
    write_slab(tmp_path / "g.dat")
    cfg = make_config("scene.kind=grid", f"grid.file={tmp_path / 'g.dat'}", "grid.flow_along=y", "bed.kind=grid",
                      "particles.diameter=5.0", "particles.min_layers=3", "water.sea_level=34")
    pk = build_packing(cfg)
    ext = pk.positions.max(axis=0) - pk.positions.min(axis=0)
    assert ext[0] > 150 and ext[1] < 65  # the 160 m long side now runs along x


def test_plain_export_writes_the_count_line_first(tmp_path):
    out = tmp_path / "geom.txt"
    hidem("export", "configs/demo.toml", "--out", out, check=True)
    lines = out.read_text().splitlines()
    assert lines[0].strip().isdigit() and int(lines[0]) == len(lines) - 1
    assert len(lines[1].split()) == 7  # x y surf base bed friction mask


def test_hidem_case_export_is_in_hidems_frame_and_says_what_it_cannot_represent(tmp_path):
    """export --hidem: count line, flow along +y, z >= 0, an ice-free buffer, an inp.dat, and the notch noted."""
    out = tmp_path / "case"
    p = hidem("export", "configs/demo.toml", "--hidem", out, check=True)
    assert "NOT REPRESENTED: the undercut" in p.stdout
    g = read_hidem(out / "geom.dat")
    shift = float(re.search(r"z_HiDEM = z \+ ([0-9.]+) m", p.stdout).group(1))
    assert 0.0 <= np.min(g.fields["bed"]) < 10.0  # nothing below z = 0, and not lifted needlessly
    thick = g.fields["surface"] - g.fields["base"]
    assert np.all(thick[:, 0] == 0) and np.all(thick[:, -1] == 0) and np.all(thick[-1, :] == 0)  # buffers
    ice_y = g.y[np.any(thick > 0, axis=1)]
    ice_x = g.x[np.any(thick > 0, axis=0)]
    assert ice_y.max() - ice_y.min() > 350 and ice_x.max() - ice_x.min() < 65  # 400 m along y, 60 m across
    inp = read_inp(out / "inp.dat")
    assert inp["Scale"] == pytest.approx(10.0 / HIDEM_SCALE_TO_DIAMETER)
    assert inp["Max Load"] == pytest.approx(3e-4 * HIDEM_SCALE_TO_DIAMETER)
    assert inp["Water Line"] == pytest.approx(0.0 + shift, abs=1e-3)  # sea level 0 in the model's frame
    # HiDEM's bottom layer (first plane z = m b/2 at or above the ice base) starts touching its bed spring
    s = inp["Scale"]
    half_b = 0.5 * 2 ** (2 / 3) * s
    ice = thick > 0
    plane = np.ceil(g.fields["base"][ice] / half_b - 1e-9) * half_b
    np.testing.assert_allclose(g.fields["bed"][ice] + 0.5 * s, plane, atol=1e-5)


INP = """Run Name = "slab"
Geometry File = "g.dat"
Work Directory = "./work"
Density = 900.0
Water Line = 34.0
Timestep = 1.0e-4
No Timesteps = 3999
Scale = 5.0
Grid = 5.0
Youngs Modulus = 1.0e9
Max Load = 2.0e-4
Fracture After Time = 0.2
Friction Scale = 1.0
Porosity = 0.1
Fixed Inflow Margin = F
Output Interval = 1000
"""


def test_import_hidem_translates_an_input_file_into_a_config_check_accepts(tmp_path):
    """Every mapped key lands in the config with HiDEM's meaning; `hidem check` accepts the result."""
    write_slab(tmp_path / "g.dat")
    (tmp_path / "inp.dat").write_text(INP)
    over, notes = config_from_inp(tmp_path / "inp.dat")
    assert over["particles.diameter"] == 5.0 and over["particles.size_convention"] == "hidem_scale"
    assert over["run.duration"] == pytest.approx(0.4)          # (No Timesteps + 1) x Timestep
    assert over["fracture.strain_threshold"] == pytest.approx(2e-4 / HIDEM_SCALE_TO_DIAMETER)
    assert over["fracture.rule"] == "hidem_v2" and over["ice.modulus_of"] == "beam"
    assert over["bonds.porosity"] == 0.1 and over["ice.density"] == 900.0
    out = tmp_path / "slab.toml"
    p = hidem("import-hidem", tmp_path / "inp.dat", "--out", out, check=True)
    assert "Translational Damping" in p.stdout
    c = hidem("check", out, "--geometry", check=True)
    assert "particles" in c.stdout


def test_hidem_input_is_read_with_hidems_rules(tmp_path):
    """A trailing comment drops the line (HiDEM skips any line holding '!'); unknown keys and leading blanks stop."""
    (tmp_path / "a.dat").write_text(INP.replace("Scale = 5.0", "Scale = 5.0 ! the size"))
    with pytest.raises(HidemError, match="requires the key 'Scale'"):
        read_inp(tmp_path / "a.dat")
    (tmp_path / "b.dat").write_text(INP + "MaxLoad = 1e-4\n")
    with pytest.raises(HidemError, match="unknown HiDEM key 'MaxLoad'.*did you mean 'Max Load'"):
        read_inp(tmp_path / "b.dat")
    (tmp_path / "c.dat").write_text(INP + " Porosity = 0.2\n")
    with pytest.raises(HidemError, match="starts with blanks"):
        read_inp(tmp_path / "c.dat")


def test_porosity_makes_ten_percent_of_the_bonds_weak(make_config):
    """bonds.porosity = 0.1 on a block of ~10k bonds: 10 +- 1 % weak, reproducible with the seed."""
    over = ["scene.length=40", "scene.width=20", "scene.height=16", "particles.diameter=2", "bonds.porosity=0.1"]
    a = build_packing(make_config(*over))
    assert a.n_bonds > 9000
    assert a.weak.mean() == pytest.approx(0.10, abs=0.01)
    b = build_packing(make_config(*over))
    c = build_packing(make_config(*over, "run.seed=7"))
    assert np.array_equal(a.weak, b.weak) and not np.array_equal(a.weak, c.weak)


def test_hidem_scale_convention_gives_hidems_particle_count_and_mass(make_config):
    """size_convention = hidem_scale: d = 2^(1/6) s, one particle per s^3 (HiDEM's MN = rho s^3), FCC."""
    s = 4.0
    cfg = make_config("scene.length=80", "scene.width=40", "scene.height=40", f"particles.diameter={s}",
                      "particles.size_convention=hidem_scale", "particles.lattice=fcc")
    assert cfg.sphere_diameter == pytest.approx(s * 2 ** (1 / 6))
    pk = build_packing(cfg)
    assert pk.mass == pytest.approx(cfg.ice.density * s ** 3, rel=1e-12)
    assert pk.n_particles == pytest.approx(80 * 40 * 40 / s ** 3, rel=0.15)  # within a layer of the faces


def test_hidem_rule_weight_falls_as_one_over_the_bond_length():
    """HiDEM v2.1.1: (DL - L) + 0.05 max|dtheta| > eps_c L  <=>  eps + (0.05 m / L) max|dtheta| > eps_c."""
    L = np.array([2.245, 11.225])  # Scale 2 m and 10 m
    w = ph.bending_weights("hidem_v2", 0.05, L)
    np.testing.assert_allclose(w, [0.05 / 2.245, 0.05 / 11.225])
    assert ph.bending_weights("seed", 0.05, L) is None


def test_beam_modulus_convention_makes_the_lattice_softer():
    """ice.modulus_of = "beam": E is the beams' modulus, so the FCC lattice has 0.70 E (affine)."""
    a = ph.beam_stiffness(1e9, 2.0, 0.6236, "fcc", "beam")
    assert a.beam_modulus == 1e9
    assert ph.lattice_modulus_coefficient("fcc", 0.6236 ** 2) * a.kn / 2.0 == pytest.approx(0.70e9, rel=0.01)


def test_converted_size_matches_hidems_scale_to_its_particle_count(tmp_path):
    """The imported case fills the same slab with about HiDEM's particle count (one per s^3 of ice)."""
    write_slab(tmp_path / "g.dat")
    (tmp_path / "inp.dat").write_text(INP)
    over, _ = config_from_inp(tmp_path / "inp.dat")
    cfg = load_config(None, [], extra=over)
    pk = build_packing(cfg)
    volume = 60.0 * 160.0 * 60.0
    assert pk.n_particles == pytest.approx(volume / 5.0 ** 3, rel=0.2)
    assert math.isclose(pk.size, 5.0)
