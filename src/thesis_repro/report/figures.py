"""Figures of the report, drawn with matplotlib and returned as inline SVG text.

Each function draws one kind of thesis figure from our data (the caller passes the data)
and returns ``svg`` markup. Published values, where the thesis tabulates them, are overlaid
as open markers. Units: displacement in inch, frequency in Hz, speed in rev/min.
"""

from __future__ import annotations

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

plt.rcParams.update({"svg.fonttype": "none", "font.size": 9, "axes.grid": True, "grid.alpha": 0.3})


def to_svg(figure) -> str:
    """SVG markup of a matplotlib figure (the figure is closed)."""
    buffer = io.StringIO()
    figure.savefig(buffer, format="svg", bbox_inches="tight")
    plt.close(figure)
    text = buffer.getvalue()
    return text[text.index("<svg"):]


def _axes(width=6.4, height=3.2):
    figure, axes = plt.subplots(figsize=(width, height))
    return figure, axes


def line_plot(x, series: dict, xlabel: str, ylabel: str, *, markers: bool = False) -> str:
    """Curves ``series = {label: y}`` over ``x`` (Figures 5, 6, 7, 14, 15)."""
    figure, axes = _axes()
    for label, y in series.items():
        axes.plot(x, y, marker="." if markers else None, linewidth=0.8, label=label)
    axes.set_xlabel(xlabel)
    axes.set_ylabel(ylabel)
    if len(series) > 1:
        axes.legend(fontsize=7)
    return to_svg(figure)


def spectrum_plot(frequency_hz, spectra: dict, *, band_hz=None, xlim=None, ylabel="FFT amplitude (in)") -> str:
    """FFT amplitude spectra ``{label: |X_k|}`` (Figures 13, 16–19); the band is shaded."""
    figure, axes = _axes()
    for label, amplitude in spectra.items():
        axes.plot(frequency_hz, amplitude, linewidth=0.7, label=label)
    if band_hz is not None:
        axes.axvspan(*band_hz, color="tab:orange", alpha=0.08, label="150–550 Hz band")
    if xlim is not None:
        axes.set_xlim(*xlim)
    axes.set_xlabel("frequency (Hz)")
    axes.set_ylabel(ylabel)
    axes.legend(fontsize=7)
    return to_svg(figure)


def peaks_plot(peaks: dict, *, published: dict | None = None, ylabel="FFT amplitude (in)") -> str:
    """Band peaks ``{label: [(f, amplitude), …]}`` as stems (Figures 20, 21, 28, 37, 38, 51, 52).

    ``published`` has the same shape and is drawn as open circles.
    """
    figure, axes = _axes()
    width = 2.0
    labels = list(peaks)
    for index, label in enumerate(labels):
        points = peaks[label]
        if not points:
            continue
        f, a = np.array(points, dtype=float).T
        offset = (index - (len(labels) - 1) / 2) * width
        axes.bar(f + offset, a, width=width, label=label)
    for label, points in (published or {}).items():
        if points:
            f, a = np.array(points, dtype=float).T
            axes.plot(f, a, "o", fillstyle="none", color="black", markersize=5, label=f"{label} (published)")
    axes.set_xlabel("frequency (Hz)")
    axes.set_ylabel(ylabel)
    axes.legend(fontsize=7)
    return to_svg(figure)


def statistic_vs_speed(series: dict, published: dict | None, ylabel: str) -> str:
    """A statistic against engine speed for several designs (Figures 22–27, 29–36, 39–50, 53–56).

    ``series = {label: {rpm: value}}`` are ours (lines), ``published`` the thesis's (open
    markers, same labels).
    """
    figure, axes = _axes()
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for index, (label, values) in enumerate(series.items()):
        colour = colours[index % len(colours)]
        rpm = sorted(r for r, v in values.items() if v is not None and np.isfinite(v))
        axes.plot(rpm, [values[r] for r in rpm], "-", marker=".", color=colour, label=label)
        reference = (published or {}).get(label, {})
        rpm_ref = sorted(reference)
        if rpm_ref:
            axes.plot(rpm_ref, [reference[r] for r in rpm_ref], "o", fillstyle="none", color=colour,
                      markersize=6, label=f"{label} (published)")
    axes.set_xlabel("engine speed (rev/min)")
    axes.set_ylabel(ylabel)
    axes.legend(fontsize=7, ncol=2)
    return to_svg(figure)


def model_schematic(mass, bearing_points, piston_points, element_length) -> str:
    """The 19-point lumped-mass model (Figures 1–2): masses as circles (area ∝ mass),
    bearings as triangles, pistons as arrows, beam elements as a line."""
    n = len(mass)
    x = np.arange(n) * element_length
    figure, axes = _axes(7.0, 2.2)
    axes.plot(x, np.zeros(n), "-", color="grey", linewidth=1, zorder=1)
    axes.scatter(x, np.zeros(n), s=4000 * np.asarray(mass) / np.max(mass) * 0.15, zorder=2,
                 color="tab:blue", edgecolor="black")
    for point in bearing_points:
        axes.plot(x[point - 1], -0.6, marker="^", markersize=10, color="tab:green")
    for point in piston_points:
        axes.annotate("", xy=(x[point - 1], 0.25), xytext=(x[point - 1], 1.0),
                      arrowprops=dict(arrowstyle="->", color="tab:red"))
    for index in range(n):
        axes.text(x[index], -1.1, str(index + 1), ha="center", fontsize=7)
    axes.set_ylim(-1.4, 1.2)
    axes.set_yticks([])
    axes.set_xlabel("position along the shaft (in); ▲ bearing (spring + damper), ↓ connecting-rod force")
    axes.grid(False)
    return to_svg(figure)
