"""The crank angle each piston point sees, in both firing schemes, checked by what the points do.

Expected phases by hand: the listing (Appendix A) calls ``Force`` with ``CSangle`` for point 4,
``CSangle + pi/2`` for 16, ``+ pi`` for 8 and ``+ 3*pi/2`` for 12; the text (Chapter Two,
"Firing Model") fires the cylinders 4-1-3-2, 180° apart, referenced to the first firing
cylinder: the cylinder that fires j-th reaches the start of its 4π cycle j·π after the
reference does, so its angle is CSangle + (4 − j)·π mod 4π. Cylinder c sits on point 4c.

The dynamic check: a shaft whose points are decoupled (E = 1e-3 lbf/in², so the beam elements
carry nothing) and each sit on its own damped bearing, so every piston point is the same
oscillator driven by the same force curve at its own phase. In the periodic state, point p's
displacement is then the reference point's shifted by φ_p/Ω exactly. (The force jumps by
T_max at 180°, and at 3000 rev/min an RK stage lands exactly on 180°, where the rounding of
CSangle + phase may put one piston on either side; the breakpoint is moved to 180.0001° so that
the comparison is not about rounding at a discontinuity.)
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from thesis_repro.solver.inputs import kernel_inputs
from thesis_repro.solver.simulate import simulate

RPM = 3000                    # Ω = 100π rad/s: π rad of crank = 10 ms = 50 samples of 200 µs
SAMPLES_PER_PI = 50
LISTING = {4: 0.0, 16: 0.5, 8: 1.0, 12: 1.5}   # phase / π, from the listing's CSphangl lines


def text_phases(order="4-1-3-2"):
    """Phase / π of each piston point for a firing order 180° apart (cylinder c on point 4c)."""
    cylinders = [int(c) for c in order.split("-")]
    return {4 * c: (4 - j) % 4 for j, c in enumerate(cylinders)}


SCHEMES = {"listing": LISTING, "text": text_phases()}


def decoupled_case(make_case, scheme):
    case = make_case("free_end", RPM, "corrected")
    case.model["shaft"]["youngs_modulus"] = 1.0e-3    # lbf/in²: no coupling between points
    case.model["bearings"] = {"points": list(range(1, 20)), "stiffness": 1.0e6, "damping": 40.0}
    case.model["excitation"]["breakpoints_deg"][0] = 180.0001   # deg (see the module docstring)
    case.switches["firing"] = scheme
    case.solver.update(revolutions=20, n_samples=1024)
    return case


def test_text_order_gives_the_phases_of_the_text():
    assert text_phases() == {16: 0, 4: 3, 12: 2, 8: 1}


@pytest.mark.parametrize("scheme", sorted(SCHEMES))
def test_the_case_hands_the_kernel_the_phases_by_hand(make_case, scheme):
    case = make_case("free_end", RPM, "corrected")
    case.switches["firing"] = scheme
    inputs, _ = kernel_inputs(case)
    got = {int(p) + 1: float(phase) / math.pi for p, phase in zip(inputs.piston_points, inputs.phases, strict=True)}
    assert got == pytest.approx(SCHEMES[scheme], abs=1e-15)


@pytest.mark.parametrize("scheme", sorted(SCHEMES))
def test_each_piston_point_sees_its_phase(make_case, scheme):
    """y_p(t) = y_ref(t + φ_p/Ω) to 1e-6 of the amplitude (measured: 2.5e-8 at worst, from the
    force pole near 0° and the residual coupling), and not for another multiple of π/2 (> 5 %)."""
    result = simulate(decoupled_case(make_case, scheme))
    phases = SCHEMES[scheme]
    reference = next(p for p, phase in phases.items() if phase == 0)
    y = result.displacement
    period = 4 * SAMPLES_PER_PI
    count = y.shape[0] - period
    scale = np.max(np.abs(y[:, reference - 1]))
    assert scale > 1e-4  # in: the force does move the points
    for point, phase in phases.items():
        shift = int(round(phase * SAMPLES_PER_PI))
        ours = y[:count, point - 1]
        gap = np.max(np.abs(ours - y[shift:shift + count, reference - 1])) / scale
        assert gap < 1e-6, (point, gap)
        for other in range(0, period, SAMPLES_PER_PI // 2):  # every other quarter-π multiple
            if other != shift:
                assert np.max(np.abs(ours - y[other:other + count, reference - 1])) > 0.05 * scale
    unloaded = [p for p in range(1, 20) if p not in phases]
    assert np.max(np.abs(y[:, [p - 1 for p in unloaded]])) < 1e-6 * scale  # measured 8e-8: no force there
