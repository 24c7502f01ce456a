# Configuration: loaded and validated (workflow/schemas/) before any job is scheduled.
import sys

from thesis_repro.config import ConfigError, load_workflow_config
from thesis_repro.runner import rpm_label

try:
    SETTINGS = load_workflow_config(config)
except ConfigError as error:
    sys.exit(f"thesis-repro: configuration error: {error}")

RESULTS = SETTINGS.get("results_dir", "results")
CASES_PER_JOB = SETTINGS.get("cases_per_job", 5)
SPEED_CHUNKS = [SETTINGS["speeds_rpm"][i:i + CASES_PER_JOB]
                for i in range(0, len(SETTINGS["speeds_rpm"]), CASES_PER_JOB)]


def run_path(fidelity, design, rpm):
    """results/runs/{fidelity}/{design}/{rpm}.nc"""
    return f"{RESULTS}/runs/{fidelity}/{design}/{rpm_label(rpm)}.nc"


ALL_RUNS = [run_path(f, d, rpm) for f in SETTINGS["fidelities"] for d in SETTINGS["designs"]
            for rpm in SETTINGS["speeds_rpm"]]

wildcard_constraints:
    fidelity="|".join(SETTINGS["fidelities"]),
    design="|".join(SETTINGS["designs"]),
