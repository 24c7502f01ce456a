"""Snakemake wrapper: tabulate and diff one switch's ablation (thesis_repro.jobs.tables.ablation_diff_job)."""
from thesis_repro.jobs.tables import ablation_diff_job

ablation_diff_job(snakemake.config, snakemake.params.layout, snakemake.params.switch, snakemake.log[0])
