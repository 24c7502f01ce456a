"""Snakemake wrapper: one evaluation job of the robustness study (thesis_repro.jobs.robustness)."""
from thesis_repro.jobs.robustness import robustness_evaluation_job

robustness_evaluation_job(snakemake.config, int(snakemake.params.job), snakemake.output[0], snakemake.log[0])
