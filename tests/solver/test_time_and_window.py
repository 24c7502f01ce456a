"""The listing's time variable, its output sampling and the two output windows."""

from __future__ import annotations

import numpy as np
import pytest

from thesis_repro.errors import ConfigError
from thesis_repro.solver.inputs import run_end_time, window_steps
from thesis_repro.solver.simulate import simulate
from thesis_repro.solver.window import check_window, window_fill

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
    case.solver["n_samples"] = 64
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
    case.solver.update(n_samples=16, t_skip=0.75)
    result = simulate(case)
    assert result.listing_time[0] > np.float32(0.75)
    assert result.listing_time[0] - 400 * HALF_STEP_DRIFT <= 0.75  # the previous sample was skipped
    assert result.n_steps == result.step[-1]  # stops right after the last sample


def test_corrected_window_is_last_samples_before_end(make_case):
    case = make_case("free_end", 6000, "corrected")
    case.solver["n_samples"] = 32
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
    case.solver["n_samples"] = 100000
    with pytest.raises(ValueError, match="do not fit"):
        window_steps(case)


def test_thesis_window_incomplete_before_t9_is_reported(make_case):
    """Free End at 6000 RPM with T_skip = 0.9 s does not fit before T9
    (docs/reproduction-notes.md#which-run-produced-which-table)."""
    case = make_case("free_end", 6000, "thesis")
    case.solver["t_skip"] = 0.9
    result = simulate(case)
    assert result.status == "window_incomplete"
    assert 0 < len(result.step) < 4096


# --- the window decided without simulating (thesis_repro.solver.window) ----------------------

WINDOW_CASES = {
    "thesis, window incomplete before T9": ("thesis", {"t_skip": 0.9}, {}),
    "thesis, exact clock, incomplete": ("thesis", {"t_skip": 0.9}, {"time_drift": False}),
    "thesis, window complete": ("thesis", {"n_samples": 64}, {}),
    "thesis, no sample before T9": ("thesis", {"t_skip": 1.8, "n_samples": 16}, {}),
    "corrected, late start: incomplete": ("corrected", {"t_start": 1.0, "n_samples": 64}, {}),
    "corrected, window complete": ("corrected", {"n_samples": 64}, {}),
}


@pytest.mark.parametrize("fidelity, solver, switches", WINDOW_CASES.values(), ids=WINDOW_CASES)
def test_window_fill_predicts_the_kernel_exactly(make_case, fidelity, solver, switches):
    """The clock replay / closed form gives the kernel's samples, first sample and last step."""
    case = make_case("free_end", 6000, fidelity)
    case.solver.update(solver)
    case.switches.update(switches)
    fill = window_fill(case)
    result = simulate(case)
    assert fill.recorded == len(result.step)
    assert fill.complete == (result.status == "ok")
    assert fill.last_step == result.n_steps
    assert fill.first_sample_step == (int(result.step[0]) if len(result.step) else -1)


@pytest.mark.parametrize("fidelity", ["thesis", "corrected"])
def test_admissible_speed_range_is_where_the_window_starts_to_fail(make_case, fidelity):
    """The limit the error names is derived from the settings: just below it the window fills,
    just above it it does not (negative control), and the message names rpm and the range."""
    case = make_case("free_end", 6000, fidelity)
    with pytest.raises(ConfigError) as info:
        check_window(case.at_speed(1e5))
    message = str(info.value)
    assert message.startswith("rpm: 100000 rev/min") and "allowed: 0 < rpm <=" in message
    limit = float(message.split("rpm <=")[1].replace("about", "").split()[0])
    assert 6000 < limit < 1e5
    assert window_fill(case.at_speed(limit * 0.9999)).complete
    if fidelity == "thesis":  # before_end raises while building the window, see below
        assert not window_fill(case.at_speed(limit * 1.0001)).complete
    else:
        with pytest.raises(ConfigError, match="do not fit"):
            window_fill(case.at_speed(limit * 1.0001))


def test_a_stalled_float32_clock_is_replayed_without_looping(make_case):
    """Beyond T = 16 s, T + D1*.5 rounds back to T in float32: the listing's clock stops and
    the run goes on to max_steps. The replay detects it and agrees with the kernel."""
    case = make_case("free_end", 100, "thesis")  # T9 = 90 s: never reached by the drifting T
    case.solver.update(t_skip=15.9, n_samples=4, sample_every=5_000_000, sample_offset=1)
    fill = window_fill(case)
    result = simulate(case)
    assert fill.recorded == len(result.step) and fill.last_step == result.n_steps
    assert result.listing_time[-1] == result.listing_time[-2]  # the clock stood still
