"""Helpers of the test suite (imported as ``helpers``; ``tests/`` is on pytest's pythonpath).

* the repository paths (:data:`REPO_ROOT`, :data:`DATA`);
* the original program's reference output and the bit-for-bit comparison with it;
* a design-rejection check;
* the check of a recorded git commit.
"""

from __future__ import annotations

import copy
import gzip
import re
from pathlib import Path

import numpy as np
import pytest

from thesis_repro.config.loader import validate_design
from thesis_repro.errors import ConfigError
from thesis_repro.storage.provenance import NOT_A_CHECKOUT

REPO_ROOT = Path(__file__).resolve().parents[2]
DATA = REPO_ROOT / "tests" / "data"


def read_reference(name: str) -> tuple[np.ndarray, np.ndarray]:
    """(header, rows) of a reference output of the original program (tests/data/*.dat.gz).

    Rows are ``T, Y(19), Y(37), Y(57), Y(75)``: printed time, displacement of points 10 and
    19 (in), rotation of points 10 and 19 (rad).
    """
    with gzip.open(DATA / name, "rt") as handle:
        lines = [line.split() for line in handle if line.strip()]
    return np.array(lines[0], dtype=np.float64), np.array(lines[1:], dtype=np.float64)


def assert_design_rejected(config: dict, name: str, change: dict, fragments) -> None:
    """Changing design ``name`` by ``change`` is rejected with every fragment in the message."""
    design = {**copy.deepcopy(config.design(name)), **change}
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


def assert_git_commit(value) -> None:
    """A recorded code version is a full 40-hex commit or the explicit "not a git checkout"
    (never a fallback such as "unknown" or an abbreviated sha)."""
    assert value == NOT_A_CHECKOUT or re.fullmatch(r"[0-9a-f]{40}", str(value)), value
