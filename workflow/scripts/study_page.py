"""Snakemake wrapper: the design grid's study page (thesis_repro.jobs.pages.study_page_job)."""
from thesis_repro.jobs.pages import study_page_job

study_page_job(snakemake.config, snakemake.params.layout, snakemake.output.page, snakemake.output.table,
               snakemake.output.best, snakemake.log[0])
