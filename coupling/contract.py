"""The ``arc-fields/1`` NetCDF contract between stage 1 (arc) and stage 2 (pool).

One file per arc case, written with xarray (netCDF4 engine), CF-1.12 attributes, SI units.

Coordinates
    ``r`` [m], 0 on the arc axis; ``z`` [m], 0 on the anode (workpiece) surface, positive
    towards the cathode. Both regularly spaced and increasing.

Fields on ``(z, r)`` (a full arc model writes all of them; a surface-only model such as
the Gaussian arc writes none and says so with the global attribute
``surface_only = 1`` and ``omitted_fields`` listing them; such a file may also omit a
scalar it does not model, e.g. ``radiated_power``, if ``omitted_fields`` names it)
    ``temperature`` [K], ``velocity_r`` and ``velocity_z`` [m s-1], ``pressure`` [Pa, gauge],
    ``current_density_r`` and ``current_density_z`` [A m-2], ``electric_potential`` [V],
    ``magnetic_flux_density_theta`` [T].

Anode-surface profiles on ``r``
    ``anode_heat_flux`` [W m-2] (total into the workpiece) and its parts (any variables
    named ``anode_heat_flux_<part>`` [W m-2]), ``anode_current_density`` [A m-2],
    ``anode_pressure`` [Pa], ``anode_shear_stress`` [Pa] (radial, positive outwards).

Scalars
    ``arc_voltage`` [V], ``arc_power`` [W], ``anode_power`` [W], ``radiated_power`` [W];
    the solver's convergence record (``converged`` attribute, optional ``residual_history``).

Global attributes
    ``contract = "arc-fields/1"``, ``Conventions = "CF-1.12"``, ``current_A``,
    ``arc_length_m``, ``gas``, ``cathode_tip_angle_deg``, ``gas_flow_lpm``, ``arc_model``,
    ``source`` (package and version), ``history``.

:func:`write_arc_fields` writes a dataset after checking it (atomically: temporary name,
then rename), with the CF attributes and encoding of :mod:`coupling.cf` (``axis`` on ``r``
and ``z``, no ``_FillValue`` on coordinates, text as character arrays).
:func:`validate_arc_fields` is what the adapter calls on a file it did not write; it raises
:class:`ContractError` naming the first problem found.
"""
from __future__ import annotations

import os
import tempfile
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import xarray as xr

from .cf import cf_annotate, cf_encoding

CONTRACT = "arc-fields/1"

FIELDS = {
    "temperature": ("K", "plasma temperature"),
    "velocity_r": ("m s-1", "radial gas velocity"),
    "velocity_z": ("m s-1", "axial gas velocity (positive towards the cathode)"),
    "pressure": ("Pa", "gauge pressure"),
    "current_density_r": ("A m-2", "radial current density"),
    "current_density_z": ("A m-2", "axial current density"),
    "electric_potential": ("V", "electric potential (0 on the anode)"),
    "magnetic_flux_density_theta": ("T", "azimuthal magnetic flux density"),
}

PROFILES = {
    "anode_heat_flux": ("W m-2", "total heat flux into the workpiece"),
    "anode_current_density": ("A m-2", "current density into the workpiece"),
    "anode_pressure": ("Pa", "gauge pressure on the workpiece surface"),
    "anode_shear_stress": ("Pa", "radial shear stress of the gas on the workpiece surface"),
}

SCALARS = {
    "arc_voltage": ("V", "arc voltage"),
    "arc_power": ("W", "electrical power of the arc, I V"),
    "anode_power": ("W", "heat flux into the workpiece integrated over its surface"),
    "radiated_power": ("W", "power radiated by the plasma"),
}

REQUIRED_ATTRS = ("current_A", "arc_length_m", "gas", "cathode_tip_angle_deg", "gas_flow_lpm",
                  "arc_model", "source", "history")


class ContractError(ValueError):
    """An arc-fields file (or dataset) does not honour the arc-fields/1 contract."""


def _check_units(ds: xr.Dataset, name: str, units: str) -> None:
    got = ds[name].attrs.get("units")
    if got != units:
        raise ContractError(f"variable '{name}' has units {got!r}, the contract requires {units!r}")


def _check_finite(ds: xr.Dataset, name: str) -> None:
    values = np.asarray(ds[name].values, dtype=np.float64)
    bad = ~np.isfinite(values)
    if bad.any():
        raise ContractError(f"variable '{name}' has {int(bad.sum())} non-finite value(s)")


