"""The SQLite store of runs, metrics and workflow invocations, and content hashes.

See :mod:`thesis_repro.storage.tracking` for the tables and the concurrency rules.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
import socket
import sqlite3
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from thesis_repro.config.case import Case
from thesis_repro.errors import ConfigError, TrackingError
from thesis_repro.storage.layout import Layout
from thesis_repro.storage.tracking.rows import (
    as_json,
    finished_values,
    log_text,
    now,
    started_invocation_row,
    started_row,
    stopped_values,
)

#: Environment variable naming the store (overrides the default path).
DB_ENV = "THESIS_REPRO_TRACKING_DB"
#: Environment variable with the id of the workflow invocation that runs a job.
INVOCATION_ENV = "THESIS_REPRO_INVOCATION_ID"
#: How long a writer waits for another one's lock before giving up [s].
BUSY_TIMEOUT_S = 60.0
#: Version of the store's tables (``PRAGMA user_version``).
SCHEMA_VERSION = 2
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
    data_sha256 TEXT,
    run_uid TEXT,
    slurm_job_id TEXT
);
CREATE UNIQUE INDEX IF NOT EXISTS runs_by_uid ON runs (run_uid);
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
#: Version 1 stores gain the run's unique id and Slurm job id (version 2).
_MIGRATION_FROM_1 = "ALTER TABLE runs ADD COLUMN run_uid TEXT;\nALTER TABLE runs ADD COLUMN slurm_job_id TEXT;\n"




# --------------------------------------------------------------------------------------------
# Content hashes
# --------------------------------------------------------------------------------------------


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
            digest.update(as_json(values.tolist()).encode())
        else:
            digest.update(np.ascontiguousarray(values).tobytes())
    return digest.hexdigest()


# --------------------------------------------------------------------------------------------
# The store
# --------------------------------------------------------------------------------------------


def default_db_path(results_dir: Path | str = "results") -> Path:
    """``{results_dir}/tracking.sqlite`` (:attr:`~thesis_repro.storage.layout.Layout.tracking_store`),
    or ``$THESIS_REPRO_TRACKING_DB`` when set."""
    named = os.environ.get(DB_ENV)
    return Path(named) if named else Layout(results_dir).tracking_store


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
                if not create and version == 0:
                    raise TrackingError(f"{self.path}: not a thesis-repro tracking store (no tables)")
                migration = _MIGRATION_FROM_1 if version == 1 else ""
                connection.executescript(f"BEGIN IMMEDIATE;\n{migration}{_SCHEMA}\n"
                                         f"PRAGMA user_version = {SCHEMA_VERSION};\nCOMMIT;")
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
    def _insert(connection, table: str, row: dict) -> int:
        names = ", ".join(row)
        marks = ", ".join("?" for _ in row)
        return connection.execute(f"INSERT INTO {table} ({names}) VALUES ({marks})", tuple(row.values())).lastrowid

    # -- runs ----------------------------------------------------------------------------

    def start_run(self, case: Case, output: Path | str | None = None) -> int:
        """Record a case about to be simulated (status ``running``); returns its run id."""
        with self._write() as connection:
            return self._insert(connection, "runs", started_row(case, output, self.invocation_id))

    def finish_run(self, run_id: int, result, output: Path | str, metrics: dict | None = None,
                   settings: dict | None = None, elapsed_s: float | None = None, data_hash: str | None = None) -> None:
        """Record a finished case: timings, the window status, the output file and its
        content hash, and its metrics (band statistics, inch) with their ``settings``."""
        values = finished_values(result, output, elapsed_s, data_hash)
        assignments = ", ".join(f"{name} = ?" for name in values)
        with self._write() as connection:
            connection.execute(f"UPDATE runs SET {assignments} WHERE id = ?", (*values.values(), run_id))
            self._insert_metrics(connection, run_id, metrics or {}, settings)

    def insert_run(self, row: dict, metrics: dict | None = None, settings: dict | None = None) -> int | None:
        """Insert a complete run row (from a run record) with its metrics; returns its id, or
        None when a run with the same ``run_uid`` is already in the store (loading twice adds nothing)."""
        with self._write() as connection:
            if connection.execute("SELECT 1 FROM runs WHERE run_uid = ?", (row["run_uid"],)).fetchone():
                return None
            run_id = self._insert(connection, "runs", {k: v for k, v in row.items() if k != "id"})
            self._insert_metrics(connection, run_id, metrics or {}, settings)
            return run_id

    def insert_invocation(self, row: dict) -> None:
        """Insert or replace an invocation row with its own id (rebuilding from its record)."""
        names = ", ".join(row)
        with self._write() as connection:
            connection.execute(f"INSERT OR REPLACE INTO invocations ({names}) VALUES ({', '.join('?' for _ in row)})",
                               tuple(row.values()))

    def invocation_row(self, invocation_id: int) -> dict:
        """The stored row of one invocation, as written (for its record file)."""
        rows = self._read("SELECT * FROM invocations WHERE id = ?", (invocation_id,))
        if not rows:
            raise TrackingError(f"{self.path}: no invocation {invocation_id}")
        return rows[0]

    def record_metrics(self, run_id: int, metrics: dict[str, float], settings: dict | None = None,
                       unit: str = METRIC_UNIT) -> None:
        """Add (or replace) metrics of a run, e.g. statistics computed later by another rule."""
        with self._write() as connection:
            self._insert_metrics(connection, run_id, metrics, settings, unit)

    @staticmethod
    def _insert_metrics(connection, run_id, metrics, settings, unit=METRIC_UNIT) -> None:
        stamp = now()
        connection.executemany(
            "INSERT OR REPLACE INTO metrics (run_id, name, value, unit, settings, recorded_at) "
            "VALUES (?, ?, ?, ?, ?, ?)",
            [(run_id, name, float(value), unit, as_json(settings) if settings else None, stamp)
             for name, value in metrics.items()])

    def fail_run(self, run_id: int, error: BaseException, elapsed_s: float | None = None) -> None:
        """Record a case that stopped: ``diverged`` (a :class:`DivergenceError`, with its
        step and time [s]) or ``failed`` (anything else, including an interruption)."""
        values = stopped_values(error, elapsed_s)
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
        with self._write() as connection:
            return self._insert(connection, "invocations", started_invocation_row(command, workdir, config, kind,
                                                                                  log_path))

    def finish_invocation(self, invocation_id: int, status: str, error: str | None = None,
                          log_path: str | None = None) -> None:
        """Record the end of an invocation (``ok`` or ``failed``); its runs still ``running``
        (their processes were killed) become ``interrupted``."""
        with self._write() as connection:
            started = connection.execute("SELECT started_at FROM invocations WHERE id = ?",
                                         (invocation_id,)).fetchone()
            if started is None:
                raise TrackingError(f"{self.path}: no invocation {invocation_id}")
            wall = (_dt.datetime.now(_dt.UTC) - _dt.datetime.fromisoformat(started[0])).total_seconds()
            connection.execute("UPDATE invocations SET ended_at = ?, wall_time_s = ?, status = ?, error = ?, "
                               "log_path = COALESCE(?, log_path) WHERE id = ?",
                               (now(), wall, status, error, log_text(log_path), invocation_id))
            connection.execute("UPDATE runs SET status = 'interrupted', ended_at = ?, error = COALESCE(error, "
                               "'interrupted: the workflow ended while the case was running') "
                               "WHERE invocation_id = ? AND status = 'running'", (now(), invocation_id))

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


