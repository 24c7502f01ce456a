"""The run crate of a small workflow (helpers.workflow.reference): what it records, and
roc-validator's verdict on it, offline (provenance_validation).

Every profile the crate declares that the validator implements is checked at REQUIRED and
RECOMMENDED level (one validation at RECOMMENDED, which runs the REQUIRED checks too:
provenance_validation.EVERY_LEVEL). One RECOMMENDED check cannot pass for any workflow without a public web
address: Process Run Crate 0.5 asks that every SoftwareApplication, SoftwareSourceCode and
ComputationalWorkflow have an absolute http(s) URI as its id (``process-run-crate-0.5_5.1``),
and the main workflow is the crate's own Snakefile (a relative id, as Workflow RO-Crate
requires of the main workflow file) and each rule a tool of it. That check is the only one
allowed to report, and only for those entities.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
import zipfile
from pathlib import Path

import pytest
from provenance_validation import EVERY_LEVEL, declared_profiles, issues, metadata_of

from helpers import workflow
from thesis_repro.errors import ProvenanceError
from thesis_repro.provenance import project
from thesis_repro.provenance.run_crate import CONFIGURATION_FILE, build_run_crate, locked_versions

#: The check that no crate of a workflow without a web address passes (module docstring).
NO_WEB_ADDRESS = "process-run-crate-0.5_5.1"


def entities(metadata: dict) -> dict[str, dict]:
    return {entity["@id"]: entity for entity in metadata["@graph"]}


def assert_valid(crate, cache) -> dict[str, list[str]]:
    """Zero issues at both levels (REQUIRED and RECOMMENDED: one validation at
    :data:`provenance_validation.EVERY_LEVEL`) for every declared profile (but NO_WEB_ADDRESS);
    each profile checked, with every issue its validation reported (the tolerated ones)."""
    metadata = metadata_of(crate) if crate.is_dir() else json.loads(
        zipfile.ZipFile(crate).read(project.METADATA_FILE))
    reported = {}
    for profile in declared_profiles(metadata):
        reported[profile] = issues(crate, profile, EVERY_LEVEL, cache)
        found = [line for line in reported[profile] if NO_WEB_ADDRESS not in line]
        assert not found, f"{profile} at {EVERY_LEVEL} (and REQUIRED):\n" + "\n".join(found)
    return reported


def test_the_crate_declares_and_passes_every_run_crate_profile(small_run, validator_cache):
    summary = build_run_crate(small_run / "results")
    assert summary.path == (small_run / "results").resolve()
    reported = assert_valid(small_run / "results", validator_cache)
    assert list(reported) == ["process-run-crate-0.5", "provenance-run-crate-0.5", "ro-crate-1.1",
                              "workflow-ro-crate-1.0", "workflow-run-crate-0.5"]
    # the one tolerated check reports exactly the tools: the rules, and the main workflow as a
    # SoftwareSourceCode and as a ComputationalWorkflow
    graph = entities(metadata_of(small_run / "results"))
    tools = [e for e in graph.values() if e.get("@type") == "SoftwareApplication" and e["@id"].startswith("#")]
    reported = reported["process-run-crate-0.5"]  # its RECOMMENDED validation, as assert_valid ran it
    assert len(reported) == len(tools) + 2 and all(NO_WEB_ADDRESS in line for line in reported)


def test_every_output_file_has_its_size_and_sha256(small_run):
    build_run_crate(small_run / "results")
    results = small_run / "results"
    graph = entities(metadata_of(results))
    outputs = [p for p in results.rglob("*") if p.is_file() and p.relative_to(results).parts[0] not in
               ("workflow", "tracking") and p.name not in ("tracking.sqlite", "ro-crate-metadata.json", "README.md")]
    expected = {target.removeprefix("results/") for target in workflow.TARGETS + workflow.RECORDS}
    logs = list((results / "logs" / "simulate").glob("*.log"))
    assert logs and expected | {log.relative_to(results).as_posix() for log in logs} <= \
        {p.relative_to(results).as_posix() for p in outputs}  # the cases, their records, the jobs' logs
    for path in outputs:
        entity = graph[path.relative_to(results).as_posix()]
        assert entity["contentSize"] == str(path.stat().st_size)
        assert entity["sha256"] == hashlib.sha256(path.read_bytes()).hexdigest(), path


def test_one_action_per_job_with_its_rule_times_and_cases(small_run):
    build_run_crate(small_run / "results")
    graph = entities(metadata_of(small_run / "results"))
    jobs = [e for e in graph.values() if e["@id"].startswith("#job-")]
    # one action per simulation job the plan made (each writes its log; lane batches of one fidelity)
    assert len(jobs) == len(list((small_run / "results" / "logs" / "simulate").glob("*.log"))) >= 1
    written = set()
    for job in jobs:
        rule = graph[job["instrument"]["@id"]]["name"]
        assert rule.startswith("simulate_") and job["name"].endswith(f"rule {rule}")
        assert job["startTime"] < job["endTime"]
        fidelity = rule.split("_")[1]
        results = {r["@id"] for r in job["result"]}
        cases = sorted(r for r in results if r.endswith(".nc"))
        assert cases and results == {c for case in cases for c in (case, case.replace(".nc", ".json"))}
        for case in cases:
            assert case.startswith(f"runs/{fidelity}/ideal_10/")
            assert f"ideal_10 {Path(case).stem} rev/min ({fidelity}, ok)" in job["description"]
        written |= results
    assert written == {target.removeprefix("results/") for target in workflow.TARGETS + workflow.RECORDS}
    # each job is orchestrated by a ControlAction of its rule's step, all by one OrganizeAction
    controls = [e for e in graph.values() if e.get("@type") == "ControlAction"]
    assert sorted(c["object"]["@id"] for c in controls) == sorted(j["@id"] for j in jobs)
    assert graph["#orchestration"]["instrument"]["@id"].startswith("https://pypi.org/project/snakemake/")


def test_configuration_software_host_and_diff_are_recorded(small_run):
    build_run_crate(small_run / "results")
    results = small_run / "results"
    graph = entities(metadata_of(results))
    invocation = json.loads(next((results / "tracking" / "invocations").glob("*.json")).read_text())
    configuration = results / CONFIGURATION_FILE
    assert hashlib.sha256(configuration.read_bytes()).hexdigest() == invocation["config_hash"]
    assert json.loads(configuration.read_text())["designs"] == ["ideal_10"]
    locked = locked_versions(project.REPOSITORY_ROOT / "requirements.lock")
    software = {e["name"]: e["softwareVersion"] for e in graph.values()
                if e["@id"].startswith("https://pypi.org/project/")}
    assert software == locked and software["numba"] == locked["numba"]
    run = next(e for e in graph.values() if e["@id"].startswith("#run-"))
    assert json.loads(invocation["host"])["hostname"] in run["location"]
    assert graph["#diff-summary"]["value"].startswith("no diff")  # the small run stops before the diff


def test_a_recorded_hash_is_reused_only_while_the_record_is_newer(small_run):
    results = small_run / "results"
    assert build_run_crate(results).recorded_hashes == 6
    case = results / "runs" / "thesis" / "ideal_10" / "5000.nc"
    later = time.time() + 10
    os.utime(case, (later, later))  # an altered case file is newer than its record: hashed again
    assert build_run_crate(results).recorded_hashes == 5


def test_a_packed_zip_and_a_crate_referring_by_file_uri_validate(small_run, tmp_path, validator_cache):
    packed = build_run_crate(small_run / "results", tmp_path / "run.zip", include_data=True).path
    with zipfile.ZipFile(packed) as archive:
        assert "runs/thesis/ideal_10/5000.nc" in archive.namelist()
    assert_valid(packed, validator_cache)
    referring = build_run_crate(small_run / "results", tmp_path / "elsewhere").path
    assert not (referring / "runs").exists()
    graph = entities(metadata_of(referring))
    assert any(key.startswith("file://") and key.endswith("runs/thesis/ideal_10/5000.nc") for key in graph)
    assert_valid(referring, validator_cache)


def test_a_broken_reference_is_reported(small_run, validator_cache):
    build_run_crate(small_run / "results")
    (small_run / "results" / "runs" / "thesis" / "ideal_10" / "5000.json").unlink()
    found = issues(small_run / "results", "ro-crate-1.1", "REQUIRED", validator_cache)
    assert any("runs/thesis/ideal_10/5000.json" in line for line in found), found
    # the REQUIRED issue is among the RECOMMENDED validation's too: assert_valid's one level sees it
    found = issues(small_run / "results", "ro-crate-1.1", EVERY_LEVEL, validator_cache)
    assert any("runs/thesis/ideal_10/5000.json" in line for line in found), found


@pytest.mark.parametrize("damage, message", [
    (lambda run: (run / "results" / "tracking").rename(run / "gone"), "no workflow invocation recorded"),
    (lambda run: (run / ".snakemake").rename(run / "gone"), "no Snakemake job metadata"),
    (lambda run: (run / "results" / "runs").rename(run / "gone"), "not a results directory of thesis-repro"),
])
def test_results_that_cannot_be_described_are_refused_in_one_line(small_run, damage, message):
    damage(small_run)
    with pytest.raises(ProvenanceError, match=message):
        build_run_crate(small_run / "results", workdir=small_run)
    assert not (small_run / "results" / project.METADATA_FILE).exists()
