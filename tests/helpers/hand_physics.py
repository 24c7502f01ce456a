"""Mass properties of the absorbers' parts and small systems computed by hand, in float64 with exact π.

Independent of the package: nothing here calls thesis_repro (no ``kernel_inputs``, no
``circular_section`` or ``disk_inertia``). The formulas are the textbook ones for the parts the
thesis describes (Chapter Three and Four), written out from each design's dimensions, so a
wrong assembly in the package cannot agree with them by sharing the error. The roller's
cavities and rollers are summed one by one over their real positions and axes (a rigid-body
inertia tensor per part), not through the package's closed form with n/2.

Units: inch, pound-force, second; mass in lbf·s²/in, inertia in lbf·in·s².
"""

from __future__ import annotations

import math

import numpy as np

#: Mass density of steel, RO = 0.28 lbf/in³ / 386 in/s² [lbf·s²/in⁴] (model.yaml).
STEEL_DENSITY = 0.28 / 386.0
#: Young's modulus of the shaft [lbf/in²], shaft diameter [in], element length [in] (model.yaml).
SHAFT_E, SHAFT_DIAMETER, ELEMENT_LENGTH = 3.0e7, 2.25, 1.025


def cylinder(outer_diameter: float, inner_diameter: float, length: float) -> tuple[float, float, float]:
    """(mass, inertia about its own axis, inertia about a transverse axis through its centre) of a
    steel tube of diameters [in] and length [in]: m = ρ π (D² − d²) L / 4, m (D² + d²) / 8,
    m ((D² + d²) / 16 + L² / 12)."""
    mass = STEEL_DENSITY * math.pi * (outer_diameter ** 2 - inner_diameter ** 2) * length / 4
    axial = mass * (outer_diameter ** 2 + inner_diameter ** 2) / 8
    transverse = mass * ((outer_diameter ** 2 + inner_diameter ** 2) / 16 + length ** 2 / 12)
    return mass, axial, transverse


def bar_stiffness(ei: float, length: float) -> np.ndarray:
    """Euler–Bernoulli beam element stiffness [lbf/in, lbf, lbf·in/rad], DOF order (y_a, θ_a, y_b, θ_b)."""
    a = length
    return ei / a ** 3 * np.array([[12, 6 * a, -12, 6 * a], [6 * a, 4 * a * a, -6 * a, 2 * a * a],
                                   [-12, -6 * a, 12, -6 * a], [6 * a, 2 * a * a, -6 * a, 4 * a * a]])


def shaft_ei() -> float:
    """EI of the 2.25 in solid steel shaft [lbf·in²]."""
    return SHAFT_E * math.pi * SHAFT_DIAMETER ** 4 / 64


def shaft_point() -> tuple[float, float]:
    """(mass, rotary inertia about a diameter) of one plain 1.025 in shaft segment."""
    mass, _, transverse = cylinder(SHAFT_DIAMETER, 0.0, ELEMENT_LENGTH)
    return mass, transverse


def flywheel(design: dict) -> dict:
    """Steel disk ODF × Lf with a bore IDF (in): mass and inertia about a diameter (corrected, real dimensions)."""
    mass, _, transverse = cylinder(design["ODF"], design["IDF"], design["Lf"])
    return {"mass": mass, "inertia": transverse}


def _rotated_inertia(axial: float, transverse: float, axis: np.ndarray, bending_axis: np.ndarray) -> float:
    """Inertia of an axisymmetric body about ``bending_axis`` (through its centre) whose symmetry axis is ``axis``."""
    c = float(axis @ bending_axis)
    return axial * c * c + transverse * (1 - c * c)


