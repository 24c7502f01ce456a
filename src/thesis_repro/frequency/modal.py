"""Damped modes of a linear model: natural frequencies, damping ratios and mode shapes.

With x = (q, u), the linear model M q'' + C q' + K q = 0 (:mod:`thesis_repro.frequency.linear`) is
x' = A x with the state matrix

    A = [[0, I], [−M⁻¹K, −M⁻¹C]].

Each complex-conjugate pair of eigenvalues λ = −ζ ω_n ± i ω_n √(1 − ζ²) is one damped mode:
undamped natural frequency ω_n = |λ|, damping ratio ζ = −Re λ / |λ|, damped frequency
ω_d = Im λ; its mode shape is the position part of the eigenvector. Real eigenvalues are
non-oscillating (overdamped) motions, e.g. a roller slipping in its fluid. The general
(non-proportional) damping of the crankshaft — bearing dampers, inter-point dampers, an
absorber's damper — is why the state-space form is used instead of K φ = ω² M φ.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from thesis_repro.frequency.linear import LinearModel

#: An eigenvalue with |Im λ| ≤ this × |λ| counts as real (non-oscillating).
REAL_EIGENVALUE_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Modes:
    """The damped modes of a linear model, in increasing damped frequency.

    Attributes:
        eigenvalues: (n_modes,) λ with Im λ > 0 [1/s].
        frequency_hz: damped natural frequency Im λ / 2π [Hz].
        natural_frequency_hz: undamped natural frequency |λ| / 2π [Hz].
        damping_ratio: ζ = −Re λ / |λ| [-].
        shapes: (n_dof, n_modes) complex position part of each eigenvector, scaled so that
            its largest component is 1 (real): displacements [in], rotations [rad] per unit.
        real_eigenvalues: eigenvalues of the non-oscillating motions, ascending [1/s].
        dof_names: names of the rows of ``shapes``.
    """

    eigenvalues: np.ndarray
    frequency_hz: np.ndarray
    natural_frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    shapes: np.ndarray
    real_eigenvalues: np.ndarray
    dof_names: tuple[str, ...]

    def decay_factor(self, time_s: float) -> float:
        """exp(−σ_min t): how far the slowest free motion (oscillating or not, σ = −Re λ
        [1/s]) has decayed after ``time_s`` [s] — a bound on a start-up transient."""
        rates = np.concatenate([-self.eigenvalues.real, -self.real_eigenvalues])
        return float(np.exp(-np.min(rates) * time_s))

    def rk4_step_limit(self) -> float:
        """The largest RK4 time step [s] stable for every free motion (:func:`rk4_stability_limit`)."""
        return rk4_stability_limit(np.concatenate([self.eigenvalues, self.real_eigenvalues]))

    def in_band(self, low_hz: float, high_hz: float) -> np.ndarray:
        """Indices of the modes whose damped frequency lies in [low_hz, high_hz] (Hz)."""
        return np.flatnonzero((self.frequency_hz >= low_hz) & (self.frequency_hz <= high_hz))


class RigidBodyModeError(ValueError):
    """The linear model has a zero eigenvalue: a motion with no spring to hold it (e.g. an absorber
    ring on a damper alone), for which natural frequencies and a steady state do not exist."""


def rk4_stability_limit(eigenvalues) -> float:
    """The largest time step h [s] for which classical RK4 is stable on every eigenvalue λ [1/s]:
    |R(hλ)| ≤ 1 with R(z) = 1 + z + z²/2 + z³/6 + z⁴/24, the amplification of one RK4 step of
    x' = λx (on the real axis h ≤ 2.785/|λ|, on the imaginary axis h ≤ 2.828/|λ|). Found by
    bisection to 1e-12 relative, starting from 4/max|λ| (beyond both bounds)."""
    lam = np.asarray(eigenvalues, dtype=np.complex128)
    if lam.size == 0 or not np.all(np.isfinite(lam)):
        raise ValueError(f"eigenvalues: need a non-empty array of finite values, got {eigenvalues!r}")

    def stable(h: float) -> bool:
        z = h * lam
        return bool(np.all(np.abs(1 + z + z ** 2 / 2 + z ** 3 / 6 + z ** 4 / 24) <= 1 + 1e-12))

    low, high = 0.0, 4.0 / np.max(np.abs(lam))
    while high - low > 1e-12 * high:
        middle = 0.5 * (low + high)
        low, high = (middle, high) if stable(middle) else (low, middle)
    return low


def state_matrix(model: LinearModel) -> np.ndarray:
    """A = [[0, I], [−M⁻¹K, −M⁻¹C]] (2 n_dof × 2 n_dof) of x = (q, u); entries in 1/s, 1/s²."""
    n = model.n_dof
    lower = -np.hstack([model.stiffness, model.damping]) / model.mass[:, None]
    upper = np.hstack([np.zeros((n, n)), np.eye(n)])
    return np.vstack([upper, lower])


def eigensystem(model: LinearModel) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues λ [1/s] and right eigenvectors (columns) of the state matrix.

    Raises :class:`RigidBodyModeError` (a ``ValueError``) if the model has a zero eigenvalue (an
    unconstrained rigid-body motion), for which neither natural frequencies nor a static response
    exist; the message names the DOF that moves most in it.
    """
    eigenvalues, vectors = scipy.linalg.eig(state_matrix(model))
    scale = np.max(np.abs(eigenvalues))
    smallest = int(np.argmin(np.abs(eigenvalues)))
    if np.abs(eigenvalues[smallest]) <= 1e-12 * scale:
        dof = model.dof_names[int(np.argmax(np.abs(vectors[: model.n_dof, smallest])))]
        raise RigidBodyModeError(f"the state matrix has a zero eigenvalue: a rigid-body motion of {dof} with no "
                                 f"spring to hold it (give it a spring, e.g. a coupling to the shaft or to ground)")
    return eigenvalues, vectors


