# The reproduction as a Workflow Run Crate (thesis_repro.provenance.run_crate, docs/provenance.md):
# ro-crate-metadata.json in the results directory (LAYOUT.run_crate), the last step of the
# default target, once every other output exists. It describes the workflow, every job (from Snakemake's own job records), every file
# of the results directory with its size and SHA-256 (referenced in place) and the diff.
# `thesis-repro crate RESULTS -o DIR|ZIP [--include-data]` writes the same crate elsewhere.
CRATE_LOG = LAYOUT.log("crate")
CRATE_BENCHMARK = LAYOUT.benchmark("crate")


rule run_crate:
    input:
        ALL_RUNS,
        ALL_TABLES,
        rules.diff.output,
        rules.report.output,
        STUDY_OUTPUTS,
    output:
        LAYOUT.run_crate,
    params:
        layout=JOB_LAYOUT,
        # the crate job's own log and benchmark are written while (after) it runs: not in the crate
        skip=[str(CRATE_LOG.relative_to(RESULTS)), str(CRATE_BENCHMARK.relative_to(RESULTS))],
        repository=workflow.basedir,  # the checkout whose Snakefile runs: the workflow the crate describes
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    log:
        CRATE_LOG,
    benchmark:
        CRATE_BENCHMARK
    script:
        "../scripts/crate.py"
