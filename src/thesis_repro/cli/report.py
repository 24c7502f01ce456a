"""``thesis-repro report``: build the HTML report from a results directory."""

from __future__ import annotations

import argparse
from pathlib import Path

from thesis_repro.config.loader import load_config
from thesis_repro.report.build import build_report, report_file


def command_report(args: argparse.Namespace) -> int:
    """``thesis-repro report``: build the HTML report from a results directory."""
    config = load_config(args.config)
    results = args.results
    if results is None:  # the config's results_dir, relative to the working directory (as thesis-repro diff)
        results = Path(config.results_dir)
    path = build_report(config, results, args.output or report_file(config))
    print(f"wrote {path}")
    return 0


def add_commands(commands, add_config_argument) -> None:
    """Register ``thesis-repro report`` on the command-line parser."""
    report = commands.add_parser("report", help="build the HTML report (the config's report_file)",
                                 description="Build the self-contained HTML report of the thesis reproduction "
                                             "from a results directory written by snakemake.")
    report.add_argument("--results", type=Path, help="results directory (default: the config's results_dir)")
    report.add_argument("-o", "--output", type=Path, default=None,
                        help="output HTML file (default: the config's report_file, reports/index.html unless "
                             "--config names another; its settings are the config's report_settings)")
    add_config_argument(report)
    report.set_defaults(handler=command_report)
