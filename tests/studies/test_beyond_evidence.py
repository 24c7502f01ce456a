"""The numbers behind the report's sentence on the thesis's resonance (studies.beyond_thesis)."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from thesis_repro.studies.beyond_thesis import resonance_evidence


def _campbell(designs: list[str]) -> xr.Dataset:
    frequency = np.array([[[100.0, 300.0], [120.0, 400.0]]] * len(designs))  # (design, rpm, mode) [Hz]
    frequency[-1] += 1000.0  # the last design's frequencies are far from the resonance
    return xr.Dataset({"frequency_hz": (("design", "rpm", "mode"), frequency)},
                      coords={"design": designs, "rpm": [5000.0, 6000.0], "mode": [1, 2]})


def test_the_resonance_lies_on_its_order_and_the_free_ends_nearest_mode():
    found = resonance_evidence(_campbell(["ideal_100", "free_end", "roller_9"]),
                               {"rpm": 5400, "frequency_hz": 374.53})
    assert found.order == pytest.approx(374.53 / 90.0) and found.nearest_order == 4.0
    assert found.design == "free_end"  # the free end when the diagram has it, wherever it is
    assert found.nearest_hz == pytest.approx(300.0 + 0.4 * 100.0)  # mode 2 interpolated at 5400 rev/min
    # without a free end: the first design's frequencies (negative control: the last one's are far off)
    other = resonance_evidence(_campbell(["ideal_100", "roller_9"]), {"rpm": 5400, "frequency_hz": 374.53})
    assert other.design == "ideal_100" and other.nearest_hz == pytest.approx(340.0)
