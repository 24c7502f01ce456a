"""Snakemake wrapper: the diff against the published tables (thesis_repro.jobs.tables.diff_job)."""
from thesis_repro.jobs.tables import diff_job

diff_job(snakemake.config, snakemake.params.layout, snakemake.output.markdown, snakemake.output.json, snakemake.log[0])
