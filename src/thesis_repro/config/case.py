"""The effective configuration of one case (design × speed × fidelity) and its overrides.

:func:`case_config` builds it from a loaded configuration
(:func:`thesis_repro.config.loader.load_config`), :func:`apply_overrides` applies
``--set KEY=VALUE`` overrides and re-validates it, :func:`config_hash` identifies it.
A case is a plain mapping (it is stored as JSON in every output): ``design``, ``rpm``
[rev/min], ``fidelity``, ``absorber`` (the design entry), ``switches``, ``solver``, ``model``.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math

import yaml

from thesis_repro.config.configuration import Config
from thesis_repro.config.loader import check_fidelity, check_model_points, validate_against_schema, validate_design
from thesis_repro.errors import ConfigError


def case_config(config: Config, design: str, rpm: float, fidelity: str) -> dict:
    """The effective configuration of one case (design × speed × fidelity).

    Keys: ``design`` (name), ``rpm`` [rev/min], ``fidelity`` (name), ``absorber`` (the
    design entry), ``switches``, ``solver``, ``model``.
    """
    absorber, entry = config.design(design), config.fidelity(fidelity)
    if isinstance(rpm, bool) or not isinstance(rpm, (int, float)) or not rpm > 0 or not math.isfinite(rpm):
        raise ConfigError(f"rpm: {rpm!r} must be a positive number of rev/min")
    return {
        "design": design,
        "rpm": rpm,
        "fidelity": fidelity,
        "absorber": copy.deepcopy(absorber),
        "switches": copy.deepcopy(entry["switches"]),
        "solver": copy.deepcopy(entry["solver"]),
        "model": copy.deepcopy(config.model),
    }


def override_keys(case: dict) -> dict[str, tuple[str, ...]]:
    """Short override names (``bdamp``, ``t_skip``, ``float32`` …) and their full paths."""
    keys: dict[str, tuple[str, ...]] = {}
    for section in ("absorber", "solver", "switches"):
        for key in case[section]:
            if key in ("type", "title", "description"):
                continue
            keys.setdefault(key, (section, key))
    keys["rpm"] = ("rpm",)
    return keys


def _parse_value(text: str):
    """A ``--set`` value: YAML scalars (true, 0.9, velocity), plus numbers like ``2e6``
    that YAML 1.1 would read as strings."""
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        return text
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return value
    return value


def apply_overrides(case: dict, assignments: list[str] | None) -> dict:
    """Apply ``KEY=VALUE`` overrides to a case configuration and re-validate it.

    ``KEY`` is a short name (a design parameter, a solver setting or a switch, e.g.
    ``bdamp``, ``t_skip``, ``float32``) or a dotted path into the case
    (``model.bearings.stiffness``; a number indexes a list: ``model.crank_web_masses.code.0.mass``).
    ``VALUE`` is parsed as YAML (numbers, booleans, strings; ``2e6`` is a number). An unknown key raises
    :class:`ConfigError` listing the allowed short names.
    """
    case = copy.deepcopy(case)
    short = override_keys(case)
    for assignment in assignments or []:
        key, sep, text = assignment.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ConfigError(f"--set {assignment!r}: expected KEY=VALUE")
        value = _parse_value(text)
        path = short.get(key) or tuple(key.split("."))
        if len(path) == 1 and path[0] not in case:
            raise ConfigError(f"--set {key}: unknown key; allowed: {', '.join(sorted(short))} "
                              f"or a dotted path such as model.bearings.stiffness")
        target = case
        for i, part in enumerate(path[:-1]):
            if not _has_item(target, part):
                raise ConfigError(f"--set {key}: {'.'.join(path[:i + 1])} does not exist in the case configuration")
            target = target[_item(target, part)]
        if not _has_item(target, path[-1]):
            allowed = ", ".join(sorted(target)) if isinstance(target, dict) else \
                f"indices 0 to {len(target) - 1}" if isinstance(target, list) else ""
            raise ConfigError(f"--set {key}: unknown key {path[-1]!r}; allowed here: {allowed}")
        target[_item(target, path[-1])] = value
    validate_case(case)
    return case


def _item(target, part: str):
    """The key of ``part`` in ``target``: itself in a mapping, an index (``0``, ``1`` …) in a list."""
    return int(part) if isinstance(target, list) else part


def _has_item(target, part: str) -> bool:
    """True if ``part`` names an entry of ``target`` (a key of a mapping, an index of a list)."""
    if isinstance(target, list):
        return part.isdigit() and int(part) < len(target)
    return isinstance(target, dict) and part in target


def validate_case(case: dict) -> None:
    """Validate an effective case configuration (after overrides)."""
    rpm = case["rpm"]
    if isinstance(rpm, bool) or not isinstance(rpm, (int, float)) or not rpm > 0 or not math.isfinite(rpm):
        raise ConfigError(f"case: field 'rpm': {rpm!r} must be a positive number of rev/min")
    validate_against_schema(case["model"], "model", "case model")
    check_model_points(case["model"], "case model")
    validate_against_schema({case["fidelity"]: {"switches": case["switches"], "solver": case["solver"]}},
                            "fidelities", "case")
    check_fidelity(case["fidelity"], {"switches": case["switches"], "solver": case["solver"]},
                    case["model"], "case")
    validate_design(case["design"], case["absorber"], "case")


def config_hash(case: dict) -> str:
    """SHA-256 of the canonical JSON of an effective case configuration."""
    text = json.dumps(case, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()
