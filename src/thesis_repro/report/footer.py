"""The report's footer: code version, configuration hash, date, and the runs that fed it.

The runs are looked up in the tracking store (:func:`thesis_repro.storage.tracking.feeding_runs`):
for every case file the report read, the latest ``ok`` run whose output path and file hash
match the file as it is now.
"""

from __future__ import annotations

import datetime as _dt
from dataclasses import dataclass
from pathlib import Path

from thesis_repro.config.case import config_hash
from thesis_repro.config.configuration import Config
from thesis_repro.errors import TrackingError
from thesis_repro.storage.layout import display_path
from thesis_repro.storage.provenance import code_version, package_versions
from thesis_repro.storage.tracking import Store, default_db_path, feeding_runs

#: The parts of the loaded workflow configuration that decide what is computed.
CONFIG_KEYS = ("designs", "speeds_rpm", "fidelities", "model", "fidelity_table", "design_table")


@dataclass(frozen=True)
class Provenance:
    """What the footer shows. ``runs`` maps each case file (relative to the results
    directory) to its tracked run (a dict of the store's columns) or None."""

    git_commit: str
    git_dirty: bool
    config_hash: str
    created: str
    versions: dict
    store: str  # the tracking store, relative to the results directory
    runs: dict

    @property
    def tracked(self) -> list[dict]:
        """The distinct tracked runs, by id."""
        return sorted({run["id"]: run for run in self.runs.values() if run}.values(), key=lambda r: r["id"])

    @property
    def run_ids(self) -> str:
        """The tracked run ids as ranges, ``#3–#40, #57``."""
        ids = [run["id"] for run in self.tracked]
        ranges: list[list[int]] = []
        for number in ids:
            if ranges and number == ranges[-1][-1] + 1:
                ranges[-1].append(number)
            else:
                ranges.append([number])
        return ", ".join(f"#{r[0]}" if len(r) == 1 else f"#{r[0]}–#{r[-1]}" for r in ranges) or "none"

    @property
    def invocations(self) -> list[int]:
        """The workflow invocations of the tracked runs."""
        return sorted({run["invocation_id"] for run in self.tracked if run.get("invocation_id") is not None})


def workflow_config_hash(config: Config) -> str:
    """SHA-256 of the parts of the workflow configuration that decide the results (:data:`CONFIG_KEYS`)."""
    document = config.to_dict()
    return config_hash({key: document[key] for key in CONFIG_KEYS})


def collect(config: Config, results_dir: Path, files: list[str]) -> Provenance:
    """The footer of a report built now from ``files`` (case files relative to ``results_dir``)."""

    store = Store(default_db_path(results_dir))
    existing = [f for f in dict.fromkeys(files) if (results_dir / f).is_file()]
    try:
        found = feeding_runs(store, [results_dir / f for f in existing])
        runs = {f: found[str(results_dir / f)] for f in existing}
    except TrackingError:
        runs = dict.fromkeys(existing)
    code = code_version()
    return Provenance(git_commit=code["git_commit"], git_dirty=bool(code["git_dirty"]),
                      config_hash=workflow_config_hash(config),
                      created=_dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
                      versions=package_versions(), store=display_path(store.path, results_dir), runs=runs)
