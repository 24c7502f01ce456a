# The HTML report: the config's report_file (reports/index.html by default), and the data of its sections that the
# workflow's own runs do not give (thesis_repro.report): the quirk ablation's extra runs
# (results/ablation/{switch}/), the elastomer divergence evidence (results/findings/), and
# the analyses beyond the thesis (results/beyond/). What they compute is config/report.yaml
# (REPORT_SETTINGS, loaded in common.smk).
from thesis_repro.config.design_grid import design_grid
from thesis_repro.report.build import report_file, template_files
from thesis_repro.report.study_page import study_page_file

# the extra runs cover the designs and speeds the workflow runs (all of them for config/config.yaml)
ABLATION_SWITCHES = list(WORKFLOW_CASES.ablation_plans)
TUNED_DESIGNS = REPORT_SETTINGS.tuned_designs(SETTINGS)
# a design grid (config/studies/roller_map.yaml) gets a study page beside the report, with its table
GRID = design_grid(SETTINGS)

wildcard_constraints:
    tuned="|".join(TUNED_DESIGNS) or "^$",


# The ablation's cases are simulated with the workflow's other cases (simulate.smk); one job per
# switch then tabulates and diffs them.
for switch in ABLATION_SWITCHES:

    rule:
        name:
            f"ablation_{switch}"
        input:
            [LAYOUT.path(file) for file in WORKFLOW_CASES.ablation_files(switch)],
            RUN_PLAN.source,
            REPORT_SETTINGS_FILE,
        output:
            ablation_tables(switch),
            diff=LAYOUT.ablation(switch).diff_json,
        params:
            switch=switch,
            layout=JOB_LAYOUT,
        threads: 1
        resources:  # measured 305 MB, 6 s (the longest of 12) (results/benchmarks/, docs/cluster.md)
            mem_mb=1000,
            runtime=5,
        log:
            LAYOUT.log(f"ablation/{switch}"),
        benchmark:
            LAYOUT.benchmark(f"ablation/{switch}")
        script:
            "../scripts/ablation.py"


rule elastomer_divergence:
    input:
        REPORT_SETTINGS_FILE,
    output:
        LAYOUT.divergence,
    params:
        designs=list(SETTINGS.designs),
    threads: 1
    resources:  # measured 292 MB, 4 s (results/benchmarks/, docs/cluster.md)
        mem_mb=1000,
        runtime=5,
    log:
        LAYOUT.log("findings/elastomer_divergence"),
    benchmark:
        LAYOUT.benchmark("elastomer_divergence")
    script:
        "../scripts/elastomer_divergence.py"


rule beyond_modes:
    input:
        REPORT_SETTINGS_FILE,
    output:
        modes=LAYOUT.modes,
        campbell=LAYOUT.campbell,
    params:
        designs=list(SETTINGS.designs),  # re-run when the workflow's designs change
    threads: 1
    resources:  # measured 258 MB, 27 s (results/benchmarks/, docs/cluster.md)
        mem_mb=1000,
        runtime=5,
    log:
        LAYOUT.log("beyond/modes"),
    benchmark:
        LAYOUT.benchmark("beyond_modes")
    script:
        "../scripts/beyond_modes.py"


rule beyond_agreement:
    input:
        table_outputs("corrected") if "corrected" in SETTINGS.fidelities else [],
    output:
        LAYOUT.agreement,
    params:
        designs=list(SETTINGS.designs),
        layout=JOB_LAYOUT,
    threads: 1
    resources:  # measured 504 MB, 7 s (results/benchmarks/, docs/cluster.md)
        mem_mb=1100,
        runtime=5,
    log:
        LAYOUT.log("beyond/agreement"),
    benchmark:
        LAYOUT.benchmark("beyond_agreement")
    script:
        "../scripts/beyond_agreement.py"


# one job for all designs: 451 speeds of one design take about a second, less than a process's
# start-up, and the designs share the chirp transforms of the common speed grid
rule beyond_sweep:
    input:
        REPORT_SETTINGS_FILE,
    output:
        [LAYOUT.sweep(design) for design in SETTINGS.designs],
    params:
        designs=list(SETTINGS.designs),
    threads: 1
    resources:  # measured 646 MB, 15 s for one design before they shared a job (results/benchmarks/, docs/cluster.md)
        mem_mb=1200,
        runtime=5,
    log:
        LAYOUT.log("beyond/sweep"),
    benchmark:
        LAYOUT.benchmark("beyond_sweep")
    script:
        "../scripts/beyond_sweep.py"


rule beyond_tuning:
    input:
        REPORT_SETTINGS_FILE,
    output:
        LAYOUT.tuning("{tuned}"),
    threads: 1
    resources:  # measured 565 MB, 82 s (the longest of 3) (results/benchmarks/, docs/cluster.md)
        mem_mb=1100,
        runtime=10,
    log:
        LAYOUT.log("beyond/tuning/{tuned}"),
    benchmark:
        LAYOUT.benchmark("beyond_tuning/{tuned}")
    script:
        "../scripts/beyond_tuning.py"


rule report:
    input:
        tables=ALL_TABLES,
        runs=ALL_RUNS,  # every case file and its run record: the spectra, the status, the kernel speed of the findings
        ablation_tables=[path for switch in ABLATION_SWITCHES for path in ablation_tables(switch)],
        diff_markdown=rules.diff.output.markdown,
        ablation_diffs=[getattr(rules, f"ablation_{switch}").output.diff for switch in ABLATION_SWITCHES],
        divergence=rules.elastomer_divergence.output,
        beyond=[*rules.beyond_modes.output, *rules.beyond_agreement.output, *rules.beyond_sweep.output,
                *(LAYOUT.tuning(design) for design in TUNED_DESIGNS)],
        settings=REPORT_SETTINGS_FILE,
        templates=template_files(),
        diff_json=rules.diff.output.json,
    output:
        report_file(SETTINGS),
    params:
        designs=list(SETTINGS.designs),
        layout=JOB_LAYOUT,
        # the forensic search's findings when it has been run (`snakemake forensics`): a param,
        # not an input, so that the default target never schedules the search (forensics.smk)
        forensics=lambda wildcards: forensics_fingerprint(),
    threads: 1
    resources:  # measured 346 MB, 26 s (results/benchmarks/, docs/cluster.md)
        mem_mb=1000,
        runtime=5,
    log:
        LAYOUT.log("report"),
    benchmark:
        LAYOUT.benchmark("report")
    script:
        "../scripts/report.py"


if GRID is not None:

    rule study_page:
        input:
            ALL_TABLES,
            # the run records of the compared plain runs say why a case has no value
            [record_path(LAYOUT.run(f, d, rpm)) for f in SETTINGS.fidelities
             for d in [GRID.baseline, *GRID.designs] for rpm in SETTINGS.speeds_rpm],
            template_files(),
        output:
            page=study_page_file(SETTINGS),
            table=LAYOUT.grid_table(GRID.name),
            best=LAYOUT.grid_best(GRID.name),
        params:
            layout=JOB_LAYOUT,
        threads: 1
        resources:  # measured 299 MB, 4 s for a 2 x 2 grid (results/benchmarks/, docs/cluster.md)
            mem_mb=1000,
            runtime=5,
        log:
            LAYOUT.log("study_page"),
        benchmark:
            LAYOUT.benchmark("study_page")
        script:
            "../scripts/study_page.py"

# the outputs of the default target's studies: a design grid's study page with its table and best designs
STUDY_OUTPUTS = [] if GRID is None else rules.study_page.output
