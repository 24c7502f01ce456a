"""``thesis-repro compare DESIGN… --baseline free_end``: is a design better than the baseline, where,
and by how much (computations in :mod:`thesis_repro.reproduction.comparison`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from thesis_repro.config.configuration import Config
from thesis_repro.config.loader import load_config
from thesis_repro.reproduction.comparison import (
    DEFAULT_BASELINE,
    SOURCES,
    SWEEP_FIDELITY,
    compare_runs,
    compare_sweeps,
    with_held_designs,
)
from thesis_repro.reproduction.results import ResultSet
from thesis_repro.reproduction.run_plan.resolution import build_plan
from thesis_repro.spectral import THESIS_POINTS


def command_compare(args: argparse.Namespace) -> int:
    """Print every design's band statistics against the baseline's, per speed and point; a design
    the configuration does not run but the results hold is compared with the design entry of its
    case files (one note on stderr says so)."""
    config = load_config(args.config)
    results_dir = args.results or Path(config.results_dir)
    points = (args.point,) if args.point else THESIS_POINTS
    speed_range = tuple(args.range) if args.range else None
    held_fidelity = SWEEP_FIDELITY if args.source == "sweep" else (args.fidelity or _default_fidelity(config))
    config, notes = with_held_designs(config, results_dir, held_fidelity, [*args.designs, args.baseline])
    for note in notes:
        print(note, file=sys.stderr)
    if args.source == "sweep":
        comparison = compare_sweeps(config, results_dir, args.designs, args.baseline, points, speed_range)
        if args.fidelity not in (None, SWEEP_FIDELITY):
            print(f"note: --source sweep is the {SWEEP_FIDELITY} fidelity's steady state; --fidelity {args.fidelity} "
                  f"ignored")
    else:
        fidelity = args.fidelity or _default_fidelity(config)
        results = ResultSet(config, results_dir, build_plan(config))
        comparison = compare_runs(results, args.designs, args.baseline, fidelity, points, speed_range)
    print({"table": comparison.to_table, "csv": comparison.to_csv, "json": comparison.to_json}[args.format](),
          end="")
    return 0


def _default_fidelity(config: Config) -> str:
    return "corrected" if "corrected" in config.fidelities else config.fidelities[0]


def add_commands(commands, add_config_argument) -> None:
    """Register ``thesis-repro compare`` on the command-line parser."""
    compare = commands.add_parser(
        "compare", help="compare designs' band statistics with a baseline design (is it better, where, by how much)",
        description="Per speed and mass point, the band statistics (sum and max of |X| in 150-550 Hz, in) of each "
                    "design beside the baseline's, and the change design / baseline - 1 in words (lower is "
                    "better); then the speed ranges where each design is better and the change of the means. "
                    "From the workflow's plain runs (same fidelity, window and settings for every design; never "
                    "the published tables' variant runs) or from the dense frequency-domain sweep.")
    compare.add_argument("designs", nargs="+", metavar="DESIGN", help="designs run by the workflow (by this "
                         "configuration, or by another whose case files the results hold)")
    compare.add_argument("--baseline", default=DEFAULT_BASELINE, help=f"the design compared with (default "
                                                                      f"{DEFAULT_BASELINE})")
    compare.add_argument("--fidelity", default=None, help="fidelity of the runs (default: corrected if the "
                                                          "workflow runs it; the corrected fidelity runs a design "
                                                          "as designed)")
    compare.add_argument("--point", type=int, choices=THESIS_POINTS, default=None,
                         help="mass point (default: both 10 and 19)")
    compare.add_argument("--range", type=float, nargs=2, metavar=("LOW", "HIGH"), default=None,
                         help="compare only the speeds LOW..HIGH rev/min (and the means over them)")
    compare.add_argument("--source", choices=SOURCES, default="rk4",
                         help="rk4: the workflow's RK4 runs (default); sweep: the dense frequency-domain sweep "
                              "(results/beyond/sweep, corrected fidelity)")
    compare.add_argument("--format", choices=("table", "csv", "json"), default="table",
                         help="output format (default table)")
    compare.add_argument("--results", type=Path, help="results directory (default: the config's results_dir)")
    add_config_argument(compare)
    compare.set_defaults(handler=command_compare)
