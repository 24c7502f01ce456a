"""Designs against a baseline: is a design better than the free end, where, and by how much?

For every design, speed and mass point (10 and 19) the thesis's two band statistics — the
sum and the largest FFT amplitude of the displacement in 150–550 Hz [in] — are set beside
the baseline design's (the free end by default), like with like:

* ``rk4`` — the workflow's own runs (``results/runs/{fidelity}/{design}/{rpm}.nc``, through
  the tables of :class:`~thesis_repro.reproduction.results.ResultSet`): the same fidelity,
  window and solver settings for the design and the baseline, never the published tables'
  variant runs (such as the free end's T_skip 0.9 s thesis run);
* ``sweep`` — the dense frequency-domain sweep (``results/beyond/sweep/{design}.nc``, the
  corrected fidelity's exact steady state, :func:`thesis_repro.frequency.steady_state.sweep`).

The change is ``design / baseline − 1`` (dimensionless): negative means a smaller vibration
than the baseline, i.e. better. :func:`change_text` says it in words ("19 % lower than
free_end (better)"), so that a sign is never read the wrong way round. The speed ranges where
a design is better are runs of consecutive compared speeds with a negative change; the mean
over a range compares the means of the statistic over the range's speeds.
"""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from thesis_repro.config.configuration import Config
from thesis_repro.errors import ConfigError
from thesis_repro.reproduction.diff.markdown import percent
from thesis_repro.reproduction.results import ResultSet
from thesis_repro.spectral import THESIS_POINTS
from thesis_repro.storage.layout import Layout, display_path, rpm_label

#: The design the others are compared with unless another is named.
DEFAULT_BASELINE = "free_end"
#: The band statistics compared (``sum`` and ``max`` of |X_k| over 150–550 Hz, in).
STATISTICS: tuple[str, ...] = ("sum", "max")
#: Where the statistics come from.
SOURCES: tuple[str, ...] = ("rk4", "sweep")
#: The fidelity of the dense sweep (the linear machine is the corrected fidelity's).
SWEEP_FIDELITY = "corrected"
#: Status of a comparison with both values.
OK = "ok"


def change_text(relative: float | None, baseline: str) -> str:
    """``relative`` = design / baseline − 1 in words: ``19.2 % lower than free_end (better)``,
    ``22 % higher than free_end (worse)``, ``same as free_end``; ``—`` without a value."""
    if relative is None or not math.isfinite(relative):
        return "—"
    if relative == 0:
        return f"same as {baseline}"
    side, verdict = ("lower", "better") if relative < 0 else ("higher", "worse")
    return f"{percent(abs(relative))} {side} than {baseline} ({verdict})"


def _relative(value: float | None, baseline_value: float | None) -> float | None:
    if value is None or baseline_value is None or not baseline_value:
        return None
    return value / baseline_value - 1


@dataclass(frozen=True)
class SpeedComparison:
    """One statistic of one design at one speed and point, beside the baseline's.

    ``value`` and ``baseline_value`` in inch (``None`` when not available: ``status`` and
    ``reason`` say why, e.g. ``missing``, ``diverged``, ``not_run``); ``rpm`` in rev/min.
    """

    design: str
    rpm: float
    point: int
    statistic: str
    value: float | None
    baseline_value: float | None
    status: str = OK
    reason: str = ""

    @property
    def relative(self) -> float | None:
        """design / baseline − 1 (dimensionless; negative: better)."""
        return _relative(self.value, self.baseline_value)

    @property
    def better(self) -> bool | None:
        """True if the design's statistic is below the baseline's (None without both values)."""
        relative = self.relative
        return None if relative is None else relative < 0


