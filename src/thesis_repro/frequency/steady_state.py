"""The exact periodic steady state of a case, harmonic by harmonic in the frequency domain.

Every piston force repeats every two revolutions, F_p(t) = F(Ω t + φ_p) with the crank
speed Ω = 2π rpm / 60 [rad/s]. With the Fourier series F(θ) = Re c_0 + 2 Re Σ c_k e^{ikθ/2}
(:mod:`thesis_repro.frequency.force_series`), harmonic k has the frequency ω_k = k Ω / 2 and the load
vector B (c_k e^{ikφ_p/2})_p, and the periodic solution of the linear model
(:mod:`thesis_repro.frequency.linear`) is

    q(t) = Re Q_0 + 2 Re Σ_{k≥1} Q_k e^{i ω_k t},   (−ω_k² M + i ω_k C + K) Q_k = B F_k (+ f_const, k = 0).

Each harmonic is solved by modal superposition of the state-space form, Q_k = V_q (iω_k − Λ)⁻¹
V⁻¹ [0; M⁻¹ B F_k] (exactly the linear solve above; ``tests/test_steady_state.py`` checks
both agree), then q is synthesised at the sample times of the corrected output window (the
last 4096 samples before 150 revolutions, every 200 µs) and reduced to the thesis's band
statistics with :func:`thesis_repro.spectral.band_statistics` — the same function that
analyses the RK4 output.

Harmonics are kept up to ``max_frequency_hz``: the window is sampled at 5 kHz, so response
at any frequency aliases into the 150–550 Hz band, and the chain's lightly damped modes
reach 111 kHz. With the default 50 kHz the band statistics are within 2.1e-5 of those with
200 kHz, at every speed and design tried (docs/beyond-the-thesis.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr
from numba import njit
from scipy.signal import czt

from thesis_repro.config.case import case_config
from thesis_repro.frequency.force_series import MAX_HARMONICS, force_series
from thesis_repro.frequency.linear import LinearModel, linear_model
from thesis_repro.frequency.modal import eigensystem
from thesis_repro.solver.inputs import window_steps
from thesis_repro.spectral import THESIS_POINTS, band_statistics

#: Highest harmonic frequency kept [Hz] (see the module docstring).
DEFAULT_MAX_FREQUENCY_HZ = 50_000.0
#: The fidelity whose machine and window the steady state describes.
STEADY_FIDELITY = "corrected"


class HarmonicSolver:
    """(−ω² M + i ω C + K)⁻¹ B for some output DOFs, by modal superposition.

    Built once per linear model (one eigendecomposition of the state matrix); each call
    then costs O(n_modes × n_frequencies), in a compiled loop (small complex matrix
    products through a multi-threaded BLAS are slow on a busy two-core machine).
    """

    def __init__(self, model: LinearModel, output_dofs):
        dofs = np.asarray(output_dofs, dtype=np.int64)
        if dofs.ndim != 1 or dofs.size == 0 or dofs.min() < 0 or dofs.max() >= model.n_dof:
            raise ValueError(f"output_dofs: need DOF indices in [0, {model.n_dof - 1}], got {output_dofs!r}")
        self.model = model
        self.output_dofs = dofs
        self.eigenvalues, vectors = eigensystem(model)
        n = model.n_dof
        rates = np.vstack([np.zeros((n, model.piston_load.shape[1] + 1)),
                           np.column_stack([model.piston_load, model.constant_load]) / model.mass[:, None]])
        self._modal_inputs = np.ascontiguousarray(np.linalg.solve(vectors, rates))  # V⁻¹ [0; M⁻¹ (B | f)]
        self._outputs = np.ascontiguousarray(vectors[dofs])

    def response(self, omega, piston_forces, constant: bool = False) -> np.ndarray:
        """Complex amplitudes Q [in or rad] of the output DOFs, (n_out, n_freq).

        ``omega`` (n_freq,) angular frequencies [rad/s]; ``piston_forces`` (n_pistons, n_freq)
        complex force amplitudes [lbf]; ``constant`` adds f_const to the ω = 0 column(s).
        """
        omega = np.ascontiguousarray(omega, dtype=np.float64)
        static = (omega == 0) if constant else np.zeros(omega.shape, dtype=bool)
        loads = np.vstack([np.asarray(piston_forces, dtype=np.complex128), static[None, :]])
        return _modal_sum(self._outputs, self._modal_inputs, self.eigenvalues, omega, loads)


@njit(cache=True)
def _modal_sum(outputs, modal_inputs, eigenvalues, omega, loads):
    """Σ_j outputs[o, j] (modal_inputs[j] · loads[:, f]) / (i ω_f − λ_j), (n_out, n_freq)."""
    n_out, n_modes = outputs.shape
    result = np.zeros((n_out, omega.shape[0]), dtype=np.complex128)
    for f in range(omega.shape[0]):
        for j in range(n_modes):
            load = 0j
            for p in range(loads.shape[0]):
                load += modal_inputs[j, p] * loads[p, f]
            amplitude = load / (1j * omega[f] - eigenvalues[j])
            for o in range(n_out):
                result[o, f] += outputs[o, j] * amplitude
    return result


@dataclass(frozen=True)
class SteadyState:
    """The periodic steady state of one case at the output points.

    Attributes:
        rpm: engine speed [rev/min].
        points: mass points (numbered from 1) of the columns.
        time_s: (n_samples,) sample times of the corrected window [s].
        displacement: (n_samples, n_points) displacement y [in] at those times.
        harmonics: (K + 1, n_points) complex amplitudes Q_k [in]; y = Re Q_0 + 2 Re Σ Q_k e^{iω_k t}.
        harmonic_frequency_hz: (K + 1,) ω_k / 2π = k rpm / 120 [Hz] (harmonic k = order k/2).
    """

    rpm: float
    points: tuple[int, ...]
    time_s: np.ndarray
    displacement: np.ndarray
    harmonics: np.ndarray
    harmonic_frequency_hz: np.ndarray

    def statistics(self) -> dict[str, float]:
        """The thesis's band statistics ``{"sum_<p>", "max_<p>"}`` [in] of each point."""
        result = {}
        for column, point in enumerate(self.points):
            stats = band_statistics(self.displacement[:, column])
            result[f"sum_{point}"] = stats.sum
            result[f"max_{point}"] = stats.max
        return result

    def order_amplitude(self, order: float) -> np.ndarray:
        """Amplitude [in] of engine order ``order`` (a multiple of 0.5) at each point."""
        k = 2 * order
        if not (float(k).is_integer() and 0 <= k < self.harmonics.shape[0]):
            raise ValueError(f"order: {order!r} is not a half order within the {self.harmonics.shape[0] - 1} "
                             f"harmonics kept")
        return (1.0 if k == 0 else 2.0) * np.abs(self.harmonics[int(k)])


