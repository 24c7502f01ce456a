"""Tests of thesis_repro.spectral on signals whose spectrum is known."""

from __future__ import annotations

import gzip
import math

import numpy as np
import pytest

from helpers import DATA
from thesis_repro.spectral import (
    BandStatistics,
    amplitude_spectrum,
    band_bins,
    band_peaks,
    band_statistics,
    case_statistics,
    frequency_resolution_hz,
)

N = 4096
FS = 5000.0
DF = FS / N  # 1.220703125 Hz


def tone(k: float, amplitude: float = 1.0, phase: float = 0.0, n: int = N) -> np.ndarray:
    """amplitude * sin(2 pi k t/N + phase), i.e. a sine sitting on bin k (if k is an integer)."""
    return amplitude * np.sin(2.0 * np.pi * k * np.arange(n) / n + phase)


def quickbasic_pscheck_signal(n_points: int = 4096) -> np.ndarray:
    """The PSPlot check signal of Appendix A ("PSPlot Input Signal Code"), as QuickBASIC made it.

    Single precision throughout (QuickBASIC's default): pi = 3.14159, T accumulated as
    ``T = T + .0002`` after the samples are evaluated, components summed in the order
    A (20 Hz) + B (100 Hz) + D (60 Hz) + E (140 Hz) + F (180 Hz), each of amplitude 10.
    """
    f32 = np.float32
    two_pi = f32(2) * f32(3.14159)
    t = f32(0)
    out = np.empty(n_points, dtype=np.float32)
    for i in range(n_points):
        a, b, d, e, f = (f32(10) * np.sin(two_pi * f32(hz) * t) for hz in (20, 100, 60, 140, 180))
        t = f32(t + f32(0.0002))
        out[i] = f32(f32(f32(f32(a + b) + d) + e) + f)
    return out


# ---------------------------------------------------------------------------------------------
# (a) the thesis's own check of PSPlot
# ---------------------------------------------------------------------------------------------


def test_quickbasic_check_signal_peaks_at_its_components():
    x = quickbasic_pscheck_signal()
    assert x.shape == (4096,)
    components_hz = [20.0, 60.0, 100.0, 140.0, 180.0]

    peaks = band_peaks(x, band_hz=(0.0, 200.0))

    assert len(peaks) == len(components_hz)  # no spurious peaks above 1 % of the band max
    freqs = [f for f, _ in peaks]
    assert freqs == sorted(freqs)
    for (f_peak, amp), f_true in zip(peaks, components_hz, strict=True):
        assert abs(f_peak - f_true) <= 0.6, (f_peak, f_true)
        # an off-bin sine of amplitude 10 gives at most 10 N / 2 and, being within df/2 of a
        # bin, at least 10 N / 2 * sinc(1/2) = 10 N / pi (interference moves this a little)
        assert 0.6 * 10 * N / np.pi < amp <= 1.2 * 10 * N / 2


