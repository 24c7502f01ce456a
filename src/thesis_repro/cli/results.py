"""``thesis-repro stats`` (the band statistics of case files) and ``thesis-repro diff``."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import xarray as xr

from thesis_repro.config.configuration import Config
from thesis_repro.config.loader import load_config
from thesis_repro.errors import ConfigError, StatisticsError
from thesis_repro.reproduction.band_tables import STATISTIC_FIELDS, run_statistics
from thesis_repro.reproduction.diff.cells import DEFAULT_TOLERANCE, EXIT_NOT_COMPUTED, EXIT_OUTSIDE
from thesis_repro.reproduction.diff.compute import compute_diff
from thesis_repro.reproduction.diff.csv_table import diff_csv
from thesis_repro.reproduction.diff.json_document import diff_json
from thesis_repro.reproduction.diff.markdown import diff_markdown
from thesis_repro.reproduction.run_plan.plan import RUNS_FILE, STATISTICS_TABLES


def _default_results(config: Config) -> Path:
    return Path(config.results_dir)


def command_diff(args: argparse.Namespace) -> int:
    """``thesis-repro diff``: print the diff; exit code as :attr:`Diff.exit_code`."""
    config = load_config(args.config)
    diff = compute_diff(config, args.results or _default_results(config), args.runs, args.tolerance,
                        [args.table] if args.table is not None else None)
    print({"md": diff_markdown, "csv": diff_csv, "json": diff_json}[args.format](diff), end="")
    return diff.exit_code


def _file_statistics(path: Path):
    """The band statistics of one case file; :class:`ConfigError` naming the file if it has none."""
    try:
        stats = run_statistics(path)
    except StatisticsError as error:
        raise ConfigError(str(error)) from None
    if stats.status == "diverged":
        raise ConfigError(f"{path}: the case diverged ({_diverged_error(path)}); no statistics")
    if stats.status != "ok":
        raise ConfigError(f"{path}: the run's window did not fill (status {stats.status}); no statistics")
    return stats


def command_stats(args: argparse.Namespace) -> int:
    """``thesis-repro stats FILE.nc…``: print the four band statistics of each run (every file is
    read before anything is printed; JSON: one object for one file, a list for several)."""
    every = [(path, _file_statistics(path)) for path in args.files]
    if args.json:
        documents = [{"file": str(path), "design": stats.design, "rpm": stats.rpm, "fidelity": stats.fidelity,
                      "t_skip": stats.t_skip, "units": "in", **stats.statistics} for path, stats in every]
        print(json.dumps(documents[0] if len(documents) == 1 else documents, indent=1))
        return 0
    for path, stats in every:
        print(f"{path}: {stats.design} at {stats.rpm:g} rev/min, {stats.fidelity} fidelity, "
              f"t_skip {stats.t_skip:g} s")
        for name in STATISTIC_FIELDS:
            kind, point = name.split("_")
            print(f"  {kind} {point:>2}th  {stats.statistics[name]:.6f} in")
    return 0


def _diverged_error(path) -> str:
    """The error a diverged case's status-only file records."""
    with xr.open_dataset(path) as dataset:
        return str(dataset.attrs.get("error", "no error recorded"))


def _tolerance(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number (relative error, e.g. 0.001 = 0.1 %)") from None
    if not math.isfinite(value) or value < 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be a finite relative error >= 0 (e.g. 0.001 = 0.1 %)")
    return value


def add_commands(commands, add_config_argument) -> None:
    """Register the ``stats`` and ``diff`` subcommands on the ``thesis-repro`` parser."""
    stats = commands.add_parser("stats", help="print the four band statistics of one or more runs",
                                description="Print sum and max of the FFT amplitude (150-550 Hz, PSPlot "
                                            "convention) of points 10 and 19 of each case file, in inch.")
    stats.add_argument("files", type=Path, nargs="+", metavar="FILE.nc",
                       help="case files written by simulate or snakemake")
    stats.add_argument("--json", action="store_true", help="print JSON instead of text")
    stats.set_defaults(handler=command_stats)

    diff = commands.add_parser("diff", help="compare the computed tables with the published ones",
                               description="Compare results/tables (from snakemake) with the published thesis "
                                           "tables: per-cell relative error as run and as printed, per-table "
                                           f"mean and max. Exit code {EXIT_OUTSIDE}: an as-run cell is outside "
                                           f"the tolerance; {EXIT_NOT_COMPUTED}: as-run cells are not computed.")
    diff.add_argument("--tolerance", type=_tolerance, default=DEFAULT_TOLERANCE, metavar="R",
                      help=f"relative tolerance (default {DEFAULT_TOLERANCE:g} = {100 * DEFAULT_TOLERANCE:g} %%)")
    diff.add_argument("--format", choices=("md", "csv", "json"), default="md", help="output format (default md)")
    diff.add_argument("--table", type=int, metavar="N",
                      help=f"only table N ({', '.join(map(str, STATISTICS_TABLES))})")
    diff.add_argument("--results", type=Path, help="results directory (default: the config's results_dir)")
    diff.add_argument("--runs", type=Path, default=RUNS_FILE, help=f"run configurations (default {RUNS_FILE})")
    add_config_argument(diff)
    diff.set_defaults(handler=command_diff)
