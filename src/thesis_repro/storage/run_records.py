"""Run records: the ``{rpm}.json`` beside each case file.

A record holds the case's status (``ok``, ``window_incomplete`` or ``diverged``), its config
hash, and for a diverged case the error, step and time. A diverged case has a record and a
status-only case file (:func:`thesis_repro.storage.netcdf.diverged_dataset`): the printed
elastomer program diverges, and that is a result the tables and the report show.
"""

from __future__ import annotations

import json
from pathlib import Path

from thesis_repro.config.case import Case
from thesis_repro.storage.atomic import write_text_atomic


def write_run_record(path: Path | str, case: Case, status: str, **details) -> Path:
    """Write the run record of a case (JSON, atomically).

    ``status`` is ``ok``, ``window_incomplete`` or ``diverged``; ``details`` are added as
    they are (e.g. ``netcdf``, ``n_steps``, ``us_per_step``, ``error``, ``step``, ``time_s``).
    """
    record = {"design": case.design, "rpm": case.rpm, "fidelity": case.fidelity, "status": status,
              "config_hash": case.config_hash, **details}
    return write_text_atomic(json.dumps(record, indent=1, sort_keys=True) + "\n", path)


def read_run_record(path: Path | str) -> dict:
    """The run record at ``path`` (see :func:`write_run_record`)."""
    return json.loads(Path(path).read_text())
