"""The ``thesis-repro`` command line.

``thesis-repro simulate DESIGN --rpm N [--fidelity F] [--set KEY=VALUE ...] -o OUT.nc``
runs one case; ``thesis-repro designs`` lists the configured designs with their
parameters and units; ``thesis-repro stats`` and ``thesis-repro diff`` are defined in
:mod:`thesis_repro.diff`. Every command has ``--help``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .config import DEFAULT_CONFIG, ConfigError, load_config

EXIT_CONFIG = 2
EXIT_DIVERGED = 3


def _add_config_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", type=Path, default=DEFAULT_CONFIG,
                        help=f"workflow configuration file (default: {DEFAULT_CONFIG})")


def command_simulate(args: argparse.Namespace) -> int:
    """Run one case and write its NetCDF file."""
    from .runner import prepare_cases, run_cases

    config = load_config(args.config)
    fidelities = sorted(config["fidelity_table"])
    if args.fidelity not in config["fidelity_table"]:
        raise ConfigError(f"--fidelity: {args.fidelity!r}; allowed: {', '.join(fidelities)}")
    try:
        cases = prepare_cases(config, args.design, args.fidelity, [args.rpm], args.set)
    except ValueError as error:  # window does not fit
        if isinstance(error, ConfigError):
            raise
        raise ConfigError(str(error)) from None
    run_cases(cases, [args.output])
    return 0


def command_designs(args: argparse.Namespace) -> int:
    """Print the configured designs with their parameters and units."""
    from .absorbers import absorber_type

    config = load_config(args.config)
    for name, design in config["design_table"].items():
        module = absorber_type(design["type"])
        marker = "*" if name in config["designs"] else " "
        print(f"{marker} {name:<14} {design['type']:<20} {design.get('title', '')}")
        for key, spec in module.PARAMETERS.items():
            if key in design:
                print(f"      {key} = {design[key]} {spec.unit}")
    print("\n* = run by the workflow (config 'designs')")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``thesis-repro``."""
    parser = argparse.ArgumentParser(prog="thesis-repro", description=__doc__.splitlines()[0] + " Reproduces "
                                     "W. S. Pope (1997), crankshaft bending vibration absorbers.")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    simulate = commands.add_parser("simulate", help="run one design at one speed and write a NetCDF file",
                                   description="Run one case (design x speed x fidelity) and write its "
                                               "time series and provenance to a NetCDF file.")
    simulate.add_argument("design", help="design name (see 'thesis-repro designs')")
    simulate.add_argument("--rpm", type=float, required=True, help="engine speed, rev/min")
    simulate.add_argument("--fidelity", default="thesis", help="thesis (the listings as they ran) or corrected")
    simulate.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                          help="override a config value, e.g. --set bdamp=30 --set t_skip=0.9 "
                               "(design parameter, solver setting, switch, or a dotted path)")
    simulate.add_argument("-o", "--output", type=Path, required=True, help="output NetCDF file")
    _add_config_argument(simulate)
    simulate.set_defaults(handler=command_simulate)

    designs = commands.add_parser("designs", help="list the configured designs and their parameters",
                                  description="List the designs of the designs file with parameters and units.")
    _add_config_argument(designs)
    designs.set_defaults(handler=command_designs)

    from .diff import add_commands

    add_commands(commands, _add_config_argument)
    from .tracking import add_commands as add_tracking_commands

    add_tracking_commands(commands, _add_config_argument)
    from .report.build import add_command as add_report_command

    add_report_command(commands, _add_config_argument)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``thesis-repro`` console script."""
    args = build_parser().parse_args(argv)
    from .published import PublishedTableError
    from .simulate import DivergenceError
    from .tracking import TrackingError

    try:
        return args.handler(args)
    except (ConfigError, PublishedTableError, TrackingError) as error:
        print(f"thesis-repro: error: {error}", file=sys.stderr)
        return EXIT_CONFIG
    except DivergenceError as error:
        print(f"thesis-repro: diverged: {error}; no output written", file=sys.stderr)
        return EXIT_DIVERGED


if __name__ == "__main__":
    sys.exit(main())
