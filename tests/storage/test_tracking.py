"""The tracking store (thesis_repro.storage.tracking) and `thesis-repro runs`."""

from __future__ import annotations

import csv
import io
import json
import multiprocessing
import sqlite3
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest
import xarray as xr

from helpers import assert_git_commit
from thesis_repro.cli.main import EXIT_CONFIG, main
from thesis_repro.cli.runs.presentation import compare_runs, compare_text
from thesis_repro.config.case import Case
from thesis_repro.spectral import case_statistics
from thesis_repro.storage import tracking
from thesis_repro.storage.tracking import DB_ENV, INVOCATION_ENV, Store, data_sha256, feeding_runs, file_sha256

METRICS = {"sum_10": 2.5, "max_10": 0.125, "sum_19": 2.75, "max_19": 0.25}


@pytest.fixture(autouse=True)
def no_inherited_store(monkeypatch):
    """Tests start without a store or invocation in the environment."""
    monkeypatch.delenv(DB_ENV, raising=False)
    monkeypatch.delenv(INVOCATION_ENV, raising=False)


def fake_result(status="ok"):
    return SimpleNamespace(wall_time_s=1.5, n_steps=1_500_000, us_per_step=1.0, status=status)


def record(store: Store, case: dict, output: Path, metrics=METRICS, status="ok") -> int:
    """Record a finished run of ``case`` whose output is ``output`` (written here)."""
    output.parent.mkdir(parents=True, exist_ok=True)
    output.write_bytes(json.dumps(case.to_dict(), sort_keys=True).encode())
    run_id = store.start_run(case, output)
    store.finish_run(run_id, fake_result(status), output, metrics, {"n_samples": 4096}, 2.0, "d" * 64)
    return run_id


@pytest.fixture
def populated(tmp_path, make_case):
    """A store with four runs: ideal_10 thesis/corrected at 6000, ideal_10 thesis with
    bdamp = 30, and a diverged free_end."""
    store = Store(tmp_path / "results" / "tracking.sqlite")
    record(store, make_case("ideal_10", 6000, "thesis"), tmp_path / "a.nc")
    record(store, make_case("ideal_10", 6000, "corrected"), tmp_path / "b.nc",
           {"sum_10": 2.25, "max_10": 0.5, "sum_19": 2.75, "max_19": 0.25})
    changed = make_case("ideal_10", 6000, "thesis")
    changed.absorber["bdamp"] = 30.0
    record(store, changed, tmp_path / "c.nc", {**METRICS, "sum_10": 2.0})
    diverged = store.start_run(make_case("free_end", 3000, "thesis"), tmp_path / "d.nc")
    from thesis_repro.errors import DivergenceError

    store.fail_run(diverged, DivergenceError("it blew up at step 12 (t = 0.000012 s)", 12, 12e-6), 0.5)
    return store


# --- the store -------------------------------------------------------------------------------


def test_a_run_records_every_field(tmp_path, make_case):
    store = Store(tmp_path / "results" / "tracking.sqlite")
    case = make_case("ideal_10", 6000, "thesis")
    run_id = record(store, case, tmp_path / "out.nc")
    [run] = store.runs()
    assert run["id"] == run_id and run["status"] == "ok" and run["window_status"] == "ok"
    assert (run["design"], run["fidelity"], run["rpm"]) == ("ideal_10", "thesis", 6000.0)
    assert run["parameters"] == json.loads(json.dumps(case.to_dict()))
    assert run["config_hash"] == case.config_hash
    assert_git_commit(run["git_commit"])
    assert isinstance(run["git_dirty"], bool)
    assert run["package_versions"]["numpy"] and run["package_versions"]["python"]
    assert run["host"]["hostname"] == run["hostname"] and run["pid"] > 0
    assert run["started_at"] <= run["ended_at"] and run["started_at"].endswith("+00:00")
    assert (run["wall_time_s"], run["n_steps"], run["us_per_step"], run["elapsed_s"]) == (1.5, 1_500_000, 1.0, 2.0)
    assert run["output_path"] == str((tmp_path / "out.nc").resolve())
    assert run["output_sha256"] == file_sha256(tmp_path / "out.nc")
    assert run["metrics"] == METRICS and run["metric_settings"] == {"n_samples": 4096}
    assert run["error"] is None and run["invocation_id"] is None


