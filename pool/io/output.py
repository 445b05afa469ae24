"""``pool.nc``: particle snapshots and time series of a pool run (xarray, netCDF4 engine).

Layout (CF-1.12 attributes, SI units, every variable with ``units`` and ``long_name``):

* dims ``time`` (snapshots, every ``output.snapshot_interval``), ``particle``,
  ``metric_time`` (records, every ``output.metrics_interval``);
* on (time, particle): ``x``, ``y`` [m], ``temperature`` [K], ``enthalpy`` [J m-3],
  ``liquid_fraction`` [1] (= 1 − γ, Eq. 14), ``kind`` (int8, pool.numerics.particles kinds);
  flow mode adds ``vx``, ``vy`` [m s-1] and ``pressure`` [Pa];
* on (particle): ``max_liquid_fraction`` [1] and ``peak_temperature`` [K] (fusion boundary:
  the largest extent of melting each particle has seen), ``receives_arc`` (int8),
  ``surface_area`` [m² per m depth] (Eq. 12), ``anode_heat_flux`` [W m-2];
* on (metric_time): ``pool_depth``, ``pool_width`` [m], ``melted_area`` [m2 per m depth],
  ``max_temperature`` [K], ``fusion_depth``, ``fusion_width``, ``fusion_area``,
  ``heat_input_power`` [W m-1], ``energy_in``, ``energy_radiated``, ``energy_convected``, ``energy_evaporated``,
  ``energy_stored``, ``energy_balance_error`` [J m-1], ``energy_balance_relative_error`` [1];
  flow mode adds ``max_speed``, ``surface_radial_velocity`` [m s-1], ``n_fluid``, ``n_spatter`` [1],
  ``time_step`` [s], ``surface_load_coverage`` [1] and ``skin_radial_velocity`` [m s-1];
* on (metric_time, surface_bin), the DESIGN.md §8 surface profiles (:mod:`pool.run.measures`):
  ``surface_velocity_profile`` [m s-1] (surface-tangential, outward positive; NaN without
  liquid in the bin, and everywhere in conduction mode) and ``surface_temperature_profile``
  [K], each record the time mean over the interval since the previous record (NaN at
  t = 0); coordinate ``surface_bin`` [m], the bin centres of distance |x| from the arc axis.

Global attributes: ``Conventions``, ``title``, ``source``, ``history``, ``pool_model``
(``"mps"``: this particle pool; DESIGN.md §8), ``mode``, ``status``
("completed" or "diverged: ..."), ``time_step_s``, ``conduction_time_step_limit_s``,
``n_steps``, ``wall_time_s``, ``particle_spacing_m``, ``case_json`` (the full case).

The file is written to ``<name>.part`` and renamed, so an interrupted run never leaves a
file that looks complete. :func:`write_dataset_atomic` (this file and the FEM pool's) adds the
CF attributes and encoding of :mod:`coupling.cf`: ``axis`` on the grid coordinates ``x``
(X) and ``y`` (Y), ``units = "1"`` on the ``particle`` index, no ``_FillValue`` on
coordinates (``python -m coupling.cf pool.nc`` checks a file).
"""
from __future__ import annotations

import json
import os
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import xarray as xr

from coupling.cf import cf_annotate, cf_encoding

from .. import __version__

_SNAP = {
    "x": ("m", "particle x position (0 on the plate mid-width / arc axis)"),
    "y": ("m", "particle y position (0 on the initial top surface, negative inside)"),
    "temperature": ("K", "temperature (paper Eq. 9)"),
    "enthalpy": ("J m-3", "enthalpy per unit volume (paper Eq. 8), reference 0 K"),
    "liquid_fraction": ("1", "liquid fraction 1 - gamma (paper Eq. 14, sign corrected)"),
    "kind": ("1", "particle kind: 0 fluid, 1 solid, 2 wall, 3 dummy (fluid if liquid fraction >= 0.5)"),
}
_SNAP_FLOW = {   # flow mode only (pool.scheme.weld)
    "vx": ("m s-1", "particle velocity, x component"),
    "vy": ("m s-1", "particle velocity, y component"),
    "pressure": ("Pa", "particle pressure (gauge; Dirichlet arc pressure on the outermost surface)"),
}
_FINAL = {
    "max_liquid_fraction": ("1", "largest liquid fraction reached (fusion boundary)"),
    "peak_temperature": ("K", "largest temperature reached"),
    "receives_arc": ("1", "1 where the particle receives the arc heat flux"),
    "surface_area": ("m2 m-1", "exposed surface per unit depth (paper Eq. 12, 2-D)"),
    "anode_heat_flux": ("W m-2", "arc heat flux applied to the particle"),
}
_MET = {
    "pool_depth": ("m", "melt depth: max over columns of sum(liquid fraction) * l0"),
    "pool_width": ("m", "melt width: max over rows of sum(liquid fraction) * l0"),
    "melted_area": ("m2 m-1", "melted cross-section: sum(liquid fraction) * l0^2"),
    "max_temperature": ("K", "largest particle temperature"),
    "fusion_depth": ("m", "fusion-zone depth (from max liquid fraction)"),
    "fusion_width": ("m", "fusion-zone width (from max liquid fraction)"),
    "fusion_area": ("m2 m-1", "fusion-zone cross-section (from max liquid fraction)"),
    "heat_input_power": ("W m-1", "arc power into the plate per unit depth"),
    "energy_in": ("J m-1", "cumulative arc heat input per unit depth"),
    "energy_radiated": ("J m-1", "cumulative radiation loss (paper Eq. 11)"),
    "energy_convected": ("J m-1", "cumulative convection loss (paper Eq. 13)"),
    "energy_evaporated": ("J m-1", "cumulative evaporation heat loss (surface.evaporation; "
                                   "0 with the paper's 'none')"),
    "energy_stored": ("J m-1", "sum (h - h0) V over the material particles"),
    "energy_balance_error": ("J m-1", "energy_in - radiated - convected - evaporated - stored"),
    "energy_balance_relative_error": ("1", "energy_balance_error / energy_in"),
}
_MET_FLOW = {    # flow mode only (pool.scheme.weld)
    "max_speed": ("m s-1", "largest fluid-particle speed"),
    "surface_radial_velocity": ("m s-1", "mean sign(x) u_x over the outermost liquid surface "
                                         "particles under the arc (> 0 outward flow, < 0 inward)"),
    "n_fluid": ("1", "number of fluid (liquid) particles"),
    "n_spatter": ("1", "number of detached liquid particles stopped and frozen in place (spatter)"),
    "time_step": ("s", "last time step of the adaptive flow-mode step"),
    "skin_radial_velocity": ("m s-1", "mean sign(x) u_x over the moving liquid within the top "
                                      "3 particle layers (> 0 outward flow, < 0 inward)"),
    "surface_load_coverage": ("1", "fraction of the liquid top-surface particles that carry the "
                                   "surface loads (outermost, in the liquid body, under the arc)"),
}
_PROFILE = {     # DESIGN.md §8 surface profiles (pool.run.measures), both modes
    "surface_velocity_profile": ("m s-1", "surface-tangential velocity of the liquid within "
                                          "1.5 l0 of the top surface, sign(x) u_x (> 0 outward), "
                                          "time mean over the interval since the previous record, "
                                          "per bin of |x|"),
    "surface_temperature_profile": ("K", "temperature of the material within 1.5 l0 of the top "
                                         "surface, time mean over the interval since the "
                                         "previous record, per bin of |x|"),
}
POOL_MODEL = "mps"
"""The ``pool_model`` attribute of this model's pool.nc (DESIGN.md §8)."""


