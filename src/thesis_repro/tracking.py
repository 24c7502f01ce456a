"""Experiment tracking: every simulated case and every workflow invocation, in SQLite.

The store is one SQLite file (stdlib :mod:`sqlite3`), by default
``{results_dir}/tracking.sqlite`` next to the results of the workflow (``results/`` unless
the config says otherwise); the environment variable ``THESIS_REPRO_TRACKING_DB`` names
another file. Three tables:

* ``invocations``: one row per ``snakemake`` run (not dry runs): command line, working
  directory, workflow configuration and its SHA-256, code version (git commit, dirty flag),
  package versions, host, start and end time (UTC, ISO 8601), wall time [s], status
  (``running`` → ``ok`` | ``failed``) and error.
* ``runs``: one row per simulated case: design, speed [rev/min], fidelity, the effective case
  configuration (JSON) and its SHA-256, code version, package versions, host, process id,
  start and end time, elapsed time [s], kernel wall time [s], RK4 steps, µs per step,
  status (``running`` → ``ok`` | ``failed`` | ``diverged``; a row left ``running`` by a
  killed process reads as ``interrupted``), the error (with step and time [s] of a
  divergence), the output path with the SHA-256 of the file and of its data variables, and
  the invocation that ran it.
* ``metrics``: the band statistics of a run (``sum_10``, ``max_10``, ``sum_19``, ``max_19``,
  FFT amplitude in inch), computed at simulation time by
  :func:`thesis_repro.spectral.case_statistics` when the output window is complete, with
  the analysis settings they were computed with.

Concurrent writers (``snakemake -j2``, several processes) are safe: WAL journal, a busy
timeout, and one short ``BEGIN IMMEDIATE`` transaction per write on a fresh connection.

Inside a workflow, the ``onstart`` handler (:func:`workflow_started`) records the invocation
and exports ``THESIS_REPRO_TRACKING_DB`` and ``THESIS_REPRO_INVOCATION_ID`` to the jobs, so
every job (:func:`thesis_repro.runner.run_cases`) records its cases in the same store. The
command line tracks ``thesis-repro simulate`` only when ``THESIS_REPRO_TRACKING_DB`` is set.

``thesis-repro runs`` lists the runs (:func:`command_runs`), ``thesis-repro runs compare A B``
shows what differs between two runs, ``thesis-repro runs invocations`` lists the workflow
invocations.
"""

from __future__ import annotations

import argparse
import csv
import datetime as _dt
import hashlib
import io as _io
import json
import math
import os
import socket
import sqlite3
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from .config import REPO_ROOT, ConfigError, case_config, config_hash
from .provenance import code_version, host, package_versions
from .simulate import DivergenceError, window_steps
from .spectral import BAND_CONVENTIONS, THESIS_BAND_HZ, THESIS_POINTS, band_bins, case_statistics

__all__ = [
    "DB_ENV",
    "DB_FILE_NAME",
    "INVOCATION_ENV",
    "STATUSES",
    "CaseRun",
    "Store",
    "TrackingError",
    "add_commands",
    "analysis_settings",
    "case_metrics",
    "check_analysis_settings",
    "check_workflow",
    "compare_runs",
    "data_sha256",
    "default_db_path",
    "environment_store",
    "feeding_runs",
    "file_sha256",
    "track",
    "workflow_finished",
    "workflow_started",
    "workflow_store",
]

#: File name of the store inside the results directory.
DB_FILE_NAME = "tracking.sqlite"
#: Environment variable naming the store (overrides the default path).
DB_ENV = "THESIS_REPRO_TRACKING_DB"
#: Environment variable with the id of the workflow invocation that runs a job.
INVOCATION_ENV = "THESIS_REPRO_INVOCATION_ID"
#: How long a writer waits for another one's lock before giving up [s].
BUSY_TIMEOUT_S = 60.0
#: Version of the store's tables (``PRAGMA user_version``).
SCHEMA_VERSION = 1
#: Run statuses; ``interrupted`` is derived (a ``running`` row whose process is gone).
STATUSES: tuple[str, ...] = ("running", "ok", "failed", "diverged", "interrupted")
#: Unit of the band statistics (FFT amplitude of a displacement, not divided by N).
METRIC_UNIT = "in"