def roller(design: dict, rpm: float) -> dict:
    """The roller damper of Chapter Three, corrected (the rollers ride with the case).

    The case is the ODF × Lf disk less ``n_rollers`` cavities (diameter ODC, length Lr) whose
    centres lie at distance d from the shaft axis, equally spaced, axes tangential (across the
    case, perpendicular to the shaft and to the radius). Bending tilts the case about a
    diameter (x). Each part's inertia about x is its own inertia tensor about x plus m·(distance
    of its centre from x)². A roller (tube ODR × IDR, IDR = ODR − 2 wall, its bore half filled
    with steel) spins about its own axis: the share of that spin along x, Σ cos², is the roller
    DOF's inertia (and friction and centrifugal torque are summed with the same weights); the
    rest rides with the case.

    Returns masses and inertias, the Petroff friction coefficient c = Σcos² · 2π μ r³ Lr / clearance
    with r = ODR/2 [lbf·in·s/rad], and the pendulum coefficient K = Σcos² · S · d with the
    first moment S = m_core · 4 (IDR/2) / (3π) [lbf·s²·in] and Ω² [1/s²].
    """
    odf, lf, d, odc, odr, lr = (design[k] for k in ("ODF", "Lf", "d", "ODC", "ODR", "Lr"))
    n = int(design["n_rollers"])
    idr = odr - 2 * design["tube_wall"]
    disk_mass, _, disk_transverse = cylinder(odf, 0.0, lf)
    cavity_mass, cavity_axial, cavity_transverse = cylinder(odc, 0.0, lr)
    tube_mass, tube_axial, tube_transverse = cylinder(odr, idr, lr)
    core = STEEL_DENSITY * math.pi * idr ** 2 / 8 * lr            # half of the bore filled
    core_radius = idr / 2
    core_axial = core * core_radius ** 2 / 2                      # half disk about the roller axis
    core_transverse = core * (core_radius ** 2 / 4 + lr ** 2 / 12)  # about a transverse axis through the axis
    roller_mass = tube_mass + core
    x = np.array([1.0, 0.0, 0.0])
    case_inertia = disk_transverse
    riding = 0.0      # the rollers' inertia about x that moves with the case
    spin_share = 0.0  # Σ cos² (roller axis, x)
    for k in range(n):
        phi = 2 * math.pi * k / n
        centre = d * np.array([math.cos(phi), math.sin(phi), 0.0])
        axis = np.array([-math.sin(phi), math.cos(phi), 0.0])
        distance_squared = centre[1] ** 2 + centre[2] ** 2        # from the x axis
        case_inertia -= _rotated_inertia(cavity_axial, cavity_transverse, axis, x) + cavity_mass * distance_squared
        c2 = float(axis @ x) ** 2
        spin_share += c2
        riding += (tube_transverse + core_transverse) * (1 - c2) + roller_mass * distance_squared
    clearance = (odc - odr) / 2
    omega = 2 * math.pi * rpm / 60
    return {
        "case_mass": disk_mass - n * cavity_mass,
        "case_inertia": case_inertia,
        "roller_mass": roller_mass,
        "point_mass": disk_mass - n * cavity_mass + n * roller_mass,
        "point_inertia": case_inertia + riding,
        "roller_dof_inertia": spin_share * (tube_axial + core_axial),
        "friction": spin_share * 2 * math.pi * design["viscous"] * (odr / 2) ** 3 * lr / clearance,
        "centrifugal": spin_share * core * 4 * core_radius / (3 * math.pi) * d,
        "omega_squared": omega ** 2,
    }


def elastomer(design: dict, rpm: float) -> dict:
    """The elastomer damper of Chapter Three, corrected: disk ODD × DL, ring ODIR/IDIR × LIR on an
    annular layer of thickness h (``thick``) with the ring's radii ODIR/2, IDIR/2.

    A tilt difference Δθ of disk and ring strains the layer at radius ρ and angle ψ by
    ε = ρ sin ψ Δ(sin θ) / h; the restoring torque is ∫ G' ε ρ sin ψ dA = G' I_a Δ(sin θ)/h
    (I_a = π (R_o⁴ − R_i⁴)/4, the annulus's second moment about a diameter), and the Voigt
    loss term the same with μ Δω, μ = G''/(2π f). Centrifugal term of the listing on the ring:
    −arm · m_ring · Ω² sin θ_ring with the layer's mean radius arm = (ODIR + IDIR)/4.
    """
    disk_mass, _, disk_transverse = cylinder(design["ODD"], 0.0, design["DL"])
    ring_mass, _, ring_transverse = cylinder(design["ODIR"], design["IDIR"], design["LIR"])
    second_moment = math.pi * ((design["ODIR"] / 2) ** 4 - (design["IDIR"] / 2) ** 4) / 4
    mu = design["Gpp"] / (2 * math.pi * design["test_frequency"])
    omega = 2 * math.pi * rpm / 60
    return {
        "disk_mass": disk_mass, "disk_inertia": disk_transverse,
        "ring_mass": ring_mass, "ring_inertia": ring_transverse,
        "stiffness": design["Gp"] * second_moment / design["thick"],     # lbf·in per unit Δ(sin θ)
        "damping": mu * second_moment / design["thick"],                 # lbf·in·s/rad
        "centrifugal": (design["ODIR"] + design["IDIR"]) / 4 * ring_mass,
        "omega_squared": omega ** 2,
    }


def internal_damper(mass_next: float, damping_ratio: float = 0.003) -> float:
    """Inter-point damper of the shaft, CD = 2 ζ √(3 EI m_{j+1} / L³) [lbf·s/in] (Chapter Two)."""
    return 2 * damping_ratio * math.sqrt(3 * shaft_ei() * mass_next / ELEMENT_LENGTH ** 3)
