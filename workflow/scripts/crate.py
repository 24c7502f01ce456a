"""Snakemake wrapper: the run crate of the results (thesis_repro.jobs.crate.crate_job)."""
from thesis_repro.jobs.crate import crate_job

crate_job(snakemake.config, snakemake.params.layout, snakemake.params.skip, snakemake.params.repository,
          snakemake.log[0])
