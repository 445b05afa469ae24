"""Cross-run comparison: one table and overlay figures over every run of the workflow.

``python -m pool.post.compare --runs A/P ... --pools a.nc ... --table summary.csv
--fusion fusion_lines.png --depth-width depth_width.png``

Per run (``<arc case>/<pool case>``) the table holds the pool model (``pool_model``, the
pool.nc attribute: ``mps``, ``fem-planar``, ``fem-axisymmetric``; a file without it is from
the MPS pool), the fusion-zone depth and width at the end of the run (the largest extent of
melting, what a macro-section of the weld shows), their ratio, the peak temperature, the
peak speed, the final relative energy-balance error, and the measures both pool models
report the same way (DESIGN.md §8, :func:`pool.run.measures.comparison_measures`): the largest
second-half surface speed of the 0.5-mm bins, the surface flow direction (+1 outward, −1
inward) and the peak of the 10-ms means of the surface temperature (``nan`` for a pool.nc
written before the profiles existed, and the first two for a run without flow)
(``summary.csv``, header fixed: :data:`HEADER`). Next to it,
``--extra`` writes ``summary_extra.csv`` and a Markdown table with the melted (fusion) area,
the final liquid-pool depth and width, the mean outward surface velocity over the run and
over its second half (the developed pool; the first melt is a film that the arc shear drives
outward whatever the sign of dσ/dT) (flow mode: > 0 outward, < 0 inward, paper §5's trend),
the number of spatter particles, the second-half means of the surface-load coverage and
of the skin velocity (the top three layers of the moving liquid, pool.scheme.weld), and the share of
the arc input that left by evaporation (0 with the paper's model, ``surface.evaporation =
"none"``; ``nan`` for a pool.nc written before the option existed).
A pool run without flow (conduction mode) has no velocity (no ``max_speed``
metric in its pool.nc): its ``max_speed_m_s`` is written as ``nan``, not 0. The extras that
only the MPS pool writes (spatter, surface-load coverage, skin velocity, ...) are ``nan`` for
a FEM pool file. The fusion-line overlay draws either model: the MPS pool's max liquid
fraction on the particles' initial positions, the FEM pool's on its (y, x) grid of the
half-plane x >= 0, mirrored to x < 0.
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from coupling.figures import save_figure  # noqa: E402
from coupling.summary import markdown_table, write_csv, write_text  # noqa: E402

from ..physics.phase import LIQUID_FRACTION_FLUID  # noqa: E402
from ..run.measures import PROFILE_VARIABLES, comparison_measures  # noqa: E402
from ..run.metrics import second_half_mean  # noqa: E402
from .report_tables import csv_to_html  # noqa: E402

HEADER = ("run", "arc_case", "pool_case", "pool_model", "depth_m", "width_m",
          "depth_over_width", "max_T_K", "max_speed_m_s", "energy_error",
          "surface_speed_max_m_s", "surface_flow_direction", "peak_surface_temperature_K")
TEXT_COLUMNS = ("run", "arc_case", "pool_case", "pool_model")
"""The columns of :data:`HEADER` that hold text (the others are numbers)."""


def pool_model(ds: xr.Dataset) -> str:
    """The ``pool_model`` attribute of a pool.nc (DESIGN.md §8); ``mps`` for a file written
    before the attribute existed (only the MPS pool did)."""
    return str(ds.attrs.get("pool_model", "mps"))


def run_summary(run: str, ds: xr.Dataset) -> dict:
    arc_case, pool_case = run.split("/", 1)
    depth = float(ds["fusion_depth"].values[-1])
    width = float(ds["fusion_width"].values[-1])
    speed = float(ds["max_speed"].max()) if "max_speed" in ds else math.nan
    if all(v in ds for v in PROFILE_VARIABLES):
        cm = comparison_measures(ds)
    else:                                   # a pool.nc from before the profiles
        cm = dict.fromkeys(("surface_speed_max", "surface_flow_direction",
                            "peak_temperature"), math.nan)
    return {
        "run": run, "arc_case": arc_case, "pool_case": pool_case, "pool_model": pool_model(ds),
        "depth_m": depth, "width_m": width,
        "depth_over_width": depth / width if width > 0 else math.nan,
        "max_T_K": float(ds["max_temperature"].max()),
        "max_speed_m_s": speed,
        "energy_error": float(ds["energy_balance_relative_error"].values[-1]),
        "surface_speed_max_m_s": cm["surface_speed_max"],
        "surface_flow_direction": cm["surface_flow_direction"],
        "peak_surface_temperature_K": cm["peak_temperature"],
    }


EXTRA_HEADER = ("run", "fusion_area_m2", "pool_depth_m", "pool_width_m",
                "mean_surface_radial_velocity_m_s", "late_surface_radial_velocity_m_s",
                "n_spatter", "late_surface_load_coverage", "late_skin_radial_velocity_m_s",
                "evaporated_share")


def run_extra(run: str, ds: xr.Dataset) -> dict:
    """Melted area [m² per unit depth of the 2-D section] and flow-trend figures of one run."""
    def last(name):
        return float(ds[name].values[-1]) if name in ds else math.nan
    def late(name):
        if name not in ds or ds[name].size < 2:
            return math.nan
        v = ds[name]
        return second_half_mean(v[v.dims[0]].values, v.values)
    ur = math.nan
    if "surface_radial_velocity" in ds and ds["surface_radial_velocity"].size > 1:
        ur = float(ds["surface_radial_velocity"].values[1:].mean())
    ul = late("surface_radial_velocity")
    cov = late("surface_load_coverage")
    skin = late("skin_radial_velocity")
    e_in = last("energy_in")
    evap = last("energy_evaporated") / e_in if e_in > 0 else math.nan
    return {"run": run, "fusion_area_m2": last("fusion_area"), "pool_depth_m": last("pool_depth"),
            "pool_width_m": last("pool_width"), "mean_surface_radial_velocity_m_s": ur,
            "late_surface_radial_velocity_m_s": ul, "n_spatter": last("n_spatter"),
            "late_surface_load_coverage": cov, "late_skin_radial_velocity_m_s": skin,
            "evaporated_share": evap}


def write_extra(rows: list[dict], csv_path, md_path=None) -> Path:
    out = write_csv(csv_path, EXTRA_HEADER,
                    [[r[h] if isinstance(r[h], str) else f"{r[h]:.6g}" for h in EXTRA_HEADER]
                     for r in rows])
    if md_path is not None:
        body = [[r[h] if isinstance(r[h], str) else f"{r[h]:.4g}" for h in EXTRA_HEADER]
                for r in rows]
        write_text(md_path, markdown_table(EXTRA_HEADER, body) + "\n")
    return out


def write_table(rows: list[dict], path) -> Path:
    return write_csv(path, HEADER, [[r[h] if isinstance(r[h], str) else f"{r[h]:.6g}" for h in HEADER]
                                    for r in rows])


def mirrored_grid_field(ds: xr.Dataset, name: str = "max_liquid_fraction"):
    """(x [m], y [m], field (y, x)) of a FEM pool's grid field on the half-plane x >= 0
    (1-D coordinates ``x``, ``y``), mirrored about the arc axis to the full section; the
    column on the axis (x = 0) is not doubled."""
    f = ds[name].transpose("y", "x")
    x = np.asarray(f["x"].values, dtype=np.float64)
    y = np.asarray(f["y"].values, dtype=np.float64)
    v = np.asarray(f.values, dtype=np.float64)
    if np.any(np.diff(x) <= 0) or x[0] < 0:
        raise ValueError(f"{name}: x must increase from x >= 0 (the half-plane of the FEM pool)")
    keep = x > 0                                   # the mirror image of the axis column is itself
    xm = np.concatenate([-x[keep][::-1], x])
    vm = np.concatenate([v[:, keep][:, ::-1], v], axis=1)
    return xm, y, vm


def plot_fusion_lines(runs: list[str], datasets: list[xr.Dataset], path) -> None:
    """Overlay of the fusion boundaries (max liquid fraction = 1/2) of all runs, in mm: the
    MPS pool's on the particles' initial positions (dims ("particle",)), the FEM pool's on
    its grid (dims ("y", "x"), mirrored to x < 0)."""
    fig, ax = plt.subplots(figsize=(8, 3.6))
    handles = []
    for k, (run, ds) in enumerate(zip(runs, datasets)):
        label = f"{run} ({pool_model(ds)})"
        if "particle" in ds["max_liquid_fraction"].dims:
            x = ds["x"].values[0] * 1e3
            y = ds["y"].values[0] * 1e3
            f = ds["max_liquid_fraction"].values
            if f.max() >= LIQUID_FRACTION_FLUID:
                ax.tricontour(x, y, f, levels=[LIQUID_FRACTION_FLUID], colors=[f"C{k}"], linewidths=2)
        else:
            x, y, f = mirrored_grid_field(ds)
            if np.nanmax(f) >= LIQUID_FRACTION_FLUID:
                ax.contour(x * 1e3, y * 1e3, f, levels=[LIQUID_FRACTION_FLUID], colors=[f"C{k}"], linewidths=2)
        handles.append(plt.Line2D([], [], color=f"C{k}", lw=2, label=label))
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm] (arc axis at 0)")
    ax.set_ylabel("y [mm]")
    ax.legend(handles=handles, fontsize=8, loc="lower right")
    ax.set_title("Fusion boundaries at the end of welding")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, path, dpi=130)
    plt.close(fig)


def plot_depth_width(runs: list[str], datasets: list[xr.Dataset], path) -> None:
    fig, ax = plt.subplots(figsize=(7, 4))
    for k, (run, ds) in enumerate(zip(runs, datasets)):
        t = ds["metric_time"].values
        ax.plot(t, ds["pool_depth"].values * 1e3, color=f"C{k}", lw=2, label=f"{run} depth")
        ax.plot(t, ds["pool_width"].values * 1e3, color=f"C{k}", lw=1.5, ls="--",
                label=f"{run} width")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("pool depth (solid), width (dashed) [mm]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, dpi=130)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pool.post.compare",
                                 description="compare pool runs: summary table and overlays")
    ap.add_argument("--runs", nargs="+", required=True, help="run labels <arc case>/<pool case>")
    ap.add_argument("--pools", nargs="+", required=True, help="pool.nc files, in the order of --runs")
    ap.add_argument("--table", required=True)
    ap.add_argument("--fusion", required=True)
    ap.add_argument("--depth-width", required=True)
    ap.add_argument("--extra", default=None,
                    help="CSV with melted area and flow-trend figures (header EXTRA_HEADER)")
    ap.add_argument("--markdown", default=None, help="the same as a Markdown table")
    ap.add_argument("--html", default=None,
                    help="the summary table as an HTML page (the workflow report shows it)")
    a = ap.parse_args(argv)
    if len(a.runs) != len(a.pools):
        ap.error("--runs and --pools must have the same length")
    datasets = []
    for p in a.pools:
        with xr.open_dataset(p) as ds:
            datasets.append(ds.load())
    write_table([run_summary(r, ds) for r, ds in zip(a.runs, datasets)], a.table)
    if a.html:
        write_text(a.html, csv_to_html(a.table, "Compare table: every run of the workflow"))
    plot_fusion_lines(a.runs, datasets, a.fusion)
    plot_depth_width(a.runs, datasets, a.depth_width)
    if a.extra:
        write_extra([run_extra(r, ds) for r, ds in zip(a.runs, datasets)], a.extra, a.markdown)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
