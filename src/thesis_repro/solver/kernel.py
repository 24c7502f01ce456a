"""The numba RK4 kernel: one integrator for every fidelity and every absorber type.

Degrees of freedom (DOFs), 0-based: with ``n`` chain points, DOFs ``0 … n−1`` are the
vertical displacements y [in] of points 1…n, DOFs ``n … 2n−1`` their rotations θ [rad],
and DOFs ``2n …`` the absorber's extra rotational DOFs [rad] (e.g. the roller). The
listing keeps position and rate of DOF d interleaved in ``Y(2d+1), Y(2d+2)`` (Table 1 of
the thesis: ``Y(2N+1)`` is θ of point 1); the kernel keeps positions ``q`` and rates ``u``
in two arrays, which changes no arithmetic and lets the loops vectorise.

Every arithmetic expression follows the listing's operation order, and all constants
arrive as scalars of the working dtype, so the float32 build is the Fortran program bit
for bit while the float64 build is the same equations in double precision.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from thesis_repro.model.absorbers.base import (
    COUPLING_CENTRIFUGAL,
    COUPLING_DAMPER_FORCE,
    COUPLING_SPRING,
    COUPLING_VISCOUS,
    COUPLING_VOIGT,
    COUPLING_VOIGT_LISTING,
)
from thesis_repro.model.excitation import connecting_rod_force

#: Integer status codes returned by :func:`integrate`.
STATUS_OK = 0
STATUS_DIVERGED = 1
STATUS_WINDOW_INCOMPLETE = 2


#: Rows of the chain matrix (shape (CHAIN_ROWS, n), working dtype), one column per point
#: or per element j (joining points j and j+1). One 2-D array instead of thirteen 1-D ones
#: keeps numba from reference-counting every array access in the hot loop.
LENGTH = 0                # element length L [in]
FLEX_C = 1                # C = L³/(3EI) [in/lbf]
FLEX_G = 2                # g = L/EI [1/(lbf·in)]
FLEX_P = 3                # P = L²/(2EI) [1/lbf]
DEMM = 4                  # g C − P² [1/lbf²]
INTERNAL_DAMPING = 5      # CD [lbf·s/in]
GROUND_STIFFNESS = 6      # k_y [lbf/in]
GROUND_DAMPING = 7        # c_y [lbf·s/in]
GROUND_ROT_STIFFNESS = 8  # k_θ [lbf·in/rad]
GROUND_ROT_DAMPING = 9    # c_θ [lbf·in·s/rad]
MOMENT_RIGHT_FACTOR = 10  # a in J θ'' = a M^R − b M^L [-]
MOMENT_LEFT_FACTOR = 11   # b [-]
EXTERNAL_FORCE = 12       # constant external force along +y [lbf] (static tests; 0 otherwise)
LEFT_DAMPER_FACTOR = 13   # factor of the left inter-point damper in a point's equation [-] (1 normally)
CHAIN_ROWS = 14


def chain_matrix(model) -> np.ndarray:
    """Pack a :class:`thesis_repro.model.crankshaft.ChainModel` into the kernel's chain matrix."""
    rows = [model.length, model.flex_c, model.flex_g, model.flex_p,
            model.flex_g * model.flex_c - model.flex_p * model.flex_p,  # DEMM = g*C - P**2
            model.internal_damping, model.ground_stiffness, model.ground_damping,
            model.ground_rot_stiffness, model.ground_rot_damping,
            model.moment_right_factor, model.moment_left_factor, model.external_force,
            model.left_damper_factor]
    return np.ascontiguousarray(np.vstack(rows).astype(model.dtype))

#: Integration settings, scalars of the working dtype except where noted:
#: dt [s], half, two, six [-] (the listing's literals), t_start [s], t_skip [s],
#: t_end [s], amplitude_limit [in or rad], speed [rev/min], sixty [s/min].
Settings = namedtuple(
    "Settings",
    ["dt", "half", "two", "six", "t_start", "t_skip", "t_end", "amplitude_limit", "speed", "sixty"],
)

#: Integer options (int64): sample_every, sample_offset, first_sample_step, n_samples,
#: max_steps, and the switches integer_moments, time_drift, first_stage_zero_force.
Options = namedtuple(
    "Options",
    ["sample_every", "sample_offset", "first_sample_step", "n_samples", "max_steps",
     "integer_moments", "time_drift", "first_stage_zero_force"],
)


# numpy error model: no zero-division branches in the divisions of the hot loop.
_JIT = dict(cache=True, error_model="numpy")


