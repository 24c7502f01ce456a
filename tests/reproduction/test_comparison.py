"""Designs against a baseline (thesis_repro.reproduction.comparison, ``thesis-repro compare``), on
a results directory with known statistics: like with like, the change in words, the ranges."""

from __future__ import annotations

import json
import math

import pytest
import xarray as xr
import yaml

from thesis_repro.cli.main import EXIT_CONFIG, main
from thesis_repro.config.case import case_config
from thesis_repro.config.loader import load_config
from thesis_repro.reproduction.band_tables import STATISTIC_FIELDS, RunStatistics, write_design_table
from thesis_repro.reproduction.comparison import change_text, compare_runs, compare_sweeps
from thesis_repro.reproduction.results import ResultSet
from thesis_repro.reproduction.run_plan.resolution import build_plan
from thesis_repro.storage.layout import run_file
from thesis_repro.storage.netcdf import write_atomic

SPEEDS = [3000, 4000, 5000]
#: sum_19 by design and speed [in]; the other statistics are these values times 0.1 (max) and 2 (point 10)
SUM_19 = {"free_end": {3000: 1.0, 4000: 2.0, 5000: 1.0},
          "flywheel_1": {3000: 0.81, 4000: 2.44, 5000: 0.5},
          "ideal_10": {3000: 1.0, 4000: 1.5, 5000: None}}   # None: diverged
VARIANT_SUM_19 = 100.0   # the free end's T_skip 0.9 s thesis variant: never a baseline


def _statistics(sum_19):
    if sum_19 is None:
        return {k: math.nan for k in STATISTIC_FIELDS}
    return {"sum_10": 2 * sum_19, "max_10": 0.2 * sum_19, "sum_19": sum_19, "max_19": 0.1 * sum_19}


@pytest.fixture(scope="module")
def known(tmp_path_factory):
    """(config file, loaded config, results directory) with the statistics of SUM_19 in both fidelities."""
    root = tmp_path_factory.mktemp("compare")
    config_file = root / "mine.yaml"
    config_file.write_text(yaml.safe_dump({"designs": list(SUM_19), "speeds_rpm": SPEEDS,
                                           "results_dir": str(root / "results")}))
    config = load_config(config_file)
    results = root / "results"
    for fidelity in config.fidelities:
        for design, values in SUM_19.items():
            cases = [RunStatistics(run_file(fidelity, design, rpm), design, "plain", rpm, fidelity,
                                   "ok" if value is not None else "diverged", 0.7,
                                   case_config(config, design, rpm, fidelity).config_hash, _statistics(value), ())
                     for rpm, value in values.items()]
            if design == "free_end":
                cases += [RunStatistics(run_file(fidelity, design, rpm, "as_run"), design, "as_run", rpm, fidelity,
                                        "ok", 0.9, "variant", _statistics(VARIANT_SUM_19), ()) for rpm in SPEEDS]
            write_design_table(cases, results / "tables" / fidelity, design)
    return config_file, config, results


def test_change_is_said_in_words_with_its_direction():
    assert change_text(0.81 / 1.0 - 1, "free_end") == "19 % lower than free_end (better)"
    assert change_text(2.44 / 2.0 - 1, "free_end") == "22 % higher than free_end (worse)"
    assert change_text(0.0, "free_end") == "same as free_end"
    assert change_text(None, "free_end") == "—"


@pytest.mark.parametrize("fidelity", ["thesis", "corrected"])
def test_each_speed_against_the_plain_baseline_run_of_the_same_fidelity(known, fidelity):
    """Like with like: the free end's plain run of that fidelity, never its T_skip 0.9 s variant (whose
    sum_19 of 100 in would make every design look 99 % better)."""
    _, config, results = known
    comparison = compare_runs(ResultSet(config, results, build_plan(config)), ["flywheel_1"], fidelity=fidelity)
    rows = comparison.rows_of("flywheel_1", 19, "sum")
    assert [r.rpm for r in rows] == SPEEDS                      # one row per speed: no double counting
    assert [r.baseline_value for r in rows] == [1.0, 2.0, 1.0]  # not VARIANT_SUM_19
    assert [round(r.relative, 6) for r in rows] == [-0.19, 0.22, -0.5]
    assert [r.better for r in rows] == [True, False, True]


