"""The workflow through a real single-node Slurm (snakemake --profile workflow/profiles/slurm).

munged, slurmctld and slurmd are started without systemd (tests/helpers/slurm_cluster.py) and
stopped by their pids at the end. The test configuration (two designs, two speeds, both
fidelities: four simulation jobs of two cases) runs through the Slurm executor while the test
cancels the first job it sees running (``scancel``); the profile's retry resubmits it. Then:
every job ran through Slurm (its id in Snakemake's output, in ``squeue`` while it ran, in the
plugin's log files and in the run records the job wrote), the outputs are bit-identical to the
same configuration run locally, the head node loaded the runs with their Slurm job ids and a
rerun has nothing to do. Skips (with the reason) where Slurm cannot run; .ci/run installs it
and sets THESIS_REPRO_REQUIRE_SLURM=1, which turns the skip into a failure.
"""

from __future__ import annotations

import importlib.util
import json
import os
import re
import subprocess
import time
from pathlib import Path

import pytest

import helpers.workflow as wf
from helpers import REPO_ROOT, slurm_cluster
from thesis_repro.storage.tracking import Store

pytestmark = [pytest.mark.slow, pytest.mark.slurm]

DESIGNS = ("ideal_10", "flywheel_2")
SPEEDS = (6000, 5000)
CASES = tuple(f"results/runs/{f}/{d}/{rpm}" for f in wf.FIDELITIES for d in DESIGNS for rpm in SPEEDS)
TARGETS = tuple(f"{case}.{suffix}" for case in CASES for suffix in ("nc", "json"))
SUBMITTED = re.compile(r"Job \d+ has been submitted with SLURM jobid (\d+)")
#: The test cluster has no accounting (no sacct): squeue, polled soon after a submission.
TEST_CLUSTER_OPTIONS = ("--slurm-status-command", "squeue", "--slurm-init-seconds-before-status-checks", "1",
                        "--slurm-keep-successful-logs", "--jobs", "2", "--latency-wait", "10")


def skip_reason() -> str | None:
    reason = slurm_cluster.missing()
    if reason is None and importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        reason = "snakemake-executor-plugin-slurm not installed (pip install -e '.[cluster]')"
    return reason


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    reason = skip_reason()
    if reason:
        if os.environ.get("THESIS_REPRO_REQUIRE_SLURM") == "1":
            pytest.fail(f"Slurm is required here (THESIS_REPRO_REQUIRE_SLURM=1) but cannot run: {reason}")
        pytest.skip(reason)
    started = slurm_cluster.start(tmp_path_factory.mktemp("slurm"))
    try:
        yield started
    finally:
        started.stop()


def configure(workdir: Path) -> None:
    wf.small_config(workdir, designs=list(DESIGNS), speeds_rpm=list(SPEEDS), max_cases_per_job=2)


def squeue(cluster) -> list[tuple[str, str, str]]:
    """(job id, comment, state) of every job slurmctld knows."""
    out = cluster.run("squeue", "-h", "-t", "all", "-o", "%i|%k|%T", check=False)
    return [tuple(line.split("|", 2)) for line in out.splitlines() if line]


def test_the_workflow_runs_through_slurm_and_matches_the_local_run(cluster, tmp_path):
    local = tmp_path / "local"
    configure(local)
    done = wf.run(local, "-j2", targets=TARGETS)
    assert done.returncode == 0, done.stderr[-3000:]

    workdir = tmp_path / "slurm"
    configure(workdir)
    command = wf.command(workdir, "--profile", str(REPO_ROOT / "workflow" / "profiles" / "slurm"),
                         *TEST_CLUSTER_OPTIONS, targets=TARGETS)
    env = {**wf.environment(), **cluster.env}
    with open(workdir / "snakemake.out", "w") as out:
        process = subprocess.Popen(command, stdout=out, stderr=subprocess.STDOUT, env=env)
        seen, cancelled = set(), None
        deadline = time.monotonic() + wf.TIMEOUT_S
        while process.poll() is None and time.monotonic() < deadline:
            for job_id, comment, state in squeue(cluster):
                if state in ("PENDING", "RUNNING", "COMPLETING"):
                    seen.add(job_id)
                if cancelled is None and state == "RUNNING" and comment.startswith("rule_simulate_"):
                    cancelled = job_id
                    cluster.run("scancel", job_id)
            time.sleep(0.3)
        if process.poll() is None:
            process.kill()
        process.wait()
    log = (workdir / "snakemake.out").read_text()
    assert process.returncode == 0, log[-4000:]

    # every simulation job went through Slurm; the cancelled one was reported and resubmitted
    submitted = SUBMITTED.findall(log)
    assert cancelled is not None, "no simulation job was seen running"
    assert f"SLURM-job '{cancelled}' failed, SLURM status is: 'CANCELLED'" in log
    assert "Trying to restart job" in log
    # one Slurm job per planned simulation job (the plan packs the cases into lane batches: their
    # number follows from the batch size and the cores, each job writes its log), one retried
    jobs = sorted((workdir / "results" / "logs" / "simulate").glob("*.log"))
    assert len(jobs) >= 2, jobs  # the cancelled job and at least one other
    assert len(submitted) == len(jobs) + 1 and cancelled in submitted, submitted
    assert set(submitted) <= seen, (submitted, seen)
    plugin_logs = {p.stem for p in (workdir / ".snakemake" / "slurm_logs").rglob("*.log")}
    assert set(submitted) <= plugin_logs

    # each case's run record names the Slurm job that wrote it (one of the submitted, never the cancelled)
    writers = {json.loads((workdir / f"{case}.json").read_text())["tracking"]["row"]["slurm_job_id"] for case in CASES}
    assert writers <= set(submitted) - {cancelled} and len(writers) == len(jobs)

    # the same bytes as the local run
    wf.assert_identical({t: wf.data_variables(workdir / t) for t in TARGETS if t.endswith(".nc")},
                        {t: wf.data_variables(local / t) for t in TARGETS if t.endswith(".nc")})

    # the head node loaded the runs (with their Slurm job ids) into the store
    runs = Store(workdir / "results" / "tracking.sqlite").runs()
    assert {run["slurm_job_id"] for run in runs if run["status"] == "ok"} == writers

    rerun = subprocess.run(command, capture_output=True, text=True, env=env, timeout=wf.TIMEOUT_S)
    assert rerun.returncode == 0, rerun.stderr[-3000:]
    assert "Nothing to be done" in rerun.stdout + rerun.stderr
    assert not SUBMITTED.findall(rerun.stdout + rerun.stderr)
