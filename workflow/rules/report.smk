# The HTML report: the config's report_file (reports/index.html by default), and the data of its sections that the
# workflow's own runs do not give (thesis_repro.report): the quirk ablation's extra runs
# (results/ablation/{switch}/), the elastomer divergence evidence (results/findings/), and
# the analyses beyond the thesis (results/beyond/). What they compute is the config's report_settings
# (the shipped config/report.yaml by default).
from thesis_repro.studies.ablation import ablated_switches, ablation_case_jobs
from thesis_repro.report.build import report_file, template_files
from thesis_repro.studies.settings import load_report_settings, report_settings_file

REPORT_SETTINGS_FILE = str(report_settings_file(SETTINGS))

try:
    REPORT_SETTINGS = load_report_settings(SETTINGS)
except ConfigError as error:
    sys.exit(f"thesis-repro: report configuration error: {error}")

# the extra runs cover the designs and speeds the workflow runs (all of them for config/config.yaml)
ABLATION_SWITCHES = ablated_switches(SETTINGS, REPORT_SETTINGS)
TUNED_DESIGNS = REPORT_SETTINGS.tuned_designs(SETTINGS)
ABLATION_OUTPUTS = [f"{RESULTS}/ablation/{switch}/diff.json" for switch in ABLATION_SWITCHES]
DIVERGENCE_OUTPUT = f"{RESULTS}/findings/elastomer_divergence.json"
BEYOND_OUTPUTS = [f"{RESULTS}/beyond/modes.nc", f"{RESULTS}/beyond/campbell.nc", f"{RESULTS}/beyond/agreement.nc",
                  *(f"{RESULTS}/beyond/sweep/{design}.nc" for design in SETTINGS["designs"]),
                  *(f"{RESULTS}/beyond/tuning/{design}.nc" for design in TUNED_DESIGNS)]
REPORT_OUTPUT = str(report_file(SETTINGS))

wildcard_constraints:
    switch="|".join(ABLATION_SWITCHES) or "^$",
    tuned="|".join(TUNED_DESIGNS) or "^$",


# The ablation's cases are ordinary jobs (a few cases each, one NetCDF file and run record per
# case, so -j sees them and a rerun resumes); one job per switch then tabulates and diffs them.
ABLATION_CASES = {switch: ablation_case_jobs(SETTINGS, REPORT_SETTINGS, switch, CASES_PER_JOB)
                  for switch in ABLATION_SWITCHES}


for switch, jobs in ABLATION_CASES.items():
    for job_index, job_paths in enumerate(jobs):

        rule:
            name:
                f"ablation_cases_{switch}_{job_index}"
            output:
                ablation_records(switch, job_paths),
            params:
                switch=switch,
                paths=list(job_paths),
            log:
                f"{RESULTS}/logs/ablation/{switch}/cases{job_index}.log",
            script:
                "../scripts/ablation_cases.py"


rule ablation:
    input:
        lambda wildcards: [r for job in ABLATION_CASES[wildcards.switch] for r in ablation_records(wildcards.switch, job)],
        RUN_PLAN.source,
        REPORT_SETTINGS_FILE,
    output:
        f"{RESULTS}/ablation/{{switch}}/diff.json",
    log:
        f"{RESULTS}/logs/ablation/{{switch}}.log",
    script:
        "../scripts/ablation.py"


rule elastomer_divergence:
    input:
        REPORT_SETTINGS_FILE,
    output:
        DIVERGENCE_OUTPUT,
    params:
        designs=SETTINGS["designs"],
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
    log:
        f"{RESULTS}/logs/beyond/agreement.log",
    script:
        "../scripts/beyond_agreement.py"


rule beyond_sweep:
    input:
        REPORT_SETTINGS_FILE,
    output:
        f"{RESULTS}/beyond/sweep/{{design}}.nc",
    log:
        f"{RESULTS}/logs/beyond/sweep/{{design}}.log",
    script:
        "../scripts/beyond_sweep.py"


rule beyond_tuning:
    input:
        REPORT_SETTINGS_FILE,
    output:
        f"{RESULTS}/beyond/tuning/{{tuned}}.nc",
    log:
        f"{RESULTS}/logs/beyond/tuning/{{tuned}}.log",
    script:
        "../scripts/beyond_tuning.py"


rule report:
    input:
        ALL_TABLES,
        DIFF_OUTPUTS,
        ABLATION_OUTPUTS,
        DIVERGENCE_OUTPUT,
        BEYOND_OUTPUTS,
        REPORT_SETTINGS_FILE,
        template_files(),
    output:
        REPORT_OUTPUT,
    params:
        designs=SETTINGS["designs"],
        # the forensic search's findings when it has been run (`snakemake forensics`): a param,
        # not an input, so that the default target never schedules the search (forensics.smk)
        forensics=lambda wildcards: forensics_fingerprint(),
    log:
        f"{RESULTS}/logs/report.log",
    script:
        "../scripts/report.py"