def test_store_is_wal_with_a_busy_timeout(tmp_path, make_case):
    path = tmp_path / "t.sqlite"
    record(Store(path), make_case(), tmp_path / "x.nc")
    with sqlite3.connect(path) as connection:
        assert connection.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
        assert connection.execute("PRAGMA user_version").fetchone()[0] == tracking.store.SCHEMA_VERSION
    connection = Store(path)._connect(create=False)
    try:
        assert connection.execute("PRAGMA busy_timeout").fetchone()[0] == int(tracking.store.BUSY_TIMEOUT_S * 1000)
    finally:
        connection.close()


def test_failed_and_diverged_runs_keep_their_error(populated):
    [diverged] = populated.runs(status="diverged")
    assert diverged["design"] == "free_end"
    assert diverged["diverged_step"] == 12 and diverged["diverged_time_s"] == pytest.approx(12e-6)
    assert diverged["error"].startswith("DivergenceError: ") and "step 12" in diverged["error"]
    assert diverged["output_sha256"] is None and diverged["metrics"] == {}

    run_id = populated.start_run(Case.from_dict(populated.runs()[0]["parameters"]))
    populated.fail_run(run_id, KeyboardInterrupt())
    assert populated.run(run_id)["status"] == "failed"
    assert "interrupted" in populated.run(run_id)["error"]


def test_a_running_row_of_a_dead_process_reads_interrupted(populated):
    finished = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    run_id = populated.start_run(Case.from_dict(populated.runs()[0]["parameters"]))
    assert populated.run(run_id)["status"] == "running"  # this process is alive
    with sqlite3.connect(populated.path) as connection:
        connection.execute("UPDATE runs SET pid = ? WHERE id = ?", (int(finished.stdout), run_id))
    assert populated.run(run_id)["status"] == "interrupted"
    assert [run["id"] for run in populated.runs(status="interrupted")] == [run_id]


def test_invocation_end_marks_its_unfinished_runs(tmp_path, make_case):
    store = Store(tmp_path / "t.sqlite")
    invocation = store.start_invocation(["snakemake", "-j2"], tmp_path, {"designs": ["ideal_10"]})
    store.invocation_id = invocation
    done = record(store, make_case(), tmp_path / "x.nc")
    left = store.start_run(make_case("free_end"), tmp_path / "y.nc")
    store.finish_invocation(invocation, "failed", "job 2 failed", "snakemake.log")
    [row] = store.invocations()
    assert row["status"] == "failed" and row["error"] == "job 2 failed" and row["log_path"] == "snakemake.log"
    assert row["command"] == ["snakemake", "-j2"] and row["workdir"] == str(tmp_path)
    assert row["config"] == {"designs": ["ideal_10"]} and len(row["config_hash"]) == 64
    assert row["wall_time_s"] >= 0 and row["ended_at"] >= row["started_at"]
    statuses = {run["id"]: run["status"] for run in store.runs(invocation=invocation)}
    assert statuses == {done: "ok", left: "interrupted"}


def test_reading_a_missing_or_foreign_store_is_a_clear_error(tmp_path):
    with pytest.raises(tracking.TrackingError, match="no tracking store"):
        Store(tmp_path / "none.sqlite").runs()
    foreign = tmp_path / "foreign.sqlite"
    sqlite3.connect(foreign).close()
    foreign.write_bytes(b"")
    with pytest.raises(tracking.TrackingError, match="not a thesis-repro tracking store"):
        Store(foreign).runs()
    garbage = tmp_path / "garbage.sqlite"
    garbage.write_bytes(b"this is not a database" * 100)
    with pytest.raises(tracking.TrackingError, match="garbage.sqlite"):
        Store(garbage).runs()


