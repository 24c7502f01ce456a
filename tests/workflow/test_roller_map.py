"""A coarse roller map (2 x 2 grid, two speeds, one fidelity, short runs) runs as config only."""

from __future__ import annotations

import csv

import pytest
import xarray as xr

import helpers.workflow as wf

pytestmark = pytest.mark.slow

GRID = {"base": "roller_1", "name": "map", "parameters": {"ODR": [0.748, 0.744], "viscous": [145.0e-6, 400.0e-6]}}


def test_a_coarse_roller_map_runs_through_the_workflow(tmp_path):
    wf.small_config(tmp_path, designs=["free_end"], design_grid=GRID, speeds_rpm=[6000, 5000],
                    fidelities=["thesis"])
    designs = [f"map_{i}_{j}" for i in range(2) for j in range(2)]
    tables = [f"results/tables/thesis/{design}.csv" for design in designs]
    done = wf.run(tmp_path, "-j2", targets=tables)
    assert done.returncode == 0, done.stderr[-3000:]
    for i, odr in enumerate(GRID["parameters"]["ODR"]):
        for j, viscous in enumerate(GRID["parameters"]["viscous"]):
            with xr.open_dataset(tmp_path / f"results/runs/thesis/map_{i}_{j}/5000.nc") as case:
                assert (case.attrs["design_ODR"], case.attrs["design_viscous"]) == (odr, viscous)
                assert case.attrs["status"] == "ok"
    rows = [list(csv.DictReader((tmp_path / table).open())) for table in tables]
    assert all(len(table) == 2 for table in rows)  # the two speeds
    statistics = {tuple(row["sum_19"] for row in table) for table in rows}
    assert len(statistics) == 4  # four designs, four different results (the grid reached the model)
