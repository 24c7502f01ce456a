"""Chapter Two of the report: the model (Figures 1–7, Tables 1–2), regenerated from the
configuration and the free-end run at 4000 rev/min.

Figures 1–2 are drawn from ``config/model.yaml``; Figures 5–6 evaluate the excitation of
:mod:`thesis_repro.model.excitation` (both the listing's and the exact π,
:mod:`thesis_repro.reproduction.excitation_curves`); Figure 7 is the
thesis-fidelity free-end response at 4000 rev/min of the run that reproduces the tables.
"""

from __future__ import annotations

import numpy as np

from thesis_repro.report import figures
from thesis_repro.report.catalogue import FIGURES, NOT_COMPUTED, TABLES
from thesis_repro.report.context import ReportContext
from thesis_repro.report.document import Figure, Section, Table, text
from thesis_repro.reproduction.excitation_curves import connecting_rod_force_curves, gas_torque_curves
from thesis_repro.reproduction.model_tables import mass_table, state_numbering
from thesis_repro.reproduction.published import load_published
from thesis_repro.reproduction.results import ResultSet
from thesis_repro.studies.spectrum_features import dominant_frequency, drift_ratio

#: The thesis's crank index ("a 0-180-180-0 cylinder index design", Chapter Two), in the
#: order of the piston points.
CYLINDER_INDEX_DEG = (0, 180, 180, 0)
#: Speed of the free-end figures of Chapters Two and Four [rev/min].
FREE_END_RPM = 4000
#: Mass point of the thesis's strain-gauge comparison ("the seventeenth mass point").
GAUGE_POINT = 17


def not_computed_figure(number: int) -> Figure:
    """A figure of the thesis that no data regenerate, with the reason."""
    return Figure(anchor=f"figure-{number}", title=FIGURES[number], number=str(number),
                  missing=f"Not regenerated: {NOT_COMPUTED[number]}")


def figure_one(model: dict) -> Figure:
    """Figure 1 from the model: journals at the bearings, pins at the piston points."""
    shaft, pistons = model["shaft"], model["piston_mass_addition"]["points"]
    offsets = [1 if angle == 0 else -1 for angle in CYLINDER_INDEX_DEG]
    svg = figures.crankshaft_layout(shaft["n_points"], shaft["element_length"], model["bearings"]["points"],
                                    pistons, offsets, model["excitation"]["crank_radius"])
    return Figure("figure-1", FIGURES[1], svg, number="1", caption=(
        f"Side view drawn from config/model.yaml: {shaft['n_points']} points {shaft['element_length']} in apart, "
        f"bearings at points {', '.join(map(str, model['bearings']['points']))}, crank pins at points "
        f"{', '.join(map(str, pistons))} offset by the crank radius {model['excitation']['crank_radius']} in with "
        f"the thesis's 0-180-180-0 index (the planar model feels the pins only through the timing of their "
        f"forces)."))


def figure_two(model: dict) -> Figure:
    """Figure 2: the lumped-mass chain with the code's masses."""
    rows = mass_table(model).rows
    svg = figures.model_schematic([r["mass_code"] + r["addition"] for r in rows], model["bearings"]["points"],
                                  model["piston_mass_addition"]["points"], model["shaft"]["element_length"])
    return Figure("figure-2", FIGURES[2], svg, number="2", caption=(
        "Mass points joined by weightless beam elements (circle area ∝ the listing's mass), bearing springs and "
        "dampers to ground, connecting-rod forces at the crank pins."))


def table_one(n_points: int) -> Table:
    """Table 1: the state-vector numbering of the listing."""
    rows = [[r["point"], r["position"], r["velocity"], r["angle"], r["angular_velocity"]]
            for r in state_numbering(n_points)]
    return Table("table-1", TABLES[1], ["Mass Point", "Vertical Position", "Vertical Velocity", "Angular Position",
                                        "Angular Velocity"], rows, number="1", notes=[
        "Regenerated from the layout y_p = Y(2p−1), y'_p = Y(2p), θ_p = Y(2N+2p−1), θ'_p = Y(2N+2p). The printed "
        "table gives Y(17), Y(19) for point 9 and Y(18), Y(20) for point 10, which breaks its own pattern (the "
        "listing's loops use the layout above)."])


