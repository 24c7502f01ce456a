"""The protocol of an absorber type, and the pieces every type builds its assembly from.

An absorber type is a module (one per type, found by :mod:`thesis_repro.model.absorbers.registry`)
that defines

* ``NAME``: the ``type`` string of a design entry (``designs.yaml``);
* ``PARAMETERS``: a mapping ``name -> Parameter`` (unit, description, bounds), from which
  design entries are validated before any simulation starts;
* ``SWITCHES``: a mapping ``name -> Switch`` of the type's own quirk switches (allowed values,
  the value of the thesis and of the corrected fidelity, meaning); the fidelity schema's
  switch section is built from them, and a fidelity that does not set one gets its default;
* ``assemble(model, params, switches, rpm) -> Assembly``: the crankshaft chain with the
  absorber attached (changed point properties, extra DOFs, coupling elements);
* optionally ``check_geometry(design) -> str | None``: a cross-field check of a design entry.

The one RK4 kernel (:mod:`thesis_repro.solver.kernel`) runs every assembly through the coupling
vocabulary below, so a new type never copies the integrator. See docs/adding-an-absorber.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from thesis_repro.model.crankshaft import ChainModel, recompute_internal_damping

#: Kinds of coupling element (rows of ``couplings``: kind, dof_a, dof_b, dof_c; ``coef``
#: holds up to four coefficients per element). Loads are added in element order, after
#: the chain's own terms and before the division by mass or inertia.
COUPLING_VISCOUS = 1      # torque c (ω_a − ω_b): −on a, +on b. coef0 = c [lbf·in·s/rad]
COUPLING_CENTRIFUGAL = 2  # torque −(K sin θ_a) Ω² on a. coef0 = K [lbf·s²·in], coef1 = Ω² [1/s²]
COUPLING_VOIGT = 3        # Voigt elastomer between a (disk) and b (ring): strain ε = r/h (sin θ_a − sin θ_b),
                          # torque T = A' (G' ε + μ r/h (ω_a − ω_b)): −T on a, +T on b.
                          # coef0 = A' = area·arm/4 [in³], coef1 = G' [lbf/in²], coef2 = r/h [-],
                          # coef3 = μ r/h [lbf·s/in²]
COUPLING_VOIGT_LISTING = 4  # as COUPLING_VOIGT, but b receives A' (G' ε + μ r/h (ω_b − ω_a)): the
                            # elastomer listing's anti-dissipative ring damping sign
COUPLING_DAMPER_FORCE = 5   # force coef0 (v_b − v_c) on a [lbf]: a damper whose velocities are
                            # taken from other DOFs (the elastomer listing's ring, CD(19)*(Y(18)−Y(20)))
COUPLING_SPRING = 6       # linear spring k (x_a − x_b): −on a, +on b (a torsional spring between two
                          # rotations, or a spring between two translations). coef0 = k [lbf·in/rad or lbf/in]


@dataclass(frozen=True)
class Parameter:
    """A design parameter: its unit, meaning and admissible range."""

    unit: str
    description: str
    minimum: float | None = None
    exclusive_minimum: bool = False
    required: bool = True


@dataclass(frozen=True)
class Switch:
    """A quirk switch of one absorber type: where the listing and the physics part.

    ``allowed`` are its values, ``thesis`` and ``corrected`` the values of the two shipped
    fidelities (the listing as it ran, the physics done right), ``meaning`` one line of what
    it changes.
    """

    allowed: tuple
    thesis: object
    corrected: object
    meaning: str

    def default(self, fidelity: str):
        """The value of a shipped fidelity (``thesis`` or ``corrected``); ``None`` for another."""
        return {"thesis": self.thesis, "corrected": self.corrected}.get(fidelity)

    def schema(self) -> dict:
        """The JSON-schema property of the switch."""
        return {"enum": list(self.allowed), "description": self.meaning}


@dataclass(frozen=True)
class Coupling:
    """A coupling element between DOFs (kinds: see :mod:`thesis_repro.solver.kernel`).

    ``dof_a``/``dof_b``/``dof_c`` are kernel DOF indices (chain translations 0…n−1,
    rotations n…2n−1, extra DOFs from 2n; ``dof_c`` only for kinds that use a third DOF);
    ``coefficients`` (up to four) are in the units the kind documents.
    """

    kind: int
    dof_a: int
    dof_b: int
    coefficients: tuple = (0.0, 0.0)
    dof_c: int = -1


@dataclass(frozen=True)
class Assembly:
    """The crankshaft with an absorber attached, ready for the kernel.

    ``effective`` names every value the assembly uses in place of the design's own (a switch
    such as the thesis fidelity's INTEGER truncation changed it): ``name -> value`` in the unit
    of the parameter of that name (or the unit its note states); ``notes`` says in one line
    each what changed and by how much. Both are empty when the design runs as designed; the
    case runner prints the notes and the NetCDF file records designed and effective values.
    """

    chain: ChainModel
    extra_dof_names: tuple[str, ...] = ()
    extra_inertia: tuple = ()          # lbf·in·s² per extra rotational DOF
    couplings: tuple[Coupling, ...] = ()
    notes: tuple[str, ...] = field(default=())
    effective: dict = field(default_factory=dict)


def replace_rear_point(model: ChainModel, mass, inertia) -> ChainModel:
    """The chain with the last point's mass [lbf·s²/in] and inertia [lbf·in·s²] replaced.

    An absorber mounted in place of point 19 sets ``Mass(19)`` and ``II(19)`` before the
    listing's loop 110 computes ``CD(J) = 2*ZETACS*SQRT(3*EI(J)*Mass(J+1)/L(J)**3)``, so the
    damper of the last element, CD(18), is recomputed from the new mass (flywheel, elastomer
    and roller listings alike).
    """
    last = model.n_points - 1
    masses = model.mass.copy()
    inertias = model.inertia.copy()
    masses[last] = mass
    inertias[last] = inertia
    return recompute_internal_damping(model.with_updates(mass=masses, inertia=inertias), [last - 1])


def check_type_module(module) -> str | None:
    """What is wrong with ``module`` as an absorber type (None when it follows the protocol)."""
    if not isinstance(getattr(module, "NAME", None), str) or not module.NAME:
        return "NAME (the design entries' type string) is missing"
    parameters = getattr(module, "PARAMETERS", None)
    if not isinstance(parameters, dict) or not all(isinstance(p, Parameter) for p in parameters.values()):
        return "PARAMETERS must map parameter names to Parameter"
    switches = getattr(module, "SWITCHES", None)
    if not isinstance(switches, dict) or not all(isinstance(s, Switch) for s in switches.values()):
        return "SWITCHES must map switch names to Switch"
    for name, switch in switches.items():
        if switch.thesis not in switch.allowed or switch.corrected not in switch.allowed:
            return f"switch {name!r}: its thesis and corrected values must be among {list(switch.allowed)}"
    if not callable(getattr(module, "assemble", None)):
        return "assemble(model, params, switches, rpm) is missing"
    return None
