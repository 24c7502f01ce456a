"""Thesis Tables 3–11 as report tables: published, as run, as printed and relative error.

Every number comes from the diff (:class:`thesis_repro.reproduction.diff.compute.Diff`): each published cell
with its two comparisons; nothing is compared here. A statistics table (3–5, 7–9, 11) has a
heading row per printed block, then one row per engine speed (column groups: sum/max of
points 10 and 19); a peak table (6, 10) a heading row per mass point, then one row per
printed peak frequency (column groups: the printed columns). Each computed cell shows our
value and its relative error, coloured as the diff judged it against the tolerance; flagged,
unreproducible and not computed cells carry a footnote with the reason.
"""

from __future__ import annotations

from thesis_repro.report.catalogue import TABLES
from thesis_repro.report.document import Cell, Table
from thesis_repro.reproduction.diff.cells import COMPUTED, CellDiff
from thesis_repro.reproduction.diff.compute import Diff
from thesis_repro.reproduction.diff.markdown import percent
from thesis_repro.reproduction.run_plan.plan import KINDS

#: Column groups of a statistics block, in the thesis's order.
STATISTIC_COLUMNS = (("sum", 10), ("max", 10), ("sum", 19), ("max", 19))
#: Flag of a published cell → what the footnote calls it.
FLAG_NAMES = {"typo": "suspected typo", "inconsistent": "inconsistent with another printed copy",
              "reduced_precision": "printed to reduced precision"}
#: Statuses that mean "not computed" → short cell text.
NOT_COMPUTED_TEXT = {"pending": "pending", "not_selected": "not run", "not_run": "not run", "missing": "missing",
                     "stale": "stale", "incomplete": "diverged/incomplete", "no_run_config": "no run",
                     "no_peak": "no peak"}


class _Notes:
    """Numbered footnotes of one table (one number per distinct text)."""

    def __init__(self):
        self.texts: dict[str, int] = {}

    def mark(self, text: str) -> str:
        if text not in self.texts:
            self.texts[text] = len(self.texts) + 1
        return str(self.texts[text])

    def lines(self) -> list[str]:
        return [f"[{number}] {text}" for text, number in self.texts.items()]


def _incomplete_text(reason: str) -> str:
    return "diverged" if "diverged" in reason else NOT_COMPUTED_TEXT["incomplete"]


def comparison_cell(diff: CellDiff, kind: str, notes: _Notes) -> Cell:
    """Our value of a published cell for ``kind`` (``as_run``/``as_printed``), coloured."""
    found = diff.comparison(kind)
    if found.status in COMPUTED:
        css = "ok" if found.status == "ok" else "fail"
        if diff.flag:
            css += " flagged"
        sub = percent(found.rel_error) if found.rel_error is not None else f"Δ {found.abs_error:.2g}"
        return Cell(f"{found.value:.6f}", sub, css)
    if found.status == "blank":
        return Cell("", css="blank")
    if found.status == "unreproducible":
        return Cell("—", css="unreproducible", mark=notes.mark(f"unreproducible: {found.reason}"))
    label = _incomplete_text(found.reason) if found.status == "incomplete" else NOT_COMPUTED_TEXT.get(
        found.status, found.status)
    return Cell(label, css="missing", mark=notes.mark(f"{label}: {found.reason}"))


def published_cell(diff: CellDiff, notes: _Notes) -> Cell:
    """The printed value, with a footnote for a flag or a transcription note."""
    cell = diff.cell
    if cell.value is None:
        return Cell("", css="blank")
    if diff.flag:
        return Cell(cell.value_text, css="published flagged",
                    mark=notes.mark(f"{FLAG_NAMES[diff.flag]}: {cell.note}"))
    return Cell(cell.value_text, css="published", mark=notes.mark(cell.note) if cell.note else "")


def _group_columns(labels: list[str]) -> tuple[list[tuple[str, int]], list[str]]:
    groups = [(label, 3) for label in labels]
    columns = [name for _ in labels for name in ("published", "as run", "as printed")]
    return groups, columns


def _cells(diff: CellDiff | None, notes: _Notes) -> list:
    if diff is None:
        return [Cell("", css="blank")] * 3
    return [published_cell(diff, notes), *(comparison_cell(diff, kind, notes) for kind in KINDS)]


def _block_label(diff: Diff, table: int, heading: str, point: int | None = None) -> str:
    """“heading” → the run(s) behind it (and their titles)."""
    plan = diff.plan.tables.get(table)
    blocks = plan.blocks.get(heading, {}) if plan else {}
    runs = [blocks[point]] if point is not None and point in blocks else sorted(set(blocks.values()))
    titles = ", ".join(f"{diff.plan.titles.get(run, run)} (run {run})" for run in runs)
    return f"printed “{heading}”: {titles or 'no run'}"


def statistics_table(diff: Diff, table: int) -> Table:
    """Statistics table ``table`` (3–5, 7–9, 11): one heading row per printed block, then
    one row per speed."""
    cells = [d for d in diff.cells if d.cell.table == table]
    notes = _Notes()
    rows: list = []
    for heading in dict.fromkeys(d.cell.design for d in cells):
        by_key = {(d.cell.rpm, d.cell.statistic, d.cell.point): d for d in cells if d.cell.design == heading}
        rows.append(_block_label(diff, table, heading))
        rows += [[f"{rpm}", *(c for statistic, point in STATISTIC_COLUMNS
                              for c in _cells(by_key.get((rpm, statistic, point)), notes))]
                 for rpm in sorted({rpm for rpm, _, _ in by_key})]
    groups, columns = _group_columns([f"{s} {p}th" for s, p in STATISTIC_COLUMNS])
    return Table(anchor=f"table-{table}", title=TABLES[table], columns=["rpm", *columns], rows=rows,
                 number=str(table), notes=notes.lines(), header_groups=[("", 1), *groups])


def peak_table(diff: Diff, table: int) -> Table:
    """Peak table ``table`` (6, 10): one heading row per mass point, then one row per printed
    peak frequency; column groups are the printed columns (peaks and increases)."""
    cells = [d for d in diff.cells if d.cell.table == table]
    notes = _Notes()
    columns_of = list(dict.fromkeys((d.cell.design, d.cell.statistic) for d in cells))
    rows: list = []
    for point in sorted({d.cell.point for d in cells}):
        mine = [d for d in cells if d.cell.point == point]
        by_key = {(d.cell.frequency_hz, d.cell.design, d.cell.statistic): d for d in mine}
        headings = dict.fromkeys(d.cell.design for d in mine)
        rows.append(f"Mass point {point}: " + "; ".join(_block_label(diff, table, h, point) for h in headings))
        rows += [[f"{f:g}", *(c for design, statistic in columns_of
                              for c in _cells(by_key.get((f, design, statistic)), notes))]
                 for f in dict.fromkeys(d.cell.frequency_hz for d in mine)]
    groups, columns = _group_columns([f"“{design}” {'increase' if statistic == 'peak_increase' else 'peak'}"
                                      for design, statistic in columns_of])
    return Table(anchor=f"table-{table}", title=TABLES[table], columns=["Hz", *columns], rows=rows,
                 number=str(table), notes=notes.lines(), header_groups=[("", 1), *groups])


def thesis_table(diff: Diff, table: int) -> Table:
    """Thesis table ``table`` (3–11) with the anchor ``table-N``."""
    if not any(d.cell.table == table for d in diff.cells):
        return Table(anchor=f"table-{table}", title=TABLES[table], columns=[], rows=[], number=str(table),
                     notes=[f"Table {table} is not part of this diff."])
    return peak_table(diff, table) if table in (6, 10) else statistics_table(diff, table)
