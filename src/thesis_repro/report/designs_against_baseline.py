"""The report section "Designs against the baseline": is each design the workflow runs better than
the free end, at which speeds, and by how much — in both fidelities, from the workflow's RK4 runs,
with the dense frequency-domain sweep beside the corrected runs.

Every number comes from :mod:`thesis_repro.reproduction.comparison` (the same as ``thesis-repro
compare``): the band statistics [in] of each design's plain runs against the baseline's plain runs
of the same fidelity, the change design / baseline − 1 said in words, the speed ranges where a
design is better and the change of the means over the workflow's speeds. Nothing is simulated here.
"""

from __future__ import annotations

import numpy as np

from thesis_repro.errors import ConfigError
from thesis_repro.report import figures
from thesis_repro.report.context import ReportContext
from thesis_repro.report.document import Cell, Figure, Section, Table, text
from thesis_repro.reproduction.comparison import (
    DEFAULT_BASELINE,
    STATISTICS,
    SWEEP_FIDELITY,
    DesignComparison,
    change_text,
    compare_runs,
    compare_sweeps,
    ranges_text,
)
from thesis_repro.reproduction.diff.markdown import percent
from thesis_repro.reproduction.results import ResultSet
from thesis_repro.spectral import THESIS_POINTS
from thesis_repro.storage.layout import rpm_label

ANCHOR = "section-designs-against-baseline"
TITLE = "Designs against the baseline"
_STATISTIC_NAMES = {"sum": "band sum", "max": "band max"}


def _change_cell(relative: float | None, status: str) -> Cell:
    """A table cell of a change: ``19.2 % lower`` (green) / ``22 % higher`` (red), or the status."""
    if relative is None:
        return Cell(status, css="missing")
    if relative == 0:
        return Cell("same")
    side = "lower" if relative < 0 else "higher"
    return Cell(f"{percent(abs(relative))} {side}", "better" if relative < 0 else "worse",
                css="ok" if relative < 0 else "fail")


def _table(comparison: DesignComparison, statistic: str, titles: dict) -> Table:
    speeds = sorted({r.rpm for r in comparison.rows})
    rows = []
    for design in comparison.designs:
        for point in comparison.points:
            by_speed = {r.rpm: r for r in comparison.rows_of(design, point, statistic)}
            summary = comparison.summary(design, point, statistic)
            ranges = ranges_text(summary) if summary.n_speeds else "no speed with both values"
            rows.append([titles.get(design, design), str(point),
                         *(_change_cell(by_speed[s].relative, by_speed[s].status) if s in by_speed else ""
                           for s in speeds),
                         ranges, change_text(summary.mean_relative, comparison.baseline)])
    return Table(f"designs-{comparison.fidelity}-{statistic}",
                 f"{_STATISTIC_NAMES[statistic].capitalize()} against {comparison.baseline}, "
                 f"{comparison.fidelity} fidelity (change of each design's {statistic} at the speed)",
                 ["design", "point", *(f"{rpm_label(s)} rpm" for s in speeds), "where", "mean over the speeds"],
                 rows, notes=[comparison.description + "."])


def _ratio_figure(comparison: DesignComparison, point: int, titles: dict, sweep: DesignComparison | None) -> Figure:
    """design / baseline of the band sum at ``point`` against speed: the RK4 runs as markers, the
    dense sweep (corrected fidelity) as lines where it was computed."""
    marks = {titles.get(d, d): {r.rpm: r.value / r.baseline_value for r in comparison.rows_of(d, point, "sum")
                                if r.relative is not None} for d in comparison.designs}
    if sweep is not None:
        curves = {}
        for design in sweep.designs:
            rows = [r for r in sweep.rows_of(design, point, "sum") if r.relative is not None]
            if rows:
                curves[titles.get(design, design)] = (np.array([r.rpm for r in rows]),
                                                      np.array([r.value / r.baseline_value for r in rows]))
        svg = figures.sweep_plot(curves, marks, f"band sum / {comparison.baseline}, point {point}")
        caption = (f"Lines: the dense sweep (exact steady state); circles: the workflow's {comparison.fidelity} "
                   f"RK4 runs. Below 1 the design vibrates less than {comparison.baseline}.")
    else:
        speeds = sorted({r.rpm for r in comparison.rows})
        series = {label: [values.get(s, np.nan) for s in speeds] for label, values in marks.items()}
        svg = figures.line_plot(speeds, series, "engine speed (rev/min)",
                                f"band sum / {comparison.baseline}, point {point}", markers=True)
        caption = (f"The workflow's {comparison.fidelity} RK4 runs. Below 1 the design vibrates less than "
                   f"{comparison.baseline}.")
    return Figure(f"designs-{comparison.fidelity}-ratio-{point}",
                  f"Band sum relative to {comparison.baseline} at point {point}, {comparison.fidelity} fidelity",
                  svg, caption=caption)


def _fidelity_section(results: ResultSet, designs: list[str], fidelity: str, baseline: str, titles: dict) -> Section:
    anchor = f"designs-{fidelity}"
    try:
        comparison = compare_runs(results, designs, baseline, fidelity)
    except ConfigError as error:
        return Section(anchor, f"{fidelity.capitalize()} fidelity", [text("Not available: {}.", error)])
    blocks = [_table(comparison, statistic, titles) for statistic in STATISTICS]
    sweep = None
    if fidelity == SWEEP_FIDELITY:
        try:
            sweep = compare_sweeps(results.config, results.results_dir, designs, baseline)
        except ConfigError as error:
            blocks.append(text("The dense sweep is not available: {}.", error))
        else:
            blocks += [text("The dense sweep of {} is not available: {}.", titles.get(d, d), why)
                       for d, why in sweep.unavailable.items()]
    blocks += [_ratio_figure(comparison, point, titles, sweep) for point in THESIS_POINTS]
    return Section(anchor, f"{fidelity.capitalize()} fidelity", blocks)


def section(context: ReportContext) -> Section:
    """The section for every design the workflow runs against the baseline
    (:data:`~thesis_repro.reproduction.comparison.DEFAULT_BASELINE`), in each workflow fidelity."""
    results, baseline = context.results, DEFAULT_BASELINE
    config = results.config
    titles = {name: design.get("title", name) for name, design in config.design_table.items()}
    designs = [d for d in config.designs if d != baseline]
    intro = text("Each design the workflow runs against {} (the same fidelity, window and settings: the workflow's "
                 "plain runs, not the published tables' variant runs). A change is the design's statistic over "
                 "{}'s, minus 1: <em>lower</em> is less vibration, i.e. better. The same numbers as "
                 "<code>thesis-repro compare {} --baseline {}</code>. New designs are best judged in the "
                 "corrected fidelity: the thesis fidelity runs the listings' quirks, e.g. the flywheel's INTEGER "
                 "dimensions.", baseline, baseline, " ".join(designs) or "DESIGN", baseline)
    if baseline not in config.designs:
        return Section(ANCHOR, TITLE, [intro, text("Not available: the baseline {} is not among the workflow's "
                                                   "designs (add it to <code>designs</code>).", baseline)])
    if not designs:
        return Section(ANCHOR, TITLE, [intro, text("The workflow runs no design besides {}.", baseline)])
    return Section(ANCHOR, TITLE, [intro], [_fidelity_section(results, designs, fidelity, baseline, titles)
                                            for fidelity in config.fidelities])
