"""Fourier series of the connecting-rod force over the four-stroke cycle (4π of crank angle).

One piston's force F(θ) (:func:`thesis_repro.model.excitation.connecting_rod_force`, the listing's
``Force``) has period 4π in the crank angle θ [rad]; written as

    F(θ) = Re c_0 + 2 Re Σ_{k≥1} c_k e^{i k θ / 2},   c_k = (1/4π) ∫_0^{4π} F(θ) e^{−i k θ/2} dθ   [lbf]

harmonic k is engine order k/2. The curve is piecewise (thesis "Firing Model", Figure 6)
with three features that make a plain FFT of samples converge slowly or not at all:

* **jumps** at the region breakpoints (180°, 190°, … 720°): the samples are taken on a grid
  that has a node at every breakpoint, and a node on a jump gets the mean of the two
  one-sided limits. The trapezoidal rule on each smooth piece then errs by O(Δ²);
* **steep but smooth dips** just before 180° and 720°, of width ~1e-5 rad: the listing's
  ``cosine_offset`` (1e-5 rad, added so that cos(π/2 − θ − φ) never vanishes) moves the zero
  of the denominator away from that of the numerator. The default grid (Δ = 1.3e-6 rad)
  resolves them;
* **a pole** just after firing TDC: in region 1, T = T_max sin θ and the denominator
  R cos(π/2 − θ − φ + δ) = R sin(θ + (R/L) sin θ − δ) vanishes at θ₀ ≈ δ / (1 + R/L)
  = 6.9e-6 rad, where sin θ₀ ≠ 0: F ≈ ρ / (θ − θ₀), with F = −1.85e6 lbf at θ = 6.89e-6 rad.
  The integral exists only as a principal value. The series subtracts the periodic
  singular part ρ·¼·cot((θ − θ₀)/4) (same pole and residue; its coefficients are exactly
  ρ e^{−ikθ₀/2}/(4i), k ≥ 1, and 0 for k = 0) and samples the bounded remainder.

The RK4 kernel samples F at its stage times (every h/2 of time), so it sees the dips and
the pole only where a stage happens to fall: an O(h) difference between the two solutions
that shrinks as the step is reduced (docs/beyond-the-thesis.md).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numba import njit

from thesis_repro.model.excitation import ForceParameters, connecting_rod_force

#: Samples per 4π cycle: a multiple of 72, so every breakpoint at a multiple of 10° is a
#: node; Δ = 4π / N = 1.33e-6 rad.
DEFAULT_SAMPLES = 72 * 2 ** 17
#: Harmonics kept by the cache (k ≤ MAX_HARMONICS; order 8192, 204 kHz at 1500 rev/min).
MAX_HARMONICS = 2 ** 14


def rod_force_pole(params: ForceParameters) -> tuple[float, float]:
    """Location θ₀ [rad] and residue ρ = lim (θ − θ₀) F(θ) [lbf·rad] of the region-1 pole.

    θ₀ solves θ + (R/L) sin θ = δ (``cosine_offset``), by Newton's method; then
    ρ = T_max sin θ₀ / (R (1 + (R/L) cos θ₀)). With δ = 0 there is no pole (0/0 at θ = 0 is
    removable): returns (0, 0). Raises ``ValueError`` for δ < 0 (the pole would move into
    region 6, which this series does not treat) or a pole outside region 1.
    """
    offset = float(params.cosine_offset)
    if offset < 0:
        raise ValueError(f"cosine_offset: {offset!r} rad < 0 moves the pole of the rod force into region 6; "
                         f"only offsets >= 0 are handled")
    if offset == 0:
        return 0.0, 0.0
    ratio = float(params.crank_radius) / float(params.rod_length)
    theta = offset / (1.0 + ratio)
    for _ in range(50):  # Newton on θ + (R/L) sin θ − δ = 0 (converges in a few steps)
        step = (theta + ratio * math.sin(theta) - offset) / (1.0 + ratio * math.cos(theta))
        theta -= step
        if abs(step) <= 1e-16 * abs(theta):
            break
    if not 0.0 < theta <= float(params.b1):
        raise ValueError(f"cosine_offset: the rod-force pole at {theta!r} rad lies outside region 1 (0, b1]")
    residue = float(params.max_torque) * math.sin(theta) / (float(params.crank_radius)
                                                             * (1.0 + ratio * math.cos(theta)))
    return theta, residue


@njit(cache=True)
def _sample_force(params, n_samples):
    """F at θ_j = 4π j / N, j = 0 … N−1 [lbf]."""
    out = np.empty(n_samples)
    spacing = 4.0 * params.pi / n_samples
    for j in range(n_samples):
        out[j] = connecting_rod_force(j * spacing, params)
    return out


def _breakpoints(params: ForceParameters) -> np.ndarray:
    return np.array([params.b1, params.b2, params.b3, params.b4, params.b5, params.b6, params.b7, params.b8],
                    dtype=np.float64)


def _breakpoint_nodes(params: ForceParameters, n_samples: int) -> np.ndarray:
    """Grid index of every breakpoint b1…b8; ``ValueError`` if one falls between nodes."""
    breakpoints = _breakpoints(params)
    position = breakpoints * n_samples / (4.0 * float(params.pi))
    nodes = np.rint(position)
    off = np.abs(position - nodes)
    if np.any(off > 1e-6):
        worst = int(np.argmax(off))
        raise ValueError(f"n_samples: {n_samples} puts breakpoint b{worst + 1} = {breakpoints[worst]!r} rad "
                         f"between grid nodes (4π/n_samples apart); use a multiple of 72 for 10° breakpoints")
    return nodes.astype(np.int64) % n_samples


def _check_params(params: ForceParameters) -> ForceParameters:
    if not isinstance(params, ForceParameters):
        raise ValueError(f"params: expected ForceParameters, got {type(params).__name__}")
    if np.asarray(params.max_torque).dtype != np.float64:
        raise ValueError("params: the force parameters must be float64 (force_parameters(..., np.float64))")
    return params


@lru_cache(maxsize=4)
def _cached_series(params: ForceParameters, n_samples: int) -> np.ndarray:
    samples = _sample_force(params, n_samples)
    for angle, node in zip(_breakpoints(params), _breakpoint_nodes(params, n_samples), strict=True):
        # mean of the one-sided limits (b8 = 4π is node 0: the force wraps past it)
        left = connecting_rod_force(np.nextafter(angle, -np.inf), params)
        right = connecting_rod_force(np.nextafter(angle, np.inf), params)
        samples[node] = 0.5 * (left + right)
    theta0, residue = rod_force_pole(params)
    if residue != 0.0:
        angles = np.arange(n_samples) * (4.0 * float(params.pi) / n_samples)
        samples -= residue * 0.25 / np.tan((angles - theta0) / 4.0)
    count = min(MAX_HARMONICS, n_samples // 2 - 1)
    coefficients = np.fft.rfft(samples)[: count + 1] / n_samples
    if residue != 0.0:
        k = np.arange(1, count + 1)
        coefficients[1:] += residue * np.exp(-0.5j * k * theta0) / 4j
    coefficients.setflags(write=False)
    return coefficients


def force_series(params: ForceParameters, n_harmonics: int, n_samples: int = DEFAULT_SAMPLES) -> np.ndarray:
    """c_0 … c_K [lbf] of one piston's rod force, K = ``n_harmonics`` (harmonic k = order k/2).

    ``params`` must be float64 :class:`~thesis_repro.model.excitation.ForceParameters`;
    ``n_samples`` per 4π cycle must put every breakpoint on a node (default 72·2¹⁷). The
    result is cached per (params, n_samples) and read-only. Raises ``ValueError`` naming
    the parameter for a bad count or grid.
    """
    _check_params(params)
    if isinstance(n_samples, bool) or not isinstance(n_samples, (int, np.integer)) or n_samples < 16:
        raise ValueError(f"n_samples: must be an integer >= 16, got {n_samples!r}")
    limit = min(MAX_HARMONICS, n_samples // 2 - 1)
    if isinstance(n_harmonics, bool) or not isinstance(n_harmonics, (int, np.integer)) \
            or not 0 <= n_harmonics <= limit:
        raise ValueError(f"n_harmonics: must be an integer in [0, {limit}], got {n_harmonics!r}")
    return _cached_series(params, int(n_samples))[: int(n_harmonics) + 1]