def check_steady_case(case: dict) -> None:
    """Raise ``ValueError`` naming the setting if the case's window or clock is not the
    corrected fidelity's (exact time ``switches.time_drift = false``, ``solver.window =
    before_end``), before any work."""
    if case["switches"]["time_drift"]:
        raise ValueError(f"switches.time_drift = true in case {case['design']} at {case['rpm']} rev/min: the "
                         f"listing's drifting clock runs the excitation at 0.953674 x the speed; the steady "
                         f"state needs exact time (corrected fidelity)")
    if case["solver"]["window"] != "before_end":
        raise ValueError(f"solver.window = {case['solver']['window']!r}: the steady state is sampled in the "
                         f"corrected window 'before_end'")


def harmonic_count(rpm: float, max_frequency_hz: float) -> int:
    """Harmonics k = 1 … K with k · rpm / 120 ≤ ``max_frequency_hz`` [Hz]; ``rpm`` [rev/min]."""
    if not rpm > 0:
        raise ValueError(f"rpm: must be > 0 rev/min, got {rpm!r}")
    if not max_frequency_hz > 0:
        raise ValueError(f"max_frequency_hz: must be > 0 Hz, got {max_frequency_hz!r}")
    count = int(np.floor(max_frequency_hz * 120.0 / rpm + 1e-9))
    if count > MAX_HARMONICS:
        raise ValueError(f"max_frequency_hz: {max_frequency_hz:g} Hz needs {count} harmonics at {rpm:g} rev/min, "
                         f"more than the {MAX_HARMONICS} the force series keeps")
    return count