def _writer(path: str, worker: int, cases: int, start) -> None:
    """One concurrent writer: an invocation and ``cases`` runs, each started, then finished."""
    from thesis_repro.config.case import case_config
    from thesis_repro.config.loader import load_config

    config = load_config()
    store = Store(path)
    store.invocation_id = store.start_invocation(["worker", str(worker)], ".", None)
    output = Path(path).parent / f"out{worker}.nc"
    output.write_bytes(b"x" * worker)
    case = case_config(config, "ideal_10", 1000 + worker, "thesis")
    start.wait()
    for index in range(cases):
        run_id = store.start_run(case, output)
        store.finish_run(run_id, fake_result(), output, {"sum_10": float(index), "max_10": float(worker)})
    store.finish_invocation(store.invocation_id, "ok")


def test_concurrent_writers_lose_and_corrupt_nothing(tmp_path):
    path = tmp_path / "results" / "tracking.sqlite"
    workers, cases = 4, 40
    context = multiprocessing.get_context("spawn")
    start = context.Event()
    processes = [context.Process(target=_writer, args=(str(path), w, cases, start)) for w in range(workers)]
    for process in processes:
        process.start()
    start.set()
    for process in processes:
        process.join(timeout=600)
    assert [p.exitcode for p in processes] == [0] * workers

    store = Store(path)
    runs = store.runs()
    assert len(runs) == workers * cases
    assert len({run["id"] for run in runs}) == workers * cases
    assert all(run["status"] == "ok" for run in runs)
    for worker in range(workers):
        mine = [run for run in runs if run["rpm"] == 1000 + worker]
        assert sorted(run["metrics"]["sum_10"] for run in mine) == [float(i) for i in range(cases)]
        assert {run["metrics"]["max_10"] for run in mine} == {float(worker)}
    assert sorted(i["status"] for i in store.invocations()) == ["ok"] * workers
    with sqlite3.connect(path) as connection:
        assert connection.execute("PRAGMA integrity_check").fetchone()[0] == "ok"


# --- tracking a simulation -------------------------------------------------------------------


def test_simulate_with_a_store_records_the_run_and_its_metrics(tmp_path, monkeypatch, capsys):
    db = tmp_path / "tracking.sqlite"
    monkeypatch.setenv(DB_ENV, str(db))
    output = tmp_path / "ideal_10_6000.nc"
    assert main(["simulate", "ideal_10", "--rpm", "6000", "--set", "n_samples=64", "--set", "bdamp=12",
                 "-o", str(output)]) == 0
    [run] = Store(db).runs()
    assert run["status"] == "ok" and run["window_status"] == "ok"
    assert run["parameters"]["absorber"]["bdamp"] == 12 and run["parameters"]["solver"]["n_samples"] == 64
    assert run["output_path"] == str(output.resolve()) and run["output_sha256"] == file_sha256(output)
    with xr.open_dataset(output) as dataset:
        assert run["config_hash"] == dataset.attrs["config_hash"]
        assert run["parameters"] == json.loads(dataset.attrs["config_json"])
        assert run["git_commit"] == dataset.attrs["code_git_commit"]
        assert run["n_steps"] == dataset.attrs["n_steps"]
        assert run["us_per_step"] == pytest.approx(dataset.attrs["us_per_step"])
        expected = case_statistics(dataset, n_samples=64)
    assert run["metrics"] == pytest.approx(expected, rel=1e-12)
    assert set(run["metrics"]) == {"sum_10", "max_10", "sum_19", "max_19"}
    assert run["metric_settings"]["sample_rate_hz"] == 5000.0
    with xr.open_dataset(output, mask_and_scale=False, decode_times=False, decode_timedelta=False) as stored:
        assert run["data_sha256"] == data_sha256(stored)


