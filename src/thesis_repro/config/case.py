"""One case (design × speed × fidelity): :class:`Case`, its overrides and its identities.

:func:`case_config` builds it from a loaded configuration
(:func:`thesis_repro.config.loader.load_config`), :func:`apply_overrides` applies
``--set KEY=VALUE`` overrides and re-validates it. A :class:`Case` is frozen and typed:
``design``, ``rpm`` [rev/min], ``fidelity``, ``absorber`` (the design entry), ``switches``,
``solver``, ``model`` (its sections are the plain mappings of the configuration files). Its
three identities are properties: :attr:`Case.config_hash` (the whole case: what a case file
holds), :attr:`Case.physics_hash` (without its names: what it simulates) and
:attr:`Case.trajectory_key` (without the window-only solver keys: the trajectory it
integrates). It is plain JSON only where it is written or hashed (:meth:`Case.to_dict`, every
output stores it; :meth:`Case.from_dict` reads it back).
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import json
import math
from dataclasses import dataclass

import yaml

from thesis_repro.config.configuration import Config
from thesis_repro.config.loader import check_fidelity, check_model_points, validate_against_schema, validate_design
from thesis_repro.errors import ConfigError

#: Solver settings that only shape a case's output window: cases that differ only in these
#: share one trajectory (:attr:`Case.trajectory_key`).
WINDOW_KEYS = ("t_skip", "window", "n_samples", "revolutions")
#: The fields of a case, in the order of its JSON.
CASE_FIELDS = ("design", "rpm", "fidelity", "absorber", "switches", "solver", "model")


@dataclass(frozen=True)
class Case:
    """The effective configuration of one case. ``rpm`` is the engine speed [rev/min] as written
    (3000 and 3000.0 hash apart); ``absorber`` the design entry (``type`` and its parameters,
    inch, lbf, s); ``switches`` and ``solver`` the fidelity's; ``model`` the model file's
    mapping. Do not modify the sections: :func:`apply_overrides` makes a changed case."""

    design: str
    rpm: float
    fidelity: str
    absorber: dict
    switches: dict
    solver: dict
    model: dict

    @classmethod
    def from_dict(cls, document: dict) -> Case:
        """The case of a JSON document (:meth:`to_dict`, e.g. a case file's ``config_json``)."""
        missing = [name for name in CASE_FIELDS if name not in document]
        extra = sorted(set(document) - set(CASE_FIELDS))
        if missing or extra:
            raise ConfigError(f"case: fields {', '.join(missing or extra)} "
                              f"{'missing' if missing else 'unknown'}; allowed: {', '.join(CASE_FIELDS)}")
        return cls(**{name: document[name] for name in CASE_FIELDS})

    def to_dict(self) -> dict:
        """The case as plain JSON (a new mapping; the sections are this case's own)."""
        return {name: getattr(self, name) for name in CASE_FIELDS}

    def at_speed(self, rpm: float) -> Case:
        """The same case at engine speed ``rpm`` [rev/min]."""
        return dataclasses.replace(self, rpm=rpm)

    @property
    def config_hash(self) -> str:
        """SHA-256 of the canonical JSON of the whole case (:func:`config_hash`)."""
        return config_hash(self.to_dict())

    @property
    def physics_hash(self) -> str:
        """SHA-256 of the case without its names (design name, title, description).

        Two cases with the same hash simulate the same thing (same fidelity, switches, solver,
        model, absorber parameters and speed in rev/min), whatever their design is called.
        """
        absorber = {k: v for k, v in self.absorber.items() if k not in ("title", "description")}
        return config_hash({**{k: v for k, v in self.to_dict().items() if k != "design"}, "absorber": absorber})

    @property
    def trajectory_key(self) -> str:
        """Identity of the case's trajectory: its JSON without the window-only solver keys
        (:data:`WINDOW_KEYS`)."""
        trajectory = copy.deepcopy(self.to_dict())
        for key in WINDOW_KEYS:
            trajectory["solver"].pop(key, None)
        return json.dumps(trajectory, sort_keys=True, default=str)


def case_config(config: Config, design: str, rpm: float, fidelity: str) -> Case:
    """The :class:`Case` of ``design`` at ``rpm`` [rev/min] in ``fidelity`` (its sections deep
    copies of the configuration's entries); ConfigError naming the field for an undefined design
    or fidelity or a speed that is not a positive number."""
    absorber, entry = config.design(design), config.fidelity(fidelity)
    if isinstance(rpm, bool) or not isinstance(rpm, (int, float)) or not rpm > 0 or not math.isfinite(rpm):
        raise ConfigError(f"rpm: {rpm!r} must be a positive number of rev/min")
    return Case(design, rpm, fidelity, copy.deepcopy(absorber), copy.deepcopy(entry["switches"]),
                copy.deepcopy(entry["solver"]), copy.deepcopy(config.model))


def override_keys(case: Case) -> dict[str, tuple[str, ...]]:
    """Short override names (``bdamp``, ``t_skip``, ``float32`` …) and their full paths."""
    keys: dict[str, tuple[str, ...]] = {}
    for section in ("absorber", "solver", "switches"):
        for key in getattr(case, section):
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


def apply_overrides(case: Case, assignments: list[str] | None) -> Case:
    """Apply ``KEY=VALUE`` overrides to a case configuration and re-validate it.

    ``KEY`` is a short name (a design parameter, a solver setting or a switch, e.g.
    ``bdamp``, ``t_skip``, ``float32``) or a dotted path into the case
    (``model.bearings.stiffness``; a number indexes a list: ``model.crank_web_masses.code.0.mass``).
    ``VALUE`` is parsed as YAML (numbers, booleans, strings; ``2e6`` is a number). An unknown key raises
    :class:`ConfigError` listing the allowed short names. Returns a new case.
    """
    short = override_keys(case)
    case = copy.deepcopy(case.to_dict())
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
    changed = Case.from_dict(case)
    validate_case(changed)
    return changed


def _item(target, part: str):
    """The key of ``part`` in ``target``: itself in a mapping, an index (``0``, ``1`` …) in a list."""
    return int(part) if isinstance(target, list) else part


def _has_item(target, part: str) -> bool:
    """True if ``part`` names an entry of ``target`` (a key of a mapping, an index of a list)."""
    if isinstance(target, list):
        return part.isdigit() and int(part) < len(target)
    return isinstance(target, dict) and part in target


def validate_case(case: Case) -> None:
    """Validate an effective case configuration (after overrides)."""
    rpm = case.rpm
    if isinstance(rpm, bool) or not isinstance(rpm, (int, float)) or not rpm > 0 or not math.isfinite(rpm):
        raise ConfigError(f"case: field 'rpm': {rpm!r} must be a positive number of rev/min")
    validate_against_schema(case.model, "model", "case model")
    check_model_points(case.model, "case model")
    validate_against_schema({case.fidelity: {"switches": case.switches, "solver": case.solver}},
                            "fidelities", "case")
    check_fidelity(case.fidelity, {"switches": case.switches, "solver": case.solver}, case.model, "case")
    validate_design(case.design, case.absorber, "case")


def config_hash(document: dict) -> str:
    """SHA-256 of the canonical JSON of a plain JSON ``document`` (a case's :meth:`Case.to_dict`,
    the workflow configuration's results-deciding part)."""
    if not isinstance(document, dict):  # a Case would hash as its repr: use Case.config_hash
        raise TypeError(f"config_hash: a plain JSON mapping, not {type(document).__name__}")
    text = json.dumps(document, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()
