"""Read-only access to a results directory for the report: which case backs a table block at
a speed, its status, statistics, band peaks and time series.

A case is looked up as the diff does (:mod:`thesis_repro.reproduction.diff`): a published block's run
through the run plan (:mod:`thesis_repro.reproduction.run_plan`), a design's plain run by its file name
(:func:`thesis_repro.storage.layout.run_file`); its statistics come from the per-design tables
(:mod:`thesis_repro.reproduction.band_tables`), checked against the case's configuration hash. A case the
workflow did not run, a missing or stale result, and a diverged case each get their own
status and reason, so that the report can say so instead of failing. A diverged case has a run record
``{rpm}.json`` (:mod:`thesis_repro.storage.run_records`) and a status-only case file; its error comes
from the record.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from thesis_repro.config.case import case_config
from thesis_repro.config.configuration import Config
from thesis_repro.reproduction.band_tables import read_peaks, read_rows
from thesis_repro.reproduction.run_plan.plan import RunPlan
from thesis_repro.storage.layout import Layout, record_path, rpm_label, run_file
from thesis_repro.storage.run_records import read_run_record

#: Statuses of a case that has statistics.
OK = "ok"


@dataclass(frozen=True)
class Case:
    """One case as the report sees it.

    ``status``: ``ok``, or why there are no statistics (``not_run``, ``not_selected``,
    ``pending``, ``unreproducible``, ``missing``, ``stale``, ``diverged``,
    ``window_incomplete`` …) with ``reason``. ``file`` is relative to the results
    directory; ``statistics`` maps ``sum_10`` … to inch; ``label`` describes the spec
    (e.g. ``as run``).
    """

    fidelity: str
    design: str | None
    rpm: float
    status: str
    reason: str = ""
    file: str | None = None
    statistics: dict = field(default_factory=dict)
    label: str = ""

    @property
    def ok(self) -> bool:
        """True if the case has statistics."""
        return self.status == OK


def record_reason(nc_path: Path, status: str) -> str:
    """The error of a case's run record (``{rpm}.json`` beside ``nc_path``), or a generic text."""
    path = record_path(nc_path)
    if path.is_file():
        try:
            record = read_run_record(path)
        except (OSError, ValueError) as error:
            return f"{path.name}: unreadable run record ({error})"
        if isinstance(record, dict) and record.get("error"):
            return str(record["error"])
    return f"run status {status}"


