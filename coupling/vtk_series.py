"""ParaView output: time series of point clouds or grids as VTU files and an XDMF file (meshio).

A series is written into one folder, atomically (a temporary folder, renamed into place at
the end, so a folder that exists is complete):

* ``<name>_<k>.vtu``: one VTK unstructured grid per step (meshio), the points of that step;
* ``<name>.pvd``: the ParaView collection of the VTU files with their times [s] (the
  ``timestep`` attribute), so ParaView plays the series in physical time;
* ``<name>.xdmf``: the same steps as one XDMF temporal collection (meshio's
  ``TimeSeriesWriter``, data inline as XML, no HDF5 needed). XDMF holds one mesh for the
  whole series: where the points move between steps (MPS particles), it holds the first
  step's points and each step's point field ``displacement`` [m] from them (ParaView's
  *Warp By Vector* puts the points where they are).

Points are 3-D (the 2-D models' points have z = 0); vector fields have three components.
Every field is in SI units (named in the producer's docstring; VTK has no units attribute).
"""
from __future__ import annotations

import os
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np


@dataclass
class Step:
    """One step of a series: time [s], points (n, 3) [m], cells {meshio cell type: (m, k)
    int64 connectivity} and point data {name: (n,) or (n, 3) array}."""
    time: float
    points: np.ndarray
    cells: dict
    point_data: dict = field(default_factory=dict)


def vertex_cells(n: int) -> dict:
    """One ``vertex`` cell per point (a particle cloud)."""
    return {"vertex": np.arange(n, dtype=np.int64).reshape(-1, 1)}


def grid_points_and_quads(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, dict]:
    """Points (ny * nx, 3) of the tensor grid of 1-D ``x`` and ``y`` (row-major: the point
    of (j, i) is j * nx + i, the order of a (y, x) array's ``ravel()``) and its quad cells,
    counter-clockwise in the (x, y) plane."""
    x = np.asarray(x, np.float64)
    y = np.asarray(y, np.float64)
    nx, ny = x.size, y.size
    X, Y = np.meshgrid(x, y)
    points = np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)])
    j, i = np.meshgrid(np.arange(ny - 1), np.arange(nx - 1), indexing="ij")
    p0 = (j * nx + i).ravel()
    quads = np.column_stack([p0, p0 + 1, p0 + 1 + nx, p0 + nx]).astype(np.int64)
    return points, {"quad": quads}


def vector(*components) -> np.ndarray:
    """(n, 3) vector field from two or three (n,) components (missing ones 0)."""
    comps = [np.asarray(c, np.float64).ravel() for c in components]
    while len(comps) < 3:
        comps.append(np.zeros_like(comps[0]))
    return np.column_stack(comps)


def _write_pvd(path: Path, name: str, steps: list[Step]) -> None:
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "  <Collection>"]
    for k, s in enumerate(steps):
        lines.append(f"    <DataSet timestep={quoteattr(repr(float(s.time)))} group=\"\" part=\"0\""
                     f" file={quoteattr(f'{name}_{k:04d}.vtu')}/>")
    lines += ["  </Collection>", "</VTKFile>", ""]
    path.write_text("\n".join(lines))


def write_series(out_dir, name: str, steps: list[Step]) -> dict[str, list[Path] | Path]:
    """Write ``steps`` as ``<out_dir>/<name>_<k>.vtu`` + ``<name>.pvd`` + ``<name>.xdmf``.

    ``out_dir`` is replaced as a whole (temporary folder, then rename); returns the paths
    as they are after the rename: ``{"vtu": [...], "pvd": path, "xdmf": path}``.
    """
    import meshio

    if not steps:
        raise ValueError(f"series {name!r}: no steps to write")
    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=out_dir.name + ".", suffix=".part", dir=out_dir.parent))
    os.chmod(tmp, 0o755)                 # mkdtemp makes it private; the renamed folder is not
    try:
        for k, s in enumerate(steps):
            if not np.all(np.isfinite(s.points)):
                raise ValueError(f"series {name!r}, step {k}: non-finite point coordinates")
            meshio.write(tmp / f"{name}_{k:04d}.vtu",
                         meshio.Mesh(s.points, list(s.cells.items()), point_data=s.point_data),
                         file_format="vtu", binary=True)
        _write_pvd(tmp / f"{name}.pvd", name, steps)
        first = steps[0]
        moving = any(s.points.shape != first.points.shape or not np.array_equal(s.points, first.points)
                     for s in steps[1:])
        if moving and any(s.points.shape != first.points.shape for s in steps):
            raise ValueError(f"series {name!r}: the number of points changes between steps")
        with meshio.xdmf.TimeSeriesWriter(tmp / f"{name}.xdmf", data_format="XML") as w:
            w.write_points_cells(first.points, list(first.cells.items()))
            for s in steps:
                data = dict(s.point_data)
                if moving:
                    data["displacement"] = s.points - first.points
                w.write_data(float(s.time), point_data=data)
        if out_dir.exists():
            shutil.rmtree(out_dir)
        os.replace(tmp, out_dir)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return {"vtu": [out_dir / f"{name}_{k:04d}.vtu" for k in range(len(steps))],
            "pvd": out_dir / f"{name}.pvd", "xdmf": out_dir / f"{name}.xdmf"}
