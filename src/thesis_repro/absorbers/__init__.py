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

import numpy as np

from ..model import ChainModel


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

    ``dof_a``/``dof_b`` are kernel DOF indices (chain translations 0…n−1, rotations
    n…2n−1, extra DOFs from 2n); ``coefficients`` are in the units the kind documents.
    """

    kind: int
    dof_a: int
    dof_b: int
    coefficients: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class Assembly:
    """The crankshaft with an absorber attached, ready for the kernel."""

    chain: ChainModel
    extra_dof_names: tuple[str, ...] = ()
    extra_inertia: tuple = ()          # lbf·in·s² per extra rotational DOF
    couplings: tuple[Coupling, ...] = ()
    notes: tuple[str, ...] = field(default=())


def _registry():
    from . import theoretical_damper

    return {module.NAME: module for module in (theoretical_damper,)}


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


def as_dtype_tuple(values, dtype) -> np.ndarray:
    """An array of ``values`` in the working dtype (helper for assemblies)."""
    return np.asarray(values, dtype=dtype)
