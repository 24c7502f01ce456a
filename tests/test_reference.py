"""Thesis fidelity reproduces the original Fortran program bit for bit.

tests/data holds output of the Appendix A listings built with gfortran (REAL = 4 bytes);
see /work/shared/reference/README.md. The files are printed to 9 digits, so a bit-exact
port agrees to ~1e-8 relative while any rounding difference, amplified by the INTEGER
moment truncation, shows up at 1e-4 or more.
"""

from __future__ import annotations

import numpy as np
import pytest

from conftest import read_reference
from thesis_repro.simulate import simulate

CASES = [
    ("free_end_4000rpm_tskip0.7.dat.gz", "free_end", 4000),
    ("ideal_bdamp100_1500rpm_tskip0.7.dat.gz", "ideal_100", 1500),
]


def listing_columns(result) -> np.ndarray:
    """Our result in the reference file's columns: T, Y(19), Y(37), Y(57), Y(75)."""
    return np.column_stack([result.listing_time, result.displacement[:, 9], result.displacement[:, 18],
                            result.rotation[:, 9], result.rotation[:, 18]]).astype(np.float64)


@pytest.mark.parametrize("filename, design, rpm", CASES)
def test_thesis_fidelity_matches_original_program(make_case, filename, design, rpm):
    header, reference = read_reference(filename)
    assert header[0] == rpm
    case = make_case(design, rpm, "thesis")
    assert header[1] == case["absorber"]["bdamp"]
    result = simulate(case)
    assert result.status == "ok"
    ours = listing_columns(result)
    assert ours.shape == reference.shape == (4096, 5)
    for column in range(5):
        scale = np.max(np.abs(reference[:, column]))
        error = np.max(np.abs(ours[:, column] - reference[:, column]))
        assert error <= 1e-6 * scale, f"column {column}: max error {error:.3e} vs scale {scale:.3e}"


def test_a_float64_port_would_fail_the_reference_check(make_case):
    """The bit-exactness criterion is sharp: float32 off changes the output far beyond 1e-6."""
    _, reference = read_reference(CASES[0][0])
    case = make_case("free_end", 4000, "thesis")
    case["switches"]["float32"] = False
    ours = listing_columns(simulate(case))
    column = 2  # displacement of point 19
    error = np.max(np.abs(ours[:, column] - reference[:, column])) / np.max(np.abs(reference[:, column]))
    assert error > 1e-4
