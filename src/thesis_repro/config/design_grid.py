"""A grid of designs in the workflow configuration (``design_grid``): a parameter study as config only.

``design_grid`` names a ``base`` design of the designs files, a ``name`` prefix and, under
``parameters``, a list of values for each parameter to vary (in the parameter's unit, e.g. ``ODR``
in inch, ``viscous`` in lbf·s/in²). Every combination becomes a design entry
``{name}_{i}_{j}…`` (``i`` the index of the first parameter's value, ``j`` of the second, …): the
base entry with those values and a title that states them, validated like any design, and is
added to the workflow's ``designs``.
"""

from __future__ import annotations

import itertools

from thesis_repro.errors import ConfigError


def grid_designs(grid: dict, designs: dict, source: str) -> dict[str, dict]:
    """The design entries of ``grid`` (the ``design_grid`` section) built from ``designs``
    (the designs files' entries), in grid order; ConfigError naming the field when the base
    design or a parameter is unknown."""
    base = grid["base"]
    if base not in designs:
        raise ConfigError(f"{source}: design_grid.base: {base!r} is not defined in the designs files; allowed: "
                          f"{', '.join(sorted(designs))}")
    entry = designs[base]
    for parameter in grid["parameters"]:
        if parameter not in entry or parameter in ("type", "title", "description"):
            allowed = sorted(k for k in entry if k not in ("type", "title", "description"))
            raise ConfigError(f"{source}: design_grid.parameters: {parameter!r} is not a parameter of design "
                              f"{base!r}; allowed: {', '.join(allowed)}")
    names, values = list(grid["parameters"]), list(grid["parameters"].values())
    generated = {}
    for indices in itertools.product(*(range(len(v)) for v in values)):
        point = {name: values[k][i] for k, (name, i) in enumerate(zip(names, indices, strict=False))}
        label = ", ".join(f"{name} = {value:g}" for name, value in point.items())
        design = f"{grid['name']}_{'_'.join(map(str, indices))}"
        generated[design] = {**entry, **point, "title": f"{entry.get('title', base)}: {label}"}
    return generated
