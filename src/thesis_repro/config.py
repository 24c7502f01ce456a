"""Loading, validating and overriding the configuration.

The workflow configuration (``config/config.yaml``) names three data files: the model
(``config/model.yaml``), the fidelities (``config/fidelities.yaml``) and the designs
(``config/designs.yaml``). Each is validated against its JSON schema in
``workflow/schemas/`` (the designs against the parameter tables of the absorber types),
before any simulation starts; every error names the file, the entry and the field.

A *case* is one design × speed × fidelity; :func:`case_config` builds its effective
configuration, and :func:`apply_overrides` applies ``--set KEY=VALUE`` overrides to it.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
from pathlib import Path

import jsonschema
import yaml

from .absorbers import ABSORBER_TYPES

REPO_ROOT = Path(__file__).resolve().parents[2]
SCHEMA_DIR = REPO_ROOT / "workflow" / "schemas"
DEFAULT_CONFIG = REPO_ROOT / "config" / "config.yaml"


class ConfigError(ValueError):
    """A configuration problem, with a message naming the file, the entry and the field."""


def read_yaml(path: Path) -> object:
    """Parse a YAML file; a missing file or a syntax error raises :class:`ConfigError`."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: configuration file not found")
    try:
        with path.open() as handle:
            return yaml.safe_load(handle)
    except yaml.YAMLError as error:
        raise ConfigError(f"{path}: YAML syntax error: {error}") from None


def _schema(name: str) -> dict:
    return read_yaml(SCHEMA_DIR / f"{name}.schema.yaml")


def _field_path(parts) -> str:
    return ".".join(str(p) for p in parts) or "(top level)"


def validate_against_schema(document: object, schema_name: str, source: str) -> None:
    """Validate ``document`` with ``workflow/schemas/<schema_name>.schema.yaml``.

    Raises :class:`ConfigError` listing every violation as ``source: field: message``.
    """
    validator = jsonschema.Draft202012Validator(_schema(schema_name))
    errors = sorted(validator.iter_errors(document), key=lambda e: list(map(str, e.absolute_path)))
    if errors:
        lines = [f"{source}: {_field_path(e.absolute_path)}: {e.message}" for e in errors]
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(lines))


