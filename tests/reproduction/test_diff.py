"""thesis_repro.reproduction.diff on small synthetic result sets (no simulation): statuses, flags,
per-table errors, output formats and the exit codes of ``thesis-repro diff``."""

from __future__ import annotations

import csv
import io
import json
import math
import textwrap
from collections import defaultdict

import pytest

from thesis_repro.cli.main import main
from thesis_repro.errors import ConfigError
from thesis_repro.reproduction.band_tables import STATISTIC_FIELDS, RunStatistics, write_design_table
from thesis_repro.reproduction.diff.cells import EXIT_NOT_COMPUTED, EXIT_OUTSIDE, cell_flag
from thesis_repro.reproduction.diff.compute import compute_diff
from thesis_repro.reproduction.diff.csv_table import diff_csv
from thesis_repro.reproduction.diff.json_document import diff_json
from thesis_repro.reproduction.diff.markdown import diff_markdown
from thesis_repro.reproduction.published import load_published
from thesis_repro.reproduction.run_plan.plan import KINDS
from thesis_repro.reproduction.run_plan.resolution import build_plan
from thesis_repro.spectral import frequency_resolution_hz

DF = frequency_resolution_hz()


class Synthetic:
    """Computed results that equal the published cells of some tables (as run), written as
    design tables; the as-printed files get 110 % of the published values."""

    def __init__(self, plan, tables):
        self.plan = plan
        self.values: dict[str, dict[str, float]] = defaultdict(dict)
        self.peaks: dict[str, list[tuple[int, float, float]]] = defaultdict(list)
        self.hashes: dict[str, str] = {}
        self.cells = [c for c in load_published() if c.table in tables and c.value is not None]
        for kind, factor in zip(KINDS, (1.0, 1.1), strict=True):  # as run first: it wins a shared file
            for cell in self.cells:
                resolution = self.resolution(cell, kind)
                if resolution is None:
                    continue
                self.hashes[resolution.path] = resolution.config_hash
                if cell.statistic in ("sum", "max"):
                    self.values[resolution.path].setdefault(f"{cell.statistic}_{cell.point}", cell.value * factor)
                elif cell.statistic == "peak":
                    frequency = round(cell.frequency_hz / DF) * DF
                    peaks = self.peaks[resolution.path]
                    if not any(p == cell.point and f == frequency for p, f, _ in peaks):
                        peaks.append((cell.point, frequency, cell.value * factor))
        self.present = set(self.hashes)

    def resolution(self, cell, kind):
        run = self.plan.tables[cell.table].run_for(cell.design, cell.point)
        resolution = self.plan.resolve(run, kind, cell.rpm)
        return resolution if resolution.status == "planned" else None

    def file(self, table, design, rpm, kind="as_run"):
        cell = next(c for c in self.cells if (c.table, c.design, c.rpm) == (table, design, rpm))
        return self.resolution(cell, kind).path

    def write(self, root):
        by_design = defaultdict(list)
        for path in self.present:
            _, fidelity, design, *_ = path.split("/")
            statistics = {k: self.values[path].get(k, math.nan) for k in STATISTIC_FIELDS}
            by_design[(fidelity, design)].append(RunStatistics(
                file=path, design=design, variant="plain", rpm=0.0, fidelity=fidelity, status="ok", t_skip=0.7,
                config_hash=self.hashes[path], statistics=statistics, peaks=tuple(self.peaks[path])))
        for (fidelity, design), cases in by_design.items():
            write_design_table(cases, root / "tables" / fidelity, design)
        return root


@pytest.fixture(scope="module")
def plan(project_config):
    return build_plan(project_config)


@pytest.fixture
def table3(plan):
    return Synthetic(plan, (3,))


def diff_of(project_config, root, **options):
    return compute_diff(project_config, root, **options)


def find(diff, table, design, rpm, point, statistic, frequency=None):
    return next(d for d in diff.cells if (d.cell.table, d.cell.design, d.cell.rpm, d.cell.point, d.cell.statistic)
                == (table, design, rpm, point, statistic)
                and (frequency is None or d.cell.frequency_hz == frequency))


# ---------------------------------------------------------------------------------------------
# Exit codes
# ---------------------------------------------------------------------------------------------


def test_results_equal_to_the_tables_pass(project_config, plan, table3, tmp_path):
    diff = diff_of(project_config, table3.write(tmp_path), tables=[3])
    assert diff.exit_code == 0
    summary = {row["block"]: row for row in diff.summary()}
    assert summary["all"]["as_run_max"] == 0.0
    assert summary["free_end"]["as_run_n"] == 36                 # 6000 RPM is blank
    assert summary["ideal_10"]["unreproducible"] == 16           # 1500-2500 and 3500 RPM
    assert summary["free_end"]["as_printed_mean"] == pytest.approx(0.1)


