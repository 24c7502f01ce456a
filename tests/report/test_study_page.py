"""The study page's refusals (the page itself: tests/workflow/test_roller_map.py): without a design grid
there is no page and no study (nothing written)."""

from __future__ import annotations

import pytest

from thesis_repro.config.design_grid import design_grid
from thesis_repro.errors import ConfigError
from thesis_repro.report.study_page import study_page_file
from thesis_repro.studies.design_map import write_grid_study


def test_a_configuration_without_grid_has_no_study_page(tmp_path, project_config):
    assert design_grid(project_config) is None
    for make_page in (lambda: study_page_file(project_config),
                      lambda: write_grid_study(project_config, tmp_path, tmp_path / "map.csv", tmp_path / "map.json")):
        with pytest.raises(ConfigError, match="^design_grid: the configuration has no design grid"):
            make_page()
    assert list(tmp_path.iterdir()) == []
