# Every validation case: one wildcard rule over the table below. Included by the Snakefile (it
# globs rules/*.smk); uses RESULTS, VERSION and VALIDATION_ROWS defined there.
#
# A case runs `python -m <module> --out-dir {RESULTS}/validation <arguments>` and writes
# {RESULTS}/validation/rows/<case>.csv and {RESULTS}/validation/<case>.png (contact_angle
# also its finer grid's figure, contact_angle_fine.png); its log and Snakemake timing go to
# logs/ and benchmarks/. Columns: module, arguments, threads (the cores the job takes;
# NUMBA_NUM_THREADS and OMP_NUM_THREADS are set to it unless the case sets its own in `env`),
# env.
#
# * FEM arc (stage 1) against Delgado-Alvarez et al. 2021 and Hsu et al. 1983, and the
#   Gaussian arc's calibration rows (its parameters are set from the same correlations);
# * the thermal MPS pool: the paper's §3.1 slab (Table 1) against the Fourier series at 26x26,
#   51x51 and 101x101 particles, one-phase Stefan melting against the Neumann solution at
#   50/100/200 particles;
# * the paper's thermal suite (Saso et al. 2015, §3): §3.2 radiation + convection cooling vs
#   scikit-fem, §3.3 thermal cavity at Ra 1e3/1e4/1e5 vs de Vahl Davis (1983) (Ra 1e3 and 1e5
#   also at coarser resolutions, rows tagged _n<N>; the untagged rows are 51 x 51), §3.4
#   freezing vs Neumann and a scikit-fem enthalpy solution;
# * the MPS flow core: hydrostatic tank, dam break (Martin & Moyce 1952) and the dam break
#   with a documented release (Lobovsky et al. 2014);
# * surface forces: Laplace pressure of a relaxing drop (Eqs. 16-20) at L/l0 = 32, 40, 48, 64;
#   the thermocapillary return flow of a shallow layer (Eqs. 21-22) at h/l0 = 12, 16 for both
#   signs of dsigma/dT (two processes); the static contact angle on a flat wall for 60, 90,
#   120 degrees from above and below the set angle, at 30 x 15 and at 50 x 25;
# * the FEM pool (pool.fem): de Vahl Davis cavity, lid-driven cavity, thermocapillary Stokes
#   layer, one-phase Stefan melting, axisymmetric Gaussian-flux conduction and axisymmetric
#   Hagen-Poiseuille flow on the product's loop (pool.fem.run.run_case), one thread each
#   (single-core SuperLU solves), and the FEM weld pool's consistency rows (mushy-zone
#   constant x 10, step tolerance halved, mesh refined).

# (in the order of the rows in summary.csv)
VALIDATION_CASES = {
    "arc_200A_10mm": ("arc.validation", "--cases arc_200A_10mm --rows-name arc_200A_10mm", 2, ""),
    "arc_200A_5mm": ("arc.validation", "--cases arc_200A_5mm --rows-name arc_200A_5mm", 2, ""),
    "arc_gaussian_200A_5mm": ("arc.validation",
                              "--cases arc_gaussian_200A_5mm --rows-name arc_gaussian_200A_5mm",
                              1, ""),
    "fem_cavity": ("pool.validation.fem_cavity", "", 1, ""),
    "fem_lid_cavity": ("pool.validation.fem_lid_cavity", "", 1, ""),
    "fem_thermocapillary": ("pool.validation.fem_thermocapillary", "", 1, ""),
    "fem_stefan": ("pool.validation.fem_stefan", "", 1, ""),
    "fem_conduction_axisym": ("pool.validation.fem_conduction_axisym", "", 1, ""),
    "fem_poiseuille": ("pool.validation.fem_poiseuille", "", 1, ""),
    "fem_weld_sensitivity": ("pool.validation.fem_weld_sensitivity", "--no-progress", 1, ""),
    "hydrostatic": ("pool.validation.hydrostatic", "", 1, ""),
    "dam_break": ("pool.validation.dam_break", "", 1, ""),
    "dam_break_lobovsky": ("pool.validation.dam_break_lobovsky", "", 1, ""),
    "cooling_3_2": ("pool.validation.cooling_3_2", "", 1, ""),
    "cavity_Ra1e3": ("pool.validation.cavity_3_3", "--Ra 1e3 --n 21 31 41 51", 1, ""),
    "cavity_Ra1e4": ("pool.validation.cavity_3_3", "--Ra 1e4", 1, ""),
    "cavity_Ra1e5": ("pool.validation.cavity_3_3",
                     "--Ra 1e5 --n 31 41 51 --tau-end 0.25 --avg-fraction 0.4", 1, ""),
    "freezing_3_4": ("pool.validation.freezing_3_4", "", 1, ""),
    "laplace_pressure": ("pool.validation.laplace_pressure", "", 1, ""),
    "thermocapillary": ("pool.validation.thermocapillary", "--jobs {threads}", 2, "NUMBA_NUM_THREADS=1"),
    "contact_angle": ("pool.validation.contact_angle", "", 1, ""),
    "slab_conduction": ("pool.validation.slab_conduction", "", 1, ""),
    "stefan_melting": ("pool.validation.stefan_melting", "", 1, ""),
}
# the paper's §3 suite (Saso et al. 2015): §3.1 is the slab
PAPER_VALIDATION_CASES = ["slab_conduction", "cooling_3_2", "cavity_Ra1e3", "cavity_Ra1e4",
                          "cavity_Ra1e5", "freezing_3_4"]


def validation_environment(case, threads):
    """The thread settings of a case's command (table above) for the ``threads`` it got."""
    env = VALIDATION_CASES[case][3]
    return env or f"NUMBA_NUM_THREADS={threads} OMP_NUM_THREADS={threads}"


rule validation_case:
    output:
        rows=f"{RESULTS}/validation/rows/{{case}}.csv",
        fig=report(f"{RESULTS}/validation/{{case}}.png", category="Validation",
                   subcategory="{case}", caption=REPORT_CAPTIONS + "/validation_case.rst"),
    wildcard_constraints:
        case="|".join(VALIDATION_CASES),
    params:
        module=lambda w: VALIDATION_CASES[w.case][0],
        args=lambda w, threads: VALIDATION_CASES[w.case][1].format(threads=threads),
        env=lambda w, threads: validation_environment(w.case, threads),
        version=VERSION,
    log:
        f"{RESULTS}/logs/validation_{{case}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/validation_{{case}}.tsv"
    threads: lambda w: VALIDATION_CASES[w.case][2]
    resources:
        mem_mb=2000,  # under 700 MB measured (benchmarks/validation_*.tsv max_rss)
        runtime=60,   # the longest case took 22 min on 2 cores
    shell:
        "{params.env} python -m {params.module} --out-dir {RESULTS}/validation {params.args}"
        " > {log} 2>&1"


rule paper_validation:
    input:
        [f"{RESULTS}/validation/rows/{case}.csv" for case in PAPER_VALIDATION_CASES],

VALIDATION_ROWS.extend(f"{RESULTS}/validation/rows/{case}.csv" for case in VALIDATION_CASES)
