"""Figures of the report, drawn with matplotlib and returned as inline SVG text.

Each function draws one kind of figure from data the caller passes and returns ``svg``
markup. Published values, where the thesis tabulates them, are overlaid as open markers.
Units: displacement and FFT amplitude in inch, frequency in Hz, speed in rev/min, time in s.
Every SVG is drawn with one fixed id salt, so that a redrawn figure is identical; the page
that inlines several figures makes their ids unique (:class:`thesis_repro.report.document.SvgIds`).
"""

from __future__ import annotations

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D

plt.rcParams.update({"svg.fonttype": "none", "font.size": 9, "axes.grid": True, "grid.alpha": 0.3})

COLOURS = plt.rcParams["axes.prop_cycle"].by_key()["color"]
#: The salt of the SVG ids matplotlib derives from a hash (without one it draws random ids).
SVG_HASH_SALT = "thesis-repro"


def to_svg(figure) -> str:
    """SVG markup of a matplotlib figure (the figure is closed), from its ``<svg`` element on.

    Its ids are matplotlib's (``figure_1``, ``patch_1`` …, and hashes salted with
    :data:`SVG_HASH_SALT`), the same in every figure: the page that inlines several gives each
    its own prefix (:class:`thesis_repro.report.document.SvgIds`).
    """
    buffer = io.StringIO()
    with plt.rc_context({"svg.hashsalt": SVG_HASH_SALT}):
        figure.savefig(buffer, format="svg", bbox_inches="tight", metadata={"Date": None})
    plt.close(figure)
    text = buffer.getvalue()
    return text[text.index("<svg"):]


def _axes(width=6.4, height=3.2):
    figure, axes = plt.subplots(figsize=(width, height))
    return figure, axes


def _legend(axes, **options):
    if axes.get_legend_handles_labels()[0]:
        axes.legend(fontsize=7, **options)


def line_plot(x, series: dict, xlabel: str, ylabel: str, *, markers: bool = False, vlines: dict | None = None) -> str:
    """Curves ``series = {label: y}`` over ``x`` (Figures 5, 6); ``vlines = {label: x}`` are
    dashed vertical marks."""
    figure, axes = _axes()
    for label, y in series.items():
        axes.plot(x, y, marker="." if markers else None, linewidth=0.8, label=label)
    for index, (label, position) in enumerate((vlines or {}).items()):
        axes.axvline(position, linestyle=":", color="grey", linewidth=0.8, label=label if index == 0 else None)
    axes.set_xlabel(xlabel)
    axes.set_ylabel(ylabel)
    if len(series) > 1 or vlines:
        _legend(axes)
    return to_svg(figure)


def time_history_plot(time_s, displacement, *, reference: dict | None = None, ylabel="displacement (in)") -> str:
    """A displacement history [in] over time [s] (Figures 7, 14, 15); ``reference = {label:
    value}`` are horizontal dashed lines (values the thesis text quotes)."""
    figure, axes = _axes()
    axes.plot(time_s, displacement, linewidth=0.5, color=COLOURS[0], label="computed")
    for index, (label, value) in enumerate((reference or {}).items()):
        axes.axhline(value, linestyle="--", linewidth=0.9, color=COLOURS[(index + 1) % len(COLOURS)],
                     label=f"{label} (thesis text)")
    axes.set_xlabel("time (s)")
    axes.set_ylabel(ylabel)
    _legend(axes, loc="lower right")
    return to_svg(figure)


def spectrum_plot(frequency_hz, spectra: dict, *, band_hz=None, xlim=None, ylabel="FFT amplitude (in)",
                  marks: dict | None = None, log: bool = False) -> str:
    """FFT amplitude spectra ``{label: |X_k|}`` (Figures 7, 13, 16–19); the band is shaded and
    ``marks = {label: Hz}`` are dotted vertical lines (frequencies the thesis quotes)."""
    figure, axes = _axes()
    for label, amplitude in spectra.items():
        axes.plot(frequency_hz, amplitude, linewidth=0.7, label=label)
    if band_hz is not None:
        axes.axvspan(*band_hz, color="tab:orange", alpha=0.08, label="150–550 Hz band")
    for index, (label, position) in enumerate((marks or {}).items()):
        axes.axvline(position, linestyle=":", linewidth=1.0, color=COLOURS[(index + 3) % len(COLOURS)],
                     label=label)
    if xlim is not None:
        axes.set_xlim(*xlim)
    if log:
        axes.set_yscale("log")
    axes.set_xlabel("frequency (Hz)")
    axes.set_ylabel(ylabel)
    _legend(axes)
    return to_svg(figure)


