"""The workflow's simulation jobs: every case once, in full lane batches of one kernel family."""

from __future__ import annotations

import copy
from collections import Counter

import pytest

from thesis_repro.errors import ConfigError
from thesis_repro.scheduling import batch_named, batch_runtime_minutes, case_batches, workflow_cases
from thesis_repro.solver import batch
from thesis_repro.solver.kernel import spec_hash
from thesis_repro.studies.settings import load_report_settings


@pytest.fixture(scope="module")
def cases():
    from thesis_repro.config.loader import load_config

    config = load_config()
    return workflow_cases(config, load_report_settings(config))


@pytest.fixture(scope="module")
def jobs(cases):
    return case_batches(cases.cases, max_cases=64, cores=2)


def test_every_case_of_the_workflow_is_listed_once(cases, project_config):
    files = list(cases.cases)
    plain = [f for f in files if f.startswith("runs/") and f.count("/") == 3]
    assert len(plain) == len(project_config.designs) * len(project_config.speeds_rpm) * 2
    assert set(cases.run_plan.variants) <= set(files)
    ablation = [f for f in files if f.startswith("ablation/")]
    assert ablation and sorted(ablation) == sorted(f for s in cases.ablation_plans for f in cases.ablation_files(s))


def _trajectories(cases) -> dict[str, list[str]]:
    """Case files by trajectory (cases differing only in their output window)."""
    by_key: dict[str, list[str]] = {}
    for file, case in cases.cases.items():
        by_key.setdefault(case.trajectory_key, []).append(file)
    return by_key


def test_a_job_runs_full_lane_batches_of_one_family_across_speeds_and_designs(cases, jobs):
    assert Counter(f for job in jobs for f in job.files) == Counter(list(cases.cases))  # every case once
    trajectory_of = {f: key for key, files in _trajectories(cases).items() for f in files}
    for job in jobs:
        assert list(job.plan.cases) == list(job.files) == [f for b in job.plan.batches for f in b.files]
        assert all(job.plan.cases[f] is cases.cases[f] for f in job.files)
        assert len({spec_hash(b.spec) for b in job.plan.batches}) == 1  # one kernel a job
    # packed across speeds and designs: the full reproduction has at most 6 kernel families
    specs = {spec_hash(b.spec): b.spec for job in jobs for b in job.plan.batches}
    assert len(specs) <= 6
    speeds = [{float(cases.cases[f].rpm) for f in b.files} for job in jobs for b in job.plan.batches]
    assert max(map(len, speeds)) > 1
    # no lane alone or in a near-empty batch: at least half the kernel's lanes, unless the
    # batch holds every lane of its time base (the ablation's six-lane variants)
    planned, _ = batch.plan(list(cases.cases.values()))
    groups = Counter((spec_hash(b.spec), b.lanes[0].inputs.time_base) for b in planned for _ in b.lanes)
    for item in planned:
        assert len(item.lanes) >= item.spec.lanes // 2 or \
            groups[(spec_hash(item.spec), item.lanes[0].inputs.time_base)] == len(item.lanes)
    # the jobs run exactly these batches, lane for lane
    files = list(cases.cases)
    assert sorted(tuple(sorted(b.files)) for job in jobs for b in job.plan.batches) == sorted(
        tuple(sorted(files[m] for lane in b.lanes for m in lane.members)) for b in planned)
    assert all(len({trajectory_of[f] for f in b.files}) <= b.spec.lanes for job in jobs for b in job.plan.batches)
    # a lane is a trajectory: its windows (the published tables' t_skip variants) integrated once
    assert sum(len(b.lanes) for b in planned) == len(set(trajectory_of.values())) < len(files)


def test_no_trajectory_is_split_between_two_jobs(cases):
    trajectories = _trajectories(cases)
    for max_cases, cores in ((1, 2), (7, 2), (24, 2), (64, 1), (64, 8)):
        job_of = {f: b.name for b in case_batches(cases.cases, max_cases=max_cases, cores=cores) for f in b.files}
        assert all(len({job_of[f] for f in files}) == 1 for files in trajectories.values()), max_cases
        assert len(job_of) == len(cases.cases)


def test_the_job_count_follows_the_cores_and_the_batch_size(cases, jobs):
    assert 2 * 2 <= len(jobs) <= 2 * 2 + 8  # about 2 x cores, at least one a family
    more = case_batches(cases.cases, max_cases=64, cores=8)
    assert len(more) > len(jobs)
    small = case_batches(cases.cases, max_cases=24, cores=2)
    assert len(small) > len(jobs)
    one = case_batches(cases.cases, max_cases=10_000, cores=1)
    assert len(one) <= len(jobs)
    names = [job.name for job in more]
    assert len(set(names)) == len(names)


def test_a_changed_case_changes_only_its_familys_fingerprint(cases, jobs):
    before = {b.name: b.fingerprint for b in jobs}
    changed = copy.deepcopy(cases.cases)
    file = next(f for f, c in changed.items() if c.fidelity == "corrected" and c.rpm == 3000)
    changed[file].solver["t_skip"] += 0.1
    after = {b.name: b.fingerprint for b in case_batches(changed, max_cases=64, cores=2)}
    assert {name for name in before if before[name] != after[name]} == {
        job.name for job in jobs if job.name.startswith("simulate_corrected_")}
    # another batch size or core count (another profile) re-runs nothing: the fingerprints of
    # a family stay
    fingerprints = {b.fingerprint for b in jobs}
    assert {b.fingerprint for b in case_batches(cases.cases, max_cases=7, cores=5)} == fingerprints


def test_batches_are_found_by_their_rule_name_and_sized_by_their_steps(cases, jobs):
    batch = batch_named(jobs, "simulate_thesis_f32int_19p_0")
    assert batch.fidelity == "thesis"
    assert batch_runtime_minutes(batch) >= 5
    assert batch_runtime_minutes(batch._replace(steps=batch.steps * 10)) > batch_runtime_minutes(batch)
    with pytest.raises(ConfigError, match="no simulation job 'simulate_thesis_1234_0'"):
        batch_named(jobs, "simulate_thesis_1234_0")
    with pytest.raises(ConfigError, match="max_cases_per_job"):
        case_batches(cases.cases, max_cases=0)
