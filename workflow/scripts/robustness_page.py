"""Snakemake wrapper: the robustness study's page (thesis_repro.jobs.robustness_page_job)."""
from thesis_repro.jobs import robustness_page_job

robustness_page_job(snakemake.config, snakemake.input.outcomes, snakemake.output[0], snakemake.log[0])