def table_two(model: dict) -> Table:
    """Table 2: masses and weights from the model — Table 2's own arithmetic and the listing's —
    with the printed values beside them."""
    computed = mass_table(model)
    printed = {(c.point, c.statistic): c.value_text for c in load_published() if c.table == 2}
    rows = []
    for row in computed.rows:
        point = row["point"]
        rows.append([point, row["type"], f"{row['mass_text']:.6f}", printed.get((point, "mass"), ""),
                     f"{row['mass_code']:.7f}", f"{row['mass_code'] - row['mass_text']:+.6f}",
                     f"{row['addition']:.5f}" if row["addition"] else "", printed.get((point, "addition"), ""),
                     f"{row['weight_text']:.5f}", printed.get((point, "weight"), ""), f"{row['weight_code']:.5f}"])
    rows.append(["total", "", "", "", "", "", "", "", f"{computed.total_weight_text:.4f}",
                 printed.get((None, "total_weight"), ""), f"{computed.total_weight_code:.4f}"])
    shaft = model["shaft"]
    return Table("table-2", TABLES[2], ["Point", "Type", "text", "printed", "listing", "listing − text", "computed",
                                        "printed", "text", "printed", "listing"], rows, number="2", header_groups=[
        ("", 2), ("mass (lbf·s²/in)", 4), ("non-crankshaft addition (lbf·s²/in)", 2), ("weight (lb)", 3)], notes=[
        f"text: Table 2's arithmetic — its crank-web masses, and a shaft segment of weight w·L·OD² = "
        f"{shaft['weight_density']:g} × {shaft['element_length']:g} × {shaft['outer_diameter']:g}² = "
        f"{shaft['weight_density'] * shaft['element_length'] * shaft['outer_diameter'] ** 2:.4f} lb (a square "
        f"section of side OD; Chapter Two: \"a 2.25 inch diameter by 1.025 inch solid shaft weighing 1.45 lbs\").",
        f"listing: thesis_repro.model.crankshaft.build_crankshaft (float64, π = 3.14159), what the programs ran with: "
            f"segment "
        f"L·π·OD²/4·ρ and the listing's crank webs (Mass(5) = 0.0045781, Mass(9) = 0.00735787). Weight = mass × "
        f"{shaft['gravity']:g} in/s²; the masses exclude the piston addition, the weights include it.",
        f"Total weight: {computed.total_weight_text:.4f} lb by the text's arithmetic, "
        f"{computed.total_weight_code:.4f} lb in the programs ({computed.total_weight_table2:.4f} lb with the "
        f"listing's segment and Table 2's crank webs)."])


def figure_five(model: dict) -> Figure:
    """Figure 5: the simplified gas torque over the 720° cycle."""
    degrees, curves = gas_torque_curves(model)
    svg = figures.line_plot(degrees, curves, "crank angle (deg)", "gas torque (lbf·in)")
    return Figure("figure-5", FIGURES[5], svg, number="5", caption=(
        f"thesis_repro.model.excitation.gas_torque: Tmax = {model['excitation']['max_torque']:g} lbf·in sine for 180°, "
        f"{model['excitation']['exhaust_torque_fraction']:g}·Tmax for 420°, "
        f"{model['excitation']['tail_torque_fraction']:g}·Tmax·sin 2θ for the last 120°."))


def figure_six(model: dict) -> Figure:
    """Figure 6: the connecting-rod force over the 720° cycle (clipped at the pole)."""
    degrees, curves = connecting_rod_force_curves(model)
    limit = 4 * model["excitation"]["max_torque"]
    clipped = {label: np.clip(values, -limit, limit) for label, values in curves.items()}
    svg = figures.line_plot(degrees, clipped, "crank angle (deg)", "connecting-rod force (lbf)")
    return Figure("figure-6", FIGURES[6], svg, number="6", caption=(
        f"thesis_repro.model.excitation.connecting_rod_force (the listing's Force subroutine), sampled every 0.1°, "
        f"drawn within ±{limit:g} lbf: the force has a pole just after each firing TDC "
        f"(docs/beyond-the-thesis.md, section 4)."))


def figure_seven(results: ResultSet) -> Figure:
    """Figure 7: the free end's response at the strain-gauge point, 4000 rev/min."""
    case = results.published_run("free_end", FREE_END_RPM)
    if not case.ok:
        return Figure("figure-7", FIGURES[7], number="7", missing=f"Not drawn: {case.label}: {case.status} "
                                                                   f"({case.reason})")
    time_s, listing_time, y = results.series(case, GAUGE_POINT)
    ratio = drift_ratio(time_s, listing_time)
    peak_hz = dominant_frequency(y)
    order = peak_hz / (ratio * FREE_END_RPM / 60.0)
    svg = figures.time_history_plot(time_s, y)
    return Figure("figure-7", FIGURES[7], svg, number="7", caption=(
        f"Displacement of point {GAUGE_POINT} (the thesis's strain-gauge point) in the window of {case.label}, "
        f"{case.file}. Its largest spectral peak above 0 Hz is at {peak_hz:.2f} Hz = engine order {order:.2f} "
        f"of the listing's clock (which runs at {ratio:.6f} × real time); the thesis: \"the largest peak is the "
        f"half order component\"."))


def section(context: ReportContext) -> Section:
    """Chapter Two: Figures 1–7 and Tables 1–2."""
    config, results = context.config, context.results
    model = config.model
    return Section("chapter-two", "Chapter Two: the crankshaft model", [
        text("Regenerated from <code>config/model.yaml</code> and the excitation code; Figure 7 from the "
             "thesis-fidelity free-end run."),
        figure_one(model), figure_two(model), table_one(model["shaft"]["n_points"]), table_two(model),
        not_computed_figure(3), not_computed_figure(4), figure_five(model), figure_six(model),
        figure_seven(results),
    ])
