"""Shared fixtures: the project configuration, cases, and a writable copy of the configuration.

Helper functions live in :mod:`helpers` (``tests/helpers/``), not here. The hooks that fail a
CI run on a skip not explicitly allowed come from :mod:`helpers.ci_skips`.
"""

from __future__ import annotations

import copy
import shutil

import pytest
import yaml

from helpers.ci_skips import pytest_runtest_logreport, pytest_sessionfinish, pytest_terminal_summary  # noqa: F401
from thesis_repro.config.case import case_config
from thesis_repro.config.loader import DEFAULTS_DIR, load_config


@pytest.fixture(scope="session")
def project_config():
    """The validated configuration of the repository (config/config.yaml)."""
    return load_config()


@pytest.fixture
def make_case(project_config):
    """Factory: the effective case configuration of design × rpm × fidelity (a deep copy)."""

    def make(design="free_end", rpm=4000, fidelity="thesis"):
        return copy.deepcopy(case_config(project_config, design, rpm, fidelity))

    return make


@pytest.fixture
def config_dir(tmp_path):
    """A writable copy of the shipped configuration (without published/) whose config.yaml
    names the copies of the model, fidelities and designs files."""
    target = tmp_path / "config"
    shutil.copytree(DEFAULTS_DIR, target, ignore=shutil.ignore_patterns("published", "__pycache__"))
    main = yaml.safe_load((target / "config.yaml").read_text())
    for key in ("model", "fidelities", "designs"):
        main[f"{key}_file"] = str(target / f"{key}.yaml")
    (target / "config.yaml").write_text(yaml.safe_dump(main))
    return target


