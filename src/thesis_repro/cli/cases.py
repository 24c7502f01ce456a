"""``thesis-repro simulate`` (run one design at one or more speeds) and ``thesis-repro designs``
(list the designs)."""

from __future__ import annotations

import argparse
from pathlib import Path

from thesis_repro.config.loader import load_config
from thesis_repro.errors import ConfigError
from thesis_repro.execution import prepare_cases, run_cases
from thesis_repro.model.absorbers.registry import absorber_type
from thesis_repro.storage.layout import rpm_label
from thesis_repro.storage.tracking import environment_store


def output_paths(output: Path, speeds: list[float]) -> list[Path]:
    """The output file of each speed [rev/min]: ``output`` itself for one speed; for several, ``output``
    must hold ``{rpm}`` (e.g. ``flywheel_{rpm}.nc``), replaced by each speed's label."""
    if len(speeds) == 1 and "{rpm}" not in str(output):
        return [output]
    if "{rpm}" not in str(output):
        raise ConfigError(f"-o/--output: {str(output)!r} names one file for {len(speeds)} speeds; put {{rpm}} in it, "
                          f"e.g. -o {output.stem}_{{rpm}}{output.suffix or '.nc'}")
    return [Path(str(output).replace("{rpm}", rpm_label(rpm))) for rpm in speeds]


def command_simulate(args: argparse.Namespace) -> int:
    """Run one design at one or more speeds and write a NetCDF file per speed."""
    config = load_config(args.config)
    fidelities = sorted(config.fidelity_table)
    if args.fidelity not in config.fidelity_table:
        raise ConfigError(f"--fidelity: {args.fidelity!r}; allowed: {', '.join(fidelities)}")
    if len(set(args.rpm)) != len(args.rpm):
        raise ConfigError(f"--rpm: {' '.join(f'{r:g}' for r in args.rpm)}: a speed is given twice")
    outputs = output_paths(args.output, args.rpm)
    try:
        cases = prepare_cases(config, args.design, args.fidelity, args.rpm, args.set,
                              allow_incomplete=args.allow_incomplete)
    except ValueError as error:  # window does not fit
        if isinstance(error, ConfigError):
            raise
        raise ConfigError(str(error)) from None
    run_cases(cases, outputs, store=environment_store(), allow_incomplete=args.allow_incomplete)
    return 0


def command_designs(args: argparse.Namespace) -> int:
    """Print the configured designs with their parameters and units."""
    config = load_config(args.config)
    name_width = max(len(name) for name in config.design_table)
    type_width = max(len(design["type"]) for design in config.design_table.values())
    for name, design in config.design_table.items():
        module = absorber_type(design["type"])
        marker = "*" if name in config.designs else " "
        print(f"{marker} {name:<{name_width}}  {design['type']:<{type_width}}  {design.get('title', '')}".rstrip())
        for key, spec in module.PARAMETERS.items():
            if key in design:
                print(f"      {key} = {design[key]} {spec.unit}")
    print("\n* = run by the workflow (config 'designs')")
    return 0


def add_commands(commands, add_config_argument) -> None:
    """Register ``simulate`` and ``designs`` on the ``thesis-repro`` parser."""
    simulate = commands.add_parser("simulate", help="run one design at one or more speeds, a NetCDF file each",
                                   description="Run cases (design x speeds x fidelity) and write each one's "
                                               "time series and provenance to a NetCDF file.")
    simulate.add_argument("design", help="design name (see 'thesis-repro designs')")
    simulate.add_argument("--rpm", type=float, nargs="+", required=True, metavar="RPM",
                          help="engine speed(s), rev/min (several: -o must hold {rpm})")
    simulate.add_argument("--fidelity", default="thesis", help="thesis (the listings as they ran) or corrected")
    simulate.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                          help="override a config value, e.g. --set bdamp=30 --set t_skip=0.9 "
                               "(design parameter, solver setting, switch, or a dotted path)")
    simulate.add_argument("-o", "--output", type=Path, required=True,
                          help="output NetCDF file; with several speeds a pattern holding {rpm}, e.g. x_{rpm}.nc")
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
