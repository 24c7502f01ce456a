"""The NetCDF files are CF-1.8: IOOS compliance-checker (``-t cf:1.8``) reports no error.

Checked on a ``thesis-repro simulate`` output and on a design table written from it; the
negative control is a file with the four errors of the first release (int64 variable,
_FillValue on a coordinate, standard_name time with units "s"), which the checker must flag.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr
from compliance_checker.runner import CheckSuite, ComplianceChecker

from thesis_repro.cli.main import main
from thesis_repro.reproduction.band_tables import run_statistics, write_design_table

CheckSuite.load_all_available_checkers()


def cf_errors(path, tmp_path) -> list[str]:
    """The checker's high-priority (error) findings for ``path``, one line each."""
    report = tmp_path / f"{path.name}.cf.json"
    ComplianceChecker.run_checker(str(path), ["cf:1.8"], 0, "normal", output_filename=str(report),
                                  output_format="json")
    results = json.loads(report.read_text())["cf:1.8"]
    return [f"{item['name']}: {message}" for item in results["high_priorities"]
            if item["value"][0] < item["value"][1] for message in item["msgs"] or ["(no message)"]]


@pytest.fixture(scope="module")
def case_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("cf") / "roller_1_6000.nc"  # a design with an extra DOF
    assert main(["simulate", "roller_1", "--rpm", "6000", "--set", "n_samples=64", "-o", str(path)]) == 0
    return path


def test_a_simulate_output_is_cf_1_8(case_file, tmp_path):
    assert cf_errors(case_file, tmp_path) == []
    with xr.open_dataset(case_file) as ds:
        assert ds.attrs["Conventions"] == "CF-1.8"
        assert "simulated" in ds.attrs["history"] and "thesis-repro" in ds.attrs["history"]
        assert "Pope (1997)" in ds.attrs["source"]
        assert ds.attrs["version_thesis_repro"] and "version_thesis-repro" not in ds.attrs
        assert ds["time"].attrs["units"] == "s" and "standard_name" not in ds["time"].attrs  # elapsed time
    with xr.open_dataset(case_file, decode_cf=False) as raw:
        assert "_FillValue" not in raw["time"].attrs and raw["step"].dtype == np.int32


def test_a_table_file_is_cf_1_8(case_file, tmp_path):
    stats = run_statistics(case_file, file="runs/thesis/roller_1/6000.nc")
    _, _, table = write_design_table([stats], tmp_path / "tables", "roller_1")
    assert cf_errors(table, tmp_path) == []
    with xr.open_dataset(table) as ds:
        assert ds.attrs["Conventions"] == "CF-1.8" and ds.attrs["history"] and ds.attrs["source"]


def test_the_checker_finds_the_errors_of_the_first_release(tmp_path):
    """Negative control: the old layout fails the same check."""
    path = tmp_path / "old.nc"
    xr.Dataset(
        {"displacement": (("time",), np.zeros(4, dtype=np.float32), {"units": "in", "long_name": "displacement"})},
        coords={"time": ("time", np.arange(4.0), {"units": "s", "standard_name": "time"}),
                "step": ("time", np.arange(4, dtype=np.int64), {"units": "1", "long_name": "step"})},
        attrs={"Conventions": "CF-1.8"},
    ).to_netcdf(path)
    errors = "\n".join(cf_errors(path, tmp_path))
    assert "int64" in errors and "_FillValue" in errors and "since" in errors
