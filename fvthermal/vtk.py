"""ParaView output: the damper's volumes as a surface mesh coloured by temperature, one file per output time.

:func:`write_vtk_series` meshes every solid volume of a damper model with
:func:`geometry.mesh.damper_solids` (and, by default, the oil chambers and
the gas with :func:`geometry.mesh.damper_fluids`), merges them into one
triangle surface mesh and writes, into a new folder,

* ``T_0000.vtu``, ``T_0001.vtu``, ... (VTK unstructured grids, one per time),
  whose cell data are ``T_K`` [K], ``T_C`` [°C], ``volume_id`` (the index of
  the cell's volume in ``solution.names``) and ``kind`` (0 solid, 1 liquid,
  2 gas): every triangle of a volume carries that volume's temperature;
* ``damper.pvd``: the ParaView collection listing each file with its time
  [s] (``File > Open damper.pvd`` gives a time series);
* ``volumes.json``: the ``volume_id`` -> name mapping and the times.

Coordinates are metres in the body frame (``z`` up the axis from the outer
bottom of the reserve tube's base). The geometry is drawn at mid-stroke
(``x = 0``, the rod's mean position): the thermal model's temperatures are
period means (or resolved in time, but the picture does not follow the
stroke). The chambers are drawn at the same position; their surfaces
coincide with those of the neighbouring solids (use ParaView's *Threshold*
on ``kind`` to show one kind).

The folder is written atomically (hidden temporary sibling, then one rename);
an existing ``out_dir`` is refused.

This module is part of the composition layer: it imports :mod:`geometry` and
:mod:`fvthermal`.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import uuid
from pathlib import Path
from xml.sax.saxutils import quoteattr

import meshio
import numpy as np

from geometry.mesh import damper_fluids, damper_solids

from .results import ResultExistsError, jsonable

__all__ = ["write_vtk_series", "merged_mesh", "layout_meshes", "KINDS"]

#: ``kind`` cell values.
KINDS = {"solid": 0, "liquid": 1, "gas": 2}


def merged_mesh(model, names, *, x: float = 0.0, sections: int = 32, include_fluids: bool = True) -> tuple:
    """The damper's volumes merged into one triangle surface.

    Parameters
    ----------
    model : DamperModel
        Its ``geometry`` [m] and ``segments``.
    names : list of str
        Volume names (``solution.names``): the order of ``volume_id``.
    x : float, optional
        Rod extension [m] at which to draw the rod and the chambers.
    sections : int, optional
        Sides of the polygons approximating the circles.
    include_fluids : bool, optional
        Also mesh ``rco``, ``bco``, ``reco`` and ``air``.

    Returns
    -------
    points : ndarray, shape (np, 3)
        Vertex coordinates [m].
    triangles : ndarray, shape (nc, 3)
        Vertex indices of each triangle.
    volume_id : ndarray, shape (nc,)
        Index into ``names`` of each triangle's volume (int32).
    kind : ndarray, shape (nc,)
        :data:`KINDS` value of each triangle (int32).
    """
    g = model.geometry
    if hasattr(g, "parts") and hasattr(g, "fluids"):  # a layout (fvthermal.damper.layouts): any damper
        meshes = layout_meshes(g, x=x, sections=sections, include_fluids=include_fluids)
        meshes = {k: m for k, m in meshes.items() if m.metadata.get("kind") == "solid" or k in names}
    else:  # the former twin-tube geometry
        meshes = dict(damper_solids(g, model.segments, x=x, sections=sections))
        if include_fluids:
            meshes.update({k: m for k, m in damper_fluids(g, x=x, sections=sections).items() if k in names})
    index = {n: i for i, n in enumerate(names)}
    missing = [n for n in meshes if n not in index]
    if missing:
        raise ValueError(f"volume(s) {', '.join(missing)} of the model's geometry are not in the solution "
                         f"(volumes: {', '.join(names)}): is this the model that produced it?")
    pts, tris, vid, kind = [], [], [], []
    offset = 0
    for name, m in meshes.items():
        v = np.asarray(m.vertices, dtype=float)
        f = np.asarray(m.faces, dtype=np.int64)
        pts.append(v)
        tris.append(f + offset)
        offset += len(v)
        vid.append(np.full(len(f), index[name], dtype=np.int32))
        k = m.metadata.get("kind")
        kind.append(np.full(len(f), KINDS["liquid"] if k == "liquid" else KINDS["gas"] if k == "gas" else KINDS["solid"],
                            dtype=np.int32))
    return np.vstack(pts), np.vstack(tris), np.concatenate(vid), np.concatenate(kind)


def _ring(r_in: float, r_out: float, z0: float, z1: float, sections: int, kind: str):
    """A solid cylinder (``r_in = 0``) or a ring between ``r_in`` and ``r_out`` over ``z0..z1`` [m]."""
    import trimesh

    seg = [[0.0, 0.0, float(z0)], [0.0, 0.0, float(z1)]]
    if r_in > 0:
        m = trimesh.creation.annulus(r_min=float(r_in), r_max=float(r_out), segment=seg, sections=sections)
    else:
        m = trimesh.creation.cylinder(radius=float(r_out), segment=seg, sections=sections)
    m.metadata["kind"] = kind
    return m


def layout_meshes(layout, *, x: float = 0.0, sections: int = 32, include_fluids: bool = True) -> dict:
    """Volume name -> trimesh of a resolved layout (:class:`geometry.components.ResolvedLayout`) at stroke ``x``.

    Every segment of every part is a ring ``r_in .. r_out`` (a cylinder where
    ``r_in = 0``) over its extent in the body frame, ``z = o0 + o1 x + s``.
    A fluid space ``[lo, hi]`` (body frame, linear in x) of cross-section
    ``area`` inside the part it lies ``within`` is the ring whose outer radius
    is that part's bore there and whose inner radius gives the area,
    ``r_i = sqrt(r_o^2 - area / pi)``; the ambient and fluids in no part are not drawn.
    """
    out = {}
    for part in layout.parts.values():
        o0, o1 = (float(v) for v in part.frame)
        e = np.asarray(part.edges, dtype=float)
        for i, name in enumerate(part.names):
            z0, z1 = o0 + o1 * x + e[i], o0 + o1 * x + e[i + 1]
            if z1 > z0 and float(part.r_out[i]) > float(part.r_in[i]):
                out[name] = _on_axis(_ring(float(part.r_in[i]), float(part.r_out[i]), z0, z1, sections, "solid"), layout, part)
    if not include_fluids:
        return out
    for f in layout.fluids.values():
        host = layout.parts.get(f.within) if f.within else None
        if host is None or f.kind not in ("oil", "liquid", "gas"):
            continue
        z0, z1 = f.lo[0] + f.lo[1] * x, f.hi[0] + f.hi[1] * x
        if not z1 > z0:
            continue
        o0, o1 = (float(v) for v in host.frame)
        e = o0 + o1 * x + np.asarray(host.edges, dtype=float)
        j = int(np.clip(np.searchsorted(e, 0.5 * (z0 + z1), side="right") - 1, 0, len(host.names) - 1))
        r_o = float(host.r_in[j])
        r_i2 = r_o**2 - float(f.area) / np.pi
        if r_o <= 0 or r_i2 < -1e-12 * r_o**2:
            continue
        out[f.name] = _on_axis(_ring(math.sqrt(max(r_i2, 0.0)), r_o, z0, z1, sections, "gas" if f.kind == "gas" else "liquid"),
                               layout, host)
    return out


def _on_axis(mesh, layout, part):
    """``mesh`` moved onto the axis of ``part`` (a part beside the body, docs/model.md §11: its axis's X, Y)."""
    X, Y = getattr(layout, "axes", {}).get(getattr(part, "axis", None), (0.0, 0.0))
    if X or Y:
        mesh.apply_translation((float(X), float(Y), 0.0))
    return mesh


def _rows(solution, times) -> list:
    t = np.asarray(solution.t, dtype=float)
    if times is None:
        return [(float(t[i]), np.asarray(solution.T[i], dtype=float)) for i in range(len(t))]
    rows = []
    for tt in times:
        tt = float(tt)
        hit = np.flatnonzero(t == tt)
        rows.append((tt, np.asarray(solution.T[hit[-1]] if hit.size else solution.at(tt), dtype=float)))
    return rows


def _pvd(entries) -> str:
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "  <Collection>"]
    for step, fname in entries:
        lines.append(f'    <DataSet timestep="{step!r}" group="" part="0" file={quoteattr(fname)}/>')
    lines += ["  </Collection>", "</VTKFile>", ""]
    return "\n".join(lines)