def validate_design(name: str, design: object, source: str) -> None:
    """Check one design entry against its absorber type's parameter table."""
    where = f"{source}: design {name!r}"
    if not isinstance(design, dict):
        raise ConfigError(f"{where}: must be a mapping with a 'type' and its parameters")
    kind = design.get("type")
    if kind not in ABSORBER_TYPES:
        raise ConfigError(f"{where}: field 'type': {kind!r} is not an absorber type; "
                          f"allowed: {', '.join(sorted(ABSORBER_TYPES))}")
    parameters = ABSORBER_TYPES[kind].PARAMETERS
    allowed = set(parameters) | {"type", "title", "description"}
    for key in design:
        if key not in allowed:
            raise ConfigError(f"{where}: field {key!r} is not a parameter of type {kind!r}; "
                              f"allowed: {', '.join(sorted(allowed))}")
    for key, spec in parameters.items():
        if key not in design:
            if spec.required:
                raise ConfigError(f"{where}: required field {key!r} ({spec.unit}: {spec.description}) is missing")
            continue
        value = design[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ConfigError(f"{where}: field {key!r}: {value!r} is not a finite number ({spec.unit})")
        if spec.minimum is not None:
            bad = value <= spec.minimum if spec.exclusive_minimum else value < spec.minimum
            if bad:
                relation = ">" if spec.exclusive_minimum else ">="
                raise ConfigError(f"{where}: field {key!r}: {value!r} must be {relation} {spec.minimum} ({spec.unit})")
    checker = getattr(ABSORBER_TYPES[kind], "check_geometry", None)
    if checker is not None:
        problem = checker(design)
        if problem:
            raise ConfigError(f"{where}: {problem}")


def _resolve(path_text: str, root: Path) -> Path:
    path = Path(path_text)
    return path if path.is_absolute() else root / path


def load_config(path: Path | str = DEFAULT_CONFIG, overrides: dict | None = None) -> dict:
    """Load and validate the workflow configuration and the files it names.

    Returns a dict with the workflow keys plus ``model``, ``fidelity_table`` and
    ``design_table`` (parsed data files) and ``sources`` (their paths). ``overrides`` are
    top-level workflow keys (as Snakemake's ``--config`` gives them) applied first.
    Relative file names are resolved against the repository root.
    """
    path = Path(path)
    config = read_yaml(path)
    if not isinstance(config, dict):
        raise ConfigError(f"{path}: must be a mapping of workflow settings")
    config = {**config, **(overrides or {})}
    validate_against_schema(config, "config", str(path))
    root = REPO_ROOT
    sources = {key: _resolve(config[f"{key}_file"], root) for key in ("model", "fidelities", "designs")}
    model = read_yaml(sources["model"])
    validate_against_schema(model, "model", str(sources["model"]))
    _check_model_points(model, str(sources["model"]))
    fidelities = read_yaml(sources["fidelities"])
    validate_against_schema(fidelities, "fidelities", str(sources["fidelities"]))
    designs = read_yaml(sources["designs"])
    if not isinstance(designs, dict) or not designs:
        raise ConfigError(f"{sources['designs']}: must be a non-empty mapping of design entries")
    for name, design in designs.items():
        validate_design(name, design, str(sources["designs"]))
    for name, fidelity in fidelities.items():
        _check_fidelity(name, fidelity, model, str(sources["fidelities"]))
    for name in config["designs"]:
        if name not in designs:
            raise ConfigError(f"{path}: designs: {name!r} is not defined in {sources['designs']}; "
                              f"allowed: {', '.join(sorted(designs))}")
    for name in config["fidelities"]:
        if name not in fidelities:
            raise ConfigError(f"{path}: fidelities: {name!r} is not defined in {sources['fidelities']}; "
                              f"allowed: {', '.join(sorted(fidelities))}")
    return {**config, "model": model, "fidelity_table": fidelities, "design_table": designs,
            "sources": {k: str(v) for k, v in sources.items()}}


def _model_point_lists(model: dict):
    """(field path, point list) of every list of mass points in a model config."""
    for scheme in ("code", "table2"):
        for i, entry in enumerate(model["crank_web_masses"][scheme]):
            yield f"crank_web_masses.{scheme}.{i}.points", entry["points"]
    yield "piston_mass_addition.points", model["piston_mass_addition"]["points"]
    for i, entry in enumerate(model["crank_web_inertia"]):
        yield f"crank_web_inertia.{i}.points", entry["points"]
    yield "bearings.points", model["bearings"]["points"]
    for i, entry in enumerate(model.get("static_loads", [])):
        yield f"static_loads.{i}.point", [entry["point"]]
    for scheme, entries in model["excitation"]["firing"].items():
        for i, entry in enumerate(entries):
            yield f"excitation.firing.{scheme}.{i}.point", [entry["point"]]


def load_workflow_config(snakemake_config: dict) -> dict:
    """The configuration as the Snakemake workflow sees it: the repository's
    ``config/config.yaml`` with Snakemake's ``config`` (``--configfile``, ``--config``)
    applied on top, then validated like :func:`load_config`."""
    return load_config(DEFAULT_CONFIG, overrides=snakemake_config)


def _check_model_points(model: dict, source: str) -> None:
    """Every mass point named in the model must exist (1 … shaft.n_points)."""
    n = model["shaft"]["n_points"]
    for field, points in _model_point_lists(model):
        for point in points:
            if point > n:
                raise ConfigError(f"{source}: {field}: point {point} does not exist; allowed: 1 to {n} "
                                  f"(shaft.n_points)")


def _check_fidelity(name: str, fidelity: dict, model: dict, source: str) -> None:
    """Cross-field checks that a schema cannot express."""
    solver = fidelity["solver"]
    where = f"{source}: {name}.solver"
    if solver["sample_offset"] >= solver["sample_every"]:
        raise ConfigError(f"{where}: sample_offset ({solver['sample_offset']}) must be smaller than "
                          f"sample_every ({solver['sample_every']})")
    scheme = fidelity["switches"]["firing"]
    if scheme not in model["excitation"]["firing"]:
        raise ConfigError(f"{source}: {name}.switches.firing: {scheme!r}; allowed: "
                          f"{', '.join(sorted(model['excitation']['firing']))}")


def case_config(config: dict, design: str, rpm: float, fidelity: str) -> dict:
    """The effective configuration of one case (design × speed × fidelity).

    Keys: ``design`` (name), ``rpm`` [rev/min], ``fidelity`` (name), ``absorber`` (the
    design entry), ``switches``, ``solver``, ``model``.
    """
    if design not in config["design_table"]:
        raise ConfigError(f"design {design!r} is not defined; allowed: {', '.join(sorted(config['design_table']))}")
    if fidelity not in config["fidelity_table"]:
        raise ConfigError(f"fidelity {fidelity!r} is not defined; allowed: "
                          f"{', '.join(sorted(config['fidelity_table']))}")
    if isinstance(rpm, bool) or not isinstance(rpm, (int, float)) or not rpm > 0 or not math.isfinite(rpm):
        raise ConfigError(f"rpm: {rpm!r} must be a positive number of rev/min")
    entry = config["fidelity_table"][fidelity]
    return {
        "design": design,
        "rpm": rpm,
        "fidelity": fidelity,
        "absorber": copy.deepcopy(config["design_table"][design]),
        "switches": copy.deepcopy(entry["switches"]),
        "solver": copy.deepcopy(entry["solver"]),
        "model": copy.deepcopy(config["model"]),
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


def apply_overrides(case: dict, assignments: list[str] | None, config: dict | None = None) -> dict:
    """Apply ``KEY=VALUE`` overrides to a case configuration and re-validate it.

    ``KEY`` is a short name (a design parameter, a solver setting or a switch, e.g.
    ``bdamp``, ``t_skip``, ``float32``) or a dotted path into the case
    (``model.bearings.stiffness``). ``VALUE`` is parsed as YAML (numbers, booleans,
    strings; ``2e6`` is a number). An unknown key raises :class:`ConfigError` listing the allowed short names.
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
            if not isinstance(target, dict) or part not in target:
                raise ConfigError(f"--set {key}: {'.'.join(path[:i + 1])} does not exist in the case configuration")
            target = target[part]
        if not isinstance(target, dict) or path[-1] not in target:
            allowed = ", ".join(sorted(target)) if isinstance(target, dict) else ""
            raise ConfigError(f"--set {key}: unknown key {path[-1]!r}; allowed here: {allowed}")
        target[path[-1]] = value
    validate_case(case)
    return case


def validate_case(case: dict) -> None:
    """Validate an effective case configuration (after overrides)."""
    rpm = case["rpm"]
    if isinstance(rpm, bool) or not isinstance(rpm, (int, float)) or not rpm > 0 or not math.isfinite(rpm):
        raise ConfigError(f"case: field 'rpm': {rpm!r} must be a positive number of rev/min")
    validate_against_schema(case["model"], "model", "case model")
    _check_model_points(case["model"], "case model")
    validate_against_schema({case["fidelity"]: {"switches": case["switches"], "solver": case["solver"]}},
                            "fidelities", "case")
    _check_fidelity(case["fidelity"], {"switches": case["switches"], "solver": case["solver"]},
                    case["model"], "case")
    validate_design(case["design"], case["absorber"], "case")


def config_hash(case: dict) -> str:
    """SHA-256 of the canonical JSON of an effective case configuration."""
    text = json.dumps(case, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()
