"""The frequency-domain periodic steady state against the harmonic equations and the RK4 solver."""

from __future__ import annotations

import numpy as np
import pytest

from thesis_repro.frequency.linear import linear_model, speed_family
from thesis_repro.frequency.modal import modes
from thesis_repro.frequency.steady_state import (
    FamilySolver,
    HarmonicSolver,
    _divide_by_pole,
    harmonic_count,
    steady_state,
    sweep,
    synthesise,
    window_times,
)
from thesis_repro.solver.simulate import simulate
from thesis_repro.spectral import band_statistics


def relative_gap(a: dict, b: dict) -> float:
    return max(abs(a[key] / b[key] - 1) for key in b)


def rk4_statistics(result) -> dict:
    stats = {}
    for point in (10, 19):
        values = band_statistics(result.displacement[:, point - 1])
        stats[f"sum_{point}"], stats[f"max_{point}"] = values.sum, values.max
    return stats


def test_modal_superposition_solves_the_harmonic_equations(make_case):
    """Q = (−ω²M + iωC + K)⁻¹ B F at ω = 0, in band, at a resonance and far above (1e-9)."""
    model = linear_model(make_case("roller_1", 3000, "corrected"))
    solver = HarmonicSolver(model, np.arange(model.n_dof))
    first_mode = modes(model).eigenvalues[0].imag
    omega = np.array([0.0, 2 * np.pi * 375.0, first_mode, 2 * np.pi * 40e3])
    forces = np.random.default_rng(2).standard_normal((4, omega.size)) * (1 + 1j)
    got = solver.response(omega, forces)
    for column, w in enumerate(omega):
        dynamic = -w * w * np.diag(model.mass) + 1j * w * model.damping + model.stiffness
        expected = np.linalg.solve(dynamic, model.piston_load @ forces[:, column])
        np.testing.assert_allclose(got[:, column], expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())


def test_pole_division_is_the_complex_division():
    """The vectorised n / (iω − λ) has exactly the rounding of complex division (CPython's and
    numba's algorithm), for denominators with either part the larger."""
    rng = np.random.default_rng(5)
    numerator = rng.standard_normal(400) + 1j * rng.standard_normal(400)
    omega = np.abs(rng.standard_normal(400)) * 10.0 ** rng.integers(-2, 5, 400)
    for eigenvalue in (-3.0 + 700.0j, -900.0 + 2.0j, -1e-3 + 1e4j):
        got = np.empty_like(numerator)
        _divide_by_pole(got, numerator, omega, eigenvalue)
        expected = [complex(n) / (1j * float(w) - eigenvalue) for n, w in zip(numerator, omega, strict=True)]
        assert np.array_equal(got, np.array(expected))


def test_synthesis_is_the_fourier_sum():
    rng = np.random.default_rng(4)
    harmonics = rng.standard_normal((30, 2)) + 1j * rng.standard_normal((30, 2))
    omega_1, t0, step = 2 * np.pi * 12.5, 2.18, 2e-4
    times = t0 + step * np.arange(64)
    weights = np.where(np.arange(30) == 0, 1.0, 2.0)
    phases = np.exp(1j * omega_1 * np.outer(times, np.arange(30)))[:, :, None]
    direct = (weights[None, :, None] * harmonics[None] * phases).sum(1).real
    np.testing.assert_allclose(synthesise(harmonics, omega_1, t0, step, 64), direct, rtol=1e-10, atol=1e-10)


def test_enough_harmonics(make_case):
    """50 kHz of harmonics (the default) against 100 kHz at the slowest speed: < 1e-4
    (measured 2e-5; 25 kHz would give 5e-5, 12.5 kHz 1e-3)."""
    case = make_case("free_end", 1500, "corrected")
    assert harmonic_count(1500, 50e3) == 4000
    gap = relative_gap(steady_state(case).statistics(), steady_state(case, max_frequency_hz=100e3).statistics())
    assert gap < 1e-4


@pytest.mark.parametrize("design, rpm, revolutions", [("ideal_100", 3000, 150), ("free_end", 5000, 300)])
def test_rk4_run_agrees_with_the_frequency_domain(make_case, design, rpm, revolutions):
    """Band statistics of a long corrected RK4 run within 1e-3 of the steady state (measured
    3.0e-4 and 2.2e-4). The start-up transient has decayed: the slowest free motion is below
    1e-5 of its start at the window (free_end at 5000 rpm after 150 revolutions would only
    reach 7e-3, hence 300)."""
    case = make_case(design, rpm, "corrected")
    case.solver["revolutions"] = revolutions
    model = linear_model(case)
    assert modes(model).decay_factor(window_times(case)[0]) < 1e-5
    expected = steady_state(case).statistics()
    gap = relative_gap(rk4_statistics(simulate(case)), expected)
    assert gap < 1e-3


