"""Where every result lives: :class:`Layout`, one method or property per product of the
workflow, under one results directory (``results/`` by default).

* ``runs/{fidelity}/{design}/{rpm}.nc`` and ``.json``: a case file and its run record;
  ``runs/{fidelity}/{design}/{variant}/{rpm}.nc``: a variant run of the published tables;
* ``tables/{fidelity}/{design}.csv|.peaks.csv|.nc``: the band statistics of a design;
* ``diff.md``, ``diff.json``: the diff against the published tables;
* ``ablation/{switch}/``: a quirk's ablation, itself laid out as a results directory
  (``runs.yaml``, ``runs/…``, ``tables/…``, ``diff.json``);
* ``findings/``, ``beyond/``, ``study/``, ``forensics/``: the studies' outputs;
* ``logs/``, ``benchmarks/``: each job's log and benchmark; ``tracking.sqlite``, the
  tracking store; ``ro-crate-metadata.json``, the run crate.

Every module that names a results path takes it from here: the workflow's rules
(``LAYOUT`` in ``workflow/rules/common.smk``), the jobs (handed the layout of the results as
they see them, their rule's ``params.layout``) and every reader. A case file is identified by
its path relative to the results directory (:func:`run_file`), which :meth:`Layout.path` joins.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from thesis_repro.config.loader import DEFAULTS_DIR


@dataclass(frozen=True)
class Layout:
    """The products of the workflow under ``results_dir`` (a path, relative to the working
    directory or absolute). Every method returns ``results_dir`` joined with the product's
    place; a frozen value: a rule's parameter that Snakemake does not compare."""

    results_dir: Path

    def __post_init__(self):
        object.__setattr__(self, "results_dir", Path(self.results_dir))

    def path(self, relative: Path | str) -> Path:
        """A file named relative to the results directory (a case file of :func:`run_file`)."""
        return self.results_dir / relative

    # the simulated cases and their tables
    @property
    def runs_root(self) -> Path:
        """The folder of every case file and run record (``runs``)."""
        return self.results_dir / "runs"

    def run(self, fidelity: str, design: str, rpm: float, variant: str | None = None) -> Path:
        """A case's NetCDF file (:func:`run_file`); ``rpm`` in rev/min."""
        return self.path(run_file(fidelity, design, rpm, variant))

    def runs_dir(self, fidelity: str, design: str) -> Path:
        """The folder of ``design``'s plain case files of ``fidelity`` (``runs/{fidelity}/{design}``)."""
        return self.runs_root / fidelity / design

    @property
    def tables_root(self) -> Path:
        """The folder of every band-statistics table (``tables``)."""
        return self.results_dir / "tables"

    def tables_dir(self, fidelity: str) -> Path:
        """The folder of the band-statistics tables of ``fidelity`` (``tables/{fidelity}``)."""
        return self.tables_root / fidelity

    def table(self, fidelity: str, design: str) -> tuple[Path, Path, Path]:
        """(rows CSV, peaks CSV, NetCDF) of ``design``'s table of ``fidelity``."""
        return design_table_paths(self.tables_dir(fidelity), design)

    # the diff against the published tables
    @property
    def diff_markdown(self) -> Path:
        """The diff as Markdown (``diff.md``)."""
        return self.results_dir / "diff.md"

    @property
    def diff_json(self) -> Path:
        """The diff as JSON (``diff.json``), which the report reads."""
        return self.results_dir / "diff.json"

    # the quirk ablation
    @property
    def ablation_root(self) -> Path:
        """The folder of every ablation (``ablation``)."""
        return self.results_dir / "ablation"

    def ablation(self, switch: str) -> Layout:
        """The ablation of ``switch``, laid out as a results directory (``ablation/{switch}``):
        its :attr:`runs_file`, case files, tables and :attr:`diff_json`."""
        return Layout(self.ablation_root / switch)

    @property
    def runs_file(self) -> Path:
        """An ablation's rewritten runs file (``runs.yaml`` in :meth:`ablation`'s directory)."""
        return self.results_dir / "runs.yaml"

    # the studies
    @property
    def divergence(self) -> Path:
        """The elastomer divergence evidence (``findings/elastomer_divergence.json``)."""
        return self.results_dir / "findings" / "elastomer_divergence.json"

    @property
    def modes(self) -> Path:
        """The modal table of the analyses beyond the thesis (``beyond/modes.nc``)."""
        return self.results_dir / "beyond" / "modes.nc"

    @property
    def campbell(self) -> Path:
        """The Campbell diagram's data (``beyond/campbell.nc``)."""
        return self.results_dir / "beyond" / "campbell.nc"

    @property
    def agreement(self) -> Path:
        """RK4 against the exact steady state (``beyond/agreement.nc``)."""
        return self.results_dir / "beyond" / "agreement.nc"

    def sweep(self, design: str) -> Path:
        """The dense frequency-domain sweep of ``design`` (``beyond/sweep/{design}.nc``)."""
        return self.results_dir / "beyond" / "sweep" / f"{design}.nc"

    def tuning(self, design: str) -> Path:
        """The tuned ``design`` (``beyond/tuning/{design}.nc``)."""
        return self.results_dir / "beyond" / "tuning" / f"{design}.nc"

    def grid_table(self, grid: str) -> Path:
        """A design grid's table (``study/{grid}.csv``), beside its study page."""
        return self.results_dir / "study" / f"{grid}.csv"

    def grid_best(self, grid: str) -> Path:
        """A design grid's best designs (``study/{grid}.json``)."""
        return self.results_dir / "study" / f"{grid}.json"

    @property
    def robustness_table(self) -> Path:
        """The robustness study's table (``study/robustness.csv``)."""
        return self.results_dir / "study" / "robustness.csv"

    @property
    def robustness_outcomes(self) -> Path:
        """The robustness study's outcomes (``study/robustness.json``)."""
        return self.results_dir / "study" / "robustness.json"

    def robustness_evaluation(self, job: int | str) -> Path:
        """The evaluation file of the robustness study's job ``job`` (``study/robustness/evaluation_{job}.nc``)."""
        return self.results_dir / "study" / "robustness" / f"evaluation_{job}.nc"

    @property
    def robustness_rk4(self) -> Path:
        """The robustness study's RK4 check (``study/robustness/rk4_check.nc``)."""
        return self.results_dir / "study" / "robustness" / "rk4_check.nc"

    @property
    def forensics_dir(self) -> Path:
        """The forensic search's folder (``forensics``): its case files below ``runs/``, one
        ranking per block and ``summary.json``."""
        return self.results_dir / "forensics"

    def forensics(self, name: Path | str) -> Path:
        """A file of the forensic search, named relative to :attr:`forensics_dir`."""
        return self.forensics_dir / name

    @property
    def forensics_summary(self) -> Path:
        """The forensic search's findings (``forensics/summary.json``)."""
        return self.forensics("summary.json")

    def forensics_ranking(self, block: str) -> Path:
        """The forensic search's ranking of the candidates of ``block`` (``forensics/{block}.csv``)."""
        return self.forensics(f"{block}.csv")

    def forensics_best(self, block: str) -> Path:
        """The cells of the best candidate of ``block`` (``forensics/{block}.best.csv``)."""
        return self.forensics(f"{block}.best.csv")

    # the workflow's own records
    def log(self, job: str) -> Path:
        """The log of ``job`` (``logs/{job}.log``; ``job`` may name a subfolder)."""
        return self.results_dir / "logs" / f"{job}.log"

    def benchmark(self, job: str) -> Path:
        """The benchmark of ``job`` (``{results}/benchmarks/{job}.tsv``; ``job`` may name a subfolder)."""
        return self.results_dir / "benchmarks" / f"{job}.tsv"

    @property
    def tracking_store(self) -> Path:
        """The tracking store (``tracking.sqlite``)."""
        return self.results_dir / TRACKING_STORE

    @property
    def invocations_dir(self) -> Path:
        """The folder of the workflow invocations' records (``tracking/invocations``)."""
        return self.results_dir / "tracking" / "invocations"

    def invocation(self, invocation_id: int) -> Path:
        """The record of workflow invocation ``invocation_id`` (``tracking/invocations/{id}.json``)."""
        return self.invocations_dir / f"{invocation_id}.json"

    @property
    def run_crate(self) -> Path:
        """The reproduction's Workflow Run Crate (``ro-crate-metadata.json``)."""
        return self.results_dir / CRATE_METADATA


#: The tracking store's file name in the results directory (:attr:`Layout.tracking_store`).
TRACKING_STORE = "tracking.sqlite"
#: An RO-Crate's metadata file name: the run crate's in the results directory (:attr:`Layout.run_crate`).
CRATE_METADATA = "ro-crate-metadata.json"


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
