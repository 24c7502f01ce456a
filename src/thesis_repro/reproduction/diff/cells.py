"""The comparison of each published cell with its computed value (the diff's computing part).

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

from dataclasses import dataclass

from thesis_repro.errors import ConfigError, PublishedTableError, StatisticsError
from thesis_repro.reproduction.published import PublishedCell, printed_decimals
from thesis_repro.reproduction.results import ResultSet
from thesis_repro.reproduction.run_plan.plan import KINDS, RunPlan
from thesis_repro.spectral import frequency_resolution_hz
from thesis_repro.storage.layout import display_path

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