_SCHEMA = """
CREATE TABLE IF NOT EXISTS invocations (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    kind TEXT NOT NULL,
    command TEXT NOT NULL,
    workdir TEXT NOT NULL,
    config_json TEXT,
    config_hash TEXT,
    git_commit TEXT,
    git_dirty INTEGER,
    package_versions TEXT,
    host TEXT,
    hostname TEXT,
    pid INTEGER,
    started_at TEXT NOT NULL,
    ended_at TEXT,
    wall_time_s REAL,
    status TEXT NOT NULL,
    error TEXT,
    log_path TEXT
);
CREATE TABLE IF NOT EXISTS runs (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    invocation_id INTEGER REFERENCES invocations(id),
    design TEXT NOT NULL,
    fidelity TEXT NOT NULL,
    rpm REAL NOT NULL,
    config_json TEXT NOT NULL,
    config_hash TEXT NOT NULL,
    git_commit TEXT,
    git_dirty INTEGER,
    package_versions TEXT,
    host TEXT,
    hostname TEXT,
    pid INTEGER,
    started_at TEXT NOT NULL,
    ended_at TEXT,
    elapsed_s REAL,
    wall_time_s REAL,
    n_steps INTEGER,
    us_per_step REAL,
    status TEXT NOT NULL,
    window_status TEXT,
    error TEXT,
    diverged_step INTEGER,
    diverged_time_s REAL,
    output_path TEXT,
    output_sha256 TEXT,
    data_sha256 TEXT
);
CREATE INDEX IF NOT EXISTS runs_by_case ON runs (design, fidelity, rpm);
CREATE INDEX IF NOT EXISTS runs_by_output ON runs (output_path);
CREATE TABLE IF NOT EXISTS metrics (
    run_id INTEGER NOT NULL REFERENCES runs(id),
    name TEXT NOT NULL,
    value REAL,
    unit TEXT,
    settings TEXT,
    recorded_at TEXT NOT NULL,
    PRIMARY KEY (run_id, name)
);
"""


class TrackingError(RuntimeError):
    """The tracking store cannot be opened, read or written (the message names the file)."""


def _now() -> str:
    """Current UTC time, ISO 8601 with milliseconds."""
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="milliseconds")


def _json(value) -> str:
    return json.dumps(value, sort_keys=True, default=str)


def _log_text(log) -> str | None:
    """A log file name, or several (Snakemake passes a list) joined by ", "."""
    if log is None:
        return None
    if isinstance(log, (list, tuple)):
        return ", ".join(map(str, log)) or None
    return str(log)


# --------------------------------------------------------------------------------------------
# Content hashes
# --------------------------------------------------------------------------------------------


def file_sha256(path: Path | str) -> str:
    """SHA-256 (hex) of a file's bytes."""
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def data_sha256(dataset) -> str:
    """SHA-256 (hex) of the data variables of a dataset: names, dtypes, shapes and bytes.

    Unlike :func:`file_sha256` it ignores attributes (time stamps, wall time, host), so two
    runs of the same configuration that computed the same numbers have the same data hash.
    To hash a file's data as stored, open it with ``mask_and_scale=False,
    decode_times=False, decode_timedelta=False``.
    """
    digest = hashlib.sha256()
    for name in sorted(dataset.data_vars):
        values = np.asarray(dataset[name].values)
        digest.update(f"{name}|{values.dtype.str}|{values.shape}|".encode())
        if values.dtype.kind in "OUS":
            digest.update(_json(values.tolist()).encode())
        else:
            digest.update(np.ascontiguousarray(values).tobytes())
    return digest.hexdigest()


# --------------------------------------------------------------------------------------------
# Analysis (spectral) settings of the metrics, and the checks made before anything runs
# --------------------------------------------------------------------------------------------


def analysis_settings(case: dict) -> dict:
    """Settings of the band statistics of a case's output window.

    ``n_samples`` = ``solver.n_samples`` (FFT length N, a power of two),
    ``sample_rate_hz`` = 1 / (``solver.sample_every`` × ``solver.dt``) [Hz] (5000 Hz in the
    thesis), ``band_hz`` = the thesis band (150, 550) [Hz], ``convention`` = ``"psplot"``,
    ``points`` = (10, 19).
    """
    solver = case["solver"]
    sample_rate = 1.0 / (solver["sample_every"] * solver["dt"])
    return {"n_samples": solver["n_samples"], "sample_rate_hz": float(f"{sample_rate:.12g}"),
            "band_hz": list(THESIS_BAND_HZ), "convention": BAND_CONVENTIONS[0], "points": list(THESIS_POINTS)}


