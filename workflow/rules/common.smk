# Configuration: loaded and validated (workflow/schemas/) before any job is scheduled.
import os
import sys

# Two jobs share the two cores (-j2): one BLAS thread per job, or small matrix products
# (the modal and steady-state analyses) slow down 10-20x from oversubscription.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from thesis_repro.errors import ConfigError
from thesis_repro.config.loader import load_workflow_config
from thesis_repro.storage.layout import design_table_paths
from thesis_repro.storage.layout import record_path
from thesis_repro.storage.layout import run_file
from thesis_repro.storage import tracking

try:
    SETTINGS = load_workflow_config(config, command_line=workflow.config_settings.config)
    tracking.check_workflow(SETTINGS)  # every case's window and analysis settings, before any job
except ConfigError as error:
    sys.exit(f"thesis-repro: configuration error: {error}")

RESULTS = SETTINGS.get("results_dir", "results")
CASES_PER_JOB = SETTINGS.get("cases_per_job", 5)
SPEED_CHUNKS = [SETTINGS["speeds_rpm"][i:i + CASES_PER_JOB]
                for i in range(0, len(SETTINGS["speeds_rpm"]), CASES_PER_JOB)]


def run_record(fidelity, design, rpm):
    """results/runs/{fidelity}/{design}/{rpm}.json: the run record of a case, which the rules
    track (the case file {rpm}.nc is written beside it, except for a diverged case)."""
    return str(record_path(f"{RESULTS}/{run_file(fidelity, design, rpm)}"))


def table_outputs(fidelity):
    """Every table file of one fidelity (rows CSV, peaks CSV and NetCDF per design)."""
    return [str(p) for design in SETTINGS["designs"]
            for p in design_table_paths(f"{RESULTS}/tables/{fidelity}", design)]


def ablation_records(switch, paths):
    """The run records ({rpm}.json) of ablation case files (relative to the switch's directory)."""
    return [str(record_path(f"{RESULTS}/ablation/{switch}/{path}")) for path in paths]


ALL_RUNS = [run_record(f, d, rpm) for f in SETTINGS["fidelities"] for d in SETTINGS["designs"]
            for rpm in SETTINGS["speeds_rpm"]]

wildcard_constraints:
    fidelity="|".join(SETTINGS["fidelities"]),
    design="|".join(SETTINGS["designs"]),


# Every invocation (not dry runs) is recorded in the tracking store, {results_dir}/tracking.sqlite;
# the jobs record their cases in it (thesis_repro.storage.tracking).
onstart:
    tracking.workflow_started(SETTINGS, log)

onsuccess:
    tracking.workflow_finished("ok", log)

onerror:
    tracking.workflow_finished("failed", log)
