"""Tracking one case (used by :func:`thesis_repro.execution.run_cases`) and the workflow
invocations (Snakemake ``onstart`` / ``onsuccess`` / ``onerror``).
"""

from __future__ import annotations

import logging
import os
import sys
import time
from pathlib import Path

from thesis_repro.config.case import Case
from thesis_repro.config.configuration import Config
from thesis_repro.errors import TrackingError
from thesis_repro.storage.tracking.analysis import case_metrics
from thesis_repro.storage.tracking.records import load_records, write_invocation_record
from thesis_repro.storage.tracking.rows import file_sha256, finished_values, started_row, stopped_values
from thesis_repro.storage.tracking.store import DB_ENV, INVOCATION_ENV, Store, data_sha256, default_db_path

logger = logging.getLogger(__name__)

# --------------------------------------------------------------------------------------------
# Tracking one case (used by thesis_repro.execution.run_cases)
# --------------------------------------------------------------------------------------------


class CaseRun:
    """Tracking of one case: ``with track(store, case, output) as run:`` simulate, then
    :meth:`measured` (metrics and data hash, before anything is written), write the file,
    then :meth:`written`. An exception inside the block records the run as ``diverged`` or
    ``failed`` and propagates.

    The run's complete row is kept either way (:meth:`record`: what the workflow's jobs put
    into the run record beside the case file, for the head node to load); with a ``store``
    it is also written to the store as the run goes (a local run)."""

    def __init__(self, store: Store | None, case: Case, output: Path | str):
        self.store, self.case, self.output = store, case, output
        invocation = os.environ.get(INVOCATION_ENV)
        self.row = started_row(case, output, int(invocation) if invocation and invocation.isdigit() else None)
        self.run_id: int | None = None
        self.metrics: dict[str, float] = {}
        self.settings: dict | None = None
        self.data_hash: str | None = None
        self._result = None
        self._done = False
        self._start = 0.0

    def __enter__(self) -> CaseRun:
        self._start = time.perf_counter()
        if self.store is not None:
            self.run_id = self.store.start_run(self.case, self.output)
        return self

    def measured(self, result, dataset) -> None:
        """Compute the run's metrics and data hash from the dataset about to be written."""
        self._result = result
        self.metrics, self.settings = case_metrics(self.case, result, dataset)
        self.data_hash = data_sha256(dataset)

    def written(self, path: Path | str) -> None:
        """Record the finished run with its output file (path and SHA-256)."""
        self._done = True
        self.row.update(finished_values(self._result, path, time.perf_counter() - self._start, self.data_hash))
        if self.store is not None:
            self.store.finish_run(self.run_id, self._result, path, self.metrics, self.settings,
                                  time.perf_counter() - self._start, self.data_hash)

    def record(self) -> dict:
        """The run as its run record carries it: ``row`` (the store's columns), ``metrics``
        (band statistics, inch) and ``metric_settings``."""
        return {"row": dict(self.row), "metrics": dict(self.metrics), "metric_settings": self.settings}

    def __exit__(self, kind, error, traceback) -> bool:
        if error is not None and not self._done:
            self.row.update(stopped_values(error, time.perf_counter() - self._start))
        if error is not None and self.store is not None and self.run_id is not None and not self._done:
            try:
                self.store.fail_run(self.run_id, error, time.perf_counter() - self._start)
            except (TrackingError, KeyboardInterrupt) as problem:  # never hide the original error
                logger.warning("thesis-repro: warning: could not record run %s as stopped: %s", self.run_id, problem)
        return False


def track(store: Store | None, case: Case, output: Path | str) -> CaseRun:
    """A :class:`CaseRun` context manager for one case (no-op when ``store`` is None)."""
    return CaseRun(store, case, output)


def environment_store() -> Store | None:
    """The store named by ``$THESIS_REPRO_TRACKING_DB`` (with the invocation of
    ``$THESIS_REPRO_INVOCATION_ID``), or None when the variable is not set."""
    named = os.environ.get(DB_ENV)
    if not named:
        return None
    invocation = os.environ.get(INVOCATION_ENV)
    return Store(named, int(invocation) if invocation and invocation.isdigit() else None)


# --------------------------------------------------------------------------------------------
# Workflow invocations (Snakemake onstart / onsuccess / onerror)
# --------------------------------------------------------------------------------------------


#: The invocation this process (the Snakemake head process) started: (store, results_dir).
_HEAD: dict = {}


def workflow_started(settings: Config, log_path: str | None = None, results_dir: Path | str | None = None) -> int:
    """Record a workflow invocation (Snakemake ``onstart``, on the head node) in
    ``{results_dir}/tracking.sqlite`` and in its invocation record, and export its id to the
    jobs (``THESIS_REPRO_INVOCATION_ID``); the jobs record their runs in their run records.
    ``results_dir`` is where the head node sees the results (default: the configuration's
    ``results_dir``; under a file-system storage plugin, below its prefix)."""
    results_dir = Path(results_dir or settings.results_dir).resolve()
    store = Store(default_db_path(results_dir))
    invocation = store.start_invocation(sys.argv, Path.cwd(), settings.to_dict(), log_path=log_path)
    write_invocation_record(store, results_dir, invocation)
    os.environ[INVOCATION_ENV] = str(invocation)
    _HEAD.update(store=Store(store.path, invocation), results_dir=results_dir)
    return invocation


def workflow_finished(status: str, log_path: str | None = None) -> None:
    """Load the jobs' run records into the store and record the end of the invocation started
    by :func:`workflow_started` (Snakemake ``onsuccess``: ``ok``; ``onerror``: ``failed``,
    with the failed runs as the error)."""
    if not _HEAD:
        return
    store, results_dir = _HEAD["store"], _HEAD["results_dir"]
    load_records(store, results_dir)
    error = None
    if status != "ok":
        failed = [run for run in store.runs(invocation=store.invocation_id) if run["status"] not in ("ok", "running")]
        lines = [f"run {run['id']} {run['design']} {run['rpm']:g} rev/min ({run['fidelity']}) {run['status']}: "
                 f"{run['error']}" for run in failed]
        error = "; ".join(lines) or "a job failed or the workflow was interrupted (see the log)"
    store.finish_invocation(store.invocation_id, status, error, log_path)
    write_invocation_record(store, results_dir, store.invocation_id)


def feeding_runs(store: Store, paths) -> dict[str, dict | None]:
    """The run that wrote each of ``paths`` (the latest ``ok`` run whose output path and
    content hash match the file as it is now), or None: for a report footer."""
    runs = [run for run in store.runs(status="ok") if run["output_path"]]
    found = {}
    for path in paths:
        resolved = str(Path(path).resolve())
        current = file_sha256(path) if Path(path).is_file() else None
        matches = [run for run in runs if run["output_path"] == resolved and run["output_sha256"] == current]
        found[str(path)] = matches[-1] if matches else None
    return found


