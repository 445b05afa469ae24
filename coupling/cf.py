"""CF conventions of the project's NetCDF files (arc.nc, pool.nc): annotation and check.

Annotation (:func:`cf_annotate`, :func:`cf_encoding`), applied by the writers:

* ``Conventions = "CF-1.12"`` (the arc-fields/1 contract, DESIGN.md §3);
* the spatial coordinates get an ``axis`` attribute (CF §4): the arc's ``r`` X and ``z`` Z
  (``positive = "up"``: towards the cathode), the pool's ``x`` X and ``y`` Y (the height in
  the 2-D section); a numeric index coordinate without units (``iteration``, ``particle``)
  gets ``units = "1"`` and a ``long_name``; a text coordinate of a dimension (the arc's
  ``quantity`` names of the residual history) becomes the label variable
  ``<dimension>_label`` (CF §6.1: an auxiliary coordinate, not a coordinate variable);
* coordinates carry no ``_FillValue`` (CF §2.5.1: coordinates have no missing values), and
  text variables are written as character arrays (CF §2.2: CF-1.8 has no variable-length
  strings).

Check (:func:`check_cf`): the CF Checker (``cfchecker``, which needs the UDUNITS-2 library)
where it imports, otherwise checks made with cf-xarray. The CF Checker reads the CF standard
name, area type and region tables from the web by default; offline it is given empty tables,
which is exact for these files: they use no ``standard_name``, ``area_type`` or region name
(every variable has ``units`` and ``long_name``), and a file that did would fail the check.
cfchecker 4.1 implements the rules up to CF-1.8 and rejects the string "CF-1.12" as unknown;
the check runs the CF-1.8 rules on files that declare CF-1.12 and reports that mismatch as
a warning (CF-1.9 to 1.12 add no rule these files could break: they add no requirement on
units, coordinates or attributes used here).
"""
from __future__ import annotations

import io
import tempfile
from contextlib import redirect_stdout
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

CONVENTIONS = "CF-1.12"
CHECKED_VERSION = "CF-1.8"
"""The newest CF version whose rules cfchecker 4.1 implements."""

AXES = {"r": ("X", None), "z": ("Z", "up"), "x": ("X", None), "y": ("Y", None)}
INDEX_NAMES = {"iteration": "solver iteration (1 = first)", "particle": "particle index"}

_EMPTY_TABLES = {
    "standard_names": "<standard_name_table><version_number>0</version_number>"
                      "<last_modified>none</last_modified></standard_name_table>",
    "area_types": "<area_type_table><version_number>0</version_number><date>none</date>"
                  "</area_type_table>",
    "region_names": "<standard_region_list><version_number>0</version_number><date>none</date>"
                    "</standard_region_list>",
}


def cf_annotate(ds: xr.Dataset) -> xr.Dataset:
    """Add the CF attributes above to ``ds`` (existing ones are kept); returns the dataset
    (a new one where a text coordinate became a label variable)."""
    text_dims = [n for n in ds.dims if n in ds.coords and ds[n].dtype.kind in "OUS"]
    for name in text_dims:
        labels = ds[name].values.astype(str)
        ds = ds.drop_vars(name).assign_coords({f"{name}_label": (name, labels)})
        ds[f"{name}_label"].attrs["long_name"] = f"label of each {name}"
    ds.attrs.setdefault("Conventions", CONVENTIONS)
    for name, (axis, positive) in AXES.items():
        if name in ds.coords and ds[name].ndim == 1:
            ds[name].attrs.setdefault("axis", axis)
            if positive:
                ds[name].attrs.setdefault("positive", positive)
    for name, long_name in INDEX_NAMES.items():
        if name in ds.coords and np.issubdtype(ds[name].dtype, np.integer):
            ds[name].attrs.setdefault("units", "1")
            ds[name].attrs.setdefault("long_name", long_name)
    return ds


def cf_encoding(ds: xr.Dataset, encoding: dict | None = None) -> dict:
    """``encoding`` (per variable, for ``to_netcdf``) with no ``_FillValue`` on coordinates
    and text written as character arrays."""
    enc = {k: dict(v) for k, v in (encoding or {}).items()}
    for name in ds.coords:
        enc.setdefault(name, {})["_FillValue"] = None
    for name in list(ds.coords) + list(ds.data_vars):
        if ds[name].dtype.kind in "OUS":
            enc.setdefault(name, {})["dtype"] = "S1"
            enc[name].pop("_FillValue", None)
    return enc


@dataclass
class CFReport:
    """Result of :func:`check_cf`: which checker ran and its errors, warnings and notes."""
    path: str
    checker: str
    errors: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    info: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.errors


def _cfchecker_module():
    """The cfchecker module, or None where it (or its UDUNITS-2 library) is missing."""
    try:
        from cfchecker import cfchecks
    except (ImportError, OSError, FileNotFoundError):
        return None
    return cfchecks


