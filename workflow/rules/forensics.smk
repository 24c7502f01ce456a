# The forensic search of issue 16 (thesis_repro.studies.forensics): every declared candidate of
# config/forensics/*.yaml at every unexplained speed of its block, simulated as ordinary cases
# (tracked, NetCDF, run record) to results/forensics/runs/..., then ranked against the block's
# published cells with the diff's measure: results/forensics/{block}.csv and summary.json.
# Not part of the default target (about 2200 cases): `snakemake -j2 forensics`.
from thesis_repro.studies.forensics.cases import baseline_files, case_jobs
from thesis_repro.studies.forensics.loading import load_spaces
from thesis_repro.studies.forensics.ranking import output_files

# The shipped spaces need the thesis fidelity and the speeds and designs of their blocks: a
# workflow configuration without them (a small or corrected-only run) has no forensic search,
# said in one line; `snakemake forensics` then has nothing to do.
try:
    FORENSIC_SPACES = load_spaces(SETTINGS, runs=list(RUN_PLAN.titles)) if not RUN_PLAN.skipped else []
    FORENSIC_JOBS = case_jobs(FORENSIC_SPACES, RUN_PLAN.fidelity, baseline_files(SETTINGS, FORENSIC_SPACES))
except ConfigError as error:
    print(f"thesis-repro: no forensic search for this configuration: {error}", file=sys.stderr)
    FORENSIC_SPACES, FORENSIC_JOBS = [], []



# One job per group of whole trajectories (a candidate's window-only variants at one speed stay
# together, for the batched kernel). A case file's name is its candidate's id (a hash of its
# overrides): a changed candidate is a new file, and regrouping the jobs reruns nothing.
for forensic_index, forensic_paths in enumerate(FORENSIC_JOBS):

    rule:
        name:
            f"forensics_cases_{forensic_index}"
        output:
            forensic_records(forensic_paths),
        params:
            layout=JOB_LAYOUT,
        threads: 1
        resources:
            mem_mb=1100,  # as the simulation jobs (simulate.smk): the same case path
            runtime=forensic_runtime(forensic_paths),
        log:
            LAYOUT.log(f"forensics/cases{forensic_index}"),
        benchmark:
            LAYOUT.benchmark(f"forensics_cases/{forensic_index}")
        script:
            "../scripts/forensics_cases.py"


rule forensics_rank:
    input:
        [r for paths in FORENSIC_JOBS for r in forensic_records(paths)],
        RUN_PLAN.source,
    output:
        output_files(LAYOUT, FORENSIC_SPACES),
    params:
        layout=JOB_LAYOUT,
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    log:
        LAYOUT.log("forensics/rank"),
    benchmark:
        LAYOUT.benchmark("forensics_rank")
    script:
        "../scripts/forensics_rank.py"


rule forensics:
    input:
        rules.forensics_rank.output,
