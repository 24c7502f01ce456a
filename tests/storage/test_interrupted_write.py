"""A Ctrl-C (SIGINT) during a NetCDF write is held back until the file is complete, then raised:
xarray's to_netcdf holds a non-reentrant file lock, and a KeyboardInterrupt inside it made its
own clean-up wait for that lock forever (a simulation job of the interruption test hung so).
storage.atomic.interrupts_deferred, used by storage.netcdf.write_atomic."""

from __future__ import annotations

import os
import signal
import threading

import numpy as np
import pytest
import xarray as xr

from thesis_repro.storage.atomic import interrupts_deferred
from thesis_repro.storage.netcdf import write_atomic


@pytest.fixture(autouse=True)
def python_sigint_handler():
    """Python's own SIGINT handler (KeyboardInterrupt) for each test, whatever the suite was started
    with: a suite started in the background by a shell without job control (.ci/run under
    nohup, some CI runners) inherits SIGINT ignored."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def interrupt_self():
    os.kill(os.getpid(), signal.SIGINT)


def test_an_interrupt_inside_the_block_is_raised_after_it():
    reached_the_end = False
    with pytest.raises(KeyboardInterrupt):
        with interrupts_deferred():
            interrupt_self()
            reached_the_end = True
    assert reached_the_end
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # the handler is back


def test_without_an_interrupt_nothing_is_raised():
    with interrupts_deferred():
        pass
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_an_interrupt_outside_the_block_is_not_held():
    """Negative control: the deferral ends with the block."""
    with interrupts_deferred():
        pass
    with pytest.raises(KeyboardInterrupt):
        interrupt_self()


def test_a_write_interrupted_inside_to_netcdf_completes_then_raises(tmp_path, monkeypatch):
    dataset = xr.Dataset({"y": (("time",), np.arange(1000.0), {"units": "in"})},
                         coords={"time": ("time", np.arange(1000) * 2e-4, {"units": "s"})})
    real = xr.Dataset.to_netcdf

    def interrupted(self, *args, **kwargs):
        interrupt_self()  # the signal arrives while xarray writes
        return real(self, *args, **kwargs)

    monkeypatch.setattr(xr.Dataset, "to_netcdf", interrupted)
    target = tmp_path / "case.nc"
    with pytest.raises(KeyboardInterrupt):
        write_atomic(dataset, target)
    with xr.open_dataset(target) as written:  # complete, under its own name
        np.testing.assert_array_equal(written["y"].values, dataset["y"].values)
    assert [p.name for p in tmp_path.iterdir()] == ["case.nc"]  # no temporary left


def test_an_ignored_interrupt_stays_ignored():
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    with interrupts_deferred():
        interrupt_self()
    assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN


def test_off_the_main_thread_the_block_just_runs():
    done = []

    def work():
        with interrupts_deferred():
            done.append(True)

    thread = threading.Thread(target=work)
    thread.start()
    thread.join()
    assert done == [True]
