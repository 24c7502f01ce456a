"""Snakemake wrapper: simulate some cases of one switch's ablation (thesis_repro.jobs.ablation_cases_job)."""
from thesis_repro.jobs import ablation_cases_job, results_dir

ablation_cases_job(snakemake.config, snakemake.params.switch, results_dir(snakemake.config), snakemake.params.paths,
                   snakemake.log[0])
