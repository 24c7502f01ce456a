"""Snakemake wrapper: simulate the speeds of one rule job (thesis_repro.runner)."""
import sys

from thesis_repro.runner import load_config, prepare_cases, run_cases

config = load_config(snakemake.config.get("configfile", "config/config.yaml"), overrides=snakemake.config)
cases = prepare_cases(config, snakemake.wildcards.design, snakemake.wildcards.fidelity, snakemake.params.speeds)
with open(snakemake.log[0], "w") as log:
    run_cases(cases, list(snakemake.output), log=log)