def test_simulate_without_a_store_records_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["simulate", "free_end", "--rpm", "6000", "--set", "n_samples=8", "-o", "x.nc"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.nc"]


def test_incomplete_window_has_no_metrics(make_case):
    case = make_case("free_end", 6000, "thesis")
    case.solver["n_samples"] = 64
    dataset = xr.Dataset({"displacement": (("sample", "point"), [[0.0] * 19] * 32)},
                         coords={"point": list(range(1, 20))})
    assert tracking.case_metrics(case, fake_result("window_incomplete"), dataset) == ({}, None)
    assert tracking.case_metrics(case, fake_result("ok"), dataset) == ({}, None)  # 32 of 64 samples


def test_feeding_runs_finds_the_run_behind_each_file(populated, tmp_path):
    found = feeding_runs(populated, [tmp_path / "a.nc", tmp_path / "c.nc", tmp_path / "d.nc", tmp_path / "zz.nc"])
    assert found[str(tmp_path / "a.nc")]["id"] == 1
    assert found[str(tmp_path / "c.nc")]["id"] == 3
    assert found[str(tmp_path / "d.nc")] is None  # diverged: nothing written
    assert found[str(tmp_path / "zz.nc")] is None
    (tmp_path / "a.nc").write_text("changed after the run")
    assert feeding_runs(populated, [tmp_path / "a.nc"])[str(tmp_path / "a.nc")] is None


def test_data_hash_ignores_attributes_but_not_values():
    first = xr.Dataset({"displacement": (("time",), [1.0, 2.0])}, attrs={"created": "today"})
    second = first.copy(deep=True)
    second.attrs["created"] = "tomorrow"
    assert data_sha256(first) == data_sha256(second)
    second["displacement"][1] = 2.0000000001
    assert data_sha256(first) != data_sha256(second)


# --- thesis-repro runs -----------------------------------------------------------------------


def runs_cli(capsys, *argv) -> tuple[int, str, str]:
    code = main(["runs", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_runs_table_shows_parameters_that_vary_and_metrics(populated, capsys):
    code, out, err = runs_cli(capsys, "--db", str(populated.path))
    assert code == 0, err
    header = out.splitlines()[0].split()
    assert header[:7] == ["run", "inv", "started", "(UTC)", "status", "design", "fidelity"]
    assert "bdamp" in header and "sum_10" in header and "max_19" in header
    assert "float32" not in header  # follows from the fidelity: only with --all-params
    body = out.split("\n\n")[0].splitlines()[2:]
    assert [line.split()[0] for line in body] == ["1", "2", "3", "4"]
    assert "diverged" in out and "4 runs in" in out
    _, wide, _ = runs_cli(capsys, "--db", str(populated.path), "--all-params")
    assert "float32" in wide.splitlines()[0]


@pytest.mark.parametrize("filters, expected", [
    (["--design", "ideal_10"], [1, 2, 3]),
    (["--fidelity", "corrected"], [2]),
    (["--status", "diverged"], [4]),
    (["--design", "ideal_10", "--fidelity", "thesis", "--status", "ok"], [1, 3]),
    (["--design", "nothing"], []),
])
def test_runs_filters(populated, capsys, filters, expected):
    code, out, err = runs_cli(capsys, "--db", str(populated.path), *filters, "--format", "json")
    assert code == 0, err
    assert [run["id"] for run in json.loads(out)] == expected


def test_runs_csv_has_every_parameter_and_metric(populated, capsys):
    code, out, _ = runs_cli(capsys, "--db", str(populated.path), "--format", "csv")
    assert code == 0
    rows = list(csv.DictReader(io.StringIO(out)))
    assert [row["id"] for row in rows] == ["1", "2", "3", "4"]
    assert rows[2]["param.absorber.bdamp"] == "30.0" and rows[0]["param.absorber.bdamp"] == "10.0"
    assert rows[0]["param.switches.float32"] == "true" and rows[1]["param.switches.float32"] == "false"
    assert float(rows[0]["metric.sum_10"]) == 2.5 and rows[3]["metric.sum_10"] == ""
    assert rows[3]["status"] == "diverged" and rows[3]["diverged_step"] == "12"


def test_runs_default_store_is_next_to_the_results(tmp_path, capsys, monkeypatch, make_case):
    monkeypatch.setenv(DB_ENV, str(tmp_path / "env.sqlite"))
    record(Store(tmp_path / "env.sqlite"), make_case(), tmp_path / "x.nc")
    code, out, _ = runs_cli(capsys, "--format", "json")
    assert code == 0 and len(json.loads(out)) == 1
    monkeypatch.delenv(DB_ENV)
    assert tracking.default_db_path("elsewhere") == Path("elsewhere") / "tracking.sqlite"


def test_compare_shows_only_what_differs(populated, capsys):
    code, out, err = runs_cli(capsys, "compare", "1", "3", "--db", str(populated.path))
    assert code == 0, err
    assert "absorber.bdamp" in out and "sum_10" in out
    assert "switches that differ" not in out  # same fidelity
    for same in ("max_10", "solver.dt", "model.bearings.stiffness", "switches.float32"):
        assert same not in out
    [sum_line] = [line for line in out.splitlines() if line.strip().startswith("sum_10")]
    first, third = (float(v) for v in sum_line.split()[1:3])
    direction = "lower than run 1 (better)" if third < first else "higher than run 1 (worse)"
    assert direction in sum_line and "run 3 against run 1 (run 3 / run 1 - 1)" in out  # which way, in words

    code, out, _ = runs_cli(capsys, "compare", "1", "2", "--db", str(populated.path), "--format", "json")
    comparison = json.loads(out)
    assert comparison["switches"]["switches.float32"] == [True, False]
    assert comparison["parameters"]["fidelity"] == ["thesis", "corrected"]
    assert "absorber.bdamp" not in comparison["parameters"]
    assert comparison["metrics"] == {"sum_10": [2.5, 2.25], "max_10": [0.125, 0.5]}
    assert comparison["equal"]["metrics"] == 2


def test_compare_of_identical_runs_says_so(populated, make_case, tmp_path):
    again = record(populated, make_case("ideal_10", 6000, "thesis"), tmp_path / "again.nc")
    text = compare_text(compare_runs(populated.run(1), populated.run(again)))
    assert "no parameter, switch or metric differs" in text and "same effective configuration" in text


@pytest.mark.parametrize("argv, fragment", [
    (["compare", "1", "99"], "run 99: not in the tracking store"),
    (["compare", "1", "abc"], "a run id is a number"),
])
def test_compare_of_unknown_runs_is_a_clear_error(populated, capsys, argv, fragment):
    code, _, err = runs_cli(capsys, *argv, "--db", str(populated.path))
    assert code == EXIT_CONFIG and fragment in err and "Traceback" not in err


def test_runs_of_a_missing_store_is_a_clear_error(tmp_path, capsys):
    code, _, err = runs_cli(capsys, "--db", str(tmp_path / "nope.sqlite"))
    assert code == EXIT_CONFIG and "nope.sqlite: no tracking store" in err
    assert not (tmp_path / "nope.sqlite").exists()


def test_invocations_listing(populated, capsys, tmp_path):
    invocation = populated.start_invocation(["snakemake", "-j2"], tmp_path, {})
    populated.finish_invocation(invocation, "ok")
    code, out, _ = runs_cli(capsys, "invocations", "--db", str(populated.path))
    assert code == 0 and "snakemake -j2" in out and " ok " in out
    code, out, _ = runs_cli(capsys, "invocations", "--db", str(populated.path), "--format", "json")
    assert json.loads(out)[0]["command"] == ["snakemake", "-j2"]


def test_help_of_the_runs_commands(capsys):
    for argv in (["runs", "--help"], ["runs", "compare", "--help"], ["runs", "invocations", "--help"]):
        with pytest.raises(SystemExit) as info:
            main(argv)
        assert info.value.code == 0
    out = capsys.readouterr().out
    assert "--fidelity" in out and "RUN_A" in out
