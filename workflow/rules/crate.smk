# The reproduction as a Workflow Run Crate (thesis_repro.provenance.run_crate, docs/provenance.md):
# {RESULTS}/ro-crate-metadata.json, the last step of the default target, once every other output
# exists. It describes the workflow, every job (from Snakemake's own job records), every file
# of the results directory with its size and SHA-256 (referenced in place) and the diff.
# `thesis-repro crate RESULTS -o DIR|ZIP [--include-data]` writes the same crate elsewhere.
RUN_CRATE = f"{RESULTS}/ro-crate-metadata.json"
CRATE_LOG = f"{RESULTS}/logs/crate.log"
CRATE_BENCHMARK = f"{RESULTS}/benchmarks/crate.tsv"


rule run_crate:
    input:
        ALL_RUNS,
        ALL_TABLES,
        DIFF_OUTPUTS,
        REPORT_OUTPUT,
        STUDY_OUTPUTS,
    output:
        RUN_CRATE,
    params:
        # the crate job's own log and benchmark are written while (after) it runs: not in the crate
        skip=[os.path.relpath(CRATE_LOG, RESULTS), os.path.relpath(CRATE_BENCHMARK, RESULTS)],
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
