"""The process-map sweep: configs/sweep.yaml plans its 4 x 3 FEM arcs and both pools on each
through the workflow's own rules, and pool.post.sweep joins each run's arc.nc and pool.nc into
the sweep table and figures with the numbers of those files (the compare table's measures)."""
from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import pytest
import xarray as xr
import yaml

from arc.gaussian import GaussianArcParams, solve_gaussian_arc
from coupling.adapter import ArcSurfaceLoad
from coupling.contract import write_arc_fields
from pool.fem.run import run_weld
from pool.io.config import PoolCase
from pool.post import sweep

ROOT = Path(__file__).resolve().parents[1]
FEM = {"model": "fem", "mode": "flow", "numerics": {"end_time": 0.03},
       "fem": {"geometry": "axisymmetric", "radius": 4.0e-3, "n_radial": 8, "n_depth": 4,
               "radial_cell": 5.0e-4, "uniform_radius": 2.0e-3, "first_depth_cell": 5.0e-4},
       "output": {"snapshot_interval": 0.03, "metrics_interval": 0.01}}


def test_sweep_config_covers_the_process_window_with_the_workflow_rules(tmp_path):
    with open(ROOT / "configs" / "sweep.yaml") as f:
        c = yaml.safe_load(f)
    arcs = c["arc_cases"].values()
    currents = sorted({a["current_A"] for a in arcs})
    lengths = sorted({a["arc_length_m"] for a in arcs})
    assert len(currents) >= 4 and currents[0] == 150.0 and currents[-1] == 300.0
    assert len(lengths) >= 3 and lengths[0] == 0.003 and lengths[-1] == 0.010
    assert all(a["model"] == "fem" for a in arcs)
    signs = {c["pool_cases"][r["pool"]]["surface_forces"]["sign"] for r in c["runs"]}
    assert signs == {-1.0, 1.0}
    c["results_dir"] = str(tmp_path / "results")
    cfg = tmp_path / "sweep.yaml"
    cfg.write_text(yaml.safe_dump(c))
    res = subprocess.run([sys.executable, "-m", "snakemake", "-n", "sweep", "--configfile", str(cfg)],
                         cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]
    counts = dict(line.split() for line in res.stdout.splitlines()
                  if len(line.split()) == 2 and line.split()[1].isdigit())
    n_arcs = len(currents) * len(lengths)
    assert counts["arc"] == str(n_arcs) and counts["pool"] == str(2 * n_arcs), counts
    assert counts["process_map"] == "1"


def test_sweep_table_joins_each_pool_with_its_arc(tmp_path):
    arcs, pools, runs = [], [], []
    for current in (150.0, 250.0):
        name = f"g{current:.0f}"
        arc = write_arc_fields(solve_gaussian_arc(GaussianArcParams(current_A=current)),
                               tmp_path / name / "arc.nc")
        case = PoolCase.from_dict(FEM)
        load = ArcSurfaceLoad.from_file(arc, x_arc=0.0, y_surface=0.0,
                                        x_extent=(-case.fem.radius, case.fem.radius))
        pool = tmp_path / name / "p" / "pool.nc"
        run_weld(case, load, pool, progress=False)
        arcs.append(str(arc))
        pools.append(str(pool))
        runs.append(f"{name}/p")
    out = {k: tmp_path / "map" / f for k, f in (("table", "sweep.csv"), ("map", "map.png"),
                                                ("maxima", "maxima.png"), ("html", "sweep.html"))}
    assert sweep.main(["--runs", *runs, "--pools", *pools, "--arcs", *arcs, "--table",
                       str(out["table"]), "--process-map", str(out["map"]), "--arc-maxima",
                       str(out["maxima"]), "--html", str(out["html"])]) == 0
    with open(out["table"]) as f:
        rows = list(csv.DictReader(f))
    assert [float(r["current_A"]) for r in rows] == [150.0, 250.0]
    for r, pool in zip(rows, pools):
        with xr.open_dataset(pool) as ds:
            assert float(r["depth_m"]) == pytest.approx(float(ds.fusion_depth[-1]), rel=1e-5)
            assert float(r["width_m"]) == pytest.approx(float(ds.fusion_width[-1]), rel=1e-5)
        assert float(r["arc_length_m"]) == 0.005 and r["pool_model"] == "fem-axisymmetric"
    # more current, more heat into the same plate in the same time: no smaller peak
    assert float(rows[1]["pool_T_max_K"]) > float(rows[0]["pool_T_max_K"])
    assert out["map"].stat().st_size > 0 and out["maxima"].stat().st_size > 0
    assert "g250/p" in out["html"].read_text()
