"""Snakemake wrapper: reports/index.html (thesis_repro.jobs.report_job)."""
from thesis_repro.jobs import report_job, results_dir

report_job(snakemake.config, results_dir(snakemake.config), snakemake.output[0], snakemake.log[0])
