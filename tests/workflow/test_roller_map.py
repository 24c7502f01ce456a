"""A coarse roller map (2 x 2 grid, three speeds, one fidelity, short runs) runs as config only,
to its tables and its study page (maps over the grid, best design per speed range)."""

from __future__ import annotations

import csv
import json
import re

import numpy as np
import pytest
import xarray as xr

import helpers.workflow as wf

pytestmark = pytest.mark.slow

RANGES = [[4000, 5000], [6000, 6000]]
GRID = {"base": "roller_1", "name": "map", "parameters": {"ODR": [0.748, 0.744], "viscous": [145.0e-6, 400.0e-6]},
        "speed_ranges_rpm": RANGES}
DESIGNS = [f"map_{i}_{j}" for i in range(2) for j in range(2)]


@pytest.fixture(scope="module")
def roller_map(tmp_path_factory):
    """The coarse map's working directory after the workflow built its tables and study page."""
    workdir = tmp_path_factory.mktemp("roller_map")
    # 110 revolutions (1.1-1.65 s): long enough for the free end's published T_skip = 0.9 s window
    # variant (Table 6), which shares the trajectory of its plain run
    wf.small_config(workdir, solver_changes={"revolutions": 110}, designs=["free_end"], design_grid=GRID,
                    speeds_rpm=[6000, 5000, 4000], fidelities=["thesis"], report_file="reports/map/index.html")
    targets = [f"results/tables/thesis/{design}.csv" for design in DESIGNS] + \
        ["reports/map/map.html", "results/study/map.csv", "results/study/map.json"]
    done = wf.run(workdir, "-j2", targets=targets)
    assert done.returncode == 0, done.stderr[-3000:]
    return workdir


def _table(workdir, design) -> dict[float, dict]:
    """A design's plain rows by speed, read from its CSV table (not through the study code; the free
    end's table also holds its published variant runs)."""
    with (workdir / f"results/tables/thesis/{design}.csv").open() as handle:
        return {float(row["rpm"]): row for row in csv.DictReader(handle) if row["variant"] == "plain"}


def _expected_change(workdir, design, speed_range, key) -> float:
    """mean(design) / mean(free_end) - 1 of column ``key`` over the range, by hand from the tables."""
    def mean(name):
        rows = _table(workdir, name)
        return np.mean([float(r[key]) for rpm, r in rows.items() if speed_range[0] <= rpm <= speed_range[1]])
    return mean(design) / mean("free_end") - 1


def test_the_grid_reaches_the_model(roller_map):
    for i, odr in enumerate(GRID["parameters"]["ODR"]):
        for j, viscous in enumerate(GRID["parameters"]["viscous"]):
            with xr.open_dataset(roller_map / f"results/runs/thesis/map_{i}_{j}/5000.nc") as case:
                assert (case.attrs["design_ODR"], case.attrs["design_viscous"]) == (odr, viscous)
                assert case.attrs["status"] == "ok"
    tables = [_table(roller_map, design) for design in DESIGNS]
    assert all(sorted(table) == [4000.0, 5000.0, 6000.0] for table in tables)
    assert len({tuple(row["sum_19"] for row in table.values()) for table in tables}) == 4  # four results


def test_the_study_table_holds_every_design_range_point_and_statistic(roller_map):
    with (roller_map / "results/study/map.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == len(DESIGNS) * len(RANGES) * 2 * 2  # designs x ranges x points x statistics
    for row in rows:
        speed_range = (float(row["rpm_low"]), float(row["rpm_high"]))
        expected = _expected_change(roller_map, row["design"], speed_range, f"{row['statistic']}_{row['point']}")
        assert float(row["change"]) == pytest.approx(expected, rel=1e-12, abs=1e-15)
        assert row["status"] == "ok" and row["n_speeds"] == row["n_range_speeds"]
        i, j = map(int, row["design"].split("_")[1:])
        assert (float(row["ODR"]), float(row["viscous"])) == (GRID["parameters"]["ODR"][i],
                                                            GRID["parameters"]["viscous"][j])
    assert {row["n_range_speeds"] for row in rows} == {"2", "1"}  # 4000-5000 holds two speeds, 6000 one


def test_the_best_design_of_each_range_is_the_lowest_change(roller_map):
    best = json.loads((roller_map / "results/study/map.json").read_text())
    assert best["baseline"] == "free_end" and len(best["best"]) == len(RANGES) * 2 * 2
    for entry in best["best"]:
        key = f"{entry['statistic']}_{entry['point']}"
        changes = {d: _expected_change(roller_map, d, entry["speed_range_rpm"], key) for d in DESIGNS}
        assert entry["design"] == min(changes, key=changes.get)
        assert entry["change"] == pytest.approx(changes[entry["design"]], rel=1e-12, abs=1e-15)
        assert ("lower than free_end (better)" in entry["verdict"]) == (entry["change"] < 0)


def test_the_study_page_shows_the_maps_and_the_best_designs(roller_map):
    page = (roller_map / "reports/map/map.html").read_text()
    best = json.loads((roller_map / "results/study/map.json").read_text())
    assert '<a href="index.html">index.html</a>' in page  # the report beside it
    for statistic in ("sum", "max"):
        figure = re.search(rf'id="study-thesis-{statistic}-maps".*?</figure>', page, re.S)
        assert figure and figure.group(0).count("<svg") == 1
        for point in (10, 19):
            for low, high in RANGES:
                title = f"point {point}, {low}–{high} rev/min" if low != high else f"point {point}, {low} rev/min"
                assert title in figure.group(0)
    table = re.search(r'id="study-thesis-best".*?</table>', page, re.S).group(0)
    for entry in best["best"]:
        assert f"ODR = {entry['parameters']['ODR']:g}, viscous = {entry['parameters']['viscous']:g}</td>" in table
    assert "Thesis tables" not in page  # no thesis catalogue on a study page


def test_a_diverged_grid_design_cannot_win_a_range():
    from thesis_repro.config.design_grid import DesignGrid
    from thesis_repro.studies.design_map import MapCell, RangeMap

    grid = DesignGrid("g", "roller_1", (("ODR", (0.7, 0.72, 0.74)),), {"g_0": (0,), "g_1": (1,), "g_2": (2,)},
                      "free_end", ((4000.0, 5000.0),))
    cells = (MapCell("g_0", (0,), 1.0, 2.0, 1, 2, "diverged"),  # -50 % over one of two speeds only
             MapCell("g_1", (1,), 1.8, 2.0, 2, 2, "ok"),        # -10 %: the best complete design
             MapCell("g_2", (2,), 2.1, 2.0, 2, 2, "ok"))        # +5 %
    ranged = RangeMap("thesis", 19, "sum", (4000.0, 5000.0), cells)
    assert ranged.best.design == "g_1"
    np.testing.assert_allclose(ranged.changes(grid.shape), [-0.5, -0.1, 0.05])
    assert RangeMap("thesis", 19, "sum", (4000.0, 5000.0), cells[:1]).best is None


def test_every_trajectory_was_integrated_once(roller_map, capsys):
    from thesis_repro.cli.main import main

    code = main(["runs", "integrations", "--db", str(roller_map / "results/tracking.sqlite")])
    line = capsys.readouterr().out.splitlines()[0]
    assert code == 0 and "every trajectory integrated once" in line, line
    runs, trajectories, integrations = (int(n) for n in re.findall(r"(\d+) (?:case runs|trajectories|RK4)", line))
    assert integrations == trajectories < runs  # the free end's published window variants share its runs
