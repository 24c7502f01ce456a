# Configuration: loaded and validated (src/thesis_repro/config/schemas/) before any job is scheduled.
import functools
import hashlib
import os
import sys

# Two jobs share the two cores (-j2): one BLAS thread per job, or small matrix products
# (the modal and steady-state analyses) slow down 10-20x from oversubscription.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from thesis_repro.errors import ConfigError
from thesis_repro.config.loader import load_workflow_config
from thesis_repro.scheduling import case_batches, case_steps, max_cases_per_job, parallel_jobs, runtime_minutes, workflow_cases
from thesis_repro.storage.layout import Layout, record_path
from thesis_repro.storage import tracking
from thesis_repro.studies.ablation import ablation_files_by_design
from thesis_repro.studies.forensics.cases import forensic_cases
from thesis_repro.studies.settings import load_report_settings, report_settings_file

try:
    SETTINGS = load_workflow_config(config, command_line=workflow.config_settings.config)
    tracking.check_workflow(SETTINGS)  # every case's window and analysis settings, before any job
    REPORT_SETTINGS = load_report_settings(SETTINGS)  # the config's report_settings (default config/report.yaml)
    REPORT_SETTINGS_FILE = str(report_settings_file(SETTINGS))
    # every case the workflow simulates (plain, the published tables' variants, the ablation),
    # by case file relative to RESULTS, and the jobs that simulate them (thesis_repro.scheduling)
    WORKFLOW_CASES = workflow_cases(SETTINGS, REPORT_SETTINGS)
    CASE_BATCHES = case_batches(WORKFLOW_CASES.cases, max_cases_per_job(SETTINGS), parallel_jobs(workflow))
except ConfigError as error:
    sys.exit(f"thesis-repro: configuration error: {error}")

RESULTS = SETTINGS.results_dir
# Every results path of the rules (thesis_repro.storage.layout.Layout): no rule writes one itself.
LAYOUT = Layout(RESULTS)
RUN_PLAN = WORKFLOW_CASES.run_plan
if RUN_PLAN.skipped_line():  # published runs of other fidelities or designs: skipped, not refused
    print(f"thesis-repro: {RUN_PLAN.skipped_line()}", file=sys.stderr)


def job_layout():
    """The results as a job sees them, its rule's ``params.layout``: LAYOUT, or with a default
    storage provider (--default-storage-provider) the local copy of RESULTS where Snakemake
    retrieves a job's inputs and writes its outputs. A job is told where the results are; it
    never works it out from its files. An object, not a parameter Snakemake compares: the
    results' place is already in every output path."""
    settings = workflow.storage_settings
    if settings.default_storage_provider is None:
        return LAYOUT
    prefix = settings.default_storage_prefix
    query = f"{prefix.rstrip('/')}/{os.path.normpath(RESULTS)}" if prefix else os.path.normpath(RESULTS)
    return Layout(workflow.storage_registry.default_storage_provider.object(query).local_path())


JOB_LAYOUT = job_layout()


def case_outputs(files):
    """The case files ({rpm}.nc) and then their run records ({rpm}.json) of case files
    relative to RESULTS: what a simulation job writes, every file declared."""
    case_files = [LAYOUT.path(file) for file in files]
    return case_files + [record_path(file) for file in case_files]


ALL_RUNS = case_outputs(WORKFLOW_CASES.cases)


def table_outputs(fidelity, layout=LAYOUT, designs=list(SETTINGS.designs)):
    """Every table file of one fidelity in ``layout`` (rows CSV, peaks CSV and NetCDF per design)."""
    return [path for design in designs for path in layout.table(fidelity, design)]


def ablation_tables(switch):
    """The runs file and table files the ablation of ``switch`` writes beside its diff."""
    plan = WORKFLOW_CASES.ablation_plans[switch]
    ablation = LAYOUT.ablation(switch)
    return [ablation.runs_file, *table_outputs(plan.fidelity, ablation, ablation_files_by_design(plan))]

wildcard_constraints:
    fidelity="|".join(SETTINGS.fidelities),
    design="|".join(SETTINGS.designs),


# Every invocation (not dry runs) is recorded in the tracking store, {results_dir}/tracking.sqlite;
# the head node loads the run records the jobs write beside their case files (thesis_repro.storage.tracking).
def tracked_results():
    """Where the head node sees the results (and the jobs' run records): RESULTS, or RESULTS
    below the prefix of the file-system storage plugin (--default-storage-provider fs)."""
    settings = workflow.storage_settings
    if settings.default_storage_provider == "fs" and settings.default_storage_prefix:
        return os.path.join(settings.default_storage_prefix, RESULTS)
    return RESULTS


onstart:
    tracking.workflow_started(SETTINGS, log, tracked_results())

onsuccess:
    tracking.workflow_finished("ok", log)

onerror:
    tracking.workflow_finished("failed", log)


def forensics_fingerprint():
    """SHA-256 of results/forensics/summary.json, or "not run": the report rule's param, so that
    the report is rebuilt when the search's findings change without depending on the search."""
    summary = LAYOUT.forensics_summary
    return hashlib.sha256(summary.read_bytes()).hexdigest() if summary.is_file() else "not run"


@functools.cache
def forensic_job_minutes():
    """The runtime [min] of every forensic job (by its case files): its cases' RK4 step bound
    (the spaces' windows, run lengths and steps differ). Computed once, when the first forensic
    job is scheduled, not when the workflow is parsed: the default target never builds the
    search's case configurations."""
    cases = forensic_cases(SETTINGS, FORENSIC_SPACES)
    return {paths: runtime_minutes(sum(case_steps(cases[path]) for path in paths)) for paths in FORENSIC_JOBS}


def forensic_runtime(paths):
    """The runtime of the forensic job of ``paths`` as a resource callable (:func:`forensic_job_minutes`)."""
    return lambda wildcards: forensic_job_minutes()[tuple(paths)]


def forensic_records(paths):
    """The run records ({rpm}.json) of forensic case files (relative to results/forensics)."""
    return [record_path(LAYOUT.forensics(path)) for path in paths]