@dataclass(frozen=True)
class DesignSummary:
    """One design's statistic at one point over the compared speeds.

    ``better_ranges`` and ``worse_ranges`` are ``(first, last)`` speed ranges [rev/min] of
    consecutive compared speeds; ``mean_value`` and ``mean_baseline`` the means [in] over the
    speeds where both have values (``n_speeds`` of them).
    """

    design: str
    point: int
    statistic: str
    better_ranges: tuple[tuple[float, float], ...]
    worse_ranges: tuple[tuple[float, float], ...]
    mean_value: float | None
    mean_baseline: float | None
    n_speeds: int

    @property
    def mean_relative(self) -> float | None:
        """mean(design) / mean(baseline) − 1 over the range (dimensionless; negative: better)."""
        return _relative(self.mean_value, self.mean_baseline)


@dataclass(frozen=True)
class DesignComparison:
    """Every design against the baseline (see the module docstring).

    ``source`` is ``rk4`` or ``sweep``; ``fidelity`` the fidelity of both; ``speed_range``
    ``(low, high)`` [rev/min] the speeds compared (``None``: all); ``titles`` the designs' titles;
    ``unavailable`` maps a design without any data (its sweep not computed or skipped) to why.
    """

    source: str
    fidelity: str
    baseline: str
    designs: tuple[str, ...]
    points: tuple[int, ...]
    speed_range: tuple[float, float] | None
    rows: tuple[SpeedComparison, ...]
    titles: dict
    unavailable: dict = field(default_factory=dict)

    def rows_of(self, design: str, point: int, statistic: str) -> list[SpeedComparison]:
        """The rows of one design, point and statistic, by speed."""
        return sorted((r for r in self.rows if (r.design, r.point, r.statistic) == (design, point, statistic)),
                      key=lambda r: r.rpm)

    def summary(self, design: str, point: int, statistic: str) -> DesignSummary:
        """Where ``design`` is better or worse than the baseline, and the means over the range."""
        rows = self.rows_of(design, point, statistic)
        compared = [r for r in rows if r.better is not None]
        mean_value = float(np.mean([r.value for r in compared])) if compared else None
        mean_baseline = float(np.mean([r.baseline_value for r in compared])) if compared else None
        return DesignSummary(design, point, statistic, _ranges(compared, -1), _ranges(compared, +1),
                             mean_value, mean_baseline, len(compared))

    def summaries(self) -> list[DesignSummary]:
        """:meth:`summary` of every design, point and statistic."""
        return [self.summary(d, p, s) for d in self.designs for p in self.points for s in STATISTICS]

    @property
    def description(self) -> str:
        """One line: what is compared with what, and how the change is defined."""
        where = ("the workflow's plain RK4 runs (results/runs/{fidelity}/{design}/{rpm}.nc; not the published "
                 "tables' variant runs)" if self.source == "rk4" else
                 "the dense frequency-domain sweep (results/beyond/sweep/{design}.nc, exact steady state)")
        speeds = "all speeds" if self.speed_range is None else \
            f"{rpm_label(self.speed_range[0])}–{rpm_label(self.speed_range[1])} rev/min"
        return (f"Band statistics (sum and max of |X| in 150–550 Hz, in) against {self.baseline}, "
                f"{self.fidelity} fidelity, from {where}, {speeds}; change = design / {self.baseline} − 1 "
                f"(lower is better)")

    # -- output ------------------------------------------------------------------------------

    def to_table(self) -> str:
        """Plain text: per design a table by speed and point, then its better ranges and means."""
        lines = [self.description, ""]
        for design in self.designs:
            lines.append(f"{design}: {self.titles.get(design, design)}")
            if design in self.unavailable:
                lines += [f"  not available: {self.unavailable[design]}", ""]
                continue
            header = ["rpm", "point", *(f"{s} [in]" for s in STATISTICS), f"{self.baseline} sum [in]",
                      "sum change", f"{self.baseline} max [in]", "max change"]
            body = []
            for point in self.points:
                by_speed = {s: self.rows_of(design, point, s) for s in STATISTICS}
                for sum_row, max_row in zip(by_speed["sum"], by_speed["max"], strict=False):
                    if sum_row.status != OK:
                        body.append([rpm_label(sum_row.rpm), str(point), f"{sum_row.status}: {sum_row.reason}"])
                        continue
                    body.append([rpm_label(sum_row.rpm), str(point), f"{sum_row.value:.6f}", f"{max_row.value:.6f}",
                                 f"{sum_row.baseline_value:.6f}", change_text(sum_row.relative, self.baseline),
                                 f"{max_row.baseline_value:.6f}", change_text(max_row.relative, self.baseline)])
            lines.extend("  " + line for line in _aligned(header, body))
            for summary in (self.summary(design, p, s) for p in self.points for s in STATISTICS):
                lines.append(f"  point {summary.point} {summary.statistic}: {summary_text(summary, self.baseline)}")
            lines.append("")
        return "\n".join(lines)

    def to_csv(self) -> str:
        """One row per design, speed, point and statistic (values in inch, change dimensionless)."""
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(["source", "fidelity", "baseline", "design", "rpm", "point", "statistic", "value_in",
                         "baseline_in", "change", "verdict", "status", "reason"])
        for row in self.rows:
            writer.writerow([self.source, self.fidelity, self.baseline, row.design, f"{row.rpm:g}", row.point,
                             row.statistic, csv_number(row.value), csv_number(row.baseline_value),
                             csv_number(row.relative), change_text(row.relative, self.baseline), row.status,
                             row.reason])
        return out.getvalue()

    def to_json(self) -> str:
        """Everything, with the definition of the change and the summaries."""
        summaries = [{**asdict(s), "mean_change": s.mean_relative,
                      "mean_verdict": change_text(s.mean_relative, self.baseline)} for s in self.summaries()]
        rows = [{**asdict(r), "change": r.relative, "verdict": change_text(r.relative, self.baseline)}
                for r in self.rows]
        return json.dumps({"source": self.source, "fidelity": self.fidelity, "baseline": self.baseline,
                           "designs": list(self.designs), "points": list(self.points),
                           "speed_range_rpm": self.speed_range, "units": "in",
                           "definition": self.description, "rows": rows, "summaries": summaries,
                           "unavailable": self.unavailable}, indent=1) + "\n"


