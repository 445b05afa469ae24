"""arc.nc (arc-fields/1) -> ParaView files (VTU + PVD + XDMF, :mod:`coupling.vtk_series`).

``python -m arc.vtk_output arc.nc OUT_DIR``

A converter of the contract file, not part of the solver. The arc is steady, so each series
has one step (time 0 s):

* ``arc``: the fields on the (z, r) grid as ``quad`` cells in the (r, z) half-plane, points
  (r, z, 0) [m] (r from the axis, z up from the anode towards the cathode):
  ``temperature`` [K], ``velocity`` [m s-1] (v_r, v_z, 0), ``pressure`` [Pa, gauge],
  ``current_density`` [A m-2] (J_r, J_z, 0), ``electric_potential`` [V],
  ``magnetic_flux_density_theta`` [T]. A surface-only file (the Gaussian arc) has no such
  fields and writes no ``arc`` series;
* ``anode``: the anode-surface profiles as a ``line`` of points (r, 0, 0) [m]:
  ``anode_heat_flux`` and its parts [W m-2], ``anode_current_density`` [A m-2],
  ``anode_pressure`` [Pa], ``anode_shear_stress`` [Pa].
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from coupling.contract import is_surface_only, open_arc_fields
from coupling.vtk_series import Step, grid_points_and_quads, vector, write_series

SCALAR_FIELDS = ("temperature", "pressure", "electric_potential", "magnetic_flux_density_theta")


def field_step(ds) -> Step:
    """The (z, r) fields as one step on the quad grid of (r, z)."""
    points, cells = grid_points_and_quads(ds["r"].values, ds["z"].values)

    def grid(name):
        return np.ascontiguousarray(ds[name].transpose("z", "r").values, dtype=np.float64).ravel()
    data = {name: grid(name) for name in SCALAR_FIELDS}
    data["velocity"] = vector(grid("velocity_r"), grid("velocity_z"))
    data["current_density"] = vector(grid("current_density_r"), grid("current_density_z"))
    return Step(0.0, points, cells, data)


def anode_step(ds) -> Step:
    """The anode profiles on r as one polyline step."""
    r = np.asarray(ds["r"].values, np.float64)
    names = [n for n in ds.data_vars if ds[n].dims == ("r",) and n.startswith("anode_")]
    data = {n: np.ascontiguousarray(ds[n].values, dtype=np.float64) for n in sorted(names)}
    lines = np.column_stack([np.arange(r.size - 1), np.arange(1, r.size)]).astype(np.int64)
    return Step(0.0, vector(r, np.zeros_like(r)), {"line": lines}, data)


def write_arc_series(nc_path, out_dir) -> dict:
    """Convert ``nc_path`` into ``out_dir``/arc (fields; not for a surface-only file) and
    ``out_dir``/anode (profiles); returns {series name: paths}."""
    ds = open_arc_fields(nc_path)
    out_dir = Path(out_dir)
    out = {"anode": write_series(out_dir / "anode", "anode", [anode_step(ds)])}
    if not is_surface_only(ds):
        out["arc"] = write_series(out_dir / "arc", "arc", [field_step(ds)])
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m arc.vtk_output",
                                 description="arc.nc as ParaView VTU/PVD/XDMF files")
    ap.add_argument("arc_nc")
    ap.add_argument("out_dir", help="folder that receives the series folders arc/ and anode/")
    a = ap.parse_args(argv)
    for name, paths in write_arc_series(a.arc_nc, a.out_dir).items():
        print(f"{name}: {paths['pvd']}, {paths['xdmf']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
