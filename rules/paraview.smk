# ParaView output: every run's pool.nc snapshots and every arc's arc.nc as VTU files (one per
# snapshot), a PVD collection (physical time) and an XDMF time series, converted from the
# NetCDF files (the contract), so the models' time loops write nothing extra. Included by the
# Snakefile (it globs rules/*.smk); uses RESULTS and RUNS defined there.
#
#   python3 -m snakemake --cores 2 paraview      then open <run>/paraview/pool.pvd (or .xdmf)

rule paraview_arc:
    input:
        f"{RESULTS}/{{arc}}/arc.nc",
    output:
        directory(f"{RESULTS}/{{arc}}/paraview"),
    log:
        f"{RESULTS}/logs/paraview_{{arc}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/paraview_{{arc}}.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    shell:
        "python -m arc.vtk_output {input} {output} > {log} 2>&1"


rule paraview_pool:
    input:
        f"{RESULTS}/{{arc}}/{{pool}}/pool.nc",
    output:
        directory(f"{RESULTS}/{{arc}}/{{pool}}/paraview"),
    log:
        f"{RESULTS}/logs/paraview_{{arc}}_{{pool}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/paraview_{{arc}}_{{pool}}.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    shell:
        "python -m pool.io.vtk_series {input} {output} > {log} 2>&1"


rule paraview:
    input:
        [f"{RESULTS}/{a}/paraview" for a in sorted({a for a, _ in RUNS})],
        [f"{RESULTS}/{a}/{p}/paraview" for a, p in RUNS],
