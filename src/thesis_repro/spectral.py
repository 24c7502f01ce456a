"""Spectral statistics of the thesis, reproducing the FFT convention of "PSPlot".

Pope (1997), Chapter Four, compares damper designs by two statistics of the FFT amplitude of
the displacement of mass points 10 and 19 in the "problem band" 150-550 Hz:

* ``sum`` -- the sum of the FFT amplitudes of the band bins,
* ``max`` -- the largest FFT amplitude of the band bins.

The convention that reproduces the published tables to all printed digits (see
``docs/reproduction-notes.md#the-fft-convention-of-psplot``) is:

* exactly 4096 consecutive output samples; the sample rate is *taken* as 5000 Hz (one sample
  every 200 RK4 steps of 1 us); the printed (drifting) time column is not used;
* amplitude = plain ``|X_k|`` of the DFT ``X_k = sum_n x_n exp(-2 pi i k n / N)``: no 1/N
  scaling, no window, no mean removal, one-sided ``k = 0 .. N/2``;
* band = bins ``k = ceil(f_lo/df) .. ceil(f_hi/df)`` inclusive with ``df = fs/N``, i.e.
  ``k = 123 .. 451`` = 150.15-550.54 Hz for the defaults (one bin past 550 Hz).

Units: frequencies in Hz, sample rates in Hz (samples per second). FFT amplitudes carry the
unit of the signal (inch for the displacements of the thesis) -- they are *not* divided by N,
so a sine of amplitude ``A`` exactly on bin ``k`` has ``|X_k| = A N / 2``.

Every parameter (N, fs, band, convention) is a keyword argument whose default is the thesis's
value; this module holds no other hidden constants.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.signal import find_peaks

__all__ = [
    "THESIS_N_SAMPLES",
    "THESIS_SAMPLE_RATE_HZ",
    "THESIS_BAND_HZ",
    "THESIS_POINTS",
    "BAND_CONVENTIONS",
    "BandStatistics",
    "frequency_resolution_hz",
    "amplitude_spectrum",
    "band_bins",
    "band_statistics",
    "band_peaks",
    "case_statistics",
    "WindowAnalysis",
    "window_analysis",
    "file_window_analysis",
    "window_statistics",
]

#: Number of samples per FFT in the thesis (PSPlot's maximum, a power of two).
THESIS_N_SAMPLES: int = 4096
#: Sample rate assumed by the PSPlot convention, Hz (one sample every 200 us of RK4 time).
THESIS_SAMPLE_RATE_HZ: float = 5000.0
#: The thesis's "problem frequency band" for the statistics, Hz (lower, upper).
THESIS_BAND_HZ: tuple[float, float] = (150.0, 550.0)
#: The two monitored mass points (numbered from 1).
THESIS_POINTS: tuple[int, int] = (10, 19)

#: Allowed values of the ``convention`` argument of :func:`band_bins` and friends.
#:
#: * ``"psplot"``: ``k_lo = ceil(f_lo/df)``, ``k_hi = ceil(f_hi/df)`` -- what reproduces the
#:   thesis (the last bin may lie up to one ``df`` above ``f_hi``);
#: * ``"inclusive"``: ``k_lo = ceil(f_lo/df)``, ``k_hi = floor(f_hi/df)`` -- exactly the bins
#:   whose frequency lies inside ``[f_lo, f_hi]``.
BAND_CONVENTIONS: tuple[str, ...] = ("psplot", "inclusive")

# A bin position f/df within this distance of an integer is taken as that integer, so that a
# band edge lying exactly on a bin frequency is not pushed to the next bin by rounding error.
_BIN_SNAP_TOLERANCE = 1e-9


@dataclass(frozen=True)
class BandStatistics:
    """The thesis's band statistics of one signal.

    Attributes
    ----------
    sum:
        Sum of the FFT amplitudes ``|X_k|`` over the band bins, in the unit of the signal
        (inch for displacements).
    max:
        Largest FFT amplitude ``|X_k|`` over the band bins, same unit.
    k_lo, k_hi:
        First and last band bin (inclusive), dimensionless bin indices.
    """

    sum: float
    max: float
    k_lo: int
    k_hi: int


# --------------------------------------------------------------------------------------------
# Parameter validation (private helpers)
# --------------------------------------------------------------------------------------------


def _check_n_samples(n_samples: Any) -> int:
    """Return ``n_samples`` as an int, or raise ValueError unless it is a power of two >= 2."""
    try:
        if isinstance(n_samples, bool):
            raise TypeError
        n = operator.index(n_samples)
    except TypeError:
        raise ValueError(
            f"n_samples must be an integer power of two (e.g. 1024, 2048, 4096), "
            f"got {n_samples!r}"
        ) from None
    if n < 2 or n & (n - 1) != 0:
        raise ValueError(
            f"n_samples must be a power of two >= 2 (e.g. 1024, 2048, 4096), got {n}"
        )
    return n


def _check_sample_rate(sample_rate_hz: Any) -> float:
    """Return ``sample_rate_hz`` as a float, or raise ValueError unless finite and > 0."""
    try:
        fs = float(sample_rate_hz)
    except (TypeError, ValueError):
        fs = math.nan
    if not (math.isfinite(fs) and fs > 0.0):
        raise ValueError(
            f"sample_rate_hz must be a finite number > 0 (Hz), got {sample_rate_hz!r}"
        )
    return fs


def _check_convention(convention: Any) -> str:
    """Return ``convention`` or raise ValueError unless it is one of BAND_CONVENTIONS."""
    if not isinstance(convention, str) or convention not in BAND_CONVENTIONS:
        raise ValueError(
            f"convention must be one of {', '.join(map(repr, BAND_CONVENTIONS))}, "
            f"got {convention!r}"
        )
    return convention


def _check_band(band_hz: Any, nyquist_hz: float) -> tuple[float, float]:
    """Return ``band_hz`` as (f_lo, f_hi) in Hz, or raise ValueError.

    Requires two finite numbers with ``0 <= f_lo < f_hi <= nyquist_hz``.
    """
    try:
        f_lo, f_hi = (float(f) for f in band_hz)
    except (TypeError, ValueError):
        raise ValueError(
            f"band_hz must be a pair (f_lo, f_hi) of frequencies in Hz with "
            f"0 <= f_lo < f_hi <= Nyquist = {nyquist_hz:g} Hz, got {band_hz!r}"
        ) from None
    if not (math.isfinite(f_lo) and math.isfinite(f_hi)):
        raise ValueError(f"band_hz must hold finite frequencies in Hz, got {band_hz!r}")
    if f_lo >= f_hi:
        raise ValueError(
            f"band_hz must have f_lo < f_hi, got f_lo = {f_lo:g} Hz >= f_hi = {f_hi:g} Hz"
        )
    if f_lo < 0.0 or f_hi > nyquist_hz:
        raise ValueError(
            f"band_hz must lie within [0, Nyquist] = [0, {nyquist_hz:g}] Hz, "
            f"got ({f_lo:g}, {f_hi:g}) Hz"
        )
    return f_lo, f_hi


def _as_real_signal(x: Any, name: str = "x") -> np.ndarray:
    """Return ``x`` as a 1-D, finite, float64 array, or raise ValueError."""
    arr = np.asarray(x)
    if np.iscomplexobj(arr):
        raise ValueError(f"{name} must be a real signal, got complex dtype {arr.dtype}")
    if arr.dtype.kind not in "biuf":
        raise ValueError(f"{name} must be a real numeric signal, got dtype {arr.dtype}")
    arr = arr.astype(np.float64, copy=False)
    if arr.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {arr.shape}")
    if arr.size == 0:
        raise ValueError(f"{name} must not be empty")
    if not np.all(np.isfinite(arr)):
        n_bad = int(np.count_nonzero(~np.isfinite(arr)))
        raise ValueError(f"{name} contains {n_bad} non-finite value(s) (NaN or Inf)")
    return arr


def _check_length(x: np.ndarray, n_samples: int, name: str = "x") -> None:
    """Raise ValueError unless ``x`` has exactly ``n_samples`` samples (no pad/truncate)."""
    if x.shape[0] != n_samples:
        raise ValueError(
            f"{name} must have exactly n_samples = {n_samples} samples (the thesis used "
            f"{THESIS_N_SAMPLES}), got {x.shape[0]}; select the window before calling, "
            f"this function neither pads nor truncates"
        )


def _bin_position(f_hz: float, n_samples: int, sample_rate_hz: float) -> float:
    """Return ``f_hz / df`` (dimensionless), snapped to an integer when within tolerance."""
    pos = f_hz * n_samples / sample_rate_hz
    nearest = round(pos)
    if abs(pos - nearest) <= _BIN_SNAP_TOLERANCE * max(1.0, abs(pos)):
        return float(nearest)
    return pos


# --------------------------------------------------------------------------------------------
# Public API
# --------------------------------------------------------------------------------------------


def frequency_resolution_hz(
    n_samples: int = THESIS_N_SAMPLES, sample_rate_hz: float = THESIS_SAMPLE_RATE_HZ
) -> float:
    """Return the DFT bin spacing ``df = sample_rate_hz / n_samples``, in Hz.

    For the thesis defaults (4096 samples at 5000 Hz) ``df = 1.220703125`` Hz.

    Parameters
    ----------
    n_samples:
        Number of samples of the transform (dimensionless, >= 1).
    sample_rate_hz:
        Sample rate in Hz (> 0).
    """
    n = operator.index(n_samples)
    if n < 1:
        raise ValueError(f"n_samples must be >= 1, got {n}")
    return _check_sample_rate(sample_rate_hz) / n


def amplitude_spectrum(
    x: Sequence[float] | np.ndarray, sample_rate_hz: float = THESIS_SAMPLE_RATE_HZ
) -> tuple[np.ndarray, np.ndarray]:
    """One-sided plain DFT amplitude ``|X_k|`` of a real signal (PSPlot convention).

    ``X_k = sum_{n=0}^{N-1} x_n exp(-2 pi i k n / N)``; no 1/N scaling, no window, no mean
    removal. The transform is computed in float64 whatever the dtype of ``x``.

    Parameters
    ----------
    x:
        Real 1-D signal of N samples (any length >= 1; the thesis used N = 4096), in any unit
        (inch for the thesis displacements). Must be finite.
    sample_rate_hz:
        Sample rate in Hz used to label the bins (the thesis assumed 5000 Hz).

    Returns
    -------
    frequencies_hz:
        ``k * sample_rate_hz / N`` for ``k = 0 .. N // 2``, in Hz (float64).
    amplitudes:
        ``|X_k|`` for the same ``k``, in the unit of ``x`` (float64). A sine of amplitude A
        exactly on bin ``0 < k < N/2`` gives ``A * N / 2``; a constant c gives ``|X_0| = c N``.

    Raises
    ------
    ValueError
        If ``x`` is not a finite, real, non-empty 1-D array, or ``sample_rate_hz`` is not > 0.
    """
    fs = _check_sample_rate(sample_rate_hz)
    signal = _as_real_signal(x)
    n = signal.shape[0]
    amplitudes = np.abs(np.fft.rfft(signal))
    frequencies_hz = np.arange(amplitudes.shape[0], dtype=np.float64) * (fs / n)
    return frequencies_hz, amplitudes


def band_bins(
    n_samples: int = THESIS_N_SAMPLES,
    sample_rate_hz: float = THESIS_SAMPLE_RATE_HZ,
    band_hz: tuple[float, float] = THESIS_BAND_HZ,
    convention: str = "psplot",
) -> tuple[int, int]:
    """First and last DFT bin (inclusive) of a frequency band.

    With ``df = sample_rate_hz / n_samples`` (Hz):

    * ``convention="psplot"`` (the thesis): ``k_lo = ceil(f_lo/df)``, ``k_hi = ceil(f_hi/df)``.
      Defaults give ``(123, 451)`` = 150.15-550.54 Hz, one bin past 550 Hz.
    * ``convention="inclusive"``: ``k_lo = ceil(f_lo/df)``, ``k_hi = floor(f_hi/df)``, i.e.
      every bin whose frequency lies in ``[f_lo, f_hi]``. Defaults give ``(123, 450)``.

    A band edge lying on a bin frequency (to 1e-9 relative) counts as on that bin.

    Parameters
    ----------
    n_samples:
        Transform length, a power of two >= 2 (dimensionless; thesis: 4096).
    sample_rate_hz:
        Sample rate in Hz (> 0; thesis: 5000 Hz).
    band_hz:
        ``(f_lo, f_hi)`` in Hz with ``0 <= f_lo < f_hi <= sample_rate_hz / 2``
        (thesis: 150-550 Hz).
    convention:
        ``"psplot"`` or ``"inclusive"`` (see above).

    Returns
    -------
    (k_lo, k_hi):
        Inclusive bin indices (dimensionless) with ``0 <= k_lo <= k_hi <= n_samples // 2``.

    Raises
    ------
    ValueError
        For an unknown convention, a non-power-of-two ``n_samples``, a non-positive sample
        rate, ``f_lo >= f_hi``, a band outside ``[0, Nyquist]``, or (``"inclusive"``) a band
        too narrow to contain any bin. The message names the offending parameter.
    """
    convention = _check_convention(convention)
    n = _check_n_samples(n_samples)
    fs = _check_sample_rate(sample_rate_hz)
    f_lo, f_hi = _check_band(band_hz, nyquist_hz=fs / 2.0)

    k_lo = math.ceil(_bin_position(f_lo, n, fs))
    hi_pos = _bin_position(f_hi, n, fs)
    k_hi = math.ceil(hi_pos) if convention == "psplot" else math.floor(hi_pos)
    k_hi = min(k_hi, n // 2)
    if k_lo > k_hi:
        raise ValueError(
            f"band_hz = ({f_lo:g}, {f_hi:g}) Hz contains no DFT bin under convention "
            f"{convention!r} (bin spacing df = {fs / n:g} Hz); widen the band"
        )
    return k_lo, k_hi


def band_statistics(
    x: Sequence[float] | np.ndarray,
    n_samples: int = THESIS_N_SAMPLES,
    sample_rate_hz: float = THESIS_SAMPLE_RATE_HZ,
    band_hz: tuple[float, float] = THESIS_BAND_HZ,
    convention: str = "psplot",
) -> BandStatistics:
    """The thesis's "sum" and "max" of the FFT amplitude over a band, for one signal.

    ``sum = sum_{k=k_lo}^{k_hi} |X_k|`` and ``max = max_{k_lo<=k<=k_hi} |X_k|`` with ``|X_k|``
    from :func:`amplitude_spectrum` and ``(k_lo, k_hi)`` from :func:`band_bins`.

    Parameters
    ----------
    x:
        Real 1-D signal of exactly ``n_samples`` samples (inch for the thesis displacements).
        It is neither padded nor truncated: pass the 4096-sample window yourself.
    n_samples:
        Required number of samples, a power of two (thesis: 4096).
    sample_rate_hz:
        Sample rate in Hz (thesis: 5000 Hz, whatever the time column says).
    band_hz:
        ``(f_lo, f_hi)`` in Hz (thesis: 150-550 Hz).
    convention:
        Band-edge convention, ``"psplot"`` (thesis) or ``"inclusive"``; see :func:`band_bins`.

    Returns
    -------
    BandStatistics
        ``sum`` and ``max`` in the unit of ``x`` (not divided by N), plus ``k_lo``, ``k_hi``.

    Raises
    ------
    ValueError
        If ``x`` does not have exactly ``n_samples`` finite real samples, or for any invalid
        parameter (see :func:`band_bins`).
    """
    k_lo, k_hi = band_bins(n_samples, sample_rate_hz, band_hz, convention)
    signal = _as_real_signal(x)
    _check_length(signal, n_samples)
    _, amplitudes = amplitude_spectrum(signal, sample_rate_hz)
    in_band = amplitudes[k_lo : k_hi + 1]
    return BandStatistics(
        sum=float(np.sum(in_band)), max=float(np.max(in_band)), k_lo=k_lo, k_hi=k_hi
    )


def band_peaks(
    x: Sequence[float] | np.ndarray,
    n_samples: int = THESIS_N_SAMPLES,
    sample_rate_hz: float = THESIS_SAMPLE_RATE_HZ,
    band_hz: tuple[float, float] = THESIS_BAND_HZ,
    convention: str = "psplot",
    min_relative_height: float = 0.01,
) -> list[tuple[float, float]]:
    """Local maxima of the FFT amplitude inside a band, as in the peak tables 6 and 10.

    A peak is a bin ``k`` in ``[k_lo, k_hi]`` whose amplitude is a local maximum of the whole
    one-sided spectrum (:func:`scipy.signal.find_peaks`; a flat top counts once, at its middle
    bin) and at least ``min_relative_height`` times the largest amplitude in the band. Because
    neighbours outside the band are used, a peak on a band-edge bin is found; bins ``0`` and
    ``N/2`` (the ends of the spectrum) can never be peaks. Frequencies are bin frequencies
    ``k * df`` (no interpolation), so they are accurate to ``+-df/2`` (0.61 Hz for the thesis).

    Parameters
    ----------
    x:
        Real 1-D signal of exactly ``n_samples`` samples (inch for the thesis displacements).
    n_samples:
        Required number of samples, a power of two (thesis: 4096).
    sample_rate_hz:
        Sample rate in Hz (thesis: 5000 Hz).
    band_hz:
        ``(f_lo, f_hi)`` in Hz (thesis: 150-550 Hz).
    convention:
        Band-edge convention, ``"psplot"`` or ``"inclusive"``; see :func:`band_bins`.
    min_relative_height:
        Dimensionless threshold in ``[0, 1]``: only peaks with amplitude
        ``>= min_relative_height * max(|X_k| in band)`` are kept. The default 0.01 (1 %)
        discards round-off ripple and the interference ripple of strong leakage skirts;
        0 keeps every local maximum.

    Returns
    -------
    list of (frequency_hz, amplitude)
        In increasing frequency; frequency in Hz, amplitude ``|X_k|`` in the unit of ``x``.
        Empty if the band has no local maximum (e.g. an all-zero signal).

    Raises
    ------
    ValueError
        If ``x`` does not have exactly ``n_samples`` finite real samples, if
        ``min_relative_height`` is outside ``[0, 1]``, or for an invalid band parameter.
    """
    k_lo, k_hi = band_bins(n_samples, sample_rate_hz, band_hz, convention)
    try:
        rel = float(min_relative_height)
    except (TypeError, ValueError):
        rel = math.nan
    if not (0.0 <= rel <= 1.0):
        raise ValueError(
            f"min_relative_height must be a number in [0, 1] (fraction of the band maximum), "
            f"got {min_relative_height!r}"
        )
    signal = _as_real_signal(x)
    _check_length(signal, n_samples)
    frequencies_hz, amplitudes = amplitude_spectrum(signal, sample_rate_hz)

    band_max = float(np.max(amplitudes[k_lo : k_hi + 1]))
    peak_bins, _ = find_peaks(amplitudes, height=rel * band_max)
    peak_bins = peak_bins[(peak_bins >= k_lo) & (peak_bins <= k_hi)]
    return [(float(frequencies_hz[k]), float(amplitudes[k])) for k in peak_bins]


def case_statistics(
    dataset: Any,
    points: Iterable[int] = THESIS_POINTS,
    n_samples: int = THESIS_N_SAMPLES,
    sample_rate_hz: float = THESIS_SAMPLE_RATE_HZ,
    band_hz: tuple[float, float] = THESIS_BAND_HZ,
    convention: str = "psplot",
    variable: str = "displacement",
) -> dict[str, float]:
    """Band statistics of the displacement of selected mass points of one simulated case.

    Parameters
    ----------
    dataset:
        An :class:`xarray.Dataset` (duck-typed: anything with
        ``dataset[variable].sel(point=p).values``) holding ``variable`` with dims
        ``("sample", "point")`` and an integer ``point`` coordinate numbering mass points from 1.
        Displacement in inch, one sample every 200 us of RK4 time. The time coordinate is not
        used: the PSPlot convention assumes ``sample_rate_hz``. The ``sample`` dimension must
        hold exactly ``n_samples`` samples (the analysis window).
    points:
        Mass-point numbers (the ``point`` coordinate *labels*, not positions; thesis: 10, 19).
    n_samples:
        Required number of time samples, a power of two (thesis: 4096).
    sample_rate_hz:
        Assumed sample rate in Hz (thesis: 5000 Hz).
    band_hz:
        ``(f_lo, f_hi)`` in Hz (thesis: 150-550 Hz).
    convention:
        Band-edge convention, ``"psplot"`` or ``"inclusive"``; see :func:`band_bins`.
    variable:
        Name of the data variable to analyse (default ``"displacement"``).

    Returns
    -------
    dict
        ``{"sum_<p>": ..., "max_<p>": ...}`` for each point ``p`` in the given order, as Python
        floats in the unit of the data (inch). E.g. ``{"sum_10", "max_10", "sum_19", "max_19"}``.

    Raises
    ------
    ValueError
        If a point is missing from the dataset, the selection is not 1-D, the window length
        differs from ``n_samples``, or for any invalid band parameter.
    KeyError
        If ``variable`` is not in the dataset.
    """
    points = tuple(points)
    if not points:
        raise ValueError("points must name at least one mass point (e.g. (10, 19))")
    band_bins(n_samples, sample_rate_hz, band_hz, convention)  # validate parameters first
    data = dataset[variable]
    result: dict[str, float] = {}
    for point in points:
        try:
            p = operator.index(point)
        except TypeError:
            raise ValueError(
                f"points must be integer mass-point numbers, got {point!r}"
            ) from None
        try:
            values = np.asarray(data.sel(point=p).values)
        except KeyError:
            raise ValueError(
                f"points: mass point {p} is not in the dataset's 'point' coordinate"
                f"{_available_points(dataset)}"
            ) from None
        if values.ndim != 1:
            raise ValueError(
                f"{variable} at point {p} must be 1-D along 'sample', got shape {values.shape}"
            )
        stats = band_statistics(
            values,
            n_samples=n_samples,
            sample_rate_hz=sample_rate_hz,
            band_hz=band_hz,
            convention=convention,
        )
        result[f"sum_{p}"] = stats.sum
        result[f"max_{p}"] = stats.max
    return result


def _available_points(dataset: Any) -> str:
    """Return ' (available: ...)' listing the dataset's point labels, or '' if unknown."""
    try:
        coordinate = dataset["point"]
        labels = np.asarray(coordinate.values if hasattr(coordinate, "values") else coordinate)
        return f" (available: {labels.tolist()})"
    except Exception:  # only for the message; never mask the original problem
        return ""