def _source_of(case: dict, config: dict | None, key: str) -> str:
    """Where a solver value of a case came from: the fidelities file, or a --set override."""
    if config is not None:
        entry = config.get("fidelity_table", {}).get(case["fidelity"], {}).get("solver", {})
        if entry.get(key) == case["solver"][key]:
            return str(config.get("sources", {}).get("fidelities", "fidelities file"))
        return f"--set {key}={case['solver'][key]!r} (case {case['design']} at {case['rpm']:g} rev/min)"
    return f"case {case['design']} at {case['rpm']:g} rev/min"


def check_analysis_settings(case: dict, config: dict | None = None) -> None:
    """Reject a case whose output window cannot give the band statistics.

    The FFT length ``solver.n_samples`` must be a power of two, and the band (150–550 Hz)
    must lie below the Nyquist frequency of the sample rate 1 / (``sample_every`` × ``dt``).
    Raises :class:`~thesis_repro.config.ConfigError` naming the file (the fidelities file,
    or the ``--set`` override when ``config`` shows the value was overridden), the entry
    (the fidelity) and the field.
    """
    settings = analysis_settings(case)
    solver = case["solver"]
    fidelity = case["fidelity"]
    n = solver["n_samples"]
    if isinstance(n, float) and n.is_integer():
        n = int(n)
    if isinstance(n, bool) or not isinstance(n, int) or n < 2 or n & (n - 1):
        raise ConfigError(f"{_source_of(case, config, 'n_samples')}: {fidelity}.solver.n_samples: {n!r} is not a "
                          f"power of two; the FFT of the band statistics needs N = 2^k samples (thesis: 4096)")
    rate = settings["sample_rate_hz"]
    low, high = settings["band_hz"]
    if high > rate / 2:
        longest = int(1.0 / (2 * high * solver["dt"]))
        raise ConfigError(
            f"{_source_of(case, config, 'sample_every')}: {fidelity}.solver.sample_every: "
            f"{solver['sample_every']} steps of dt = {solver['dt']:g} s sample at {rate:g} Hz, whose Nyquist "
            f"frequency {rate / 2:g} Hz is below the band {low:g}-{high:g} Hz; allowed: sample_every <= {longest}")
    try:
        band_bins(n, rate, tuple(settings["band_hz"]), settings["convention"])
    except ValueError as error:  # anything else the spectral module refuses
        raise ConfigError(f"{_source_of(case, config, 'n_samples')}: {fidelity}.solver: {error}") from None


def check_workflow(settings: dict) -> None:
    """Check every case of a workflow configuration before any job is scheduled.

    For each fidelity × design × speed of ``settings`` (from
    :func:`thesis_repro.config.load_workflow_config`): the output window fits the run and
    :func:`check_analysis_settings` passes. Raises :class:`ConfigError` naming the file,
    the entry and the field.
    """
    fidelities_file = settings.get("sources", {}).get("fidelities", "fidelities file")
    for fidelity in settings["fidelities"]:
        for design in settings["designs"]:
            for rpm in settings["speeds_rpm"]:
                case = case_config(settings, design, rpm, fidelity)
                try:
                    window_steps(case)
                except ValueError as error:
                    raise ConfigError(f"{fidelities_file}: {fidelity}.solver: {error} (design {design!r})") from None
                check_analysis_settings(case, settings)


def case_metrics(case: dict, result, dataset) -> tuple[dict[str, float], dict | None]:
    """Band statistics of a simulated case and their settings, or ``({}, None)``.

    Computed (:func:`thesis_repro.spectral.case_statistics`, FFT amplitude in inch) when
    the output window is complete: status ``ok`` and ``solver.n_samples`` samples (4096 in
    the thesis) with a valid FFT length and band.
    """
    settings = analysis_settings(case)
    n = settings["n_samples"]
    if result.status != "ok" or dataset.sizes.get("time") != n:
        return {}, None
    try:
        metrics = case_statistics(dataset, points=settings["points"], n_samples=n,
                                  sample_rate_hz=settings["sample_rate_hz"], band_hz=tuple(settings["band_hz"]),
                                  convention=settings["convention"])
    except ValueError:  # not analysable (e.g. not a power of two): record no metrics
        return {}, None
    return metrics, settings


