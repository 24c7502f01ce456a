"""Experiment tracking: every simulated case and every workflow invocation, in SQLite.

The store is one SQLite file (stdlib :mod:`sqlite3`), by default
``{results_dir}/tracking.sqlite`` next to the results of the workflow (``results/`` unless
the config says otherwise); the environment variable ``THESIS_REPRO_TRACKING_DB`` names
another file. Three tables:

* ``invocations``: one row per ``snakemake`` run (not dry runs): command line, working
  directory, workflow configuration and its SHA-256, code version (git commit, dirty flag),
  package versions, host, start and end time (UTC, ISO 8601), wall time [s], status
  (``running`` → ``ok`` | ``failed``) and error.
* ``runs``: one row per simulated case: design, speed [rev/min], fidelity, the effective case
  configuration (JSON) and its SHA-256, code version, package versions, host, process id,
  start and end time, elapsed time [s], kernel wall time [s], RK4 steps, µs per step,
  status (``running`` → ``ok`` | ``failed`` | ``diverged``; a row left ``running`` by a
  killed process reads as ``interrupted``), the error (with step and time [s] of a
  divergence), the output path with the SHA-256 of the file and of its data variables, and
  the invocation that ran it.
* ``metrics``: the band statistics of a run (``sum_10``, ``max_10``, ``sum_19``, ``max_19``,
  FFT amplitude in inch), computed at simulation time by
  :func:`thesis_repro.spectral.window_statistics` when the output window is complete, with
  the analysis settings they were computed with.

Concurrent writers (``snakemake -j2``, several processes) are safe: WAL journal, a busy
timeout, and one short ``BEGIN IMMEDIATE`` transaction per write on a fresh connection.

Inside a workflow, the ``onstart`` handler (:func:`workflow_started`) records the invocation
and exports ``THESIS_REPRO_TRACKING_DB`` and ``THESIS_REPRO_INVOCATION_ID`` to the jobs, so
every job (:func:`thesis_repro.execution.run_cases`) records its cases in the same store. The
command line tracks ``thesis-repro simulate`` only when ``THESIS_REPRO_TRACKING_DB`` is set.

``thesis-repro runs`` lists the runs (:func:`command_runs`), ``thesis-repro runs compare A B``
shows what differs between two runs, ``thesis-repro runs invocations`` lists the workflow
invocations.
"""

from __future__ import annotations

from thesis_repro.errors import TrackingError
from thesis_repro.storage.tracking.analysis import (
    analysis_settings,
    case_metrics,
    check_analysis_settings,
    check_workflow,
)
from thesis_repro.storage.tracking.case import (
    CaseRun,
    environment_store,
    feeding_runs,
    track,
    workflow_finished,
    workflow_started,
)
from thesis_repro.storage.tracking.rows import file_sha256
from thesis_repro.storage.tracking.store import DB_ENV, INVOCATION_ENV, STATUSES, Store, data_sha256, default_db_path

__all__ = [
    "DB_ENV",
    "INVOCATION_ENV",
    "STATUSES",
    "CaseRun",
    "Store",
    "TrackingError",
    "analysis_settings",
    "case_metrics",
    "check_analysis_settings",
    "check_workflow",
    "data_sha256",
    "default_db_path",
    "environment_store",
    "feeding_runs",
    "file_sha256",
    "track",
    "workflow_finished",
    "workflow_started",
]