class ResultSet:
    """The results of one workflow configuration in ``results_dir``.

    ``config`` is the loaded workflow configuration, ``plan`` the run plan of the published
    tables for it (:func:`thesis_repro.reproduction.run_plan.build_plan`).
    """

    def __init__(self, config: Config, results_dir: Path | str, plan: RunPlan):
        self.config = config
        self.results_dir = Path(results_dir)
        self.layout = Layout(self.results_dir)
        self.plan = plan
        self._rows: dict[tuple[str, str], dict | None] = {}
        self._peaks: dict[tuple[str, str], dict] = {}

    # -- tables ------------------------------------------------------------------------------

    def rows(self, fidelity: str, design: str) -> dict | None:
        """The rows of ``design``'s table of ``fidelity`` by file (None if not computed)."""
        key = (fidelity, design)
        if key not in self._rows:
            rows_path, peaks_path, _ = self.layout.table(fidelity, design)
            self._rows[key] = read_rows(rows_path) if rows_path.is_file() else None
            self._peaks[key] = read_peaks(peaks_path) if peaks_path.is_file() else {}
        return self._rows[key]

    def peaks(self, case: Case, point: int) -> list[tuple[float, float]]:
        """Band peaks ``[(Hz, in), …]`` of an ``ok`` case at ``point``."""
        self.rows(case.fidelity, case.design)
        return self._peaks[(case.fidelity, case.design)].get((case.file, point), [])

    # -- cases -------------------------------------------------------------------------------

    def _lookup(self, fidelity: str, design: str, rpm: float, file: str, expected_hash: str, label: str) -> Case:
        rows = self.rows(fidelity, design)
        row = (rows or {}).get(file)
        if row is None:
            where = "no table" if rows is None else "no row in its table"
            return Case(fidelity, design, rpm, "missing", f"{file}: no computed result ({where}); run snakemake",
                        file, label=label)
        if row["config_hash"] != expected_hash:
            return Case(fidelity, design, rpm, "stale", f"{file} was computed from another configuration; "
                        f"re-run snakemake", file, label=label)
        if row["status"] != OK:
            return Case(fidelity, design, rpm, row["status"], record_reason(self.layout.path(file), row["status"]),
                        file, label=label)
        statistics = {k: row[k] for k in ("sum_10", "max_10", "sum_19", "max_19")}
        return Case(fidelity, design, rpm, OK, "", file, statistics, label)

    def plain(self, fidelity: str, design: str, rpm: float) -> Case:
        """The workflow's own run of ``design`` at ``rpm`` [rev/min] in ``fidelity``."""
        label = self.config.design_title(design)
        if design not in self.config.designs:
            return Case(fidelity, design, rpm, "not_run", f"design {design!r} is not among the workflow's designs "
                        f"(config designs: {', '.join(self.config.designs)})", label=label)
        if fidelity not in self.config.fidelities:
            return Case(fidelity, design, rpm, "not_run", f"fidelity {fidelity!r} is not run by the workflow",
                        label=label)
        speed = next((r for r in self.config.speeds_rpm if r == rpm), None)
        if speed is None:
            return Case(fidelity, design, rpm, "not_run", f"{rpm_label(rpm)} rev/min is not among the workflow's "
                        f"speeds_rpm", label=label)
        # the workflow's own speed value: 3000 and 3000.0 are different configurations to the hash
        expected = case_config(self.config, design, speed, fidelity).config_hash
        return self._lookup(fidelity, design, rpm, run_file(fidelity, design, rpm), expected, label)

    def published_run(self, run: str, rpm: float, kind: str = "as_run") -> Case:
        """The case behind published run ``run`` (a run of the runs file) at ``rpm``, as
        ``kind`` (``as_run`` or ``as_printed``), in the runs file's fidelity."""
        resolution = self.plan.resolve(run, kind, rpm)
        label = f"{self.plan.titles[run]} ({kind.replace('_', ' ')})"
        if resolution.status != "planned":
            return Case(self.plan.fidelity, resolution.design, rpm, resolution.status, resolution.reason, label=label)
        return self._lookup(self.plan.fidelity, resolution.path_design, rpm, resolution.path,
                            resolution.config_hash, label)

    def divergence(self, fidelity: str, design: str, rpm: float) -> str | None:
        """The error of the plain run of ``design`` at ``rpm`` if its run record says it
        diverged (the evidence beside an unreproducible block), else ``None``."""
        record = record_path(self.layout.run(fidelity, design, rpm))
        if not record.is_file():
            return None
        content = read_run_record(record)
        return content.get("error") if content.get("status") == "diverged" else None

    # -- time series -------------------------------------------------------------------------

    def series(self, case: Case, point: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(true time [s], listing time T [s], displacement [in]) of ``point`` of an ``ok`` case."""

        if not case.ok:
            raise ValueError(f"{case.file or case.design}: no time series ({case.status}: {case.reason})")
        with xr.open_dataset(self.layout.path(case.file)) as dataset:
            return (dataset["time"].values.astype(np.float64), dataset["listing_time"].values.astype(np.float64),
                    dataset["displacement"].sel(point=point).values.astype(np.float64))

    def case_files(self) -> list[str]:
        """Every case file named by the computed tables (relative to the results directory)."""
        files = []
        for fidelity in self.config.fidelities:
            for design in self.config.designs:
                files.extend(self.rows(fidelity, design) or {})
        return files