# --------------------------------------------------------------------------------------------
# The store
# --------------------------------------------------------------------------------------------


def default_db_path(results_dir: Path | str = "results") -> Path:
    """``{results_dir}/tracking.sqlite``, or ``$THESIS_REPRO_TRACKING_DB`` when set."""
    named = os.environ.get(DB_ENV)
    return Path(named) if named else Path(results_dir) / DB_FILE_NAME


def _pid_alive(pid) -> bool:
    if not pid:
        return False
    try:
        os.kill(int(pid), 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, ValueError):
        return True
    return True


def _gone(row: dict) -> bool:
    """Whether the process that wrote a ``running`` row (on this host) no longer exists."""
    return row["hostname"] == socket.gethostname() and not _pid_alive(row["pid"])


class Store:
    """The tracking store at ``path`` (created on first write).

    Every write opens a connection, runs one short ``BEGIN IMMEDIATE`` transaction and
    closes it, so writers in several processes never hold a lock for long; readers never
    block writers (WAL). ``invocation_id`` links new runs to a workflow invocation.
    """

    def __init__(self, path: Path | str, invocation_id: int | None = None):
        self.path = Path(path)
        self.invocation_id = invocation_id

    def __repr__(self) -> str:
        return f"Store({str(self.path)!r}, invocation_id={self.invocation_id!r})"

    # -- connections ---------------------------------------------------------------------

    def _connect(self, create: bool) -> sqlite3.Connection:
        if not create and not self.path.is_file():
            raise TrackingError(f"{self.path}: no tracking store (nothing has been recorded there yet: run "
                                f"`snakemake -j2`, or pass --db PATH)")
        try:
            if create:
                self.path.parent.mkdir(parents=True, exist_ok=True)
            connection = sqlite3.connect(self.path, timeout=BUSY_TIMEOUT_S, isolation_level=None)
        except (OSError, sqlite3.Error) as error:
            raise TrackingError(f"{self.path}: cannot open the tracking store: {error}") from None
        try:
            connection.execute(f"PRAGMA busy_timeout = {int(BUSY_TIMEOUT_S * 1000)}")
            if create:
                connection.execute("PRAGMA journal_mode = WAL")
            connection.execute("PRAGMA synchronous = FULL")
            version = connection.execute("PRAGMA user_version").fetchone()[0]
            if version > SCHEMA_VERSION:
                raise TrackingError(f"{self.path}: tracking store version {version} is newer than this code "
                                    f"({SCHEMA_VERSION})")
            if version < SCHEMA_VERSION:
                if not create:
                    raise TrackingError(f"{self.path}: not a thesis-repro tracking store (no tables)")
                connection.executescript(f"BEGIN IMMEDIATE;\n{_SCHEMA}\nPRAGMA user_version = {SCHEMA_VERSION};\n"
                                         f"COMMIT;")
        except sqlite3.Error as error:
            connection.close()
            raise TrackingError(f"{self.path}: tracking store: {error}") from None
        except BaseException:
            connection.close()
            raise
        connection.row_factory = sqlite3.Row
        return connection

    @contextmanager
    def _write(self):
        """One short write transaction."""
        connection = self._connect(create=True)
        try:
            connection.execute("BEGIN IMMEDIATE")
            yield connection
            connection.execute("COMMIT")
        except sqlite3.Error as error:
            if connection.in_transaction:
                connection.execute("ROLLBACK")
            raise TrackingError(f"{self.path}: cannot write to the tracking store: {error}") from None
        except BaseException:
            if connection.in_transaction:
                connection.execute("ROLLBACK")
            raise
        finally:
            connection.close()

    def _read(self, query: str, parameters=()) -> list[dict]:
        connection = self._connect(create=False)
        try:
            return [dict(row) for row in connection.execute(query, parameters)]
        except sqlite3.Error as error:
            raise TrackingError(f"{self.path}: cannot read the tracking store: {error}") from None
        finally:
            connection.close()

    @staticmethod
    def _provenance() -> dict:
        code = code_version()
        machine = host()
        return {"git_commit": code["git_commit"], "git_dirty": int(bool(code["git_dirty"])),
                "package_versions": _json(package_versions()), "host": _json(machine),
                "hostname": machine["hostname"], "pid": os.getpid()}

    @staticmethod
    def _insert(connection, table: str, row: dict) -> int:
        names = ", ".join(row)
        marks = ", ".join("?" for _ in row)
        return connection.execute(f"INSERT INTO {table} ({names}) VALUES ({marks})", tuple(row.values())).lastrowid

    # -- runs ----------------------------------------------------------------------------

    def start_run(self, case: dict, output: Path | str | None = None) -> int:
        """Record a case about to be simulated (status ``running``); returns its run id."""
        row = {"invocation_id": self.invocation_id, "design": case["design"], "fidelity": case["fidelity"],
               "rpm": float(case["rpm"]), "config_json": _json(case), "config_hash": config_hash(case),
               **self._provenance(), "started_at": _now(), "status": "running",
               "output_path": str(Path(output).resolve()) if output is not None else None}
        with self._write() as connection:
            return self._insert(connection, "runs", row)

    def finish_run(self, run_id: int, result, output: Path | str, metrics: dict | None = None,
                   settings: dict | None = None, elapsed_s: float | None = None, data_hash: str | None = None) -> None:
        """Record a finished case: timings, the window status, the output file and its
        content hash, and its metrics (band statistics, inch) with their ``settings``."""
        output = Path(output)
        values = {"ended_at": _now(), "elapsed_s": elapsed_s, "wall_time_s": float(result.wall_time_s),
                  "n_steps": int(result.n_steps), "us_per_step": float(result.us_per_step), "status": "ok",
                  "window_status": result.status, "output_path": str(output.resolve()),
                  "output_sha256": file_sha256(output), "data_sha256": data_hash}
        assignments = ", ".join(f"{name} = ?" for name in values)
        with self._write() as connection:
            connection.execute(f"UPDATE runs SET {assignments} WHERE id = ?", (*values.values(), run_id))
            self._insert_metrics(connection, run_id, metrics or {}, settings)

    def record_metrics(self, run_id: int, metrics: dict[str, float], settings: dict | None = None,
                       unit: str = METRIC_UNIT) -> None:
        """Add (or replace) metrics of a run, e.g. statistics computed later by another rule."""
        with self._write() as connection:
            self._insert_metrics(connection, run_id, metrics, settings, unit)

    @staticmethod
    def _insert_metrics(connection, run_id, metrics, settings, unit=METRIC_UNIT) -> None:
        stamp = _now()
        connection.executemany(
            "INSERT OR REPLACE INTO metrics (run_id, name, value, unit, settings, recorded_at) VALUES (?, ?, ?, ?, ?, ?)",
            [(run_id, name, float(value), unit, _json(settings) if settings else None, stamp)
             for name, value in metrics.items()])

    def fail_run(self, run_id: int, error: BaseException, elapsed_s: float | None = None) -> None:
        """Record a case that stopped: ``diverged`` (a :class:`DivergenceError`, with its
        step and time [s]) or ``failed`` (anything else, including an interruption)."""
        diverged = isinstance(error, DivergenceError)
        text = str(error) or type(error).__name__
        if isinstance(error, KeyboardInterrupt):
            text = "interrupted (SIGINT)"
        values = {"ended_at": _now(), "elapsed_s": elapsed_s, "status": "diverged" if diverged else "failed",
                  "error": f"{type(error).__name__}: {text}",
                  "diverged_step": getattr(error, "step", None) if diverged else None,
                  "diverged_time_s": getattr(error, "time_s", None) if diverged else None}
        assignments = ", ".join(f"{name} = ?" for name in values)
        with self._write() as connection:
            connection.execute(f"UPDATE runs SET {assignments} WHERE id = ?", (*values.values(), run_id))

    def runs(self, design: str | None = None, fidelity: str | None = None, status: str | None = None,
             invocation: int | None = None) -> list[dict]:
        """Recorded runs (oldest first), each a dict of its columns plus ``parameters`` (the
        case configuration), ``metrics`` ({name: value}) and ``metric_settings``; ``status``
        reads ``interrupted`` for a ``running`` row whose process on this host is gone."""
        clauses, parameters = [], []
        for column, value in (("design", design), ("fidelity", fidelity), ("invocation_id", invocation)):
            if value is not None:
                clauses.append(f"{column} = ?")
                parameters.append(value)
        where = f" WHERE {' AND '.join(clauses)}" if clauses else ""
        rows = self._read(f"SELECT * FROM runs{where} ORDER BY id", parameters)
        metrics: dict[int, dict] = {}
        settings: dict[int, dict] = {}
        if rows:
            for row in self._read("SELECT run_id, name, value, settings FROM metrics ORDER BY run_id, name"):
                metrics.setdefault(row["run_id"], {})[row["name"]] = row["value"]
                if row["settings"]:
                    settings[row["run_id"]] = json.loads(row["settings"])
        over = {row["id"] for row in self.invocations() if row["status"] != "running"} if rows else set()
        result = []
        for row in rows:
            if row["status"] == "running" and (row["invocation_id"] in over or _gone(row)):
                row["status"] = "interrupted"
            if status is not None and row["status"] != status:
                continue
            row["parameters"] = json.loads(row.pop("config_json"))
            row["package_versions"] = json.loads(row["package_versions"] or "{}")
            row["host"] = json.loads(row["host"] or "{}")
            row["git_dirty"] = bool(row["git_dirty"])
            row["metrics"] = metrics.get(row["id"], {})
            row["metric_settings"] = settings.get(row["id"])
            result.append(row)
        return result

    def run(self, run_id) -> dict:
        """One run by id (as in :meth:`runs`); :class:`ConfigError` if there is none."""
        try:
            number = int(str(run_id).lstrip("#"))
        except ValueError:
            raise ConfigError(f"run {run_id!r}: a run id is a number (see `thesis-repro runs`)") from None
        found = [row for row in self.runs() if row["id"] == number]
        if not found:
            known = self._read("SELECT MIN(id) AS first, MAX(id) AS last FROM runs")[0]
            span = f"runs {known['first']} to {known['last']}" if known["first"] is not None else "no runs"
            raise ConfigError(f"run {run_id}: not in the tracking store {self.path} ({span})")
        return found[0]

    # -- invocations ---------------------------------------------------------------------

    def start_invocation(self, command: list[str], workdir: Path | str, config: dict | None = None,
                         kind: str = "snakemake", log_path: str | None = None) -> int:
        """Record a workflow invocation that starts now (status ``running``); returns its id."""
        row = {"kind": kind, "command": _json(list(command)), "workdir": str(workdir),
               "config_json": _json(config) if config is not None else None,
               "config_hash": hashlib.sha256(_json(config).encode()).hexdigest() if config is not None else None,
               **self._provenance(), "started_at": _now(), "status": "running", "log_path": _log_text(log_path)}
        with self._write() as connection:
            return self._insert(connection, "invocations", row)

    def finish_invocation(self, invocation_id: int, status: str, error: str | None = None,
                          log_path: str | None = None) -> None:
        """Record the end of an invocation (``ok`` or ``failed``); its runs still ``running``
        (their processes were killed) become ``interrupted``."""
        with self._write() as connection:
            started = connection.execute("SELECT started_at FROM invocations WHERE id = ?",
                                         (invocation_id,)).fetchone()
            if started is None:
                raise TrackingError(f"{self.path}: no invocation {invocation_id}")
            wall = (_dt.datetime.now(_dt.timezone.utc) - _dt.datetime.fromisoformat(started[0])).total_seconds()
            connection.execute("UPDATE invocations SET ended_at = ?, wall_time_s = ?, status = ?, error = ?, "
                               "log_path = COALESCE(?, log_path) WHERE id = ?",
                               (_now(), wall, status, error, _log_text(log_path), invocation_id))
            connection.execute("UPDATE runs SET status = 'interrupted', ended_at = ?, error = COALESCE(error, "
                               "'interrupted: the workflow ended while the case was running') "
                               "WHERE invocation_id = ? AND status = 'running'", (_now(), invocation_id))

    def invocations(self) -> list[dict]:
        """Recorded invocations (oldest first); ``status`` reads ``interrupted`` for a
        ``running`` row whose snakemake process on this host is gone."""
        rows = self._read("SELECT * FROM invocations ORDER BY id")
        for row in rows:
            row["command"] = json.loads(row["command"])
            row["config"] = json.loads(row.pop("config_json") or "null")
            row["package_versions"] = json.loads(row["package_versions"] or "{}")
            row["host"] = json.loads(row["host"] or "{}")
            row["git_dirty"] = bool(row["git_dirty"])
            if row["status"] == "running" and _gone(row):
                row["status"] = "interrupted"
        return rows


