"""Computed statistics against the published tables: ``thesis-repro diff`` and ``stats``.

For every printed cell of Tables 3–11 (:mod:`thesis_repro.reproduction.published`) the diff looks up the
value computed for the block's run (:mod:`thesis_repro.reproduction.run_plan`), once for the configuration
that reproduces the table (*as run*) and once for the listing as printed (*as printed*),
in the per-design tables of :mod:`thesis_repro.reproduction.band_tables`, and reports the relative error
``|computed - published| / |published|`` (dimensionless).

Each comparison ends in one status:

* ``ok`` / ``outside`` — computed, within / beyond the tolerance;
* ``no_peak`` — a peak cell with no computed band peak within one DFT bin of its frequency;
* ``unreproducible`` — nothing reproduces the cell (the reason comes from the runs file);
* ``pending`` (design not defined yet), ``not_selected`` (design not run by the workflow),
  ``not_run`` (speed not run), ``missing`` (no computed result), ``stale`` (the result was
  computed from another configuration), ``incomplete`` (the run's window did not fill);
* ``blank`` — the thesis leaves the cell empty.

Cells whose transcription note flags them are reported apart and left out of the means:
``typo`` (a suspected typing error), ``inconsistent`` (two printed copies of the value
disagree, so one of them is wrong) and ``reduced_precision`` (printed to fewer digits; such a
cell agrees if it is within one unit of its last printed digit). A published 0 agrees the
same way. Every cell also agrees when it is within half a unit of its last printed digit (a
printed number carries no more than its digits: it matters for small numbers such as the
increases of Tables 6 and 10, printed to 1e-6). A peak increase is the difference of two
peaks, so its tolerance is relative to the size of the two peaks, tolerance × (|peak| +
|baseline peak|), not to their small difference. The exit code of the command is
:data:`EXIT_OUTSIDE` if an as-run cell fails that
is not ``typo`` or ``inconsistent``, else :data:`EXIT_NOT_COMPUTED` if an as-run cell that
should have been computed was not, else 0; the as-printed errors never change it.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections import defaultdict
from dataclasses import asdict, dataclass
from pathlib import Path

from thesis_repro.errors import ConfigError, PublishedTableError, StatisticsError
from thesis_repro.reproduction.published import PublishedCell, load_published, printed_decimals
from thesis_repro.reproduction.results import ResultSet
from thesis_repro.reproduction.run_plan import KINDS, RUNS_FILE, STATISTICS_TABLES, RunPlan, build_plan
from thesis_repro.spectral import frequency_resolution_hz
from thesis_repro.storage.atomic import write_text_atomic
from thesis_repro.storage.layout import display_path

__all__ = [
    "DEFAULT_TOLERANCE",
    "EXIT_NOT_COMPUTED",
    "EXIT_OUTSIDE",
    "CellDiff",
    "Comparison",
    "Diff",
    "compare_cells",
    "compute_diff",
    "read_diff",
    "write_diff_reports",
]

#: Default relative tolerance (0.1 %), the issue's bound on the largest error.
DEFAULT_TOLERANCE = 1e-3
#: Exit code: an as-run cell is outside the tolerance (or has no matching peak).
EXIT_OUTSIDE = 1
#: Exit code: an as-run cell that the workflow should compute has no (current) result.
EXIT_NOT_COMPUTED = 4

#: Transcription notes that flag a cell (a phrase of the note -> the flag).
FLAG_PHRASES: dict[str, str] = {
    "suspected typo": "typo",
    "inconsistent with": "inconsistent",
    "printed with two or more trailing zeros": "reduced_precision",
}
#: Flags whose cells never fail the diff: one of two printed copies, or the digits, are wrong.
EXEMPT_FLAGS = ("typo", "inconsistent")
#: Statuses of a comparison that hold a computed value.
COMPUTED = ("ok", "outside")
#: As-run statuses that mean the workflow has not (correctly) computed a cell it should have.
NOT_COMPUTED = ("missing", "stale", "incomplete", "no_run_config")


@dataclass(frozen=True)
class Comparison:
    """One computed value of a published cell, for one spec (``as_run`` or ``as_printed``).

    ``value`` is in the cell's unit (inch for statistics and peaks); ``rel_error`` is
    dimensionless (``None`` for a published 0); ``frequency_hz`` is the matched peak's
    frequency in Hz (peak cells); ``file`` the result file, relative to the results directory.
    """

    status: str
    value: float | None = None
    rel_error: float | None = None
    abs_error: float | None = None
    reason: str = ""
    file: str | None = None
    frequency_hz: float | None = None


@dataclass(frozen=True)
class CellDiff:
    """A published cell, the run of its block, its flag (:data:`FLAG_PHRASES`, or ``None``) and both comparisons."""

    cell: PublishedCell
    run: str | None
    flag: str | None
    as_run: Comparison
    as_printed: Comparison

    def comparison(self, kind: str) -> Comparison:
        """The comparison of ``kind`` (``as_run`` or ``as_printed``)."""
        return self.as_run if kind == "as_run" else self.as_printed

    @property
    def counted(self) -> bool:
        """True if the cell enters the means and maxima (not flagged, not a published 0)."""
        return self.flag is None and self.cell.value != 0


def cell_flag(cell: PublishedCell) -> str | None:
    """The flag of a published cell from its transcription note (:data:`FLAG_PHRASES`), or ``None``."""
    for phrase, flag in FLAG_PHRASES.items():
        if phrase in cell.note:
            return flag
    return None


def printed_unit(cell: PublishedCell, flag: str | None) -> float:
    """One unit of the cell's last significant printed digit (trailing zeros dropped if flagged)."""
    text = cell.value_text
    if flag == "reduced_precision" and "." in text:
        text = text.rstrip("0").rstrip(".")
    return 10.0 ** -printed_decimals(text)


