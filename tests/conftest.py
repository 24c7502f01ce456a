"""Shared fixtures: the project configuration and the original program's reference output."""

from __future__ import annotations

import copy
import gzip
from pathlib import Path

import numpy as np
import pytest

from thesis_repro.config import case_config, load_config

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
