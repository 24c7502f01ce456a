"""Absorber tuning: the objective, the optimiser inside its bounds, the RK4 check, bad input."""

from __future__ import annotations

import numpy as np
import pytest

from thesis_repro.frequency.steady_state import sweep
from thesis_repro.frequency.tuning import band_energy, band_sums, speed_grid, tune, verify, with_parameters


def test_objective_is_the_mean_band_sum_at_point_19(project_config):
    rpms = speed_grid((3000.0, 4000.0), 3)
    table = sweep(with_parameters(project_config, "flywheel_1", {"ODF": 6.0}), "flywheel_1", rpms, max_order=1)
    assert band_energy(project_config, "flywheel_1", rpms, {"ODF": 6.0}) == pytest.approx(
        float(table["sum"].sel(point=19).mean()), rel=1e-12)


@pytest.mark.parametrize("design", ["flywheel_1", "roller_7"])
def test_band_sums_are_the_sweep_sums(project_config, design):
    """The batched objective is the sweep's band sum at each speed, bit for bit (the same
    machines and modal sums, without the order amplitudes and the Dataset)."""
    rpms = speed_grid((1500.0, 6000.0), 4)
    table = sweep(project_config, design, rpms, points=(19,), max_order=0.5)
    assert np.array_equal(band_sums(project_config, design, rpms), table["sum"].sel(point=19).values)


def test_tuning_improves_the_objective_inside_the_bounds(project_config):
    """A 7.92 in flywheel lowers a mode toward the band; a smaller one does better."""
    result = tune(project_config, "flywheel_1", {"ODF": (4.0, 8.0)}, rpm_range=(3000.0, 4000.0), n_speeds=3,
                  max_evaluations=12)
    assert 4.0 <= result.parameters["ODF"] <= 8.0
    assert result.objective < 0.9 * result.start_objective
    assert result.objective == pytest.approx(band_energy(project_config, "flywheel_1", result.rpms,
                                                         result.parameters), rel=1e-12)


def test_tuned_design_is_confirmed_by_rk4(project_config):
    """The RK4 band sum of a tuned flywheel agrees with the steady state (measured 1e-4)."""
    tuned = {"ODF": 3.411, "Lf": 0.3681}
    [(rpm, expected, rk4), (rpm_2, expected_2, rk4_2)] = verify(project_config, "flywheel_1",
                                                                [(tuned, 3000.0), (tuned, 4500.0)])
    assert (rpm, rpm_2) == (3000.0, 4500.0)
    assert rk4 == pytest.approx(expected, rel=1e-3) and rk4_2 == pytest.approx(expected_2, rel=1e-3)
    assert abs(expected_2 / expected - 1) > 0.01  # two speeds, two different checks


def test_bad_tuning_input_is_refused_before_any_evaluation(project_config):
    with pytest.raises(ValueError, match="bounds: 'ODX'"):
        tune(project_config, "flywheel_1", {"ODX": (4.0, 8.0)})
    with pytest.raises(ValueError, match="low < high"):
        tune(project_config, "flywheel_1", {"ODF": (8.0, 4.0)})
    with pytest.raises(ValueError, match="rpm_range"):
        tune(project_config, "flywheel_1", {"ODF": (4.0, 8.0)}, rpm_range=(4000.0, 3000.0))
    with pytest.raises(ValueError, match="bounds"):
        tune(project_config, "flywheel_1", {})
    with pytest.raises(ValueError, match="n_speeds"):
        speed_grid((3000.0, 4000.0), 0)
    with pytest.raises(ValueError, match="rejected"):  # an 8.5-9 in bore in a 7.92 in flywheel
        tune(project_config, "flywheel_1", {"IDF": (8.5, 9.0)}, n_speeds=2)


def test_impossible_geometry_is_named(project_config):
    with pytest.raises(ValueError, match="IDF"):
        with_parameters(project_config, "flywheel_1", {"IDF": 9.0})
    assert np.isfinite(band_energy(project_config, "flywheel_1", [3000.0], {"IDF": 2.0}))