# --------------------------------------------------------------------------------------------
# Tracking one case (used by thesis_repro.runner.run_cases)
# --------------------------------------------------------------------------------------------


class CaseRun:
    """Tracking of one case: ``with track(store, case, output) as run:`` simulate, then
    :meth:`measured` (metrics and data hash, before anything is written), write the file,
    then :meth:`written`. An exception inside the block records the run as ``diverged`` or
    ``failed`` and propagates. With ``store=None`` every method does nothing."""

    def __init__(self, store: Store | None, case: dict, output: Path | str):
        self.store, self.case, self.output = store, case, output
        self.run_id: int | None = None
        self.metrics: dict[str, float] = {}
        self.settings: dict | None = None
        self.data_hash: str | None = None
        self._result = None
        self._done = False
        self._start = 0.0

    def __enter__(self) -> "CaseRun":
        self._start = time.perf_counter()
        if self.store is not None:
            self.run_id = self.store.start_run(self.case, self.output)
        return self

    def measured(self, result, dataset) -> None:
        """Compute the run's metrics and data hash from the dataset about to be written."""
        self._result = result
        if self.store is not None:
            self.metrics, self.settings = case_metrics(self.case, result, dataset)
            self.data_hash = data_sha256(dataset)

    def written(self, path: Path | str) -> None:
        """Record the finished run with its output file (path and SHA-256)."""
        self._done = True
        if self.store is not None:
            self.store.finish_run(self.run_id, self._result, path, self.metrics, self.settings,
                                  time.perf_counter() - self._start, self.data_hash)

    def __exit__(self, kind, error, traceback) -> bool:
        if error is not None and self.store is not None and self.run_id is not None and not self._done:
            try:
                self.store.fail_run(self.run_id, error, time.perf_counter() - self._start)
            except (TrackingError, KeyboardInterrupt) as problem:  # never hide the original error
                print(f"thesis-repro: warning: could not record run {self.run_id} as stopped: {problem}",
                      file=sys.stderr)
        return False


