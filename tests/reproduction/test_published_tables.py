"""Self-consistency of the transcribed thesis tables (config/published/*.csv) and of their loader.

The transcription is checked against itself: every printed copy of a block must agree with
every other copy to the printed precision of the coarser copy, Table 2's weights must add up,
the peak increases of Tables 6 and 10 must be the printed differences, and each peak table
must be consistent with the statistics tables.  Known inconsistencies of the thesis are
allowed only where the row carries a note saying so.
"""

from __future__ import annotations

import collections
import math
import os
import re
from pathlib import Path

import pytest

from helpers import REPO_ROOT
from thesis_repro.errors import PublishedTableError
from thesis_repro.reproduction.published import (
    BLANK_NOTE,
    FIELDS,
    PublishedCell,
    default_directory,
    load_published,
    load_published_table,
    printed_decimals,
)

SPEEDS = tuple(range(1500, 6001, 500))
STAT_COLUMNS = ((10, "sum"), (10, "max"), (19, "sum"), (19, "max"))
STAT_TABLES = (3, 4, 5, 7, 8, 9, 11)

#: Designs printed in each statistics table, in print order.
DESIGNS_BY_TABLE = {
    3: ["free_end", "ideal_10", "ideal_1", "ideal_100"],
    4: ["free_end", "flywheel_2", "flywheel_1", "flywheel_3"],
    5: ["free_end", "elastomer_1", "elastomer_2"],
    7: ["free_end", "roller_1", "roller_2"],
    8: ["free_end", "roller_5", "roller_4", "roller_6"],
    9: ["free_end", "roller_7", "roller_8", "roller_9"],
    11: ["free_end", "ideal_100", "flywheel_2", "elastomer_2", "roller_9"],
}

EXPECTED_ROWS = {2: 58, 3: 160, 4: 160, 5: 120, 6: 60, 7: 120, 8: 160, 9: 160, 10: 66, 11: 200}

#: Suspected typing errors of the thesis (docs/reproduction-notes.md#typing-errors-and-misprinted-headings):
#: (design, rpm, point, statistic) -> (printed value, value of the audit reproduction).
SUSPECTED_TYPOS = {
    ("ideal_100", 4000, 10, "max"): ("0.144159", "0.145159"),
    ("flywheel_1", 3500, 10, "max"): ("0.137430", "0.139744"),
    ("roller_4", 5500, 19, "max"): ("0.285289", "0.283377"),
}

THESIS_TEXT = Path(os.environ.get("THESIS_TEXT", "/work/shared/thesis/pope-1997-thesis.txt"))

INCONSISTENT = "inconsistent with"


# --------------------------------------------------------------------------- helpers

@pytest.fixture(scope="module")
def cells() -> list[PublishedCell]:
    return load_published()


def _tolerance(a: PublishedCell, b: PublishedCell) -> float:
    """Half a unit in the last printed place of the coarser copy (plus float slack)."""
    return 0.5 * 10.0 ** (-min(a.decimals, b.decimals)) + 1e-12


def _block(cells, table, design) -> dict[tuple[int, int, str], PublishedCell]:
    out = {}
    for c in cells:
        if c.table == table and c.design == design:
            out[(c.rpm, c.point, c.statistic)] = c
    return out


def _assert_copies_agree(copy: dict, reference: dict, label: str) -> None:
    assert copy.keys() == reference.keys(), f"{label}: different cells printed"
    bad = []
    for key, a in copy.items():
        b = reference[key]
        if a.is_blank or b.is_blank:
            if a.is_blank != b.is_blank:
                bad.append(f"{key}: blank in one copy only ({a.value_text!r} vs {b.value_text!r})")
            continue
        if abs(a.value - b.value) > _tolerance(a, b):
            bad.append(f"{key}: {a.value_text} vs {b.value_text}")
    assert not bad, f"{label}: copies disagree beyond printed precision: {bad}"


def _write(tmp_path: Path, rows: list[str], name: str = "table03.csv") -> Path:
    path = tmp_path / name
    path.write_text("\n".join(rows) + "\n", encoding="utf-8")
    return path


GOOD_HEADER = ",".join(FIELDS)
GOOD_ROW = "3,free_end,1500,10,sum,,1.27782,"


# --------------------------------------------------------------------------- files and structure

def test_default_directory_is_the_shipped_config():
    """The published tables ship inside the package; a checkout shows them as config/published."""
    directory = default_directory()
    assert directory.parts[-3:] == ("thesis_repro", "defaults", "published")
    assert directory.resolve() == (REPO_ROOT / "config" / "published").resolve()
    assert sorted(p.name for p in directory.glob("table*.csv")) == [
        f"table{t:02d}.csv" for t in range(2, 12)
    ]


