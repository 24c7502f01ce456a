# thesis-repro: reproduce W. S. Pope (1997) with `snakemake -j2`.
# Rules stay thin: all logic lives in the thesis_repro package (src/thesis_repro).
from pathlib import Path

configfile: str(Path(workflow.basedir) / "config" / "config.yaml")

include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"


rule all:
    input:
        ALL_RUNS,
    default_target: True
