"""The diff of every selected published cell: :class:`Diff` (its cells, failures, exit code and
summary per table and block) and :func:`compute_diff`, which builds it from a results directory.
The writers are :mod:`~thesis_repro.reproduction.diff.markdown`,
:mod:`~thesis_repro.reproduction.diff.csv_table` and :mod:`~thesis_repro.reproduction.diff.json_document`."""

from __future__ import annotations

import math
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

from thesis_repro.config.configuration import Config
from thesis_repro.errors import ConfigError, PublishedTableError
from thesis_repro.reproduction.diff.cells import (
    COMPUTED,
    DEFAULT_TOLERANCE,
    EXEMPT_FLAGS,
    EXIT_NOT_COMPUTED,
    EXIT_OUTSIDE,
    NOT_COMPUTED,
    CellDiff,
    compare_cells,
)
from thesis_repro.reproduction.published import load_published
from thesis_repro.reproduction.results import ResultSet
from thesis_repro.reproduction.run_plan.plan import KINDS, RUNS_FILE, STATISTICS_TABLES, RunPlan
from thesis_repro.reproduction.run_plan.resolution import build_plan


@dataclass
class Diff:
    """The comparison of every selected published cell (see :func:`compute_diff`)."""

    cells: list[CellDiff]
    tolerance: float
    plan: RunPlan
    results_dir: str

    @property
    def fidelity(self) -> str:
        """The fidelity of the compared runs (that of the runs file)."""
        return self.plan.fidelity

    @property
    def runs_file(self) -> str:
        """The run configurations file."""
        return self.plan.source

    @property
    def failures(self) -> list[CellDiff]:
        """As-run cells outside the tolerance or missing their peak (``typo``/``inconsistent`` exempt)."""
        return [c for c in self.cells if c.flag not in EXEMPT_FLAGS and c.as_run.status in ("outside", "no_peak")]

    @property
    def not_computed(self) -> list[CellDiff]:
        """As-run cells the workflow should have computed but has no current result for."""
        return [c for c in self.cells if c.as_run.status in NOT_COMPUTED]

    @property
    def exit_code(self) -> int:
        """:data:`EXIT_OUTSIDE`, :data:`EXIT_NOT_COMPUTED` or 0 (see the module docstring)."""
        if self.failures:
            return EXIT_OUTSIDE
        return EXIT_NOT_COMPUTED if self.not_computed else 0

    def summary(self) -> list[dict]:
        """Per table and block (``block = "all"`` for the whole table): counts and errors.

        Keys: ``table``, ``block``, ``run``, ``cells`` (printed, non-blank), for each kind
        ``{kind}_n`` (cells in the statistics), ``{kind}_mean`` and ``{kind}_max`` (relative,
        ``None`` if no cell), ``{kind}_outside``; and the counts ``flagged``,
        ``unreproducible``, ``not_computed`` (as run, every other non-computed status).
        """
        groups: dict[tuple[int, str], list[CellDiff]] = defaultdict(list)
        for diff in self.cells:
            groups[(diff.cell.table, diff.cell.design)].append(diff)
            groups[(diff.cell.table, "all")].append(diff)
        rows = []
        for (table, block), diffs in sorted(groups.items(), key=lambda g: (g[0][0], g[0][1] != "all", g[0][1])):
            printed = [d for d in diffs if d.cell.value is not None]
            runs = sorted({d.run for d in diffs if d.run}) if block != "all" else []
            row = {"table": table, "block": block, "run": ", ".join(runs),
                   "cells": len(printed)}
            for kind in KINDS:
                errors = [d.comparison(kind).rel_error for d in printed
                          if d.counted and d.comparison(kind).status in COMPUTED]
                row[f"{kind}_n"] = len(errors)
                row[f"{kind}_mean"] = sum(errors) / len(errors) if errors else None
                row[f"{kind}_max"] = max(errors) if errors else None
                row[f"{kind}_outside"] = sum(1 for d in printed if d.flag not in EXEMPT_FLAGS
                                             and d.comparison(kind).status in ("outside", "no_peak"))
            row["flagged"] = sum(1 for d in printed if d.flag)
            row["unreproducible"] = sum(1 for d in printed if d.as_run.status == "unreproducible")
            row["not_computed"] = sum(1 for d in printed if d.as_run.status not in
                                      (*COMPUTED, "no_peak", "unreproducible"))
            rows.append(row)
        return rows


def compute_diff(config: Config, results_dir: Path | str, runs_file: Path | str = RUNS_FILE,
                 tolerance: float = DEFAULT_TOLERANCE, tables: list[int] | None = None,
                 plan: RunPlan | None = None) -> Diff:
    """Compare the computed tables in ``results_dir`` with the published tables.

    ``tolerance`` is relative (dimensionless, >= 0; 1e-3 = 0.1 %); ``tables`` restricts the
    diff to those table numbers (default: every statistics table, 3–11). Raises
    :class:`~thesis_repro.errors.ConfigError` for a bad tolerance, an unknown table, or a
    results directory without computed tables (with a hint to run snakemake).
    """
    if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)) or not math.isfinite(tolerance) \
            or tolerance < 0:
        raise ConfigError(f"--tolerance: {tolerance!r} must be a finite relative error >= 0 (e.g. 0.001 = 0.1 %)")
    for table in tables or []:
        if table not in STATISTICS_TABLES:
            raise ConfigError(f"--table: {table!r} is not a statistics table of the thesis; allowed: "
                              f"{', '.join(map(str, STATISTICS_TABLES))} (Table 2 is model data)")
    plan = plan or build_plan(config, runs_file)
    results_dir = Path(results_dir)
    results = ResultSet(config, results_dir, plan)
    if not plan.skipped and not results.layout.tables_dir(plan.fidelity).is_dir():
        raise ConfigError(f"no computed tables in {results.layout.tables_dir(plan.fidelity)}: run `snakemake -j2` "
                          f"first (or pass --results DIR)")
    selected = set(tables or STATISTICS_TABLES)
    try:
        published = [cell for cell in load_published() if cell.table in selected]
    except PublishedTableError as error:
        raise ConfigError(str(error)) from None
    return Diff(compare_cells(plan, results, published, tolerance), float(tolerance), plan, str(results_dir))
