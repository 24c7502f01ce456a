"""Commands of one test run side by side.

A test that runs several ``thesis-repro`` commands, each in a new interpreter, spends most of its
time importing (numba, scipy, xarray: seconds of CPU per process) while pytest waits; a 2-core
machine runs two of them at once. Commands that only read a results folder (each writing its own
file, if any) do not depend on their order, so a test may start them together and check their
results one by one, in its order.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from concurrent.futures import ThreadPoolExecutor

#: Commands of one test running at the same time (a few more than the cores: a process that
#: waits on its disk or its pipe leaves the core to another).
AT_ONCE = 3


def side_by_side(run: Callable, commands: Iterable[tuple], **keywords) -> list:
    """``run(*args, **keywords)`` for each ``args`` of ``commands``, :data:`AT_ONCE` at a time; the
    results in the order of ``commands`` (an exception is raised where its result would be)."""
    with ThreadPoolExecutor(AT_ONCE) as pool:
        return list(pool.map(lambda args: run(*args, **keywords), commands))
