"""Snakemake wrapper: the robustness study's page (thesis_repro.jobs.pages.robustness_page_job)."""
from thesis_repro.jobs.pages import robustness_page_job

robustness_page_job(snakemake.config, snakemake.params.layout, snakemake.input.outcomes, snakemake.output.page,
                    snakemake.log[0])
