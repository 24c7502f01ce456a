# Extra runs of the published tables' run configurations (config/published/runs.yaml,
# thesis_repro.reproduction.run_plan): every spec that is not a plain workflow run is a variant, simulated
# to results/runs/{fidelity}/{design}/{variant}/{rpm}.nc (with its run record {rpm}.json,
# the rule's output); identical configurations share one file. One job simulates up to cases_per_job speeds of one design and variant.
from thesis_repro.config.case import config_hash
from thesis_repro.reproduction.run_plan import build_plan

try:
    RUN_PLAN = build_plan(SETTINGS)
except ConfigError as error:
    sys.exit(f"thesis-repro: run configuration error: {error}")
if RUN_PLAN.skipped_line():  # published runs of other fidelities or designs: skipped, not refused
    print(f"thesis-repro: {RUN_PLAN.skipped_line()}", file=sys.stderr)

for variant_index, variant_job in enumerate(RUN_PLAN.variant_jobs(CASES_PER_JOB)):

    rule:
        name:
            f"simulate_variant_{variant_index}"
        output:
            [str(record_path(f"{RESULTS}/{path}")) for path in variant_job.paths],
        params:
            paths=list(variant_job.paths),
            config_hashes=[config_hash(case) for case in variant_job.cases],  # re-run when a spec changes
        log:
            f"{RESULTS}/logs/variants/{variant_job.fidelity}/{variant_job.design}/{variant_job.variant}/"
            f"job{variant_index}.log",
        script:
            "../scripts/simulate_variants.py"
