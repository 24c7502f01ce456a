"""The diff as a Markdown report (``results/diff.md``, ``thesis-repro diff --format md``): the
verdict, the summary per table and block, the run configurations, the exceptions, then every cell."""

from __future__ import annotations

import math
from collections import defaultdict

from thesis_repro.reproduction.diff.cells import EXIT_NOT_COMPUTED, EXIT_OUTSIDE, NOT_COMPUTED, CellDiff
from thesis_repro.reproduction.diff.compute import Diff
from thesis_repro.storage.layout import display_path


def diff_markdown(diff: Diff) -> str:
    """The diff as a Markdown report: summary, exceptions, then every cell per table."""
    out = [f"# Computed vs published tables ({diff.fidelity} fidelity)", "",
           f"Results `{display_path(diff.results_dir)}`; run configurations "
           f"`{display_path(diff.runs_file, diff.results_dir)}`; tolerance "
           f"{percent(diff.tolerance)} relative. *As run*: the run that reproduces the table "
           f"(reproduction audit); *as printed*: the Appendix A listing's own configuration. "
           f"Means and maxima leave out flagged cells (suspected typos, copies inconsistent with "
           f"another table, reduced-precision prints) and published zeros; typos and inconsistent "
           f"copies never fail the diff.", "", f"**{_verdict(diff)}**", "", "## Per table and block", "",
           "| table | block | run | cells | as run: n | mean | max | outside | as printed: n | mean | max "
           "| flagged | unreproducible | not computed |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for row in diff.summary():
        out.append(f"| {row['table']} | {'**all**' if row['block'] == 'all' else row['block']} | {row['run']} "
                   f"| {row['cells']} | {row['as_run_n']} | {percent(row['as_run_mean'])} "
                   f"| {percent(row['as_run_max'])} | {row['as_run_outside']} | {row['as_printed_n']} "
                   f"| {percent(row['as_printed_mean'])} | {percent(row['as_printed_max'])} "
                   f"| {row['flagged']} | {row['unreproducible']} | {row['not_computed']} |")
    out += _configurations(diff)
    out += _cell_section("Cells outside the tolerance (as run)", diff.failures)
    out += _cell_section("Flagged cells (not in the means)", [d for d in diff.cells if d.flag])
    out += _grouped_section(diff, "Not reproducible (as run)", ("unreproducible",))
    out += _grouped_section(diff, "Not computed (as run)", ("pending", "not_selected", "not_run", *NOT_COMPUTED))
    out += ["", "## Every cell"]
    for table in sorted({d.cell.table for d in diff.cells}):
        out += _cell_section(f"Table {table}", [d for d in diff.cells if d.cell.table == table], level=3)
    return "\n".join(out) + "\n"


def _configurations(diff: Diff) -> list[str]:
    out = ["", "## Run configurations", "", "Design and `--set` overrides by speed (rev/min); "
           f"from `{display_path(diff.runs_file, diff.results_dir)}`.", "",
           "| table | block | run | as run | as printed |", "|---|---|---|---|---|"]
    for number, table in sorted(diff.plan.tables.items()):
        if number not in {d.cell.table for d in diff.cells}:
            continue
        for heading, runs in table.blocks.items():
            for run in dict.fromkeys(runs.values()):
                points = ", ".join(str(p) for p, r in runs.items() if r == run)
                label = run if len(set(runs.values())) == 1 else f"{run} (point {points})"
                out.append(f"| {number} | {heading} | {label} | {_escape(diff.plan.describe(run, 'as_run'))} "
                           f"| {_escape(diff.plan.describe(run, 'as_printed'))} |")
        if table.note:
            out.append(f"| {number} | | | *{_escape(table.note)}* | |")
    return out


def _verdict(diff: Diff) -> str:
    if diff.failures:
        return f"{len(diff.failures)} as-run cell(s) outside the tolerance (exit code {EXIT_OUTSIDE})."
    if diff.not_computed:
        return (f"{len(diff.not_computed)} as-run cell(s) have no current result; run snakemake "
                f"(exit code {EXIT_NOT_COMPUTED}).")
    return "Every computed as-run cell is within the tolerance (exit code 0)."


def _cell_section(title: str, diffs: list[CellDiff], level: int = 2) -> list[str]:
    out = ["", f"{'#' * level} {title}", ""]
    if not diffs:
        return out + ["None."]
    out += ["| design | rpm | point | statistic | Hz | published | as run | error | as printed | error "
            "| status | note |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for d in diffs:
        c = d.cell
        status = d.as_run.status + (f" ({d.flag})" if d.flag else "")
        if d.as_run.status in ("no_peak", *NOT_COMPUTED):
            status += f": {d.as_run.reason}"
        out.append(f"| {c.design} | {c.rpm} | {c.point} | {c.statistic} | "
                   f"{'' if c.frequency_hz is None else f'{c.frequency_hz:g}'} | {c.value_text} | "
                   f"{_number(d.as_run.value)} | {percent(d.as_run.rel_error)} | "
                   f"{_number(d.as_printed.value)} | {percent(d.as_printed.rel_error)} | {status} | "
                   f"{_escape(c.note)} |")
    return out


def _grouped_section(diff: Diff, title: str, statuses: tuple[str, ...]) -> list[str]:
    groups: dict[tuple, list[int]] = defaultdict(list)
    for d in diff.cells:
        if d.as_run.status in statuses:
            key = (d.cell.table, d.cell.design, d.as_run.status, d.as_run.reason)
            if d.cell.rpm not in groups[key]:
                groups[key].append(d.cell.rpm)
    out = ["", f"## {title}", ""]
    if not groups:
        return out + ["None."]
    out += ["| table | block | speeds (rev/min) | status | reason |", "|---|---|---|---|---|"]
    for (table, design, status, reason), speeds in groups.items():
        out.append(f"| {table} | {design} | {', '.join(map(str, speeds))} | {status} | {_escape(reason)} |")
    return out


def percent(value: float | None) -> str:
    """A dimensionless fraction as a percentage with three significant digits (``1.64e-5`` ->
    ``0.00164 %``; empty for None or NaN): the one percentage format of the diff, the
    comparison of designs and the report."""
    return "" if value is None or not math.isfinite(value) else f"{100 * value:.3g} %"


def _number(value: float | None) -> str:
    return "" if value is None or not math.isfinite(value) else f"{value:.6f}"


def _escape(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")
