"""The loaded configuration as one frozen, typed object: :class:`Config`.

:func:`thesis_repro.config.loader.load_config` returns it. The workflow settings a user
writes (``config/config.yaml``, ``--configfile``, ``--config``, merged and validated) stay
one mapping, :attr:`Config.settings`, read through typed properties (:attr:`Config.designs`,
:attr:`Config.speeds_rpm` …); what the loader derives from the data files they name (the
model, the fidelity and design tables, their sources) are attributes of their own, never keys
of the user's mapping. A changed configuration is a new object (:meth:`Config.replace`,
:meth:`Config.with_design_entries`, :meth:`Config.with_model`). Plain JSON only where a file
is written or hashed: :meth:`Config.to_dict`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from thesis_repro.errors import ConfigError


@dataclass(frozen=True)
class Sources:
    """The data files a configuration was read from: the ``model`` and ``fidelities`` files
    and every ``designs`` file (the shipped one first, then a user's), as paths in text."""

    model: str
    fidelities: str
    designs: tuple[str, ...]

    def to_dict(self) -> dict:
        """The sources as plain JSON (``designs`` a list), as run records and hashes store them."""
        return {"model": self.model, "fidelities": self.fidelities, "designs": list(self.designs)}


@dataclass(frozen=True)
class Config:
    """A loaded, validated configuration (:func:`thesis_repro.config.loader.load_config`).

    ``settings`` is the workflow settings mapping (shipped defaults, the user's file and
    ``--config`` merged and validated against ``config.schema.yaml``); ``model`` the model file
    (units: inch, lbf, s); ``fidelity_table`` and ``design_table`` every fidelity and design
    entry of the data files, by name; ``sources`` the files they came from. Do not modify the
    mappings: derive a new configuration with :meth:`replace`, :meth:`with_design_entries` or
    :meth:`with_model`.
    """

    settings: dict
    model: dict
    fidelity_table: dict
    design_table: dict
    sources: Sources

    @property
    def designs(self) -> tuple[str, ...]:
        """The designs the workflow runs (names of :attr:`design_table`), in the configured order."""
        return tuple(self.settings["designs"])

    @property
    def speeds_rpm(self) -> tuple[float, ...]:
        """The engine speeds the workflow runs [rev/min], as written (3000 and 3000.0 hash apart)."""
        return tuple(self.settings["speeds_rpm"])

    @property
    def fidelities(self) -> tuple[str, ...]:
        """The fidelities the workflow runs (names of :attr:`fidelity_table`)."""
        return tuple(self.settings["fidelities"])

    @property
    def results_dir(self) -> str:
        """The results directory as written (``results_dir``, default ``results``), relative to the
        working directory."""
        return str(self.settings.get("results_dir", "results"))

    @property
    def report_file(self) -> str | None:
        """The report's HTML file as configured (``report_file``), or None for the default."""
        return self.settings.get("report_file")

    @property
    def report_settings(self) -> str | None:
        """The studies' settings file as configured (``report_settings``), or None for the shipped one."""
        return self.settings.get("report_settings")

    @property
    def forensics_spaces(self) -> str | None:
        """The directory of forensic search spaces as configured (``forensics_spaces``), or None."""
        return self.settings.get("forensics_spaces")

    @property
    def max_cases_per_job(self) -> int | None:
        """Cases per simulation job as configured (``max_cases_per_job``), or None for the default."""
        return self.settings.get("max_cases_per_job")

    @property
    def design_grid(self) -> dict | None:
        """The parameter study's section (``design_grid``), or None."""
        return self.settings.get("design_grid")

    @property
    def robustness(self) -> dict | None:
        """The robustness study's section (``robustness``), or None."""
        return self.settings.get("robustness")

    def design(self, name: str) -> dict:
        """The design entry ``name`` (``type`` and its parameters, in inch, lbf, s); raises
        :class:`ConfigError` naming the field ``design`` and the allowed designs if it is not
        defined. The one place this error is written."""
        if name not in self.design_table:
            raise ConfigError(f"design: {name!r} is not defined; allowed: {', '.join(sorted(self.design_table))}")
        return self.design_table[name]

    def fidelity(self, name: str) -> dict:
        """The fidelity entry ``name`` (``switches`` and ``solver``); raises :class:`ConfigError`
        naming the allowed fidelities if it is not defined."""
        if name not in self.fidelity_table:
            raise ConfigError(f"fidelity {name!r} is not defined; allowed: {', '.join(sorted(self.fidelity_table))}")
        return self.fidelity_table[name]

    def design_title(self, name: str) -> str:
        """The title of design ``name`` (its name when it has none or is not defined)."""
        return self.design_table.get(name, {}).get("title", name)

    def replace(self, **settings) -> Config:
        """This configuration with the workflow settings ``settings`` (e.g. ``speeds_rpm``) replaced."""
        return dataclasses.replace(self, settings={**self.settings, **settings})

    def with_design_entries(self, entries: dict, select: bool = False) -> Config:
        """This configuration with the design ``entries`` (name → entry) added to (or replacing
        entries of) its design table; ``select`` also appends the new names to :attr:`designs`."""
        config = dataclasses.replace(self, design_table={**self.design_table, **entries})
        if select:
            config = config.replace(designs=[*self.designs, *(n for n in entries if n not in self.designs)])
        return config

    def with_model(self, model: dict) -> Config:
        """This configuration with another model (same structure as the model file)."""
        return dataclasses.replace(self, model=model)

    def to_dict(self) -> dict:
        """Plain JSON of the whole configuration, as run records, the tracking store and hashes
        write it: the workflow settings with ``model``, ``fidelity_table``, ``design_table``
        and ``sources`` added."""
        return {**self.settings, "model": self.model, "fidelity_table": self.fidelity_table,
                "design_table": self.design_table, "sources": self.sources.to_dict()}