def _check_coordinate(ds: xr.Dataset, name: str) -> np.ndarray:
    if name not in ds.coords:
        raise ContractError(f"coordinate '{name}' is missing")
    _check_units(ds, name, "m")
    c = np.asarray(ds[name].values, dtype=np.float64)
    if c.ndim != 1 or c.size < 2:
        raise ContractError(f"coordinate '{name}' must be 1-D with at least 2 points")
    if not np.all(np.isfinite(c)):
        raise ContractError(f"coordinate '{name}' has non-finite values")
    d = np.diff(c)
    if np.any(d <= 0):
        raise ContractError(f"coordinate '{name}' must increase strictly")
    if not np.allclose(d, d[0], rtol=1e-6, atol=0.0):
        raise ContractError(f"coordinate '{name}' must be regularly spaced")
    if c[0] < -1e-12 * abs(d[0]):
        raise ContractError(f"coordinate '{name}' starts below 0 ({c[0]!r} m)")
    return c


def is_surface_only(ds: xr.Dataset) -> bool:
    return bool(int(ds.attrs.get("surface_only", 0)))


def validate_arc_fields(ds: xr.Dataset) -> xr.Dataset:
    """Check ``ds`` against arc-fields/1; return it unchanged or raise :class:`ContractError`."""
    contract = ds.attrs.get("contract")
    if contract != CONTRACT:
        raise ContractError(f"attribute 'contract' is {contract!r}, expected {CONTRACT!r}")
    for a in REQUIRED_ATTRS:
        if a not in ds.attrs:
            raise ContractError(f"global attribute '{a}' is missing")
    _check_coordinate(ds, "r")
    omitted = str(ds.attrs.get("omitted_fields", "")).split()
    if is_surface_only(ds):
        missing_decl = [f for f in FIELDS if f not in ds and f not in omitted]
        if missing_decl:
            raise ContractError(f"surface-only file neither has nor declares omitted: {missing_decl}")
    else:
        _check_coordinate(ds, "z")
    for name, (units, _) in FIELDS.items():
        if name not in ds:
            if is_surface_only(ds):
                continue
            raise ContractError(f"field '{name}' is missing")
        if ds[name].dims != ("z", "r"):
            raise ContractError(f"field '{name}' has dims {ds[name].dims}, expected ('z', 'r')")
        _check_units(ds, name, units)
        _check_finite(ds, name)
    for name, (units, _) in PROFILES.items():
        if name not in ds:
            raise ContractError(f"anode profile '{name}' is missing")
        if ds[name].dims != ("r",):
            raise ContractError(f"anode profile '{name}' has dims {ds[name].dims}, expected ('r',)")
        _check_units(ds, name, units)
        _check_finite(ds, name)
    for name in ds.data_vars:
        if name.startswith("anode_heat_flux_"):
            _check_units(ds, name, "W m-2")
            _check_finite(ds, name)
    for name, (units, _) in SCALARS.items():
        if name not in ds:
            if is_surface_only(ds) and name in omitted:
                continue
            raise ContractError(f"scalar '{name}' is missing")
        if ds[name].ndim != 0:
            raise ContractError(f"scalar '{name}' must be 0-D")
        _check_units(ds, name, units)
        _check_finite(ds, name)
    return ds


def annotate(ds: xr.Dataset) -> xr.Dataset:
    """Fill in ``units``/``long_name`` of the contract's variables where a writer left them out."""
    for table in (FIELDS, PROFILES, SCALARS):
        for name, (units, long_name) in table.items():
            if name in ds:
                ds[name].attrs.setdefault("units", units)
                ds[name].attrs.setdefault("long_name", long_name)
    for c, ln in (("r", "radial distance from the arc axis"),
                  ("z", "height above the anode surface")):
        if c in ds.coords:
            ds[c].attrs.setdefault("units", "m")
            ds[c].attrs.setdefault("long_name", ln)
    ds.attrs.setdefault("Conventions", "CF-1.12")
    ds.attrs["contract"] = CONTRACT
    return cf_annotate(ds)                  # axis attributes, index units (coupling.cf)


def write_arc_fields(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Validate ``ds`` and write it to ``path`` atomically (netCDF4 engine, zlib level 4)."""
    ds = annotate(ds.copy())
    stamp = datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    ds.attrs["history"] = (str(ds.attrs.get("history", "")) + f"\n{stamp} written by arcpool").strip()
    validate_arc_fields(ds)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    encoding = cf_encoding(ds, {v: {"zlib": True, "complevel": 4} for v in ds.data_vars
                                if ds[v].ndim > 0})
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".part", dir=path.parent)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return path


def open_arc_fields(path: str | os.PathLike) -> xr.Dataset:
    """Open, load into memory and validate an arc-fields/1 file."""
    path = Path(path)
    if not path.exists():
        raise ContractError(f"arc-fields file {str(path)!r} does not exist")
    try:
        with xr.open_dataset(path, engine="netcdf4") as f:
            ds = f.load()
    except (OSError, ValueError) as exc:
        raise ContractError(f"{str(path)!r} is not a readable NetCDF file: {exc}") from exc
    return validate_arc_fields(ds)
