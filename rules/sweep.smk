# Process-map sweep (configs/sweep.yaml): its arc and pool cases are ordinary cases of the
# config, run by the Snakefile's `arc` and `pool` rules; this rule reads their files back and
# draws the process map. Included by the Snakefile (it globs rules/*.smk); uses RESULTS,
# RUNS and REPORT_CAPTIONS defined there.
#
#   python3 -m snakemake --cores 2 --configfile configs/sweep.yaml sweep
#
# Any config can ask for it (the map then has as many points as the config has currents).

SWEEP_DIR = f"{RESULTS}/process_map"


rule process_map:
    input:
        arcs=[f"{RESULTS}/{a}/arc.nc" for a in sorted({a for a, _ in RUNS})],
        pools=[f"{RESULTS}/{a}/{p}/pool.nc" for a, p in RUNS],
    output:
        table=report(f"{SWEEP_DIR}/sweep.csv", caption=REPORT_CAPTIONS + "/sweep_table.rst",
                     category="Process-map sweep"),
        html=report(f"{SWEEP_DIR}/sweep.html", caption=REPORT_CAPTIONS + "/sweep_table.rst",
                    category="Process-map sweep"),
        process_map=report(f"{SWEEP_DIR}/process_map.png",
                           caption=REPORT_CAPTIONS + "/process_map.rst",
                           category="Process-map sweep"),
        arc_maxima=report(f"{SWEEP_DIR}/arc_maxima.png",
                          caption=REPORT_CAPTIONS + "/arc_maxima.rst",
                          category="Process-map sweep"),
    params:
        runs=" ".join(f"{a}/{p}" for a, p in RUNS),
    log:
        f"{RESULTS}/logs/process_map.log",
    benchmark:
        f"{RESULTS}/benchmarks/process_map.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    shell:
        "python -m pool.post.sweep --runs {params.runs} --pools {input.pools} --arcs {input.arcs}"
        " --table {output.table} --html {output.html} --process-map {output.process_map}"
        " --arc-maxima {output.arc_maxima} > {log} 2>&1"


rule sweep:
    input:
        rules.process_map.output,
