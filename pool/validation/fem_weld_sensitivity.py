"""Consistency of the FEM weld pool's numerics: mushy-zone constant, step tolerance, mesh.

The Table 5 weld pool in the FEM model (axisymmetric, σ = −0.49e-3·T + 2.625 N m-1, the
Gaussian 200 A / 5 mm arc, 1.0 s) at the default mesh and step control with the Carman–Kozeny
constant of the FEM study, ``MUSHY_CONSTANT`` (set in the case; the shared default
``flow.mushy_constant`` is the MPS pool's), and three variants that each change one
numerical parameter:

* the Carman–Kozeny constant × 10 (the solid held ten times harder);
* the step tolerance ``fem.rtol`` halved;
* the mesh refined by 1.5 in each direction (:func:`refined_mesh`: cells 1.5 times smaller,
  the same grading).

Rows (section consistency): the relative change of the fusion depth, the fusion width and
``surface_speed_max`` (DESIGN.md §8) against the default run; target 2 % each (the FEM pool's
issue). The figure overlays the four fusion lines.

    python -m pool.validation.fem_weld_sensitivity --out-dir results/validation
"""
from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from arc.gaussian import GaussianArcParams, solve_gaussian_arc
from coupling.adapter import ArcSurfaceLoad
from coupling.contract import write_arc_fields
from coupling.summary import relative_row, write_rows
from pool.fem.mesh import zone_points
from pool.fem.run import run_weld
from pool.io.config import FemConfig, PoolCase
from pool.physics.phase import LIQUID_FRACTION_FLUID
from pool.run.measures import comparison_measures

CASE = "fem_weld_sensitivity"
TARGET = 0.02
# the Carman–Kozeny constant of the study [kg m-3 s-1]: set in the case, not the shared
# default flow.mushy_constant (docs/model.md section 10, decision F7)
MUSHY_CONSTANT = 1.0e9


def base_case(end_time: float = 1.0) -> dict:
    return {"model": "fem", "mode": "flow", "numerics": {"end_time": end_time},
            "surface_forces": {"law": "paper_table5", "sign": -1.0},
            "flow": {"mushy_constant": MUSHY_CONSTANT},
            "output": {"snapshot_interval": 0.1, "metrics_interval": 0.01, "checkpoint_interval": 0.1}}


def refined_mesh(fc: FemConfig, refine: float) -> dict:
    """The ``fem`` mesh keys of ``fc`` refined by the factor ``refine``: every cell
    ``refine`` times smaller with the same grading (radial and first depth cells divided by
    it, the depth growth factor taken to the power 1/refine, the cell counts of the uniform
    radius, of the resolved depth zone and of the graded tails multiplied by it)."""
    n_u = int(round(fc.uniform_radius / fc.radial_cell))
    out = {"radial_cell": fc.radial_cell / refine, "first_depth_cell": fc.first_depth_cell / refine,
           "n_radial": int(round(n_u * refine)) + int(round((fc.n_radial - n_u) * refine))}
    if fc.uniform_depth > 0:
        growth = fc.depth_growth ** (1.0 / refine)
        cap = max(fc.radial_cell, fc.first_depth_cell)
        n_zone = zone_points(fc.first_depth_cell, cap, fc.uniform_depth, fc.depth_growth).size - 1
        n_fine = zone_points(out["first_depth_cell"], cap / refine, fc.uniform_depth, growth).size - 1
        out.update(depth_growth=growth, n_depth=n_fine + int(round((fc.n_depth - n_zone) * refine)))
    else:
        out["n_depth"] = int(round(fc.n_depth * refine))
    return out


def variants(end_time: float = 1.0, refine: float = 1.5) -> dict:
    base = base_case(end_time)
    return {
        "default": base,
        "mushy_constant_x10": {**base, "flow": {"mushy_constant": 10.0 * MUSHY_CONSTANT}},
        "rtol_halved": {**base, "fem": {"rtol": 0.5 * FemConfig().rtol}},
        "mesh_refined": {**base, "fem": refined_mesh(FemConfig(), refine)},
    }


def run(out_dir: Path, end_time: float = 1.0, refine: float = 1.5, progress: bool = True) -> list:
    out_dir = Path(out_dir)
    results = {}
    with tempfile.TemporaryDirectory() as d:
        arc = Path(d) / "arc.nc"
        write_arc_fields(solve_gaussian_arc(GaussianArcParams()), arc)
        for name, raw in variants(end_time, refine).items():
            case = PoolCase.from_dict(raw)
            R = case.fem.radius
            load = ArcSurfaceLoad.from_file(arc, x_arc=0.0, y_surface=0.0, x_extent=(-R, R))
            path = out_dir / "fem_weld_sensitivity" / f"{name}.nc"
            run_weld(case, load, path, progress=progress)
            ds = xr.load_dataset(path)
            results[name] = {"fusion_depth": float(ds["fusion_depth"][-1]),
                             "fusion_width": float(ds["fusion_width"][-1]),
                             "surface_speed_max": comparison_measures(ds)["surface_speed_max"],
                             "ds": ds}
    ref = results["default"]
    rows = [relative_row(CASE, f"{q}_{name}", ref[q], r[q], TARGET, section="consistency")
            for name, r in results.items() if name != "default"
            for q in ("fusion_depth", "fusion_width", "surface_speed_max")]
    write_rows(out_dir / "rows" / f"{CASE}.csv", rows)
    _figure(results, out_dir / f"{CASE}.png")
    return rows


def _figure(results, path):
    from coupling.figures import pyplot, save_figure

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 3.6))
    for k, (name, r) in enumerate(results.items()):
        ds = r["ds"]
        x, y = ds["x"].values * 1e3, ds["y"].values * 1e3
        f = ds["max_liquid_fraction"].values
        if f.max() >= LIQUID_FRACTION_FLUID:
            ax.contour(np.concatenate((-x[:0:-1], x)), y, np.concatenate((f[:, :0:-1], f), axis=1),
                       levels=[LIQUID_FRACTION_FLUID], colors=[f"C{k}"])
        ax.plot([], [], color=f"C{k}", label=f"{name}: depth {r['fusion_depth'] * 1e3:.3f} mm, "
                f"width {r['fusion_width'] * 1e3:.2f} mm, u_s {r['surface_speed_max']:.3f} m/s")
    ax.set_xlabel("r [mm]")
    ax.set_ylabel("y [mm]")
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title("FEM weld pool (axisymmetric, neg): fusion lines of the numerical variants")
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out-dir", type=Path, required=True)
    ap.add_argument("--end-time", type=float, default=1.0)
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)
    for r in run(a.out_dir, a.end_time, progress=not a.no_progress):
        print(",".join(r.as_list()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
