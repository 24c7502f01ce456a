"""The metadata of a case file as written to disk: every variable's units and long name, and the
global provenance attributes.

The expected metadata is one table, :data:`VARIABLES` and :data:`PROVENANCE_KEYS`, so that a
deliberate change of the file format (issue 11: CF compliance drops ``standard_name: time``
and renames attributes such as ``version_thesis-repro``) is one edit here.
"""

from __future__ import annotations

import copy
import json
import re
import subprocess

import numpy as np
import pytest
import xarray as xr

from helpers import assert_git_commit
from thesis_repro.config.case import case_config
from thesis_repro.solver.simulate import simulate
from thesis_repro.storage.netcdf import result_dataset, write_atomic
from thesis_repro.storage.provenance import SOURCE_DIR, TRACKED_PACKAGES

#: name -> (units, long name, other attributes) of every variable and coordinate of a case file.
VARIABLES = {
    "displacement": ("in", "vertical displacement of the mass point", {}),
    "rotation": ("rad", "rotation (slope) of the mass point", {}),
    "listing_time": ("s", "time variable T of the program at the sample", {}),
    "absorber_rotation": ("rad", "rotation of the absorber's extra degrees of freedom", {}),
    "time": ("s", "time since start, t = step * dt", {}),  # elapsed model time: no standard_name (CF-1.8)
    "point": ("1", "mass point number (1 = pulley end)", {}),
    "step": ("1", "RK4 step number of the sample", {}),
}
#: Global attributes that every file carries (the provenance of a result).
PROVENANCE_KEYS = ("Conventions", "format_version", "design", "design_type", "rpm", "rpm_units", "fidelity",
                   "status", "n_steps", "wall_time_s", "us_per_step", "config_hash", "config_json", "created",
                   "source", "code_git_commit", "code_git_dirty", "host_hostname", "host_platform",
                   "host_cpu_count", *(f"version_{name.replace('-', '_')}" for name in (*TRACKED_PACKAGES, "python")))


@pytest.fixture(scope="module")
def roller_file(tmp_path_factory, project_config):
    """A short corrected roller case (it has the absorber's extra DOF), written and read back."""
    case = copy.deepcopy(case_config(project_config, "roller_1", 6000, "corrected"))
    case.solver.update(revolutions=2, n_samples=64)
    path = write_atomic(result_dataset(simulate(case), case), tmp_path_factory.mktemp("nc") / "roller.nc")
    with xr.open_dataset(path) as dataset:
        yield case, dataset.load()


@pytest.fixture(scope="module")
def thesis_file(tmp_path_factory, project_config):
    """A short thesis-fidelity case, whose listing clock drifts (0.953674 × real time)."""
    case = copy.deepcopy(case_config(project_config, "ideal_10", 6000, "thesis"))
    case.solver["n_samples"] = 64
    path = write_atomic(result_dataset(simulate(case), case), tmp_path_factory.mktemp("nc") / "ideal.nc")
    with xr.open_dataset(path) as dataset:
        yield case, dataset.load()


def test_the_time_coordinate_is_the_true_time_not_the_listing_clock(thesis_file):
    """t = step × dt [s]; the listing's T beside it runs at 0.953674 of it (thesis fidelity)."""
    _, dataset = thesis_file
    step = dataset["step"].values
    assert np.allclose(dataset["time"].values, step * 1e-6, rtol=1e-15, atol=0)
    drift = np.diff(dataset["listing_time"].values.astype(np.float64)) / np.diff(dataset["time"].values)
    assert np.allclose(drift, 400 * 2.0 ** -21 / 200e-6, rtol=1e-12)  # 0.953674: 200 steps of T += 2^-21 s x 2


def test_every_variable_has_its_units_and_long_name(roller_file):
    _, dataset = roller_file
    names = set(dataset.variables) - {"absorber_dof"}
    assert names == set(VARIABLES)
    for name, (units, long_name, other) in VARIABLES.items():
        attrs = dataset[name].attrs
        assert (attrs.get("units"), attrs.get("long_name")) == (units, long_name), name
        for key, value in other.items():
            assert attrs.get(key) == value, (name, key)


def test_dimensions_and_values_match_the_run(roller_file):
    case, dataset = roller_file
    assert dataset["displacement"].dims == dataset["rotation"].dims == ("sample", "point")
    assert dataset["absorber_rotation"].dims == ("sample", "absorber_dof")
    assert list(dataset["absorber_dof"].values) == ["roller"]
    assert list(dataset["point"].values) == list(range(1, 20))
    step = dataset["step"].values
    assert np.array_equal(np.diff(step), np.full(63, 200))
    assert np.allclose(dataset["time"].values, step * 1e-6, rtol=0, atol=1e-15)  # t = step × dt [s]
    assert step[-1] == 20000 == dataset.attrs["n_steps"]          # the last sample at 2 rev of 6000 rev/min


def test_provenance_attributes(roller_file):
    case, dataset = roller_file
    attrs = dataset.attrs
    missing = [key for key in PROVENANCE_KEYS if key not in attrs]
    assert not missing
    assert json.loads(attrs["config_json"]) == json.loads(json.dumps(case.to_dict()))
    assert re.fullmatch(r"[0-9a-f]{64}", attrs["config_hash"])
    assert (attrs["design"], attrs["design_type"], attrs["fidelity"], attrs["rpm"]) == \
        ("roller_1", "roller", "corrected", 6000.0)
    for key, value in case.switches.items():
        assert attrs[f"switch_{key}"] == (int(value) if isinstance(value, bool) else value), key
    for key, value in case.solver.items():
        assert attrs[f"solver_{key}"] == value, key
    assert attrs["design_ODR"] == case.absorber["ODR"]
    assert attrs["code_git_dirty"] in (0, 1)
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\+00:00", attrs["created"])


def test_the_commit_is_the_checkout_head_or_explicitly_none(roller_file):
    _, dataset = roller_file
    commit = dataset.attrs["code_git_commit"]
    assert_git_commit(commit)
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=SOURCE_DIR, capture_output=True, text=True)
    if head.returncode == 0:
        assert commit == head.stdout.strip()
    else:
        assert commit == "not a git checkout"


@pytest.mark.parametrize("value", ["unknown", "136df1c", "", "136df1c6" * 5 + "x"])
def test_the_commit_check_refuses_fallbacks(value):
    """Negative control of :func:`helpers.assert_git_commit`."""
    with pytest.raises(AssertionError):
        assert_git_commit(value)
