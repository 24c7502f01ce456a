"""Presentation of the tracking store's runs: flattening, the runs table, CSV and JSON, and the
comparison of two runs (``thesis-repro runs``, ``thesis-repro runs compare``)."""

from __future__ import annotations

import csv
import io as _io
import json
import math

from thesis_repro.reproduction.comparison import change_text
from thesis_repro.spectral import THESIS_POINTS
from thesis_repro.storage.tracking.rows import as_json as _json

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


def render_table(header: list[str], rows: list[list[str]], right: set[int]) -> str:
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
    return render_table(header, rows, right)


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
        rendered = render_table(header, [row[:len(header)] for row in rows], {1, 2, 3})
        lines.extend("  " + line for line in rendered.splitlines())
    if not any(comparison[s] for s in ("parameters", "switches", "metrics")):
        lines.append("no parameter, switch or metric differs")
    return "\n".join(lines)
