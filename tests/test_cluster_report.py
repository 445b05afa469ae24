"""The workflow on a cluster and its report: every rule declares threads, mem_mb and runtime;
a tiny workflow run through snakemake-executor-plugin-cluster-generic submits each job as its
own batch job carrying those resources (tests/cluster_submit.py stands in for sbatch and runs
the jobs on this machine); `snakemake --report` then builds one self-contained HTML file with
every figure and table of the run, each with its caption; the SLURM profile validates."""
from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
TINY_FEM = {"model": "fem", "mode": "flow", "numerics": {"end_time": 0.02},
            "surface_forces": {"law": "paper_table5", "sign": -1.0},
            "fem": {"geometry": "axisymmetric", "radius": 4.0e-3, "n_radial": 8, "n_depth": 4,
                    "radial_cell": 5.0e-4, "uniform_radius": 2.0e-3, "first_depth_cell": 5.0e-4},
            "output": {"snapshot_interval": 0.01, "metrics_interval": 0.01}}
RULE_FILES = [ROOT / "Snakefile", *sorted((ROOT / "rules").glob("*.smk"))]


def snakemake(*args, timeout=600) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=timeout)


def rule_blocks() -> dict[str, str]:
    """{rule name: its source text} of every rule in the Snakefile and rules/*.smk."""
    blocks = {}
    for path in RULE_FILES:
        text = path.read_text()
        heads = list(re.finditer(r"^(\s*)rule (\w+):", text, re.M))
        for k, m in enumerate(heads):
            end = heads[k + 1].start() if k + 1 < len(heads) else len(text)
            blocks[m.group(2)] = text[m.start():end]
    return blocks


def local_rules() -> set[str]:
    text = (ROOT / "Snakefile").read_text()
    m = re.search(r"^localrules:\s*(.+)$", text, re.M)
    return {r.strip() for r in m.group(1).split(",")} if m else set()


def test_every_rule_with_a_job_declares_threads_memory_and_runtime():
    blocks = rule_blocks()
    local = local_rules()
    assert {"all", "validate", "sweep", "paraview"} <= local
    assert {"arc", "pool", "plots", "compare", "validation_case", "process_map",
            "paraview_pool"} <= set(blocks)
    for name, src in blocks.items():
        if name in local:
            assert "shell:" not in src and "run:" not in src, f"local rule {name} runs a job"
            continue
        for key in ("threads:", "resources:", "mem_mb=", "runtime="):
            assert key in src, f"rule {name} declares no {key.rstrip(':=')}"


@pytest.mark.slow
def test_slurm_profile_validates_on_a_dry_run():
    res = snakemake("--profile", "profiles/slurm", "-n", "--nolock", timeout=300)
    assert res.returncode == 0, res.stderr[-3000:]
    assert "Using profile profiles/slurm" in res.stdout + res.stderr


@pytest.fixture(scope="module")
def cluster_run(tmp_path_factory):
    """A tiny workflow (a Gaussian arc on a flow-mode axisymmetric FEM pool) with its process
    map run through the cluster-generic executor, then its report."""
    pytest.importorskip("snakemake_executor_plugin_cluster_generic")
    tmp = tmp_path_factory.mktemp("cluster")
    cfg = tmp / "config.yaml"
    cfg.write_text(yaml.safe_dump({
        "results_dir": str(tmp / "results"),
        "arc_cases": {"g": {"model": "gaussian", "current_A": 200.0, "arc_length_m": 0.005}},
        "pool_cases": {"fem": TINY_FEM},
        "runs": [{"arc": "g", "pool": "fem"}]}))
    records = tmp / "jobs"
    submit = f"{sys.executable} {ROOT / 'tests' / 'cluster_submit.py'} {records}"
    run = snakemake("all", "sweep", "--executor", "cluster-generic",
                    "--cluster-generic-submit-cmd", submit, "--jobs", "2",
                    "--seconds-between-status-checks", "1", "--latency-wait", "30", "--quiet",
                    "--configfile", str(cfg))
    assert run.returncode == 0, run.stderr[-3000:]
    report = tmp / "report.html"
    rep = snakemake("all", "sweep", "--report", str(report), "--configfile", str(cfg))
    assert rep.returncode == 0, rep.stderr[-3000:]
    jobs = [json.loads(p.read_text()) for p in sorted(records.glob("*.json"))]
    return {"tmp": tmp, "jobs": jobs, "report": report}


@pytest.mark.slow
def test_cluster_jobs_are_separate_and_carry_their_resources(cluster_run):
    jobs = cluster_run["jobs"]
    rules = sorted(j["rule"] for j in jobs)
    # one batch job per rule instance; the target rule `all` stays local
    assert rules == sorted(["arc", "pool", "plots", "velocity", "compare", "process_map"]), rules
    assert len({j["jobid"] for j in jobs}) == len(jobs)
    blocks = rule_blocks()
    for j in jobs:
        res = j["resources"]
        assert res["mem_mb"] > 0 and res["runtime"] > 0, j
        assert j["threads"] >= 1
        declared = re.search(r"threads:\s*(\d+)", blocks[j["rule"]])
        if declared:
            assert j["threads"] == int(declared.group(1)), j
    assert next(j for j in jobs if j["rule"] == "arc")["threads"] == 2
    out = cluster_run["tmp"] / "results"
    for f in ("g/arc.nc", "g/fem/pool.nc", "g/fem/velocity.png", "compare/summary.html"):
        assert (out / f).exists(), f


@pytest.mark.slow
def test_report_holds_every_figure_and_table_with_its_caption(cluster_run):
    html = cluster_run["report"].read_text(errors="replace")
    assert 10_000 < len(html)
    for entry in ("arc_profiles.png", "temperature.png", "depth_width.png", "velocity.png",
                  "fusion_lines.png", "summary.html", "summary.csv", "summary_extra.csv",
                  "process_map.png", "arc_maxima.png", "sweep.html"):
        assert entry in html, entry
    for caption in ("Anode-surface profiles", "The compare table", "Fusion boundaries",
                    "Velocity [m s-1] of the liquid", "arcpool: TIG arc", "Process map of the sweep"):
        assert caption in html, caption
