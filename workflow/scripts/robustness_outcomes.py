"""Snakemake wrapper: the robustness study's outcomes (thesis_repro.jobs.robustness.robustness_outcomes_job)."""
from thesis_repro.jobs.robustness import robustness_outcomes_job

robustness_outcomes_job(snakemake.config, list(snakemake.input.evaluations), snakemake.input.rk4,
                        snakemake.output.table, snakemake.output.outcomes, snakemake.log[0])