def track(store: Store | None, case: dict, output: Path | str) -> CaseRun:
    """A :class:`CaseRun` context manager for one case (no-op when ``store`` is None)."""
    return CaseRun(store, case, output)


def environment_store() -> Store | None:
    """The store named by ``$THESIS_REPRO_TRACKING_DB`` (with the invocation of
    ``$THESIS_REPRO_INVOCATION_ID``), or None when the variable is not set."""
    named = os.environ.get(DB_ENV)
    if not named:
        return None
    invocation = os.environ.get(INVOCATION_ENV)
    return Store(named, int(invocation) if invocation and invocation.isdigit() else None)


def workflow_store(settings: dict) -> Store:
    """The store of a workflow job: ``$THESIS_REPRO_TRACKING_DB`` (set by the ``onstart``
    handler) or ``{results_dir}/tracking.sqlite`` relative to the working directory."""
    return environment_store() or Store(default_db_path(settings.get("results_dir", "results")))


# --------------------------------------------------------------------------------------------
# Workflow invocations (Snakemake onstart / onsuccess / onerror)
# --------------------------------------------------------------------------------------------


def workflow_started(settings: dict, log_path: str | None = None) -> int:
    """Record a workflow invocation (Snakemake ``onstart``) and export the store and the
    invocation id to the jobs (``THESIS_REPRO_TRACKING_DB``, ``THESIS_REPRO_INVOCATION_ID``)."""
    store = Store(default_db_path(settings.get("results_dir", "results")).resolve())
    invocation = store.start_invocation(sys.argv, Path.cwd(), settings, log_path=log_path)
    os.environ[DB_ENV] = str(store.path)
    os.environ[INVOCATION_ENV] = str(invocation)
    return invocation