# ---------------------------------------------------------------------------------------------
# (b) amplitude_spectrum on exact-bin signals
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("k", [1, 123, 200, 451, 1000, N // 2 - 1])
@pytest.mark.parametrize("amplitude", [1.0, 0.0017])
def test_sine_on_bin_has_amplitude_a_n_over_2(k, amplitude):
    freqs, amps = amplitude_spectrum(tone(k, amplitude, phase=0.3))

    assert freqs.shape == amps.shape == (N // 2 + 1,)
    expected = amplitude * N / 2
    assert amps[k] == pytest.approx(expected, rel=1e-9)
    others = np.delete(amps, k)
    assert np.max(others) < 1e-9 * expected
    assert freqs[k] == pytest.approx(k * DF, rel=1e-15)


def test_spectrum_frequencies_and_dc():
    freqs, amps = amplitude_spectrum(np.full(N, 0.25))
    assert freqs[0] == 0.0
    assert freqs[-1] == pytest.approx(FS / 2, rel=1e-15)
    np.testing.assert_allclose(np.diff(freqs), DF, rtol=1e-12)
    assert amps[0] == pytest.approx(0.25 * N, rel=1e-12)  # no 1/N, no mean removal
    assert np.max(amps[1:]) < 1e-9


def test_spectrum_is_computed_in_float64_for_float32_input():
    x32 = (tone(200, 1e-3) + tone(321.4, 3e-4)).astype(np.float32)
    freqs, amps = amplitude_spectrum(x32)
    assert freqs.dtype == np.float64 and amps.dtype == np.float64
    _, amps_ref = amplitude_spectrum(x32.astype(np.float64))
    np.testing.assert_array_equal(amps, amps_ref)
    # a float32 transform would be ~1e-7 relative off; the float64 one agrees to ~1e-15
    ref = np.abs(np.fft.fft(x32.astype(np.float64)))[: N // 2 + 1]
    np.testing.assert_allclose(amps, ref, rtol=1e-12, atol=1e-15)


def test_spectrum_honours_sample_rate():
    freqs, _ = amplitude_spectrum(np.zeros(8), sample_rate_hz=80.0)
    np.testing.assert_allclose(freqs, [0.0, 10.0, 20.0, 30.0, 40.0])
    assert frequency_resolution_hz() == pytest.approx(1.220703125, rel=1e-15)


# ---------------------------------------------------------------------------------------------
# (c) band bins
# ---------------------------------------------------------------------------------------------


def test_band_bins_thesis_defaults():
    assert band_bins() == (123, 451)
    assert band_bins(4096, 5000.0, (150.0, 550.0), "psplot") == (123, 451)
    assert band_bins(convention="inclusive") == (123, 450)
    # 150.15 Hz .. 550.54 Hz: the PSPlot band runs one bin past 550 Hz
    assert 123 * DF == pytest.approx(150.146, abs=1e-3)
    assert 451 * DF == pytest.approx(550.537, abs=1e-3)
    assert 450 * DF < 550.0 < 451 * DF


def test_band_bins_edges_on_bin_frequencies():
    # band edges exactly on bins 100 and 200: both conventions keep both edges
    band = (100 * DF, 200 * DF)
    assert band_bins(band_hz=band) == (100, 200)
    assert band_bins(band_hz=band, convention="inclusive") == (100, 200)
    # whole spectrum
    assert band_bins(band_hz=(0.0, FS / 2)) == (0, N // 2)
    assert band_bins(n_samples=8, sample_rate_hz=80.0, band_hz=(15.0, 25.0)) == (2, 3)
    assert band_bins(8, 80.0, (15.0, 25.0), "inclusive") == (2, 2)


# ---------------------------------------------------------------------------------------------
# (d) band statistics against analytic values
# ---------------------------------------------------------------------------------------------


def test_band_statistics_two_tones_analytic():
    a1, a2 = 3e-4, 1.1e-3  # inch
    x = tone(200, a1, 0.1) + tone(400, a2, 1.3)
    # energy outside the band must not count: DC, bin 100 (122 Hz), bin 600 (732 Hz)
    x = x - 5e-4 + tone(100, 7e-3) + tone(600, 9e-3, 0.7)

    stats = band_statistics(x)

    assert isinstance(stats, BandStatistics)
    assert (stats.k_lo, stats.k_hi) == (123, 451)
    assert stats.sum == pytest.approx((a1 + a2) * N / 2, rel=1e-9)
    assert stats.max == pytest.approx(a2 * N / 2, rel=1e-9)


def test_band_statistics_edge_bins_follow_the_convention():
    a_edge = 2e-3
    x = tone(451, a_edge) + tone(122, 5e-3) + tone(300, 1e-3)
    psplot = band_statistics(x)
    inclusive = band_statistics(x, convention="inclusive")
    # bin 451 (550.54 Hz) is in the PSPlot band, not in the inclusive one; bin 122 in neither
    assert psplot.sum == pytest.approx((a_edge + 1e-3) * N / 2, rel=1e-9)
    assert psplot.max == pytest.approx(a_edge * N / 2, rel=1e-9)
    assert inclusive.sum == pytest.approx(1e-3 * N / 2, rel=1e-9)
    assert inclusive.max == pytest.approx(1e-3 * N / 2, rel=1e-9)


def test_band_statistics_is_frozen():
    stats = band_statistics(tone(200))
    with pytest.raises(AttributeError):
        stats.sum = 0.0  # type: ignore[misc]


@pytest.mark.parametrize("length", [4095, 4097, 8192, 2048])
def test_band_statistics_requires_exactly_n_samples(length):
    with pytest.raises(ValueError, match="n_samples = 4096"):
        band_statistics(np.zeros(length))
    with pytest.raises(ValueError, match="n_samples"):
        band_peaks(np.zeros(length))


def test_band_statistics_other_length_when_asked():
    x = tone(100, 1.0, n=1024)
    stats = band_statistics(x, n_samples=1024, band_hz=(0.0, FS / 2))
    assert stats.max == pytest.approx(512.0, rel=1e-9)


def test_band_peaks_finds_tones_in_band_only():
    x = tone(150, 1e-3) + tone(250, 4e-3) + tone(350, 2e-3) + tone(100, 9e-3) + tone(500, 9e-3)
    peaks = band_peaks(x)
    assert [round(f / DF) for f, _ in peaks] == [150, 250, 350]
    np.testing.assert_allclose([a for _, a in peaks], np.array([1e-3, 4e-3, 2e-3]) * N / 2)
    # the relative threshold drops the small one
    assert [round(f / DF) for f, _ in band_peaks(x, min_relative_height=0.3)] == [250, 350]
    assert band_peaks(np.zeros(N)) == []


def test_band_peaks_on_band_edge_bins():
    # tones on the first (123) and last (451) PSPlot band bins are peaks of the spectrum and
    # must be reported although a peak search restricted to the band slice would miss them
    x = tone(123, 1e-3) + tone(451, 2e-3) + tone(300, 3e-3)
    assert [round(f / DF) for f, _ in band_peaks(x)] == [123, 300, 451]
    assert [round(f / DF) for f, _ in band_peaks(x, convention="inclusive")] == [123, 300]


# ---------------------------------------------------------------------------------------------
# (e) bad parameters
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"convention": "matlab"}, "convention"),
        ({"convention": None}, "convention"),
        ({"n_samples": 4000}, "n_samples"),
        ({"n_samples": 0}, "n_samples"),
        ({"n_samples": 4096.0}, "n_samples"),
        ({"sample_rate_hz": 0.0}, "sample_rate_hz"),
        ({"sample_rate_hz": float("nan")}, "sample_rate_hz"),
        ({"band_hz": (550.0, 150.0)}, "band_hz"),
        ({"band_hz": (300.0, 300.0)}, "band_hz"),
        ({"band_hz": (-1.0, 550.0)}, "band_hz"),
        ({"band_hz": (150.0, 2600.0)}, "band_hz"),
        ({"band_hz": (150.0,)}, "band_hz"),
        ({"band_hz": (150.2, 150.9), "convention": "inclusive"}, "band_hz"),  # no bin inside
    ],
)
def test_band_bins_rejects_bad_parameters(kwargs, name):
    with pytest.raises(ValueError, match=name):
        band_bins(**kwargs)
    with pytest.raises(ValueError, match=name):
        band_statistics(np.zeros(N), **kwargs)


def test_error_messages_list_allowed_values():
    with pytest.raises(ValueError, match="'psplot', 'inclusive'"):
        band_bins(convention="PSPLOT")
    with pytest.raises(ValueError, match="power of two"):
        band_bins(n_samples=3000)
    with pytest.raises(ValueError, match=r"\[0, 2500\] Hz"):
        band_bins(band_hz=(0.0, 3000.0))


@pytest.mark.parametrize(
    "x, what",
    [
        (np.zeros((N, 2)), "one-dimensional"),
        (np.array([]), "empty"),
        (np.full(N, np.nan), "non-finite"),
        (np.zeros(N, dtype=complex), "real"),
    ],
)
def test_bad_signals_rejected(x, what):
    with pytest.raises(ValueError, match=what):
        band_statistics(x)


@pytest.mark.parametrize("rel", [-0.1, 1.5, float("nan")])
def test_band_peaks_rejects_bad_threshold(rel):
    with pytest.raises(ValueError, match="min_relative_height"):
        band_peaks(tone(200), min_relative_height=rel)


# ---------------------------------------------------------------------------------------------
# (f) case_statistics on an xarray Dataset in our NetCDF layout
# ---------------------------------------------------------------------------------------------


def synthetic_case(n_time: int = N, point_order=None):
    import xarray as xr  # a dependency of the package: never skipped
    rng = np.random.default_rng(1997)
    points = np.arange(1, 20) if point_order is None else np.asarray(point_order)
    # each point gets its own spectrum, so selecting the wrong point changes the numbers
    columns = [
        1e-4 * p * tone(150 + 11 * p, n=n_time) + 1e-5 * rng.standard_normal(n_time) - 5e-4
        for p in points
    ]
    displacement = np.stack(columns, axis=1).astype(np.float32)  # inch, single precision
    time = 0.7 + 200e-6 * np.arange(1, n_time + 1)  # s; not used by the PSPlot convention
    ds = xr.Dataset(
        {"displacement": (("sample", "point"), displacement, {"units": "in"})},
        coords={"time": time, "point": points},
    )
    return ds, displacement, points


def test_case_statistics_matches_band_statistics_on_raw_arrays():
    ds, displacement, points = synthetic_case()
    result = case_statistics(ds)

    assert list(result) == ["sum_10", "max_10", "sum_19", "max_19"]
    for p in (10, 19):
        raw = displacement[:, list(points).index(p)]
        stats = band_statistics(raw)
        assert result[f"sum_{p}"] == stats.sum
        assert result[f"max_{p}"] == stats.max
        assert isinstance(result[f"sum_{p}"], float)


def test_case_statistics_selects_points_by_label_not_position():
    order = np.arange(19, 0, -1)  # point coordinate stored in reverse order
    ds, displacement, _ = synthetic_case(point_order=order)
    result = case_statistics(ds, points=(10, 19))
    column_of_point_10 = int(np.flatnonzero(order == 10)[0])
    assert result["sum_10"] == band_statistics(displacement[:, column_of_point_10]).sum
    assert result["sum_19"] == band_statistics(displacement[:, 0]).sum
    assert result["sum_10"] != band_statistics(displacement[:, 10]).sum


def test_case_statistics_passes_parameters_and_rejects_bad_input():
    ds, displacement, _ = synthetic_case()
    inclusive = case_statistics(ds, points=(3,), convention="inclusive", band_hz=(100, 300))
    expected = band_statistics(displacement[:, 2], convention="inclusive", band_hz=(100, 300))
    assert inclusive == {"sum_3": expected.sum, "max_3": expected.max}

    with pytest.raises(ValueError, match="points.*42"):
        case_statistics(ds, points=(10, 42))
    with pytest.raises(ValueError, match="convention"):
        case_statistics(ds, convention="nope")
    short, _, _ = synthetic_case(n_time=4000)
    with pytest.raises(ValueError, match="n_samples = 4096"):
        case_statistics(short)


# ---------------------------------------------------------------------------------------------
# Golden data: output of the original Fortran program against a published table
# ---------------------------------------------------------------------------------------------

_REFERENCE_FILE = "flywheel_7.50x1_5000rpm_tskip0.7.dat.gz"


def test_flywheel_2_at_5000_rpm_reproduces_published_statistics():
    """Flywheel Design 2 (7.50 in x 1 in), 5000 RPM, T_skip = 0.7 s: the thesis's table row
    (sum 10th, max 10th, sum 19th, max 19th) = 1.856941, 0.167891, 3.682286, 0.259111
    to ~1e-5 relative."""
    path = DATA / _REFERENCE_FILE  # the original program's output (as in shared/reference)
    with gzip.open(path, "rt") as fh:
        data = np.loadtxt(fh, skiprows=1)  # T, Y(19) = point 10, Y(37) = point 19, ...
    assert data.shape == (4096, 5)
    published = {"sum_10": 1.856941, "max_10": 0.167891, "sum_19": 3.682286, "max_19": 0.259111}
    for p, column in ((10, 1), (19, 2)):
        stats = band_statistics(data[:, column])
        assert stats.sum == pytest.approx(published[f"sum_{p}"], rel=1e-5)
        assert stats.max == pytest.approx(published[f"max_{p}"], rel=1e-5)
    # the inclusive band (without bin 451) is measurably different: the convention matters
    inclusive = band_statistics(data[:, 2], convention="inclusive")
    assert not math.isclose(inclusive.sum, published["sum_19"], rel_tol=1e-5)
