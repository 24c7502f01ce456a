"""Tracking one case (used by :func:`thesis_repro.execution.run_cases`) and the workflow
invocations (Snakemake ``onstart`` / ``onsuccess`` / ``onerror``).
"""

from __future__ import annotations

import logging
import os
import sys
import time
from pathlib import Path

from thesis_repro.errors import TrackingError
from thesis_repro.storage.tracking.analysis import case_metrics
from thesis_repro.storage.tracking.store import DB_ENV, INVOCATION_ENV, Store, data_sha256, default_db_path, file_sha256

logger = logging.getLogger(__name__)

# --------------------------------------------------------------------------------------------
# Tracking one case (used by thesis_repro.execution.run_cases)
# --------------------------------------------------------------------------------------------


class CaseRun:
    """Tracking of one case: ``with track(store, case, output) as run:`` simulate, then
    :meth:`measured` (metrics and data hash, before anything is written), write the file,
    then :meth:`written`. An exception inside the block records the run as ``diverged`` or
    ``failed`` and propagates. With ``store=None`` every method does nothing."""

    def __init__(self, store: Store | None, case: dict, output: Path | str):
        self.store, self.case, self.output = store, case, output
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
        if self.store is not None:
            self.metrics, self.settings = case_metrics(self.case, result, dataset)
            self.data_hash = data_sha256(dataset)

    def written(self, path: Path | str) -> None:
        """Record the finished run with its output file (path and SHA-256)."""
        self._done = True
        if self.store is not None:
            self.store.finish_run(self.run_id, self._result, path, self.metrics, self.settings,
                                  time.perf_counter() - self._start, self.data_hash)

    def __exit__(self, kind, error, traceback) -> bool:
        if error is not None and self.store is not None and self.run_id is not None and not self._done:
            try:
                self.store.fail_run(self.run_id, error, time.perf_counter() - self._start)
            except (TrackingError, KeyboardInterrupt) as problem:  # never hide the original error
                logger.warning("thesis-repro: warning: could not record run %s as stopped: %s", self.run_id, problem)
        return False


def track(store: Store | None, case: dict, output: Path | str) -> CaseRun:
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


def workflow_store(settings: dict) -> Store:
    """The store of a workflow job: ``$THESIS_REPRO_TRACKING_DB`` (set by the ``onstart``
    handler) or ``{results_dir}/tracking.sqlite`` relative to the working directory."""
    return environment_store() or Store(default_db_path(settings.get("results_dir", "results")))


# --------------------------------------------------------------------------------------------
# Workflow invocations (Snakemake onstart / onsuccess / onerror)
# --------------------------------------------------------------------------------------------


def workflow_started(settings: dict, log_path: str | None = None) -> int:
    """Record a workflow invocation (Snakemake ``onstart``) and export the store and the
    invocation id to the jobs (``THESIS_REPRO_TRACKING_DB``, ``THESIS_REPRO_INVOCATION_ID``)."""
    store = Store(default_db_path(settings.get("results_dir", "results")).resolve())
    invocation = store.start_invocation(sys.argv, Path.cwd(), settings, log_path=log_path)
    os.environ[DB_ENV] = str(store.path)
    os.environ[INVOCATION_ENV] = str(invocation)
    return invocation


def workflow_finished(status: str, log_path: str | None = None) -> None:
    """Record the end of the invocation started by :func:`workflow_started` (Snakemake
    ``onsuccess``: ``ok``; ``onerror``: ``failed``, with the failed runs as the error)."""
    store = environment_store()
    if store is None or store.invocation_id is None:
        return
    error = None
    if status != "ok":
        failed = [run for run in store.runs(invocation=store.invocation_id) if run["status"] not in ("ok", "running")]
        lines = [f"run {run['id']} {run['design']} {run['rpm']:g} rev/min ({run['fidelity']}) {run['status']}: "
                 f"{run['error']}" for run in failed]
        error = "; ".join(lines) or "a job failed or the workflow was interrupted (see the log)"
    store.finish_invocation(store.invocation_id, status, error, log_path)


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


