"""A parameter study as configuration only: design_grid expands into design entries."""

from __future__ import annotations

import pytest
import yaml

from thesis_repro.config.loader import load_config
from thesis_repro.errors import ConfigError

STUDY = "config/studies/roller_map.yaml"


def test_the_roller_map_is_a_grid_of_roller_designs(project_config):
    config = load_config(STUDY)
    grid = [d for d in config["designs"] if d.startswith("roller_map_")]
    assert config["designs"][0] == "free_end" and len(grid) == 4 * 4
    assert len(config["speeds_rpm"]) == 46 and config["speeds_rpm"][::45] == [1500, 6000]
    entry = config["design_table"]["roller_map_1_2"]  # ODR index 1, viscosity index 2
    assert entry["ODR"] == 0.748 and entry["viscous"] == 400.0e-6
    assert entry["ODC"] == project_config["design_table"]["roller_1"]["ODC"]  # the rest from the base design
    assert "ODR = 0.748" in entry["title"]
    clearances = sorted({(entry["ODC"] - config["design_table"][d]["ODR"]) / 2 for d in grid})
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
