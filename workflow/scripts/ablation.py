"""Snakemake wrapper: tabulate and diff one switch's ablation (thesis_repro.jobs.ablation_diff_job)."""
from thesis_repro.jobs import ablation_diff_job, results_dir

ablation_diff_job(snakemake.config, snakemake.wildcards.switch, results_dir(snakemake.config), snakemake.log[0])
