"""One process compiles a kernel specialisation: the first call of a kernel in a process holds
a file lock beside its source in the kernel cache, so another process waits for it and then
loads the machine code that process cached (checked here without compiling anything)."""

from __future__ import annotations

import subprocess
import sys

from thesis_repro.config.case import case_config
from thesis_repro.config.loader import load_config
from thesis_repro.solver import batch, kernel

TRY_LOCK = """
import fcntl, sys
with open(sys.argv[1], "w") as handle:
    try:
        fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        sys.exit(3)
"""


def _try_lock(path) -> int:
    return subprocess.run([sys.executable, "-c", TRY_LOCK, str(path)], timeout=120).returncode


def test_another_process_cannot_take_a_kernels_lock_while_it_is_held(tmp_path, monkeypatch):
    monkeypatch.setenv("THESIS_REPRO_KERNEL_CACHE", str(tmp_path))
    batches, _ = batch.plan([case_config(load_config(), "free_end", 4000, "thesis")])
    spec = batches[0].spec
    lock = tmp_path / f"batched_{kernel.spec_hash(spec)}.lock"
    with kernel.compile_lock(spec):
        assert lock.is_file()
        assert _try_lock(lock) == 3  # held: another process would wait here
    assert _try_lock(lock) == 0  # released