def ranges_text(summary: DesignSummary) -> str:
    """``better at 3000–4000, 6000 rev/min; worse at 4500 rev/min`` (``no speed`` where there is none)."""
    def ranges(pairs):
        text = ", ".join(rpm_label(a) if a == b else f"{rpm_label(a)}–{rpm_label(b)}" for a, b in pairs)
        return f"{text} rev/min" if text else "no speed"

    return f"better at {ranges(summary.better_ranges)}; worse at {ranges(summary.worse_ranges)}"


def summary_text(summary: DesignSummary, baseline: str) -> str:
    """One line: the ranges where the design is better and worse, and the change of the means."""
    if summary.n_speeds == 0:
        return "no speed with both values"
    return (f"{ranges_text(summary)}; mean over {summary.n_speeds} speed(s) {summary.mean_value:.6f} in against "
            f"{summary.mean_baseline:.6f} in: {change_text(summary.mean_relative, baseline)}")


def csv_number(value: float | None) -> str:
    """A number as a CSV cell: exact (``repr`` round-trips), empty when there is none."""
    return "" if value is None else repr(float(value))


def _aligned(header: list[str], rows: list[list[str]]) -> list[str]:
    """Columns padded to their widest cell; a shorter row (a status text) runs on unpadded."""
    full = [r for r in rows if len(r) == len(header)]
    widths = [max([len(header[i]), *(len(r[i]) for r in full)]) for i in range(len(header))]
    return ["  ".join(c.ljust(w) for c, w in zip(row, widths, strict=False)).rstrip() for row in [header, *rows]]


