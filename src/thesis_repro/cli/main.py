"""The thesis-repro command line: one subcommand per task, each with --help.

``simulate`` and ``designs`` (:mod:`thesis_repro.cli.cases`), ``stats`` and ``diff``
(:mod:`thesis_repro.cli.results`), ``compare`` (:mod:`thesis_repro.cli.compare`), ``runs``
(:mod:`thesis_repro.cli.runs.commands`), ``report``
(:mod:`thesis_repro.cli.report`), ``crate``, ``verify`` and ``repository-crate``
(:mod:`thesis_repro.cli.provenance`). A configuration problem ends with exit status 2 and one
line naming the field; a diverged case with exit status 3; a run whose output window did not
fill with exit status 4; never with a traceback. A command whose reader goes away (``thesis-repro
runs | head``) ends quietly with exit status 141, as a program killed by SIGPIPE does in a shell.
"""

from __future__ import annotations

import argparse
import logging
import os
import sys
from pathlib import Path

from thesis_repro.cli import cases, compare, provenance, report, results
from thesis_repro.cli.runs import commands as runs
from thesis_repro.errors import (
    ConfigError,
    DivergenceError,
    ProvenanceError,
    PublishedTableError,
    TrackingError,
    WindowIncompleteError,
)
from thesis_repro.jobs.guard import package_logging

EXIT_CONFIG = 2
EXIT_DIVERGED = 3
EXIT_INCOMPLETE = 4
#: 128 + SIGPIPE: the shell's status of a command whose output pipe closed before it finished.
EXIT_BROKEN_PIPE = 141


def _add_config_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", type=Path, default=None, metavar="FILE",
                        help="a workflow configuration merged over the shipped defaults, as snakemake "
                             "--configfile does (default: the shipped config/config.yaml)")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``thesis-repro``."""
    parser = argparse.ArgumentParser(prog="thesis-repro", description="The thesis-repro command line: reproduces "
                                     "W. S. Pope (1997), crankshaft bending vibration absorbers.")
    loudness = parser.add_mutually_exclusive_group()
    loudness.add_argument("-q", "--quiet", action="store_const", dest="log_level", const=logging.WARNING,
                          default=logging.INFO, help="print only warnings and errors (no progress lines)")
    loudness.add_argument("-v", "--verbose", action="store_const", dest="log_level", const=logging.DEBUG,
                          help="print debugging messages too")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for module in (cases, results, compare, runs, report, provenance):
        module.add_commands(commands, _add_config_argument)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``thesis-repro`` console script and of ``python -m thesis_repro``.

    Every command (and ``--help``) ends quietly with :data:`EXIT_BROKEN_PIPE` if its standard
    output is a pipe whose reader has gone (``thesis-repro runs | head``).
    """
    try:
        try:
            return _run(argv)
        finally:
            sys.stdout.flush()  # a reader that went away shows here, not at interpreter exit
    except BrokenPipeError:
        # what is still buffered cannot be written: point stdout at /dev/null so that the
        # interpreter's own flush at exit does not report the broken pipe again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_BROKEN_PIPE


def _run(argv: list[str] | None) -> int:
    """Parse ``argv`` and run the command; a known error becomes one line and its exit status."""
    args = build_parser().parse_args(argv)
    try:
        with package_logging(sys.stderr, args.log_level):  # progress lines of the library: the terminal
            return args.handler(args)
    except (ConfigError, PublishedTableError, TrackingError, ProvenanceError) as error:
        print(f"thesis-repro: error: {error}", file=sys.stderr)
        return EXIT_CONFIG
    except DivergenceError as error:
        print(f"thesis-repro: diverged: {error}; no output written", file=sys.stderr)
        return EXIT_DIVERGED
    except WindowIncompleteError as error:
        print(f"thesis-repro: window incomplete: {error} (--allow-incomplete keeps such a run)", file=sys.stderr)
        return EXIT_INCOMPLETE


if __name__ == "__main__":
    sys.exit(main())
