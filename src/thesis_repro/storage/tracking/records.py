"""The tracking store rebuilt from files: run records and invocation records.

A workflow job never writes the shared SQLite store (SQLite is unsafe on a network
filesystem, and a cluster job may run on another node): each case's run record
(``{rpm}.json`` beside its case file, :mod:`thesis_repro.storage.run_records`) carries the
run's complete row under ``tracking``. The head node — Snakemake's ``onsuccess``/``onerror``
handlers — loads the records into ``{results_dir}/tracking.sqlite``
(:func:`load_records`, idempotent: a run is identified by its ``run_uid``), and keeps one
record file per invocation under ``{results_dir}/tracking/invocations/``, so that
:func:`rebuild` recreates the whole store from the files alone.
"""

from __future__ import annotations

import json
from pathlib import Path

from thesis_repro.errors import TrackingError
from thesis_repro.storage.atomic import write_text_atomic
from thesis_repro.storage.layout import Layout
from thesis_repro.storage.tracking.store import Store


def run_record_files(results_dir: Path | str) -> list[Path]:
    """Every run record under ``results_dir`` that carries a tracked run (sorted)."""
    found = []
    for path in sorted(Path(results_dir).rglob("*.json")):
        if "runs" not in path.relative_to(results_dir).parts:
            continue
        try:
            content = json.loads(path.read_text())
        except (OSError, ValueError):
            continue
        if isinstance(content, dict) and isinstance(content.get("tracking"), dict):
            found.append(path)
    return found


def load_records(store: Store, results_dir: Path | str) -> int:
    """Load every run record under ``results_dir`` into ``store`` (runs already there, by
    ``run_uid``, are skipped); returns the number of runs added."""
    added = 0
    for path in run_record_files(results_dir):
        tracking = json.loads(path.read_text())["tracking"]
        try:
            row = tracking["row"]
            if store.insert_run(row, tracking.get("metrics"), tracking.get("metric_settings")) is not None:
                added += 1
        except (KeyError, TypeError) as error:
            raise TrackingError(f"{path}: not a run record of thesis-repro ({error})") from None
    return added


def invocation_record(results_dir: Path | str, invocation_id: int) -> Path:
    """``{results_dir}/tracking/invocations/{id}.json``."""
    return Layout(results_dir).invocation(invocation_id)


def write_invocation_record(store: Store, results_dir: Path | str, invocation_id: int) -> Path:
    """Write the invocation's row as it is in ``store`` to its record file."""
    return write_text_atomic(json.dumps(store.invocation_row(invocation_id), indent=1, sort_keys=True) + "\n",
                             invocation_record(results_dir, invocation_id))


def rebuild(results_dir: Path | str, path: Path | str | None = None) -> tuple[Store, int, int]:
    """Recreate the tracking store (default ``{results_dir}/tracking.sqlite``) from the
    invocation and run records alone; returns (store, invocations, runs) loaded. The old
    store file, if any, is replaced only once the new one is complete."""
    results_dir = Path(results_dir)
    target = Path(path) if path is not None else Layout(results_dir).tracking_store
    building = target.with_name(f".{target.name}.rebuild")
    for stale in (building, building.with_name(building.name + "-wal"), building.with_name(building.name + "-shm")):
        stale.unlink(missing_ok=True)
    store = Store(building)
    invocations = sorted(Layout(results_dir).invocations_dir.glob("*.json"))
    for record in invocations:
        store.insert_invocation(json.loads(record.read_text()))
    runs = load_records(store, results_dir)
    if not invocations and not runs:
        store.path.unlink(missing_ok=True)
        raise TrackingError(f"{results_dir}: no run or invocation records to rebuild the tracking store from "
                            f"(run `snakemake -j2` first)")
    for suffix in ("-wal", "-shm"):
        target.with_name(target.name + suffix).unlink(missing_ok=True)
    building.replace(target)
    return Store(target), len(invocations), runs
