"""Loading and validation of the declared search spaces (``config/forensics/{block}.yaml``), before
anything runs: their structure against ``src/thesis_repro/config/schemas/forensics.schema.yaml``,
then against the workflow configuration and the runs file; every error names the file, the entry
and the field."""

from __future__ import annotations

import itertools
from dataclasses import replace
from pathlib import Path

from thesis_repro.config.case import case_config, override_keys
from thesis_repro.config.configuration import Config
from thesis_repro.config.loader import read_document
from thesis_repro.errors import ConfigError
from thesis_repro.studies.forensics.space import CASES_PER_JOB, FORENSICS_DIR, WINDOW_KEYS, Candidate, SearchSpace


def _windows(value: list) -> list[tuple]:
    return [tuple(window.items()) for window in value]


def _entry_candidates(entry: dict, where: str, design: str, default_windows: list, allowed: set) -> list[Candidate]:
    axes: list[list[tuple]] = []
    for key, values in (entry.get("set") or {}).items():
        _check_key(key, f"{where}.set", allowed)
        axes.append([((key, v),) for v in values])
    for index, axis in enumerate(entry.get("together") or []):
        for alternative in axis:
            for key in alternative:
                _check_key(key, f"{where}.together.{index}", allowed)
        axes.append([tuple(a.items()) for a in axis])
    windows = _windows(entry["windows"]) if "windows" in entry else default_windows
    candidates = []
    for combination in itertools.product(*axes):
        chosen = tuple(item for part in combination for item in part)
        keys = [k for k, _ in chosen]
        if len(set(keys)) != len(keys):
            raise ConfigError(f"{where}: a key is set twice in one candidate ({', '.join(keys)})")
        for window in windows:
            candidates.append(Candidate(design, chosen, window, entry["name"].strip()))
    return candidates


def _check_key(key, where: str, allowed: set) -> None:
    if key in WINDOW_KEYS:
        raise ConfigError(f"{where}: {key!r} changes only the output window; declare it under 'windows'")
    if key not in allowed:
        raise ConfigError(f"{where}: {key!r} is not an override of the design; allowed: {', '.join(sorted(allowed))}")


def load_space(path: Path | str, config: Config, fidelity: str, published_speeds: dict | None = None) -> SearchSpace:
    """Read and validate one search space file against the workflow ``config``.

    Every error names the file and the field: unknown fields, an unknown block (not a run of the
    runs file) or design, a speed the workflow does not run, an override key that is not a
    parameter, solver setting or switch of the design, a duplicate candidate.
    """
    source = str(path)
    document = read_document(path, "forensics")
    block = document["block"]
    if published_speeds is not None and block not in published_speeds:
        raise ConfigError(f"{source}: block: {block!r} is not a run of the runs file; allowed: "
                          f"{', '.join(sorted(published_speeds))}")
    design = document["design"]
    if design not in config.design_table:
        raise ConfigError(f"{source}: design: {design!r} is not defined in {list(config.sources.designs)}; "
                          f"allowed: {', '.join(sorted(config.design_table))}")
    speeds = document["speeds_rpm"]
    resolved = []
    for rpm in speeds:
        speed = next((r for r in config.speeds_rpm if r == rpm), None)
        if speed is None:
            raise ConfigError(f"{source}: speeds_rpm: {rpm!r} is not among the workflow's speeds_rpm "
                              f"({', '.join(map(str, config.speeds_rpm))})")
        resolved.append(speed)
    per_job = int(document.get("cases_per_job", CASES_PER_JOB))
    entries = document["candidates"]
    allowed = set(override_keys(case_config(config, design, resolved[0], fidelity))) - {"rpm", *WINDOW_KEYS}
    windows = _windows(document["windows"])
    base = case_config(config, design, resolved[0], fidelity)
    paths = override_keys(base)

    def configured(key):
        value = base.to_dict()
        for part in paths[key]:
            value = value[part]
        return value

    candidates: list[Candidate] = []
    seen: dict[str, str] = {}
    for index, entry in enumerate(entries):
        where = f"{source}: candidates.{index}"
        for candidate in _entry_candidates(entry, where, design, windows, allowed):
            candidate = replace(candidate, changes=tuple((k, v) for k, v in candidate.settings if configured(k) != v))
            if candidate.id in seen:
                raise ConfigError(f"{where}: candidate {candidate.label!r} is declared twice "
                                  f"(also in {seen[candidate.id]})")
            seen[candidate.id] = where
            candidates.append(candidate)
    return SearchSpace(source, block, tuple(resolved), design, str(document.get("description", "")).strip(),
                       tuple(candidates), per_job)


def spaces_directory(config: Config) -> Path:
    """The directory of the search spaces: the workflow's ``forensics_spaces`` or :data:`FORENSICS_DIR`."""
    return Path(config.forensics_spaces or FORENSICS_DIR)


def load_spaces(config: Config, directory: Path | str | None = None,
                runs: list[str] | None = None) -> list[SearchSpace]:
    """Every search space of ``directory`` (``*.yaml``, by file name; default
    :func:`spaces_directory`), validated.

    ``runs`` are the run names of the runs file (checked if given). Two spaces of one block are
    refused.
    """
    directory = Path(directory) if directory is not None else spaces_directory(config)
    if not directory.is_dir():
        raise ConfigError(f"{directory}: no such directory of forensic search spaces")
    fidelity = "thesis" if "thesis" in config.fidelities else config.fidelities[0]
    known = dict.fromkeys(runs) if runs is not None else None
    spaces: list[SearchSpace] = []
    for path in sorted(directory.glob("*.yaml")):
        space = load_space(path, config, fidelity, known)
        if any(s.block == space.block for s in spaces):
            raise ConfigError(f"{path}: block {space.block!r} already has a search space")
        spaces.append(space)
    return spaces
