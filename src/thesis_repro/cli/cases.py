"""``thesis-repro simulate`` (run one case) and ``thesis-repro designs`` (list the designs)."""

from __future__ import annotations

import argparse
from pathlib import Path

from thesis_repro.config.loader import load_config
from thesis_repro.errors import ConfigError
from thesis_repro.execution import prepare_cases, run_cases
from thesis_repro.model.absorbers.registry import absorber_type
from thesis_repro.storage.tracking import environment_store


def command_simulate(args: argparse.Namespace) -> int:
    """Run one case and write its NetCDF file."""
    config = load_config(args.config)
    fidelities = sorted(config["fidelity_table"])
    if args.fidelity not in config["fidelity_table"]:
        raise ConfigError(f"--fidelity: {args.fidelity!r}; allowed: {', '.join(fidelities)}")
    try:
        cases = prepare_cases(config, args.design, args.fidelity, [args.rpm], args.set,
                              allow_incomplete=args.allow_incomplete)
    except ValueError as error:  # window does not fit
        if isinstance(error, ConfigError):
            raise
        raise ConfigError(str(error)) from None
    run_cases(cases, [args.output], store=environment_store(), allow_incomplete=args.allow_incomplete)
    return 0


def command_designs(args: argparse.Namespace) -> int:
    """Print the configured designs with their parameters and units."""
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


def add_commands(commands, add_config_argument) -> None:
    """Register ``simulate`` and ``designs`` on the ``thesis-repro`` parser."""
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
    simulate.add_argument("--allow-incomplete", action="store_true",
                          help="run and write the file even if the output window cannot fill before the run ends "
                               "(recorded as the attribute window_incomplete_allowed = 1); by default such a speed "
                               "is rejected before the simulation")
    add_config_argument(simulate)
    simulate.set_defaults(handler=command_simulate)

    designs = commands.add_parser("designs", help="list the configured designs and their parameters",
                                  description="List the designs of the designs file with parameters and units.")
    add_config_argument(designs)
    designs.set_defaults(handler=command_designs)