def _lookup(results: ResultSet, run: str, kind: str, cell: PublishedCell) -> Comparison:
    """The computed value of ``cell`` for ``run``'s ``kind`` spec (no error computed yet)."""
    case = results.published_run(run, cell.rpm, kind)
    if case.status in ("missing", "stale"):
        return Comparison(case.status, reason=case.reason, file=case.file)
    if case.file is None:  # not planned: unreproducible, pending, not selected, not run, no run config
        return Comparison(case.status, reason=case.reason)
    if not case.ok:
        return Comparison("incomplete", reason=f"{case.file}: run status {case.status}", file=case.file)
    if cell.statistic in ("sum", "max"):
        return Comparison("ok", case.statistics[f"{cell.statistic}_{cell.point}"], file=case.file)
    peaks = results.peaks(case, cell.point)
    bin_hz = frequency_resolution_hz()
    nearest = min(peaks, key=lambda p: abs(p[0] - cell.frequency_hz), default=None)
    if nearest is not None and abs(nearest[0] - cell.frequency_hz) <= bin_hz:
        return Comparison("ok", nearest[1], file=case.file, frequency_hz=nearest[0])
    found = "no band peak" if nearest is None else f"nearest peak {nearest[0]:.2f} Hz, {nearest[1]:.6f}"
    return Comparison("no_peak", reason=f"no computed band peak within one bin ({bin_hz:.4f} Hz) of "
                                        f"{cell.frequency_hz:g} Hz ({found})", file=case.file)


