"""What the report's sections read: one typed context, built once per report.

Every section of ``reports/index.html`` is a module of this package with one function,
``section(context: ReportContext) -> Section`` (:data:`thesis_repro.report.build.SECTIONS` lists
them in the page's order). A section reads the results through the context only; it computes
nothing (the numbers come from :mod:`thesis_repro.reproduction` and :mod:`thesis_repro.studies`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from thesis_repro.config.configuration import Config
from thesis_repro.errors import ConfigError
from thesis_repro.reproduction.diff.compute import Diff
from thesis_repro.reproduction.diff.files import read_diff
from thesis_repro.reproduction.results import ResultSet
from thesis_repro.reproduction.run_plan.resolution import build_plan
from thesis_repro.storage.layout import Layout, record_path
from thesis_repro.storage.run_records import read_run_record
from thesis_repro.studies.settings import ReportSettings, load_report_settings


@dataclass(frozen=True)
class ReportContext:
    """The inputs of the report's sections.

    ``config`` is the loaded workflow configuration, ``settings`` the report's settings
    (``config/report.yaml``), ``diff`` the diff as the diff rule wrote it (``diff.json``),
    ``results`` the one lookup of the results, ``case_files`` every case file the report reads
    (relative to the results directory) and ``run_records`` the run records beside them
    (``{rpm}.json``, :mod:`thesis_repro.storage.run_records`; inputs of the workflow's rule
    ``report``), in the order of ``case_files``.
    """

    config: Config
    settings: ReportSettings
    diff: Diff
    results: ResultSet
    case_files: tuple[str, ...]
    run_records: tuple[dict, ...]

    @property
    def results_dir(self) -> Path:
        """The results directory the report reads."""
        return self.results.results_dir


def _case_files(results: ResultSet) -> list[str]:
    files = results.case_files()
    ablation_files = results.layout.ablation_root.glob("*/runs/**/*.nc")
    files += sorted(str(p.relative_to(results.results_dir)) for p in ablation_files)
    return files


def run_records(results_dir: Path, case_files) -> tuple[dict, ...]:
    """The run records beside ``case_files`` (relative to ``results_dir``) that exist."""
    records = [record_path(Layout(results_dir).path(file)) for file in case_files]
    return tuple(read_run_record(path) for path in records if path.is_file())


def report_context(config: Config, results_dir: Path | str, settings_file: Path | str | None = None) -> ReportContext:
    """The context of a report of the results in ``results_dir`` for the loaded workflow
    ``config``; ``settings_file`` defaults to the config's ``report_settings``
    (:func:`~thesis_repro.studies.settings.report_settings_file`). Raises
    :class:`~thesis_repro.errors.ConfigError` if the results directory has no computed tables
    or a configuration is invalid."""
    results_dir, layout = Path(results_dir), Layout(results_dir)
    if not layout.tables_root.is_dir() or not layout.diff_json.is_file():
        raise ConfigError(f"{results_dir}: no computed results (no {layout.tables_root} directory or no "
                          f"{layout.diff_json}): run `snakemake -j2` first, or pass --results DIR")
    settings = load_report_settings(config, settings_file)
    plan = build_plan(config)
    diff = read_diff(layout.diff_json, plan)  # as the diff rule wrote it
    results = ResultSet(config, results_dir, plan)
    case_files = tuple(_case_files(results))
    return ReportContext(config, settings, diff, results, case_files, run_records(results_dir, case_files))
