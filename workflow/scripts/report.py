"""Snakemake wrapper: reports/index.html (thesis_repro.jobs.pages.report_job)."""
from thesis_repro.jobs.pages import report_job

report_job(snakemake.config, snakemake.params.layout, snakemake.output[0], snakemake.log[0])
