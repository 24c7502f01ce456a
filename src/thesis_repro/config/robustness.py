"""The robustness study of a workflow configuration (its ``robustness`` section), typed and checked.

The section (schema ``schemas/robustness.schema.yaml``; docs/robustness.md) names uncertain
parameters, each a dimensionless factor on the nominal value of one or more settings of a case
(dotted paths such as ``model.bearings.stiffness`` or ``absorber.viscous``, applied with
:func:`thesis_repro.config.case.apply_overrides`), the sampler and its seed, and the share of
samples that RK4 checks. :func:`robustness_study` gives it as :class:`RobustnessStudy`, with every
cross-field problem a JSON schema cannot express raised as :class:`ConfigError` naming the field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from thesis_repro.config.case import Case, apply_overrides, case_config
from thesis_repro.config.configuration import Config
from thesis_repro.errors import ConfigError

#: The fidelity of the study's evaluations unless the section names it (the only one allowed).
STUDY_FIDELITY = "corrected"
DEFAULT_CONFIDENCE = 0.95
DEFAULT_JOBS = 2
#: Revolutions of the RK4 check's runs unless the section names them (docs/robustness.md).
DEFAULT_RK4_REVOLUTIONS = 300


@dataclass(frozen=True)
class UncertainParameter:
    """One uncertain factor: ``paths`` (dotted case paths) multiplied by a factor between
    ``low`` and ``high`` (dimensionless), ``distribution`` ``uniform`` or ``loguniform``;
    ``types``: the absorber types whose designs its ``absorber.*`` paths apply to (empty for
    model paths, which apply to every design)."""

    name: str
    paths: tuple[str, ...]
    types: tuple[str, ...]
    distribution: str
    low: float
    high: float
    reason: str

    def factor(self, unit: float) -> float:
        """The factor at ``unit`` ∈ [0, 1] (the quantile of the distribution)."""
        if self.distribution == "loguniform":
            return self.low * (self.high / self.low) ** unit
        return self.low + (self.high - self.low) * unit

    def unit(self, factor: float) -> float:
        """The inverse of :meth:`factor`: the quantile of ``factor``."""
        if self.distribution == "loguniform":
            return math.log(factor / self.low) / math.log(self.high / self.low)
        return (factor - self.low) / (self.high - self.low)

    def applies_to(self, absorber_type: str) -> bool:
        """True if this parameter changes designs of ``absorber_type``."""
        return not self.types or absorber_type in self.types


@dataclass(frozen=True)
class RobustnessStudy:
    """The ``robustness`` section: the parameters (in order), the Saltelli base sample count
    ``base_samples`` (N; N (D + 2) samples), the ``seed``, the RK4 check (``rk4_fraction`` of
    the samples, ``rk4_cases_per_sample`` cases each, runs of ``rk4_revolutions``), the
    ``confidence`` level, the number of evaluation ``jobs``, the ``fidelity``, and the study's
    designs and speeds [rev/min] (the workflow's)."""

    parameters: tuple[UncertainParameter, ...]
    base_samples: int
    seed: int
    rk4_fraction: float
    rk4_cases_per_sample: int
    rk4_revolutions: int
    confidence: float
    jobs: int
    fidelity: str
    designs: tuple[str, ...]
    speeds_rpm: tuple[float, ...]
    report_file: str | None

    @property
    def n_samples(self) -> int:
        """Samples of the Saltelli scheme without second-order terms: N (D + 2)."""
        return self.base_samples * (len(self.parameters) + 2)


def _parameter(name: str, entry: dict, config: Config) -> UncertainParameter:
    where = f"robustness.parameters.{name}"
    low, high = (float(v) for v in entry["factor"])
    if not low < high:
        raise ConfigError(f"{where}.factor: [{low:g}, {high:g}] must have low < high (dimensionless factors)")
    types = tuple(entry.get("types", ()))
    absorber_paths = [p for p in entry["paths"] if p.startswith("absorber.")]
    if absorber_paths and not types:
        raise ConfigError(f"{where}.types: needed for the absorber paths {', '.join(absorber_paths)}: the absorber "
                          f"types whose designs they apply to")
    if types and len(absorber_paths) != len(entry["paths"]):
        raise ConfigError(f"{where}.paths: types are given, so every path must be absorber.*; split the model paths "
                          f"into a parameter of their own")
    designs = {d: config.design(d) for d in config.designs}
    known = sorted({e["type"] for e in designs.values()})
    for kind in types:
        if kind not in known:
            raise ConfigError(f"{where}.types: {kind!r} is not the type of any of the workflow's designs; "
                              f"allowed: {', '.join(known)}")
    parameter = UncertainParameter(name, tuple(entry["paths"]), types, entry.get("distribution", "uniform"),
                                   low, high, entry["reason"])
    # one design of each type the parameter applies to (model paths: the first design)
    checked = [next(d for d, e in designs.items() if e["type"] == kind) for kind in types] or [config.designs[0]]
    for design in checked:
        case = case_config(config, design, float(config.speeds_rpm[0]), STUDY_FIDELITY)
        for path in parameter.paths:
            try:
                value = nominal_value(case, path)
                apply_overrides(case, [f"{path}={value * high!r}"])
            except ConfigError as error:
                raise ConfigError(f"{where}.paths: {path}: {error}") from None
    return parameter


def nominal_value(case: Case, path: str) -> float:
    """The number at dotted ``path`` of ``case`` (a number indexes a list); ConfigError when it
    does not exist or is not a number."""
    target = case.to_dict()
    for part in path.split("."):
        if isinstance(target, list) and part.isdigit() and int(part) < len(target):
            target = target[int(part)]
        elif isinstance(target, dict) and part in target:
            target = target[part]
        else:
            allowed = ", ".join(sorted(target)) if isinstance(target, dict) else \
                f"indices 0 to {len(target) - 1}" if isinstance(target, list) else "nothing (a value)"
            raise ConfigError(f"{path}: {part!r} does not exist in the case configuration of design "
                              f"{case.design!r}; allowed here: {allowed}")
    if isinstance(target, bool) or not isinstance(target, (int, float)):
        raise ConfigError(f"{path} is {target!r}, not a number")
    return float(target)


def robustness_study(config: Config) -> RobustnessStudy | None:
    """The :class:`RobustnessStudy` of a loaded configuration (None without ``robustness``);
    ConfigError naming the field for what the schema cannot check: a factor's bounds, a path
    that does not exist in the case configuration of the designs it applies to, an absorber type
    none of the workflow's designs has, a base sample count that is not a power of two."""
    section = config.robustness
    if section is None:
        return None
    sampler = section["sampler"]
    n = int(sampler["base_samples"])
    if n & (n - 1):
        raise ConfigError(f"robustness.sampler.base_samples: {n} is not a power of two (the Sobol' sequence is "
                          f"balanced only for powers of two: 4, 8, 16, 32, 64, ...)")
    parameters = tuple(_parameter(name, entry, config) for name, entry in section["parameters"].items())
    check = section["rk4_check"]
    fidelity = section.get("fidelity", STUDY_FIDELITY)
    revolutions = int(check.get("revolutions", DEFAULT_RK4_REVOLUTIONS))
    base = config.fidelity(fidelity)["solver"]["revolutions"]
    if revolutions < base or (revolutions - base) % 2:
        raise ConfigError(f"robustness.rk4_check.revolutions: {revolutions} must be the {fidelity} fidelity's "
                          f"{base} plus whole 4-stroke cycles (an even number of revolutions more), so that the "
                          f"RK4 window lies whole cycles after the steady state's")
    return RobustnessStudy(parameters=parameters, base_samples=n, seed=int(sampler["seed"]),
                           rk4_fraction=float(check["fraction"]),
                           rk4_cases_per_sample=int(check.get("cases_per_sample", 1)), rk4_revolutions=revolutions,
                           confidence=float(section.get("confidence", DEFAULT_CONFIDENCE)),
                           jobs=int(section.get("jobs", DEFAULT_JOBS)),
                           fidelity=fidelity,
                           designs=tuple(config.designs), speeds_rpm=tuple(float(r) for r in config.speeds_rpm),
                           report_file=section.get("report_file"))
