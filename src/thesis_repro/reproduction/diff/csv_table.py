"""The diff as CSV (``thesis-repro diff --format csv``): one row per published cell with both
comparisons."""

from __future__ import annotations

import csv
import io
from dataclasses import asdict

from thesis_repro.reproduction.diff.cells import CellDiff
from thesis_repro.reproduction.diff.compute import Diff
from thesis_repro.reproduction.run_plan.plan import KINDS


def diff_csv(diff: Diff) -> str:
    """The diff as CSV, one row per published cell with both comparisons."""
    records = [_flat_record(d) for d in diff.cells]
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(_flat_record_fields()), lineterminator="\n")
    writer.writeheader()
    writer.writerows(records)
    return buffer.getvalue()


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
