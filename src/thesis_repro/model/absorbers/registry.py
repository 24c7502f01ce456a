"""The absorber types by name: the built-in ones and those of installed plugins.

A type is a module following the protocol of :mod:`thesis_repro.model.absorbers.base`
(``NAME``, ``PARAMETERS``, ``SWITCHES``, ``assemble``). The four built-in types are listed
here; any installed distribution may add more through the entry-point group
``thesis_repro.absorbers`` (``name = "package.module"``), so a user's own package adds a
type without editing this one (docs/adding-an-absorber.md).
"""

from __future__ import annotations

import functools
import importlib.metadata
from types import ModuleType

from thesis_repro.errors import ConfigError
from thesis_repro.model.absorbers import elastomer, flywheel, roller, theoretical_damper
from thesis_repro.model.absorbers.base import Assembly, check_type_module
from thesis_repro.model.crankshaft import ChainModel

#: The entry-point group through which installed packages add absorber types.
ENTRY_POINT_GROUP = "thesis_repro.absorbers"
BUILTIN_TYPES = (theoretical_damper, flywheel, elastomer, roller)


@functools.cache
def absorber_types() -> dict[str, ModuleType]:
    """Every absorber type by name: the built-in ones, then those of the entry-point group
    (loaded on first use, checked against the protocol; a broken plugin raises
    :class:`~thesis_repro.errors.ConfigError` naming its entry point)."""
    types = {module.NAME: module for module in BUILTIN_TYPES}
    for entry in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
        try:
            module = entry.load()
        except Exception as error:  # a broken plugin must say which one it is
            raise ConfigError(f"absorber plugin {entry.name!r} ({entry.value}) cannot be imported: {error}") from None
        problem = check_type_module(module)
        if problem:
            raise ConfigError(f"absorber plugin {entry.name!r} ({entry.value}): {problem}")
        if module.NAME in types and types[module.NAME] is not module:
            raise ConfigError(f"absorber plugin {entry.name!r} ({entry.value}): type {module.NAME!r} is already "
                              f"defined by {types[module.NAME].__name__}")
        types[module.NAME] = module
    return types


def absorber_type(name: str) -> ModuleType:
    """The module of absorber type ``name``; ``KeyError`` naming the allowed types."""
    types = absorber_types()
    try:
        return types[name]
    except KeyError:
        raise KeyError(f"unknown absorber type {name!r}; allowed: {', '.join(sorted(types))}") from None


def assemble(model: ChainModel, design: dict, switches: dict, rpm: float) -> Assembly:
    """Attach the design's absorber to the crankshaft ``model``."""
    module = absorber_type(design["type"])
    params = {name: design[name] for name in module.PARAMETERS if name in design}
    return module.assemble(model, params, switches, rpm)
