"""Campbell diagram: natural frequencies against engine speed, engine-order lines, critical speeds.

The piston forces repeat every two revolutions (four-stroke cycle), so the excitation holds
every half order: frequencies f = o · rpm / 60 with o = 0.5, 1, 1.5, … A natural frequency
f_m(rpm) depends on speed only through an absorber (the roller's centrifugal stiffness
K Ω²); the chain's own frequencies are constant. A critical speed is where an order line
crosses a natural frequency: o · rpm / 60 = f_m(rpm).

All frequencies are those of the corrected-fidelity linear model (exact time). The thesis
fidelity's clock runs at 0.953674 × real time (``time_drift``), so there its order-o
excitation sits at 0.953674 · o · rpm / 60.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.optimize
import xarray as xr

from thesis_repro.config.case import case_config
from thesis_repro.config.configuration import Config
from thesis_repro.frequency.linear import models_by_speed
from thesis_repro.frequency.modal import damped_frequencies

#: The fidelity whose machine the linear model describes.
LINEAR_FIDELITY = "corrected"


@dataclass(frozen=True)
class CriticalSpeed:
    """One crossing of an engine-order line with a natural frequency.

    Attributes: order o [-], mode number m (1 = lowest damped frequency), rpm [rev/min],
    frequency_hz = o · rpm / 60 [Hz], damping_ratio ζ of the mode there [-].
    """

    order: float
    mode: int
    rpm: float
    frequency_hz: float
    damping_ratio: float


def engine_orders(max_frequency_hz: float, max_rpm: float, step: float = 0.5) -> np.ndarray:
    """The orders step, 2·step, … whose line stays at or below ``max_frequency_hz`` [Hz] up to
    ``max_rpm`` [rev/min] (e.g. 550 Hz, 6000 rpm → 0.5 … 5.5)."""
    for name, value in (("max_frequency_hz", max_frequency_hz), ("max_rpm", max_rpm), ("step", step)):
        if not value > 0:
            raise ValueError(f"{name}: must be > 0, got {value!r}")
    count = int(np.floor(max_frequency_hz * 60.0 / max_rpm / step + 1e-9))
    return step * np.arange(1, count + 1)


def _speed_grid(rpms) -> np.ndarray:
    grid = np.asarray(rpms, dtype=np.float64)
    if grid.ndim != 1 or grid.size < 2 or not np.all(np.diff(grid) > 0) or not grid[0] > 0:
        raise ValueError(f"rpms: need at least two increasing positive speeds [rev/min], got {rpms!r}")
    return grid


class ModesBySpeed:
    """The damped frequencies and damping ratios of one design at any speed, from one linear
    model (:func:`~thesis_repro.frequency.linear.models_by_speed`: the speed-dependent stiffness
    entry updated per speed) and the eigenvalues alone (:func:`~thesis_repro.frequency.modal.damped_frequencies`).
    A machine that does not change with speed is decomposed once for all speeds; a
    speed-dependent one once per speed asked."""

    def __init__(self, config: Config, design: str, rpms):
        grid = np.asarray(rpms, dtype=np.float64)
        self._model_at = models_by_speed(case_config(config, design, float(grid[0]), LINEAR_FIDELITY), float(grid[-1]))
        self._last = (None, None)  # the last model asked and its (frequencies, damping ratios)

    def at(self, rpm: float) -> tuple[np.ndarray, np.ndarray]:
        """Damped natural frequencies [Hz] (increasing) and their damping ratios [-] at ``rpm`` [rev/min]."""
        model = self._model_at(float(rpm))
        if self._last[0] is not model:
            self._last = (model, damped_frequencies(model))
        return self._last[1]


def campbell(config: Config, design: str, rpms, n_modes: int = 6, orders=None) -> xr.Dataset:
    """Natural frequencies of ``design`` at each speed, with the order lines.

    Args:
        config: the loaded project configuration (:func:`thesis_repro.config.loader.load_config`).
        design: a design name of ``config.design_table``.
        rpms: increasing engine speeds [rev/min].
        n_modes: how many of the lowest damped modes to keep.
        orders: engine orders to draw (default: half orders up to 550 Hz at the top speed).

    Returns:
        Dataset with ``frequency_hz`` (rpm, mode) [Hz, damped], ``damping_ratio`` (rpm, mode)
        [-] and ``order_frequency_hz`` (rpm, order) = o · rpm / 60 [Hz].
    """
    grid = _speed_grid(rpms)
    if not (isinstance(n_modes, (int, np.integer)) and n_modes >= 1):
        raise ValueError(f"n_modes: must be a positive integer, got {n_modes!r}")
    config.design(design)  # ConfigError naming the allowed designs
    orders = engine_orders(550.0, grid[-1]) if orders is None else np.asarray(orders, dtype=np.float64)
    if orders.ndim != 1 or orders.size == 0 or not np.all(orders > 0):
        raise ValueError(f"orders: need a 1-D list of positive engine orders, got {orders!r}")
    frequency = np.full((grid.size, n_modes), np.nan)
    damping = np.full((grid.size, n_modes), np.nan)
    by_speed = ModesBySpeed(config, design, grid)
    for i, rpm in enumerate(grid):
        found_frequency, found_damping = by_speed.at(rpm)
        count = min(n_modes, found_frequency.size)
        frequency[i, :count] = found_frequency[:count]
        damping[i, :count] = found_damping[:count]
    return xr.Dataset(
        {
            "frequency_hz": (("rpm", "mode"), frequency, {"units": "Hz", "long_name": "damped natural frequency"}),
            "damping_ratio": (("rpm", "mode"), damping, {"units": "1"}),
            "order_frequency_hz": (("rpm", "order"), np.outer(grid, orders) / 60.0,
                                   {"units": "Hz", "long_name": "engine-order line o·rpm/60"}),
        },
        coords={"rpm": ("rpm", grid, {"units": "rev/min"}), "mode": np.arange(1, n_modes + 1),
                "order": ("order", orders, {"units": "1"})},
        attrs={"design": design, "fidelity": LINEAR_FIDELITY},
    )


def critical_grid(rpm_range, grid_step: float = 50.0) -> np.ndarray:
    """The speeds [rev/min] on which :func:`critical_speeds` brackets the crossings: every
    ``grid_step`` rev/min from rpm_range[0], and rpm_range[1]."""
    low, high = (float(v) for v in rpm_range)
    if not 0 < low < high:
        raise ValueError(f"rpm_range: need 0 < low < high [rev/min], got {rpm_range!r}")
    if not grid_step > 0:
        raise ValueError(f"grid_step: must be > 0 rev/min, got {grid_step!r}")
    return np.unique(np.append(np.arange(low, high, grid_step), high))


def critical_speeds(config: Config, design: str, rpm_range=(1500.0, 6000.0), orders=None, n_modes: int = 6,
                    grid_step: float = 50.0, table: xr.Dataset | None = None) -> list[CriticalSpeed]:
    """Every crossing o · rpm / 60 = f_m(rpm) inside ``rpm_range`` [rev/min].

    The crossings are bracketed on a grid of ``grid_step`` rev/min and solved with Brent's
    method on the model itself (exact for speed-independent frequencies: rpm = 60 f_m / o).
    Modes are numbered by damped frequency at each speed; where an overdamped motion turns
    oscillating (a roller at high speed) the numbering jumps, which is not a crossing and is
    skipped. ``orders`` default to the half orders up to 550 Hz at the top speed. ``table``: the
    :func:`campbell` table of ``design`` on that grid with those orders and ``n_modes``, if
    already computed (it is then not computed again). Sorted by rpm.
    """
    low, high = (float(v) for v in rpm_range)
    grid = critical_grid(rpm_range, grid_step)
    if table is None:
        table = campbell(config, design, grid, n_modes=n_modes, orders=orders)
    elif not (np.array_equal(table["rpm"].values, grid) and table["mode"].size == n_modes
              and (orders is None or np.array_equal(table["order"].values, orders))):
        raise ValueError(f"table: a Campbell table on the grid {low:g}-{high:g} step {grid_step:g} rev/min with "
                         f"{n_modes} modes and the given orders is needed")
    by_speed = ModesBySpeed(config, design, grid)
    found = []
    for order in table["order"].values:
        for mode in table["mode"].values:
            gap = table["frequency_hz"].sel(mode=mode).values - order * grid / 60.0

            def residual(rpm, mode=mode, order=order):
                return by_speed.at(rpm)[0][mode - 1] - order * rpm / 60.0

            roots = [grid[i] for i in np.flatnonzero(gap == 0)]
            roots += [scipy.optimize.brentq(residual, grid[i], grid[i + 1], xtol=1e-9)
                      for i in np.flatnonzero(gap[:-1] * gap[1:] < 0)]  # NaN (missing mode) never brackets
            for rpm in roots:
                at_frequency, at_damping = by_speed.at(rpm)
                if abs(at_frequency[mode - 1] - order * rpm / 60.0) > 1e-6 * order * rpm / 60.0:
                    continue  # a jump of the numbering (an overdamped motion turned oscillating), no crossing
                found.append(CriticalSpeed(order=float(order), mode=int(mode), rpm=float(rpm),
                                           frequency_hz=float(order * rpm / 60.0),
                                           damping_ratio=float(at_damping[mode - 1])))
    return sorted(found, key=lambda c: (c.rpm, c.order))