@dataclass(frozen=True)
class WindowAnalysis:
    """How the band statistics of one output window are computed.

    ``n_samples`` (FFT length N), ``sample_rate_hz`` [Hz] of the window's samples,
    ``band_hz`` [Hz], band-edge ``convention`` and the mass ``points`` analysed.
    """

    n_samples: int
    sample_rate_hz: float
    band_hz: tuple[float, float] = THESIS_BAND_HZ
    convention: str = BAND_CONVENTIONS[0]
    points: tuple[int, ...] = THESIS_POINTS


def window_analysis(n_samples: int, sample_every: int, dt_s: float) -> WindowAnalysis:
    """The analysis of a window of ``n_samples`` samples taken every ``sample_every`` RK4 steps
    of ``dt_s`` seconds: sample rate 1 / (sample_every × dt) [Hz], rounded to 12 significant
    digits (exactly 5000 Hz for the thesis's 200 × 1 µs), the thesis band and points."""
    rate = 1.0 / (sample_every * dt_s)
    return WindowAnalysis(n_samples=int(n_samples), sample_rate_hz=float(f"{rate:.12g}"))


def file_window_analysis(dataset: Any) -> WindowAnalysis:
    """The analysis of a case file's window, from its own attributes ``solver_n_samples``,
    ``solver_sample_every`` and ``solver_dt`` (written with every case file); ValueError
    naming the missing attribute."""
    attrs = dataset.attrs
    missing = [k for k in ("solver_n_samples", "solver_sample_every", "solver_dt") if k not in attrs]
    if missing:
        raise ValueError(f"the file does not record its sampling (attributes {', '.join(missing)} missing)")
    return window_analysis(int(attrs["solver_n_samples"]), int(attrs["solver_sample_every"]),
                           float(attrs["solver_dt"]))


def window_statistics(dataset: Any, analysis: WindowAnalysis) -> dict[str, float]:
    """The band statistics (sum and max of the FFT amplitude, unit of the data: inch) of every
    point of ``analysis`` in a case's window: the one function behind the tables, the tracking
    store and ``thesis-repro stats``."""
    return case_statistics(dataset, points=analysis.points, n_samples=analysis.n_samples,
                           sample_rate_hz=analysis.sample_rate_hz, band_hz=analysis.band_hz,
                           convention=analysis.convention)
