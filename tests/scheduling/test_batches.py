"""The workflow's simulation jobs: every case once, in batches of one fidelity and speed."""

from __future__ import annotations

import copy
from collections import Counter

import pytest

from thesis_repro.errors import ConfigError
from thesis_repro.scheduling import batch_named, batch_runtime_minutes, case_batches, workflow_cases
from thesis_repro.solver.inputs import trajectory_key
from thesis_repro.studies.settings import load_report_settings


@pytest.fixture(scope="module")
def cases():
    from thesis_repro.config.loader import load_config

    config = load_config()
    return workflow_cases(config, load_report_settings(config))


def test_every_case_of_the_workflow_is_listed_once(cases, project_config):
    files = list(cases.cases)
    plain = [f for f in files if f.startswith("runs/") and f.count("/") == 3]
    assert len(plain) == len(project_config["designs"]) * len(project_config["speeds_rpm"]) * 2
    assert set(cases.run_plan.variants) <= set(files)
    ablation = [f for f in files if f.startswith("ablation/")]
    assert ablation and sorted(ablation) == sorted(f for s in cases.ablation_plans for f in cases.ablation_files(s))


def test_a_batch_holds_the_cases_of_one_fidelity_and_speed(cases):
    batches = case_batches(cases.cases, max_cases=10_000)
    assert Counter(f for b in batches for f in b.files) == Counter(list(cases.cases))  # every case once
    keys = [(b.fidelity, b.rpm) for b in batches]
    assert len(keys) == len(set(keys)) == 2 * 10  # one job per fidelity and speed when nothing is split
    for batch in batches:
        assert {(cases.cases[f]["fidelity"], float(cases.cases[f]["rpm"])) for f in batch.files} == \
            {(batch.fidelity, batch.rpm)}
        designs = {cases.cases[f]["design"] for f in batch.files}
        assert len(designs) > 1  # designs, variants and ablation cases together


def _trajectories(cases) -> dict[str, list[str]]:
    """Case files by trajectory (cases differing only in their output window)."""
    by_key: dict[str, list[str]] = {}
    for file, case in cases.cases.items():
        by_key.setdefault(trajectory_key(case), []).append(file)
    return by_key


def test_a_large_group_is_split_into_about_equal_parts_with_one_fingerprint(cases):
    trajectories = _trajectories(cases)
    widest = max(len(files) for files in trajectories.values())
    assert widest >= 3  # the published tables' window variants share trajectories (else the test is empty)
    whole = {(b.fidelity, b.rpm): b for b in case_batches(cases.cases, max_cases=10_000)}
    split = case_batches(cases.cases, max_cases=7)
    assert all(len(b.files) < 7 + widest for b in split)
    for key, batch in whole.items():
        parts = [b for b in split if (b.fidelity, b.rpm) == key]
        assert sorted(f for p in parts for f in p.files) == sorted(batch.files)
        assert len(parts) > 1 and max(len(p.files) for p in parts) - min(len(p.files) for p in parts) <= 2 * widest
        assert {p.fingerprint for p in parts} == {batch.fingerprint}  # another batch size re-runs nothing
        assert len({p.name for p in parts}) == len(parts)


def test_no_trajectory_is_split_between_two_jobs(cases):
    trajectories = _trajectories(cases)
    for max_cases in (1, 5, 7, 24):
        job_of = {f: b.name for b in case_batches(cases.cases, max_cases=max_cases) for f in b.files}
        assert all(len({job_of[f] for f in files}) == 1 for files in trajectories.values()), max_cases
    # one trajectory a job at the smallest size: fewer jobs than cases, as many as trajectories
    assert len(case_batches(cases.cases, max_cases=1)) == len(trajectories) < len(cases.cases)


def test_a_changed_case_changes_only_its_groups_fingerprint(cases):
    before = {b.name: b.fingerprint for b in case_batches(cases.cases, max_cases=64)}
    changed = copy.deepcopy(cases.cases)
    file = next(f for f, c in changed.items() if c["fidelity"] == "corrected" and c["rpm"] == 3000)
    changed[file]["solver"]["t_skip"] += 0.1
    after = {b.name: b.fingerprint for b in case_batches(changed, max_cases=64)}
    assert [name for name in before if before[name] != after[name]] == ["simulate_corrected_3000_0"]


def test_batches_are_found_by_their_rule_name_and_sized_by_their_steps(cases):
    batches = case_batches(cases.cases, max_cases=64)
    batch = batch_named(batches, "simulate_thesis_1500_0")
    assert batch.fidelity == "thesis" and batch.rpm == 1500
    assert batch_runtime_minutes(batch) >= 5
    assert batch_runtime_minutes(batch._replace(steps=batch.steps * 10)) > batch_runtime_minutes(batch)
    with pytest.raises(ConfigError, match="no simulation job 'simulate_thesis_1234_0'"):
        batch_named(batches, "simulate_thesis_1234_0")
    with pytest.raises(ConfigError, match="max_cases_per_job"):
        case_batches(cases.cases, max_cases=0)
