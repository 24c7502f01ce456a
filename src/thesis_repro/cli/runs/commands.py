"""The command line of the tracking store: ``thesis-repro runs [compare | invocations |
integrations | rebuild]`` (argument parser and handlers; the formatting is
:mod:`thesis_repro.cli.runs.presentation`)."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

from thesis_repro.cli.runs.presentation import compare_runs, compare_text, render_table, runs_csv, runs_json, runs_table
from thesis_repro.config.loader import load_config
from thesis_repro.errors import ConfigError, TrackingError
from thesis_repro.execution import count_integrations
from thesis_repro.storage.layout import TRACKING_STORE, Layout
from thesis_repro.storage.tracking.records import rebuild
from thesis_repro.storage.tracking.store import DB_ENV, STATUSES, Store


def _store_of(args: argparse.Namespace) -> Store:
    if getattr(args, "db", None):
        return Store(args.db)
    if os.environ.get(DB_ENV):
        return Store(os.environ[DB_ENV])
    return Store(Layout(load_config(args.config).results_dir).tracking_store)


def command_runs(args: argparse.Namespace) -> int:
    """``thesis-repro runs``: list the recorded runs as a table, CSV or JSON."""
    store = _store_of(args)
    runs = store.runs(design=args.design, fidelity=args.fidelity, status=args.status, invocation=args.invocation)
    if args.format == "json":
        print(runs_json(runs), end="")
    elif args.format == "csv":
        print(runs_csv(runs), end="")
    elif not runs:
        print(f"no runs match in {store.path}")
    else:
        print(runs_table(runs, args.all_params))
        print(f"\n{len(runs)} runs in {store.path}; * = window incomplete (no metrics); metrics: FFT amplitude, "
              f"150-550 Hz, points 10 and 19; `thesis-repro runs compare A B` shows what differs")
    return 0


def command_compare(args: argparse.Namespace) -> int:
    """``thesis-repro runs compare A B``: the parameters, switches and metrics that differ."""
    store = _store_of(args)
    comparison = compare_runs(store.run(args.run_a), store.run(args.run_b))
    if args.format == "json":
        print(json.dumps(comparison, indent=1, sort_keys=True, default=str))
    else:
        print(compare_text(comparison))
    return 0


def command_invocations(args: argparse.Namespace) -> int:
    """``thesis-repro runs invocations``: the recorded workflow invocations."""
    store = _store_of(args)
    invocations = store.invocations()
    counts: dict[int, dict[str, int]] = {}
    for run in store.runs() if invocations else []:
        per_status = counts.setdefault(run["invocation_id"], {})
        per_status[run["status"]] = per_status.get(run["status"], 0) + 1
    for invocation in invocations:
        invocation["runs"] = counts.get(invocation["id"], {})
    if args.format == "json":
        print(json.dumps(invocations, indent=1, sort_keys=True, default=str))
        return 0
    if not invocations:
        print(f"no workflow invocations in {store.path}")
        return 0
    rows = [[str(i["id"]), (i["started_at"] or "")[:19].replace("T", " "), i["status"],
             "" if i["wall_time_s"] is None else f"{i['wall_time_s']:.1f}",
             " ".join(f"{n} {s}" for s, n in sorted(i["runs"].items())), i["git_commit"][:10]
             + ("+dirty" if i["git_dirty"] else ""), _command_text(i["command"])] for i in invocations]
    print(render_table(["inv", "started (UTC)", "status", "wall_s", "runs", "code", "command"], rows, {0, 3}))
    return 0


def command_integrations(args: argparse.Namespace) -> int:
    """``thesis-repro runs integrations``: how often the trajectories of one invocation's runs
    (default the latest; every run of a store without invocations) were integrated (once each,
    unless a trajectory's windows ran in two jobs)."""
    store = _store_of(args)
    invocation = args.invocation
    if invocation is None:
        ids = [i["id"] for i in store.invocations()]
        invocation = ids[-1] if ids else None
    count = count_integrations(store.runs(invocation=invocation))
    verdict = "every trajectory integrated once" if not count.repeated else \
        f"{len(count.repeated)} trajectories integrated more than once"
    which = f"invocation {invocation}" if invocation is not None else "all runs (no workflow invocation recorded)"
    print(f"{which}: {count.runs} case runs, {count.trajectories} trajectories, "
          f"{count.integrations} RK4 integrations ({verdict})")
    for line in count.repeated:
        print(f"  {line}")
    return 1 if count.repeated else 0


def command_rebuild(args: argparse.Namespace) -> int:
    """``thesis-repro runs rebuild``: recreate the tracking store from the run and invocation records."""
    results = args.results or Path(load_config(args.config).results_dir)
    store, invocations, runs = rebuild(results, getattr(args, "db", None))
    print(f"rebuilt {store.path} from the records under {results}: {invocations} invocations, {runs} runs")
    return 0


def _command_text(argv: list[str], width: int = 80) -> str:
    text = " ".join([Path(argv[0]).name, *argv[1:]]) if argv else ""
    return text if len(text) <= width else text[:width - 3] + "..."


def _run_errors(handler):
    def run(args):
        try:
            return handler(args)
        except TrackingError as error:
            raise ConfigError(str(error)) from None

    run.__doc__ = handler.__doc__
    return run


def add_commands(commands, add_config_argument) -> None:
    """Register ``thesis-repro runs`` (with ``compare`` and ``invocations``) on the parser."""

    def add_db(parser, subcommand=False):
        # a subcommand's options must not reset what was given before it (argparse.SUPPRESS)
        parser.add_argument("--db", type=Path, default=argparse.SUPPRESS if subcommand else None, metavar="PATH",
                            help=f"tracking store (default: ${DB_ENV}, else the config's results_dir/{TRACKING_STORE})")
        if subcommand:
            parser.add_argument("--config", type=Path, default=argparse.SUPPRESS,
                                help="workflow configuration file, for its results_dir")
        else:
            add_config_argument(parser)

    runs = commands.add_parser(
        "runs", help="list the tracked runs (parameters, status, metrics)",
        description="List the simulated cases recorded in the tracking store (results/tracking.sqlite): one row "
                    "per run with the parameters that vary, status, timings and the band statistics (inch). "
                    "Parameters that follow from the fidelity are shown with --all-params.")
    runs.add_argument("--design", help="only runs of this design")
    runs.add_argument("--fidelity", help="only runs of this fidelity")
    runs.add_argument("--status", choices=STATUSES, help="only runs with this status")
    runs.add_argument("--invocation", type=int, metavar="N", help="only runs of workflow invocation N")
    runs.add_argument("--format", choices=("table", "csv", "json"), default="table", help="output format")
    runs.add_argument("--all-params", action="store_true",
                      help="also show parameters that only vary with the fidelity")
    add_db(runs)
    runs.set_defaults(handler=_run_errors(command_runs))
    sub = runs.add_subparsers(dest="runs_command", metavar="{compare,invocations,rebuild}")
    compare = sub.add_parser("compare", help="show the parameters, switches and metrics that differ",
                             description="Show only the parameters, switches and metrics that differ between "
                                         "two runs (ids from `thesis-repro runs`).")
    compare.add_argument("run_a", metavar="RUN_A")
    compare.add_argument("run_b", metavar="RUN_B")
    compare.add_argument("--format", choices=("table", "json"), default=argparse.SUPPRESS, help="output format")
    add_db(compare, subcommand=True)
    compare.set_defaults(handler=_run_errors(command_compare))
    invocations = sub.add_parser("invocations", help="list the recorded workflow invocations",
                                 description="List the recorded snakemake invocations with their runs per status.")
    invocations.add_argument("--format", choices=("table", "json"), default=argparse.SUPPRESS, help="output format")
    add_db(invocations, subcommand=True)
    invocations.set_defaults(handler=_run_errors(command_invocations))
    integrations = sub.add_parser(
        "integrations", help="count the RK4 integrations of an invocation's runs (each trajectory once?)",
        description="Count the runs of a workflow invocation, their distinct trajectories (cases that differ "
                    "only in their output window share one) and the RK4 integrations (a trajectory per job it ran "
                    "in); exit 1 if a trajectory was integrated more than once.")
    integrations.add_argument("--invocation", type=int, metavar="N", default=None,
                              help="workflow invocation N (default: the latest, or every run if none is recorded)")
    add_db(integrations, subcommand=True)
    integrations.set_defaults(handler=_run_errors(command_integrations))
    rebuild_parser = sub.add_parser(
        "rebuild", help="recreate the tracking store from the run and invocation records",
        description="Recreate the tracking store from the files alone: the run records beside the case files "
                    "(results/**/runs/**/*.json) and the invocation records (results/tracking/invocations/). "
                    "The old store is replaced once the new one is complete.")
    rebuild_parser.add_argument("--results", type=Path, default=None, metavar="DIR",
                                help="results directory (default: the config's results_dir)")
    add_db(rebuild_parser, subcommand=True)
    rebuild_parser.set_defaults(handler=_run_errors(command_rebuild))
