"""A design grid's band statistics as maps: every grid design against the baseline, by speed range.

For a workflow configuration with a ``design_grid`` (:mod:`thesis_repro.config.design_grid`), each
grid design's plain RK4 runs are compared with the baseline's (the free end by default) through
:func:`thesis_repro.reproduction.comparison.compare_runs` — the same numbers as ``thesis-repro
compare`` — over each of the grid's speed ranges: the mean of a band statistic (sum or max of
|X| in 150–550 Hz [in]) over the range's speeds, the baseline's mean over the same speeds, and the
change ``mean(design) / mean(baseline) − 1`` (dimensionless; negative is better). The best design
of a range is the one with the lowest change among those compared at every speed of the range
(a design that diverged at one of them cannot win it). Nothing is simulated here.

:func:`grid_study` computes it; :meth:`GridStudy.to_csv` is the study's table and
:meth:`GridStudy.to_json` its best designs (:func:`write_grid_study` writes both for the workflow,
``{results}/study/{name}.csv`` and ``.json``), and :mod:`thesis_repro.report.study_page` draws the
maps.
"""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from thesis_repro.config.configuration import Config
from thesis_repro.config.design_grid import DesignGrid, design_grid
from thesis_repro.errors import ConfigError
from thesis_repro.reproduction.comparison import STATISTICS, change_text, compare_runs, csv_number
from thesis_repro.reproduction.results import ResultSet
from thesis_repro.reproduction.run_plan.resolution import build_plan
from thesis_repro.spectral import THESIS_POINTS
from thesis_repro.storage.atomic import write_text_atomic


@dataclass(frozen=True)
class MapCell:
    """One grid design over one speed range: the means [in] of a statistic over the speeds
    where the design and the baseline both have values (``n_speeds`` of the range's
    ``n_range_speeds``), and ``status``: ``ok`` when every speed was compared, else why not."""

    design: str
    indices: tuple[int, ...]
    mean_value: float | None
    mean_baseline: float | None
    n_speeds: int
    n_range_speeds: int
    status: str

    @property
    def relative(self) -> float | None:
        """mean(design) / mean(baseline) − 1 (dimensionless; negative: better)."""
        if self.mean_value is None or not self.mean_baseline:
            return None
        return self.mean_value / self.mean_baseline - 1

    @property
    def complete(self) -> bool:
        """True if the design was compared with the baseline at every speed of the range."""
        return self.n_speeds == self.n_range_speeds


@dataclass(frozen=True)
class RangeMap:
    """One map: a fidelity, point, statistic and speed range [rev/min], a cell per grid design."""

    fidelity: str
    point: int
    statistic: str
    speed_range: tuple[float, float]
    cells: tuple[MapCell, ...]

    def changes(self, shape: tuple[int, ...]) -> np.ndarray:
        """The changes (dimensionless) in an array of the grid's ``shape`` (NaN: no value)."""
        array = np.full(shape, np.nan)
        for cell in self.cells:
            if cell.relative is not None:
                array[cell.indices] = cell.relative
        return array

    @property
    def best(self) -> MapCell | None:
        """The cell with the lowest change among those compared at every speed (None if none)."""
        candidates = [c for c in self.cells if c.complete and c.relative is not None]
        return min(candidates, key=lambda c: c.relative) if candidates else None


