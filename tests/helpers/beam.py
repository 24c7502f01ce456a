"""A uniform pinned beam built from the project's model (the closed-form checks' test object).

Units: inch, pound-force, second.
"""

from __future__ import annotations

import math

import numpy as np

SPAN = 18 * 1.025  # in

def uniform_beam_case(make_case, *, end_stiffness=1e9, damping_ratio=0.0, static_force=None,
                      duration=0.1, dt=1e-6, sample_every=200):
    """A corrected-fidelity case of the pinned uniform beam (no excitation).

    The run length is set through ``revolutions`` at 6000 rev/min (1 rev = 0.01 s).
    """
    case = make_case("free_end", 6000, "corrected")
    model = case.model
    model["crank_web_masses"] = {"code": [], "table2": []}
    model["piston_mass_addition"] = {"points": [], "mass": 0.0}
    model["crank_web_inertia"] = []
    model["bearings"] = {"points": [1, 19], "stiffness": end_stiffness, "damping": 0.0}
    model["shaft"]["damping_ratio"] = damping_ratio
    model["excitation"]["firing"]["none"] = []
    model["static_loads"] = [] if static_force is None else [{"point": 10, "force": static_force}]
    case.switches["firing"] = "none"
    solver = case.solver
    solver.update(dt=dt, sample_every=sample_every, revolutions=duration / 0.01)
    solver["n_samples"] = int(round(duration / (dt * sample_every)))
    return case

def second_moment_of_area(diameter=2.25):
    return math.pi * diameter ** 4 / 64

def first_mode_shape(case_points=19):
    """Half sine over the span: displacement and slope of each point (amplitude 1e-4 in)."""
    x = np.arange(case_points) * 1.025
    amplitude = 1e-4
    y = amplitude * np.sin(np.pi * x / SPAN)
    slope = amplitude * np.pi / SPAN * np.cos(np.pi * x / SPAN)
    return np.concatenate([y, slope])

def zero_crossing_frequency(signal, sample_interval):
    """Mean frequency [Hz] from linearly interpolated upward zero crossings."""
    s = signal - signal.mean()
    idx = np.flatnonzero((s[:-1] < 0) & (s[1:] >= 0))
    crossings = idx + s[idx] / (s[idx] - s[idx + 1])
    return (len(crossings) - 1) / ((crossings[-1] - crossings[0]) * sample_interval)
