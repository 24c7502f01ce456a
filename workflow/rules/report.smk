# The HTML report: the config's report_file (reports/index.html by default), and the data of its sections that the
# workflow's own runs do not give (thesis_repro.report): the quirk ablation's extra runs
# (results/ablation/{switch}/), the elastomer divergence evidence (results/findings/), and
# the analyses beyond the thesis (results/beyond/). What they compute is config/report.yaml
# (REPORT_SETTINGS, loaded in common.smk).
from thesis_repro.report.build import report_file, template_files

# the extra runs cover the designs and speeds the workflow runs (all of them for config/config.yaml)
ABLATION_SWITCHES = list(WORKFLOW_CASES.ablation_plans)
TUNED_DESIGNS = REPORT_SETTINGS.tuned_designs(SETTINGS)
ABLATION_OUTPUTS = [f"{RESULTS}/ablation/{switch}/diff.json" for switch in ABLATION_SWITCHES]
DIVERGENCE_OUTPUT = f"{RESULTS}/findings/elastomer_divergence.json"
BEYOND_OUTPUTS = [f"{RESULTS}/beyond/modes.nc", f"{RESULTS}/beyond/campbell.nc", f"{RESULTS}/beyond/agreement.nc",
                  *(f"{RESULTS}/beyond/sweep/{design}.nc" for design in SETTINGS["designs"]),
                  *(f"{RESULTS}/beyond/tuning/{design}.nc" for design in TUNED_DESIGNS)]
REPORT_OUTPUT = str(report_file(SETTINGS))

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
        resources:
            mem_mb=1000,
            runtime=10,
        log:
            f"{RESULTS}/logs/ablation/{switch}.log",
        script:
            "../scripts/ablation.py"


rule elastomer_divergence:
    input:
        REPORT_SETTINGS_FILE,
    output:
        DIVERGENCE_OUTPUT,
    params:
        designs=SETTINGS["designs"],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    log:
        f"{RESULTS}/logs/findings/elastomer_divergence.log",
    script:
        "../scripts/elastomer_divergence.py"


rule beyond_modes:
    input:
        REPORT_SETTINGS_FILE,
    output:
        modes=f"{RESULTS}/beyond/modes.nc",
        campbell=f"{RESULTS}/beyond/campbell.nc",
    params:
        designs=SETTINGS["designs"],  # re-run when the workflow's designs change
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    log:
        f"{RESULTS}/logs/beyond/modes.log",
    script:
        "../scripts/beyond_modes.py"


rule beyond_agreement:
    input:
        table_outputs("corrected") if "corrected" in SETTINGS["fidelities"] else [],
    output:
        f"{RESULTS}/beyond/agreement.nc",
    params:
        designs=SETTINGS["designs"],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    log:
        f"{RESULTS}/logs/beyond/agreement.log",
    script:
        "../scripts/beyond_agreement.py"


rule beyond_sweep:
    input:
        REPORT_SETTINGS_FILE,
    output:
        f"{RESULTS}/beyond/sweep/{{design}}.nc",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    log:
        f"{RESULTS}/logs/beyond/sweep/{{design}}.log",
    script:
        "../scripts/beyond_sweep.py"


rule beyond_tuning:
    input:
        REPORT_SETTINGS_FILE,
    output:
        f"{RESULTS}/beyond/tuning/{{tuned}}.nc",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=60,
    log:
        f"{RESULTS}/logs/beyond/tuning/{{tuned}}.log",
    script:
        "../scripts/beyond_tuning.py"


rule report:
    input:
        ALL_TABLES,
        ALL_RUNS,  # the spectra and the provenance of every case file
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
        designs=SETTINGS["designs"],
        # the forensic search's findings when it has been run (`snakemake forensics`): a param,
        # not an input, so that the default target never schedules the search (forensics.smk)
        forensics=lambda wildcards: forensics_fingerprint(),
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    log:
        f"{RESULTS}/logs/report.log",
    script:
        "../scripts/report.py"