def _ranges(rows: list[SpeedComparison], sign: int) -> tuple[tuple[float, float], ...]:
    """(first, last) speeds of the runs of consecutive compared rows whose change has ``sign``
    (−1: better, +1: worse; a change of exactly 0 is neither and ends a run)."""
    ranges: list[list[float]] = []
    previous = False
    for row in rows:
        matches = row.relative is not None and math.copysign(1, row.relative) == sign and row.relative != 0
        if matches and previous:
            ranges[-1][1] = row.rpm
        elif matches:
            ranges.append([row.rpm, row.rpm])
        previous = matches
    return tuple((a, b) for a, b in ranges)


def _in_range(rpm: float, speed_range) -> bool:
    return speed_range is None or speed_range[0] <= rpm <= speed_range[1]


def check_request(config: Config, designs, baseline: str, fidelity: str, points, speed_range,
                  source: str = "rk4") -> None:
    """Raise :class:`~thesis_repro.errors.ConfigError` naming the field and the allowed values for a
    design, baseline, fidelity, point, speed range or source the comparison cannot use."""
    allowed = ", ".join(config.designs)
    if not designs:
        raise ConfigError(f"DESIGN: name at least one design; allowed: {allowed} (config designs)")
    for design in [*designs, baseline]:
        if design not in config.designs:
            field = "--baseline" if design == baseline else "DESIGN"
            raise ConfigError(f"{field}: {design!r} is not run by the workflow; allowed: {allowed} (config designs; "
                              f"add it to 'designs' in your --config and run snakemake)")
    if source not in SOURCES:
        raise ConfigError(f"--source: {source!r}; allowed: {', '.join(SOURCES)}")
    fidelities = config.fidelities if source == "rk4" else [SWEEP_FIDELITY]
    if fidelity not in fidelities:
        raise ConfigError(f"--fidelity: {fidelity!r} is not run by the workflow for source {source}; allowed: "
                          f"{', '.join(fidelities)}")
    for point in points:
        if point not in THESIS_POINTS:
            raise ConfigError(f"--point: {point!r}; allowed: {', '.join(map(str, THESIS_POINTS))}")
    if speed_range is not None and not speed_range[0] <= speed_range[1]:
        raise ConfigError(f"--range: low {speed_range[0]:g} must not be above high {speed_range[1]:g} rev/min")


def held_design_entry(results_dir: Path | str, fidelity: str, design: str) -> tuple[dict, Path] | None:
    """The design entry (``type`` and parameters) ``design``'s case files of ``fidelity`` in
    ``results_dir`` were computed with, and the case file it was read from; ``None`` if the
    results hold no case file of it (``runs/{fidelity}/{design}/*.nc``)."""
    for path in sorted(Layout(results_dir).runs_dir(fidelity, design).glob("*.nc")):
        with xr.open_dataset(path) as dataset:
            text = dataset.attrs.get("config_json")
        if text is not None:
            case = json.loads(text)
            if case.get("design") == design:
                return case["absorber"], path
    return None


def with_held_designs(config: Config, results_dir: Path | str, fidelity: str, names) -> tuple[Config, list[str]]:
    """``config`` with each design of ``names`` it does not run but the results hold (run by
    another configuration, e.g. ``snakemake --configfile mine.yaml``) added, with the design
    entry its case files carry (:func:`held_design_entry`); and one note per design added.
    A design neither run nor held is left for :func:`check_request` to refuse."""
    added, notes = {}, []
    for name in dict.fromkeys(names):
        if name in config.designs:
            continue
        held = held_design_entry(results_dir, fidelity, name)
        if held is not None:
            added[name] = held[0]
            notes.append(f"note: {name} is not among the configuration's designs; its design entry is taken from "
                         f"its case files ({display_path(held[1], results_dir)})")
    if not added:
        return config, notes
    return config.with_design_entries(added, select=True), notes


