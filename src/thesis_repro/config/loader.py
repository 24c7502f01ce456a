"""Loading and validating the configuration, before any simulation starts.

The package ships a complete default configuration (``thesis_repro/defaults/``, which a
checkout also shows as ``config/``): the workflow settings ``config.yaml``, the model
``model.yaml``, the fidelities ``fidelities.yaml``, the designs ``designs.yaml``, the
studies' settings ``report.yaml`` and the published tables ``published/``. A user's
configuration file is merged over the defaults exactly as ``snakemake --configfile`` does
(:func:`load_config`, :func:`load_workflow_config`: one loader for both). The data files a
user names (``model_file``, ``fidelities_file``, ``designs_file``) are relative to the
working directory; a user's ``designs_file`` adds designs to the built-in ones.

Each file is validated against its JSON schema (``thesis_repro/config/schemas/``, the
designs against the parameter tables of the absorber types); every error names the file,
the entry and the field.
"""

from __future__ import annotations

import copy
import functools
import importlib.resources
import math
from pathlib import Path

import jsonschema
import yaml

from thesis_repro.config.configuration import Config, Sources
from thesis_repro.config.design_grid import design_grid, grid_designs
from thesis_repro.errors import ConfigError
from thesis_repro.model.absorbers.registry import absorber_types

#: The shipped default configuration (package data).
DEFAULTS_DIR = Path(str(importlib.resources.files("thesis_repro") / "defaults"))
SCHEMA_DIR = Path(str(importlib.resources.files("thesis_repro") / "config" / "schemas"))
DEFAULT_CONFIG = DEFAULTS_DIR / "config.yaml"
#: The default data files, by the key that names another file in a user's configuration.
DEFAULT_DATA_FILES = {"model": DEFAULTS_DIR / "model.yaml", "fidelities": DEFAULTS_DIR / "fidelities.yaml",
                      "designs": DEFAULTS_DIR / "designs.yaml"}


def read_yaml(path: Path) -> object:
    """Parse a YAML file; a missing file or a syntax error raises :class:`ConfigError`.

    The package's own files (defaults and schemas, which do not change while it runs) are
    parsed once per process (:func:`_shipped_yaml`); the caller gets its own copy.
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: configuration file not found")
    if path.parent in (DEFAULTS_DIR, SCHEMA_DIR, DEFAULTS_DIR / "published"):
        return copy.deepcopy(_shipped_yaml(path))
    return _parse_yaml(path)


def _parse_yaml(path: Path) -> object:
    try:
        with path.open() as handle:
            return yaml.safe_load(handle)
    except yaml.YAMLError as error:
        raise ConfigError(f"{path}: YAML syntax error: {error}") from None


@functools.cache
def _shipped_yaml(path: Path) -> object:
    """A file of the package, parsed once (do not modify the result: :func:`read_yaml` copies it)."""
    return _parse_yaml(path)


def absorber_switches() -> dict:
    """Every absorber type's own switches, ``name -> Switch`` (names are unique across types)."""
    switches: dict = {}
    for kind, module in sorted(absorber_types().items()):
        for name, switch in module.SWITCHES.items():
            if name in switches:
                raise ConfigError(f"absorber type {kind!r}: switch {name!r} is already declared by another type")
            switches[name] = switch
    return switches


def fidelity_schema() -> dict:
    """The fidelities schema with the absorber types' switches added to its switch section."""
    schema = read_yaml(SCHEMA_DIR / "fidelities.schema.yaml")
    section = schema["additionalProperties"]["properties"]["switches"]
    for name, switch in absorber_switches().items():
        section["properties"][name] = switch.schema()
        section["required"].append(name)
    return schema


def _schema(name: str) -> dict:
    return fidelity_schema() if name == "fidelities" else read_yaml(SCHEMA_DIR / f"{name}.schema.yaml")


@functools.cache
def _validator(name: str, types: tuple) -> jsonschema.Draft202012Validator:
    """The validator of schema ``name``, built once per process and set of absorber ``types``
    (name, module identity: their switches enter the fidelities schema), as every case is validated."""
    return jsonschema.Draft202012Validator(_schema(name))


