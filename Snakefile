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
        rules.diff.output,
        rules.report.output,
        STUDY_OUTPUTS,
        rules.run_crate.output,
    default_target: ROBUSTNESS is None


if ROBUSTNESS is not None:  # a robustness study (workflow/rules/robustness.smk) is the default target

    localrules: robustness

    rule robustness:
        input:
            rules.robustness_page.output,
            rules.robustness_outcomes.output,
        default_target: True
