"""Snakemake wrapper: the quirk ablation of one switch (thesis_repro.report.jobs.ablation_job)."""
from thesis_repro.report.jobs import ablation_job

ablation_job(snakemake.config, snakemake.wildcards.switch, snakemake.params.results, snakemake.log[0])