def test_every_file_has_the_exact_header():
    for path in sorted(default_directory().glob("table*.csv")):
        first = path.read_text(encoding="utf-8").splitlines()[0]
        assert first == GOOD_HEADER, path.name


def test_row_counts(cells):
    counts = collections.Counter(c.table for c in cells)
    assert dict(counts) == EXPECTED_ROWS


def test_values_are_printed_text(cells):
    for c in cells:
        if c.is_blank:
            assert c.value_text == "" and c.note.startswith(BLANK_NOTE)
        else:
            assert re.fullmatch(r"-?\d+\.\d+", c.value_text), c
            assert c.value == float(c.value_text)


@pytest.mark.parametrize("table", STAT_TABLES)
def test_statistics_blocks_are_complete(cells, table):
    """Every design block: 10 speeds x 4 statistics (blank cells included), nothing else."""
    designs = [c.design for c in cells if c.table == table]
    assert list(dict.fromkeys(designs)) == DESIGNS_BY_TABLE[table]
    expected = {(rpm, p, s) for rpm in SPEEDS for p, s in STAT_COLUMNS}
    for design in DESIGNS_BY_TABLE[table]:
        block = [c for c in cells if c.table == table and c.design == design]
        assert len(block) == 40, (table, design, len(block))
        assert {(c.rpm, c.point, c.statistic) for c in block} == expected, (table, design)


def test_blank_cells_are_whole_6000_rpm_rows(cells):
    """Blanks in the statistics tables are the missing 6000 RPM runs, all four cells at once."""
    blanks = collections.defaultdict(set)
    for c in cells:
        if c.table in STAT_TABLES and c.is_blank:
            blanks[(c.table, c.design, c.rpm)].add((c.point, c.statistic))
    assert all(rpm == 6000 for (_, _, rpm) in blanks)
    assert all(v == set(STAT_COLUMNS) for v in blanks.values())
    blank_designs = {(t, d) for (t, d, _) in blanks}
    assert blank_designs == (
        {(t, "free_end") for t in STAT_TABLES}
        | {(9, "roller_7"), (9, "roller_8"), (9, "roller_9"), (11, "roller_9")}
    )


# --------------------------------------------------------------------------- repeated blocks

@pytest.mark.parametrize("table", [3, 4, 5, 7, 8, 9])
def test_free_end_copies_agree_with_table_11(cells, table):
    _assert_copies_agree(_block(cells, table, "free_end"), _block(cells, 11, "free_end"),
                         f"free end, Table {table} vs Table 11")


@pytest.mark.parametrize("table", [4, 5, 7, 8, 9])
def test_free_end_copies_agree_with_each_other(cells, table):
    _assert_copies_agree(_block(cells, table, "free_end"), _block(cells, 3, "free_end"),
                         f"free end, Table {table} vs Table 3")


@pytest.mark.parametrize("design, table", [
    ("ideal_100", 3), ("flywheel_2", 4), ("elastomer_2", 5), ("roller_9", 9),
])
def test_table_11_repeats_agree(cells, design, table):
    _assert_copies_agree(_block(cells, 11, design), _block(cells, table, design),
                         f"{design}, Table 11 vs Table {table}")


def test_tolerance_rejects_a_digit_change(cells):
    """The copy comparison is not vacuous: a changed last digit in the coarse copy is caught."""
    reference = _block(cells, 11, "free_end")
    copy = dict(_block(cells, 3, "free_end"))
    key = (3500, 10, "sum")
    original = copy[key]
    assert original.value_text == "2.1563"
    copy[key] = PublishedCell(**{**original.__dict__, "value": 2.1564, "value_text": "2.1564"})
    with pytest.raises(AssertionError):
        _assert_copies_agree(copy, reference, "perturbed")


# --------------------------------------------------------------------------- Table 2

def test_table_2_structure(cells):
    t2 = [c for c in cells if c.table == 2]
    by_stat = collections.defaultdict(dict)
    for c in t2:
        by_stat[c.statistic][c.point] = c
    for stat in ("mass", "addition", "weight"):
        assert sorted(by_stat[stat]) == list(range(1, 20)), stat
    assert list(by_stat["total_weight"]) == [None]
    with_addition = sorted(p for p, c in by_stat["addition"].items() if not c.is_blank)
    assert with_addition == [4, 8, 12, 16]  # the piston points


