"""The Snakemake workflow end to end on a small configuration (in a temporary folder)."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest
import xarray as xr
import yaml

import helpers.workflow as wf
from helpers import REPO_ROOT


def snakemake(workdir: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([*wf.SNAKEMAKE, "-s", str(REPO_ROOT / "Snakefile"), "--directory", str(workdir), *args],
                          capture_output=True, text=True, timeout=600)


def small_config(tmp_path: Path, **changes) -> Path:
    config = yaml.safe_load((REPO_ROOT / "config" / "config.yaml").read_text())
    config.update({"designs": ["ideal_10"], "speeds_rpm": [6000], "results_dir": "results", **changes})
    path = tmp_path / "small.yaml"
    path.write_text(yaml.safe_dump(config))
    return path


def test_dry_run_of_the_full_reproduction(tmp_path):
    done = snakemake(tmp_path, "-n")
    assert done.returncode == 0, done.stderr
    assert "simulate_thesis_f32int_19p_0" in done.stdout + done.stderr


@pytest.mark.slow
def test_small_workflow_writes_one_file_per_case(tmp_path_factory):
    """The shared small run (helpers.workflow.reference): a case file per fidelity and speed, with
    the configured window length (n_samples of the small configuration's fidelities file)."""
    workdir, _ = wf.reference(tmp_path_factory)
    fidelities = yaml.safe_load((workdir / "fidelities.yaml").read_text())
    for target in wf.TARGETS:
        fidelity = target.split("/")[2]
        with xr.open_dataset(workdir / target) as ds:
            assert ds.sizes["sample"] == fidelities[fidelity]["solver"]["n_samples"] == wf.SMALL_SAMPLES
            assert ds.attrs["fidelity"] == fidelity
            assert ds.attrs["status"] == "ok"


@pytest.mark.parametrize("changes, fragment", [
    ({"designs": ["ideal_7"]}, "ideal_7"),
    ({"speeds_rpm": [-1500]}, "speeds_rpm"),
])
def test_bad_config_stops_before_any_job(tmp_path, changes, fragment):
    done = snakemake(tmp_path, "-j2", "--configfile", str(small_config(tmp_path, **changes)))
    assert done.returncode != 0
    assert fragment in done.stderr + done.stdout
    assert not (tmp_path / "results").exists()
