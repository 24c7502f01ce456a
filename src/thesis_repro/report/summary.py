"""The report's first section: the diff summary, the same numbers as ``thesis-repro diff``
(:mod:`thesis_repro.reproduction.diff`): per table and per printed block, the cells, the mean
and largest relative error as run and as printed, the flagged, unreproducible and not computed
cells.
"""

from __future__ import annotations

from thesis_repro.report.context import ReportContext
from thesis_repro.report.document import Cell, Section, Table, text
from thesis_repro.reproduction.diff.markdown import percent
from thesis_repro.storage.layout import display_path


def section(context: ReportContext) -> Section:
    """The diff at the top: per-table mean and max error as run and as printed (the numbers
    of ``thesis-repro diff``), then per block."""
    diff = context.diff

    def row(entry):
        return [entry["table"], entry["block"],
                entry["cells"], entry["as_run_n"], percent(entry["as_run_mean"]), percent(entry["as_run_max"]),
                Cell(str(entry["as_run_outside"]), css="fail" if entry["as_run_outside"] else "ok"),
                entry["as_printed_n"], percent(entry["as_printed_mean"]), percent(entry["as_printed_max"]),
                entry["flagged"], entry["unreproducible"],
                Cell(str(entry["not_computed"]), css="missing" if entry["not_computed"] else "")]

    columns = ["table", "block", "cells", "n", "mean", "max", "outside", "n", "mean", "max", "flagged",
               "unreproducible", "not computed"]
    groups = [("", 3), ("as run", 4), ("as printed", 3), ("", 3)]
    summary = diff.summary()
    tables = Table("summary-diff", "Computed against published, per table", columns,
                   [row(e) for e in summary if e["block"] == "all"], header_groups=groups,
                   notes=[f"Tolerance {percent(diff.tolerance)} relative; exit code of thesis-repro diff: "
                          f"{diff.exit_code}. Means and maxima leave out flagged cells and published zeros."])
    blocks = Table("summary-blocks", "Per printed block", columns, [row(e) for e in summary if e["block"] != "all"],
                   header_groups=groups)
    if diff.failures:
        verdict = f"{len(diff.failures)} as-run cell(s) outside the tolerance."
    elif diff.not_computed:
        verdict = f"{len(diff.not_computed)} as-run cell(s) have no current result."
    else:
        verdict = "Every computed as-run cell is within the tolerance."
    return Section("section-summary", "The diff: computed against published", [
        text("<strong>{}</strong> The same numbers as <code>thesis-repro diff</code> ({} fidelity, runs file {}).",
             verdict, diff.fidelity, display_path(diff.runs_file)), tables, blocks])
