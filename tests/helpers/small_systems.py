"""Corrected-fidelity cases reduced to small systems with a known answer (the independent checks).

* :func:`short_chain_case`: a chain of 1–3 plain shaft points on bearings (no webs, no
  pistons' mass), any absorber design at its rear point, and a *harmonic* piston force: the
  breakpoints of the Force subroutine are moved so that region 4, F(θ) = T_max sin(θ + π),
  covers the whole 4π cycle (region 1 at θ = 0 gives the same 0), so one piston pushes with
  −T_max sin(Ω t + φ) [lbf] and the load on its point is +T_max sin(Ω t + φ).
* :func:`rk4`: a plain numpy RK4 (stage times t, t + h/2, t + h/2, t + h) for checking the
  kernel on the same system.

Units: inch, pound-force, second.
"""

from __future__ import annotations

import numpy as np

#: T_max of model.yaml [lbf·in]: with the moved breakpoints the rod force amplitude [lbf].
FORCE_AMPLITUDE = 2000.0


def short_chain_case(make_case, design="free_end", *, n_points=1, rpm=6000, bearing_points=None,
                     stiffness=1.0e4, damping=2.0, damping_ratio=0.0, force_point=1, mass=None,
                     revolutions=10, n_samples=256, sample_every=200):
    """A corrected case: ``n_points`` plain points (bearings k [lbf/in], c [lbf·s/in] at
    ``bearing_points``, default all), the design's absorber at the last point, one harmonic
    piston force on ``force_point`` (numbered from 1); ``mass`` [lbf·s²/in] replaces the mass
    of point 1 when given. The run ends after ``revolutions`` at ``rpm`` [rev/min]."""
    case = make_case(design, rpm, "corrected")
    model = case.model
    model["shaft"]["n_points"] = n_points
    model["shaft"]["damping_ratio"] = damping_ratio
    webs = [] if mass is None else [{"points": [1], "mass": mass}]
    model["crank_web_masses"] = {"code": webs, "table2": webs}
    model["piston_mass_addition"] = {"points": [], "mass": 0.0}
    model["crank_web_inertia"] = []
    points = list(range(1, n_points + 1)) if bearing_points is None else bearing_points
    model["bearings"] = {"points": points, "stiffness": stiffness, "damping": damping}
    excitation = model["excitation"]
    excitation["breakpoints_deg"] = [0, 0, 0, 720, 720, 720, 720, 720]
    excitation["cosine_offset"] = 0.0
    excitation["firing"]["single"] = [{"point": force_point, "phase": 0.0}]
    case.switches["firing"] = "single"
    case.solver.update(revolutions=revolutions, n_samples=n_samples, sample_every=sample_every)
    return case


def rk4(acceleration, q0, u0, dt, n_steps, sample_every, t0=0.0):
    """Classical RK4 of q'' = acceleration(t, q, u) from (q0, u0) at t0 [s], step dt [s].

    Returns the positions after every ``sample_every``-th step, (n_steps // sample_every, n_dof).
    """
    q, u = np.array(q0, dtype=float), np.array(u0, dtype=float)
    out = []
    for step in range(n_steps):
        t = t0 + step * dt
        k1q, k1u = u, acceleration(t, q, u)
        k2q, k2u = u + 0.5 * dt * k1u, acceleration(t + 0.5 * dt, q + 0.5 * dt * k1q, u + 0.5 * dt * k1u)
        k3q, k3u = u + 0.5 * dt * k2u, acceleration(t + 0.5 * dt, q + 0.5 * dt * k2q, u + 0.5 * dt * k2u)
        k4q, k4u = u + dt * k3u, acceleration(t + dt, q + dt * k3q, u + dt * k3u)
        q = q + dt * (k1q + 2 * k2q + 2 * k3q + k4q) / 6
        u = u + dt * (k1u + 2 * k2u + 2 * k3u + k4u) / 6
        if (step + 1) % sample_every == 0:
            out.append(q.copy())
    return np.array(out)