def write_vtk_series(model, solution, out_dir, times=None, *, sections: int = 32, include_fluids: bool = True) -> Path:
    """Write a ParaView time series of the damper's temperatures (see the module's docstring).

    Parameters
    ----------
    model : DamperModel
        The model that produced ``solution`` (its geometry and segments).
    solution : Solution
        Temperatures [K] at the output times [s].
    out_dir : str or Path
        The folder to create; refused if it exists.
    times : sequence of float, optional
        Times [s] to write (an output time is used as is, others linearly
        interpolated); default: every output time.
    sections : int, optional
        Sides of the polygons approximating the circles.
    include_fluids : bool, optional
        Also draw the oil chambers and the gas.

    Returns
    -------
    Path
        ``out_dir``, holding ``T_NNNN.vtu``, ``damper.pvd`` and ``volumes.json``.
        A non-finite time (the ``inf`` of a steady-state solution) is given
        the timestep of its index in the collection.

    Raises
    ------
    ResultExistsError
        ``out_dir`` exists.
    ValueError
        A temperature to write is not finite, or the model does not match the solution.
    """
    out = Path(out_dir)
    if out.exists() or out.is_symlink():
        raise ResultExistsError(f"output folder {str(out)!r} already exists; remove it or choose another folder")
    names = list(solution.names)
    rows = _rows(solution, times)
    for tt, T in rows:
        bad = ~np.isfinite(T)
        if bad.any():
            raise ValueError(f"volume {names[int(np.argmax(bad))]!r} has a non-finite temperature at t = {tt!r} s; "
                             f"refusing to write it")
    points, tris, vid, kind = merged_mesh(model, names, sections=sections, include_fluids=include_fluids)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.parent / f".{out.name}.{uuid.uuid4().hex[:12]}.tmp"
    os.mkdir(tmp)  # not mkdtemp: the folder gets the umask's permissions
    try:
        entries = []
        width = max(4, len(str(len(rows) - 1)))
        for k, (tt, T) in enumerate(rows):
            fname = f"T_{k:0{width}d}.vtu"
            T_cell = T[vid]
            mesh = meshio.Mesh(points, [("triangle", tris)],
                               cell_data={"T_K": [T_cell], "T_C": [T_cell - 273.15], "volume_id": [vid], "kind": [kind]})
            meshio.write(tmp / fname, mesh, file_format="vtu")
            entries.append((tt if np.isfinite(tt) else float(k), fname))
        (tmp / "damper.pvd").write_text(_pvd(entries), encoding="utf-8")
        meshed = sorted(set(vid.tolist()))
        info = {
            "names": names,
            "volume_id": {names[i]: i for i in meshed},
            "kind": KINDS,
            "times_s": [tt for tt, _ in rows],
            "timesteps": [s for s, _ in entries],
            "files": [f for _, f in entries],
            "frame": "body frame, metres: z up the axis from the outer bottom of the reserve tube's base; rod at x = 0 m",
            "sections": sections,
            "cell_data": {"T_K": "K", "T_C": "degC", "volume_id": "index into names", "kind": "0 solid, 1 liquid, 2 gas"},
        }
        (tmp / "volumes.json").write_text(json.dumps(jsonable(info), indent=2, allow_nan=False) + "\n", encoding="utf-8")
        if out.exists():
            raise ResultExistsError(f"output folder {str(out)!r} appeared while writing; remove it or choose another folder")
        os.rename(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return out
