"""Presentation of the store and the command line: ``thesis-repro runs [compare | invocations]``.
"""

from __future__ import annotations

import argparse
import csv
import io as _io
import json
import math
import os
from pathlib import Path

from thesis_repro.config.loader import load_config
from thesis_repro.errors import ConfigError, TrackingError
from thesis_repro.execution import count_integrations
from thesis_repro.reproduction.comparison import change_text
from thesis_repro.spectral import THESIS_POINTS
from thesis_repro.storage.tracking.records import rebuild
from thesis_repro.storage.tracking.rows import as_json as _json
from thesis_repro.storage.tracking.store import DB_ENV, DB_FILE_NAME, STATUSES, Store

# --------------------------------------------------------------------------------------------
# Presentation: flattening, the runs table, compare
# --------------------------------------------------------------------------------------------

_IDENTITY = ("design", "rpm", "fidelity")
_TEXT_KEYS = ("title", "description")


def _flatten(value, prefix: str = "") -> dict:
    if isinstance(value, dict):
        flat = {}
        for key, item in value.items():
            flat.update(_flatten(item, f"{prefix}.{key}" if prefix else str(key)))
        return flat
    return {prefix: value}


def _parameters(run: dict) -> dict:
    """The case configuration of a run, flattened to dotted keys (lists as JSON text)."""
    flat = _flatten(run["parameters"])
    return {key: _json(value) if isinstance(value, list) else value for key, value in flat.items()}


def _split(flat: dict) -> tuple[dict, dict]:
    switches = {k: v for k, v in flat.items() if k.startswith("switches.")}
    parameters = {k: v for k, v in flat.items() if not k.startswith("switches.")}
    return parameters, switches


def _text(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.6g}" if math.isfinite(value) else str(value)
    return str(value)


def _short_names(keys: list[str]) -> dict[str, str]:
    """Column names: the last part of a dotted key where it is unique, else the full key."""
    last = [key.rsplit(".", 1)[-1] for key in keys]
    return {key: (name if last.count(name) == 1 else key) for key, name in zip(keys, last, strict=True)}


def _table_columns(runs: list[dict], all_parameters: bool) -> list[str]:
    """Parameter keys shown by the table: those that vary among ``runs``; without
    ``all_parameters``, not those that follow from the fidelity (constant within each)."""
    flats = [_parameters(run) for run in runs]
    keys = sorted({key for flat in flats for key in flat} - set(_IDENTITY))
    keys = [k for k in keys if k.rsplit(".", 1)[-1] not in _TEXT_KEYS]
    varying = [k for k in keys if len({_json(flat.get(k)) for flat in flats}) > 1]
    if all_parameters:
        return varying
    by_fidelity: dict[str, list[dict]] = {}
    for run, flat in zip(runs, flats, strict=True):
        by_fidelity.setdefault(run["fidelity"], []).append(flat)
    return [k for k in varying
            if any(len({_json(flat.get(k)) for flat in group}) > 1 for group in by_fidelity.values())]


def _metric_names(runs: list[dict]) -> list[str]:
    names = {name for run in runs for name in run["metrics"]}
    order = [f"{kind}_{point}" for point in THESIS_POINTS for kind in ("sum", "max")]
    return [n for n in order if n in names] + sorted(names - set(order))


def _render(header: list[str], rows: list[list[str]], right: set[int]) -> str:
    widths = [max([len(h)] + [len(row[i]) for row in rows]) for i, h in enumerate(header)]

    def line(cells):
        pairs = enumerate(zip(cells, widths, strict=True))
        return "  ".join(c.rjust(w) if i in right else c.ljust(w) for i, (c, w) in pairs)

    return "\n".join([line(header), "  ".join("-" * w for w in widths), *(line(row).rstrip() for row in rows)])


def runs_table(runs: list[dict], all_parameters: bool = False) -> str:
    """The runs as a text table: id, invocation, start, status, design, fidelity, rpm, the
    parameters that vary, wall time [s], µs per RK4 step, and the metrics [in]."""
    keys = _table_columns(runs, all_parameters)
    names = _short_names(keys)
    metrics = _metric_names(runs)
    header = ["run", "inv", "started (UTC)", "status", "design", "fidelity", "rpm", *(names[k] for k in keys),
              "wall_s", "us/step", *(f"{m} [in]" for m in metrics), "host", "slurm job"]
    rows = []
    for run in runs:
        flat = _parameters(run)
        rows.append([str(run["id"]), _text(run["invocation_id"]), (run["started_at"] or "")[:19].replace("T", " "),
                     run["status"] + ("*" if run.get("window_status") == "window_incomplete" else ""),
                     run["design"], run["fidelity"], f"{run['rpm']:g}", *(_text(flat.get(k)) for k in keys),
                     "" if run["wall_time_s"] is None else f"{run['wall_time_s']:.2f}",
                     "" if run["us_per_step"] is None else f"{run['us_per_step']:.3f}",
                     *("" if run["metrics"].get(m) is None else f"{run['metrics'][m]:.6g}" for m in metrics),
                     _text(run.get("hostname")), _text(run.get("slurm_job_id"))])
    numbers = 7 + len(keys)  # wall_s, us/step and the metrics
    right = {0, 1, 6} | set(range(numbers, numbers + 2 + len(metrics)))
    return _render(header, rows, right)


