"""ParaView output (pyvista): particles and bonds per frame, plus a .pvd time series.

``particles_NNNNNN.vtp``: points with ``id`` (the particle's index in run.h5),
``velocity`` (m/s), ``speed`` (m/s), ``displacement`` (m), ``radius`` (m),
``fixed`` (0/1) and ``broken_bonds`` (how many of the particle's bonds are
broken at that frame); ``bonds_NNNNNN.vtp``: one line per bond with cell data
``strain`` (1), ``broken`` (0/1), ``weak`` (0/1) and, where the frame holds the
orientations and the run's ``fracture`` settings are given, ``load_ratio`` (1):
the breakage rule's load over its threshold, (eps + w |theta_i - theta_j|) / eps_c
(seed eq. S2; a bond breaks at 1). ``particles.pvd`` and
``bonds.pvd`` are the two time series, ``run.pvd`` both in one;
``open_in_paraview.py`` (``paraview --script=open_in_paraview.py``; or
``pvpython open_in_paraview.py shot.png`` for a picture of the last frame) opens them with sphere glyphs of the particles' true radius
coloured by speed, and the intact bonds coloured by strain.
"""
from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from .runfolder import RunData


def write_vtk(rd: RunData, out: Path, fracture=None) -> Path:
    """The frames of ``rd`` as VTK files in ``out`` (see the module docstring); ``fracture``: the run's
    configuration section of that name, for the bonds' ``load_ratio``."""
    import pyvista as pv

    from .metrics import rule_load

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    pos0 = rd.position0
    radius = rd.radius
    pairs = rd.pairs
    lines = np.column_stack([np.full(len(pairs), 2), pairs]).astype(np.int64).ravel()
    ids = np.arange(len(pos0), dtype=np.int64)
    fixed = rd.fixed.astype(np.uint8)
    weak = rd.weak.astype(np.uint8)
    entries = []
    for k, name in enumerate(rd.frame_names()):
        fr = rd.frame(k)
        p = pv.PolyData(fr["position"])
        p.point_data["id"] = ids
        p.point_data["velocity"] = fr["velocity"]
        p.point_data["speed"] = np.linalg.norm(fr["velocity"], axis=1)
        p.point_data["displacement"] = fr["position"] - pos0
        p.point_data["radius"] = radius
        p.point_data["fixed"] = fixed
        p.point_data["broken_bonds"] = broken_per_particle(pairs, fr["bond_broken"], len(pos0))
        pf = f"particles_{name}.vtp"
        p.save(out / pf)
        b = pv.PolyData(fr["position"], lines=lines)
        b.cell_data["strain"] = fr["bond_strain"]
        b.cell_data["broken"] = fr["bond_broken"].astype(np.uint8)
        b.cell_data["weak"] = weak
        load = None if fracture is None else rule_load(fr, pairs, rd.length0, fracture)
        if load is not None:
            b.cell_data["load_ratio"] = load / fracture.strain_threshold
        bf = f"bonds_{name}.vtp"
        b.save(out / bf)
        entries.append((fr["time"], pf, bf))
    _pvd(out / "run.pvd", [(t, part, f) for t, pf, bf in entries for part, f in ((0, pf), (1, bf))])
    _pvd(out / "particles.pvd", [(t, 0, pf) for t, pf, _ in entries])
    _pvd(out / "bonds.pvd", [(t, 0, bf) for t, _, bf in entries])
    (out / "open_in_paraview.py").write_text(PARAVIEW_SCRIPT)
    return out


def broken_per_particle(pairs: np.ndarray, broken: np.ndarray, n: int) -> np.ndarray:
    """(N,) int32: how many of each particle's bonds are broken (``broken`` (M,) bool over ``pairs`` (M,2))."""
    ends = np.asarray(pairs)[np.asarray(broken, dtype=bool)].ravel()
    return np.bincount(ends, minlength=n).astype(np.int32)


def _pvd(path: Path, entries) -> None:
    xml = ['<?xml version="1.0"?>', '<VTKFile type="Collection" version="0.1">', "  <Collection>"]
    for t, part, f in entries:
        xml.append(f'    <DataSet timestep="{t:.9g}" part="{part}" file={quoteattr(f)}/>')
    xml += ["  </Collection>", "</VTKFile>", ""]
    path.write_text("\n".join(xml))


#: Written next to the .pvd files. ParaView's Sphere glyph has radius 0.5, so a scale factor of 2 on the
#: ``radius`` array draws each particle at its true radius.
PARAVIEW_SCRIPT = '''"""Open this run in ParaView: paraview --script=open_in_paraview.py
(or pvpython open_in_paraview.py shot.png: a picture of the last frame, no window).

Particles as spheres of their true radius coloured by speed (m/s); intact bonds as lines coloured by
strain. Written by hidem post (postprocess/vtk.py); needs ParaView 5.10 or newer.
"""
import os
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetAnimationScene, Glyph, PVDReader, Render,
                             ResetCamera, SaveScreenshot, Show, Threshold)

here = os.path.dirname(os.path.abspath(__file__))
view = GetActiveViewOrCreate("RenderView")

particles = PVDReader(registrationName="particles", FileName=os.path.join(here, "particles.pvd"))
spheres = Glyph(registrationName="spheres", Input=particles, GlyphType="Sphere")
spheres.ScaleArray = ["POINTS", "radius"]
spheres.ScaleFactor = 2.0
spheres.GlyphMode = "All Points"
spheres.OrientationArray = ["POINTS", "No orientation array"]
sd = Show(spheres, view)
ColorBy(sd, ("POINTS", "speed"))
sd.SetScalarBarVisibility(view, True)

bonds = PVDReader(registrationName="bonds", FileName=os.path.join(here, "bonds.pvd"))
intact = Threshold(registrationName="intact bonds", Input=bonds)
intact.Scalars = ["CELLS", "broken"]
intact.LowerThreshold = 0
intact.UpperThreshold = 0
bd = Show(intact, view)
ColorBy(bd, ("CELLS", "strain"))
bd.LineWidth = 2.0
bd.SetScalarBarVisibility(view, True)

scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
ResetCamera(view)
Render(view)
if len(sys.argv) > 1 and sys.argv[1].endswith(".png"):
    scene.AnimationTime = particles.TimestepValues[-1] if particles.TimestepValues else 0.0
    SaveScreenshot(sys.argv[1], view, ImageResolution=[1600, 900])
'''