def test_a_cell_beyond_the_tolerance_fails(project_config, table3, tmp_path):
    file = table3.file(3, "free_end", 4000)
    table3.values[file]["sum_19"] *= 1.01
    diff = diff_of(project_config, table3.write(tmp_path), tables=[3])
    assert diff.exit_code == EXIT_OUTSIDE
    assert [(d.cell.design, d.cell.rpm, d.cell.point, d.cell.statistic) for d in diff.failures] == \
        [("free_end", 4000, 19, "sum")]
    assert diff.failures[0].as_run.rel_error == pytest.approx(0.01)
    assert "| free_end | 4000 | 19 | sum |" in diff_markdown(diff).split("## Flagged")[0]
    assert diff_of(project_config, tmp_path, tables=[3], tolerance=0.02).exit_code == 0


def test_a_small_error_within_the_tolerance_passes(project_config, table3, tmp_path):
    file = table3.file(3, "ideal_100", 5000)
    table3.values[file]["max_10"] *= 1 + 5e-4
    diff = diff_of(project_config, table3.write(tmp_path), tables=[3])
    assert diff.exit_code == 0
    assert find(diff, 3, "ideal_100", 5000, 10, "max").as_run.rel_error == pytest.approx(5e-4)


def test_a_typo_cell_is_reported_but_never_fails(project_config, table3, tmp_path):
    cell = find(diff_of(project_config, table3.write(tmp_path), tables=[3]), 3, "ideal_100", 4000, 10, "max")
    assert cell.flag == "typo"
    table3.values[table3.file(3, "ideal_100", 4000)]["max_10"] = 0.145159   # the audit's value
    diff = diff_of(project_config, table3.write(tmp_path), tables=[3])
    cell = find(diff, 3, "ideal_100", 4000, 10, "max")
    assert cell.as_run.status == "outside" and diff.exit_code == 0
    assert cell in [d for d in diff.cells if d.flag]
    assert "suspected typo" in diff_markdown(diff).split("## Flagged cells")[1].split("## Not reproducible")[0]
    summary = {row["block"]: row for row in diff.summary()}
    assert summary["ideal_100"]["as_run_max"] == 0.0 and summary["ideal_100"]["flagged"] == 1


def test_reduced_precision_cells_are_compared_to_their_printed_digits(project_config, table3, tmp_path):
    file = table3.file(3, "ideal_10", 3000)            # max 19th printed 0.075000
    table3.values[file]["max_19"] = 0.075697            # truncated to the printed digits: 0.075
    diff = diff_of(project_config, table3.write(tmp_path), tables=[3])
    cell = find(diff, 3, "ideal_10", 3000, 19, "max")
    assert cell.flag == "reduced_precision" and cell.as_run.status == "ok"
    assert cell.as_run.rel_error == pytest.approx(0.697 / 75, rel=1e-3)
    assert diff.exit_code == 0
    table3.values[file]["max_19"] = 0.0762              # more than one unit of the last digit
    diff = diff_of(project_config, table3.write(tmp_path), tables=[3])
    assert find(diff, 3, "ideal_10", 3000, 19, "max").as_run.status == "outside"
    assert diff.exit_code == EXIT_OUTSIDE


def test_a_missing_result_is_reported_as_missing(project_config, table3, tmp_path):
    file = table3.file(3, "free_end", 2000)
    table3.present.discard(file)
    diff = diff_of(project_config, table3.write(tmp_path), tables=[3])
    cell = find(diff, 3, "free_end", 2000, 10, "sum")
    assert cell.as_run.status == "missing" and "snakemake" in cell.as_run.reason
    assert diff.exit_code == EXIT_NOT_COMPUTED
    assert "missing" in diff_markdown(diff).split("## Not computed")[1]


def test_a_result_of_another_configuration_is_stale(project_config, table3, tmp_path):
    table3.hashes[table3.file(3, "ideal_1", 4500)] = "0" * 64
    diff = diff_of(project_config, table3.write(tmp_path), tables=[3])
    assert find(diff, 3, "ideal_1", 4500, 19, "max").as_run.status == "stale"
    assert diff.exit_code == EXIT_NOT_COMPUTED


