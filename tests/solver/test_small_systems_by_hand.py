"""The RK4 kernel and the frequency-domain solver against answers obtained without them.

* a single degree of freedom under a harmonic force: the closed-form response, transient
  included (kernel), and its steady state (frequency domain, on a two-point beam whose
  element is the textbook Euler–Bernoulli stiffness matrix);
* a two-point shaft with each absorber type at its rear end, integrated by a plain numpy RK4
  with matrices and coupling torques written from the hand-computed mass properties
  (:mod:`helpers.hand_physics`): any error in an assembly, a coupling, a damper or the force
  evaluation times of the kernel's stages makes them part.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from helpers import hand_physics as hand
from helpers.small_systems import FORCE_AMPLITUDE, rk4, short_chain_case
from thesis_repro.frequency.steady_state import steady_state
from thesis_repro.solver.simulate import simulate

RPM = 6000
OMEGA = 2 * math.pi * RPM / 60  # rad/s, 100 Hz


def oscillator_response(t, mass, stiffness, damping, amplitude, omega):
    """y(t) of m y'' + c y' + k y = A sin(ω t) from rest at y = 0 (t [s], y [in]): particular plus
    homogeneous solution."""
    impedance = stiffness - mass * omega ** 2 + 1j * damping * omega
    particular = np.imag(amplitude * np.exp(1j * omega * t) / impedance)
    y0 = np.imag(amplitude / impedance)
    v0 = np.imag(1j * omega * amplitude / impedance)
    sigma = damping / (2 * mass)
    omega_d = math.sqrt(stiffness / mass - sigma ** 2)
    a = -y0
    b = (sigma * a - v0) / omega_d
    return particular + np.exp(-sigma * t) * (a * np.cos(omega_d * t) + b * np.sin(omega_d * t))


@pytest.mark.parametrize("stiffness, damping", [(1.0e4, 2.0), (4.0e4, 0.5)])
def test_kernel_reproduces_the_forced_damped_oscillator(make_case, stiffness, damping):
    """One point of 0.01 lbf·s²/in on a bearing (k, c), load 2000 sin(Ω t) lbf at 6000 rev/min.

    Measured: 1.3e-14 and 1.1e-12 of the amplitude (the transient is still e^-5 large at the window
    start). An error in the force's stage times (t + h/2, t + h/2, t + h) or in k, c, m is >= 1e-5.
    """
    case = short_chain_case(make_case, stiffness=stiffness, damping=damping, mass=0.01)
    result = simulate(case)
    expected = oscillator_response(result.true_time, 0.01, stiffness, damping, FORCE_AMPLITUDE, OMEGA)
    error = np.max(np.abs(result.displacement[:, 0] - expected)) / np.max(np.abs(expected))
    assert error < 1e-11
    assert np.array_equal(result.rotation, np.zeros_like(result.rotation))  # nothing turns the point


def two_point_beam_matrices(stiffness, damping):
    """M, C, K of two plain shaft points joined by one element, bearings (k, c) at both, kernel DOF
    order (y1, y2, θ1, θ2)."""
    mass, inertia = hand.shaft_point()
    order = [0, 2, 1, 3]  # (y1, θ1, y2, θ2) -> (y1, y2, θ1, θ2)
    k = np.zeros((4, 4))
    k[np.ix_(order, order)] = hand.bar_stiffness(hand.shaft_ei(), hand.ELEMENT_LENGTH)
    k[[0, 1], [0, 1]] += stiffness
    c = np.diag([damping, damping, 0.0, 0.0])
    return np.diag([mass, mass, inertia, inertia]), c, k


def test_steady_state_reproduces_the_two_point_beam(make_case):
    """The frequency-domain steady state of a two-point beam under 2000 sin(Ω t) lbf at point 2
    against Im(Z⁻¹ B A e^{iΩt}) with Z = K − Ω²M + iΩC of the textbook beam element.

    Measured: 2.7e-11 of the amplitude; an error of 1e-8 in any matrix entry or in the force's
    harmonic would show.
    """
    case = short_chain_case(make_case, n_points=2, force_point=2, stiffness=1.0e4, damping=2.0)
    state = steady_state(case, points=(1, 2))
    m, c, k = two_point_beam_matrices(1.0e4, 2.0)
    load = np.array([0.0, FORCE_AMPLITUDE, 0.0, 0.0])
    amplitude = np.linalg.solve(k - OMEGA ** 2 * m + 1j * OMEGA * c, load)
    expected = np.imag(np.outer(np.exp(1j * OMEGA * state.time_s), amplitude[:2]))
    error = np.max(np.abs(state.displacement - expected)) / np.max(np.abs(expected))
    assert error < 1e-9


# ------------------------------------------------------------------------------------------
# Each absorber on a two-point shaft: the kernel against a numpy RK4 of hand-built equations
# ------------------------------------------------------------------------------------------

BEARING_K, BEARING_C, ZETA = 1.0e6, 0.05, 0.003


class HandSystem:
    """q'' = M⁻¹(−K q − C u + load(t) + nonlinear torques) of a two-point shaft with an absorber."""

    def __init__(self, rear_mass, rear_inertia, extra_inertia=(), torques=None):
        mass, inertia = hand.shaft_point()
        m, c, k = two_point_beam_matrices(BEARING_K, BEARING_C)
        m[1, 1], m[3, 3] = rear_mass, rear_inertia
        cd = hand.internal_damper(rear_mass, ZETA)        # CD(1) from the rear point's mass
        c[np.ix_([0, 1], [0, 1])] += cd * np.array([[1, -1], [-1, 1]])
        n = 4 + len(extra_inertia)
        self.mass = np.concatenate([np.diag(m), extra_inertia])
        self.damping = np.zeros((n, n))
        self.damping[:4, :4] = c
        self.stiffness = np.zeros((n, n))
        self.stiffness[:4, :4] = k
        self.torques = torques

    def acceleration(self, t, q, u):
        load = -self.stiffness @ q - self.damping @ u
        load[0] += FORCE_AMPLITUDE * math.sin(OMEGA * t)  # the rod force −(−T_max sin Ωt) on point 1
        if self.torques is not None:
            load = load + self.torques(q, u)
        return load / self.mass


def theoretical_damper_system(design):
    system = HandSystem(*hand.shaft_point())
    system.damping[1, 1] += design["bdamp"]   # velocity damper on y2 [lbf·s/in]
    system.damping[3, 3] += design["bdamp"]   # rotational damper on θ2 [lbf·in·s/rad]
    return system


def flywheel_system(design):
    wheel = hand.flywheel(design)
    return HandSystem(wheel["mass"], wheel["inertia"])


def roller_system(design):
    r = hand.roller(design, RPM)

    def torques(q, u):
        friction = r["friction"] * (u[3] - u[4])
        return np.array([0.0, 0.0, 0.0, -friction,
                         friction - r["centrifugal"] * r["omega_squared"] * math.sin(q[4])])

    return HandSystem(r["point_mass"], r["point_inertia"], (r["roller_dof_inertia"],), torques)


def elastomer_system(design):
    e = hand.elastomer(design, RPM)

    def torques(q, u):
        layer = e["stiffness"] * (math.sin(q[3]) - math.sin(q[4])) + e["damping"] * (u[3] - u[4])
        return np.array([0.0, 0.0, 0.0, -layer,
                         layer - e["centrifugal"] * e["omega_squared"] * math.sin(q[4])])

    return HandSystem(e["disk_mass"] + e["ring_mass"], e["disk_inertia"], (e["ring_inertia"],), torques)


SYSTEMS = {"ideal_10": theoretical_damper_system, "ideal_100": theoretical_damper_system,
           "flywheel_2": flywheel_system, "roller_1": roller_system, "roller_8": roller_system,
           "elastomer_1": elastomer_system, "elastomer_2": elastomer_system}


@pytest.mark.parametrize("design", sorted(SYSTEMS))
def test_kernel_runs_each_absorber_as_the_hand_built_equations(project_config, make_case, design):
    """20 ms at 6000 rev/min (20 000 steps) from rest, the extra DOF (roller, ring) released at 0.3 rad.

    Measured: ≤ 6e-13 of each DOF group's largest value (translations, rotations, the extra DOF);
    a missing damper, a wrong inertia, coupling sign, stage time or CD differs by > 1e-6.
    """
    system = SYSTEMS[design](project_config.design(design))
    case = short_chain_case(make_case, design, n_points=2, stiffness=BEARING_K, damping=BEARING_C,
                            damping_ratio=ZETA, revolutions=2, n_samples=100)
    start = np.zeros(system.mass.shape[0])
    start[4:] = 0.3
    result = simulate(case, initial_positions=start)
    expected = rk4(system.acceleration, start, np.zeros_like(start), 1e-6, 20000, 200)
    assert result.positions.shape == expected.shape
    for group in ([0, 1], [2, 3], list(range(4, start.shape[0]))):
        if not group:
            continue
        scale = np.max(np.abs(expected[:, group]))
        assert scale > 0
        error = np.max(np.abs(result.positions[:, group] - expected[:, group])) / scale
        assert error < 1e-9, (group, error)