_CSV_FIELDS = ("id", "invocation_id", "started_at", "ended_at", "status", "window_status", "design", "fidelity", "rpm",
               "config_hash", "git_commit", "git_dirty", "hostname", "slurm_job_id", "elapsed_s", "wall_time_s",
               "n_steps", "us_per_step", "error", "diverged_step", "diverged_time_s", "output_path", "output_sha256",
               "data_sha256", "run_uid")


def runs_csv(runs: list[dict]) -> str:
    """The runs as CSV: the run's fields, ``metric.NAME`` [in] and ``param.KEY`` columns."""
    metrics = _metric_names(runs)
    flats = [_parameters(run) for run in runs]
    keys = sorted({key for flat in flats for key in flat})
    buffer = _io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow([*_CSV_FIELDS, *(f"metric.{m}" for m in metrics), *(f"param.{k}" for k in keys)])
    for run, flat in zip(runs, flats, strict=True):
        writer.writerow([_csv_value(run.get(f)) for f in _CSV_FIELDS] + [_csv_value(run["metrics"].get(m))
                                                                          for m in metrics]
                        + [_csv_value(flat.get(k)) for k in keys])
    return buffer.getvalue()


def _csv_value(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


def runs_json(runs: list[dict]) -> str:
    """The runs as JSON (a list; ``parameters`` is the full case configuration)."""
    return json.dumps(runs, indent=1, sort_keys=True, default=str) + "\n"


def compare_runs(a: dict, b: dict) -> dict:
    """What differs between two runs: ``parameters``, ``switches`` and ``metrics``, each
    ``{key: [value_a, value_b]}`` (a key missing from one run has None there), plus the
    number of equal entries in ``equal``."""
    params_a, switches_a = _split(_parameters(a))
    params_b, switches_b = _split(_parameters(b))
    differ, equal = {}, {}
    for section, left, right in (("parameters", params_a, params_b), ("switches", switches_a, switches_b),
                                 ("metrics", a["metrics"], b["metrics"])):
        keys = sorted(set(left) | set(right)) if section != "metrics" else _metric_names([a, b])
        differ[section] = {k: [left.get(k), right.get(k)] for k in keys if _json(left.get(k)) != _json(right.get(k))}
        equal[section] = len(keys) - len(differ[section])
    return {"runs": [_summary(a), _summary(b)], **differ, "equal": equal}


def _summary(run: dict) -> dict:
    return {key: run.get(key) for key in ("id", "design", "rpm", "fidelity", "status", "started_at", "config_hash",
                                          "git_commit", "git_dirty", "output_path")}


def compare_text(comparison: dict) -> str:
    """A :func:`compare_runs` result as text: only the entries that differ."""
    a, b = comparison["runs"]
    label_a, label_b = f"run {a['id']}", f"run {b['id']}"
    lines = [f"{label_a}: {a['design']} at {a['rpm']:g} rev/min, {a['fidelity']}, {a['status']}, "
             f"started {a['started_at']}",
             f"{label_b}: {b['design']} at {b['rpm']:g} rev/min, {b['fidelity']}, {b['status']}, "
             f"started {b['started_at']}"]
    if a["config_hash"] == b["config_hash"]:
        lines.append("same effective configuration (config hash " + a["config_hash"][:12] + ")")
    for section in ("parameters", "switches", "metrics"):
        differ = comparison[section]
        if not differ:
            continue
        lines.append("")
        unit = " [in]" if section == "metrics" else ""
        lines.append(f"{section} that differ ({len(differ)}; {comparison['equal'][section]} equal){unit}:")
        rows = []
        for key, (left, right) in differ.items():
            change = ""
            if section == "metrics" and isinstance(left, float) and isinstance(right, float) and left:
                change = change_text(right / left - 1, label_a)   # run B against run A, in words
            rows.append([key, _text(left) if left is not None else "-", _text(right) if right is not None else "-",
                         change])
        header = ["", label_a, label_b] + ([f"{label_b} against {label_a} ({label_b} / {label_a} - 1)"]
                                           if section == "metrics" else [])
        rendered = _render(header, [row[:len(header)] for row in rows], {1, 2, 3})
        lines.extend("  " + line for line in rendered.splitlines())
    if not any(comparison[s] for s in ("parameters", "switches", "metrics")):
        lines.append("no parameter, switch or metric differs")
    return "\n".join(lines)


# --------------------------------------------------------------------------------------------
# The command line: thesis-repro runs [compare | invocations]
# --------------------------------------------------------------------------------------------


def _store_of(args: argparse.Namespace) -> Store:
    if getattr(args, "db", None):
        return Store(args.db)
    if os.environ.get(DB_ENV):
        return Store(os.environ[DB_ENV])
    results = Path(load_config(args.config).get("results_dir", "results"))
    return Store(results / DB_FILE_NAME)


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
    print(_render(["inv", "started (UTC)", "status", "wall_s", "runs", "code", "command"], rows, {0, 3}))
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
    results = args.results or Path(load_config(args.config).get("results_dir", "results"))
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
                            help=f"tracking store (default: ${DB_ENV}, else the config's results_dir/{DB_FILE_NAME})")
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
