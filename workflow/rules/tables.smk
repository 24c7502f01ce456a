# Per-case statistics gathered into one table per fidelity and design (thesis_repro.reproduction.band_tables):
# results/tables/{fidelity}/{design}.csv, .peaks.csv and .nc; and the diff against the
# published tables (thesis_repro.reproduction.diff): results/diff.md and results/diff.json.
# One job per fidelity tabulates the statistics of all its cases: the simulation jobs computed
# them and put them in the run records ({rpm}.json), so the job reads those, not the 516 case
# files again (a case file whose record lacks them, e.g. written before, is read and analysed).
from thesis_repro.reproduction.published import default_directory as published_directory
from thesis_repro.storage.layout import run_file

TABLE_FILES = {
    fidelity: {design: [run_file(fidelity, design, rpm) for rpm in SETTINGS.speeds_rpm]
               + RUN_PLAN.variant_files(fidelity, design) for design in SETTINGS.designs}
    for fidelity in SETTINGS.fidelities
}


ALL_TABLES = [path for fidelity in SETTINGS.fidelities for path in table_outputs(fidelity)]


rule design_tables:
    input:
        lambda wildcards: [LAYOUT.path(file) for files in TABLE_FILES[wildcards.fidelity].values() for file in files],
        records=lambda wildcards: [record_path(LAYOUT.path(file))
                                   for files in TABLE_FILES[wildcards.fidelity].values() for file in files],
    output:
        table_outputs("{fidelity}"),
    params:
        files=lambda wildcards: TABLE_FILES[wildcards.fidelity],
        layout=JOB_LAYOUT,
    threads: 1
    resources:  # measured 263 MB, 6 s (results/benchmarks/, docs/cluster.md)
        mem_mb=1000,
        runtime=5,
    log:
        LAYOUT.log("tables/{fidelity}"),
    benchmark:
        LAYOUT.benchmark("design_tables/{fidelity}")
    script:
        "../scripts/design_tables.py"


rule diff:
    input:
        [] if RUN_PLAN.skipped else table_outputs(RUN_PLAN.fidelity),
        # the run records of the plain runs: a diverged case's error is shown beside its block
        [] if RUN_PLAN.skipped else [record_path(LAYOUT.path(file))
                                     for files in TABLE_FILES.get(RUN_PLAN.fidelity, {}).values() for file in files],
        runs=RUN_PLAN.source,
        published=sorted(str(p) for p in published_directory().glob("table*.csv")),
    output:
        markdown=LAYOUT.diff_markdown,
        json=LAYOUT.diff_json,
    params:
        layout=JOB_LAYOUT,
    threads: 1
    resources:  # measured 294 MB, 5 s (results/benchmarks/, docs/cluster.md)
        mem_mb=1000,
        runtime=5,
    log:
        LAYOUT.log("diff"),
    benchmark:
        LAYOUT.benchmark("diff")
    script:
        "../scripts/diff.py"