def test_table_2_weights_sum_to_printed_total(cells):
    weights = [c.value for c in cells if c.table == 2 and c.statistic == "weight"]
    (total,) = [c for c in cells if c.table == 2 and c.statistic == "total_weight"]
    assert total.value_text == "35.1553"
    assert math.fsum(weights) == pytest.approx(total.value, abs=1e-3)


def test_table_2_weight_is_mass_times_386(cells):
    t2 = {(c.point, c.statistic): c for c in cells if c.table == 2}
    bad = []
    for point in range(1, 20):
        mass, addition, weight = (t2[(point, s)] for s in ("mass", "addition", "weight"))
        predicted = 386.0 * (mass.value + (addition.value or 0.0))
        tol = 0.5 * 10.0 ** (-weight.decimals) + 1e-12
        if abs(predicted - weight.value) > tol and INCONSISTENT not in weight.note:
            bad.append(f"point {point}: 386*(m+a) = {predicted:.6f}, printed {weight.value_text}")
    assert not bad, bad


# --------------------------------------------------------------------------- Tables 6 and 10

def _peak_triples(cells, table):
    """(point, frequency) -> {(design, statistic): cell} for a peak table."""
    out = collections.defaultdict(dict)
    for c in cells:
        if c.table == table:
            out[(c.point, c.frequency_hz)][(c.design, c.statistic)] = c
    return out


@pytest.mark.parametrize("table, design", [(6, "elastomer_1"), (10, "roller_9")])
def test_peak_increase_is_difference_of_peak_columns(cells, table, design):
    triples = _peak_triples(cells, table)
    assert triples
    checked = 0
    for key, row in triples.items():
        assert set(row) == {("free_end", "peak"), (design, "peak"), (design, "peak_increase")}, key
        base, other, inc = row[("free_end", "peak")], row[(design, "peak")], row[(design, "peak_increase")]
        assert all(c.rpm == 4500 for c in (base, other, inc))
        if inc.is_blank or base.is_blank or other.is_blank:
            assert inc.is_blank and base.is_blank and other.is_blank, key
            continue
        assert abs((other.value - base.value) - inc.value) <= 1.5e-6, (key, base, other, inc)
        checked += 1
    assert checked >= 20


def test_table_10_blank_is_tenth_point_430_hz(cells):
    blanks = [(c.point, c.frequency_hz) for c in cells if c.table == 10 and c.is_blank]
    assert blanks == [(10, 430.0)] * 3


def _column_max(cells, table, point, design):
    col = [c for c in cells if c.table == table and c.point == point and c.design == design
           and c.statistic == "peak" and not c.is_blank]
    return max(col, key=lambda c: c.value)


def _max_statistic(cells, design, point, table):
    (cell,) = [c for c in cells if c.table == table and c.design == design and c.rpm == 4500
               and c.point == point and c.statistic == "max"]
    return cell


# (peak table, point, column as labelled in the CSV) -> (design whose peaks the column
# holds, statistics table that prints that design's 4500 RPM maximum)
PEAK_COLUMNS = {
    (10, 10, "free_end"): ("free_end", 11),
    (10, 10, "roller_9"): ("roller_9", 11),
    (10, 19, "free_end"): ("free_end", 11),
    (10, 19, "roller_9"): ("roller_9", 11),
    # Table 6, tenth point: the two columns are swapped (see the notes on those rows)
    (6, 10, "free_end"): ("elastomer_1", 5),
    (6, 10, "elastomer_1"): ("free_end", 11),
    (6, 19, "free_end"): ("free_end", 11),
    (6, 19, "elastomer_1"): ("elastomer_1", 5),
}


@pytest.mark.parametrize("column", sorted(PEAK_COLUMNS))
def test_largest_peak_is_the_band_maximum(cells, column):
    """The largest listed peak of a column is the 4500 RPM FFT maximum of Tables 5/11."""
    table, point, label = column
    holds, stat_table = PEAK_COLUMNS[column]
    peak = _column_max(cells, table, point, label)
    reference = _max_statistic(cells, holds, point, stat_table)
    if holds != label:
        assert "holds the free-end peaks" in peak.note or "appears to hold" in peak.note, peak
    if INCONSISTENT in peak.note:
        assert abs(peak.value - reference.value) > _tolerance(peak, reference), (
            "row noted as inconsistent but agrees", peak, reference)
        return
    assert abs(peak.value - reference.value) <= _tolerance(peak, reference), (peak, reference)


