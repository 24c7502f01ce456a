"""Every file a rule reads or writes is declared: the small workflow runs through Snakemake's
file-system storage plugin without a shared file system (``--default-storage-provider fs
--shared-fs-usage none``) and gives the same files as a plain run."""

from __future__ import annotations

import importlib.util
import shutil

import pytest

import helpers.workflow as wf
from thesis_repro.reproduction.band_tables import write_tables
from thesis_repro.storage.tracking import Store

pytestmark = pytest.mark.slow

TABLES = tuple(f"results/tables/{f}/{wf.DESIGN}.{suffix}" for f in wf.FIDELITIES for suffix in ("csv", "peaks.csv"))


@pytest.mark.skipif(importlib.util.find_spec("snakemake_storage_plugin_fs") is None,
                    reason="snakemake-storage-plugin-fs not installed (pip install -e '.[cluster]')")
@pytest.mark.skipif(shutil.which("rsync") is None, reason="rsync not installed (snakemake-storage-plugin-fs needs it)")
def test_the_workflow_runs_through_a_storage_plugin(tmp_path, tmp_path_factory):
    reference_dir, expected = wf.reference(tmp_path_factory)
    wf.small_config(tmp_path)
    store = tmp_path / "store"
    targets = wf.TARGETS + wf.RECORDS + TABLES
    done = wf.run(tmp_path, "-j2", "--default-storage-provider", "fs", "--default-storage-prefix", str(store),
                  "--shared-fs-usage=none", targets=targets)
    assert done.returncode == 0, done.stderr[-3000:]
    assert not (tmp_path / "results" / "runs").exists()  # everything went through the storage
    wf.assert_identical(wf.results(store), expected)
    plain = tmp_path / "plain" / "results"  # the tables of the plain run's case files (the reference is shared)
    shutil.copytree(reference_dir / "results" / "runs", plain / "runs")
    for fidelity in wf.FIDELITIES:
        write_tables(plain, fidelity, {wf.DESIGN: [f"runs/{fidelity}/{wf.DESIGN}/{rpm}.nc" for rpm in wf.SPEEDS]})
    for table in TABLES:
        assert (store / table).read_text() == (plain.parent / table).read_text(), table
    # the head node loaded the jobs' run records from the storage
    runs = Store(store / "results" / "tracking.sqlite").runs()
    assert sorted(run["status"] for run in runs) == ["ok"] * len(wf.TARGETS)
