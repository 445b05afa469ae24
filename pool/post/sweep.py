"""Process map of a current x arc-length sweep: table and figures from the runs' files.

``python -m pool.post.sweep --runs A/P ... --pools a/P/pool.nc ... --arcs a/arc.nc ...
--table sweep.csv --process-map process_map.png --arc-maxima arc_maxima.png [--html sweep.html]``

Every number is read back from the stage outputs, not from the config: the arc's current
[A] and arc length [m] are global attributes of its ``arc.nc`` (arc-fields/1), its maxima
the ``max_*_max`` attributes of the FEM arc (arc.fem.sampling: the largest plasma temperature
[K] and gas speed [m s-1] in the arc domain, the largest anode heat flux [W m-2], current
density [A m-2] and pressure [Pa]; ``nan`` for a Gaussian arc, which writes none) and the
scalars ``arc_voltage`` [V] and ``anode_power`` [W]; the pool's fusion-zone depth and
width [m] at the end of the run and its peak temperature [K] come from
:func:`pool.post.compare.run_summary` (the compare table's columns, so the two tables agree),
and the σ law from the pool case recorded in ``pool.nc`` (``case_json``: law and sign of
dσ/dT).

The process map draws fusion depth and width [mm] against current [A], one curve per
(arc length, σ law); the arc-maxima figure draws the arc's maxima against current, one curve
per arc length.
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import xarray as xr

from coupling.figures import pyplot, save_figure
from coupling.summary import write_csv, write_text

from .compare import run_summary
from .report_tables import csv_to_html

HEADER = ("run", "arc_case", "pool_case", "current_A", "arc_length_m", "sigma_law",
          "dsigma_dT_sign", "arc_voltage_V", "anode_power_W", "arc_T_max_K", "arc_v_max_m_s",
          "anode_q_max_W_m2", "anode_J_max_A_m2", "anode_P_max_Pa", "depth_m", "width_m",
          "depth_over_width", "pool_T_max_K", "energy_error", "pool_model")
TEXT_COLUMNS = ("run", "arc_case", "pool_case", "sigma_law", "pool_model")

ARC_MAXIMA = (("arc_T_max_K", "max_T_max", "plasma temperature [kK]", 1e-3),
              ("arc_v_max_m_s", "max_v_max", "gas speed [m s$^{-1}$]", 1.0),
              ("anode_q_max_W_m2", "max_q_max", "anode heat flux [MW m$^{-2}$]", 1e-6),
              ("anode_J_max_A_m2", "max_J_max", "anode current density [MA m$^{-2}$]", 1e-6),
              ("anode_P_max_Pa", "max_P_max", "anode pressure [Pa]", 1.0),
              ("arc_voltage_V", None, "arc voltage [V]", 1.0))
"""(column, arc.nc attribute or None for a scalar variable, axis label, scale to the label's unit)."""


def arc_row(ds: xr.Dataset) -> dict:
    """The current, arc length and maxima of one arc.nc (arc-fields/1)."""
    row = {"current_A": float(ds.attrs["current_A"]), "arc_length_m": float(ds.attrs["arc_length_m"])}
    for column, attr, _, _ in ARC_MAXIMA:
        if attr is not None:
            row[column] = float(ds.attrs.get(attr, math.nan))
    row["arc_voltage_V"] = float(ds["arc_voltage"]) if "arc_voltage" in ds else math.nan
    row["anode_power_W"] = float(ds["anode_power"]) if "anode_power" in ds else math.nan
    return row


def sigma_law(ds: xr.Dataset) -> tuple[str, float]:
    """(law, sign of dσ/dT) of the pool case recorded in a pool.nc (``case_json``)."""
    case = json.loads(ds.attrs.get("case_json", "{}"))
    forces = case.get("surface_forces", {})
    return str(forces.get("law", "")), float(forces.get("sign", math.nan))


def sweep_rows(runs: list[str], pools: list[xr.Dataset], arcs: dict[str, xr.Dataset]) -> list[dict]:
    """One row per run: the arc's row (by the run's arc case) joined with the pool's summary."""
    rows = []
    for run, ds in zip(runs, pools):
        s = run_summary(run, ds)
        if s["arc_case"] not in arcs:
            raise ValueError(f"run {run!r}: no arc.nc given for arc case {s['arc_case']!r}")
        law, sign = sigma_law(ds)
        row = {"run": run, "arc_case": s["arc_case"], "pool_case": s["pool_case"],
               "sigma_law": law, "dsigma_dT_sign": sign, "depth_m": s["depth_m"],
               "width_m": s["width_m"], "depth_over_width": s["depth_over_width"],
               "pool_T_max_K": s["max_T_K"], "energy_error": s["energy_error"],
               "pool_model": s["pool_model"]}
        row.update(arc_row(arcs[s["arc_case"]]))
        rows.append(row)
    rows.sort(key=lambda r: (r["pool_case"], r["arc_length_m"], r["current_A"]))
    return rows


def write_table(rows: list[dict], path) -> Path:
    return write_csv(path, HEADER, [[r[h] if h in TEXT_COLUMNS else f"{r[h]:.6g}" for h in HEADER]
                                    for r in rows])


def _sign_label(sign: float) -> str:
    return {-1.0: r"d$\sigma$/dT < 0", 1.0: r"d$\sigma$/dT > 0"}.get(sign, f"sign {sign:g}")


def plot_process_map(rows: list[dict], path) -> None:
    """Fusion depth and width [mm] against current [A]: one curve per (arc length, σ law);
    colour = arc length, solid = dσ/dT < 0, dashed = dσ/dT > 0."""
    plt = pyplot()
    lengths = sorted({r["arc_length_m"] for r in rows})
    laws = sorted({(r["sigma_law"], r["dsigma_dT_sign"]) for r in rows})
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), sharex=True)
    for i, length in enumerate(lengths):
        for law, sign in laws:
            sel = sorted((r for r in rows if r["arc_length_m"] == length
                          and (r["sigma_law"], r["dsigma_dT_sign"]) == (law, sign)),
                         key=lambda r: r["current_A"])
            if not sel:
                continue
            current = [r["current_A"] for r in sel]
            ls = "--" if sign > 0 else "-"
            label = f"{1e3 * length:g} mm, {law} {_sign_label(sign)}"
            for ax, key in zip(axes, ("depth_m", "width_m")):
                ax.plot(current, [1e3 * r[key] for r in sel], ls=ls, marker="o", color=f"C{i}",
                        lw=1.8, label=label)
    axes[0].set_ylabel("fusion depth [mm]")
    axes[1].set_ylabel("fusion width [mm]")
    for ax in axes:
        ax.set_xlabel("arc current [A]")
        ax.grid(alpha=0.3)
    axes[1].legend(fontsize=7, title="arc length, σ law", title_fontsize=8)
    models = ", ".join(sorted({r["pool_model"] for r in rows}))
    fig.suptitle(f"Process map: fusion zone at the end of welding ({models})")
    fig.tight_layout()
    save_figure(fig, path, dpi=130)
    plt.close(fig)


