"""Thesis fidelity reproduces the original Fortran program bit for bit.

tests/data holds output of the Appendix A listings built with gfortran (REAL = 4 bytes);
see /work/shared/reference/README.md. The files are printed to 9 digits, so a bit-exact
port agrees to ~1e-8 relative while any rounding difference, amplified by the INTEGER
moment truncation, shows up at 1e-4 or more.
"""

from __future__ import annotations

import numpy as np
import pytest

from helpers import assert_matches_reference, listing_columns, read_reference
from thesis_repro.solver.simulate import simulate

CASES = [
    ("free_end_4000rpm_tskip0.7.dat.gz", "free_end", 4000),
    ("ideal_bdamp100_1500rpm_tskip0.7.dat.gz", "ideal_100", 1500),
]


@pytest.mark.parametrize("filename, design, rpm", CASES)
def test_thesis_fidelity_matches_original_program(make_case, filename, design, rpm):
    header, reference = read_reference(filename)
    assert header[0] == rpm
    case = make_case(design, rpm, "thesis")
    assert header[1] == case.absorber["bdamp"]
    result = simulate(case)
    assert result.status == "ok"
    assert_matches_reference(result, reference)


def test_a_float64_port_would_fail_the_reference_check(make_case):
    """The bit-exactness criterion is sharp: float32 off changes the output far beyond 1e-6."""
    _, reference = read_reference(CASES[0][0])
    case = make_case("free_end", 4000, "thesis")
    case.switches["float32"] = False
    ours = listing_columns(simulate(case))
    column = 2  # displacement of point 19
    error = np.max(np.abs(ours[:, column] - reference[:, column])) / np.max(np.abs(reference[:, column]))
    assert error > 1e-4
