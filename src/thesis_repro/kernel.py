"""The numba RK4 kernel: one integrator for every fidelity and every absorber type.

State layout (the listing's ``Y`` array, 0-based): degree of freedom ``d`` has its
position at ``state[2 d]`` and its rate at ``state[2 d + 1]``. With ``n`` chain points,
DOFs ``0 … n−1`` are the vertical displacements y [in] of points 1…n, DOFs ``n … 2n−1``
their rotations θ [rad], and DOFs ``2n …`` the absorber's extra rotational DOFs [rad]
(e.g. the roller). This is Table 1 of the thesis: ``Y(2N+1)`` is θ of point 1.

Every arithmetic expression follows the listing's operation order, and all constants
arrive as scalars of the working dtype, so the float32 build is the Fortran program bit
for bit while the float64 build is the same equations in double precision.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from .excitation import connecting_rod_force

#: Integer status codes returned by :func:`integrate`.
STATUS_OK = 0
STATUS_DIVERGED = 1
STATUS_WINDOW_INCOMPLETE = 2

#: Kinds of coupling element between two DOFs (see :func:`coupling_torques`).
COUPLING_VISCOUS = 1      # torque c (ω_a − ω_b): −on a, +on b           coef0 = c [lbf·in·s/rad]
COUPLING_CENTRIFUGAL = 2  # torque −(K sin θ_a) Ω² on a                   coef0 = K [lbf·s²·in], coef1 = Ω² [1/s²]
COUPLING_VOIGT = 3        # elastomer torque between a (disk) and b (ring), see absorbers.elastomer

#: Chain arrays passed to the kernel as one tuple (all of length n, working dtype):
#: mass [lbf·s²/in], inertia [lbf·in·s²], length [in], flex_c [in/lbf], flex_g [1/(lbf·in)],
#: flex_p [1/lbf], internal_damping [lbf·s/in], ground_stiffness [lbf/in],
#: ground_damping [lbf·s/in], ground_rot_stiffness [lbf·in/rad], ground_rot_damping
#: [lbf·in·s/rad], moment_right_factor, moment_left_factor [-] (1, 1 for a plain chain).
Chain = namedtuple(
    "Chain",
    ["mass", "inertia", "length", "flex_c", "flex_g", "flex_p", "internal_damping",
     "ground_stiffness", "ground_damping", "ground_rot_stiffness", "ground_rot_damping",
     "moment_right_factor", "moment_left_factor"],
)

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


@njit(cache=True)
def beam_shear_moment(state, chain, n, integer_moments, moment_left, shear_left, moment_right):
    """Shear and moments of every beam element from the end displacements (eqs. 3–8).

    For element j between points j and j+1 (listing loop 150)::

        R = y_{j+1} − y_j − L θ_j        S = θ_{j+1} − θ_j
        M^L_{j+1} = (−R P + S C) / (g C − P²)       [lbf·in]
        V^L_{j+1} = (P S − g R) / (g C − P²)        [lbf]
        M^R_j = M^L_{j+1} − L V^L_{j+1}             [lbf·in]   (eq. 6)

    With ``integer_moments`` the moments are truncated toward zero, as the listing's
    implicitly INTEGER ``ML`` and ``MR`` are.
    """
    for j in range(n - 1):
        r = state[2 * (j + 1)] - state[2 * j] - chain.length[j] * state[2 * (n + j)]
        s = state[2 * (n + j + 1)] - state[2 * (n + j)]
        demm = chain.flex_g[j] * chain.flex_c[j] - chain.flex_p[j] * chain.flex_p[j]
        ml = (-r * chain.flex_p[j] + s * chain.flex_c[j]) / demm
        if integer_moments:
            ml = np.trunc(ml)  # INTEGER ML: truncated toward zero, kept in the working dtype
        vl = (chain.flex_p[j] * s - chain.flex_g[j] * r) / demm
        mr = ml - chain.length[j] * vl
        if integer_moments:
            mr = np.trunc(mr)
        moment_left[j + 1] = ml
        shear_left[j + 1] = vl
        moment_right[j] = mr


@njit(cache=True)
def coupling_torques(state, kinds, dof_a, dof_b, coef, load):
    """Add the absorber's coupling torques to ``load`` (one entry per DOF).

    ``COUPLING_VISCOUS``: Petroff-type viscous torque c (ω_a − ω_b) resisting relative
    rotation (roller in its cavity). ``COUPLING_CENTRIFUGAL``: restoring torque
    (K sin θ_a) Ω² of an eccentric roller spinning with the crankshaft.
    """
    for e in range(kinds.shape[0]):
        a = dof_a[e]
        if kinds[e] == COUPLING_VISCOUS:
            b = dof_b[e]
            torque = coef[e, 0] * (state[2 * a + 1] - state[2 * b + 1])
            load[a] = load[a] - torque
            load[b] = load[b] + torque
        elif kinds[e] == COUPLING_CENTRIFUGAL:
            load[a] = load[a] - coef[e, 0] * math.sin(state[2 * a]) * coef[e, 1]


@njit(cache=True)
def derivative(state, forces, chain, n, extra_inertia, kinds, dof_a, dof_b, coef,
               integer_moments, zero, moment_left, shear_left, moment_right, load, out):
    """Time derivative of the state (equations 1 and 2 for every mass point).

    ``forces`` holds the connecting-rod force [lbf] on every point (zero where there is
    no piston); ``zero`` is 0 in the working dtype. The result goes to ``out``; the other
    arrays are scratch space (``moment_left[0]``, ``shear_left[0]``, ``shear_left[n]`` and
    ``moment_right[n-1]`` must be zero: the chain's free ends).
    """
    beam_shear_moment(state, chain, n, integer_moments, moment_left, shear_left, moment_right)
    for p in range(n):
        v = state[2 * p + 1]
        if p > 0:
            left = chain.internal_damping[p - 1] * (state[2 * p - 1] - v)
        else:
            left = zero
        if p < n - 1:
            right = chain.internal_damping[p] * (v - state[2 * p + 3])
        else:
            right = zero
        fd = left - right
        # eq. (1): m y'' = V^L_i − V^L_{i+1} − c y' − k y + F   (listing loop 155)
        load[p] = (shear_left[p] - shear_left[p + 1] + fd - chain.ground_stiffness[p] * state[2 * p]
                   - chain.ground_damping[p] * v - forces[p])
        # eq. (2): J θ'' = M^R_i − M^L_i   (listing loop 160), plus ground terms at the end point
        q = n + p
        load[q] = (chain.moment_right_factor[p] * moment_right[p] - chain.moment_left_factor[p] * moment_left[p]
                   - chain.ground_rot_stiffness[p] * state[2 * q] - chain.ground_rot_damping[p] * state[2 * q + 1])
    for e in range(extra_inertia.shape[0]):
        load[2 * n + e] = zero
    coupling_torques(state, kinds, dof_a, dof_b, coef, load)
    for p in range(n):
        out[2 * p] = state[2 * p + 1]
        out[2 * p + 1] = load[p] / chain.mass[p]
        q = n + p
        out[2 * q] = state[2 * q + 1]
        out[2 * q + 1] = load[q] / chain.inertia[p]
    for e in range(extra_inertia.shape[0]):
        q = 2 * n + e
        out[2 * q] = state[2 * q + 1]
        out[2 * q + 1] = load[q] / extra_inertia[e]


@njit(cache=True)
def piston_forces(time, settings, force_params, piston_points, phases, forces):
    """Connecting-rod forces at listing time ``time`` [s] (listing labels 20 and 40).

    ``CSangle = T*Speed*2*pi/60``; each piston sees ``CSangle + phase``.
    """
    crank_angle = time * settings.speed * settings.two * force_params.pi / settings.sixty
    for k in range(piston_points.shape[0]):
        forces[piston_points[k]] = connecting_rod_force(crank_angle + phases[k], force_params)


@njit(cache=True)
def integrate(state, chain, extra_inertia, kinds, dof_a, dof_b, coef, force_params, piston_points,
              phases, settings, options, dt_exact, t_start_exact, out_positions, out_time, out_step):
    """Fixed-step RK4 with the listing's stage structure and output logic.

    Stages (listing labels 10–40): k1 at (t, y) with the forces of the previous step's last
    stage (zero at the very first stage when ``first_stage_zero_force``); the forces are
    recomputed at t + h/2 (k2, k3) and t + h (k4). With ``time_drift`` the listing time is
    accumulated as ``T = T + D1*.5`` twice per step in the working dtype; otherwise it is
    ``t_start + n dt`` computed exactly (``dt_exact``, ``t_start_exact`` in float64).

    A sample is taken after step ``n`` when ``n % sample_every == sample_offset``, the
    listing time exceeds ``t_skip`` and ``n >= first_sample_step``; the run stops after
    ``n_samples`` samples, at the first step with time beyond ``t_end``, after
    ``max_steps``, or when the state is not finite / exceeds ``amplitude_limit``
    (checked at every sampling step).

    Returns ``(status, n_recorded, n_steps)``; outputs are written in place:
    ``out_positions[k]`` = all DOF positions, ``out_time[k]`` = the listing time T (working
    dtype), ``out_step[k]`` = the step number.
    """
    n_state = state.shape[0]
    n_dof = n_state // 2
    n = chain.mass.shape[0]
    z = state.copy()
    y = state.copy()
    k1 = np.zeros_like(state)
    k2 = np.zeros_like(state)
    k3 = np.zeros_like(state)
    k4 = np.zeros_like(state)
    forces = np.zeros(n, dtype=state.dtype)
    moment_left = np.zeros(n + 1, dtype=state.dtype)
    shear_left = np.zeros(n + 1, dtype=state.dtype)
    moment_right = np.zeros(n + 1, dtype=state.dtype)
    load = np.zeros(n_dof, dtype=state.dtype)
    scalar = np.zeros(1, dtype=state.dtype)  # casts float64 times to the working dtype
    zero = scalar[0]
    half_dt = settings.dt * settings.half
    time = settings.t_start
    if not options.first_stage_zero_force:
        piston_forces(time, settings, force_params, piston_points, phases, forces)
    recorded = 0
    step = 0
    while step < options.max_steps:
        derivative(z, forces, chain, n, extra_inertia, kinds, dof_a, dof_b, coef,
                   options.integer_moments, zero, moment_left, shear_left, moment_right, load, k1)
        if options.time_drift:
            time = time + half_dt  # T = T + D1 * .5
        else:
            scalar[0] = t_start_exact + (step + 0.5) * dt_exact
            time = scalar[0]
        piston_forces(time, settings, force_params, piston_points, phases, forces)
        for i in range(n_state):
            y[i] = k1[i] * settings.dt * settings.half + z[i]
        derivative(y, forces, chain, n, extra_inertia, kinds, dof_a, dof_b, coef,
                   options.integer_moments, zero, moment_left, shear_left, moment_right, load, k2)
        for i in range(n_state):
            y[i] = k2[i] * settings.dt * settings.half + z[i]
        derivative(y, forces, chain, n, extra_inertia, kinds, dof_a, dof_b, coef,
                   options.integer_moments, zero, moment_left, shear_left, moment_right, load, k3)
        if options.time_drift:
            time = time + half_dt
        else:
            scalar[0] = t_start_exact + (step + 1) * dt_exact
            time = scalar[0]
        piston_forces(time, settings, force_params, piston_points, phases, forces)
        for i in range(n_state):
            y[i] = k3[i] * settings.dt + z[i]
        derivative(y, forces, chain, n, extra_inertia, kinds, dof_a, dof_b, coef,
                   options.integer_moments, zero, moment_left, shear_left, moment_right, load, k4)
        for i in range(n_state):
            z[i] = z[i] + settings.dt * (k1[i] + k4[i] + settings.two * (k3[i] + k2[i])) / settings.six
        step += 1
        if step % options.sample_every == options.sample_offset:
            for d in range(n_dof):
                value = z[2 * d]
                if not (abs(value) <= settings.amplitude_limit):  # also catches NaN
                    state[:] = z
                    return STATUS_DIVERGED, recorded, step
            if time > settings.t_skip and step >= options.first_sample_step and recorded < options.n_samples:
                for d in range(n_dof):
                    out_positions[recorded, d] = z[2 * d]
                out_time[recorded] = time
                out_step[recorded] = step
                recorded += 1
                if recorded == options.n_samples:
                    break
        if time > settings.t_end:
            break
    state[:] = z
    if recorded < options.n_samples:
        return STATUS_WINDOW_INCOMPLETE, recorded, step
    return STATUS_OK, recorded, step
