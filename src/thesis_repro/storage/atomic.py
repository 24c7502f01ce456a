"""Atomic file writes: a temporary file in the same folder, then a rename.

A killed or failed write leaves at most a hidden ``.NAME.PID.tmp`` file, never a file at
the target path that looks complete. :func:`interrupts_deferred` holds Ctrl-C (SIGINT) back
while a write runs, for writers that must not be interrupted half-way.
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading
from pathlib import Path


@contextlib.contextmanager
def interrupts_deferred():
    """Hold SIGINT back until the block has ended, then deliver it to the handler it replaced
    (Python's: ``KeyboardInterrupt``), so that a Ctrl-C never lands inside the block.

    Why: xarray's ``to_netcdf`` holds its (non-reentrant) file lock while it writes, and on an
    exception its own clean-up takes that lock again. A ``KeyboardInterrupt`` raised while the
    lock is held therefore makes the process wait for itself forever (seen in
    ``tests/workflow/test_interruption.py``: a simulation job interrupted in the middle of
    writing a case file hung, and with it ``snakemake``). Off the main thread, where Python
    runs no signal handler, the block runs as it is.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    received = []
    previous = signal.signal(signal.SIGINT, lambda number, frame: received.append(number))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if received:
        if callable(previous):
            previous(signal.SIGINT, None)
        elif previous in (signal.SIG_DFL, None):
            raise KeyboardInterrupt


def write_text_atomic(text: str, path: Path | str) -> Path:
    """Write ``text`` to ``path`` via a temporary file in the same folder and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        temporary.write_text(text)
        os.replace(temporary, path)
    finally:
        if temporary.exists():
            temporary.unlink()
    return path