def peaks_plot(panels: dict, *, published: dict | None = None, ylabel="FFT amplitude (in)") -> str:
    """Band peaks as bars, one panel per key of ``panels = {title: {label: [(Hz, value), …]}}``
    (Figures 20, 21, 28, 37, 38, 51, 52). ``published = {title: {label: [(Hz, value), …]}}``
    (same labels) is drawn as open circles in the series' colour."""
    figure, axes_list = plt.subplots(len(panels), 1, figsize=(6.4, 2.6 * len(panels)), squeeze=False)
    width = 2.0
    for axes, (title, peaks) in zip(axes_list[:, 0], panels.items(), strict=False):
        printed = (published or {}).get(title) or {}
        labels = list(dict.fromkeys([*peaks, *printed]))
        for index, label in enumerate(labels):
            colour = COLOURS[index % len(COLOURS)]
            if peaks.get(label):
                f, a = np.array(peaks[label], dtype=float).T
                axes.bar(f + (index - (len(labels) - 1) / 2) * width, a, width=width, color=colour, label=label)
            if printed.get(label):
                f, a = np.array(printed[label], dtype=float).T
                axes.plot(f, a, "o", fillstyle="none", color=colour, markersize=5, markeredgewidth=1.2,
                          label=f"{label} (published)")
        axes.axhline(0.0, color="black", linewidth=0.5)
        axes.set_title(title, fontsize=8)
        axes.set_xlim(140, 560)
        axes.set_ylabel(ylabel)
        _legend(axes, ncol=2)
    axes_list[-1, 0].set_xlabel("frequency (Hz)")
    figure.tight_layout()
    return to_svg(figure)


def _speed_series(axes, series: dict, published: dict | None, secondary: dict | None, colour_of: dict):
    for label, values in series.items():
        colour = colour_of[label]
        rpm = sorted(r for r, v in values.items() if v is not None and np.isfinite(v))
        if rpm:
            axes.plot(rpm, [values[r] for r in rpm], "-", marker=".", color=colour)
        other = (secondary or {}).get(label, {})
        rpm_other = sorted(r for r, v in other.items() if v is not None and np.isfinite(v))
        if rpm_other:
            axes.plot(rpm_other, [other[r] for r in rpm_other], ":", linewidth=1.0, color=colour, alpha=0.8)
    for label, reference in (published or {}).items():
        rpm_ref = sorted(reference)
        if rpm_ref:
            axes.plot(rpm_ref, [reference[r] for r in rpm_ref], "o", fillstyle="none", color=colour_of[label],
                      markersize=6)


def _key(colour_of: dict, secondary: dict | None, published: bool) -> tuple[list, list]:
    """Legend handles: one colour per series label, then the line styles."""

    handles = [Line2D([], [], color=colour, linewidth=2) for colour in colour_of.values()]
    names = list(colour_of)
    handles.append(Line2D([], [], color="black", marker=".", linestyle="-"))
    names.append("ours" if not secondary else "ours (solid)")
    if secondary:
        handles.append(Line2D([], [], color="black", linestyle=":"))
        names.append(f"{secondary['__label__']} (dotted)")
    if published:
        handles.append(Line2D([], [], color="black", marker="o", fillstyle="none", linestyle=""))
        names.append("published")
    return handles, names


