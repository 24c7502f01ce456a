"""Gas-pressure excitation: the listing's ``Force`` subroutine and the firing phases.

The thesis simplifies the single-cylinder gas torque (Figure 5) to a piecewise curve over
the four-stroke cycle of 4π rad and converts torque to connecting-rod force with

    F = T / (R cos(π/2 − φ − θ))                       (thesis, "Firing Model")

where θ is the crank angle and φ ≈ (R/L) sin θ the connecting-rod angle. Near the
singularities the listing replaces the curve by other expressions ("approximated ten
degrees on both sides"). :func:`connecting_rod_force` is a line-by-line port of the
``Force`` subroutine (Appendix A, "Gas Force Calculation Code").
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

#: Parameters of :func:`connecting_rod_force`, every field a scalar of the working dtype.
#: max_torque [lbf·in], crank_radius [in], rod_length [in], small_force [lbf],
#: exhaust_fraction, tail_fraction [-], cosine_offset [rad], pi [-], b1..b8 [rad]
#: (region breakpoints; b8 is also the wrap threshold), five, two [-] (the listing's
#: integer literals in ``COS(5*CSphangl + pi)`` and ``SIN(CSphangl*2)``).
ForceParameters = namedtuple(
    "ForceParameters",
    ["max_torque", "crank_radius", "rod_length", "small_force", "exhaust_fraction",
     "tail_fraction", "cosine_offset", "pi", "b1", "b2", "b3", "b4", "b5", "b6", "b7", "b8",
     "five", "two"],
)


def force_parameters(excitation_config: dict, dtype=np.float32, *, listing_pi: bool = True) -> ForceParameters:
    """Pack the ``excitation`` section of the model config for the numba kernels.

    With ``listing_pi`` the listing's π = 3.14159 and its printed breakpoints (rad) are used;
    otherwise exact π and the text's breakpoints in degrees converted exactly.
    """
    f = np.dtype(dtype).type
    if listing_pi:
        pi = f(excitation_config["listing_pi"])
        breakpoints = [f(b) for b in excitation_config["breakpoints_listing"]]
    else:
        pi = f(np.pi)
        breakpoints = [f(np.deg2rad(float(d))) for d in excitation_config["breakpoints_deg"]]
    return ForceParameters(
        f(excitation_config["max_torque"]), f(excitation_config["crank_radius"]),
        f(excitation_config["rod_length"]), f(excitation_config["small_force"]),
        f(excitation_config["exhaust_torque_fraction"]), f(excitation_config["tail_torque_fraction"]),
        f(excitation_config["cosine_offset"]), pi, *breakpoints, f(5), f(2),
    )


def firing_phases(excitation_config: dict, scheme: str, pi) -> tuple[np.ndarray, np.ndarray]:
    """Piston points (0-based) and their phase angles [rad] for a firing scheme.

    ``scheme`` is ``"listing"`` (the code's 0, π/2, π, 3π/2) or ``"text"`` (180° apart,
    order 4-1-3-2). Phases are computed as ``factor * pi`` in the dtype of ``pi``, which
    equals the listing's ``pi/2``, ``pi`` and ``3*pi/2`` bit for bit.
    """
    entries = excitation_config["firing"][scheme]
    f = type(pi)
    points = np.array([e["point"] - 1 for e in entries], dtype=np.int64)
    phases = np.array([f(e["phase"]) * pi for e in entries], dtype=type(pi))
    return points, phases


@njit(cache=True, inline="always", error_model="numpy")
def wrap_cycle(angle, p):
    """Wrap a crank angle [rad] into the 4π cycle, as the listing does.

    ``IF (CSphangl.ge.12.56637)``: ``Cycles = AINT(CSphangl/(4*pi))``,
    ``CSphangl = CSphangl - Cycles*4*pi``. (Multiplying by 4 is exact, so
    ``Cycles*4*pi`` equals ``Cycles*(4*pi)`` bit for bit.) The listing wraps its argument
    in place, but every caller re-assigns it before the next call, so that has no effect.
    """
    if angle >= p.b8:
        four_pi = p.pi * (p.two * p.two)
        angle = angle - np.trunc(angle / four_pi) * four_pi
    return angle


@njit(cache=True, inline="always", error_model="numpy")
def connecting_rod_force(angle, p):
    """Connecting-rod force [lbf] at crank angle ``angle`` [rad] (listing ``Force``).

    The angle is first wrapped into the 4π cycle (``Cycles = AINT(angle/(4 pi))``),
    then the piecewise curve of the listing is evaluated. Arithmetic stays in the dtype
    of ``angle`` and ``p`` and follows the listing's operation order.
    """
    angle = wrap_cycle(angle, p)
    sin_angle = math.sin(angle)  # computed once: SIN(CSphangl) of the listing, reused below
    theta = p.crank_radius / p.rod_length * sin_angle  # connecting-rod angle (approx.)
    if angle <= p.b1:
        region = 1
    elif angle <= p.b2:
        region = 2
    elif angle <= p.b3:
        region = 3
    elif angle <= p.b4:
        region = 4
    elif angle <= p.b5:
        region = 3
    elif angle <= p.b6:
        region = 5
    elif angle <= p.b7:
        region = 3
    elif angle <= p.b8:
        region = 6
    else:
        region = 1  # the listing falls through to label 1
    if region == 2:
        return p.max_torque * math.cos(p.five * angle + p.pi)
    if region == 4:
        return p.max_torque * math.sin(angle + p.pi)
    if region == 5:
        return p.small_force * sin_angle
    if region == 1:
        torque = p.max_torque * sin_angle
    elif region == 3:
        torque = p.exhaust_fraction * p.max_torque
    else:
        torque = p.max_torque * p.tail_fraction * math.sin(angle * p.two)
    return torque / (p.crank_radius * math.cos((p.pi / p.two - angle - theta) + p.cosine_offset))


@njit(cache=True, error_model="numpy")
def gas_torque(angle, p):
    """The simplified gas torque [lbf·in] of thesis Figure 5 at crank angle [rad].

    Regions 2, 4 and 5 of the listing define a force directly; there the torque is the
    force times the lever ``R cos(π/2 − φ − θ)`` of the same formula.
    """
    force = connecting_rod_force(angle, p)
    angle = wrap_cycle(angle, p)
    theta = p.crank_radius / p.rod_length * math.sin(angle)
    return force * (p.crank_radius * math.cos((p.pi / p.two - angle - theta) + p.cosine_offset))
