"""Atomic file writes: a temporary file in the same folder, then a rename.

A killed or failed write leaves at most a hidden ``.NAME.PID.tmp`` file, never a file at
the target path that looks complete.
"""

from __future__ import annotations

import os
from pathlib import Path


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
