"""The thesis's own solver checks (Chapter Two, "Program Testing") and the RK4 order.

The beam of the tests is the crankshaft model stripped to a uniform 2.25 in steel shaft of
19 points (18 elements of 1.025 in: span l = 18.45 in), pinned at both ends by stiff
springs, with no crank webs, pistons or firing.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from helpers.beam import SPAN, first_mode_shape, second_moment_of_area, uniform_beam_case, zero_crossing_frequency
from thesis_repro.solver.simulate import simulate


def test_static_deflection_of_centre_loaded_beam(make_case):
    """1000 lbf at the centre point: y = F l³ / (48 E I) = 0.003466 in (thesis: 0.00 % off)."""
    force = 1000.0
    case = uniform_beam_case(make_case, damping_ratio=1.0, static_force=force, duration=0.1)
    result = simulate(case)
    expected = force * SPAN ** 3 / (48 * 3e7 * second_moment_of_area())
    assert expected == pytest.approx(0.003466, abs=1e-6)  # the thesis prints 0.003466
    centre = result.displacement[:, 9]
    assert centre[-1] == pytest.approx(expected, rel=5e-3)
    assert np.ptp(centre[-20:]) < 1e-4 * expected  # came to rest






def test_first_natural_frequency_of_pinned_beam(make_case):
    """Released from a half sine, undamped: f1 within 2 % of the closed form 528.14 Hz.

    Closed form f = π/(2 l²) √(E I / μ) with μ the mass per length (thesis: 533.47 Hz measured).
    """
    case = uniform_beam_case(make_case, duration=0.05, sample_every=10)
    result = simulate(case, initial_positions=first_mode_shape())
    mu = 0.28 / 386 * math.pi * 2.25 ** 2 / 4  # lbf·s²/in per in
    closed_form = math.pi / (2 * SPAN ** 2) * math.sqrt(3e7 * second_moment_of_area() / mu)
    assert closed_form == pytest.approx(528.14, rel=2e-3)
    measured = zero_crossing_frequency(result.displacement[:, 9], 10 * 1e-6)
    assert measured == pytest.approx(closed_form, rel=0.02)
    amplitude = np.max(np.abs(result.displacement[:, 9]))
    assert amplitude == pytest.approx(1e-4, rel=0.05)  # undamped: the amplitude is kept


def test_rk4_global_error_falls_sixteenfold_when_step_halves(make_case):
    """Fourth order: on the (linear) beam problem, error(h) / error(h/2) = 16 ± 20 %."""
    duration = 2e-3
    samples_per_run = 20
    runs = {}
    for dt in (4e-7, 2e-7, 1e-7, 2.5e-8):
        every = int(round(duration / samples_per_run / dt))
        case = uniform_beam_case(make_case, end_stiffness=1e6, damping_ratio=0.003, duration=duration,
                                 dt=dt, sample_every=every)
        runs[dt] = simulate(case, initial_positions=first_mode_shape()).positions
    reference = runs[2.5e-8]
    errors = [np.max(np.abs(runs[dt] - reference)) for dt in (4e-7, 2e-7, 1e-7)]
    for coarse, fine in itertools.pairwise(errors):
        assert coarse / fine == pytest.approx(16, rel=0.2)