def workflow_finished(status: str, log_path: str | None = None) -> None:
    """Record the end of the invocation started by :func:`workflow_started` (Snakemake
    ``onsuccess``: ``ok``; ``onerror``: ``failed``, with the failed runs as the error)."""
    store = environment_store()
    if store is None or store.invocation_id is None:
        return
    error = None
    if status != "ok":
        failed = [run for run in store.runs(invocation=store.invocation_id) if run["status"] not in ("ok", "running")]
        lines = [f"run {run['id']} {run['design']} {run['rpm']:g} rev/min ({run['fidelity']}) {run['status']}: "
                 f"{run['error']}" for run in failed]
        error = "; ".join(lines) or "a job failed or the workflow was interrupted (see the log)"
    store.finish_invocation(store.invocation_id, status, error, log_path)


def feeding_runs(store: Store, paths) -> dict[str, dict | None]:
    """The run that wrote each of ``paths`` (the latest ``ok`` run whose output path and
    content hash match the file as it is now), or None: for a report footer."""
    runs = [run for run in store.runs(status="ok") if run["output_path"]]
    found = {}
    for path in paths:
        resolved = str(Path(path).resolve())
        current = file_sha256(path) if Path(path).is_file() else None
        matches = [run for run in runs if run["output_path"] == resolved and run["output_sha256"] == current]
        found[str(path)] = matches[-1] if matches else None
    return found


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
    return {key: (name if last.count(name) == 1 else key) for key, name in zip(keys, last)}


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
    for run, flat in zip(runs, flats):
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
        return "  ".join(c.rjust(w) if i in right else c.ljust(w) for i, (c, w) in enumerate(zip(cells, widths)))

    return "\n".join([line(header), "  ".join("-" * w for w in widths), *(line(row).rstrip() for row in rows)])


