"""A parameter study as configuration only: design_grid expands into design entries."""

from __future__ import annotations

import pytest
import yaml

from thesis_repro.config.design_grid import design_grid
from thesis_repro.config.loader import load_config
from thesis_repro.errors import ConfigError

STUDY = "config/studies/roller_map.yaml"


def test_the_roller_map_is_a_grid_of_roller_designs(project_config):
    config = load_config(STUDY)
    grid = [d for d in config.designs if d.startswith("roller_map_")]
    assert config.designs[0] == "free_end" and len(grid) == 4 * 4
    assert len(config.speeds_rpm) == 46 and config.speeds_rpm[::45] == (1500, 6000)
    entry = config.design("roller_map_1_2")  # ODR index 1, viscosity index 2
    assert entry["ODR"] == 0.748 and entry["viscous"] == 400.0e-6
    assert entry["ODC"] == project_config.design("roller_1")["ODC"]  # the rest from the base design
    assert "ODR = 0.748" in entry["title"]
    clearances = sorted({(entry["ODC"] - config.design(d)["ODR"]) / 2 for d in grid})
    assert clearances == pytest.approx([0.0005, 0.001, 0.002, 0.004])


@pytest.mark.parametrize("grid, fragment", [
    ({"base": "roller_99", "name": "g", "parameters": {"ODR": [0.7]}}, "design_grid.base: 'roller_99'"),
    ({"base": "roller_1", "name": "g", "parameters": {"clearence": [0.001]}}, "design_grid.parameters: 'clearence'"),
    ({"base": "roller_1", "name": "g", "parameters": {"ODR": [-0.7]}}, "ODR"),
    ({"base": "roller_1", "name": "g", "parameters": {"ODR": []}}, "design_grid.parameters.ODR"),
])
def test_a_bad_grid_names_the_field(tmp_path, grid, fragment):
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump({"designs": ["free_end"], "design_grid": grid}))
    with pytest.raises(ConfigError) as error:
        load_config(path)
    assert fragment in str(error.value)


def test_the_grid_of_a_loaded_configuration_names_each_design_by_its_indices():
    grid = design_grid(load_config(STUDY))
    assert grid.shape == (4, 4) and grid.baseline == "free_end"
    assert grid.designs["roller_map_1_2"] == (1, 2)
    assert grid.values_of("roller_map_1_2") == {"ODR": 0.748, "viscous": 400.0e-6}
    assert grid.speed_ranges == ((1500.0, 2900.0), (3000.0, 4400.0), (4500.0, 6000.0))
    assert design_grid(load_config()) is None  # the thesis configuration has no grid


@pytest.mark.parametrize("extra, fragment", [
    ({"baseline": "roller_2"}, "design_grid.baseline: 'roller_2' is not among the workflow's designs"),
    ({"speed_ranges_rpm": [[7000, 8000]]}, "design_grid.speed_ranges_rpm.0: [7000, 8000]"),
    ({"speed_ranges_rpm": [[3000, 2000]]}, "design_grid.speed_ranges_rpm.0: [3000, 2000]"),
])
def test_a_bad_study_setting_names_the_field(tmp_path, extra, fragment):
    grid = {"base": "roller_1", "name": "g", "parameters": {"ODR": [0.748]}, **extra}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump({"designs": ["free_end"], "speeds_rpm": [4000], "design_grid": grid}))
    with pytest.raises(ConfigError) as error:
        load_config(path)
    assert fragment in str(error.value)