def window_times(case: dict) -> np.ndarray:
    """Sample times t = t_start + step · dt [s] of the case's corrected output window."""
    solver = case["solver"]
    first, _ = window_steps(case)
    steps = first + solver["sample_every"] * np.arange(solver["n_samples"])
    return solver["t_start"] + steps * solver["dt"]


def _point_dofs(points, n_points: int) -> tuple[tuple[int, ...], np.ndarray]:
    points = tuple(int(p) for p in points)
    if not points or min(points) < 1 or max(points) > n_points:
        raise ValueError(f"points: mass points must be in 1 … {n_points}, got {points!r}")
    return points, np.array(points) - 1


def _harmonics(solver: HarmonicSolver, rpm: float, max_frequency_hz: float):
    model = solver.model
    count = harmonic_count(rpm, max_frequency_hz)
    k = np.arange(count + 1)
    omega = k * (np.pi * rpm / 60.0)  # ω_k = k Ω / 2
    series = force_series(model.force_parameters, count)
    forces = series[None, :] * np.exp(0.5j * k[None, :] * model.piston_phases[:, None])
    return solver.response(omega, forces, constant=True).T, omega


def synthesise(harmonics, omega_1: float, t0: float, step: float, n_samples: int) -> np.ndarray:
    """y(t_m) = Re Q_0 + 2 Re Σ_{k≥1} Q_k e^{i k ω_1 t_m} at t_m = t0 + m·step, m < ``n_samples``.

    ``harmonics`` (K + 1, n_out) complex Q_k [in or rad], ``omega_1`` the fundamental [rad/s],
    ``t0``, ``step`` [s]. Σ_k b_k (e^{iω_1 step})^{km} is a polynomial in e^{iω_1 step m},
    evaluated at all m at once by the chirp z-transform (Bluestein, O((K + N) log)).
    Returns (n_samples, n_out).
    """
    harmonics = np.asarray(harmonics, dtype=np.complex128)
    k = np.arange(harmonics.shape[0])
    turn = 2 * np.pi
    start = np.exp(1j * ((k * ((omega_1 * t0) % turn)) % turn))
    coefficients = harmonics.T * np.where(k == 0, 1.0, 2.0) * start
    return czt(coefficients, m=n_samples, w=np.exp(1j * ((omega_1 * step) % turn)), a=1.0).real.T


def _steady_state(solver: HarmonicSolver, case: dict, points, max_frequency_hz: float) -> SteadyState:
    rpm = float(case["rpm"])
    harmonics, omega = _harmonics(solver, rpm, max_frequency_hz)
    times = window_times(case)
    step = case["solver"]["sample_every"] * case["solver"]["dt"]
    displacement = synthesise(harmonics, omega[1] if omega.size > 1 else 0.0, times[0], step, times.size)
    return SteadyState(rpm=rpm, points=points, time_s=times, displacement=displacement, harmonics=harmonics,
                       harmonic_frequency_hz=omega / (2 * np.pi))


def steady_state(case: dict, points=THESIS_POINTS, max_frequency_hz: float = DEFAULT_MAX_FREQUENCY_HZ) -> SteadyState:
    """The periodic steady state of one case at mass points ``points`` (numbered from 1).

    ``case`` must be corrected-fidelity (float64, real moments, exact time, window
    ``before_end``); harmonics up to ``max_frequency_hz`` [Hz]. Raises ``ValueError`` naming
    the setting otherwise.
    """
    check_steady_case(case)
    model = linear_model(case)
    points, dofs = _point_dofs(points, model.n_points)
    harmonic_count(float(case["rpm"]), max_frequency_hz)
    return _steady_state(HarmonicSolver(model, dofs), case, points, max_frequency_hz)


