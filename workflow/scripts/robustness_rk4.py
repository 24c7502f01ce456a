"""Snakemake wrapper: the robustness study's RK4 check (thesis_repro.jobs.robustness.robustness_rk4_job)."""
from thesis_repro.jobs.robustness import robustness_rk4_job

robustness_rk4_job(snakemake.config, snakemake.output[0], snakemake.log[0])
