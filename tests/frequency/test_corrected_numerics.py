"""The corrected fidelity's time step against the RK4 stability limit of every design
(docs/corrected-numerics.md): the evidence that dt = 1 µs is stable with margin, kept true for
every design of the configuration, and the stability limit itself against its closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from thesis_repro.frequency.linear import linear_model
from thesis_repro.frequency.modal import modes, rk4_stability_limit

#: dt may be at most this fraction of a design's RK4 stability limit (docs/corrected-numerics.md:
#: the accuracy of the aliased high-frequency response, not stability, decides dt; measured
#: margin today 4.06).
STABILITY_MARGIN = 0.5


def rk4_amplification(z):
    return abs(1 + z + z ** 2 / 2 + z ** 3 / 6 + z ** 4 / 24)


@pytest.mark.parametrize(("eigenvalue", "limit"), [(-1.0, 2.785293563405503), (1j, 2.0 * np.sqrt(2.0)),
                                                   (-1000.0 + 0j, 2.785293563405503e-3)])
def test_the_stability_limit_on_the_axes(eigenvalue, limit):
    found = rk4_stability_limit([eigenvalue, np.conj(eigenvalue)])
    assert found == pytest.approx(limit, rel=1e-9)
    # negative control: just beyond the limit one step amplifies, just inside it does not
    assert rk4_amplification(1.001 * found * eigenvalue) > 1 >= rk4_amplification(0.999 * found * eigenvalue)


def test_the_stiffest_eigenvalue_decides():
    assert rk4_stability_limit([-1.0, -10.0 + 5j, -10.0 - 5j]) == rk4_stability_limit([-10.0 + 5j, -10.0 - 5j])


@pytest.mark.parametrize("bad", [[], [np.nan], [np.inf]])
def test_bad_eigenvalues_are_refused(bad):
    with pytest.raises(ValueError, match="eigenvalues"):
        rk4_stability_limit(bad)


def test_the_corrected_step_is_stable_with_margin_for_every_design(project_config, make_case):
    dt = project_config.fidelity("corrected")["solver"]["dt"]
    limits = {design: modes(linear_model(make_case(design, 3000, "corrected"))).rk4_step_limit()
              for design in project_config.design_table}
    assert len(limits) == 17
    too_large = {design: limit for design, limit in limits.items() if dt > STABILITY_MARGIN * limit}
    assert not too_large, f"dt = {dt} s exceeds {STABILITY_MARGIN} x the RK4 stability limit [s] of {too_large}"
    # the chain decides: every design's stiffest motion is the shaft's (4.06 µs)
    assert max(limits.values()) == pytest.approx(min(limits.values()), rel=1e-3)
    assert min(limits.values()) == pytest.approx(4.06e-6, rel=1e-3)