def with_absorber_switch_defaults(fidelities: object) -> object:
    """The fidelities with each absorber switch they do not set taken from its type's value for
    that fidelity (``thesis`` or ``corrected``; another fidelity must set every switch)."""
    if not isinstance(fidelities, dict):
        return fidelities
    filled = {}
    for name, fidelity in fidelities.items():
        if isinstance(fidelity, dict) and isinstance(fidelity.get("switches"), dict):
            defaults = {key: switch.default(name) for key, switch in absorber_switches().items()
                        if key not in fidelity["switches"] and switch.default(name) is not None}
            fidelity = {**fidelity, "switches": {**fidelity["switches"], **defaults}}
        filled[name] = fidelity
    return filled


def _field_path(parts) -> str:
    return ".".join(str(p) for p in parts) or "(top level)"


def validate_against_schema(document: object, schema_name: str, source: str,
                            key_sources: dict[str, str] | None = None) -> None:
    """Validate ``document`` with ``thesis_repro/config/schemas/<schema_name>.schema.yaml``.

    Raises :class:`ConfigError` listing every violation as ``source: field: message`` (one
    violation on one line, several one per line); a top-level key of ``key_sources`` is named
    by its own source (e.g. ``snakemake --config``). The message names the allowed fields of a
    mapping with an unknown one, and adds the ``description`` of the value's schema where it
    has one (what the field must be).
    """
    validator = _validator(schema_name, tuple((name, id(module)) for name, module in absorber_types().items()))
    errors = sorted(validator.iter_errors(document), key=lambda e: list(map(str, _error_path(e))))
    if errors:
        key_sources = key_sources or {}
        lines = [f"{key_sources.get(next(iter(e.absolute_path), None), source)}: "
                 f"{_field_path(_error_path(e))}: {_error_message(e)}" for e in errors]
        raise ConfigError("invalid configuration: " + lines[0] if len(lines) == 1 else
                          "invalid configuration:\n  " + "\n  ".join(lines))


def read_document(path: Path | str, schema_name: str, document: object = None) -> object:
    """The configuration file ``path`` (or the in-memory ``document`` named by it), validated by
    :func:`validate_against_schema` against its schema ``schema_name`` (how the runs file, the
    report settings and the forensic search spaces are read); what a schema cannot express, the
    cross references, the reader checks afterwards."""
    document = read_yaml(Path(path)) if document is None else document
    validate_against_schema(document, schema_name, str(path))
    return document


def _error_path(error: jsonschema.ValidationError) -> list:
    """The field of ``error``; a key that is not a valid name (``propertyNames``) is its own field."""
    path = list(error.absolute_path)
    return [*path, error.instance] if "propertyNames" in error.absolute_schema_path else path


def _error_message(error: jsonschema.ValidationError) -> str:
    """jsonschema's message of ``error``, with the allowed fields of a mapping that has an unknown
    one, or the ``description`` of the value's schema."""
    if error.validator == "additionalProperties" and error.validator_value is False:
        return f"{error.message}; allowed: {', '.join(sorted(map(str, error.schema.get('properties', {}))))}"
    description = error.schema.get("description") if error.validator != "required" else None
    return f"{error.message} ({description})" if isinstance(description, str) else error.message


def _typed(text: str, schema: dict) -> object:
    """``text`` read as YAML when that gives the number, integer or boolean ``schema`` asks for."""
    wanted = schema.get("type")
    if wanted not in ("number", "integer", "boolean"):
        return text
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        return text
    if wanted == "boolean":
        return value if isinstance(value, bool) else text
    if isinstance(value, str):  # YAML 1.1 reads 2e6 as a string
        try:
            value = float(value)
        except ValueError:
            return text
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return text
    return value if wanted == "number" or isinstance(value, int) else text


def coerce_to_schema(document: object, schema: dict) -> object:
    """A copy of ``document`` whose text values are read as the numbers, integers or booleans
    the JSON ``schema`` asks for (``snakemake --config`` passes every value of a list as text:
    ``speeds_rpm=[4000]`` arrives as ``['4000']``). Other values are left for the validation."""
    if isinstance(document, str):
        return _typed(document, schema)
    if isinstance(document, dict):
        properties = schema.get("properties", {})
        return {key: coerce_to_schema(value, properties.get(key, {})) for key, value in document.items()}
    if isinstance(document, list):
        return [coerce_to_schema(value, schema.get("items", {})) for value in document]
    return document


