"""Shared fixtures: the project configuration and the original program's reference output."""

from __future__ import annotations

import copy
import gzip
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from thesis_repro.config import REPO_ROOT, ConfigError, case_config, load_config, validate_design

DATA = Path(__file__).parent / "data"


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


def read_reference(name: str) -> tuple[np.ndarray, np.ndarray]:
    """(header, rows) of a reference output of the original program (tests/data/*.dat.gz).

    Rows are ``T, Y(19), Y(37), Y(57), Y(75)``: printed time, displacement of points 10 and
    19 (in), rotation of points 10 and 19 (rad).
    """
    with gzip.open(DATA / name, "rt") as handle:
        lines = [line.split() for line in handle if line.strip()]
    return np.array(lines[0], dtype=np.float64), np.array(lines[1:], dtype=np.float64)


@pytest.fixture
def config_dir(tmp_path):
    """A writable copy of config/ (without published/) whose config.yaml names the copies."""
    target = tmp_path / "config"
    shutil.copytree(REPO_ROOT / "config", target, ignore=shutil.ignore_patterns("published"))
    main = yaml.safe_load((target / "config.yaml").read_text())
    for key in ("model_file", "fidelities_file", "designs_file"):
        main[key] = str(target / Path(main[key]).name)
    (target / "config.yaml").write_text(yaml.safe_dump(main))
    return target


def assert_design_rejected(config: dict, name: str, change: dict, fragments) -> None:
    """Changing design ``name`` by ``change`` is rejected with every fragment in the message."""
    design = {**copy.deepcopy(config["design_table"][name]), **change}
    with pytest.raises(ConfigError) as info:
        validate_design(name, design, "designs.yaml")
    message = str(info.value)
    for fragment in [f"design {name!r}", *fragments]:
        assert fragment in message, f"{fragment!r} not in {message!r}"


def listing_columns(result) -> np.ndarray:
    """A result in the reference files' columns: T, Y(19), Y(37), Y(57), Y(75) (float64)."""
    return np.column_stack([result.listing_time, result.displacement[:, 9], result.displacement[:, 18],
                            result.rotation[:, 9], result.rotation[:, 18]]).astype(np.float64)


def assert_matches_reference(result, reference: np.ndarray) -> None:
    """Bit for bit as printed: max |ours − reference| ≤ 1e-6 × max |reference| per column."""
    ours = listing_columns(result)
    assert ours.shape == reference.shape == (4096, 5)
    for column in range(5):
        scale = np.max(np.abs(reference[:, column]))
        error = np.max(np.abs(ours[:, column] - reference[:, column]))
        assert error <= 1e-6 * scale, f"column {column}: max error {error:.3e} vs scale {scale:.3e}"