def test_an_outside_cell_takes_precedence_over_a_missing_one(project_config, table3, tmp_path):
    table3.present.discard(table3.file(3, "free_end", 2000))
    table3.values[table3.file(3, "free_end", 3000)]["max_10"] *= 1.1
    assert diff_of(project_config, table3.write(tmp_path), tables=[3]).exit_code == EXIT_OUTSIDE


def test_unreproducible_and_blank_cells_are_reported_with_the_reason(project_config, table3, tmp_path):
    diff = diff_of(project_config, table3.write(tmp_path), tables=[3])
    low = find(diff, 3, "ideal_10", 1500, 19, "sum")
    assert low.as_run.status == "unreproducible" and "the forensic search" in low.as_run.reason
    assert low.as_printed.value is not None         # the listing's run exists, and is compared
    blank = find(diff, 3, "free_end", 6000, 10, "sum")
    assert blank.as_run.status == "blank"
    section = diff_markdown(diff).split("## Not reproducible (as run)")[1].split("##")[0]
    assert "| 3 | ideal_10 | 1500, 2000, 2500 | unreproducible |" in section


# ---------------------------------------------------------------------------------------------
# Peak tables
# ---------------------------------------------------------------------------------------------


def test_peaks_are_matched_within_one_bin(project_config, plan, tmp_path):
    synthetic = Synthetic(plan, (10,))
    diff = diff_of(project_config, synthetic.write(tmp_path), tables=[10])
    assert diff.exit_code == 0
    cell = find(diff, 10, "free_end", 4500, 19, "peak", 465.0)
    assert cell.as_run.status == "ok" and cell.as_run.frequency_hz == pytest.approx(381 * DF)
    file = synthetic.file(10, "free_end", 4500)
    synthetic.peaks[file] = [(p, f + 3 * DF if f == 381 * DF else f, a) for p, f, a in synthetic.peaks[file]]
    diff = diff_of(project_config, synthetic.write(tmp_path), tables=[10])
    moved = find(diff, 10, "free_end", 4500, 19, "peak", 465.0)
    assert moved.as_run.status == "no_peak" and "468.75 Hz" in moved.as_run.reason
    assert diff.exit_code == EXIT_OUTSIDE


@pytest.fixture
def increase_runs(project_config, tmp_path):
    """A runs file whose Table 10 has a roller_9 block (run by a stand-in design) over free_end."""
    runs = tmp_path / "runs.yaml"
    runs.write_text(textwrap.dedent("""
        fidelity: thesis
        runs:
          free_end:
            as_run: {design: free_end, set: [t_skip=0.9], rpm: {5500: {set: [t_skip=0.8]}}}
            as_printed: {design: free_end}
          stand_in:
            as_run: {design: ideal_10}
            as_printed: {design: ideal_10}
        tables:
          10: {blocks: {free_end: free_end, roller_9: stand_in}, increase_over: free_end}
        """))
    return runs, build_plan(project_config, runs)


def test_peak_increases_are_differences_to_the_baseline_block(project_config, tmp_path, increase_runs):
    runs, plan = increase_runs
    synthetic = Synthetic(plan, (10,))
    diff = compute_diff(project_config, synthetic.write(tmp_path), runs_file=runs, tables=[10], plan=plan)
    published = {(c.design, c.point, c.frequency_hz, c.statistic): c.value for c in synthetic.cells}
    increases = [d for d in diff.cells if d.cell.statistic == "peak_increase" and d.cell.value is not None]
    assert increases
    for d in increases:
        key = (d.cell.point, d.cell.frequency_hz)
        expected = published[("roller_9", *key, "peak")] - published[("free_end", *key, "peak")]
        assert d.as_run.value == pytest.approx(expected, abs=1e-12)
    zero = find(diff, 10, "roller_9", 4500, 10, "peak_increase", 393.0)
    assert zero.cell.value == 0 and zero.as_run.rel_error is None and zero.as_run.status == "ok"
    assert not zero.counted


def test_table_6_tenth_point_columns_are_swapped(plan):
    table = plan.tables[6]
    assert table.run_for("elastomer_1", 10) == "free_end" and table.run_for("free_end", 10) == "elastomer_1"
    assert table.run_for("free_end", 19) == "free_end"


def test_flags_come_from_the_transcription_notes():
    flags = {cell_flag(c) for c in load_published()}
    assert flags == {None, "typo", "inconsistent", "reduced_precision"}


# ---------------------------------------------------------------------------------------------
# Formats and the command line
# ---------------------------------------------------------------------------------------------


