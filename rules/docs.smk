# Generated documentation pages (coupling.docs). Included by the Snakefile (it globs
# rules/*.smk); uses RESULTS defined there.
#
#   snakemake --cores 1 docs        docs/config.md from configs/schema.yaml and the code defaults
#   snakemake --cores 2 validate    also writes docs/validation.md from the validation summary
#
# docs/config.md is committed; rerun `docs` after changing the schema or a default
# (tests/test_docs.py fails while the committed page is stale).


def config_reference_inputs():
    """The code's own defaults and descriptions of the keys the schema leaves without them."""
    import dataclasses

    from arc.fem.settings import SPEC
    from arc.gaussian import GaussianArcParams
    from coupling.docs import NAME, code_defaults
    from pool.io.config import PoolCase

    defaults = code_defaults(PoolCase().to_dict(), dataclasses.asdict(GaussianArcParams()),
                             {k: v[1] for k, v in SPEC.items()})
    descriptions = {f"arc_cases.{NAME}.fem.{k}": v[3] for k, v in SPEC.items()}
    return defaults, descriptions


rule docs:
    input:
        schema="configs/schema.yaml",
    output:
        "docs/config.md",
    log:
        f"{RESULTS}/logs/docs_config.log",
    benchmark:
        f"{RESULTS}/benchmarks/docs_config.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    run:
        from coupling.docs import write_config_reference

        defaults, descriptions = config_reference_inputs()
        write_config_reference(input.schema, output[0], defaults, descriptions)
        Path(log[0]).write_text(f"{output[0]}: {len(defaults)} code defaults\n")


rule validation_page:
    input:
        f"{RESULTS}/validation/summary.csv",
    output:
        "docs/validation.md",
    log:
        f"{RESULTS}/logs/docs_validation.log",
    benchmark:
        f"{RESULTS}/benchmarks/docs_validation.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    shell:
        "python -m coupling.docs validation-page --summary {input} --out {output} > {log} 2>&1"


rule compare_page:
    input:
        f"{RESULTS}/compare/summary.csv",
    output:
        "docs/compare.md",
    log:
        f"{RESULTS}/logs/docs_compare.log",
    benchmark:
        f"{RESULTS}/benchmarks/docs_compare.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    shell:
        "python -m coupling.docs compare-page --summary {input} --out {output} > {log} 2>&1"
