"""A diverging run stops with an error naming step and time, is tracked as diverged, writes nothing."""

from __future__ import annotations

import json
import math
import re

import pytest
import xarray as xr

import helpers.workflow as wf
from thesis_repro.cli.main import EXIT_DIVERGED, main
from thesis_repro.errors import DivergenceError, StatisticsError
from thesis_repro.execution import run_cases
from thesis_repro.reproduction.band_tables import run_statistics
from thesis_repro.reproduction.results import ResultSet
from thesis_repro.reproduction.run_plan.resolution import build_plan
from thesis_repro.solver.simulate import simulate
from thesis_repro.storage.layout import record_path, run_file
from thesis_repro.storage.run_records import write_run_record
from thesis_repro.storage.tracking import DB_ENV, INVOCATION_ENV, Store

STEP_AND_TIME = re.compile(r"at step (\d+) \(t = ([0-9.]+) s\)")


@pytest.fixture(autouse=True)
def no_inherited_store(monkeypatch):
    monkeypatch.delenv(DB_ENV, raising=False)
    monkeypatch.delenv(INVOCATION_ENV, raising=False)


def test_amplitude_bound_stops_the_cli_run(tmp_path, monkeypatch, capsys):
    db = tmp_path / "tracking.sqlite"
    monkeypatch.setenv(DB_ENV, str(db))
    output = tmp_path / "out" / "ideal_10_6000.nc"
    code = main(["simulate", "ideal_10", "--rpm", "6000", "--set", "amplitude_limit=1e-3", "-o", str(output)])
    err = capsys.readouterr().err
    assert code == EXIT_DIVERGED
    assert "Traceback" not in err and "no output written" in err
    assert "amplitude_limit = 0.001" in err
    step, time_s = STEP_AND_TIME.search(err).groups()
    assert int(step) == 98 and float(time_s) == pytest.approx(98e-6)
    assert not output.exists()
    assert not output.parent.exists() or list(output.parent.iterdir()) == []  # no partial or temporary file

    [run] = Store(db).runs()
    assert run["status"] == "diverged"
    assert run["diverged_step"] == 98 and run["diverged_time_s"] == pytest.approx(98e-6)
    assert run["error"].startswith("DivergenceError: ") and "at step 98" in run["error"]
    assert run["output_sha256"] is None and run["metrics"] == {} and run["ended_at"]
    assert run["parameters"]["solver"]["amplitude_limit"] == 1e-3


def test_a_non_finite_state_is_caught(tmp_path, make_case):
    """dt far beyond RK4's stability (not allowed by the schema; set directly): the state
    overflows to Inf/NaN, which the kernel catches even with no amplitude bound."""
    case = make_case("free_end", 6000, "thesis")
    case.solver.update(dt=1e-4, t_start=1e-4, amplitude_limit=float("inf"), n_samples=16)  # a window that fits
    with pytest.raises(DivergenceError) as info:
        simulate(case)
    assert info.value.step > 0 and info.value.time_s == pytest.approx(info.value.step * 1e-4)
    assert f"at step {info.value.step} (t = " in str(info.value)

    store = Store(tmp_path / "tracking.sqlite")
    with pytest.raises(DivergenceError):
        run_cases([case], [tmp_path / "x.nc"], store=store)
    assert not (tmp_path / "x.nc").exists()
    [run] = store.runs()
    assert run["status"] == "diverged" and run["diverged_step"] == info.value.step


def test_other_failures_are_tracked_as_failed(tmp_path, make_case, monkeypatch):
    case = make_case("free_end", 6000, "thesis")
    case.solver["n_samples"] = 8

    def disk_full(dataset, path):
        raise OSError("disk full")

    monkeypatch.setattr("thesis_repro.execution.write_atomic", disk_full)
    store = Store(tmp_path / "tracking.sqlite")
    with pytest.raises(OSError, match="disk full"):
        run_cases([case], [tmp_path / "x.nc"], store=store)
    [run] = store.runs()
    assert run["status"] == "failed" and run["error"] == "OSError: disk full" and run["output_sha256"] is None


@pytest.mark.slow
def test_diverging_cases_are_recorded_and_the_workflow_goes_on(tmp_path):
    """A diverged case is a result (the printed elastomer program diverges): it gets a run
    record with the step and time, a status-only case file (no data variables) that the
    statistics read as diverged, a 'diverged' row in the store, and the workflow still finishes."""
    wf.small_config(tmp_path, solver_changes={"amplitude_limit": 1e-3})
    done = wf.run(tmp_path, "-j2")
    assert done.returncode == 0, done.stderr[-3000:]
    assert sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("runs/**/*.nc")) == sorted(wf.TARGETS)
    for record_file, case_file in zip(wf.RECORDS, wf.TARGETS, strict=False):
        record = json.loads((tmp_path / record_file).read_text())
        assert record["status"] == "diverged" and record["step"] > 0
        assert STEP_AND_TIME.search(record["error"]), record
        with xr.open_dataset(tmp_path / case_file) as status_file:
            assert not status_file.data_vars and status_file.attrs["status"] == "diverged"
            assert status_file.attrs["error"] == record["error"]
            assert status_file.attrs["diverged_step"] == record["step"]
        statistics = run_statistics(tmp_path / case_file)
        assert statistics.status == "diverged" and all(math.isnan(v) for v in statistics.statistics.values())
    for fidelity in wf.FIDELITIES:  # one job a fidelity: the small workflow's cases fill one lane batch each
        [log_file] = (tmp_path / "results" / "logs" / "simulate").glob(f"simulate_{fidelity}_*.log")
        log = log_file.read_text()
        assert log.count("DIVERGED") == len(wf.SPEEDS) and STEP_AND_TIME.search(log), log
        assert "Traceback" not in log
    store = Store(tmp_path / "results" / "tracking.sqlite")
    runs = store.runs()
    assert len(runs) == len(wf.RECORDS)
    assert all(run["status"] == "diverged" and run["diverged_step"] > 0 for run in runs)
    [invocation] = store.invocations()
    assert invocation["status"] == "ok"


def test_a_diverged_case_gives_a_table_row_without_statistics(tmp_path, make_case):
    """The workflow's diverged case (printed elastomer program) writes a status-only case file
    that the statistics read as a row without numbers; without that file the case is missing
    (negative control: the run record alone is not a result file)."""
    case = make_case("elastomer_1", 3000, "thesis")
    netcdf = tmp_path / "runs" / "thesis" / "elastomer_1" / "3000.nc"
    assert run_cases([case], [netcdf], records=True) == [netcdf]
    row = run_statistics(netcdf, file="runs/thesis/elastomer_1/3000.nc")
    assert row.status == "diverged" and row.design == "elastomer_1" and row.rpm == 3000 and row.t_skip == 0.7
    assert all(math.isnan(v) for v in row.statistics.values())
    assert row.peaks == ()

    netcdf.unlink()
    with pytest.raises(StatisticsError, match="no such file"):
        run_statistics(netcdf)


def test_the_diff_shows_our_divergence_beside_an_unreproducible_block(tmp_path, make_case, project_config):
    case = make_case("elastomer_2", 2500, "thesis")
    write_run_record(record_path(tmp_path / run_file("thesis", "elastomer_2", 2500)), case, "diverged",
                     error="the state diverged at step 5 (t = 0.000005 s)", step=5, time_s=5e-6, t_skip=0.7)
    results = ResultSet(project_config, tmp_path, build_plan(project_config))
    assert "at step 5" in results.divergence("thesis", "elastomer_2", 2500)
    assert results.divergence("thesis", "elastomer_2", 3000) is None
