"""The numeric tables of Pope (1997) as published, transcribed to tidy CSV files.

Every numeric table of the thesis (Tables 2–11) lives in ``config/published/tableNN.csv`` at
the repository root, one printed cell per row, with the header::

    table,design,rpm,point,statistic,frequency_hz,value,note

* ``table`` – the thesis table number (2–11).
* ``design`` – the configuration whose number it is (``free_end``, ``ideal_1`` …
  ``roller_9``; ``model`` for Table 2).  For the difference/increase columns of Tables 6
  and 10 it is the design whose increase it is.
* ``rpm`` – engine speed (empty only in Table 2).
* ``point`` – mass point: 10 or 19, or 1–19 in Table 2 (empty for Table 2's total weight).
* ``statistic`` – ``sum``/``max`` (FFT amplitude sum/maximum in the 150–550 Hz band,
  Tables 3–5, 7–9, 11), ``peak``/``peak_increase`` (Tables 6 and 10, with
  ``frequency_hz``), ``mass``/``addition``/``weight``/``total_weight`` (Table 2).
* ``value`` – the number exactly as printed (the text is kept: its digits are the printed
  precision).  An empty value is a cell left blank in the thesis; such rows must carry the
  note ``blank in the thesis``.
* ``note`` – empty unless something is known about the cell (suspected typing errors,
  misprinted headings, inconsistencies between tables).  Notes flag; values are never
  corrected.

Only the standard library is used.  :func:`load_published` reads and validates every file;
any malformed row raises :class:`PublishedTableError` naming the file, the line and the field.
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass
from pathlib import Path

from thesis_repro.config.loader import DEFAULTS_DIR
from thesis_repro.errors import PublishedTableError

__all__ = [
    "BLANK_NOTE",
    "DESIGNS",
    "FIELDS",
    "PublishedCell",
    "PublishedTableError",
    "STATISTICS",
    "default_directory",
    "load_published",
    "load_published_table",
    "printed_decimals",
]

#: The exact CSV header every published-table file must have.
FIELDS: tuple[str, ...] = (
    "table", "design", "rpm", "point", "statistic", "frequency_hz", "value", "note",
)

#: Design identifiers allowed in the ``design`` column (``model`` is Table 2's).
DESIGNS: frozenset[str] = frozenset({
    "model", "free_end", "ideal_1", "ideal_10", "ideal_100",
    "flywheel_1", "flywheel_2", "flywheel_3", "elastomer_1", "elastomer_2",
    "roller_1", "roller_2", "roller_4", "roller_5", "roller_6", "roller_7", "roller_8", "roller_9",
})

#: Statistics allowed per table number.
STATISTICS: dict[int, frozenset[str]] = {
    2: frozenset({"mass", "addition", "weight", "total_weight"}),
    **{t: frozenset({"sum", "max"}) for t in (3, 4, 5, 7, 8, 9, 11)},
    6: frozenset({"peak", "peak_increase"}),
    10: frozenset({"peak", "peak_increase"}),
}

#: The note that must accompany a row whose printed cell is empty.
BLANK_NOTE = "blank in the thesis"

_NUMBER = re.compile(r"-?\d+(?:\.\d+)?")
_INTEGER = re.compile(r"\d+")
_FILE_NAME = re.compile(r"table(\d{2})\.csv")
_EXTRA = "\x00extra"  # DictReader key for cells beyond the header




@dataclass(frozen=True)
class PublishedCell:
    """One printed cell of a thesis table.

    ``value`` is the printed number as a float (``None`` for a blank cell) and
    ``value_text`` the printed digits exactly as they appear in the thesis.
    """

    table: int
    design: str
    rpm: int | None
    point: int | None
    statistic: str
    frequency_hz: float | None
    value: float | None
    value_text: str
    note: str

    @property
    def is_blank(self) -> bool:
        """True if the thesis leaves this cell empty."""
        return self.value is None

    @property
    def decimals(self) -> int | None:
        """Number of printed decimal places (``None`` for a blank cell)."""
        return printed_decimals(self.value_text) if self.value_text else None

    @property
    def key(self) -> tuple:
        """Identity of the cell within its table: (table, design, rpm, point, statistic, frequency)."""
        return (self.table, self.design, self.rpm, self.point, self.statistic, self.frequency_hz)


def printed_decimals(text: str) -> int:
    """Number of digits after the decimal point in a printed number (``"2.1563"`` → 4)."""
    text = text.strip()
    if not _NUMBER.fullmatch(text):
        raise ValueError(f"not a printed number: {text!r}")
    return len(text.split(".", 1)[1]) if "." in text else 0


def default_directory() -> Path:
    """The shipped published tables, ``thesis_repro/defaults/published`` (``config/published``
    in a checkout)."""
    return DEFAULTS_DIR / "published"


def _parse_row(path: Path, line: int, row: dict[str, str]) -> PublishedCell:
    def fail(field: str, problem: str) -> PublishedTableError:
        return PublishedTableError(path, line, field, problem)

    for field in FIELDS:
        if row.get(field) is None:
            raise fail(field, "missing (row has too few columns)")

    text = {k: row[k].strip() for k in FIELDS}

    if not _INTEGER.fullmatch(text["table"]):
        raise fail("table", f"not an integer table number: {text['table']!r}")
    table = int(text["table"])
    if table not in STATISTICS:
        raise fail("table", f"no published numeric table {table} (expected 2-11 except 1)")
    match = _FILE_NAME.fullmatch(path.name)
    if match and int(match.group(1)) != table:
        raise fail("table", f"table {table} in file for table {int(match.group(1))}")

    design = text["design"]
    if design not in DESIGNS:
        raise fail("design", f"unknown design {design!r}")
    if (table == 2) != (design == "model"):
        raise fail("design", f"design {design!r} not allowed in table {table}")

    statistic = text["statistic"]
    if statistic not in STATISTICS[table]:
        raise fail("statistic", f"unknown statistic {statistic!r} for table {table} "
                                f"(allowed: {', '.join(sorted(STATISTICS[table]))})")

    rpm: int | None = None
    if text["rpm"]:
        if not _INTEGER.fullmatch(text["rpm"]):
            raise fail("rpm", f"not an integer engine speed: {text['rpm']!r}")
        rpm = int(text["rpm"])
        if not 0 < rpm <= 10000:
            raise fail("rpm", f"engine speed out of range: {rpm}")
    elif table != 2:
        raise fail("rpm", "empty (required outside Table 2)")

    point: int | None = None
    if text["point"]:
        if not _INTEGER.fullmatch(text["point"]):
            raise fail("point", f"not an integer mass point: {text['point']!r}")
        point = int(text["point"])
        allowed = range(1, 20) if table == 2 else (10, 19)
        if point not in allowed:
            raise fail("point", f"mass point {point} out of range for table {table}")
        if statistic == "total_weight":
            raise fail("point", "total_weight has no mass point")
    elif statistic != "total_weight":
        raise fail("point", "empty (required except for Table 2's total_weight)")

    frequency: float | None = None
    if text["frequency_hz"]:
        if not _NUMBER.fullmatch(text["frequency_hz"]):
            raise fail("frequency_hz", f"not a number: {text['frequency_hz']!r}")
        frequency = float(text["frequency_hz"])
    if (frequency is not None) != (table in (6, 10)):
        raise fail("frequency_hz", "required in Tables 6 and 10 only")

    value: float | None = None
    if text["value"]:
        if not _NUMBER.fullmatch(text["value"]):
            raise fail("value", f"not a printed number: {text['value']!r}")
        value = float(text["value"])
        if not math.isfinite(value):
            raise fail("value", f"not finite: {text['value']!r}")
    elif not text["note"].startswith(BLANK_NOTE):
        raise fail("value", f"empty value without the note {BLANK_NOTE!r}")

    return PublishedCell(
        table=table, design=design, rpm=rpm, point=point, statistic=statistic,
        frequency_hz=frequency, value=value, value_text=text["value"], note=row["note"].strip(),
    )


def load_published_table(path: Path | str) -> list[PublishedCell]:
    """Read and validate one ``tableNN.csv`` file.

    Raises :class:`PublishedTableError` for a wrong header, a malformed row or a duplicated cell.
    """
    path = Path(path)
    cells: list[PublishedCell] = []
    seen: dict[tuple, int] = {}
    with path.open(newline="", encoding="utf-8") as fh:
        reader = csv.DictReader(fh, restkey=_EXTRA, strict=True)
        try:
            header = reader.fieldnames
        except csv.Error as exc:
            raise PublishedTableError(path, 1, "header", f"unreadable CSV: {exc}") from exc
        if header is None:
            raise PublishedTableError(path, 1, "header", "file is empty")
        for name in header:
            if name not in FIELDS:
                raise PublishedTableError(path, 1, name, "unknown column")
        for name in FIELDS:
            if name not in header:
                raise PublishedTableError(path, 1, name, "missing column")
        if tuple(header) != FIELDS:
            raise PublishedTableError(path, 1, "header",
                                      f"columns must be exactly {','.join(FIELDS)} in this order")
        while True:
            try:
                row = next(reader)
            except StopIteration:
                break
            except csv.Error as exc:
                raise PublishedTableError(path, reader.line_num, "row", f"unreadable CSV: {exc}") from exc
            line = reader.line_num
            if _EXTRA in row:
                n_cells = len(FIELDS) + len(row[_EXTRA])
                raise PublishedTableError(path, line, "row", f"{n_cells} columns, expected {len(FIELDS)}")
            cell = _parse_row(path, line, row)
            if cell.key in seen:
                raise PublishedTableError(path, line, "design",
                                          f"duplicate cell {cell.key} (first on line {seen[cell.key]})")
            seen[cell.key] = line
            cells.append(cell)
    return cells


def load_published(directory: Path | str | None = None) -> list[PublishedCell]:
    """Read and validate every ``table*.csv`` in *directory* (default :func:`default_directory`).

    Returns the cells in file order (files sorted by name).  Raises :class:`FileNotFoundError`
    if the directory holds no table files and :class:`PublishedTableError` for any bad row.
    """
    directory = default_directory() if directory is None else Path(directory)
    paths = sorted(directory.glob("table*.csv"))
    if not paths:
        raise FileNotFoundError(f"no table*.csv files in {directory}")
    cells: list[PublishedCell] = []
    for path in paths:
        cells.extend(load_published_table(path))
    return cells
