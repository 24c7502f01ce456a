"""The Fourier series of the rod force: its pole, and coefficients against adaptive quadrature."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import IntegrationWarning, quad

from thesis_repro.frequency.force_series import DEFAULT_SAMPLES, force_series, rod_force_pole
from thesis_repro.model.excitation import connecting_rod_force, force_parameters


@pytest.fixture(scope="module")
def params(project_config):
    return force_parameters(project_config.model["excitation"], np.float64, listing_pi=False)


@pytest.mark.parametrize("distance", [1e-10, -1e-10])
def test_the_force_has_the_predicted_pole(params, distance):
    """(θ − θ₀) F(θ) → ρ on both sides of θ₀ = 6.89e-6 rad (F ≈ ±5.9e7 lbf there)."""
    theta0, residue = rod_force_pole(params)
    assert theta0 == pytest.approx(1e-5 / (1 + 1.6 / 3.55), rel=1e-6)
    assert distance * connecting_rod_force(theta0 + distance, params) == pytest.approx(residue, rel=1e-4)


def quadrature_coefficient(params, k):
    """c_k = (1/4π) ∫ F e^{−ikθ/2} dθ, region by region; the pole by a Cauchy principal value."""
    theta0, _ = rod_force_pole(params)
    edges = [0.0] + [float(getattr(params, f"b{i}")) for i in range(1, 9)]
    total = 0.0
    for part, sign in ((np.cos, 1.0), (np.sin, -1.0)):
        def integrand(t, part=part):
            return connecting_rod_force(t, params) * part(k * t / 2)
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            a_in, b_in = np.nextafter(a, np.inf), np.nextafter(b, -np.inf)
            if a == 0.0:  # region 1: the principal value near the pole, then the rest
                total += sign * quad(lambda t: integrand(t) * (t - theta0), 0.0, 1e-3, weight="cauchy",
                                     wvar=theta0, limit=400)[0] * (1 if sign > 0 else 1j)
                a_in = 1e-3
            value = quad(integrand, a_in, b_in, limit=4000, epsabs=1e-13,
                         points=[a_in + 1e-5, a_in + 1e-4, b_in - 1e-4, b_in - 1e-5])[0]
            total += sign * value * (1 if sign > 0 else 1j)
    return total / (4 * math.pi)


@pytest.mark.parametrize("k", [0, 1, 7])
def test_coefficients_against_adaptive_quadrature(params, k):
    """Measured agreement ~1e-8 relative (quadrature near the sharp dips is the limit)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IntegrationWarning)
        expected = quadrature_coefficient(params, k)
    assert abs(force_series(params, 8)[k] - expected) < 1e-6 * abs(expected)


def test_coefficients_converge_with_the_grid(params):
    """Twice the samples changes every c_k, k ≤ 4000, by < 1e-5 lbf (measured 1.3e-6 lbf, the
    O(Δ²) error at the sharp dips; c_0 = 494 lbf, the in-band c_k are 1–30 lbf)."""
    coarse = force_series(params, 4000)
    fine = force_series(params, 4000, n_samples=2 * DEFAULT_SAMPLES)
    assert np.max(np.abs(coarse - fine)) < 1e-5


def test_a_grid_missing_a_breakpoint_is_refused(params):
    with pytest.raises(ValueError, match="n_samples"):
        force_series(params, 8, n_samples=2 ** 20)


def test_float32_parameters_are_refused(project_config):
    params32 = force_parameters(project_config.model["excitation"], np.float32, listing_pi=False)
    with pytest.raises(ValueError, match="float64"):
        force_series(params32, 8)


def test_too_many_harmonics_are_refused(params):
    with pytest.raises(ValueError, match="n_harmonics"):
        force_series(params, 10 ** 9)
