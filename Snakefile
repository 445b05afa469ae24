# arcpool workflow: arc (stage 1) -> pool (stage 2) -> plots -> compare; validation targets.
#
#   snakemake --cores 2                      default workflow on configs/config.yaml
#   snakemake --cores 2 --configfile configs/quick.yaml
#   snakemake --cores 2 validate             every validation case -> results/validation/summary.csv
#   snakemake --cores 2 --forcerun pool      rerun one stage (and what depends on it)
#   snakemake --report results/report.html   self-contained HTML report of the finished workflow
#                                            (add the targets `all validate` to include the validation)
#   snakemake --profile profiles/slurm ...   the same jobs on a SLURM cluster (profiles/slurm)
#
# Each rule passes its case to the stage CLI as JSON through `params`, so editing one case
# in the config reruns only that case's chain (Snakemake's params rerun trigger); the
# package version is a param too, so a new arcpool release reruns everything.
import json
from pathlib import Path

from snakemake.utils import validate

import arc
import pool
from coupling.config import validate_config

configfile: "configs/config.yaml"


validate(config, "configs/schema.yaml")
validate_config(config)

RESULTS = config["results_dir"]
ARC_CASES = config["arc_cases"]
POOL_CASES = config["pool_cases"]
RUNS = [(r["arc"], r["pool"]) for r in config["runs"]]
NUMBA_THREADS = config["numba_threads"]
VERSION = f"arc {arc.__version__} pool {pool.__version__}"
VALIDATION_ROWS = []  # rows files appended by the included rules/*.smk
ENSEMBLES = config.get("ensembles")  # optional: seed groups (configs/ensemble.yaml)
ENSEMBLE_OUT = [f"{RESULTS}/compare/ensemble{s}" for s in
                (".csv", "_contrasts.csv", ".png", ".md")] if ENSEMBLES else []
REPORT_CAPTIONS = str(Path(workflow.basedir, "report"))  # rst captions of the report's entries

report: "report/workflow.rst"

# target rules: no job of their own (on a cluster they stay on the submitting machine)
localrules: all, validate, paper_validation, paraview, sweep

wildcard_constraints:
    arc="|".join(ARC_CASES),
    pool="|".join(POOL_CASES),


def case_json(table, key):
    return lambda w: json.dumps(table[getattr(w, key)], sort_keys=True)


def pool_runtime_min(case):
    """Wall-time request [min] of a pool job: the MPS flow pool of Table 5 took about 30 min
    on one core, a conduction pool or a FEM pool a few minutes; doubled and rounded up."""
    if case.get("model") == "fem":
        return 30
    return 120 if case.get("mode") == "flow" else 30


rule all:
    default_target: True
    input:
        [f"{RESULTS}/{a}/arc_profiles.png" for a in sorted({a for a, _ in RUNS})],
        [f"{RESULTS}/{a}/{p}/{name}" for a, p in RUNS
         for name in ("temperature.png", "depth_width.png")],
        [f"{RESULTS}/{a}/{p}/velocity.png" for a, p in RUNS
         if POOL_CASES[p].get("mode") == "flow"],
        f"{RESULTS}/compare/summary.csv",
        f"{RESULTS}/compare/summary_extra.csv",
        f"{RESULTS}/compare/summary.html",
        f"{RESULTS}/compare/fusion_lines.png",
        ENSEMBLE_OUT,


rule arc:
    output:
        nc=f"{RESULTS}/{{arc}}/arc.nc",
        png=report(f"{RESULTS}/{{arc}}/arc_profiles.png", category="Arc", subcategory="{arc}",
                   caption=REPORT_CAPTIONS + "/arc_profiles.rst"),
    params:
        case=case_json(ARC_CASES, "arc"),
        version=VERSION,
    log:
        f"{RESULTS}/logs/arc_{{arc}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/arc_{{arc}}.tsv"
    threads: 2
    resources:
        mem_mb=2000,
        runtime=lambda w: 60 if ARC_CASES[w.arc]["model"] == "fem" else 5,
    shell:
        "OMP_NUM_THREADS={threads} python -m arc --case-json {params.case:q} --case {wildcards.arc}"
        " --out {output.nc} --plot {output.png} > {log} 2>&1"  # log keeps the residual history


rule pool:
    input:
        arc=f"{RESULTS}/{{arc}}/arc.nc",
    output:
        nc=f"{RESULTS}/{{arc}}/{{pool}}/pool.nc",
    params:
        case=case_json(POOL_CASES, "pool"),
        version=VERSION,
    log:
        f"{RESULTS}/logs/pool_{{arc}}_{{pool}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/pool_{{arc}}_{{pool}}.tsv"
    threads: NUMBA_THREADS
    resources:
        mem_mb=2000,  # a few hundred MB measured (benchmarks/pool_*.tsv max_rss)
        runtime=lambda w: pool_runtime_min(POOL_CASES[w.pool]),
    shell:
        "NUMBA_NUM_THREADS={threads} python -m pool --case-json {params.case:q}"
        " --case {wildcards.pool} --arc {input.arc} --out {output.nc} --no-progress > {log} 2>&1"


