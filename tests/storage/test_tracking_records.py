"""Cluster-safe tracking: the workflow's jobs never write the tracking store; each writes its
runs into the run records beside its outputs, the head node loads them, and the store can be
recreated from the records alone (`thesis-repro runs rebuild`)."""

from __future__ import annotations

import json
import shutil
import sqlite3

import pytest

import helpers.workflow as wf
from thesis_repro.cli.main import main
from thesis_repro.errors import TrackingError
from thesis_repro.storage.tracking import Store
from thesis_repro.storage.tracking.records import load_records, rebuild, run_record_files


@pytest.fixture(scope="module")
def workflow_results(tmp_path_factory):
    """A copy of the results of the shared small workflow run (helpers.workflow.reference): the
    tests here delete and rebuild its store, which the shared run's users must not see."""
    reference_dir, _ = wf.reference(tmp_path_factory)
    copy = tmp_path_factory.mktemp("records") / "results"
    shutil.copytree(reference_dir / "results", copy)
    return copy


def comparable(runs: list[dict]) -> list[tuple]:
    """What rebuilding must keep of every run: identity, status, timings, hashes, metrics."""
    return sorted((r["run_uid"], r["invocation_id"], r["design"], r["fidelity"], r["rpm"], r["status"],
                   r["started_at"], r["ended_at"], r["n_steps"], r["output_sha256"], r["data_sha256"],
                   r["hostname"], r["pid"], tuple(sorted(r["metrics"].items()))) for r in runs)


@pytest.mark.slow
def test_every_job_wrote_its_runs_into_its_records(workflow_results):
    records = run_record_files(workflow_results)
    assert len(records) == len(wf.RECORDS)
    store = Store(workflow_results / "tracking.sqlite")
    (invocation,) = store.invocations()
    for path in records:
        tracking = json.loads(path.read_text())["tracking"]
        row = tracking["row"]
        assert row["status"] == "ok" and row["invocation_id"] == invocation["id"]
        assert row["pid"] != invocation["pid"]  # run in a job process, not in snakemake's
        assert set(tracking["metrics"]) == {"sum_10", "max_10", "sum_19", "max_19"}
    # the head node loaded each of them once
    assert sorted(r["run_uid"] for r in store.runs()) == sorted(
        json.loads(p.read_text())["tracking"]["row"]["run_uid"] for p in records)


@pytest.mark.slow
def test_loading_twice_adds_nothing(workflow_results):
    store = Store(workflow_results / "tracking.sqlite")
    before = comparable(store.runs())
    assert load_records(store, workflow_results) == 0
    assert comparable(store.runs()) == before


@pytest.mark.slow
def test_rebuild_from_the_records_alone(workflow_results, capsys):
    store = Store(workflow_results / "tracking.sqlite")
    runs, invocations = comparable(store.runs()), store.invocations()
    store.path.unlink()
    for suffix in ("-wal", "-shm"):
        store.path.with_name(store.path.name + suffix).unlink(missing_ok=True)
    assert main(["runs", "rebuild", "--results", str(workflow_results)]) == 0
    assert f"{len(invocations)} invocations, {len(runs)} runs" in capsys.readouterr().out
    rebuilt = Store(workflow_results / "tracking.sqlite")
    assert comparable(rebuilt.runs()) == runs
    assert [(i["id"], i["status"], i["started_at"], i["ended_at"]) for i in rebuilt.invocations()] == \
        [(i["id"], i["status"], i["started_at"], i["ended_at"]) for i in invocations]


@pytest.mark.slow
def test_runs_shows_the_host_and_slurm_job(workflow_results, capsys):
    assert main(["runs", "--db", str(workflow_results / "tracking.sqlite")]) == 0
    table = capsys.readouterr().out
    assert "host" in table.splitlines()[0] and "slurm job" in table.splitlines()[0]
    assert Store(workflow_results / "tracking.sqlite").runs()[0]["hostname"] in table


def test_rebuild_without_records_is_a_clear_error(tmp_path):
    with pytest.raises(TrackingError, match="no run or invocation records"):
        rebuild(tmp_path)
    assert not (tmp_path / "tracking.sqlite").exists()


def test_a_version_1_store_is_migrated(tmp_path, make_case):
    """A store written before run records carried the runs (schema 1) gains the new columns."""
    path = tmp_path / "old.sqlite"
    connection = sqlite3.connect(path)
    connection.executescript("CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, invocation_id INTEGER, "
                             "design TEXT NOT NULL, fidelity TEXT NOT NULL, rpm REAL NOT NULL, config_json TEXT "
                             "NOT NULL, config_hash TEXT NOT NULL, git_commit TEXT, git_dirty INTEGER, "
                             "package_versions TEXT, host TEXT, hostname TEXT, pid INTEGER, started_at TEXT NOT "
                             "NULL, ended_at TEXT, elapsed_s REAL, wall_time_s REAL, n_steps INTEGER, us_per_step "
                             "REAL, status TEXT NOT NULL, window_status TEXT, error TEXT, diverged_step INTEGER, "
                             "diverged_time_s REAL, output_path TEXT, output_sha256 TEXT, data_sha256 TEXT); "
                             "PRAGMA user_version = 1;")
    connection.close()
    store = Store(path)
    run_id = store.start_run(make_case("free_end"), tmp_path / "x.nc")
    assert store.run(run_id)["run_uid"]
