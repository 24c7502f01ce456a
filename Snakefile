# thesis-repro: reproduce W. S. Pope (1997) with `snakemake -j2`.
# Rules stay thin: all logic lives in the thesis_repro package (src/thesis_repro).
from pathlib import Path

configfile: str(Path(workflow.basedir) / "config" / "config.yaml")

include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/forensics.smk"
include: "workflow/rules/robustness.smk"
include: "workflow/rules/crate.smk"


localrules: all


rule all:
    input:
        ALL_RUNS,
        ALL_TABLES,
        DIFF_OUTPUTS,
        REPORT_OUTPUT,
        STUDY_OUTPUTS,
        RUN_CRATE,
    default_target: ROBUSTNESS is None


if ROBUSTNESS is not None:  # a robustness study (workflow/rules/robustness.smk) is the default target

    localrules: robustness

    rule robustness:
        input:
            ROBUSTNESS_OUTPUTS,
        default_target: True