@njit(**_JIT)
def integrate(q0, u0, chain, dof_inertia, couplings, coef, force_params, piston_points, phases,
              settings, options, dt_exact, t_start_exact, out_positions, out_time, out_step):
    """Fixed-step RK4 with the listing's stage structure and output logic.

    Each step runs the listing's ``do 130 J = 1, 4`` loop: stage 1 evaluates the
    derivatives at (t, Z) with the forces of the previous step's last stage (zero at the
    very first stage when ``first_stage_zero_force``); stage 2 advances the listing time by
    h/2, recomputes the piston forces and evaluates at Z + k1 h/2; stage 3 at Z + k2 h/2;
    stage 4 advances the time by h/2 again, recomputes the forces and evaluates at
    Z + k3 h. Then ``Z = Z + h (k1 + k4 + 2 (k3 + k2)) / 6``. With ``time_drift`` the
    listing time is accumulated as ``T = T + D1*.5`` in the working dtype; otherwise it
    is ``t_start + n h`` computed exactly (``dt_exact``, ``t_start_exact`` in float64).

    Derivatives (listing label 10) are equations (1) and (2) for every point, plus the
    absorber's coupling elements (``couplings[e] = (kind, dof_a, dof_b, dof_c)``, ``coef[e]``).

    A sample is taken after step ``n`` when ``n % sample_every == sample_offset``, the
    listing time exceeds ``t_skip`` and ``n >= first_sample_step``; the run stops after
    ``n_samples`` samples, at the first step with time beyond ``t_end``, after
    ``max_steps``, or when the positions are not finite or their Euclidean norm exceeds
    ``amplitude_limit`` (checked after every step).

    The whole step is one function on purpose: passing arrays to helper functions in the
    hot loop makes numba reference-count them on every call, which costs more than the
    physics (the only helper, ``connecting_rod_force``, takes scalars).

    ``q0``, ``u0`` (positions, rates) are the initial state and receive the final one.
    Returns ``(status, n_recorded, n_steps)``; ``out_positions[k]`` receives all DOF
    positions, ``out_time[k]`` the listing time T, ``out_step[k]`` the step number.
    """
    n_dof = q0.shape[0]
    n = chain.shape[1]
    dtype = q0.dtype
    zq = q0.copy()  # the listing's Z: state at the start of the step
    zu = u0.copy()
    q = np.zeros(n_dof, dtype=dtype)  # the listing's Y: state at the current stage
    u = np.zeros(n_dof, dtype=dtype)
    rates = np.zeros((4, n_dof), dtype=dtype)   # k_stage of q (= u at that stage)
    accels = np.zeros((4, n_dof), dtype=dtype)  # k_stage of u
    forces = np.zeros(n, dtype=dtype)           # Fcrwp, connecting-rod force per point [lbf]
    moment_left = np.zeros(n + 1, dtype=dtype)  # ML; entry 0 stays 0 (free pulley end)
    shear_left = np.zeros(n + 1, dtype=dtype)   # VL; entries 0 and n stay 0 (free ends)
    moment_right = np.zeros(n, dtype=dtype)     # MR; entry n-1 stays 0 (free rear end)
    damper_force = np.zeros(n + 1, dtype=dtype)  # CD(J) (Y'(J) - Y'(J+1)); ends stay 0
    load = np.zeros(n_dof, dtype=dtype)          # sum of forces / torques per DOF
    scalar = np.zeros(1, dtype=dtype)            # casts float64 times to the working dtype
    zero = scalar[0]
    half_step = settings.dt * settings.half      # D1 * .5
    limit_squared = settings.amplitude_limit * settings.amplitude_limit
    time = settings.t_start
    if not options.first_stage_zero_force:
        crank_angle = time * settings.speed * settings.two * force_params.pi / settings.sixty
        for k in range(piston_points.shape[0]):
            forces[piston_points[k]] = connecting_rod_force(crank_angle + phases[k], force_params)
    recorded = 0
    step = 0
    while step < options.max_steps:
        for stage in range(4):
            if stage == 0:
                for i in range(n_dof):
                    q[i] = zq[i]
                    u[i] = zu[i]
            else:
                if stage != 2:  # listing labels 20 and 40: advance T, recompute the forces
                    if options.time_drift:
                        time = time + half_step  # T = T + D1 * .5
                    else:
                        scalar[0] = t_start_exact + (step + (0.5 if stage == 1 else 1.0)) * dt_exact
                        time = scalar[0]
                    # CSangle = T*Speed*2*pi/60; each piston sees CSangle + its phase
                    crank_angle = time * settings.speed * settings.two * force_params.pi / settings.sixty
                    for k in range(piston_points.shape[0]):
                        forces[piston_points[k]] = connecting_rod_force(crank_angle + phases[k], force_params)
                # Y = YD(J-1)*D1*.5 + Z (stages 2, 3) or YD(3)*D1 + Z (stage 4); multiplying by
                # .5 is exact, so YD*(D1*.5) equals the listing's (YD*D1)*.5 bit for bit.
                factor = half_step if stage < 3 else settings.dt
                for i in range(n_dof):
                    q[i] = rates[stage - 1, i] * factor + zq[i]
                    u[i] = accels[stage - 1, i] * factor + zu[i]
            for i in range(n_dof):
                rates[stage, i] = u[i]
            # ---- label 10: forces and moments of every beam element (loop 150), eqs. 3-8 ----
            # R = y_{j+1} - y_j - L θ_j, S = θ_{j+1} - θ_j; M^L = (-R P + S C)/(g C - P²),
            # V^L = (P S - g R)/(g C - P²), M^R = M^L - L V^L (eq. 6). With integer_moments
            # ML and MR are truncated toward zero (implicitly INTEGER in the listing). Short
            # branch-free loops, so that numba/LLVM vectorise them.
            for j in range(n - 1):
                r = q[j + 1] - q[j] - chain[LENGTH, j] * q[n + j]
                s = q[n + j + 1] - q[n + j]
                moment_left[j + 1] = (-r * chain[FLEX_P, j] + s * chain[FLEX_C, j]) / chain[DEMM, j]
                shear_left[j + 1] = (chain[FLEX_P, j] * s - chain[FLEX_G, j] * r) / chain[DEMM, j]
            if options.integer_moments:
                for j in range(n - 1):
                    moment_left[j + 1] = np.trunc(moment_left[j + 1])
            for j in range(n - 1):
                moment_right[j] = moment_left[j + 1] - chain[LENGTH, j] * shear_left[j + 1]
            if options.integer_moments:
                for j in range(n - 1):
                    moment_right[j] = np.trunc(moment_right[j])
            for j in range(n - 1):
                damper_force[j + 1] = chain[INTERNAL_DAMPING, j] * (u[j] - u[j + 1])
            for p in range(n):
                # eq. (1): m y'' = V^L_i − V^L_{i+1} + FD − k y − c y' − F   (listing loop 155),
                # plus a constant external force (adding 0 changes no bit of the listing's value)
                load[p] = (shear_left[p] - shear_left[p + 1]
                           + (chain[LEFT_DAMPER_FACTOR, p] * damper_force[p] - damper_force[p + 1])
                           - chain[GROUND_STIFFNESS, p] * q[p] - chain[GROUND_DAMPING, p] * u[p] - forces[p]
                           + chain[EXTERNAL_FORCE, p])
            for p in range(n):
                # eq. (2): J θ'' = M^R_i − M^L_i   (listing loop 160), plus ground terms
                load[n + p] = (chain[MOMENT_RIGHT_FACTOR, p] * moment_right[p]
                               - chain[MOMENT_LEFT_FACTOR, p] * moment_left[p]
                               - chain[GROUND_ROT_STIFFNESS, p] * q[n + p]
                               - chain[GROUND_ROT_DAMPING, p] * u[n + p])
            for d in range(2 * n, n_dof):
                load[d] = zero
            for e in range(couplings.shape[0]):
                kind = couplings[e, 0]
                a = couplings[e, 1]
                b = couplings[e, 2]
                if kind == COUPLING_VISCOUS:
                    torque = coef[e, 0] * (u[a] - u[b])
                    load[a] = load[a] - torque
                    load[b] = load[b] + torque
                elif kind == COUPLING_CENTRIFUGAL:
                    load[a] = load[a] - coef[e, 0] * math.sin(q[a]) * coef[e, 1]
                elif kind == COUPLING_VOIGT or kind == COUPLING_VOIGT_LISTING:
                    strain = coef[e, 2] * (math.sin(q[a]) - math.sin(q[b]))
                    relative_rate = u[a] - u[b]
                    load[a] = load[a] - coef[e, 0] * (coef[e, 1] * strain + coef[e, 3] * relative_rate)
                    if kind == COUPLING_VOIGT_LISTING:
                        relative_rate = u[b] - u[a]
                    load[b] = load[b] + coef[e, 0] * (coef[e, 1] * strain + coef[e, 3] * relative_rate)
                elif kind == COUPLING_DAMPER_FORCE:
                    load[a] = load[a] + coef[e, 0] * (u[b] - u[couplings[e, 3]])
                elif kind == COUPLING_SPRING:  # k (x_a − x_b): −on a, +on b
                    spring = coef[e, 0] * (q[a] - q[b])
                    load[a] = load[a] - spring
                    load[b] = load[b] + spring
            for d in range(n_dof):
                accels[stage, d] = load[d] / dof_inertia[d]
        # Z = Z + D1*(YD(1) + YD(4) + 2*(YD(3) + YD(2)))/6   (loop 165)
        for i in range(n_dof):
            zq[i] = zq[i] + settings.dt * (rates[0, i] + rates[3, i] + settings.two * (rates[2, i] + rates[1, i])) / settings.six
            zu[i] = zu[i] + settings.dt * (accels[0, i] + accels[3, i] + settings.two * (accels[2, i] + accels[1, i])) / settings.six
        step += 1
        sum_squares = zero  # Inf and NaN propagate into the sum
        for d in range(n_dof):
            sum_squares = sum_squares + zq[d] * zq[d]
        if not (sum_squares <= limit_squared):  # beyond the bound, Inf or NaN
            q0[:] = zq
            u0[:] = zu
            return STATUS_DIVERGED, recorded, step
        if step % options.sample_every == options.sample_offset:
            if time > settings.t_skip and step >= options.first_sample_step and recorded < options.n_samples:
                for d in range(n_dof):
                    out_positions[recorded, d] = zq[d]
                out_time[recorded] = time
                out_step[recorded] = step
                recorded += 1
                if recorded == options.n_samples:
                    break
        if time > settings.t_end:
            break
    q0[:] = zq
    u0[:] = zu
    if recorded < options.n_samples:
        return STATUS_WINDOW_INCOMPLETE, recorded, step
    return STATUS_OK, recorded, step