rule plots:
    input:
        nc=f"{RESULTS}/{{arc}}/{{pool}}/pool.nc",
    output:
        temperature=report(f"{RESULTS}/{{arc}}/{{pool}}/temperature.png", category="Pool",
                           subcategory="{arc}/{pool}", caption=REPORT_CAPTIONS + "/temperature.rst"),
        depth_width=report(f"{RESULTS}/{{arc}}/{{pool}}/depth_width.png", category="Pool",
                           subcategory="{arc}/{pool}", caption=REPORT_CAPTIONS + "/depth_width.rst"),
    log:
        f"{RESULTS}/logs/plots_{{arc}}_{{pool}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/plots_{{arc}}_{{pool}}.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    shell:
        "python -m pool.post.plots {input.nc} --field {output.temperature}"
        " --history {output.depth_width} > {log} 2>&1"


rule velocity:
    # paper Fig. 16: velocity vectors of the liquid (flow-mode pools only)
    input:
        nc=f"{RESULTS}/{{arc}}/{{pool}}/pool.nc",
    output:
        velocity=report(f"{RESULTS}/{{arc}}/{{pool}}/velocity.png", category="Pool",
                        subcategory="{arc}/{pool}", caption=REPORT_CAPTIONS + "/velocity.rst"),
    log:
        f"{RESULTS}/logs/velocity_{{arc}}_{{pool}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/velocity_{{arc}}_{{pool}}.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    shell:
        "python -m pool.post.plots {input.nc} --velocity {output.velocity} > {log} 2>&1"


rule compare:
    input:
        pools=[f"{RESULTS}/{a}/{p}/pool.nc" for a, p in RUNS],
    output:
        table=report(f"{RESULTS}/compare/summary.csv", category="Compare",
                     caption=REPORT_CAPTIONS + "/compare_table.rst"),
        html=report(f"{RESULTS}/compare/summary.html", category="Compare",
                    caption=REPORT_CAPTIONS + "/compare_table.rst"),
        fusion=report(f"{RESULTS}/compare/fusion_lines.png", category="Compare",
                      caption=REPORT_CAPTIONS + "/fusion_lines.rst"),
        depth_width=report(f"{RESULTS}/compare/depth_width.png", category="Compare",
                           caption=REPORT_CAPTIONS + "/compare_depth_width.rst"),
        extra=report(f"{RESULTS}/compare/summary_extra.csv", category="Compare",
                     caption=REPORT_CAPTIONS + "/compare_extra.rst"),
        markdown=f"{RESULTS}/compare/summary_extra.md",
    params:
        runs=" ".join(f"{a}/{p}" for a, p in RUNS),
    log:
        f"{RESULTS}/logs/compare.log",
    benchmark:
        f"{RESULTS}/benchmarks/compare.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    shell:
        "python -m pool.post.compare --runs {params.runs} --pools {input.pools}"
        " --table {output.table} --fusion {output.fusion} --depth-width {output.depth_width}"
        " --extra {output.extra} --markdown {output.markdown} --html {output.html} > {log} 2>&1"


if ENSEMBLES:
    rule ensemble:
        # statistics over pool cases that differ only in their perturbation seed
        input:
            table=f"{RESULTS}/compare/summary.csv",
            extra=f"{RESULTS}/compare/summary_extra.csv",
        output:
            table=ENSEMBLE_OUT[0],
            contrasts=ENSEMBLE_OUT[1],
            figure=report(ENSEMBLE_OUT[2], category="Compare",
                          caption=REPORT_CAPTIONS + "/ensemble.rst"),
            markdown=ENSEMBLE_OUT[3],
        params:
            groups=" ".join(f"--group {g}=" + ",".join(p) for g, p in ENSEMBLES["groups"].items()),
            reference=(f"--reference {ENSEMBLES['reference']}" if "reference" in ENSEMBLES else ""),
        log:
            f"{RESULTS}/logs/ensemble.log",
        benchmark:
            f"{RESULTS}/benchmarks/ensemble.tsv"
        threads: 1
        resources:
            mem_mb=2000,
            runtime=10,
        shell:
            "python -m pool.post.ensemble --summary {input.table} --extra {input.extra}"
            " {params.groups} {params.reference} --table {output.table}"
            " --contrasts {output.contrasts} --figure {output.figure}"
            " --markdown {output.markdown} > {log} 2>&1"


for _rules in sorted(Path(workflow.basedir, "rules").glob("*.smk")):
    include: str(_rules)


rule validate:
    input:
        f"{RESULTS}/validation/summary.csv",
        f"{RESULTS}/validation/summary.html",
        "docs/validation.md",  # rules/docs.smk


rule validation_summary:
    input:
        VALIDATION_ROWS,
    output:
        report(f"{RESULTS}/validation/summary.csv", category="Validation",
               caption=REPORT_CAPTIONS + "/validation_table.rst"),
    log:
        f"{RESULTS}/logs/validation_summary.log",
    benchmark:
        f"{RESULTS}/benchmarks/validation_summary.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    run:
        from coupling.summary import merge_rows

        merge_rows(input, output[0])


rule validation_table:
    # the validation table as an HTML page for the report (it shows HTML inline)
    input:
        f"{RESULTS}/validation/summary.csv",
    output:
        report(f"{RESULTS}/validation/summary.html", category="Validation",
               caption=REPORT_CAPTIONS + "/validation_table.rst"),
    log:
        f"{RESULTS}/logs/validation_table.log",
    benchmark:
        f"{RESULTS}/benchmarks/validation_table.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    shell:
        "python -m pool.post.report_tables {input} {output} --title 'Validation table'"
        " > {log} 2>&1"