def plot_arc_maxima(rows: list[dict], path) -> None:
    """The arc's maxima against current [A], one curve per arc length (each arc once)."""
    plt = pyplot()
    arcs = {r["arc_case"]: r for r in rows}
    lengths = sorted({r["arc_length_m"] for r in arcs.values()})
    fig, axes = plt.subplots(2, 3, figsize=(11, 6), sharex=True)
    for ax, (column, _, label, scale) in zip(axes.flat, ARC_MAXIMA):
        for i, length in enumerate(lengths):
            sel = sorted((r for r in arcs.values() if r["arc_length_m"] == length),
                         key=lambda r: r["current_A"])
            ax.plot([r["current_A"] for r in sel], [scale * r[column] for r in sel], marker="o",
                    color=f"C{i}", lw=1.8, label=f"{1e3 * length:g} mm")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("arc current [A]")
    axes.flat[0].legend(fontsize=8, title="arc length", title_fontsize=8)
    fig.suptitle("Arc maxima against current")
    fig.tight_layout()
    save_figure(fig, path, dpi=130)
    plt.close(fig)


def _load(path) -> xr.Dataset:
    with xr.open_dataset(path) as ds:
        return ds.load()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pool.post.sweep",
                                 description="process map of a current x arc-length sweep")
    ap.add_argument("--runs", nargs="+", required=True, help="run labels <arc case>/<pool case>")
    ap.add_argument("--pools", nargs="+", required=True, help="pool.nc files, in the order of --runs")
    ap.add_argument("--arcs", nargs="+", required=True,
                    help="arc.nc files; each one's case is the name of its folder")
    ap.add_argument("--table", required=True, help="sweep table (CSV, header HEADER)")
    ap.add_argument("--process-map", required=True, help="figure: depth and width against current")
    ap.add_argument("--arc-maxima", required=True, help="figure: arc maxima against current")
    ap.add_argument("--html", default=None, help="the sweep table as an HTML page")
    a = ap.parse_args(argv)
    if len(a.runs) != len(a.pools):
        ap.error("--runs and --pools must have the same length")
    arcs = {Path(p).parent.name: _load(p) for p in a.arcs}
    rows = sweep_rows(a.runs, [_load(p) for p in a.pools], arcs)
    write_table(rows, a.table)
    plot_process_map(rows, a.process_map)
    plot_arc_maxima(rows, a.arc_maxima)
    if a.html:
        write_text(a.html, csv_to_html(a.table, "Process-map sweep"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
