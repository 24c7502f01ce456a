"""The same configuration gives bit-identical data: on a rerun, and between -j1 and -j2.

One run checks both: a copy of the shared ``-j2`` run (helpers.workflow.reference) rerun with
``--forceall -j1`` gives the same bytes as the ``-j2`` run, and its tracking store then holds
every case twice with the same configuration and data hash. (A copy, so that the shared run's
store keeps its one invocation for the other tests.)
"""

from __future__ import annotations

import shutil

import pytest

import helpers.workflow as wf
from thesis_repro.storage.tracking import Store

pytestmark = pytest.mark.slow


def test_a_rerun_one_job_at_a_time_gives_the_bit_identical_data_of_two_at_once(tmp_path, tmp_path_factory):
    reference_dir, two_at_once = wf.reference(tmp_path_factory)
    workdir = tmp_path / "rerun"
    shutil.copytree(reference_dir, workdir, ignore=shutil.ignore_patterns(".snakemake"))
    done = wf.run(workdir, "-j1", "--forceall")
    assert done.returncode == 0, done.stderr[-3000:]
    wf.assert_identical(wf.results(workdir), two_at_once)

    # the tracking store saw every case twice, with the same configuration and data hash
    runs = Store(workdir / "results" / "tracking.sqlite").runs(status="ok")
    by_case: dict[tuple, list[dict]] = {}
    for run in runs:
        by_case.setdefault((run["fidelity"], run["rpm"]), []).append(run)
    assert len(by_case) == len(wf.TARGETS)
    for case, pair in by_case.items():
        assert len(pair) >= 2, case
        assert len({run["config_hash"] for run in pair}) == 1, case
        assert len({run["data_sha256"] for run in pair}) == 1, case
        assert len({tuple(sorted(run["metrics"].items())) for run in pair}) == 1, case


def test_identical_data_means_identical_bytes_not_just_close():
    """The comparison used above fails on a one-ulp change (it can fail)."""
    import numpy as np

    a = {"x.nc": {"displacement": np.array([1.0, 2.0], dtype=np.float32)}}
    b = {"x.nc": {"displacement": np.nextafter(a["x.nc"]["displacement"], np.float32(3))}}
    with pytest.raises(AssertionError, match="displacement differs"):
        wf.assert_identical(b, a)
