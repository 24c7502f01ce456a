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


def test_small_workflow_writes_one_file_per_case(tmp_path):
    done = snakemake(tmp_path, "-j2", "--configfile", str(small_config(tmp_path)))
    assert done.returncode == 0, done.stderr
    for fidelity in ("thesis", "corrected"):
        path = tmp_path / "results" / "runs" / fidelity / "ideal_10" / "6000.nc"
        with xr.open_dataset(path) as ds:
            assert ds.sizes["sample"] == 4096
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


def test_a_new_design_is_a_config_entry(tmp_path):
    """A design of an existing type, defined only in a user's designs file holding just that design (it
    adds to the shipped designs, which the published runs still find), runs end to end."""
    designs = {"flywheel_light": {"type": "flywheel", "title": "Light flywheel", "ODF": 7.0, "IDF": 0.0, "Lf": 1.0}}
    designs_file = tmp_path / "designs.yaml"
    designs_file.write_text(yaml.safe_dump(designs))
    config = small_config(tmp_path, designs=["flywheel_light"], designs_file=str(designs_file))
    done = snakemake(tmp_path, "-j2", "--configfile", str(config))
    assert done.returncode == 0, done.stderr
    for fidelity in ("thesis", "corrected"):
        with xr.open_dataset(tmp_path / "results" / "runs" / fidelity / "flywheel_light" / "6000.nc") as ds:
            assert ds.attrs["design_type"] == "flywheel"
            assert ds.attrs["design_ODF"] == 7.0
