"""Absorber types: one small module each, registered by name.

An absorber type is a module that defines

* ``NAME``: the ``type`` string used in ``config/designs.yaml``;
* ``PARAMETERS``: a mapping ``name -> Parameter`` (unit, description, bounds), from which
  design entries are validated before any simulation starts;
* ``assemble(model, params, switches, rpm) -> Assembly``: the crankshaft chain with the
  absorber attached (changed point properties, extra DOFs, coupling elements).

The one RK4 kernel (:mod:`thesis_repro.kernel`) runs every assembly, so a new type never
copies the integrator. See docs/adding-an-absorber.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field


from ..model import ChainModel, recompute_internal_damping


@dataclass(frozen=True)
class Parameter:
    """A design parameter: its unit, meaning and admissible range."""

    unit: str
    description: str
    minimum: float | None = None
    exclusive_minimum: bool = False
    required: bool = True


@dataclass(frozen=True)
class Coupling:
    """A coupling element between DOFs (kinds: see :mod:`thesis_repro.kernel`).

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
    """The crankshaft with an absorber attached, ready for the kernel."""

    chain: ChainModel
    extra_dof_names: tuple[str, ...] = ()
    extra_inertia: tuple = ()          # lbf·in·s² per extra rotational DOF
    couplings: tuple[Coupling, ...] = ()
    notes: tuple[str, ...] = field(default=())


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


def _registry():
    from . import elastomer, flywheel, roller, theoretical_damper

    return {module.NAME: module for module in (theoretical_damper, flywheel, elastomer, roller)}


ABSORBER_TYPES = _registry()


def absorber_type(name: str):
    """The module of absorber type ``name``; ``KeyError`` naming the allowed types."""
    try:
        return ABSORBER_TYPES[name]
    except KeyError:
        raise KeyError(f"unknown absorber type {name!r}; allowed: {', '.join(sorted(ABSORBER_TYPES))}") from None


def assemble(model: ChainModel, design: dict, switches: dict, rpm: float) -> Assembly:
    """Attach the design's absorber to the crankshaft ``model``."""
    module = absorber_type(design["type"])
    params = {name: design[name] for name in module.PARAMETERS if name in design}
    return module.assemble(model, params, switches, rpm)