def _oscillating(eigenvalues: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The real eigenvalues (mask) and the indices of the oscillating ones with Im λ > 0, in
    increasing Im λ."""
    real = np.abs(eigenvalues.imag) <= REAL_EIGENVALUE_TOLERANCE * np.abs(eigenvalues)
    oscillating = np.flatnonzero(~real & (eigenvalues.imag > 0))
    return real, oscillating[np.argsort(eigenvalues[oscillating].imag)]


def damped_frequencies(model: LinearModel) -> tuple[np.ndarray, np.ndarray]:
    """``(modes(model).frequency_hz, modes(model).damping_ratio)`` [Hz, -] from the eigenvalues
    alone: LAPACK's eigenvalues are the same with or without the eigenvectors
    (``tests/frequency/test_modal.py``), which cost about a third of the decomposition. Raises
    :class:`RigidBodyModeError` as :func:`eigensystem` (which then names the DOF)."""
    eigenvalues = scipy.linalg.eigvals(state_matrix(model))
    if np.min(np.abs(eigenvalues)) <= 1e-12 * np.max(np.abs(eigenvalues)):
        eigensystem(model)  # raises, naming the DOF of the rigid-body motion
    lam = eigenvalues[_oscillating(eigenvalues)[1]]
    return lam.imag / (2 * np.pi), -lam.real / np.abs(lam)


def modes(model: LinearModel) -> Modes:
    """Damped natural frequencies [Hz], damping ratios and mode shapes of ``model``."""
    eigenvalues, vectors = eigensystem(model)
    real, oscillating = _oscillating(eigenvalues)
    lam = eigenvalues[oscillating]
    shapes = vectors[: model.n_dof, oscillating]
    largest = shapes[np.argmax(np.abs(shapes), axis=0), np.arange(shapes.shape[1])]
    return Modes(
        eigenvalues=lam,
        frequency_hz=lam.imag / (2 * np.pi),
        natural_frequency_hz=np.abs(lam) / (2 * np.pi),
        damping_ratio=-lam.real / np.abs(lam),
        shapes=shapes / largest,
        real_eigenvalues=np.sort(eigenvalues[real].real),
        dof_names=model.dof_names,
    )