def runs_table(runs: list[dict], all_parameters: bool = False) -> str:
    """The runs as a text table: id, invocation, start, status, design, fidelity, rpm, the
    parameters that vary, wall time [s], µs per RK4 step, and the metrics [in]."""
    keys = _table_columns(runs, all_parameters)
    names = _short_names(keys)
    metrics = _metric_names(runs)
    header = ["run", "inv", "started (UTC)", "status", "design", "fidelity", "rpm", *(names[k] for k in keys),
              "wall_s", "us/step", *(f"{m} [in]" for m in metrics)]
    rows = []
    for run in runs:
        flat = _parameters(run)
        rows.append([str(run["id"]), _text(run["invocation_id"]), (run["started_at"] or "")[:19].replace("T", " "),
                     run["status"] + ("*" if run.get("window_status") == "window_incomplete" else ""),
                     run["design"], run["fidelity"], f"{run['rpm']:g}", *(_text(flat.get(k)) for k in keys),
                     "" if run["wall_time_s"] is None else f"{run['wall_time_s']:.2f}",
                     "" if run["us_per_step"] is None else f"{run['us_per_step']:.3f}",
                     *("" if run["metrics"].get(m) is None else f"{run['metrics'][m]:.6g}" for m in metrics)])
    numbers = 7 + len(keys)  # wall_s, us/step and the metrics
    right = {0, 1, 6} | set(range(numbers, numbers + 2 + len(metrics)))
    return _render(header, rows, right)


_CSV_FIELDS = ("id", "invocation_id", "started_at", "ended_at", "status", "window_status", "design", "fidelity", "rpm",
               "config_hash", "git_commit", "git_dirty", "hostname", "elapsed_s", "wall_time_s", "n_steps",
               "us_per_step", "error", "diverged_step", "diverged_time_s", "output_path", "output_sha256",
               "data_sha256")


def runs_csv(runs: list[dict]) -> str:
    """The runs as CSV: the run's fields, ``metric.NAME`` [in] and ``param.KEY`` columns."""
    metrics = _metric_names(runs)
    flats = [_parameters(run) for run in runs]
    keys = sorted({key for flat in flats for key in flat})
    buffer = _io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow([*_CSV_FIELDS, *(f"metric.{m}" for m in metrics), *(f"param.{k}" for k in keys)])
    for run, flat in zip(runs, flats):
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
                change = f"{100 * (right - left) / abs(left):+.3g} %"
            rows.append([key, _text(left) if left is not None else "-", _text(right) if right is not None else "-",
                         change])
        header = ["", label_a, label_b] + (["change"] if section == "metrics" else [])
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
    from .config import load_config

    results = Path(load_config(args.config).get("results_dir", "results"))
    return Store((results if results.is_absolute() else REPO_ROOT / results) / DB_FILE_NAME)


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
    sub = runs.add_subparsers(dest="runs_command", metavar="{compare,invocations}")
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
