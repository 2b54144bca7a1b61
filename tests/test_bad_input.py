"""Bad input: one clear line per problem, exit code 2, no traceback, no run folder."""
from __future__ import annotations

import pytest

from conftest import hidem

GOOD_GRID = """# x y surf base bed friction
0 0 100 0 0 1e8
50 0 100 0 0 1e8
100 0 100 0 0 1e8
0 50 100 0 0 1e8
50 50 100 0 0 1e8
100 50 100 0 0 1e8
"""


def grid_text(edit=None, drop=None, ncols=6):
    rows = []
    for line in GOOD_GRID.strip().splitlines()[1:]:
        vals = line.split()[:ncols]
        rows.append(vals)
    if edit:
        r, c, v = edit
        rows[r][c] = v
    if drop is not None:
        rows.pop(drop)
    return "\n".join(" ".join(r) for r in rows) + "\n"


GRID_CFG = '[scene]\nkind = "grid"\n[grid]\nfile = "geom.txt"\n[particles]\ndiameter = 5.0\n'

# id: (files, extra args, expected text in the error)
CASES = {
    "unknown key": ({}, ["--set", "scene.lenght=50"], "unknown key 'scene.lenght' (did you mean 'length'?)"),
    "misspelt key in file": ({"c.toml": "[particles]\ndiamter = 2.0\n"}, [], "particles.diamter"),
    "unknown section": ({"c.toml": "[partcles]\ndiameter = 2.0\n"}, [], "unknown section 'partcles'"),
    "wrong type": ({}, ["--set", 'particles.diameter="big"'], 'particles.diameter = "big"'),
    "wrong type bool": ({}, ["--set", "water.enabled=1"], "must be true or false"),
    "not an allowed value": ({}, ["--set", "particles.lattice=bcc"], 'must be one of "hcp", "fcc"'),
    "negative size": ({}, ["--set", "scene.length=-5"], "scene.length = -5.0"),
    "zero size": ({}, ["--set", "particles.diameter=0"], "must be > 0 m"),
    "particle too coarse": ({}, ["--set", "particles.diameter=30"], "too coarse for the geometry"),
    "particle larger than the ice": ({}, ["--set", "scene.height=5", "--set", "particles.diameter=8"],
                                     "smaller than particles.diameter"),
    "after_time beyond duration": ({}, ["--set", "fracture.after_time=20", "--set", "run.duration=15"],
                                   "is beyond run.duration"),
    "output interval beyond duration": ({}, ["--set", "run.output_interval=30"], "exceeds run.duration"),
    "dt far above the stable step": ({}, ["--set", "run.dt=0.05"], "x the critical time step"),
    "invalid TOML": ({"c.toml": "[scene\nlength = 3\n"}, [], "not valid TOML"),
    "config file missing": ({}, ["@missing.toml"], "config file not found"),
    "bad --set syntax": ({}, ["--set", "scene.length"], "expected section.key=value"),
    "grid scene without file": ({}, ["--set", "scene.kind=grid"], "needs grid.file"),
    "inconsistent undercut": ({}, ["--set", "scene.kind=terminus", "--set", "undercut.front_depth=30"],
                              "needs undercut.front_height > 0"),
    "geometry file missing": ({"c.toml": GRID_CFG}, [], "geometry file not found"),
    "geometry missing columns": ({"c.toml": GRID_CFG, "geom.txt": grid_text(ncols=5)}, [], "missing: friction"),
    "irregular grid": ({"c.toml": GRID_CFG, "geom.txt": grid_text(edit=(1, 0, "60"))}, [], "irregular grid"),
    "grid with a node missing": ({"c.toml": GRID_CFG, "geom.txt": grid_text(drop=4)}, [], "are missing"),
    "NaN in the grid": ({"c.toml": GRID_CFG, "geom.txt": grid_text(edit=(2, 2, "nan"))}, [], "NaN"),
    "surface below base": ({"c.toml": GRID_CFG, "geom.txt": grid_text(edit=(0, 2, "-10"))}, [], "surface below base"),
    "no ice at all": ({"c.toml": GRID_CFG, "geom.txt": GOOD_GRID.replace(" 100 0 0 ", " 0 0 0 ")}, [],
                      "zero ice thickness everywhere"),
    "unreadable geometry file": ({"c.toml": GRID_CFG, "geom.txt": b"\x89\xff\x00\x01binary"}, [], "geom.txt"),
    "geometry path is a folder": ({"c.toml": GRID_CFG, "geom.txt/": None}, [], "is a directory"),
}


@pytest.mark.parametrize("case", sorted(CASES), ids=lambda c: c.replace(" ", "_"))
def test_bad_input_is_one_clear_line(case, tmp_path):
    files, extra, expected = CASES[case]
    config = "configs/defaults.toml"
    for name, content in files.items():
        target = tmp_path / name.rstrip("/")
        if name.endswith("/"):
            target.mkdir()
        elif isinstance(content, bytes):
            target.write_bytes(content)
        else:
            target.write_text(content)
        if name == "c.toml":
            config = str(target)
    args = list(extra)
    if args and args[0].startswith("@"):
        config = str(tmp_path / args.pop(0)[1:])
    out = tmp_path / "run"
    p = hidem("run", config, "--out", out, "--no-progress", *args, timeout=300)
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert "Traceback" not in p.stderr
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert lines and all(ln.startswith("hidem: error: ") for ln in lines), p.stderr
    assert expected in p.stderr, p.stderr
    assert not out.exists(), "a run folder was created for bad input"
    # hidem check reports the same problem (for the config-level ones)
    if "geometry" not in case and "grid" not in case and "NaN" not in case and "ice" not in case \
            and "surface" not in case and "coarse" not in case and "dt" not in case:
        c = hidem("check", config, *args)
        assert c.returncode == 2 and expected in c.stderr and "Traceback" not in c.stderr

