# Every case the workflow simulates (plain runs, the published tables' variant runs, the
# ablation's cases) in full lane batches of one kernel family, packed across speeds, designs,
# variants and ablation cases, the batches shared among about 2 x cores jobs
# (thesis_repro.scheduling.case_batches; at most about max_cases_per_job cases a job: the
# profiles set it), so that a job's start-up is a small fraction of its work. Outputs stay one
# case file {rpm}.nc and run record {rpm}.json per case (a diverged case: a status-only case
# file). The job gets its cases and batches from the head's plan (params.plan), never re-plans.
from thesis_repro.scheduling import batch_priority, batch_runtime_minutes

for batch in CASE_BATCHES:

    rule:
        name:
            batch.name
        output:
            case_outputs(batch.files),
        params:
            cases_sha256=batch.fingerprint,  # re-run the family's jobs when a case's configuration changes
            plan=batch.plan,  # the cases and kernel batches (an object: not a parameter Snakemake compares)
        threads: 1  # the kernel is single-threaded; two jobs share the two cores under -j2
        priority: batch_priority(batch, CASE_BATCHES)  # the longest simulation jobs first
        resources:
            # measured peak RSS of the job's script (results/benchmarks/simulate/): 306-559 MB for
            # the full reproduction's jobs of 25-60 cases, plus Snakemake inside the allocation
            # 300 MB, plus 25 % (docs/cluster.md)
            mem_mb=1100,
            # the job's RK4 step bound at 2 µs/step (3x the measured 0.67) + 60 s start-up
            runtime=batch_runtime_minutes(batch),
        log:
            LAYOUT.log(f"simulate/{batch.name}"),
        benchmark:
            LAYOUT.benchmark(f"simulate/{batch.name}")
        script:
            "../scripts/simulate.py"