def _compare(plan: RunPlan, results: ResultSet, cell: PublishedCell, kind: str, flag: str | None,
             tolerance: float) -> Comparison:
    """One comparison of ``cell`` (see the module docstring for the statuses)."""
    if cell.value is None:
        return Comparison("blank", reason="blank in the thesis")
    table = plan.tables.get(cell.table)
    run = table.run_for(cell.design, cell.point) if table else None
    if run is None:
        return Comparison("no_run_config", reason=f"{display_path(plan.source)} names no run for table {cell.table}, "
                                                  f"block {cell.design}")
    found = _lookup(results, run, kind, cell)
    if found.status == "unreproducible":
        evidence = results.divergence(plan.fidelity, cell.design, cell.rpm)
        if evidence:
            return Comparison("unreproducible", reason=f"{found.reason}; this project's run: {evidence}")
    scale = None  # what the relative tolerance is relative to (the published value by default)
    if cell.statistic == "peak_increase" and found.status == "ok":
        base = _lookup(results, table.run_for(table.increase_over, cell.point), kind, cell)
        if base.status != "ok":
            return Comparison(base.status, reason=f"baseline {table.increase_over}: {base.reason}", file=base.file)
        scale = abs(found.value) + abs(base.value)
        found = Comparison("ok", found.value - base.value, file=found.file, frequency_hz=found.frequency_hz)
    if found.status != "ok":
        return found
    abs_error = abs(found.value - cell.value)
    rel_error = abs_error / abs(cell.value) if cell.value != 0 else None
    if flag == "reduced_precision" or cell.value == 0:
        good = abs_error < printed_unit(cell, flag) or (rel_error is not None and rel_error <= tolerance)
    else:
        good = abs_error <= tolerance * (abs(cell.value) if scale is None else scale)
    good = good or abs_error <= 0.5 * printed_unit(cell, None)  # within the printed digits
    return Comparison("ok" if good else "outside", found.value, rel_error, abs_error, file=found.file,
                      frequency_hz=found.frequency_hz)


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

    # ---------------------------------------------------------------------------- formats

    def to_json(self) -> str:
        """The diff as JSON: settings, exit code, summary and every cell (NaN/inf as null)."""
        def clean(value):
            if isinstance(value, float) and not math.isfinite(value):
                return None
            if isinstance(value, dict):
                return {k: clean(v) for k, v in value.items()}
            if isinstance(value, list):
                return [clean(v) for v in value]
            return value

        document = {"fidelity": self.fidelity, "tolerance": self.tolerance, "results_dir": self.results_dir,
                    "runs_file": self.runs_file, "exit_code": self.exit_code, "summary": self.summary(),
                    "cells": [_cell_record(d) for d in self.cells]}
        return json.dumps(clean(document), indent=1) + "\n"

    def to_csv(self) -> str:
        """The diff as CSV, one row per published cell with both comparisons."""
        records = [_flat_record(d) for d in self.cells]
        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, fieldnames=list(_flat_record_fields()), lineterminator="\n")
        writer.writeheader()
        writer.writerows(records)
        return buffer.getvalue()

    def to_markdown(self) -> str:
        """The diff as a Markdown report: summary, exceptions, then every cell per table."""
        out = [f"# Computed vs published tables ({self.fidelity} fidelity)", "",
               f"Results `{display_path(self.results_dir)}`; run configurations "
               f"`{display_path(self.runs_file, self.results_dir)}`; tolerance "
               f"{percent(self.tolerance)} relative. *As run*: the run that reproduces the table "
               f"(reproduction audit); *as printed*: the Appendix A listing's own configuration. "
               f"Means and maxima leave out flagged cells (suspected typos, copies inconsistent with "
               f"another table, reduced-precision prints) and published zeros; typos and inconsistent "
               f"copies never fail the diff.", "", f"**{self._verdict()}**", "", "## Per table and block", "",
               "| table | block | run | cells | as run: n | mean | max | outside | as printed: n | mean | max "
               "| flagged | unreproducible | not computed |",
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for row in self.summary():
            out.append(f"| {row['table']} | {'**all**' if row['block'] == 'all' else row['block']} | {row['run']} "
                       f"| {row['cells']} | {row['as_run_n']} | {percent(row['as_run_mean'])} "
                       f"| {percent(row['as_run_max'])} | {row['as_run_outside']} | {row['as_printed_n']} "
                       f"| {percent(row['as_printed_mean'])} | {percent(row['as_printed_max'])} "
                       f"| {row['flagged']} | {row['unreproducible']} | {row['not_computed']} |")
        out += self._configurations()
        out += self._cell_section("Cells outside the tolerance (as run)", self.failures)
        out += self._cell_section("Flagged cells (not in the means)", [d for d in self.cells if d.flag])
        out += self._grouped_section("Not reproducible (as run)", ("unreproducible",))
        out += self._grouped_section("Not computed (as run)", ("pending", "not_selected", "not_run", *NOT_COMPUTED))
        out += ["", "## Every cell"]
        for table in sorted({d.cell.table for d in self.cells}):
            out += self._cell_section(f"Table {table}", [d for d in self.cells if d.cell.table == table], level=3)
        return "\n".join(out) + "\n"

    def _configurations(self) -> list[str]:
        out = ["", "## Run configurations", "", "Design and `--set` overrides by speed (rev/min); "
               f"from `{display_path(self.runs_file, self.results_dir)}`.", "",
               "| table | block | run | as run | as printed |", "|---|---|---|---|---|"]
        for number, table in sorted(self.plan.tables.items()):
            if number not in {d.cell.table for d in self.cells}:
                continue
            for heading, runs in table.blocks.items():
                for run in dict.fromkeys(runs.values()):
                    points = ", ".join(str(p) for p, r in runs.items() if r == run)
                    label = run if len(set(runs.values())) == 1 else f"{run} (point {points})"
                    out.append(f"| {number} | {heading} | {label} | {_escape(self.plan.describe(run, 'as_run'))} "
                               f"| {_escape(self.plan.describe(run, 'as_printed'))} |")
            if table.note:
                out.append(f"| {number} | | | *{_escape(table.note)}* | |")
        return out

    def _verdict(self) -> str:
        if self.failures:
            return f"{len(self.failures)} as-run cell(s) outside the tolerance (exit code {EXIT_OUTSIDE})."
        if self.not_computed:
            return (f"{len(self.not_computed)} as-run cell(s) have no current result; run snakemake "
                    f"(exit code {EXIT_NOT_COMPUTED}).")
        return "Every computed as-run cell is within the tolerance (exit code 0)."

    @staticmethod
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

    def _grouped_section(self, title: str, statuses: tuple[str, ...]) -> list[str]:
        groups: dict[tuple, list[int]] = defaultdict(list)
        for d in self.cells:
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
    """A relative error as ``0.00164 %`` (three significant digits; empty for None or NaN)."""
    return "" if value is None or not math.isfinite(value) else f"{100 * value:.3g} %"


def _number(value: float | None) -> str:
    return "" if value is None or not math.isfinite(value) else f"{value:.6f}"


def _escape(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _cell_record(d: CellDiff) -> dict:
    return {"cell": asdict(d.cell), "run": d.run, "flag": d.flag, "as_run": asdict(d.as_run),
            "as_printed": asdict(d.as_printed)}


def _flat_record_fields():
    yield from ("table", "design", "rpm", "point", "statistic", "frequency_hz", "published", "flag", "run")
    for kind in KINDS:
        yield from (f"{kind}_{k}" for k in ("status", "value", "rel_error", "abs_error", "frequency_hz",
                                             "file", "reason"))
    yield "note"


def _flat_record(d: CellDiff) -> dict:
    c = d.cell
    record = {"table": c.table, "design": c.design, "rpm": c.rpm, "point": c.point, "statistic": c.statistic,
              "frequency_hz": c.frequency_hz, "published": c.value_text, "flag": d.flag or "", "run": d.run or "",
              "note": c.note}
    for kind in KINDS:
        comparison = asdict(d.comparison(kind))
        record.update({f"{kind}_{k}": ("" if v is None else v) for k, v in comparison.items()})
    return record


# --------------------------------------------------------------------------------------------
# Entry points
# --------------------------------------------------------------------------------------------


def compute_diff(config: dict, results_dir: Path | str, runs_file: Path | str = RUNS_FILE,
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
    if not plan.skipped and not (results_dir / "tables" / plan.fidelity).is_dir():
        raise ConfigError(f"no computed tables in {results_dir / 'tables' / plan.fidelity}: run `snakemake -j2` "
                          f"first (or pass --results DIR)")
    selected = set(tables or STATISTICS_TABLES)
    try:
        published = [cell for cell in load_published() if cell.table in selected]
    except PublishedTableError as error:
        raise ConfigError(str(error)) from None
    return Diff(compare_cells(plan, results, published, tolerance), float(tolerance), plan, str(results_dir))


def compare_cells(plan: RunPlan, results: ResultSet, cells: list[PublishedCell],
                  tolerance: float = DEFAULT_TOLERANCE) -> list[CellDiff]:
    """Both comparisons of each published cell of ``cells`` (the diff of :func:`compute_diff`,
    for a caller that holds its own plan and results, e.g. the forensic search ranking many
    candidate plans over one :class:`ResultSet`). ``tolerance`` is relative (dimensionless)."""
    compared = []
    try:
        for cell in cells:
            flag = cell_flag(cell)
            table = plan.tables.get(cell.table)
            compared.append(CellDiff(cell, table.run_for(cell.design, cell.point) if table else None, flag,
                                     *(_compare(plan, results, cell, kind, flag, tolerance) for kind in KINDS)))
    except (PublishedTableError, StatisticsError) as error:
        raise ConfigError(str(error)) from None
    return compared


def read_diff(path: Path | str, plan: RunPlan) -> Diff:
    """The diff written by :func:`write_diff_reports` (``results/diff.json``), for the report,
    which reads the diff rather than computing it again. ``plan`` is the run plan it was
    computed with (rebuilt from the configuration; it holds no results)."""
    path = Path(path)
    try:
        document = json.loads(path.read_text())
        cells = [CellDiff(PublishedCell(**record["cell"]), record["run"], record["flag"],
                          Comparison(**record["as_run"]), Comparison(**record["as_printed"]))
                 for record in document["cells"]]
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise ConfigError(f"{path}: not a diff written by thesis-repro ({error}); run snakemake") from None
    return Diff(cells, float(document["tolerance"]), plan, str(document["results_dir"]))


def write_diff_reports(diff: Diff, markdown_path: Path | str, json_path: Path | str) -> None:
    """Write the diff as Markdown and JSON (atomically), e.g. ``results/diff.md`` and ``results/diff.json``."""

    write_text_atomic(diff.to_markdown(), markdown_path)
    write_text_atomic(diff.to_json(), json_path)