def test_ranges_where_better_and_the_mean_over_a_range(known):
    _, config, results = known
    results_set = ResultSet(config, results, build_plan(config))
    summary = compare_runs(results_set, ["flywheel_1"]).summary("flywheel_1", 19, "sum")
    assert summary.better_ranges == ((3000.0, 3000.0), (5000.0, 5000.0))
    assert summary.worse_ranges == ((4000.0, 4000.0),)
    assert summary.mean_relative == pytest.approx((0.81 + 2.44 + 0.5) / 4.0 - 1)    # 6.25 % lower
    ranged = compare_runs(results_set, ["flywheel_1"], speed_range=(3500, 5000)).summary("flywheel_1", 19, "sum")
    assert ranged.n_speeds == 2 and ranged.mean_relative == pytest.approx((2.44 + 0.5) / 3.0 - 1)


def test_a_case_without_statistics_is_named_not_compared(known):
    _, config, results = known
    comparison = compare_runs(ResultSet(config, results, build_plan(config)), ["ideal_10"])
    [diverged] = [r for r in comparison.rows_of("ideal_10", 19, "sum") if r.rpm == 5000]
    assert diverged.status == "diverged" and diverged.relative is None and diverged.reason.startswith("ideal_10")
    summary = comparison.summary("ideal_10", 19, "sum")
    assert summary.n_speeds == 2
    assert summary.better_ranges == ((4000.0, 4000.0),) and summary.worse_ranges == ()  # 3000: the same


def test_compare_answers_in_one_command(known, capsys):
    config_file, _, results = known
    assert main(["compare", "flywheel_1", "ideal_10", "--baseline", "free_end", "--point", "19",
                 "--config", str(config_file)]) == 0
    out = capsys.readouterr().out
    assert "change = design / free_end − 1 (lower is better)" in out
    assert "19 % lower than free_end (better)" in out and "22 % higher than free_end (worse)" in out
    assert "better at 3000, 5000 rev/min; worse at 4000 rev/min" in out
    assert "point 10" not in out                                   # --point 19 only
    assert main(["compare", "flywheel_1", "--format", "json", "--fidelity", "thesis",
                 "--config", str(config_file)]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["fidelity"] == "thesis" and document["baseline"] == "free_end"
    assert {r["baseline_value"] for r in document["rows"] if r["point"] == 19 and r["statistic"] == "sum"} == {1.0, 2.0}
    assert main(["compare", "flywheel_1", "--format", "csv", "--config", str(config_file)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("source,fidelity,baseline,design,rpm,point,statistic,value_in,baseline_in,change")
    assert len(lines) == 1 + len(SPEEDS) * 2 * 2                   # speeds x points x statistics


@pytest.mark.parametrize("args, fragment", [
    (["flywheel_7"], "DESIGN: 'flywheel_7' is not run by the workflow; allowed: free_end, flywheel_1, ideal_10"),
    (["flywheel_1", "--baseline", "ideal_1"], "--baseline: 'ideal_1' is not run by the workflow"),
    (["flywheel_1", "--fidelity", "exact"], "--fidelity: 'exact' is not run by the workflow"),
    (["flywheel_1", "--range", "5000", "3000"], "--range: low 5000 must not be above high 3000"),
])
def test_bad_requests_are_one_line_naming_the_field(known, capsys, args, fragment):
    config_file, _, _ = known
    assert main(["compare", *args, "--config", str(config_file)]) == EXIT_CONFIG
    err = capsys.readouterr().err
    assert fragment in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_the_dense_sweep_is_compared_on_its_grid_and_a_skipped_one_is_named(known, tmp_path):
    _, config, _ = known
    sweep = tmp_path / "beyond" / "sweep"
    for design, factor in (("free_end", 1.0), ("flywheel_1", 0.5)):
        data = {s: (("rpm", "point"), [[factor * (i + 1)] * 2 for i in range(3)]) for s in ("sum", "max")}
        write_atomic(xr.Dataset(data, coords={"rpm": [1500.0, 2000.0, 2500.0], "point": [10, 19]}),
                     sweep / f"{design}.nc")
    write_atomic(xr.Dataset(attrs={"skipped": "ideal_10: a rigid-body mode"}), sweep / "ideal_10.nc")
    comparison = compare_sweeps(config, tmp_path, ["flywheel_1", "ideal_10"])
    assert [r.relative for r in comparison.rows_of("flywheel_1", 19, "max")] == [-0.5, -0.5, -0.5]
    assert comparison.unavailable == {"ideal_10": "ideal_10: a rigid-body mode"}
    assert "not available: ideal_10: a rigid-body mode" in comparison.to_table()
