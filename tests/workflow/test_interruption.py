"""A ``snakemake -j2`` killed mid-run (SIGINT, SIGKILL) and rerun gives the uninterrupted results.

Each test starts the small workflow (tests/helpers/workflow.py) in a temporary directory,
kills snakemake and its jobs while a job provably runs with its cases still to come (a first
case file is written and a job's log shows it integrating: helpers.workflow.simulating_a_later_case),
reruns it (``--unlock`` after SIGKILL, then
``--rerun-incomplete``), and checks that every
NetCDF file opens and holds the same data, bit for bit, as an uninterrupted run; and that
the tracking store has the killed invocation and a finished run for every file.
"""

from __future__ import annotations

import signal

import pytest

import helpers.workflow as wf
from thesis_repro.storage.tracking import Store, feeding_runs

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("signal_number", [signal.SIGINT, signal.SIGKILL], ids=["SIGINT", "SIGKILL"])
def test_killed_workflow_reruns_to_the_uninterrupted_results(tmp_path, tmp_path_factory, signal_number):
    _, expected = wf.reference(tmp_path_factory)
    wf.small_config(tmp_path)

    status, present = wf.run_and_kill(tmp_path, signal_number)
    assert present, "the signal came before any case file was written"
    assert status != 0
    assert len(present) < len(wf.TARGETS), "the workflow was not interrupted mid-run"
    missing = [t for t in wf.TARGETS if not (tmp_path / t).exists()]
    assert missing, "every file exists after the kill: it came too late to test anything"

    store = Store(tmp_path / "results" / "tracking.sqlite")
    killed = store.invocations()
    assert len(killed) == 1
    assert killed[0]["status"] == ("failed" if signal_number == signal.SIGINT else "interrupted")

    if signal_number == signal.SIGKILL:  # a killed snakemake leaves its lock on the directory
        unlocked = wf.run(tmp_path, "--unlock")
        assert unlocked.returncode == 0, unlocked.stderr[-3000:]
    done = wf.run(tmp_path, "-j2", "--rerun-incomplete")
    assert done.returncode == 0, done.stderr[-3000:]

    # every file opens and equals the uninterrupted run's, bit for bit
    wf.assert_identical(wf.results(tmp_path), expected)

    # no partial file is left that looks like a result
    leftovers = [p for p in (tmp_path / "results" / "runs").rglob("*.nc")
                 if str(p.relative_to(tmp_path)) not in wf.TARGETS]
    assert leftovers == []

    # the store: both invocations, nothing still "running", a finished run behind every file
    invocations = store.invocations()
    assert [i["status"] for i in invocations] == [killed[0]["status"], "ok"]
    runs = store.runs()
    assert all(run["status"] != "running" for run in runs)
    assert {run["status"] for run in runs if run["invocation_id"] == invocations[0]["id"]} <= \
        {"ok", "failed", "interrupted"}
    # the rerun ran every case the kill left without its file; a job that had finished before the
    # signal (its case file complete and registered) keeps its file and its run of the killed invocation
    rerun = {(r["fidelity"], r["rpm"]) for r in runs
             if r["invocation_id"] == invocations[1]["id"] and r["status"] == "ok"}
    assert {_case_of(target) for target in missing} <= rerun
    writers = feeding_runs(store, [tmp_path / t for t in wf.TARGETS])
    for target in wf.TARGETS:
        run = writers[str(tmp_path / target)]
        assert run is not None and run["status"] == "ok", target  # every file has the finished run that wrote it
        assert run["invocation_id"] == invocations[1]["id"] or target in present, (target, run["invocation_id"])


def _case_of(target: str) -> tuple[str, float]:
    """(fidelity, rpm) of a target ``results/runs/{fidelity}/{design}/{rpm}.nc``."""
    parts = target.split("/")
    return parts[2], float(parts[-1].removesuffix(".nc"))