def test_free_end_peaks_of_tables_6_and_10_agree(cells):
    """The free-end peaks printed in both Table 6 and Table 10 agree to one unit in the 6th
    decimal, except on rows noted as inconsistent."""
    columns = {10: "elastomer_1", 19: "free_end"}  # where Table 6 prints the free-end peaks
    t10 = [c for c in cells if c.table == 10 and c.design == "free_end" and c.statistic == "peak"
           and not c.is_blank]
    pairs, bad = 0, []
    for a in cells:
        if not (a.table == 6 and a.statistic == "peak" and a.design == columns[a.point]):
            continue
        near = [b for b in t10 if b.point == a.point and abs(b.frequency_hz - a.frequency_hz) <= 1.5]
        assert len(near) == 1, (a, near)
        b = near[0]
        pairs += 1
        noted = INCONSISTENT in a.note and INCONSISTENT in b.note
        agree = abs(a.value - b.value) <= 1e-6 + 1e-12
        if agree == noted:
            bad.append(f"point {a.point} {a.frequency_hz} Hz: {a.value_text} vs {b.value_text}, noted={noted}")
    assert pairs == 20
    assert not bad, bad


# --------------------------------------------------------------------------- notes

#: Suspected typos this project's bit-exact reproduction found beyond the audit's:
#: (table, design, rpm, point, statistic) -> (printed value, value the reproduction gives).
PROJECT_TYPOS = {
    (4, "flywheel_1", 1500, 19, "sum"): ("1.693596", "1.689023"),
    (7, "roller_1", 3000, 10, "sum"): ("2.13182", "2.137151"),
    (8, "roller_4", 3500, 19, "max"): ("0.085398", "0.085726"),
    (10, "roller_9", 4500, 10, "peak"): ("0.013673", "0.014668"),
    (10, "roller_9", 4500, 10, "peak_increase"): ("0.000000", "0.000994"),
    (6, "free_end", 4500, 19, "peak"): ("0.007781", "0.007782"),
}


def test_suspected_typos_are_flagged_everywhere_and_only_there(cells):
    flagged = {(c.table, c.design, c.rpm, c.point, c.statistic) for c in cells if "suspected typo" in c.note}
    ours = {(c.table, c.design, c.rpm, c.point, c.statistic): c for c in cells if "this project's" in c.note}
    assert set(ours) == set(PROJECT_TYPOS)
    for key, (printed, reproduced) in PROJECT_TYPOS.items():
        assert ours[key].value_text == printed and f"reproduction gives {reproduced}" in ours[key].note
    flagged -= set(ours)
    expected = set()
    for c in cells:
        key = (c.design, c.rpm, c.point, c.statistic)
        if key in SUSPECTED_TYPOS and c.table in STAT_TABLES:
            printed, audit = SUSPECTED_TYPOS[key]
            assert c.value_text == printed, c
            assert f"audit reproduction gives {audit}" in c.note, c
            expected.add((c.table,) + key)
    assert {k[0] for k in expected} == {3, 4, 8, 11}
    assert flagged == expected


def test_table_9_second_roller_7_block_is_design_8(cells):
    r8 = [c for c in cells if c.design == "roller_8"]
    assert len(r8) == 40 and all(c.table == 9 for c in r8)
    assert all('printed heading "Roller Design 7"' in c.note for c in r8)
    r7 = _block(cells, 9, "roller_7")
    assert r7[(1500, 10, "sum")].value_text == "1.222943"
    assert _block(cells, 9, "roller_8")[(1500, 10, "sum")].value_text == "1.222934"


def test_table_6_notes(cells):
    t6 = [c for c in cells if c.table == 6]
    assert all('"FFT Sum"' in c.note for c in t6)
    swapped = [c for c in t6 if c.point == 10 and c.design == "elastomer_1" and c.statistic == "peak"]
    assert len(swapped) == 10 and all("holds the free-end peaks" in c.note for c in swapped)


# --------------------------------------------------------------------------- against the OCR text

def _printed_numbers(text_lines: list[str], table: int) -> collections.Counter:
    """Numbers in the data rows of one printed table (between its caption and the previous one)."""
    captions = {int(m.group(1)): i for i, line in enumerate(text_lines)
                if (m := re.match(r"Table (\d+)\. ", line))}
    start = max(i for t, i in captions.items() if t < table)
    found = collections.Counter()
    for line in text_lines[start + 1:captions[table]]:
        tokens = line.split()
        if table == 2 and len(tokens) >= 2 and tokens[0].isdigit():
            tokens = [tokens[0]] + tokens[2:]  # drop the "Type" word
        elif table == 2 and tokens[:1] == ["total"]:
            tokens = ["0"] + tokens[1:]
        if not tokens or not re.fullmatch(r"\d+(\.\d+)?", tokens[0]):
            continue
        if not all(re.fullmatch(r"-?\d+\.\d+", t) for t in tokens[1:]):
            continue  # prose
        found.update(tokens[1:])
    return found


