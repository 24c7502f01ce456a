"""Absorber tuning on the frequency-domain model.

The thesis concluded that "tuning the crankshaft and absorber/damper system within a smaller
speed range is a more feasible solution" but had no tool to tune. Here the objective is the
thesis's own measure, the band sum at a mass point (default 19: sum of the PSPlot amplitudes
over 150–550 Hz, corrected window), averaged over speeds in a chosen range,

    J(p) = mean_{rpm in range} sum_19(p, rpm)   [in],

evaluated with the exact steady state (:func:`band_sums`: one linear model per candidate, all speeds
batched, the same numbers as :func:`thesis_repro.frequency.steady_state.sweep`), and minimised
over some of a design's parameters inside given bounds (the envelope) with Powell's method
(scipy.optimize, derivative-free: J has kinks where a resonance crosses a band edge).
Parameters whose bounds span more than a decade are searched on a log scale. A candidate the
absorber type rejects (its ``check_geometry``) counts as infeasible.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from thesis_repro.config.case import case_config
from thesis_repro.config.configuration import Config
from thesis_repro.config.loader import validate_design
from thesis_repro.errors import ConfigError
from thesis_repro.frequency.steady_state import (
    DEFAULT_MAX_FREQUENCY_HZ,
    STEADY_FIDELITY,
    responses,
    speed_array,
    steady_state,
)
from thesis_repro.model.absorbers.registry import absorber_type
from thesis_repro.solver.simulate import divergence_error, simulate_many
from thesis_repro.spectral import band_statistics


@dataclass(frozen=True)
class TuningResult:
    """The best design found.

    Attributes:
        design: the starting design's name.
        parameters: the tuned values (units of the absorber type's ``PARAMETERS``).
        objective: J of the tuned design [in].
        start_objective: J of the starting design [in].
        rpms: the speeds J averages over [rev/min].
        evaluations: number of designs evaluated.
        message: the optimiser's message.
    """

    design: str
    parameters: dict
    objective: float
    start_objective: float
    rpms: np.ndarray
    evaluations: int
    message: str


def speed_grid(rpm_range, n_speeds: int) -> np.ndarray:
    """``n_speeds`` equally spaced speeds [rev/min] from rpm_range[0] to rpm_range[1]."""
    low, high = (float(v) for v in rpm_range)
    if not 0 < low <= high:
        raise ValueError(f"rpm_range: need 0 < low <= high [rev/min], got {rpm_range!r}")
    if isinstance(n_speeds, bool) or not isinstance(n_speeds, (int, np.integer)) or n_speeds < 1:
        raise ValueError(f"n_speeds: must be a positive integer, got {n_speeds!r}")
    return np.linspace(low, high, n_speeds)


def with_parameters(config: Config, design: str, parameters: dict) -> Config:
    """A copy of ``config`` whose design ``design`` has ``parameters`` replaced (validated:
    ``ConfigError`` naming the field for an unknown or impossible value)."""
    entry = {**copy.deepcopy(config.design(design)), **{k: float(v) for k, v in parameters.items()}}
    validate_design(design, entry, "tuning")
    return config.with_design_entries({design: entry})


def band_energy(config: Config, design: str, rpms, parameters: dict | None = None, point: int = 19,
                max_frequency_hz: float = DEFAULT_MAX_FREQUENCY_HZ) -> float:
    """J = mean over ``rpms`` [rev/min] of the band sum at ``point`` [in], for ``design`` with
    ``parameters`` replaced (corrected fidelity, exact steady state)."""
    return float(np.mean(band_sums(config, design, rpms, parameters, point, max_frequency_hz)))


def band_sums(config: Config, design: str, rpms, parameters: dict | None = None, point: int = 19,
              max_frequency_hz: float = DEFAULT_MAX_FREQUENCY_HZ) -> np.ndarray:
    """The band sum at ``point`` [in] at each speed of ``rpms`` [rev/min] (1-D), for ``design``
    with ``parameters`` replaced: the ``sum`` column of :func:`~thesis_repro.frequency.steady_state.sweep`
    without its order amplitudes and its Dataset, all speeds from one linear model and one
    eigendecomposition (:func:`~thesis_repro.frequency.steady_state.responses`)."""
    grid = speed_array(rpms)
    case = case_config(with_parameters(config, design, parameters or {}), design, float(grid.min()), STEADY_FIDELITY)
    return np.array([band_statistics(state.displacement[:, 0]).sum
                     for state in responses(case, grid, (point,), max_frequency_hz)])


def _check_bounds(config: Config, design: str, bounds: dict) -> dict:
    config.design(design)  # ConfigError naming the allowed designs
    parameters = absorber_type(config.design(design)["type"]).PARAMETERS
    if not bounds:
        raise ValueError("bounds: name at least one parameter to tune, e.g. {'ODF': (4.0, 8.0)}")
    checked = {}
    for name, limits in bounds.items():
        if name not in parameters:
            raise ValueError(f"bounds: {name!r} is not a parameter of design {design!r}; allowed: "
                             f"{', '.join(sorted(parameters))}")
        low, high = (float(v) for v in limits)
        if not (math.isfinite(low) and math.isfinite(high) and low < high):
            raise ValueError(f"bounds: {name!r}: need finite low < high ({parameters[name].unit}), got {limits!r}")
        checked[name] = (low, high)
    return checked


def tune(config: Config, design: str, bounds: dict, rpm_range=(1500.0, 6000.0), n_speeds: int = 46,
         point: int = 19, max_evaluations: int = 200,
         max_frequency_hz: float = DEFAULT_MAX_FREQUENCY_HZ) -> TuningResult:
    """Minimise J over the parameters named in ``bounds`` (name → (low, high), the type's units),
    starting from the design's own values (clipped into the bounds).

    Raises ``ValueError`` naming the argument for an unknown parameter, empty or inverted
    bounds, or a bad speed range, before any evaluation.
    """
    bounds = _check_bounds(config, design, bounds)
    rpms = speed_grid(rpm_range, n_speeds)
    names = list(bounds)
    logarithmic = [bounds[n][0] > 0 and bounds[n][1] / bounds[n][0] > 10 for n in names]

    def to_value(u):
        values = {}
        for name, log, x in zip(names, logarithmic, np.clip(u, 0.0, 1.0), strict=True):
            low, high = bounds[name]
            values[name] = low * (high / low) ** x if log else low + (high - low) * x
        return values

    def to_unit(values):
        unit = []
        for name, log in zip(names, logarithmic, strict=True):
            low, high = bounds[name]
            v = min(max(float(values[name]), low), high)
            unit.append(math.log(v / low) / math.log(high / low) if log else (v - low) / (high - low))
        return np.array(unit)

    evaluated = {}

    def evaluate(u):
        """J of the design at unit coordinates u; inf where the absorber type rejects it."""
        values = to_value(u)
        key = tuple(values[n] for n in names)
        if key not in evaluated:
            try:
                evaluated[key] = band_energy(config, design, rpms, values, point, max_frequency_hz)
            except ConfigError:
                evaluated[key] = math.inf
        return evaluated[key]

    def objective(u):
        value = evaluate(u)
        return value if math.isfinite(value) else 1e6  # a finite wall for the line searches

    start_unit = to_unit(config.design(design))
    start = evaluate(start_unit)
    if math.isinf(start):
        raise ValueError(f"bounds: the starting design {to_value(start_unit)} (the design's values clipped into "
                         f"the bounds) is rejected by its absorber type; choose bounds containing a valid design")
    found = scipy.optimize.minimize(objective, start_unit, method="Powell",
                                    bounds=[(0.0, 1.0)] * len(names),
                                    options={"maxfev": max_evaluations, "xtol": 1e-4, "ftol": 1e-6})
    # the best design evaluated (Powell stopped by maxfev returns its current point, not its best)
    key, value = min(evaluated.items(), key=lambda item: item[1])
    return TuningResult(design=design, parameters=dict(zip(names, key, strict=True)), objective=float(value),
                        start_objective=float(start), rpms=rpms, evaluations=len(evaluated),
                        message=str(found.message))


def verify(config: Config, design: str, checks, point: int = 19) -> list[tuple[float, float, float]]:
    """Check tuned designs with the RK4 solver: for each ``(parameters, rpm)`` of ``checks``
    (tuned values in the type's units, speed in rev/min), ``(rpm, steady-state sum, RK4 sum)``
    [rev/min, in, in] at ``point`` (corrected fidelity, 150 revolutions). The RK4 runs are one
    batch (:func:`~thesis_repro.solver.simulate.simulate_many`: each lane bit for bit its own run);
    a diverged run raises :class:`~thesis_repro.errors.DivergenceError`."""
    cases = [case_config(with_parameters(config, design, parameters), design, float(rpm), "corrected")
             for parameters, rpm in checks]
    rows = []
    for case, result in zip(cases, simulate_many(cases), strict=True):
        if result.status == "diverged":
            raise divergence_error(case, result)
        expected = steady_state(case, points=(point,)).statistics()[f"sum_{point}"]
        rows.append((case.rpm, expected, band_statistics(result.displacement[:, point - 1]).sum))
    return rows
