"""Shared fixtures: the project configuration, cases, and a writable copy of the configuration.

Helper functions live in :mod:`helpers` (``tests/helpers/``), not here. The hooks that fail a
CI run on a skip not explicitly allowed come from :mod:`helpers.ci_skips`.
"""

from __future__ import annotations

import copy
import os
import shutil

import pytest
import yaml
from hypothesis import settings

from helpers.ci_skips import pytest_runtest_logreport, pytest_sessionfinish, pytest_terminal_summary  # noqa: F401
from thesis_repro.config.case import case_config
from thesis_repro.config.loader import DEFAULTS_DIR, load_config

#: Hypothesis profiles of the property tests: ``ci`` (``THESIS_REPRO_CI`` set, as .ci/run does)
#: runs 300 examples per property, ``dev`` 50. Both are derandomized: the examples follow from
#: each test's source alone, so a failure replays by running the test again (and Hypothesis
#: prints the failing example and its ``@reproduce_failure`` blob).
settings.register_profile("ci", max_examples=300, derandomize=True, deadline=None, print_blob=True)
settings.register_profile("dev", max_examples=50, derandomize=True, deadline=None, print_blob=True)
HYPOTHESIS_PROFILE = "ci" if os.environ.get("THESIS_REPRO_CI") else "dev"
settings.load_profile(HYPOTHESIS_PROFILE)


def pytest_report_header(config):
    """Name the Hypothesis profile and its seed in the test report header."""
    return (f"hypothesis profile {HYPOTHESIS_PROFILE!r}: {settings().max_examples} examples per property, "
            f"derandomize=True (seed fixed by each test's source)")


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


