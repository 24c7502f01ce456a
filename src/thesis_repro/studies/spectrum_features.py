"""Small spectral computations behind the report's figures and findings, on top of
:mod:`thesis_repro.spectral` (the report renders their numbers; it computes none).

Units: time in s, frequency in Hz, displacement and FFT amplitude in inch (PSPlot
convention: plain |X_k| of the 4096-sample DFT at the assumed 5000 Hz).
"""

from __future__ import annotations

import numpy as np
from scipy.signal import find_peaks

from thesis_repro.spectral import THESIS_N_SAMPLES, THESIS_SAMPLE_RATE_HZ, amplitude_spectrum


def drift_ratio(time_s, listing_time_s) -> float:
    """How fast the listing's clock T runs against real time over a window (dimensionless):
    (T_last − T_first) / (t_last − t_first); 0.953674 for the float32 listing."""
    time_s, listing_time_s = np.asarray(time_s, float), np.asarray(listing_time_s, float)
    if time_s.size < 2 or time_s[-1] == time_s[0]:
        raise ValueError("time_s: need at least two distinct sample times [s]")
    return float((listing_time_s[-1] - listing_time_s[0]) / (time_s[-1] - time_s[0]))


def dominant_frequency(signal, *, minimum_hz: float = 1.0) -> float:
    """Frequency [Hz] of the largest PSPlot amplitude at or above ``minimum_hz``."""
    frequency, amplitude = amplitude_spectrum(signal)
    keep = frequency >= minimum_hz
    return float(frequency[keep][np.argmax(amplitude[keep])])


def largest_peak_near(signal, frequency_hz: float, half_width_hz: float) -> float:
    """Frequency [Hz] of the largest PSPlot amplitude within ±``half_width_hz`` of ``frequency_hz``."""
    frequency, amplitude = amplitude_spectrum(signal)
    keep = np.abs(frequency - frequency_hz) <= half_width_hz
    if not np.any(keep):
        raise ValueError(f"no DFT bin within {half_width_hz:g} Hz of {frequency_hz:g} Hz")
    return float(frequency[keep][np.argmax(amplitude[keep])])


def psplot_test_signal(frequencies_hz, *, amplitude: float = 10.0, pi: float = 3.14159,
                       step_s: float = 0.0002, n_samples: int = THESIS_N_SAMPLES) -> np.ndarray:
    """The Appendix A "PSPlot Input Signal Code": the sum of ``amplitude``·sin(2·pi·f·T) for
    each of ``frequencies_hz``, with the program's ``pi`` = 3.14159 and T = 0, 0.0002, … s
    (T is advanced after each sample); ``n_samples`` values."""
    time_s = step_s * np.arange(n_samples)
    return sum(amplitude * np.sin(2 * pi * f * time_s) for f in frequencies_hz)


def spectral_peaks(signal, *, low_hz: float, high_hz: float, relative_height: float = 0.05) -> list[float]:
    """Frequencies [Hz] of the local maxima of the PSPlot amplitude in [low_hz, high_hz]
    that reach ``relative_height`` of the largest amplitude there."""

    frequency, amplitude = amplitude_spectrum(signal)
    bins, _ = find_peaks(amplitude)
    inside = bins[(frequency[bins] >= low_hz) & (frequency[bins] <= high_hz)]
    if inside.size == 0:
        return []
    top = np.max(amplitude[inside])
    return [float(frequency[k]) for k in inside if amplitude[k] >= relative_height * top]


def increases_at(signal, baseline, frequencies_hz) -> list[tuple[float, float]]:
    """``[(f, |X(f)| − |X_base(f)|)]`` [Hz, in] at the DFT bins of ``frequencies_hz``: the
    increase of one case's amplitude over a baseline case's (Figures 38, 52)."""
    frequency, amplitude = amplitude_spectrum(signal)
    _, base = amplitude_spectrum(baseline)
    bins = np.rint(np.asarray(frequencies_hz, float) * THESIS_N_SAMPLES / THESIS_SAMPLE_RATE_HZ).astype(int)
    return [(float(frequency[k]), float(amplitude[k] - base[k])) for k in bins]
