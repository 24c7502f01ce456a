"""Snakemake wrapper: the robustness study's page (thesis_repro.jobs.pages.robustness_page_job)."""
from thesis_repro.jobs.pages import robustness_page_job

robustness_page_job(snakemake.config, snakemake.input.outcomes, snakemake.output[0], snakemake.log[0])
