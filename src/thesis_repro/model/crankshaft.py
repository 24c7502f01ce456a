"""The lumped-mass beam model of the crankshaft (thesis Chapter Two, equations 1–8).

Mass points are joined by weightless beam elements. Element ``j`` joins points ``j`` and
``j + 1`` (0-based here; the listing numbers points from 1). Each element is described by
its flexibilities, as in the listing::

    C = L³ / (3 EI)   [in/lbf]      deflection per unit end shear
    g = L / EI        [1/(lbf·in)]  rotation per unit end moment
    P = L² / (2 EI)   [1/lbf]       rotation per unit shear (= deflection per unit moment)

Parameter values are computed in the working precision (``float32`` for the thesis
fidelity) and in the listing's operation order, so that they are bit for bit those of the
Fortran program.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np


@dataclass(frozen=True)
class ChainModel:
    """Arrays of the beam chain, one entry per mass point (index 0 = point 1).

    Attributes (all ``dtype`` arrays of length ``n_points`` unless noted):
        mass: translational mass, lbf·s²/in.
        inertia: rotary inertia about the bending axis, lbf·in·s².
        length: element length L to the next point, in.
        flex_c, flex_g, flex_p: element flexibilities C [in/lbf], g [1/(lbf·in)], P [1/lbf].
        bending_stiffness: EI of the element, lbf·in².
        internal_damping: CD, damper between point j and j+1, lbf·s/in (last entry 0).
        ground_stiffness: k_y, translational spring to ground, lbf/in (bearings).
        ground_damping: c_y, translational damper to ground, lbf·s/in (bearings).
        ground_rot_stiffness: k_θ, rotational spring to ground, lbf·in/rad.
        ground_rot_damping: c_θ, rotational damper to ground, lbf·in·s/rad.
        moment_right_factor, moment_left_factor: factors of M^R and M^L in the rotation
            equation J θ'' = a M^R − b M^L (1 and 1 for a beam; absorber quirks change them).
        external_force: constant external force on each point along +y, lbf (static tests).
        left_damper_factor: factor of the damper to the previous point in each point's
            translational equation (1; an absorber quirk may switch it off), dimensionless.
        mass_density: RO = weight density / gravity, lbf·s²/in⁴ (for absorber geometry).
        youngs_modulus: E, lbf/in².
        damping_ratio: ZETACS of the inter-point damping, dimensionless.
        pi: the value of π the model was built with (the listing's 3.14159 or exact).
    """

    mass: np.ndarray
    inertia: np.ndarray
    length: np.ndarray
    flex_c: np.ndarray
    flex_g: np.ndarray
    flex_p: np.ndarray
    bending_stiffness: np.ndarray
    internal_damping: np.ndarray
    ground_stiffness: np.ndarray
    ground_damping: np.ndarray
    ground_rot_stiffness: np.ndarray
    ground_rot_damping: np.ndarray
    moment_right_factor: np.ndarray
    moment_left_factor: np.ndarray
    external_force: np.ndarray
    left_damper_factor: np.ndarray
    mass_density: np.generic
    youngs_modulus: np.generic
    damping_ratio: np.generic
    pi: np.generic

    @property
    def n_points(self) -> int:
        """Number of mass points in the chain."""
        return int(self.mass.shape[0])

    @property
    def dtype(self) -> np.dtype:
        """Working precision of every array."""
        return self.mass.dtype

    def with_updates(self, **arrays) -> ChainModel:
        """A copy with some arrays replaced (used by absorber types)."""
        return replace(self, **arrays)


def circular_section(outer_diameter, inner_diameter, pi):
    """Area [in²] and second moment of area [in⁴] of a (hollow) circular section.

    Listing order: ``AREA = pi*(OD**2 - ID**2)/4``, ``I = pi*(OD**4 - ID**4)/64``.
    """
    od2 = outer_diameter * outer_diameter
    id2 = inner_diameter * inner_diameter
    area = pi * (od2 - id2) / 4
    second_moment = pi * (od2 * od2 - id2 * id2) / 64
    return area, second_moment


def flexibilities(length, ei):
    """Flexibilities of a beam element of length L [in] and bending stiffness EI [lbf·in²].

    ``C = L**3/(3*EI)`` [in/lbf], ``g = L/EI`` [1/(lbf·in)], ``P = L**2/(2*EI)`` [1/lbf].
    """
    return length * length * length / (3 * ei), length / ei, length * length / (2 * ei)


def element_flexibilities(length, youngs_modulus, pi, outer_diameter, inner_diameter):
    """Flexibilities (C, g, P) and EI of a circular beam element, in the listing's order.

    ``EI = E*pi*(OD**4 - ID**4)/64`` [lbf·in²], then :func:`flexibilities`.
    """
    od2 = outer_diameter * outer_diameter
    id2 = inner_diameter * inner_diameter
    ei = youngs_modulus * pi * (od2 * od2 - id2 * id2) / 64
    return (*flexibilities(length, ei), ei)


def disk_inertia(mass, length, mass_density, pi, outer_diameter, inner_diameter):
    """Rotary inertia [lbf·in·s²] of a cylinder segment about a diameter, listing form.

    ``II = Mass*L**2/12 + L*.25*pi*RO*((OD/2)**4 - (ID/2)**4)``.
    """
    ro2 = (outer_diameter / 2) * (outer_diameter / 2)
    ri2 = (inner_diameter / 2) * (inner_diameter / 2)
    return mass * (length * length) / 12 + length * 0.25 * pi * mass_density * (ro2 * ro2 - ri2 * ri2)


def internal_damping_coefficient(damping_ratio, ei, mass_next, length):
    """Inter-point damper CD [lbf·s/in]: ``CD = 2*ZETACS*SQRT(3*EI*Mass(J+1)/L**3)``."""
    return 2 * damping_ratio * np.sqrt(3 * ei * mass_next / (length * length * length))


def build_crankshaft(model_config: dict, dtype=np.float32, *, listing_pi: bool = True,
                     crank_web_masses: str = "code") -> ChainModel:
    """Build the crankshaft chain from the ``model`` section of the configuration.

    Args:
        model_config: the parsed ``config/model.yaml`` (units as documented there).
        dtype: working precision, ``numpy.float32`` (thesis) or ``numpy.float64``.
        listing_pi: use the listing's ``pi = 3.14159`` (True) or the exact π.
        crank_web_masses: ``"code"`` (the listing, default) or ``"table2"`` (the text).

    Returns:
        The :class:`ChainModel` of the crankshaft with a free rear end.
    """
    f = np.dtype(dtype).type
    shaft = model_config["shaft"]
    n = int(shaft["n_points"])
    pi = f(model_config["excitation"]["listing_pi"]) if listing_pi else f(np.pi)
    od, id_ = f(shaft["outer_diameter"]), f(shaft["inner_diameter"])
    length_value = f(shaft["element_length"])
    youngs = f(shaft["youngs_modulus"])
    mass_density = f(shaft["weight_density"]) / f(shaft["gravity"])  # RO = .28/gr, lbf·s²/in⁴
    zeta = f(shaft["damping_ratio"])

    area, _ = circular_section(od, id_, pi)
    length = np.full(n, length_value, dtype=dtype)
    mass = np.full(n, length_value * area * mass_density, dtype=dtype)  # Mass = L*AREA*RO

    for entry in model_config["crank_web_masses"][crank_web_masses]:
        for point in entry["points"]:
            mass[point - 1] = f(entry["mass"])
    addition = model_config["piston_mass_addition"]
    for point in addition["points"]:
        mass[point - 1] = mass[point - 1] + f(addition["mass"])

    inertia = np.array([disk_inertia(mass[j], length[j], mass_density, pi, od, id_) for j in range(n)],
                       dtype=dtype)
    for entry in model_config["crank_web_inertia"]:
        a, b, d = f(entry["a"]), f(entry["b"]), f(entry["d"])
        for point in entry["points"]:
            m = mass[point - 1]
            inertia[point - 1] = (m / 12) * (a * a + b * b) + m * (d * d)  # II(3) = (M/12)(a²+b²) + M d²
    radius = f(model_config["piston_inertia_radius"])
    for point in addition["points"]:
        inertia[point - 1] = inertia[point - 1] + mass[point - 1] * (radius * radius)

    flex_c, flex_g, flex_p, ei = element_flexibilities(length_value, youngs, pi, od, id_)
    internal = np.zeros(n, dtype=dtype)
    for j in range(n - 1):
        internal[j] = internal_damping_coefficient(zeta, ei, mass[j + 1], length[j])

    ground_k = np.zeros(n, dtype=dtype)
    ground_c = np.zeros(n, dtype=dtype)
    bearings = model_config["bearings"]
    for point in bearings["points"]:
        ground_k[point - 1] = f(bearings["stiffness"])
        ground_c[point - 1] = f(bearings["damping"])

    external = np.zeros(n, dtype=dtype)
    for load in model_config.get("static_loads", []):
        external[load["point"] - 1] = f(load["force"])
    return ChainModel(
        mass=mass,
        inertia=inertia,
        length=length,
        flex_c=np.full(n, flex_c, dtype=dtype),
        flex_g=np.full(n, flex_g, dtype=dtype),
        flex_p=np.full(n, flex_p, dtype=dtype),
        bending_stiffness=np.full(n, ei, dtype=dtype),
        internal_damping=internal,
        ground_stiffness=ground_k,
        ground_damping=ground_c,
        ground_rot_stiffness=np.zeros(n, dtype=dtype),
        ground_rot_damping=np.zeros(n, dtype=dtype),
        moment_right_factor=np.ones(n, dtype=dtype),
        moment_left_factor=np.ones(n, dtype=dtype),
        external_force=external,
        left_damper_factor=np.ones(n, dtype=dtype),
        mass_density=mass_density,
        youngs_modulus=youngs,
        damping_ratio=zeta,
        pi=pi,
    )


def append_point(model: ChainModel, mass, inertia, element_length, element_ei) -> ChainModel:
    """The chain with one more point at its end, joined by a new beam element.

    ``mass`` [lbf·s²/in] and ``inertia`` [lbf·in·s²] of the new point; the element from
    the old last point has length [in] and bending stiffness EI [lbf·in²]. Its damper CD is
    computed from the new point's mass, as the listing's loop 110 does.
    """
    f = model.dtype.type
    last = model.n_points - 1
    flex_c, flex_g, flex_p = flexibilities(f(element_length), f(element_ei))

    def grown(array, new_value, element_value=None):
        out = np.append(array, array.dtype.type(new_value))
        if element_value is not None:
            out[last] = element_value
        return out

    longer = model.with_updates(
        mass=grown(model.mass, mass), inertia=grown(model.inertia, inertia),
        length=grown(model.length, model.length[last], f(element_length)),
        flex_c=grown(model.flex_c, model.flex_c[last], flex_c),
        flex_g=grown(model.flex_g, model.flex_g[last], flex_g),
        flex_p=grown(model.flex_p, model.flex_p[last], flex_p),
        bending_stiffness=grown(model.bending_stiffness, model.bending_stiffness[last], f(element_ei)),
        internal_damping=grown(model.internal_damping, 0),
        ground_stiffness=grown(model.ground_stiffness, 0), ground_damping=grown(model.ground_damping, 0),
        ground_rot_stiffness=grown(model.ground_rot_stiffness, 0),
        ground_rot_damping=grown(model.ground_rot_damping, 0),
        moment_right_factor=grown(model.moment_right_factor, 1), moment_left_factor=grown(model.moment_left_factor, 1),
        external_force=grown(model.external_force, 0), left_damper_factor=grown(model.left_damper_factor, 1),
    )
    return recompute_internal_damping(longer, [last])


def recompute_internal_damping(model: ChainModel, elements) -> ChainModel:
    """Recompute CD of the given 0-based elements after point masses changed.

    The listing computes ``CD(J)`` from ``Mass(J + 1)`` after the absorber has replaced
    point 19, so an absorber that changes a mass must call this.
    """
    internal = model.internal_damping.copy()
    for j in elements:
        internal[j] = internal_damping_coefficient(model.damping_ratio, model.bending_stiffness[j],
                                                   model.mass[j + 1], model.length[j])
    return model.with_updates(internal_damping=internal)