def test_formats_hold_every_cell(project_config, table3, tmp_path):
    diff = diff_of(project_config, table3.write(tmp_path), tables=[3])
    document = json.loads(diff_json(diff))
    assert document["exit_code"] == 0 and len(document["cells"]) == len(diff.cells) == 160
    rows = list(csv.DictReader(io.StringIO(diff_csv(diff))))
    assert len(rows) == 160 and {"as_run_rel_error", "as_printed_rel_error", "flag"} <= set(rows[0])
    markdown = diff_markdown(diff)
    assert "## Per table and block" in markdown and "### Table 3" in markdown


def test_cli_diff_exit_codes(project_config, table3, tmp_path, capsys):
    root = table3.write(tmp_path)
    assert main(["diff", "--results", str(root), "--table", "3", "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["exit_code"] == 0
    table3.values[table3.file(3, "ideal_1", 5000)]["sum_10"] *= 1.002
    table3.write(tmp_path)
    assert main(["diff", "--results", str(root), "--table", "3"]) == EXIT_OUTSIDE
    assert main(["diff", "--results", str(root), "--table", "3", "--tolerance", "0.01"]) == 0


@pytest.mark.parametrize("arguments, words", [
    (["--table", "12"], ["--table", "12", "allowed: 3, 4, 5, 6, 7, 8, 9, 10, 11"]),
    (["--table", "2"], ["Table 2 is model data"]),
    (["--results", "{tmp}/nothing"], ["no computed tables", "snakemake -j2"]),
])
def test_cli_diff_bad_arguments(tmp_path, capsys, arguments, words):
    assert main(["diff", *[a.format(tmp=tmp_path) for a in arguments]]) == 2
    error = capsys.readouterr().err
    for word in words:
        assert word in error


@pytest.mark.parametrize("value", ["-0.1", "abc", "nan"])
def test_cli_diff_rejects_a_bad_tolerance(value, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["diff", f"--tolerance={value}"])
    assert exit_.value.code == 2 and "--tolerance" in capsys.readouterr().err


def test_compute_diff_rejects_a_negative_tolerance(project_config, tmp_path):
    with pytest.raises(ConfigError, match="--tolerance"):
        compute_diff(project_config, tmp_path, tolerance=-1e-3)


def test_a_damaged_table_is_a_clear_error(project_config, table3, tmp_path, capsys):
    root = table3.write(tmp_path)
    (root / "tables" / "thesis" / "free_end.csv").write_text("file,sum\nx,1\n")
    assert main(["diff", "--results", str(root), "--table", "3"]) == 2
    assert "free_end.csv: not a thesis-repro table" in capsys.readouterr().err


# ---------------------------------------------------------------------------------------------
# Each acceptance rule from both sides: a cell just inside and one just outside
# ---------------------------------------------------------------------------------------------


def status_with(project_config, synthetic, root, cell_key, value, **options):
    """The as-run status of one sum/max cell when its computed value is ``value`` [in]."""
    table, design, rpm, point, statistic = cell_key
    synthetic.values[synthetic.file(table, design, rpm)][f"{statistic}_{point}"] = value
    diff = diff_of(project_config, synthetic.write(root), tables=[table], **options)
    return find(diff, *cell_key).as_run.status, diff


@pytest.mark.parametrize("factor, status", [(1 + 0.99e-3, "ok"), (1 - 0.99e-3, "ok"),
                                            (1 + 1.01e-3, "outside"), (1 - 1.01e-3, "outside")])
def test_relative_tolerance_from_both_sides(project_config, table3, tmp_path, factor, status):
    """free_end 4000 rev/min sum_19, printed 2.38084: |error| ≤ 1e-3 × 2.38084 (the printed-digit
    slack, 5e-6, is far smaller)."""
    key = (3, "free_end", 4000, 19, "sum")
    got, diff = status_with(project_config, table3, tmp_path, key, 2.38084 * factor)
    assert got == status
    assert diff.exit_code == (0 if status == "ok" else EXIT_OUTSIDE)


@pytest.mark.parametrize("tolerance", [0.01, 0.02])
def test_the_tolerance_option_moves_the_boundary(project_config, table3, tmp_path, tolerance):
    key = (3, "free_end", 4000, 19, "sum")
    assert status_with(project_config, table3, tmp_path, key, 2.38084 * (1 + 0.99 * tolerance),
                       tolerance=tolerance)[0] == "ok"
    assert status_with(project_config, table3, tmp_path, key, 2.38084 * (1 + 1.01 * tolerance),
                       tolerance=tolerance)[0] == "outside"


@pytest.mark.parametrize("offset, status", [(0.49e-5, "ok"), (-0.49e-5, "ok"), (0.51e-5, "outside"),
                                            (-0.51e-5, "outside")])
def test_half_a_printed_digit_from_both_sides(project_config, table3, tmp_path, offset, status):
    """Tolerance 0: only the printed-digit rule can accept; 2.38084 has a last digit of 1e-5."""
    key = (3, "free_end", 4000, 19, "sum")
    assert status_with(project_config, table3, tmp_path, key, 2.38084 + offset, tolerance=0.0)[0] == status


@pytest.mark.parametrize("offset, status", [(0.99e-3, "ok"), (-0.99e-3, "ok"), (1.01e-3, "outside"),
                                            (-1.01e-3, "outside")])
def test_reduced_precision_cell_from_both_sides(project_config, table3, tmp_path, offset, status):
    """ideal_10 3000 rev/min max_19 printed 0.075000 (trailing zeros: precision 1e-3): within one unit
    of 0.075 agrees although the relative error (1.3 %) is beyond the tolerance."""
    key = (3, "ideal_10", 3000, 19, "max")
    assert status_with(project_config, table3, tmp_path, key, 0.075 + offset)[0] == status


def set_peak(synthetic, table, design, rpm, point, frequency_hz, amplitude):
    """Replace the computed peak near ``frequency_hz`` of one design's file [Hz, in]."""
    file = synthetic.file(table, design, rpm)
    target = round(frequency_hz / DF) * DF
    synthetic.peaks[file] = [(p, f, amplitude if (p, f) == (point, target) else a)
                             for p, f, a in synthetic.peaks[file]]


@pytest.mark.parametrize("increase, status", [(0.99e-6, "ok"), (-0.99e-6, "ok"), (1.01e-6, "outside"),
                                              (-1.01e-6, "outside")])
def test_published_zero_from_both_sides(project_config, tmp_path, increase_runs, increase, status):
    """roller_9 4500 rev/min point 10 at 393 Hz: increase printed 0.000000 (and flagged typo, so it
    never fails the run): agrees within one unit of the last digit, 1e-6."""
    runs, plan = increase_runs
    synthetic = Synthetic(plan, (10,))
    set_peak(synthetic, 10, "roller_9", 4500, 10, 393.0, 0.013673 + increase)
    diff = compute_diff(project_config, synthetic.write(tmp_path), runs_file=runs, tables=[10], plan=plan)
    cell = find(diff, 10, "roller_9", 4500, 10, "peak_increase", 393.0)
    assert cell.cell.value == 0 and cell.as_run.status == status
    assert cell.as_run.value == pytest.approx(increase, abs=1e-12)


@pytest.mark.parametrize("fraction, status", [(0.99, "ok"), (1.01, "outside")])
def test_peak_increase_tolerance_is_relative_to_the_peaks(project_config, tmp_path, increase_runs, fraction,
                                                          status):
    """roller_9 4500 rev/min point 19 at 215 Hz: increase 0.003309 of peaks 0.052381 over 0.049072;
    the tolerance is 1e-3 × (|peak| + |baseline|) ≈ 1.0e-4, thirty times 1e-3 × the increase."""
    runs, plan = increase_runs
    synthetic = Synthetic(plan, (10,))
    peak, baseline = 0.052381, 0.049072
    error = fraction * 1e-3 * (peak + baseline)
    set_peak(synthetic, 10, "roller_9", 4500, 19, 215.0, peak + error)
    diff = compute_diff(project_config, synthetic.write(tmp_path), runs_file=runs, tables=[10], plan=plan)
    cell = find(diff, 10, "roller_9", 4500, 19, "peak_increase", 215.0)
    assert cell.flag is None and cell.as_run.status == status
    assert cell.as_run.abs_error == pytest.approx(error, rel=1e-6)


@pytest.mark.parametrize("factor, status", [(1 + 0.99e-3, "ok"), (1 + 1.01e-3, "outside"), (1.5, "outside")])
def test_flagged_typo_is_judged_but_never_fails(project_config, table3, tmp_path, factor, status):
    """ideal_100 4000 rev/min max_10 (printed 0.144159, suspected typo): the same rules give its
    status, and the run still passes; the same error in an unflagged cell fails it."""
    key = (3, "ideal_100", 4000, 10, "max")
    got, diff = status_with(project_config, table3, tmp_path, key, 0.144159 * factor)
    assert got == status and diff.exit_code == 0
    assert find(diff, *key).flag == "typo"
    control = (3, "ideal_100", 5000, 10, "max")
    published = find(diff, *control).cell.value
    got, diff = status_with(project_config, table3, tmp_path, control, published * factor)
    assert got == status and diff.exit_code == (0 if status == "ok" else EXIT_OUTSIDE)