def validate_design(name: str, design: object, source: str) -> None:
    """Check one design entry against its absorber type's parameter table."""
    where = f"{source}: design {name!r}"
    if not isinstance(design, dict):
        raise ConfigError(f"{where}: must be a mapping with a 'type' and its parameters")
    kind = design.get("type")
    types = absorber_types()
    if not isinstance(kind, str) or kind not in types:
        raise ConfigError(f"{where}: field 'type': {kind!r} is not an absorber type; "
                          f"allowed: {', '.join(sorted(types))}")
    parameters = types[kind].PARAMETERS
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
    checker = getattr(types[kind], "check_geometry", None)
    if checker is not None:
        problem = checker(design)
        if problem:
            raise ConfigError(f"{where}: {problem}")


def merge_config(base: dict, update: dict) -> dict:
    """``update`` merged into a copy of ``base``, nested mappings key by key (as Snakemake
    merges ``--configfile`` and ``--config`` into its ``config``)."""
    merged = dict(base)
    for key, value in update.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = merge_config(merged[key], value)
        else:
            merged[key] = value
    return merged


def _data_files(config: dict, key: str) -> list[Path]:
    """The files of one data key: the shipped default, replaced (model, fidelities) or
    extended (designs) by the ``{key}_file`` a user names, relative to the working directory."""
    named = config.get(f"{key}_file")
    if named is None:
        return [DEFAULT_DATA_FILES[key]]
    user = [Path(p) for p in ([named] if isinstance(named, str) else named)]
    return [DEFAULT_DATA_FILES[key], *user] if key == "designs" else user


def _read_designs(files: list[Path]) -> dict:
    """The designs of every designs file, later files adding to (or overriding) earlier ones."""
    designs: dict = {}
    for path in files:
        entries = read_yaml(path)
        if not isinstance(entries, dict) or not entries:
            raise ConfigError(f"{path}: must be a non-empty mapping of design entries")
        for name, design in entries.items():
            validate_design(name, design, str(path))
        designs.update(entries)
    return designs


def load_config(path: Path | str | None = None, overrides: dict | None = None,
                command_line: dict | None = None) -> dict:
    """Load and validate the workflow configuration and the data files it names.

    The shipped defaults (:data:`DEFAULT_CONFIG`), then the user's file ``path`` (if any),
    then ``overrides`` (top-level workflow keys, as Snakemake's ``config`` gives them) are
    merged with :func:`merge_config`. Returns a :class:`~thesis_repro.config.configuration.Config`:
    the workflow settings, and apart from them the ``model``, ``fidelity_table`` and
    ``design_table`` (the parsed data files) and their ``sources`` (``designs``: every designs
    file). ``command_line`` are the values given as
    ``snakemake --config KEY=VALUE`` (already part of ``overrides``): an error in one of them
    names ``snakemake --config`` as its source. Text values are typed as the schema says
    (:func:`coerce_to_schema`).
    """
    config = read_yaml(DEFAULT_CONFIG)
    source = f"{DEFAULT_CONFIG}"
    if path is not None:
        user = read_yaml(Path(path))
        if not isinstance(user, dict):
            raise ConfigError(f"{path}: must be a mapping of workflow settings")
        config = merge_config(config, user)
        source = str(path)
    if overrides:
        config = merge_config(config, overrides)
        source = "the workflow configuration (config/config.yaml, --configfile, --config)" if path is None else source
    config = coerce_to_schema(config, _schema("config"))
    key_sources = {key: f"snakemake --config {key}={value!r}" for key, value in (command_line or {}).items()}
    validate_against_schema(config, "config", source, key_sources)
    sources = {key: _data_files(config, key) for key in ("model", "fidelities", "designs")}
    for key, files in sources.items():
        for named in files:
            if not named.is_file():
                raise ConfigError(f"{key_sources.get(f'{key}_file', source)}: {key}_file: {named}: "
                                  f"configuration file not found")
    model_file, fidelities_file = sources["model"][-1], sources["fidelities"][-1]
    model = read_yaml(model_file)
    validate_against_schema(model, "model", str(model_file))
    check_model_points(model, str(model_file))
    fidelities = with_absorber_switch_defaults(read_yaml(fidelities_file))
    validate_against_schema(fidelities, "fidelities", str(fidelities_file))
    designs = _read_designs(sources["designs"])
    if "design_grid" in config:
        grid = grid_designs(config["design_grid"], designs, source)
        for name, entry in grid.items():
            validate_design(name, entry, f"{source}: design_grid")
        designs = {**designs, **grid}
        config = {**config, "designs": [*config["designs"], *(n for n in grid if n not in config["designs"])]}
    for name, fidelity in fidelities.items():
        check_fidelity(name, fidelity, model, str(fidelities_file))
    for name in config["designs"]:
        if name not in designs:
            raise ConfigError(f"{source}: designs: {name!r} is not defined in "
                              f"{', '.join(map(str, sources['designs']))}; allowed: {', '.join(sorted(designs))}")
    for name in config["fidelities"]:
        if name not in fidelities:
            raise ConfigError(f"{source}: fidelities: {name!r} is not defined in {fidelities_file}; "
                              f"allowed: {', '.join(sorted(fidelities))}")
    if "robustness" in config:  # its cross-field checks: thesis_repro.config.robustness.robustness_study
        validate_against_schema(config["robustness"], "robustness", f"{source}: robustness")
    loaded = Config(config, model, fidelities, designs,
                    Sources(str(model_file), str(fidelities_file), tuple(str(p) for p in sources["designs"])))
    try:
        design_grid(loaded)  # the study's baseline and speed ranges, before any job
    except ConfigError as error:
        raise ConfigError(f"{source}: {error}") from None
    return loaded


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