@dataclass(frozen=True)
class GridStudy:
    """Every map of a grid: by fidelity, speed range, point and statistic."""

    grid: DesignGrid
    fidelities: tuple[str, ...]
    maps: tuple[RangeMap, ...]
    reasons: dict  # design -> why one of its speeds has no value (the first such reason)

    def map(self, fidelity: str, speed_range: tuple[float, float], point: int, statistic: str) -> RangeMap:
        """The map of one fidelity, range, point and statistic."""
        return next(m for m in self.maps
                    if (m.fidelity, m.speed_range, m.point, m.statistic) == (fidelity, speed_range, point, statistic))

    def to_csv(self) -> str:
        """One row per fidelity, range, point, statistic and grid design: the parameter values
        (their units: the base design's type), the means [in] and the change."""
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        names = [name for name, _ in self.grid.parameters]
        writer.writerow(["fidelity", "rpm_low", "rpm_high", "point", "statistic", "design", *names, "mean_in",
                         f"{self.grid.baseline}_mean_in", "change", "n_speeds", "n_range_speeds", "status"])
        for m in self.maps:
            for cell in m.cells:
                values = self.grid.values_of(cell.design)
                writer.writerow([m.fidelity, f"{m.speed_range[0]:g}", f"{m.speed_range[1]:g}", m.point, m.statistic,
                                 cell.design, *(repr(values[n]) for n in names), csv_number(cell.mean_value),
                                 csv_number(cell.mean_baseline), csv_number(cell.relative), cell.n_speeds,
                                 cell.n_range_speeds, cell.status])
        return out.getvalue()

    def to_json(self) -> str:
        """The best design of every map, with its parameter values, means and change in words."""
        best = []
        for m in self.maps:
            cell = m.best
            best.append({"fidelity": m.fidelity, "speed_range_rpm": list(m.speed_range), "point": m.point,
                         "statistic": m.statistic, "design": cell.design if cell else None,
                         "parameters": self.grid.values_of(cell.design) if cell else None,
                         "mean_in": cell.mean_value if cell else None,
                         "baseline_mean_in": cell.mean_baseline if cell else None,
                         "change": cell.relative if cell else None,
                         "verdict": change_text(cell.relative, self.grid.baseline) if cell else "no design compared "
                                    "at every speed of the range"})
        return json.dumps({"grid": self.grid.name, "base": self.grid.base, "baseline": self.grid.baseline,
                           "parameters": {n: list(v) for n, v in self.grid.parameters}, "units": "in",
                           "definition": "change = mean(design) / mean(baseline) - 1 over the range's speeds "
                                         "(lower is better); best = lowest change among designs compared at "
                                         "every speed of the range",
                           "best": best, "reasons": self.reasons}, indent=1) + "\n"


def grid_study(results: ResultSet, grid: DesignGrid) -> GridStudy:
    """The maps of ``grid`` from the workflow's plain runs in ``results``: every fidelity the
    workflow runs, every speed range of the grid, points 10 and 19, band sum and max."""
    config = results.config
    designs = list(grid.designs)
    maps, reasons = [], {}
    for fidelity in config.fidelities:
        for speed_range in grid.speed_ranges:
            comparison = compare_runs(results, designs, grid.baseline, fidelity, THESIS_POINTS, speed_range)
            n_range = sum(1 for rpm in config.speeds_rpm if speed_range[0] <= rpm <= speed_range[1])
            for point in THESIS_POINTS:
                for statistic in STATISTICS:
                    cells = []
                    for design in designs:
                        summary = comparison.summary(design, point, statistic)
                        failed = [r for r in comparison.rows_of(design, point, statistic) if r.status != "ok"]
                        for row in failed[:1]:
                            reasons.setdefault(design, f"{fidelity} {row.rpm:g} rev/min: {row.status}: {row.reason}")
                        status = "ok" if summary.n_speeds == n_range else (failed[0].status if failed else "missing")
                        cells.append(MapCell(design, grid.designs[design], summary.mean_value, summary.mean_baseline,
                                             summary.n_speeds, n_range, status))
                    maps.append(RangeMap(fidelity, point, statistic, speed_range, tuple(cells)))
    return GridStudy(grid, tuple(config.fidelities), tuple(maps), reasons)


def required_grid(config: Config) -> DesignGrid:
    """The configuration's design grid; ConfigError naming ``design_grid`` when it has none."""
    grid = design_grid(config)
    if grid is None:
        raise ConfigError("design_grid: the configuration has no design grid, so no study page")
    return grid


def write_grid_study(config: Config, results_dir: Path | str, table_output: Path | str,
                     best_output: Path | str) -> GridStudy:
    """The study of ``config``'s design grid (:func:`grid_study`) from the results in
    ``results_dir``, its table written to ``table_output`` (CSV) and its best designs to
    ``best_output`` (JSON), atomically. ConfigError (nothing written) if the configuration has
    no grid."""
    grid = required_grid(config)
    study = grid_study(ResultSet(config, Path(results_dir), build_plan(config)), grid)
    write_text_atomic(study.to_csv(), table_output)
    write_text_atomic(study.to_json(), best_output)
    return study