@pytest.mark.skipif(not THESIS_TEXT.is_file(), reason="thesis OCR text not available")
@pytest.mark.parametrize("table", range(2, 12))
def test_values_match_the_thesis_text(cells, table):
    lines = THESIS_TEXT.read_text(encoding="utf-8").splitlines()
    printed = _printed_numbers(lines, table)
    ours = collections.Counter(c.value_text for c in cells if c.table == table and not c.is_blank)
    assert ours == printed


# --------------------------------------------------------------------------- loader errors

def test_loader_accepts_a_minimal_file(tmp_path):
    (cell,) = load_published_table(_write(tmp_path, [GOOD_HEADER, GOOD_ROW]))
    assert cell == PublishedCell(3, "free_end", 1500, 10, "sum", None, 1.27782, "1.27782", "")
    assert cell.decimals == 5
    assert printed_decimals("0.082240") == 6


def _error(path: Path) -> PublishedTableError:
    with pytest.raises(PublishedTableError) as info:
        load_published_table(path)
    assert isinstance(info.value, ValueError)
    return info.value


@pytest.mark.parametrize("bad_row, field", [
    ("3,free_end,1500,10,sum,,1.2x782,", "value"),
    ("3,free_end,1500,10,sum,,nan,", "value"),
    ("3,free_end,1500,10,sum,,,", "value"),  # blank without the blank note
    ("3,roller_3,1500,10,sum,,1.27782,", "design"),
    ("3,free_end,1500,10,mean,,1.27782,", "statistic"),
    ("3,free_end,1500.5,10,sum,,1.27782,", "rpm"),
    ("3,free_end,,10,sum,,1.27782,", "rpm"),
    ("3,free_end,1500,11,sum,,1.27782,", "point"),
    ("3,free_end,1500,10,sum,178.2,1.27782,", "frequency_hz"),
    ("4,free_end,1500,10,sum,,1.27782,", "table"),
])
def test_loader_error_names_file_line_and_field(tmp_path, bad_row, field):
    path = _write(tmp_path, [GOOD_HEADER, GOOD_ROW, GOOD_ROW.replace("1500", "2000"), bad_row])
    err = _error(path)
    message = str(err)
    assert str(path) in message
    assert "line 4" in message
    assert repr(field) in message
    assert (err.line, err.field) == (4, field)


def test_loader_error_for_missing_column(tmp_path):
    header = GOOD_HEADER.replace(",frequency_hz", "")
    path = _write(tmp_path, [header, "3,free_end,1500,10,sum,1.27782,"])
    err = _error(path)
    assert str(path) in str(err) and "line 1" in str(err) and "'frequency_hz'" in str(err)
    assert "missing column" in str(err)


def test_loader_error_for_unknown_column(tmp_path):
    path = _write(tmp_path, [GOOD_HEADER + ",units", GOOD_ROW + ",in"])
    err = _error(path)
    assert str(path) in str(err) and "line 1" in str(err) and "'units'" in str(err)


def test_loader_error_for_short_and_long_rows(tmp_path):
    err = _error(_write(tmp_path, [GOOD_HEADER, GOOD_ROW, "3,free_end,1500,10,sum"], "table03.csv"))
    assert (err.line, err.field) == (3, "frequency_hz")
    err = _error(_write(tmp_path, [GOOD_HEADER, GOOD_ROW + ",extra"], "table03.csv"))
    assert err.line == 2 and "columns" in str(err)


def test_loader_error_for_duplicate_cell(tmp_path):
    err = _error(_write(tmp_path, [GOOD_HEADER, GOOD_ROW, GOOD_ROW]))
    assert err.line == 3 and "duplicate" in str(err)


def test_load_published_reports_the_bad_file(tmp_path):
    _write(tmp_path, [GOOD_HEADER, GOOD_ROW], "table03.csv")
    _write(tmp_path, [GOOD_HEADER, "4,free_end,1500,19,max,,0.059.83,"], "table04.csv")
    with pytest.raises(PublishedTableError, match=r"table04\.csv: line 2: field 'value'"):
        load_published(tmp_path)
    with pytest.raises(FileNotFoundError):
        load_published(tmp_path / "empty")