def load_workflow_config(snakemake_config: dict, command_line: dict | None = None) -> Config:
    """The configuration as the Snakemake workflow sees it: the shipped defaults with
    Snakemake's ``config`` (``config/config.yaml``, ``--configfile``, ``--config``) merged
    on top, then validated like :func:`load_config`; ``command_line`` are the ``--config``
    values (``workflow.config_settings.config``), named as the source of their errors."""
    return load_config(None, overrides=snakemake_config, command_line=command_line)


#: The kernel's step and sample counters are int64: no integer setting may exceed this.
INT64_MAX = 2**63 - 1


def check_finite(document: object, source: str, path: tuple = ()) -> None:
    """Every number in ``document`` (nested mappings and lists) must be finite, and every
    integer fit the kernel's int64 counters; raises :class:`ConfigError` naming the field
    (JSON schemas accept NaN and infinity as numbers)."""
    if isinstance(document, dict):
        for key, value in document.items():
            check_finite(value, source, (*path, key))
    elif isinstance(document, list):
        for index, value in enumerate(document):
            check_finite(value, source, (*path, index))
    elif isinstance(document, float) and not math.isfinite(document):
        raise ConfigError(f"{source}: {_field_path(path)}: {document!r} is not a finite number")
    elif isinstance(document, int) and not isinstance(document, bool) and abs(document) > INT64_MAX:
        raise ConfigError(f"{source}: {_field_path(path)}: {document!r} is too large; allowed: at most {INT64_MAX}")


def check_model_points(model: dict, source: str) -> None:
    """Every number of the model must be finite and every mass point named in it exist (1 … shaft.n_points)."""
    check_finite(model, source)
    n = model["shaft"]["n_points"]
    for field, points in _model_point_lists(model):
        for point in points:
            if point > n:
                raise ConfigError(f"{source}: {field}: point {point} does not exist; allowed: 1 to {n} "
                                  f"(shaft.n_points)")


def check_fidelity(name: str, fidelity: dict, model: dict, source: str) -> None:
    """The cross-field checks of fidelity ``name`` that its schema cannot express: finite solver
    settings, ``sample_offset`` below ``sample_every`` (steps), a firing scheme the ``model`` defines."""
    solver = fidelity["solver"]
    where = f"{source}: {name}.solver"
    check_finite(solver, source, (name, "solver"))
    if solver["sample_offset"] >= solver["sample_every"]:
        raise ConfigError(f"{where}: sample_offset ({solver['sample_offset']}) must be smaller than "
                          f"sample_every ({solver['sample_every']})")
    scheme = fidelity["switches"]["firing"]
    if scheme not in model["excitation"]["firing"]:
        raise ConfigError(f"{source}: {name}.switches.firing: {scheme!r}; allowed: "
                          f"{', '.join(sorted(model['excitation']['firing']))}")
