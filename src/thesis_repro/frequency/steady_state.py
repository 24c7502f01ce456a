"""The exact periodic steady state of a case, harmonic by harmonic in the frequency domain.

Every piston force repeats every two revolutions, F_p(t) = F(Ω t + φ_p) with the crank
speed Ω = 2π rpm / 60 [rad/s]. With the Fourier series F(θ) = Re c_0 + 2 Re Σ c_k e^{ikθ/2}
(:mod:`thesis_repro.frequency.force_series`), harmonic k has the frequency ω_k = k Ω / 2 and the load
vector B (c_k e^{ikφ_p/2})_p, and the periodic solution of the linear model
(:mod:`thesis_repro.frequency.linear`) is

    q(t) = Re Q_0 + 2 Re Σ_{k≥1} Q_k e^{i ω_k t},   (−ω_k² M + i ω_k C + K) Q_k = B F_k (+ f_const, k = 0).

Each harmonic is solved by modal superposition of the state-space form, Q_k = V_q (iω_k − Λ)⁻¹
V⁻¹ [0; M⁻¹ B F_k] (exactly the linear solve above; ``tests/frequency/test_steady_state.py`` checks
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
from functools import lru_cache

import numpy as np
import xarray as xr
from numba import njit
from scipy.signal import CZT

from thesis_repro.config.case import Case, case_config
from thesis_repro.config.configuration import Config
from thesis_repro.frequency.force_series import MAX_HARMONICS, force_series
from thesis_repro.frequency.linear import (
    LinearModel,
    centrifugal_speed_squared,
    check_speed_family,
    linear_model,
    speed_family,
)
from thesis_repro.frequency.modal import eigensystem
from thesis_repro.solver.inputs import window_steps
from thesis_repro.spectral import THESIS_POINTS, band_statistics

#: Highest harmonic frequency kept [Hz] (see the module docstring).
DEFAULT_MAX_FREQUENCY_HZ = 50_000.0
#: The fidelity whose machine and window the steady state describes.
STEADY_FIDELITY = "corrected"


class HarmonicSolver:
    """(−ω² M + i ω C + K)⁻¹ B for some output DOFs, by modal superposition.

    Built once per linear model (one eigendecomposition of the state matrix). The response
    is computed in two compiled steps: the modal loads G = V⁻¹ [0; M⁻¹ (B | f)] · loads, which
    do not depend on the frequencies (the force series does not depend on the speed), then
    Σ_j V_q[o, j] G[j] / (iω − λ_j), O(n_out × n_modes) per frequency. Both loops run over
    contiguous frequency rows, so the compiler vectorises them (small complex matrix
    products through a multi-threaded BLAS are slow on a busy two-core machine).
    """

    def __init__(self, model: LinearModel, output_dofs, update_dofs=()):
        """``output_dofs``: DOF indices of the response rows; ``update_dofs``: DOFs a whose unit
        rate column e_{n+a} of the state (the input of a stiffness change on a, see
        :class:`FamilySolver`) gets modal inputs too (:meth:`update_response`)."""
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
        update = np.asarray(update_dofs, dtype=np.int64)
        columns = np.zeros((2 * n, update.size))
        columns[n + update, np.arange(update.size)] = 1.0
        self._update_inputs = (np.linalg.solve(vectors, columns).T if update.size
                               else np.zeros((0, 2 * n))).astype(np.complex128)

    def update_response(self, omega, modal_loads) -> tuple[np.ndarray, np.ndarray]:
        """The response of :meth:`modal_response` (n_out, n_freq) and R_0 e_{n+a} at the output
        DOFs for each update DOF a (n_update, n_out, n_freq) [in or rad per unit load], at the
        angular frequencies ``omega`` [rad/s], in one pass over the poles (:func:`_update_response`)."""
        omega = np.ascontiguousarray(omega, dtype=np.float64)
        modal_loads = np.ascontiguousarray(modal_loads, dtype=np.complex128)
        if modal_loads.shape[0] != self.eigenvalues.shape[0] or modal_loads.shape[1] < omega.shape[0]:
            raise ValueError(f"modal_loads: need ({self.eigenvalues.shape[0]}, >= {omega.shape[0]}), "
                             f"got {modal_loads.shape}")
        return _update_response(self._outputs, modal_loads, np.ascontiguousarray(self._update_inputs),
                                self.eigenvalues, omega)

    def modal_loads(self, loads) -> np.ndarray:
        """G (n_modes, n_freq) [1/s per unit of Q] of ``loads`` (n_pistons + 1, n_freq): the
        complex rod-force amplitudes of each piston [lbf], then the multiple of f_const."""
        return _modal_loads(self._modal_inputs, np.ascontiguousarray(loads, dtype=np.complex128))

    def modal_response(self, omega, modal_loads) -> np.ndarray:
        """Complex amplitudes Q [in or rad] (n_out, n_freq) for the modal loads ``modal_loads``
        (n_modes, ≥ n_freq; the first n_freq columns are used) at the angular frequencies
        ``omega`` (n_freq,) [rad/s]."""
        omega = np.ascontiguousarray(omega, dtype=np.float64)
        modal_loads = np.ascontiguousarray(modal_loads, dtype=np.complex128)
        if modal_loads.shape != (self.eigenvalues.shape[0], modal_loads.shape[1]) \
                or modal_loads.shape[1] < omega.shape[0]:
            raise ValueError(f"modal_loads: need ({self.eigenvalues.shape[0]}, >= {omega.shape[0]}), "
                             f"got {modal_loads.shape}")
        return _modal_response(self._outputs, modal_loads, self.eigenvalues, omega)

    def response(self, omega, piston_forces, constant: bool = False) -> np.ndarray:
        """Complex amplitudes Q [in or rad] of the output DOFs, (n_out, n_freq).

        ``omega`` (n_freq,) angular frequencies [rad/s]; ``piston_forces`` (n_pistons, n_freq)
        complex force amplitudes [lbf]; ``constant`` adds f_const to the ω = 0 column(s).
        """
        omega = np.ascontiguousarray(omega, dtype=np.float64)
        static = (omega == 0) if constant else np.zeros(omega.shape, dtype=bool)
        loads = np.vstack([np.asarray(piston_forces, dtype=np.complex128), static[None, :]])
        return self.modal_response(omega, self.modal_loads(loads))


@njit(cache=True, error_model="numpy")
def _add_product(out, weight, values):
    """out[f] += weight · values[f] for f < len(out) (complex, in place; values may be longer)."""
    for f in range(out.shape[0]):
        out[f] += weight * values[f]


@njit(cache=True, error_model="numpy")
def _divide_by_pole(out, numerator, omega, eigenvalue):
    """out[f] = numerator[f] / (i ω_f − λ), with the arithmetic of numba's (CPython's) complex
    division (Smith's scaling by the larger part of the denominator), written without
    branches so that the loop vectorises; the denominator is never zero for λ ≠ i ω_f."""
    minus_real = 0.0 - eigenvalue.real
    for f in range(out.shape[0]):
        re, im = numerator[f].real, numerator[f].imag
        d_im = omega[f] - eigenvalue.imag
        by_real = abs(minus_real) >= abs(d_im)
        ratio = (d_im if by_real else minus_real) / (minus_real if by_real else d_im)
        scale = (minus_real + d_im * ratio) if by_real else (minus_real * ratio + d_im)
        out[f] = complex(((re + im * ratio) if by_real else (re * ratio + im)) / scale,
                         ((im - re * ratio) if by_real else (im * ratio - re)) / scale)


@njit(cache=True, error_model="numpy")
def _modal_loads(modal_inputs, loads):
    """G[j, f] = Σ_p modal_inputs[j, p] loads[p, f], (n_modes, n_freq)."""
    n_modes, n_inputs = modal_inputs.shape
    result = np.zeros((n_modes, loads.shape[1]), dtype=np.complex128)
    for j in range(n_modes):
        for p in range(n_inputs):
            _add_product(result[j], modal_inputs[j, p], loads[p])
    return result


@njit(cache=True, error_model="numpy")
def _modal_response(outputs, modal_loads, eigenvalues, omega):
    """Σ_j outputs[o, j] modal_loads[j, f] / (i ω_f − λ_j), (n_out, n_freq); modal_loads may
    have more columns than ω has frequencies (the first ones are used)."""
    n_out, n_modes = outputs.shape
    result = np.zeros((n_out, omega.shape[0]), dtype=np.complex128)
    amplitude = np.empty(omega.shape[0], dtype=np.complex128)
    for j in range(n_modes):
        _divide_by_pole(amplitude, modal_loads[j], omega, eigenvalues[j])
        for o in range(n_out):
            _add_product(result[o], outputs[o, j], amplitude)
    return result


@njit(cache=True, error_model="numpy")
def _update_response(outputs, modal_loads, update_inputs, eigenvalues, omega):
    """Σ_j outputs[o, j] modal_loads[j, f] / (i ω_f − λ_j), (n_out, n_freq), and
    Σ_j outputs[o, j] update_inputs[u, j] / (i ω_f − λ_j), (n_update, n_out, n_freq), with one
    division per pole and frequency (1/(iω − λ) times the loads: rounding differs from
    :func:`_modal_response`'s division of the loads)."""
    n_out, n_modes = outputs.shape
    n_update = update_inputs.shape[0]
    n_freq = omega.shape[0]
    response = np.zeros((n_out, n_freq), dtype=np.complex128)
    update = np.zeros((n_update, n_out, n_freq), dtype=np.complex128)
    ones = np.ones(n_freq, dtype=np.complex128)
    pole = np.empty(n_freq, dtype=np.complex128)
    amplitude = np.empty(n_freq, dtype=np.complex128)
    for j in range(n_modes):
        _divide_by_pole(pole, ones, omega, eigenvalues[j])
        for f in range(n_freq):
            amplitude[f] = modal_loads[j, f] * pole[f]
        for o in range(n_out):
            _add_product(response[o], outputs[o, j], amplitude)
            for u in range(n_update):
                _add_product(update[u, o], outputs[o, j] * update_inputs[u, j], pole)
    return response, update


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


def check_steady_case(case: Case) -> None:
    """Raise ``ValueError`` naming the setting if the case's window or clock is not the
    corrected fidelity's (exact time ``switches.time_drift = false``, ``solver.window =
    before_end``), before any work."""
    if case.switches["time_drift"]:
        raise ValueError(f"switches.time_drift = true in case {case.design} at {case.rpm} rev/min: the "
                         f"listing's drifting clock runs the excitation at 0.953674 x the speed; the steady "
                         f"state needs exact time (corrected fidelity)")
    if case.solver["window"] != "before_end":
        raise ValueError(f"solver.window = {case.solver['window']!r}: the steady state is sampled in the "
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


def window_times(case: Case) -> np.ndarray:
    """Sample times t = t_start + step · dt [s] of the case's corrected output window."""
    solver = case.solver
    first, _ = window_steps(case)
    steps = first + solver["sample_every"] * np.arange(solver["n_samples"])
    return solver["t_start"] + steps * solver["dt"]


def _point_dofs(points, n_points: int) -> tuple[tuple[int, ...], np.ndarray]:
    points = tuple(int(p) for p in points)
    if not points or min(points) < 1 or max(points) > n_points:
        raise ValueError(f"points: mass points must be in 1 … {n_points}, got {points!r}")
    return points, np.array(points) - 1


def harmonic_loads(model: LinearModel, count: int) -> np.ndarray:
    """Loads of the harmonics k = 0 … ``count``, (n_pistons + 1, count + 1): the rod-force
    amplitude c_k e^{ikφ_p/2} of each piston [lbf], then the multiple of f_const (1 at k = 0).
    They do not depend on the speed (only ω_k does), so one array serves a whole sweep."""
    k = np.arange(count + 1)
    series = force_series(model.force_parameters, count)
    forces = series[None, :] * np.exp(0.5j * k[None, :] * model.piston_phases[:, None])
    return np.vstack([forces, (k == 0)[None, :]])


def _harmonics(response, modal_loads: np.ndarray, rpm: float, count: int):
    """Q_k (count + 1, n_out) [in or rad] and ω_k = k Ω / 2 [rad/s] at ``rpm`` [rev/min];
    ``response(rpm, omega, modal_loads)`` is the machine's modal response (:func:`_machines`)."""
    omega = np.arange(count + 1) * (np.pi * rpm / 60.0)
    return response(rpm, omega, modal_loads).T, omega


@lru_cache(maxsize=512)
def _chirp_transform(n_coefficients: int, n_samples: int, ratio: np.complex128) -> CZT:
    """The chirp z-transform of ``n_coefficients`` to ``n_samples`` points on the ratio
    ``ratio``; its set-up (chirp and its FFT) is most of its cost and is reused while the
    speed repeats (every evaluation of a tuning objective has the same speeds, every design of
    the workflow's sweeps the same 451: about 0.3 MB each, 512 of them ≤ 150 MB)."""
    return CZT(n_coefficients, m=n_samples, w=ratio, a=1.0)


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
    ratio = np.exp(1j * ((omega_1 * step) % turn))
    return _chirp_transform(harmonics.shape[0], int(n_samples), ratio)(coefficients).real.T


def _steady_state(response, modal_loads: np.ndarray, case: Case, points,
                  max_frequency_hz: float) -> SteadyState:
    """The steady state of ``case`` from the modal response of its machine (``response(rpm,
    omega, modal_loads)``) and the modal loads of at least its harmonics
    (:meth:`HarmonicSolver.modal_loads` of :func:`harmonic_loads`)."""
    rpm = float(case.rpm)
    harmonics, omega = _harmonics(response, modal_loads, rpm, harmonic_count(rpm, max_frequency_hz))
    times = window_times(case)
    step = case.solver["sample_every"] * case.solver["dt"]
    displacement = synthesise(harmonics, omega[1] if omega.size > 1 else 0.0, times[0], step, times.size)
    return SteadyState(rpm=rpm, points=points, time_s=times, displacement=displacement, harmonics=harmonics,
                       harmonic_frequency_hz=omega / (2 * np.pi))


def steady_state(case: Case, points=THESIS_POINTS, max_frequency_hz: float = DEFAULT_MAX_FREQUENCY_HZ) -> SteadyState:
    """The periodic steady state of one case at mass points ``points`` (numbered from 1).

    ``case`` must be corrected-fidelity (float64, real moments, exact time, window
    ``before_end``); harmonics up to ``max_frequency_hz`` [Hz]. Raises ``ValueError`` naming
    the setting otherwise.
    """
    check_steady_case(case)
    model = linear_model(case)
    points, dofs = _point_dofs(points, model.n_points)
    count = harmonic_count(float(case.rpm), max_frequency_hz)
    solver = HarmonicSolver(model, dofs)
    return _steady_state(lambda rpm, omega, modal: solver.modal_response(omega, modal),
                         solver.modal_loads(harmonic_loads(model, count)), case, points, max_frequency_hz)


class FamilySolver:
    """Harmonic responses of a :class:`~thesis_repro.frequency.linear.SpeedFamily` at any speed
    from one eigendecomposition (that of the family's own model, at its speed Ω_0).

    At the speed Ω the state matrix is A(Ω) = A_0 + U D Vᵀ: U = the rate rows e_{n+a_i}, V =
    the position columns e_{a_i} of the centrifugal DOFs a_i, D = diag(−k_i (Ω² − Ω_0²) / m_{a_i})
    (:class:`~thesis_repro.frequency.linear.SpeedFamily`). With R_0 = (iω − A_0)⁻¹ the resolvent
    of A(Ω) is, by the Woodbury identity (exact algebra, rank = number of centrifugal DOFs, 1
    for every shipped design),

        (iω − A(Ω))⁻¹ b = R_0 b + R_0 U D (I − Vᵀ R_0 U D)⁻¹ Vᵀ R_0 b,

    and every R_0 product is a modal sum of :class:`HarmonicSolver` (the centrifugal DOFs
    added to its outputs, U as extra modal inputs). So a sweep costs one eigendecomposition
    and one set of modal loads per design instead of one per speed. The results agree with a
    fresh eigendecomposition at each speed to rounding (``tests/frequency/test_steady_state.py``;
    measured on every shipped design over the report's grid: docs/beyond-the-thesis.md).
    """

    def __init__(self, family, output_dofs):
        self.family = family
        dofs = np.asarray(output_dofs, dtype=np.int64)
        self.n_out = dofs.size
        self.reference = HarmonicSolver(family.model, np.concatenate([dofs, family.dofs]),
                                        update_dofs=family.dofs)
        self._omega_0_squared = centrifugal_speed_squared(family.rpm)

    def modal_loads(self, loads) -> np.ndarray:
        """The modal loads of ``loads`` (as :meth:`HarmonicSolver.modal_loads`), valid at every speed."""
        return self.reference.modal_loads(loads)

    def modal_response(self, rpm: float, omega, modal_loads) -> np.ndarray:
        """Complex amplitudes Q [in or rad] (n_out, n_freq) of the machine at ``rpm`` [rev/min]
        for ``modal_loads`` (n_modes, ≥ n_freq) at the angular frequencies ``omega`` [rad/s]."""
        family, n_out = self.family, self.n_out
        shift = -family.coefficients * (centrifugal_speed_squared(rpm) - self._omega_0_squared) \
            / family.model.mass[family.dofs]
        response, update = self.reference.update_response(omega, modal_loads)  # R_0 b; R_0 U (r, n_out + r, f)
        if not np.any(shift):
            return response[:n_out]
        rank = family.dofs.size
        coupled = np.transpose(update[:, n_out:, :], (2, 1, 0)) * shift[None, None, :]  # Vᵀ R_0 U D, (f, i, j)
        system = np.eye(rank)[None] - coupled                        # I − Vᵀ R_0 U D
        if rank == 1:  # a division (the batched solve of 1 x 1 systems costs more than the modal sums)
            factor = response[n_out:].T / system[:, :, 0]            # (f, r)
        else:
            factor = np.linalg.solve(system, response[n_out:].T[:, :, None])[:, :, 0]
        return response[:n_out] + np.einsum("rof,fr->of", update[:, :n_out, :], factor * shift[None, :])


def _machines(family, case: Case, grid: np.ndarray, dofs: np.ndarray, loads: np.ndarray, max_frequency_hz: float):
    """Yield (modal response at a speed: (rpm, omega, modal loads) -> Q, modal loads) for each
    speed of ``grid`` [rev/min].

    The speed enters the linear model only through the absorber's centrifugal couplings (the
    roller's and the elastomer ring's stiffness ∝ Ω², :func:`~thesis_repro.frequency.linear.speed_family`).
    A machine that does not change with speed has one eigendecomposition and one set of modal
    loads (of ``loads``, the harmonics of the lowest speed) for every speed; a speed-dependent one
    too, through the Woodbury update of :class:`FamilySolver`, once :func:`check_speed_family`
    has confirmed that the family reproduces the linear model at the top speed bit for bit.
    Otherwise (an absorber type whose speed enters elsewhere) each speed gets its own.
    ``family``: the :func:`~thesis_repro.frequency.linear.speed_family` of ``case``.
    """
    if not family.speed_dependent:
        solver = HarmonicSolver(family.model, dofs)
        modal_loads = solver.modal_loads(loads)
        for _ in grid:
            yield (lambda rpm, omega, modal, solver=solver: solver.modal_response(omega, modal)), modal_loads
        return
    if check_speed_family(family, case, float(grid.max())):
        solver = FamilySolver(family, dofs)
        modal_loads = solver.modal_loads(loads)
        for _ in grid:
            yield solver.modal_response, modal_loads
        return
    for rpm in grid:
        solver = HarmonicSolver(linear_model(case.at_speed(float(rpm))), dofs)
        yield ((lambda rpm, omega, modal, solver=solver: solver.modal_response(omega, modal)),
               solver.modal_loads(loads[:, : harmonic_count(float(rpm), max_frequency_hz) + 1]))


def speed_array(rpms) -> np.ndarray:
    """``rpms`` as a 1-D float64 array of positive speeds [rev/min]; ``ValueError`` otherwise."""
    grid = np.asarray(rpms, dtype=np.float64)
    if grid.ndim != 1 or grid.size == 0 or not np.all(grid > 0):
        raise ValueError(f"rpms: need a 1-D array of positive speeds [rev/min], got {rpms!r}")
    return grid


def responses(case: Case, rpms, points=THESIS_POINTS, max_frequency_hz: float = DEFAULT_MAX_FREQUENCY_HZ):
    """Yield the :class:`SteadyState` of ``case``'s design at each speed of ``rpms`` [rev/min], in order.

    The batched form of :func:`steady_state`: ``case`` (corrected fidelity, at any speed of the
    design) is checked once, the linear model is built and decomposed once
    (:func:`_machines`), and each speed costs one compiled modal sum over its harmonics and one
    chirp z-transform. Raises ``ValueError`` as :func:`steady_state`.
    """
    check_steady_case(case)
    grid = speed_array(rpms)
    case = case.at_speed(float(grid.min()))
    family = speed_family(case)
    point_numbers, dofs = _point_dofs(points, family.model.n_points)
    loads = harmonic_loads(family.model, harmonic_count(float(grid.min()), max_frequency_hz))
    machines = _machines(family, case, grid, dofs, loads, max_frequency_hz)
    for rpm, (response, modal_loads) in zip(grid, machines, strict=True):
        yield _steady_state(response, modal_loads, case.at_speed(float(rpm)), point_numbers, max_frequency_hz)


def sweep(config: Config, design: str, rpms, points=THESIS_POINTS, max_frequency_hz: float = DEFAULT_MAX_FREQUENCY_HZ,
          max_order: float = 12.0) -> xr.Dataset:
    """Band statistics and order amplitudes of ``design`` at every speed of ``rpms`` [rev/min].

    The eigendecomposition and the modal loads are computed once when the machine does not
    change with speed (every design but the speed-dependent absorbers, :func:`_machines`);
    each speed then costs one compiled modal sum over its harmonics and one chirp
    z-transform. Returns a Dataset with ``sum`` and ``max`` (rpm, point) [in] — the thesis's
    statistics of the corrected window — and ``order_amplitude`` (rpm, order, point) [in] for
    the half orders 0.5 … ``max_order`` (a waterfall / order-tracking plot).
    """
    config.design(design)  # ConfigError naming the allowed designs
    grid = speed_array(rpms)
    orders = 0.5 * np.arange(1, int(np.floor(2 * max_order)) + 1)
    if orders.size == 0:
        raise ValueError(f"max_order: must be >= 0.5, got {max_order!r}")
    case = case_config(config, design, float(grid[0]), STEADY_FIDELITY)
    check_steady_case(case)
    for rpm in (grid.min(), grid.max()):
        if 2 * orders[-1] > harmonic_count(float(rpm), max_frequency_hz):
            raise ValueError(f"max_order: order {orders[-1]:g} lies above max_frequency_hz = "
                             f"{max_frequency_hz:g} Hz at {rpm:g} rev/min")
    point_numbers = tuple(int(p) for p in points)
    statistics = {"sum": np.empty((grid.size, len(points))), "max": np.empty((grid.size, len(points)))}
    amplitude = np.empty((grid.size, orders.size, len(points)))
    for i, state in enumerate(responses(case, grid, points, max_frequency_hz)):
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
