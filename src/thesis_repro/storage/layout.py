"""Where every result lives, relative to the results directory (``results/`` by default).

* ``runs/{fidelity}/{design}/{rpm}.nc`` and ``.json``: a case file and its run record;
  ``runs/{fidelity}/{design}/{variant}/{rpm}.nc``: a variant run of the published tables;
* ``tables/{fidelity}/{design}.csv|.peaks.csv|.nc``: the band statistics of a design.

Every module that names a results path takes it from here.
"""

from __future__ import annotations

import os
from pathlib import Path

from thesis_repro.config.loader import DEFAULTS_DIR

#: The diff against the published tables, relative to the results directory (Markdown, JSON).
DIFF_MARKDOWN = "diff.md"
DIFF_JSON = "diff.json"
#: RK4 against the exact steady state (the analyses beyond the thesis), relative to the results directory.
AGREEMENT_FILE = "beyond/agreement.nc"
#: The robustness study's table and outcomes (thesis_repro.studies.robustness), and its work files.
ROBUSTNESS_TABLE = "study/robustness.csv"
ROBUSTNESS_OUTCOMES = "study/robustness.json"
ROBUSTNESS_RK4_FILE = "study/robustness/rk4_check.nc"


def robustness_evaluation_file(job: int) -> str:
    """The evaluation file of the robustness study's job ``job`` (relative to the results directory)."""
    return f"study/robustness/evaluation_{job}.nc"


def ablation_diff_file(switch: str) -> str:
    """The diff of the ablation of ``switch``, relative to the results directory."""
    return f"ablation/{switch}/diff.json"


def display_path(path: Path | str, results_dir: Path | str | None = None) -> str:
    """``path`` as the report and the diff show it, never absolute: relative to the results
    directory (``results_dir``), the shipped configuration (``config/…``, which a checkout shows
    as a link to the package's defaults) or the working directory; else its file name."""
    path = Path(path)
    if not path.is_absolute():
        return path.as_posix()
    bases = ([(Path(results_dir).resolve(), Path("."))] if results_dir is not None else []) + \
        [(DEFAULTS_DIR.resolve(), Path("config")), (Path.cwd().resolve(), Path("."))]
    resolved = path.resolve()
    for base, shown in bases:
        if resolved.is_relative_to(base):
            return os.path.normpath(shown / resolved.relative_to(base)).replace(os.sep, "/")
    return path.name


def record_path(netcdf_path: Path | str) -> Path:
    """The run record beside a case file: ``…/{rpm}.nc`` → ``…/{rpm}.json``."""
    return Path(netcdf_path).with_suffix(".json")


def netcdf_path(record: Path | str) -> Path:
    """The case file a run record describes: ``…/{rpm}.json`` → ``…/{rpm}.nc``."""
    return Path(record).with_suffix(".nc")


def rpm_label(rpm: float) -> str:
    """File-name label of a speed: ``1500`` for 1500.0, ``1500.5`` otherwise."""
    return str(int(rpm)) if float(rpm).is_integer() else repr(float(rpm))


def run_file(fidelity: str, design: str, rpm: float, variant: str | None = None) -> str:
    """Path of a case's NetCDF file relative to the results directory.

    ``runs/{fidelity}/{design}/{rpm}.nc`` for a plain workflow run, and
    ``runs/{fidelity}/{design}/{variant}/{rpm}.nc`` for a variant; ``rpm`` in rev/min,
    labelled by :func:`thesis_repro.storage.layout.rpm_label`.
    """
    middle = f"{design}/{variant}" if variant else design
    return f"runs/{fidelity}/{middle}/{rpm_label(rpm)}.nc"


def design_table_paths(directory: Path | str, design: str) -> tuple[Path, Path, Path]:
    """(rows CSV, peaks CSV, NetCDF) of ``design``'s table in ``directory``."""
    directory = Path(directory)
    return directory / f"{design}.csv", directory / f"{design}.peaks.csv", directory / f"{design}.nc"


def results_root(path: Path | str, relative: Path | str) -> Path:
    """The results directory that holds ``path`` as ``relative`` (``…/results`` for
    ``…/results/tables/thesis/free_end.csv`` and ``tables/thesis/free_end.csv``): a job finds
    the results directory from a file it declares, wherever Snakemake (or a storage plugin)
    put that file, instead of being told a results prefix."""
    path, relative = Path(path), Path(relative)
    depth = len(relative.parts)
    if path.parts[-depth:] != relative.parts:
        raise ValueError(f"{path} is not the results file {relative}")
    return Path(*path.parts[:-depth]) if len(path.parts) > depth else Path(".")
