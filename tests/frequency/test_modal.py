"""Modes of the linear model: the pinned beam against the closed form and against RK4;
the Campbell diagram's speed dependence and critical speeds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from helpers.beam import SPAN, first_mode_shape, second_moment_of_area, uniform_beam_case, zero_crossing_frequency
from thesis_repro.frequency.campbell import campbell, critical_grid, critical_speeds, engine_orders
from thesis_repro.frequency.linear import linear_model
from thesis_repro.frequency.modal import damped_frequencies, modes
from thesis_repro.solver.simulate import simulate

DIAMETER = 2.25   # in
ELEMENT = 1.025   # in
EI = 3e7 * second_moment_of_area(DIAMETER)           # lbf·in²
MU = 0.28 / 386 * math.pi * DIAMETER ** 2 / 4         # lbf·s²/in per in


def euler_bernoulli_hz(n):
    """Pinned-pinned uniform beam: f_n = n² π / (2 l²) √(EI/μ)."""
    return n * n * math.pi / (2 * SPAN ** 2) * math.sqrt(EI / MU)


def rayleigh_hz(n):
    """The same beam with rotary inertia: f_n / √(1 + (nπ r/l)²), r² the model's rotary inertia
    per unit mass and length: D²/16 of the section plus L²/12 of each lumped slice."""
    radius2 = DIAMETER ** 2 / 16 + ELEMENT ** 2 / 12
    return euler_bernoulli_hz(n) / math.sqrt(1 + (n * math.pi) ** 2 * radius2 / SPAN ** 2)


@pytest.fixture
def beam_modes(make_case):
    return modes(linear_model(uniform_beam_case(make_case)))


def test_first_beam_mode_against_the_closed_form(beam_modes):
    """Within 1 % of 527.9 Hz (the model has rotary inertia, which the formula ignores)."""
    assert beam_modes.frequency_hz[0] == pytest.approx(euler_bernoulli_hz(1), rel=0.01)


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5])
def test_beam_modes_against_the_rayleigh_beam(beam_modes, n):
    """With rotary inertia in the formula, what is left is the lumped-mass discretisation
    error, which grows as (n / 18 elements)²: measured −0.07 %, −0.28 %, −0.6 %, −1.1 %,
    −1.6 % for n = 1…5; allowed 0.1 % × n². (Against the plain Euler–Bernoulli formula the
    errors are −0.7 … −13 %, mostly rotary inertia.)"""
    assert beam_modes.frequency_hz[n - 1] == pytest.approx(rayleigh_hz(n), rel=1e-3 * n * n)


@pytest.mark.parametrize("n", [1, 2, 3])
def test_beam_mode_shapes_are_sines(beam_modes, n):
    x = np.arange(19) * ELEMENT
    shape = beam_modes.shapes[:19, n - 1].real
    sine = np.sin(n * math.pi * x / SPAN)
    assert abs(shape @ sine) / (np.linalg.norm(shape) * np.linalg.norm(sine)) > 0.9999


def test_undamped_beam_has_undamped_modes(beam_modes):
    assert np.max(np.abs(beam_modes.damping_ratio)) < 1e-10
    assert beam_modes.real_eigenvalues.size == 0


def test_first_mode_against_the_rk4_dynamic_test(make_case, beam_modes):
    """The dynamic test of test_beam_physics (half sine released, undamped, RK4 measures
    ~524.4 Hz by zero crossings) agrees with the modal f1 to 1e-5 (measured 2e-7)."""
    case = uniform_beam_case(make_case, duration=0.05, sample_every=10)
    result = simulate(case, initial_positions=first_mode_shape())
    measured = zero_crossing_frequency(result.displacement[:, 9], 10 * 1e-6)
    assert measured == pytest.approx(beam_modes.frequency_hz[0], rel=1e-5)


def test_decay_factor_is_that_of_the_slowest_mode(make_case):
    found = modes(linear_model(make_case("free_end", 3000, "corrected")))
    slowest = np.min(-found.eigenvalues.real)
    assert found.decay_factor(1.0) == pytest.approx(math.exp(-slowest))
    assert 0 < found.decay_factor(2.0) < found.decay_factor(1.0) < 1


def test_engine_orders_reach_the_band_top():
    np.testing.assert_allclose(engine_orders(550.0, 6000.0), np.arange(1, 12) * 0.5)
    with pytest.raises(ValueError, match="max_rpm"):
        engine_orders(550.0, 0.0)


def test_chain_frequencies_do_not_depend_on_speed(project_config):
    table = campbell(project_config, "free_end", [1500.0, 6000.0], n_modes=4)
    np.testing.assert_array_equal(table["frequency_hz"].values[0], table["frequency_hz"].values[1])


def test_roller_pendulum_frequency_is_proportional_to_speed(project_config):
    """Centrifugal stiffness K Ω²: the roller's own mode sits at a fixed engine order."""
    table = campbell(project_config, "roller_7", [3000.0, 6000.0], n_modes=1)
    low, high = table["frequency_hz"].values[:, 0]
    assert high / low == pytest.approx(2.0, rel=0.01)