def test_rk4_converges_to_the_frequency_domain_at_first_order(make_case):
    """The remaining gap is RK4's O(h) error on the force's jumps: halving the step halves it
    (measured 5.9e-4 → 2.8e-4 at 3010 rpm, where stage times do not repeat each cycle)."""
    gaps = []
    for dt, every in ((1e-6, 200), (0.5e-6, 400)):
        case = make_case("ideal_100", 3010, "corrected")
        case.solver.update(dt=dt, sample_every=every)
        gaps.append(relative_gap(rk4_statistics(simulate(case)), steady_state(case).statistics()))
    assert gaps[1] < 0.65 * gaps[0]


@pytest.mark.parametrize(("design", "tolerance"), [("free_end", 0.0), ("roller_7", 1e-9), ("elastomer_1", 1e-9)])
def test_sweep_matches_single_cases(project_config, make_case, design, tolerance):
    """The sweep decomposes each design once: where the machine does not change with speed
    each speed is bit for bit its own steady state; where it does (the roller's, the elastomer
    ring's Ω² stiffness) the Woodbury update agrees with a fresh decomposition to rounding
    (measured ≤ 1.8e-10 over the report's whole grid, docs/beyond-the-thesis.md)."""
    speeds = [1500.0, 3000.0, 4210.0, 6000.0]
    table = sweep(project_config, design, speeds, max_order=6)
    for rpm in speeds:
        state = steady_state(make_case(design, rpm, "corrected"))
        single = state.statistics()
        for point in (10, 19):
            for stat in ("sum", "max"):
                got = table[stat].sel(rpm=rpm, point=point).item()
                assert abs(got / single[f"{stat}_{point}"] - 1) <= tolerance
        np.testing.assert_allclose(table["order_amplitude"].sel(rpm=rpm, order=2.0).values,
                                   state.order_amplitude(2.0), rtol=max(tolerance, 1e-300), atol=0)


@pytest.mark.parametrize("design", ["roller_1", "elastomer_2"])
def test_speed_update_solves_the_harmonic_equations(make_case, design):
    """The Woodbury update from one speed's eigendecomposition to another speed against the
    direct solve of (−ω²M + iωC + K(Ω))Q = BF at that speed, at ω = 0, in band, at the updated
    machine's first resonance and far above (1e-9, as the modal superposition itself); negative
    control: without the update (the reference machine) the response is off."""
    family = speed_family(make_case(design, 1500, "corrected"))
    solver = FamilySolver(family, np.arange(family.model.n_dof))
    for rpm in (2750.0, 6000.0):
        model = family.at(rpm)
        omega = np.array([0.0, 2 * np.pi * 375.0, modes(model).eigenvalues[0].imag, 2 * np.pi * 40e3])
        forces = np.random.default_rng(3).standard_normal((4, omega.size)) * (1 - 2j)
        loads = np.vstack([forces, np.zeros((1, omega.size))])
        got = solver.modal_response(rpm, omega, solver.modal_loads(loads))
        unchanged = solver.modal_response(family.rpm, omega, solver.modal_loads(loads))
        gaps = []
        for column, w in enumerate(omega):
            dynamic = -w * w * np.diag(model.mass) + 1j * w * model.damping + model.stiffness
            expected = np.linalg.solve(dynamic, model.piston_load @ forces[:, column])
            np.testing.assert_allclose(got[:, column], expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())
            gaps.append(np.abs(unchanged[:, column] - expected).max() / np.abs(expected).max())
        assert max(gaps) > 1e-3


def test_bad_cases_are_refused_naming_the_setting(project_config, make_case):
    with pytest.raises(ValueError, match="time_drift"):
        steady_state(make_case("free_end", 3000, "thesis"))
    with pytest.raises(ValueError, match="points"):
        steady_state(make_case("free_end", 3000, "corrected"), points=(0, 19))
    with pytest.raises(ValueError, match="max_frequency_hz"):
        steady_state(make_case("free_end", 3000, "corrected"), max_frequency_hz=-1.0)
    with pytest.raises(ValueError, match="max_order"):
        sweep(project_config, "free_end", [1500.0], max_frequency_hz=100.0)