def compare_runs(results: ResultSet, designs, baseline: str = DEFAULT_BASELINE, fidelity: str = "corrected",
                 points=THESIS_POINTS, speed_range=None) -> DesignComparison:
    """Every design of ``designs`` against ``baseline`` from the workflow's plain RK4 runs of
    ``fidelity`` at every workflow speed (within ``speed_range`` [rev/min] if given)."""
    config = results.config
    check_request(config, designs, baseline, fidelity, points, speed_range)
    if not results.layout.tables_dir(fidelity).is_dir():
        raise ConfigError(f"no computed results in {results.layout.tables_dir(fidelity)}: run `snakemake -j2` "
                          f"first (or pass --results DIR)")
    rows = []
    speeds = sorted(r for r in config.speeds_rpm if _in_range(r, speed_range))
    for rpm in speeds:
        reference = results.plain(fidelity, baseline, float(rpm))
        for design in designs:
            case = results.plain(fidelity, design, float(rpm))
            for point in points:
                for statistic in STATISTICS:
                    key = f"{statistic}_{point}"
                    if not case.ok or not reference.ok:
                        failed, who = (case, design) if not case.ok else (reference, baseline)
                        rows.append(SpeedComparison(design, float(rpm), point, statistic,
                                                    case.statistics.get(key), reference.statistics.get(key),
                                                    failed.status, f"{who}: {failed.reason}"))
                    else:
                        rows.append(SpeedComparison(design, float(rpm), point, statistic, case.statistics[key],
                                                    reference.statistics[key]))
    return DesignComparison("rk4", fidelity, baseline, tuple(designs), tuple(points),
                            None if speed_range is None else tuple(speed_range), tuple(rows), _titles(config))


def read_sweep(results_dir: Path | str, design: str) -> tuple[xr.Dataset | None, str]:
    """The dense sweep of ``design`` (loaded), or ``None`` and the reason it is not available
    (not computed, or skipped by the workflow: e.g. a rigid-body mode)."""
    path = Layout(results_dir).sweep(design)  # the dense sweep the workflow writes (rule beyond_sweep)
    if not path.is_file():
        return None, f"{display_path(path, results_dir)}: not computed (run snakemake)"
    with xr.open_dataset(path) as dataset:
        dataset = dataset.load()
    if dataset.attrs.get("skipped"):
        return None, str(dataset.attrs["skipped"])
    return dataset, ""


def compare_sweeps(config: Config, results_dir: Path | str, designs, baseline: str = DEFAULT_BASELINE,
                   points=THESIS_POINTS, speed_range=None) -> DesignComparison:
    """Every design against ``baseline`` on the dense sweep's speed grid (corrected fidelity)."""
    check_request(config, designs, baseline, SWEEP_FIDELITY, points, speed_range, "sweep")
    reference, why = read_sweep(results_dir, baseline)
    if reference is None:
        raise ConfigError(f"--baseline {baseline}: no dense sweep: {why}")
    grid = reference["rpm"].values
    rows, unavailable = [], {}
    for design in designs:
        dataset, reason = read_sweep(results_dir, design)
        if dataset is None:
            unavailable[design] = reason
            continue
        if not np.array_equal(dataset["rpm"].values, grid):
            raise ConfigError(f"{display_path(Layout(results_dir).sweep(design), results_dir)}: its speed grid differs "
                              f"from {baseline}'s; "
                              f"re-run snakemake")
        for i, rpm in enumerate(grid):
            if not _in_range(rpm, speed_range):
                continue
            for point in points:
                for statistic in STATISTICS:
                    rows.append(SpeedComparison(design, float(rpm), point, statistic,
                                                float(dataset[statistic].sel(point=point).values[i]),
                                                float(reference[statistic].sel(point=point).values[i])))
    return DesignComparison("sweep", SWEEP_FIDELITY, baseline, tuple(designs), tuple(points),
                            None if speed_range is None else tuple(speed_range), tuple(rows), _titles(config),
                            unavailable)


def _titles(config: Config) -> dict:
    return {name: design.get("title", name) for name, design in config.design_table.items()}