def check_with_cfchecker(path, standard_names=None, area_types=None, region_names=None) -> CFReport:
    """Run the CF Checker on ``path`` against the CF-1.8 rules; the three tables default to
    empty ones (see the module docstring); pass a path or URL of the official table to use it."""
    cfchecks = _cfchecker_module()
    if cfchecks is None:
        raise ImportError("cfchecker (with the UDUNITS-2 library) is not available")
    declared = cfchecks.CFVersion(CONVENTIONS)
    if all(str(v) != str(declared) for v in cfchecks.cfVersions):
        cfchecks.cfVersions.append(declared)     # known as a name; checked with CF-1.8's rules
    with tempfile.TemporaryDirectory() as tmp:
        tables = {}
        for key, given in (("standard_names", standard_names), ("area_types", area_types),
                           ("region_names", region_names)):
            if given is None:
                given = Path(tmp, key + ".xml")
                given.write_text('<?xml version="1.0"?>\n' + _EMPTY_TABLES[key] + "\n")
            tables[key] = str(given)
        checker = cfchecks.CFChecker(cfStandardNamesXML=tables["standard_names"],
                                     cfAreaTypesXML=tables["area_types"],
                                     cfRegionNamesXML=tables["region_names"],
                                     version=cfchecks.CFVersion(CHECKED_VERSION), silent=True)
        report = CFReport(str(path), f"cfchecker {cfchecks.__version__} ({CHECKED_VERSION} rules)")
        try:
            with redirect_stdout(io.StringIO()):
                res = checker.checker(str(path))
        except Exception as exc:                # the checker itself fails on what it cannot read
            report.errors.append(f"cfchecker failed: {type(exc).__name__}: {exc}")
            return report
    for scope in [res["global"]] + list(res["variables"].values()):
        report.errors += list(scope.get("FATAL", [])) + list(scope.get("ERROR", []))
        report.warnings += list(scope.get("WARN", []))
        report.info += list(scope.get("INFO", []))
    return report


def check_with_cf_xarray(path) -> CFReport:
    """Checks made with cf-xarray where the CF Checker is not available: ``Conventions``
    names CF; every variable has ``units`` and ``standard_name`` or ``long_name``; cf-xarray
    finds an axis for every 1-D spatial coordinate; coordinates hold no missing values and are
    monotonic; no text variable is a variable-length string."""
    import cf_xarray  # noqa: F401  (registers the .cf accessor)

    report = CFReport(str(path), f"cf-xarray {cf_xarray.__version__}")
    with xr.open_dataset(path, decode_cf=False) as ds:
        conv = str(ds.attrs.get("Conventions", ""))
        if not any(c.startswith("CF-") for c in conv.replace(",", " ").split()):
            report.errors.append(f"global attribute Conventions is {conv!r}: names no CF version")
        axes = ds.cf.axes
        for name in ds.variables:
            v = ds[name]
            if v.dtype.kind == "O":
                report.errors.append(f"{name}: variable-length string (not in CF-1.8)")
            if v.dtype.kind in "SU":
                continue
            if "units" not in v.attrs:
                report.warnings.append(f"{name}: no units attribute")
            if "long_name" not in v.attrs and "standard_name" not in v.attrs:
                report.warnings.append(f"{name}: no standard_name or long_name")
        for name in ds.coords:
            c = ds[name]
            if "_FillValue" in c.attrs:
                report.errors.append(f"coordinate {name}: has a _FillValue (CF 2.5.1)")
            if c.ndim == 1 and c.dtype.kind in "fi" and c.size > 1:
                d = np.diff(np.asarray(c.values, np.float64))
                if not (np.all(d > 0) or np.all(d < 0)):
                    report.errors.append(f"coordinate {name}: not strictly monotonic (CF 5)")
            if name in AXES and not any(name in v for v in axes.values()):
                report.errors.append(f"coordinate {name}: cf-xarray finds no axis for it")
    return report


def check_cf(path) -> CFReport:
    """The CF Checker's report on ``path`` where it is available, cf-xarray's otherwise."""
    if _cfchecker_module() is not None:
        return check_with_cfchecker(path)
    return check_with_cf_xarray(path)


def main(argv=None) -> int:
    import argparse

    ap = argparse.ArgumentParser(prog="python -m coupling.cf",
                                 description="CF check of arc.nc / pool.nc files")
    ap.add_argument("files", nargs="+")
    ap.add_argument("--cf-xarray", action="store_true", help="use the cf-xarray checks")
    a = ap.parse_args(argv)
    bad = 0
    for f in a.files:
        r = check_with_cf_xarray(f) if a.cf_xarray else check_cf(f)
        print(f"{f}: {r.checker}: {len(r.errors)} errors, {len(r.warnings)} warnings, "
              f"{len(r.info)} notes")
        for kind, msgs in (("ERROR", r.errors), ("WARN", r.warnings), ("INFO", r.info)):
            for m in msgs:
                print(f"  {kind}: {m}")
        bad += not r.ok
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
