"""Figures 5 and 6 of the thesis regenerated: the simplified gas torque [lbf·in] and the
connecting-rod force [lbf] of :mod:`thesis_repro.model.excitation` over the 720° cycle, sampled
every 0.1° of crank angle [deg], both as the listing computes them (π = 3.14159, the printed
breakpoints) and with the exact π and the text's breakpoints.
"""

from __future__ import annotations

import numpy as np

from thesis_repro.model.excitation import connecting_rod_force, force_parameters, gas_torque


def _curves(model: dict, function) -> tuple[np.ndarray, dict]:
    """``function(angle, parameters)`` every 0.1° of the cycle [deg], with the listing's π and
    printed breakpoints and with the exact π and the text's breakpoints."""
    excitation = model["excitation"]
    degrees = np.linspace(0.0, 720.0, 7201)
    curves = {}
    for label, listing_pi in (("listing (π = 3.14159, printed breakpoints)", True),
                              ("exact π, the text's breakpoints", False)):
        parameters = force_parameters(excitation, np.float64, listing_pi=listing_pi)
        radians = np.deg2rad(degrees) * (parameters.pi / np.pi)
        curves[label] = np.array([function(angle, parameters) for angle in radians])
    return degrees, curves


def gas_torque_curves(model: dict) -> tuple[np.ndarray, dict]:
    """(crank angle [deg], ``{label: gas torque [lbf·in]}``) of ``model``'s excitation (Figure 5)."""
    return _curves(model, gas_torque)


def connecting_rod_force_curves(model: dict) -> tuple[np.ndarray, dict]:
    """(crank angle [deg], ``{label: connecting-rod force [lbf]}``) of ``model``'s excitation (Figure 6)."""
    return _curves(model, connecting_rod_force)
