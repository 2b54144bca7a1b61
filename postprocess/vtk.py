"""ParaView output (pyvista): particles and bonds per frame, plus a .pvd time series.

``particles_NNNNNN.vtp``: points with ``velocity`` (m/s), ``displacement`` (m)
and ``radius`` (m); ``bonds_NNNNNN.vtp``: one line per bond with cell data
``strain`` (1) and ``broken`` (0/1); ``run.pvd`` lists both per frame time
(open it in ParaView and play the time series).
"""
from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from .runfolder import RunData


def write_vtk(rd: RunData, out: Path) -> Path:
    import pyvista as pv

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    pos0 = rd.position0
    radius = rd.radius
    pairs = rd.pairs
    lines = np.column_stack([np.full(len(pairs), 2), pairs]).astype(np.int64).ravel()
    entries = []
    for k, name in enumerate(rd.frame_names()):
        fr = rd.frame(k)
        p = pv.PolyData(fr["position"])
        p.point_data["velocity"] = fr["velocity"]
        p.point_data["displacement"] = fr["position"] - pos0
        p.point_data["radius"] = radius
        pf = f"particles_{name}.vtp"
        p.save(out / pf)
        b = pv.PolyData(fr["position"], lines=lines)
        b.cell_data["strain"] = fr["bond_strain"]
        b.cell_data["broken"] = fr["bond_broken"].astype(np.uint8)
        bf = f"bonds_{name}.vtp"
        b.save(out / bf)
        entries.append((fr["time"], pf, bf))
    xml = ['<?xml version="1.0"?>', '<VTKFile type="Collection" version="0.1">', "  <Collection>"]
    for t, pf, bf in entries:
        xml.append(f'    <DataSet timestep="{t:.9g}" part="0" file={quoteattr(pf)}/>')
        xml.append(f'    <DataSet timestep="{t:.9g}" part="1" file={quoteattr(bf)}/>')
    xml += ["  </Collection>", "</VTKFile>", ""]
    (out / "run.pvd").write_text("\n".join(xml))
    return out
