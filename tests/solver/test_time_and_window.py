"""The listing's time variable, its output sampling and the two output windows."""

from __future__ import annotations

import numpy as np
import pytest

from thesis_repro.solver.inputs import run_end_time, window_steps
from thesis_repro.solver.simulate import simulate

HALF_STEP_DRIFT = 2.0 ** -21  # s: what T = T + D1*.5 adds in float32 for 0.5 <= T < 8


@pytest.mark.parametrize("start", [0.5, 0.7, 1.0, 2.0, 4.0, 7.9])
def test_float32_half_step_is_two_to_the_minus_21(start):
    half = np.float32(1e-6) * np.float32(0.5)  # D1 * .5
    t = np.float32(start)
    for _ in range(1000):
        advanced = np.float32(t + half)
        assert float(advanced) - float(t) == HALF_STEP_DRIFT
        t = advanced


def test_listing_time_runs_at_0_953674_of_real_time(make_case):
    case = make_case("free_end", 6000, "thesis")
    case["solver"]["n_samples"] = 64
    result = simulate(case)
    steps = np.diff(result.step)
    assert np.all(steps == 200)
    assert np.all(result.step % 200 == 1)  # samples every 200 steps counted from step 1
    increments = np.diff(result.listing_time.astype(np.float64))
    assert np.all(increments == 400 * HALF_STEP_DRIFT)  # 2 half steps per RK4 step
    ratio = increments[0] / (200 * 1e-6)
    assert ratio == pytest.approx(0.953674, abs=1e-6)


def test_thesis_window_starts_at_first_sample_after_skip(make_case):
    case = make_case("free_end", 3000, "thesis")
    case["solver"].update(n_samples=16, t_skip=0.75)
    result = simulate(case)
    assert result.listing_time[0] > np.float32(0.75)
    assert result.listing_time[0] - 400 * HALF_STEP_DRIFT <= 0.75  # the previous sample was skipped
    assert result.n_steps == result.step[-1]  # stops right after the last sample


def test_corrected_window_is_last_samples_before_end(make_case):
    case = make_case("free_end", 6000, "corrected")
    case["solver"]["n_samples"] = 32
    result = simulate(case)
    end = run_end_time(case)
    assert end == pytest.approx(1.5)
    assert result.true_time[-1] <= end < result.true_time[-1] + 200e-6
    assert np.all(result.step % 200 == 0)
    assert np.array_equal(result.listing_time, result.true_time)  # no drift in float64
    first, last = window_steps(case)
    assert (result.step[0], result.step[-1]) == (first, last)


def test_window_that_cannot_fit_is_an_error(make_case):
    case = make_case("free_end", 6000, "corrected")
    case["solver"]["n_samples"] = 100000
    with pytest.raises(ValueError, match="do not fit"):
        window_steps(case)


def test_thesis_window_incomplete_before_t9_is_reported(make_case):
    """Free End at 6000 RPM with T_skip = 0.9 s does not fit before T9 (REPRODUCTION-NOTES)."""
    case = make_case("free_end", 6000, "thesis")
    case["solver"]["t_skip"] = 0.9
    result = simulate(case)
    assert result.status == "window_incomplete"
    assert 0 < len(result.step) < 4096
