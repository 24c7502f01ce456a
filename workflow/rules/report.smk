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
ABLATION_OUTPUTS = [f"{RESULTS}/ablation/{switch}/diff.json" for switch in ABLATION_SWITCHES]
DIVERGENCE_OUTPUT = f"{RESULTS}/findings/elastomer_divergence.json"
BEYOND_OUTPUTS = [f"{RESULTS}/beyond/modes.nc", f"{RESULTS}/beyond/campbell.nc", f"{RESULTS}/beyond/agreement.nc",
                  *(f"{RESULTS}/beyond/sweep/{design}.nc" for design in SETTINGS.designs),
                  *(f"{RESULTS}/beyond/tuning/{design}.nc" for design in TUNED_DESIGNS)]
REPORT_OUTPUT = str(report_file(SETTINGS))
# a design grid (config/studies/roller_map.yaml) gets a study page beside the report, with its table
GRID = design_grid(SETTINGS)
STUDY_OUTPUTS = [] if GRID is None else [str(study_page_file(SETTINGS)), f"{RESULTS}/study/{GRID.name}.csv",
                                         f"{RESULTS}/study/{GRID.name}.json"]

wildcard_constraints:
    tuned="|".join(TUNED_DESIGNS) or "^$",


# The ablation's cases are simulated with the workflow's other cases (simulate.smk); one job per
# switch then tabulates and diffs them.
for switch in ABLATION_SWITCHES:

    rule:
        name:
            f"ablation_{switch}"
        input:
            [f"{RESULTS}/{file}" for file in WORKFLOW_CASES.ablation_files(switch)],
            RUN_PLAN.source,
            REPORT_SETTINGS_FILE,
        output:
            ablation_tables(switch),
            diff=f"{RESULTS}/ablation/{switch}/diff.json",
        params:
            switch=switch,
        threads: 1
        resources:  # measured 305 MB, 6 s (the longest of 12) (results/benchmarks/, docs/cluster.md)
            mem_mb=1000,
            runtime=5,
        log:
            f"{RESULTS}/logs/ablation/{switch}.log",
        benchmark:
            f"{RESULTS}/benchmarks/ablation/{switch}.tsv"
        script:
            "../scripts/ablation.py"


rule elastomer_divergence:
    input:
        REPORT_SETTINGS_FILE,
    output:
        DIVERGENCE_OUTPUT,
    params:
        designs=list(SETTINGS.designs),
    threads: 1
    resources:  # measured 292 MB, 4 s (results/benchmarks/, docs/cluster.md)
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/findings/elastomer_divergence.log",
    benchmark:
        f"{RESULTS}/benchmarks/elastomer_divergence.tsv"
    script:
        "../scripts/elastomer_divergence.py"


rule beyond_modes:
    input:
        REPORT_SETTINGS_FILE,
    output:
        modes=f"{RESULTS}/beyond/modes.nc",
        campbell=f"{RESULTS}/beyond/campbell.nc",
    params:
        designs=list(SETTINGS.designs),  # re-run when the workflow's designs change
    threads: 1
    resources:  # measured 258 MB, 27 s (results/benchmarks/, docs/cluster.md)
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/beyond/modes.log",
    benchmark:
        f"{RESULTS}/benchmarks/beyond_modes.tsv"
    script:
        "../scripts/beyond_modes.py"


rule beyond_agreement:
    input:
        table_outputs("corrected") if "corrected" in SETTINGS.fidelities else [],
    output:
        f"{RESULTS}/beyond/agreement.nc",
    params:
        designs=list(SETTINGS.designs),
    threads: 1
    resources:  # measured 504 MB, 7 s (results/benchmarks/, docs/cluster.md)
        mem_mb=1100,
        runtime=5,
    log:
        f"{RESULTS}/logs/beyond/agreement.log",
    benchmark:
        f"{RESULTS}/benchmarks/beyond_agreement.tsv"
    script:
        "../scripts/beyond_agreement.py"


# one job for all designs: 451 speeds of one design take about a second, less than a process's
# start-up, and the designs share the chirp transforms of the common speed grid
rule beyond_sweep:
    input:
        REPORT_SETTINGS_FILE,
    output:
        [f"{RESULTS}/beyond/sweep/{design}.nc" for design in SETTINGS.designs],
    params:
        designs=list(SETTINGS.designs),
    threads: 1
    resources:  # measured 646 MB, 15 s for one design before they shared a job (results/benchmarks/, docs/cluster.md)
        mem_mb=1200,
        runtime=5,
    log:
        f"{RESULTS}/logs/beyond/sweep.log",
    benchmark:
        f"{RESULTS}/benchmarks/beyond_sweep.tsv"
    script:
        "../scripts/beyond_sweep.py"


rule beyond_tuning:
    input:
        REPORT_SETTINGS_FILE,
    output:
        f"{RESULTS}/beyond/tuning/{{tuned}}.nc",
    threads: 1
    resources:  # measured 565 MB, 82 s (the longest of 3) (results/benchmarks/, docs/cluster.md)
        mem_mb=1100,
        runtime=10,
    log:
        f"{RESULTS}/logs/beyond/tuning/{{tuned}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/beyond_tuning/{{tuned}}.tsv"
    script:
        "../scripts/beyond_tuning.py"


rule report:
    input:
        ALL_TABLES,
        ALL_RUNS,  # every case file and its run record: the spectra, the status, the kernel speed of the findings
        [path for switch in ABLATION_SWITCHES for path in ablation_tables(switch)],
        DIFF_OUTPUTS[0],
        ABLATION_OUTPUTS,
        DIVERGENCE_OUTPUT,
        BEYOND_OUTPUTS,
        REPORT_SETTINGS_FILE,
        template_files(),
        diff_json=DIFF_OUTPUTS[1],
    output:
        REPORT_OUTPUT,
    params:
        designs=list(SETTINGS.designs),
        # the forensic search's findings when it has been run (`snakemake forensics`): a param,
        # not an input, so that the default target never schedules the search (forensics.smk)
        forensics=lambda wildcards: forensics_fingerprint(),
    threads: 1
    resources:  # measured 346 MB, 26 s (results/benchmarks/, docs/cluster.md)
        mem_mb=1000,
        runtime=5,
    log:
        f"{RESULTS}/logs/report.log",
    benchmark:
        f"{RESULTS}/benchmarks/report.tsv"
    script:
        "../scripts/report.py"


if GRID is not None:

    rule study_page:
        input:
            ALL_TABLES,
            # the run records of the compared plain runs say why a case has no value
            [str(record_path(f"{RESULTS}/{run_file(f, d, rpm)}")) for f in SETTINGS.fidelities
             for d in [GRID.baseline, *GRID.designs] for rpm in SETTINGS.speeds_rpm],
            template_files(),
        output:
            page=STUDY_OUTPUTS[0],
            table=STUDY_OUTPUTS[1],
            best=STUDY_OUTPUTS[2],
        threads: 1
        resources:  # measured 299 MB, 4 s for a 2 x 2 grid (results/benchmarks/, docs/cluster.md)
            mem_mb=1000,
            runtime=5,
        log:
            f"{RESULTS}/logs/study_page.log",
        benchmark:
            f"{RESULTS}/benchmarks/study_page.tsv"
        script:
            "../scripts/study_page.py"