def test_critical_speed_is_where_the_order_line_meets_the_mode(project_config):
    """No half order up to 5.5 meets the free end's first mode (1134 Hz) below 6000 rpm;
    order 22.5 does, at rpm = 60 f1 / 22.5."""
    assert critical_speeds(project_config, "free_end", n_modes=3) == []
    first = campbell(project_config, "free_end", [1500.0, 6000.0], n_modes=1)["frequency_hz"].values[0, 0]
    found = critical_speeds(project_config, "free_end", orders=[22.5], n_modes=1)
    assert len(found) == 1
    assert found[0].rpm == pytest.approx(60 * first / 22.5, rel=1e-9)
    assert found[0].frequency_hz == pytest.approx(first, rel=1e-9)


def test_campbell_names_a_bad_argument(project_config):
    with pytest.raises(ValueError, match="rpms"):
        campbell(project_config, "free_end", [3000.0])
    with pytest.raises(ValueError, match="design"):
        campbell(project_config, "no_such_design", [1500.0, 6000.0])


@pytest.mark.parametrize("design", ["free_end", "roller_7", "elastomer_1"])
def test_campbell_is_the_modes_at_each_speed(project_config, make_case, design):
    """One linear model per design, its Ω² entry updated per speed, eigenvalues without vectors:
    bit for bit the modes of the model built at each speed."""
    speeds = [1500.0, 2750.0, 6000.0]
    table = campbell(project_config, design, speeds, n_modes=5)
    for i, rpm in enumerate(speeds):
        model = linear_model(make_case(design, rpm, "corrected"))
        assert np.array_equal(table["frequency_hz"].values[i], modes(model).frequency_hz[:5])
        frequency, damping = damped_frequencies(model)
        assert np.array_equal(frequency, modes(model).frequency_hz)
        assert np.array_equal(damping, modes(model).damping_ratio)
        assert np.array_equal(table["damping_ratio"].values[i], modes(model).damping_ratio[:5])


def test_critical_speeds_reuse_the_campbell_table(project_config):
    """Given its own grid's Campbell table the crossings are those found without it; a table on
    another grid is refused (negative control)."""
    grid = critical_grid((1500.0, 6000.0), 250.0)
    table = campbell(project_config, "roller_1", grid, n_modes=3)
    alone = critical_speeds(project_config, "roller_1", n_modes=3, grid_step=250.0)
    assert alone
    assert critical_speeds(project_config, "roller_1", n_modes=3, grid_step=250.0, table=table) == alone
    with pytest.raises(ValueError, match="table"):
        critical_speeds(project_config, "roller_1", n_modes=3, grid_step=50.0, table=table)