def to_dataset(res) -> xr.Dataset:
    s, m, f = res.snapshots, res.metrics, res.final
    data = {}
    snap_vars = {**_SNAP, **{k: v for k, v in _SNAP_FLOW.items() if k in s}}
    for k, (u, ln) in snap_vars.items():
        arr = np.asarray(s[k])
        data[k] = (("time", "particle"), arr.astype(np.int8) if k == "kind" else arr.astype(np.float64),
                   {"units": u, "long_name": ln})
    for k, (u, ln) in _FINAL.items():
        arr = np.asarray(f[k])
        data[k] = (("particle",), arr.astype(np.int8) if k == "receives_arc" else arr.astype(np.float64),
                   {"units": u, "long_name": ln})
    for k, (u, ln) in {**_MET, **{k: v for k, v in _MET_FLOW.items() if k in m}}.items():
        data[k] = (("metric_time",), np.asarray(m[k], dtype=np.float64), {"units": u, "long_name": ln})
    edges = getattr(res, "surface_bin_edges", None)
    profiles = edges is not None and all(k in m for k in _PROFILE)
    if profiles:
        nb = len(edges) - 1
        for k, (u, ln) in _PROFILE.items():
            arr = np.asarray(m[k], dtype=np.float64).reshape(-1, nb)
            data[k] = (("metric_time", "surface_bin"), arr, {"units": u, "long_name": ln})
    n = np.asarray(f["x"]).shape[0]
    coords = {
        "time": ("time", np.asarray(s["time"], float), {"units": "s", "long_name": "snapshot time"}),
        "metric_time": ("metric_time", np.asarray(m["time"], float), {"units": "s", "long_name": "metrics time"}),
        "particle": ("particle", np.arange(n, dtype=np.int64), {"long_name": "particle index"}),
    }
    if profiles:
        e = np.asarray(edges, dtype=np.float64)
        coords["surface_bin"] = ("surface_bin", 0.5 * (e[1:] + e[:-1]),
                                 {"units": "m", "long_name": "surface bin centre: distance |x| "
                                  "from the arc axis along the initial surface",
                                  "bin_width_m": float(e[1] - e[0])})
    now = datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    attrs = {
        "Conventions": "CF-1.12",
        "title": "arcpool thermal MPS weld pool",
        "source": f"arcpool {__version__} pool.run",
        "pool_model": POOL_MODEL,
        "history": f"{now} written by pool.io.output.write_pool_nc",
        "mode": res.case.mode,
        "status": res.status,
        "time_step_s": float(res.dt),   # flow mode: the mean of the adaptive steps
        "conduction_time_step_limit_s": float(res.dt_conduction),
        "n_steps": int(res.n_steps),
        "wall_time_s": float(res.wall_time),
        "particle_spacing_m": float(res.case.plate.spacing),
        "case_json": json.dumps(res.case.to_dict()),
        "geometry": "2-D plate cross-section, quantities per unit depth",
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def write_pool_nc(path, res) -> Path:
    """Write ``res`` (a :class:`pool.run.result.PoolResult`) to ``path`` atomically."""
    ds = to_dataset(res)
    return write_dataset_atomic(ds, path, [k for k in (*_SNAP, *_SNAP_FLOW) if k in ds])


def write_dataset_atomic(ds: xr.Dataset, path, compressed=()) -> Path:
    """Write ``ds`` to ``path`` through ``<path>.part`` and a rename, so that an interrupted
    write never leaves a file that looks complete; the variables ``compressed`` get zlib."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    ds = cf_annotate(ds.copy())             # CF axis attributes, index units (coupling.cf)
    enc = cf_encoding(ds, {k: {"zlib": True, "complevel": 4, "shuffle": True} for k in compressed})
    tmp = path.with_name(path.name + ".part")
    try:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=enc)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path
