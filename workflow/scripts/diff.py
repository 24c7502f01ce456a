"""Snakemake wrapper: the diff against the published tables (thesis_repro.jobs.diff_job)."""
from thesis_repro.jobs import diff_job

diff_job(snakemake.config, snakemake.output.markdown, snakemake.output.json, snakemake.log[0])