def _same_machine(a: LinearModel, b: LinearModel) -> bool:
    return a.force_parameters == b.force_parameters and all(
        np.array_equal(x, y) for x, y in ((a.mass, b.mass), (a.stiffness, b.stiffness), (a.damping, b.damping),
                                          (a.piston_load, b.piston_load), (a.piston_phases, b.piston_phases),
                                          (a.constant_load, b.constant_load)))


def sweep(config: dict, design: str, rpms, points=THESIS_POINTS, max_frequency_hz: float = DEFAULT_MAX_FREQUENCY_HZ,
          max_order: float = 12.0) -> xr.Dataset:
    """Band statistics and order amplitudes of ``design`` at every speed of ``rpms`` [rev/min].

    The eigendecomposition is reused while the machine does not change with speed (every
    design but the speed-dependent absorbers). Returns a Dataset with ``sum`` and ``max``
    (rpm, point) [in] — the thesis's statistics of the corrected window — and
    ``order_amplitude`` (rpm, order, point) [in] for the half orders 0.5 … ``max_order``
    (a waterfall / order-tracking plot).
    """
    if design not in config["design_table"]:
        raise ValueError(f"design: {design!r} is not defined; allowed: {', '.join(sorted(config['design_table']))}")
    grid = np.asarray(rpms, dtype=np.float64)
    if grid.ndim != 1 or grid.size == 0 or not np.all(grid > 0):
        raise ValueError(f"rpms: need a 1-D array of positive speeds [rev/min], got {rpms!r}")
    orders = 0.5 * np.arange(1, int(np.floor(2 * max_order)) + 1)
    if orders.size == 0:
        raise ValueError(f"max_order: must be >= 0.5, got {max_order!r}")
    for rpm in (grid.min(), grid.max()):
        check_steady_case(case_config(config, design, float(rpm), STEADY_FIDELITY))
        if 2 * orders[-1] > harmonic_count(float(rpm), max_frequency_hz):
            raise ValueError(f"max_order: order {orders[-1]:g} lies above max_frequency_hz = "
                             f"{max_frequency_hz:g} Hz at {rpm:g} rev/min")
    first = linear_model(case_config(config, design, float(grid[0]), STEADY_FIDELITY))
    point_numbers, dofs = _point_dofs(points, first.n_points)
    statistics = {"sum": np.empty((grid.size, len(points))), "max": np.empty((grid.size, len(points)))}
    amplitude = np.empty((grid.size, orders.size, len(points)))
    solver = HarmonicSolver(first, dofs)
    for i, rpm in enumerate(grid):
        case = case_config(config, design, float(rpm), STEADY_FIDELITY)
        model = linear_model(case)
        if not _same_machine(solver.model, model):
            solver = HarmonicSolver(model, dofs)
        state = _steady_state(solver, case, point_numbers, max_frequency_hz)
        stats = state.statistics()
        for column, point in enumerate(point_numbers):
            statistics["sum"][i, column] = stats[f"sum_{point}"]
            statistics["max"][i, column] = stats[f"max_{point}"]
        amplitude[i] = [state.order_amplitude(order) for order in orders]
    coords = {"rpm": ("rpm", grid, {"units": "rev/min"}), "point": list(point_numbers),
              "order": ("order", orders, {"units": "1"})}
    return xr.Dataset(
        {
            "sum": (("rpm", "point"), statistics["sum"],
                    {"units": "in", "long_name": "sum of |X_k| over bins 123-451 (PSPlot)"}),
            "max": (("rpm", "point"), statistics["max"],
                    {"units": "in", "long_name": "max of |X_k| over bins 123-451 (PSPlot)"}),
            "order_amplitude": (("rpm", "order", "point"), amplitude,
                                {"units": "in", "long_name": "amplitude of the engine order"}),
        },
        coords=coords,
        attrs={"design": design, "fidelity": STEADY_FIDELITY, "max_frequency_hz": max_frequency_hz},
    )
