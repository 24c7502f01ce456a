# The robustness and sensitivity study (docs/robustness.md), active only when the configuration has
# a `robustness` section (config/studies/robustness.yaml): then its page is the default target (rule
# robustness in the Snakefile: an included file cannot set it), and the thesis reproduction runs only
# when asked for (`snakemake all`). Ordinary jobs, so the Slurm profile
# spreads them: `jobs` evaluation jobs (the steady state of their share of the samples), one RK4
# check, the outcomes (refused when RK4 and the steady state disagree), the page.
import math

from thesis_repro.config.robustness import robustness_study
from thesis_repro.report.robustness_page import robustness_page_file

try:
    ROBUSTNESS = robustness_study(SETTINGS)  # its cross-field checks, before any job
except ConfigError as error:
    sys.exit(f"thesis-repro: configuration error: {error}")

#: measured 2.3 s per sample (all designs x speeds) on a quiet 2-core machine and 7-14 s under a load
#: average of 20 (docs/robustness.md): the runtime asked per evaluation job allows 15 s
ROBUSTNESS_SECONDS_PER_SAMPLE = 15.0

if ROBUSTNESS is not None:
    rule robustness_evaluation:
        output:
            LAYOUT.robustness_evaluation("{job}"),
        params:
            job=lambda wildcards: int(wildcards.job),
            # re-run when what the evaluation depends on changes (not the RK4 check's settings)
            study={k: v for k, v in SETTINGS.robustness.items() if k in ("fidelity", "sampler", "parameters", "jobs")},
        wildcard_constraints:
            job=r"\d+",
        threads: 1
        resources:  # measured 557-667 MB (docs/robustness.md)
            mem_mb=1000,
            runtime=math.ceil(ROBUSTNESS.n_samples / ROBUSTNESS.jobs * ROBUSTNESS_SECONDS_PER_SAMPLE / 60) + 2,
        log:
            LAYOUT.log("robustness/evaluation_{job}"),
        benchmark:
            LAYOUT.benchmark("robustness/evaluation_{job}")
        script:
            "../scripts/robustness_evaluation.py"

    rule robustness_rk4:
        output:
            check=LAYOUT.robustness_rk4,
        params:
            study={k: v for k, v in SETTINGS.robustness.items() if k in ("fidelity", "sampler", "parameters",
                                                                           "rk4_check")},
        threads: 1
        resources:  # measured 681 MB, 778 s for 8 cases under a load average of 20 (docs/robustness.md)
            mem_mb=1500,
            runtime=30,
        log:
            LAYOUT.log("robustness/rk4_check"),
        benchmark:
            LAYOUT.benchmark("robustness/rk4_check")
        script:
            "../scripts/robustness_rk4.py"

    rule robustness_outcomes:
        input:
            evaluations=[LAYOUT.robustness_evaluation(job) for job in range(ROBUSTNESS.jobs)],
            rk4=rules.robustness_rk4.output.check,
        output:
            table=LAYOUT.robustness_table,
            outcomes=LAYOUT.robustness_outcomes,
        threads: 1
        resources:
            mem_mb=1000,
            runtime=5,
        log:
            LAYOUT.log("robustness/outcomes"),
        benchmark:
            LAYOUT.benchmark("robustness/outcomes")
        script:
            "../scripts/robustness_outcomes.py"

    rule robustness_page:
        input:
            outcomes=rules.robustness_outcomes.output.outcomes,
            templates=template_files(),
        output:
            page=robustness_page_file(SETTINGS),
        params:
            layout=JOB_LAYOUT,
        threads: 1
        resources:
            mem_mb=1000,
            runtime=5,
        log:
            LAYOUT.log("robustness/page"),
        benchmark:
            LAYOUT.benchmark("robustness/page")
        script:
            "../scripts/robustness_page.py"