def statistic_vs_speed(series: dict, published: dict | None, ylabel: str, *, secondary: dict | None = None) -> str:
    """A statistic against engine speed for several designs (Figures 22–27, 29–36, 39–50, 53–56).

    ``series = {label: {rpm: value}}`` are ours (solid lines), ``published`` the thesis's
    (open markers, same labels), ``secondary`` another set of ours (dotted, same labels; its
    key ``__label__`` names it, e.g. "as printed"). The legend sits to the right.
    """
    figure, axes = _axes(7.4, 3.2)
    labels = list(dict.fromkeys([*series, *(published or {})]))
    colour_of = {label: COLOURS[i % len(COLOURS)] for i, label in enumerate(labels)}
    _speed_series(axes, series, published, secondary, colour_of)
    axes.set_xlabel("engine speed (rev/min)")
    axes.set_ylabel(ylabel)
    handles, names = _key(colour_of, secondary, bool(published))
    axes.legend(handles, names, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    return to_svg(figure)


def statistic_panels(panels: dict, *, secondary: dict | None = None) -> str:
    """Four statistics against speed, 2 × 2 panels ``{ylabel: {label: {rpm: value}}}``;
    ``secondary = {ylabel: {label: {rpm: value}}, "__label__": name}`` dotted."""
    figure, axes_list = plt.subplots(2, 2, figsize=(8.0, 5.6), sharex=True)
    labels = list(dict.fromkeys(label for series in panels.values() for label in series))
    colour_of = {label: COLOURS[i % len(COLOURS)] for i, label in enumerate(labels)}
    for axes, (ylabel, series) in zip(axes_list.flat, panels.items(), strict=False):
        other = None
        if secondary is not None:
            other = {**secondary.get(ylabel, {}), "__label__": secondary["__label__"]}
        _speed_series(axes, series, None, other, colour_of)
        axes.set_ylabel(ylabel)
    for axes in axes_list[1]:
        axes.set_xlabel("engine speed (rev/min)")
    handles, names = _key(colour_of, secondary, False)
    figure.tight_layout(rect=(0, 0.1, 1, 1))
    figure.legend(handles, names, loc="lower center", ncol=4, fontsize=7)
    return to_svg(figure)


def model_schematic(mass, bearing_points, piston_points, element_length) -> str:
    """The 19-point lumped-mass model (Figure 2): masses as circles (area ∝ mass),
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


def crankshaft_layout(n_points, element_length, bearing_points, crank_points, pin_offsets, crank_radius) -> str:
    """Side view of the crankshaft (Figure 1): main journals on the axis at the bearings,
    crank pins ``pin_offsets`` (±1, units of ``crank_radius`` [in]) off the axis at
    ``crank_points``, webs joining them; positions along the shaft in inch."""
    x = np.arange(n_points) * element_length
    figure, axes = _axes(7.0, 2.4)
    axes.plot([x[0], x[-1]], [0, 0], "-.", color="grey", linewidth=0.7, label="axis of rotation")
    journal = 0.5 * element_length
    for point in bearing_points:
        axes.add_patch(plt.Rectangle((x[point - 1] - journal, -0.35), 2 * journal, 0.7, color="tab:green",
                                     alpha=0.6))
    for point, offset in zip(crank_points, pin_offsets, strict=True):
        y = offset * crank_radius
        axes.add_patch(plt.Rectangle((x[point - 1] - journal, y - 0.35), 2 * journal, 0.7, color="tab:red",
                                     alpha=0.6))
        for web in (point - 1, point + 1):
            axes.plot([x[web - 1], x[web - 1]], [min(0, y) - 0.5, max(0, y) + 0.5], color="black", linewidth=3)
    axes.plot(x[0], 0, "s", color="tab:purple", markersize=9, label="pulley (point 1)")
    axes.plot(x[-1], 0, "s", color="tab:brown", markersize=9, label=f"rear end (point {n_points})")
    axes.plot([], [], "s", color="tab:green", alpha=0.6, label="main bearing journal")
    axes.plot([], [], "s", color="tab:red", alpha=0.6, label="crank pin")
    axes.set_aspect("equal")
    axes.set_ylim(-crank_radius - 1.2, crank_radius + 1.2)
    axes.set_xlabel("position along the shaft (in)")
    axes.set_ylabel("offset (in)")
    axes.grid(False)
    axes.legend(fontsize=6, loc="upper center", ncol=5, bbox_to_anchor=(0.5, 1.35))
    return to_svg(figure)


def mode_shapes_plot(points, shapes: dict) -> str:
    """Mode shapes ``{label: y per point}`` (normalised displacements) along the shaft."""
    figure, axes = _axes()
    for label, shape in shapes.items():
        axes.plot(points, shape, marker=".", linewidth=0.9, label=label)
    axes.axhline(0.0, color="black", linewidth=0.5)
    axes.set_xlabel("mass point")
    axes.set_ylabel("normalised displacement")
    axes.set_xticks(points)
    _legend(axes, ncol=2)
    return to_svg(figure)


def campbell_plot(panels: dict, orders, rpm_order, *, marks: list | None = None, ylim=(0.0, 1500.0)) -> str:
    """Campbell diagrams, one panel per design ``{title: (rpm, frequency_hz (rpm, mode))}``
    with the engine-order lines o·rpm/60 for ``orders`` over ``rpm_order`` [rev/min];
    ``marks = [(rpm or None, Hz, label)]`` are drawn in every panel (a frequency without a
    speed as a horizontal band line)."""
    count = len(panels)
    columns = min(3, count)
    rows = int(np.ceil(count / columns))
    figure, axes_list = plt.subplots(rows, columns, figsize=(3.0 * columns + 0.6, 2.6 * rows + 0.6),
                                     squeeze=False, sharex=True, sharey=True)
    rpm_order = np.asarray(rpm_order, dtype=float)
    for axes, (title, (rpm, frequency)) in zip(axes_list.flat, panels.items(), strict=False):
        for order in orders:
            axes.plot(rpm_order, order * rpm_order / 60.0, color="grey", linewidth=0.5,
                      linestyle="-" if float(order).is_integer() else ":")
        frequency = np.asarray(frequency, dtype=float)
        for mode in range(frequency.shape[1]):
            axes.plot(rpm, frequency[:, mode], color=COLOURS[mode % len(COLOURS)], linewidth=1.3)
        axes.axhspan(150, 550, color="tab:orange", alpha=0.07)
        for index, (mark_rpm, mark_hz, label) in enumerate(marks or []):
            style = dict(color="black" if index == 0 else COLOURS[(index + 2) % len(COLOURS)])
            if mark_rpm is None:
                axes.axhline(mark_hz, linestyle="--", linewidth=0.6, label=label, **style)
            else:
                axes.plot(mark_rpm, mark_hz, "*" if index == 0 else "x", markersize=8 if index == 0 else 5,
                          label=label, **style)
        axes.set_title(title, fontsize=8)
        axes.set_ylim(*ylim)
    for axes in axes_list.flat[count:]:
        axes.set_visible(False)
    for axes in axes_list[-1]:
        axes.set_xlabel("engine speed (rev/min)")
    for axes in axes_list[:, 0]:
        axes.set_ylabel("frequency (Hz)")
    handles, names = axes_list.flat[0].get_legend_handles_labels()
    figure.tight_layout(rect=(0, 0, 1, 1 - 0.5 / (2.6 * rows + 0.6)))
    if handles:
        figure.legend(handles, names, loc="upper center", ncol=2, fontsize=6, bbox_to_anchor=(0.5, 1.0))
    return to_svg(figure)


def order_maps(panels: dict, orders) -> str:
    """Order tracking: amplitude [in] (log colour) over engine speed and order, one
    rasterised panel per design ``{title: (rpm, amplitude (rpm, order))}``."""
    count = len(panels)
    columns = min(3, count)
    rows = int(np.ceil(count / columns))
    figure, axes_list = plt.subplots(rows, columns, figsize=(3.0 * columns + 0.8, 2.4 * rows + 0.4),
                                     squeeze=False, sharex=True, sharey=True)
    finite = [np.asarray(a)[np.asarray(a) > 0] for _, a in panels.values()]
    top = max(float(np.max(a)) for a in finite if a.size) if any(a.size for a in finite) else 1.0
    norm = matplotlib.colors.LogNorm(vmin=top * 1e-4, vmax=top)
    image = None
    for axes, (title, (rpm, amplitude)) in zip(axes_list.flat, panels.items(), strict=False):
        image = axes.pcolormesh(rpm, orders, np.clip(np.asarray(amplitude).T, top * 1e-4, None), norm=norm,
                                shading="nearest", rasterized=True, cmap="viridis")
        axes.set_title(title, fontsize=8)
        axes.grid(False)
    for axes in axes_list.flat[count:]:
        axes.set_visible(False)
    for axes in axes_list[-1]:
        axes.set_xlabel("engine speed (rev/min)")
    for axes in axes_list[:, 0]:
        axes.set_ylabel("engine order")
    figure.tight_layout()
    if image is not None:
        figure.colorbar(image, ax=axes_list.ravel().tolist(), label="order amplitude at point 19 (in)", shrink=0.8)
    return to_svg(figure)


def palette(count: int) -> list:
    """``count`` distinguishable colours (the default cycle, or tab20 beyond ten)."""
    if count <= len(COLOURS):
        return COLOURS[:count]
    cmap = plt.get_cmap("tab20")
    return [cmap(i % 20) for i in range(count)]


def sweep_plot(curves: dict, points: dict, ylabel: str, *, log: bool = False) -> str:
    """Dense curves ``{label: (rpm, value)}`` with markers ``{label: {rpm: value}}`` of the
    same labels (e.g. the frequency-domain sweep and the RK4 runs); legend to the right."""

    figure, axes = _axes(7.6, 3.6)
    colours = palette(len(curves))
    handles, names = [], []
    for colour, (label, (rpm, value)) in zip(colours, curves.items(), strict=False):
        line, = axes.plot(rpm, value, linewidth=0.8, color=colour)
        handles.append(line)
        names.append(label)
        marked = points.get(label, {})
        if marked:
            axes.plot(sorted(marked), [marked[r] for r in sorted(marked)], "o", fillstyle="none", color=colour,
                      markersize=4)
    if any(points.values()):
        handles.append(Line2D([], [], color="black", marker="o", fillstyle="none", linestyle=""))
        names.append("RK4 runs")
    if log:
        axes.set_yscale("log")
    axes.set_xlabel("engine speed (rev/min)")
    axes.set_ylabel(ylabel)
    axes.legend(handles, names, fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0,
                ncol=1 if len(names) <= 12 else 2)
    return to_svg(figure)


def grouped_bars(groups: list[str], series: dict, ylabel: str) -> str:
    """Bars ``series = {label: [value per group]}`` side by side for each of ``groups``."""
    figure, axes = _axes()
    x = np.arange(len(groups))
    width = 0.8 / max(len(series), 1)
    for index, (label, values) in enumerate(series.items()):
        values = np.array([np.nan if v is None else v for v in values], dtype=float)
        axes.bar(x + (index - (len(series) - 1) / 2) * width, values, width=width, label=label,
                 color=COLOURS[index % len(COLOURS)])
    axes.set_xticks(x, groups)
    axes.set_ylabel(ylabel)
    _legend(axes, ncol=2)
    return to_svg(figure)


def change_maps(panels: dict, row_labels: list[str], column_labels: list[str], row_name: str, column_name: str,
                colour_label: str) -> str:
    """Heat maps of changes (dimensionless; negative is better) over a two-axis grid, one panel
    per ``{title: array (rows, columns)}`` (NaN: no value, left blank), each cell annotated in
    percent; one diverging colour scale centred at 0 for every panel (blue: lower, red: higher)."""
    count = len(panels)
    columns = min(3, count)
    rows = int(np.ceil(count / columns))
    width = max(2.8, 0.55 * len(column_labels) + 1.4)
    height = 0.38 * len(row_labels) + 1.3
    figure, axes_list = plt.subplots(rows, columns, figsize=(width * columns + 0.8, height * rows), squeeze=False)
    values = np.concatenate([np.ravel(a) for a in panels.values()]) if panels else np.array([])
    finite = values[np.isfinite(values)]
    span = max(float(np.max(np.abs(finite))) if finite.size else 0.0, 1e-3)
    norm = matplotlib.colors.TwoSlopeNorm(vcenter=0.0, vmin=-span, vmax=span)
    image = None
    for axes, (title, array) in zip(axes_list.flat, panels.items(), strict=False):
        array = np.asarray(array, dtype=float)
        image = axes.imshow(np.ma.masked_invalid(array), cmap="RdBu_r", norm=norm, aspect="auto")
        for (i, j), value in np.ndenumerate(array):
            if np.isfinite(value):
                axes.text(j, i, f"{100 * value:+.0f}", ha="center", va="center", fontsize=6,
                          color="white" if abs(value) > 0.6 * span else "black")
        axes.set_xticks(range(len(column_labels)), column_labels, rotation=45, ha="right", fontsize=6)
        axes.set_yticks(range(len(row_labels)), row_labels, fontsize=6)
        axes.set_xlabel(column_name, fontsize=7)
        axes.set_ylabel(row_name, fontsize=7)
        axes.set_title(title, fontsize=8)
        axes.grid(False)
    for axes in axes_list.flat[count:]:
        axes.set_visible(False)
    figure.tight_layout()
    if image is not None:
        colourbar = figure.colorbar(image, ax=axes_list.ravel().tolist(), shrink=0.8)
        colourbar.set_label(colour_label)
        colourbar.ax.yaxis.set_major_formatter(matplotlib.ticker.PercentFormatter(xmax=1.0))
    return to_svg(figure)


def band_panels(rpm, panels: dict, ylabel: str) -> str:
    """Response bands against speed [rev/min]: ``panels = {title: {label: (low, median, high)}}``,
    each curve the median (line) inside its shaded low–high band, one panel per title side by side."""
    figure, axes_row = plt.subplots(1, len(panels), figsize=(3.4 * len(panels), 3.0), squeeze=False)
    for axes, (title, curves) in zip(axes_row[0], panels.items(), strict=True):
        for colour, (label, (low, median, high)) in zip(palette(len(curves)), curves.items(), strict=False):
            axes.fill_between(rpm, low, high, color=colour, alpha=0.25, linewidth=0)
            axes.plot(rpm, median, color=colour, linewidth=0.9, marker=".", label=label)
        axes.set_title(title, fontsize=8)
        axes.set_xlabel("engine speed (rev/min)")
        axes.set_ylabel(ylabel)
        _legend(axes)
    return to_svg(figure)
