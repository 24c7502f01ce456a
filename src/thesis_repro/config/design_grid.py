"""A grid of designs in the workflow configuration (``design_grid``): a parameter study as config only.

``design_grid`` names a ``base`` design of the designs files, a ``name`` prefix and, under
``parameters``, a list of values for each parameter to vary (in the parameter's unit, e.g. ``ODR``
in inch, ``viscous`` in lbf·s/in²). Every combination becomes a design entry
``{name}_{i}_{j}…`` (``i`` the index of the first parameter's value, ``j`` of the second, …): the
base entry with those values and a title that states them, validated like any design, and is
added to the workflow's ``designs``.

The study page (:mod:`thesis_repro.report.study_page`) compares every grid design with
``baseline`` (default ``free_end``, one of the workflow's designs) over each of
``speed_ranges_rpm`` (``[low, high]`` rev/min; default one range over all speeds):
:func:`design_grid` gives the grid of a loaded configuration as :class:`DesignGrid`.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from thesis_repro.config.configuration import Config
from thesis_repro.errors import ConfigError

#: The design a grid is compared with unless ``design_grid.baseline`` names another.
DEFAULT_BASELINE = "free_end"


@dataclass(frozen=True)
class DesignGrid:
    """The ``design_grid`` of a loaded workflow configuration.

    ``parameters`` is ``((name, values), …)`` in grid order (each value in the parameter's
    unit: in, lbf, s); ``designs`` maps every generated design name to its value indices
    (``roller_map_1_2`` → ``(1, 2)``); ``baseline`` is the design the study compares with;
    ``speed_ranges`` the ``(low, high)`` ranges [rev/min] of its maps.
    """

    name: str
    base: str
    parameters: tuple[tuple[str, tuple[float, ...]], ...]
    designs: dict[str, tuple[int, ...]]
    baseline: str
    speed_ranges: tuple[tuple[float, float], ...]

    @property
    def shape(self) -> tuple[int, ...]:
        """The number of values of each parameter."""
        return tuple(len(values) for _, values in self.parameters)

    def values_of(self, design: str) -> dict[str, float]:
        """The parameter values of a grid design (name → value in the parameter's unit)."""
        return {name: values[i] for (name, values), i in zip(self.parameters, self.designs[design], strict=True)}


def _grid_points(grid: dict):
    """``(design name, indices, {parameter: value})`` of every combination, in grid order."""
    names, values = list(grid["parameters"]), list(grid["parameters"].values())
    for indices in itertools.product(*(range(len(v)) for v in values)):
        point = {name: values[k][i] for k, (name, i) in enumerate(zip(names, indices, strict=True))}
        yield f"{grid['name']}_{'_'.join(map(str, indices))}", indices, point


def design_grid(config: Config) -> DesignGrid | None:
    """The :class:`DesignGrid` of a loaded workflow configuration (None without ``design_grid``).
    ConfigError naming the field when the baseline is not among the workflow's designs or a
    speed range is empty or holds none of the workflow's speeds."""
    grid = config.design_grid
    if grid is None:
        return None
    baseline = grid.get("baseline", DEFAULT_BASELINE)
    if baseline not in config.designs:
        raise ConfigError(f"design_grid.baseline: {baseline!r} is not among the workflow's designs; allowed: "
                          f"{', '.join(config.designs)} (add it to designs, or name another baseline)")
    speeds = config.speeds_rpm
    ranges = tuple(tuple(float(v) for v in r) for r in grid.get("speed_ranges_rpm", [[min(speeds), max(speeds)]]))
    for k, (low, high) in enumerate(ranges):
        if not low <= high or not any(low <= rpm <= high for rpm in speeds):
            raise ConfigError(f"design_grid.speed_ranges_rpm.{k}: [{low:g}, {high:g}] rev/min must be low <= high "
                              f"and hold at least one of the workflow's speeds_rpm ({min(speeds):g}-{max(speeds):g})")
    points = list(_grid_points(grid))
    return DesignGrid(name=grid["name"], base=grid["base"],
                      parameters=tuple((n, tuple(float(v) for v in vs)) for n, vs in grid["parameters"].items()),
                      designs={design: indices for design, indices, _ in points}, baseline=baseline,
                      speed_ranges=ranges)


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
    generated = {}
    for design, _, point in _grid_points(grid):
        label = ", ".join(f"{name} = {value:g}" for name, value in point.items())
        generated[design] = {**entry, **point, "title": f"{entry.get('title', base)}: {label}"}
    return generated
