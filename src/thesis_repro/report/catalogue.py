"""Every table and figure of Pope (1997), Chapters Two to Four: number, printed title, and
how the report regenerates it.

Titles are as printed (spelling included: "verses"). :data:`STATISTIC_FIGURES` maps each
figure of a statistic against engine speed to its table, statistic and mass point;
:data:`NOT_COMPUTED` gives the reason for the figures no data can regenerate.
"""

from __future__ import annotations

from dataclasses import dataclass

#: Table number → printed title.
TABLES: dict[int, str] = {
    1: "Imposed Mass Point Numbering System",
    2: "Mass Point Description",
    3: "Theoretical Damper FFT Amplitude Sums and Maximums",
    4: "FFT Amplitude Statistics for Flywheel Designs",
    5: "FFT Amplitude Statistics for Elastomer Damper Designs",
    6: "Elastomer Design 1's FFT Amplitude Sum Increases for the Tenth and Nineteenth Mass Point at 4500 RPM",
    7: "FFT Amplitude Statistics for Roller Designs 1 and 2",
    8: "FFT Amplitude Statistics for Roller Designs 4, 5 and 6",
    9: "FFT Amplitude Statistics for Roller Designs 7, 8 and 9",
    10: "Increase in FFT Amplitude for Roller Designs 9 at 4500 RPM",
    11: "Damper Design Comparisons",
}

#: Figure number → printed title.
FIGURES: dict[int, str] = {
    1: "In line Four Cylinder Crankshaft",
    2: "Discrete Mass Model",
    3: "W_n and Φ Coefficients for Use in Gas Pressure Torque Calculation",
    4: "Normalized Gas Pressure Torque Curve for a Single Cylinder Spark Ignition Engine",
    5: "Simplified Gas Pressure Torque Curve",
    6: "Single Cylinder Crank Force",
    7: "Crankshaft Bending Vibration Response at 4000 RPM with no Flywheel Damper",
    8: "Elastomer Damper Model",
    9: "Viscous Roller Device",
    10: "Exaggerated View of Viscous Roller Motion",
    11: "Viscous Shear Model",
    12: "Journal Bearing Geometry",
    13: "PSPlot FFT Analysis of a Known Input Signal",
    14: "Displacement versus Time for the Tenth Mass Point at 4000 RPM for the Free End Configuration",
    15: "Displacement verses time for the Nineteenth Mass Point at 4000 RPM for Free End Configuration",
    16: "FFT Spectrum Analysis for the Tenth Mass Point at 4000 RPM for Free End Configuration",
    17: "FFT Spectrum Analysis for the Nineteenth Mass Point at 4000 RPM for Free End Configuration",
    18: "FFT Analysis of Problem Frequency Band of Tenth Mass Point at 4000 RPM for Free End Configuration",
    19: "FFT Analysis of Problem Frequency Band of Nineteenth Mass Point at 4000 RPM for Free End Configuration",
    20: "FFT Amplitude Peaks at 4000 RPM for Both Mass Points in the Free End Configuration",
    21: "FFT Amplitude Peaks at Nineteenth Mass Point verses Frequency for Different Engine Speeds and Free End "
        "Configuration",
    22: "FFT Amplitude Sums verses Engine Speed at the Tenth and Nineteenth Mass Points for Free End Configuration",
    23: "FFT Amplitude Maximums verses Engine Speed for the Tenth and Nineteenth Mass Points for Free End "
        "Configuration",
    24: "Theoretical Damper FFT Sum versus Engine Speed at the Nineteenth Mass Point",
    25: "Theoretical Damper FFT Amplitude Maximum versus Engine Speed at the Nineteenth Mass Point",
    26: "Theoretical Damper FFT Amplitude Sum verses Engine Speed at the Tenth Mass Point",
    27: "Theoretical Damper FFT Amplitude Maximum versus Engine Speed at the Tenth Mass Point",
    28: "FFT Amplitude Peaks for Theoretical Damper Designs and Free End at 2500 RPM and 5500 RPM",
    29: "Flywheel Design FFT Amplitude Sums verses Engine Speed at the Nineteenth Mass Point",
    30: "Flywheel Design FFT Maximum verses Engine Speed at the Nineteenth Mass Point",
    31: "Flywheel Design FFT Amplitude Sum verses Engine Speed at the Tenth Mass Point",
    32: "Flywheel Design FFT Amplitude Maximum verses Engine Speed at the Tenth Mass Point",
    33: "Elastomer Damper FFT Amplitude Sum verses Engine Speed at Nineteenth Mass Point",
    34: "Elastomer Damper FFT Amplitude Maximum versus Engine Speed at Nineteenth Mass Point",
    35: "Elastomer Damper FFT Amplitude Sum verses Engine Speed at Tenth Mass Point",
    36: "Elastomer Damper FFT Amplitude Maximum verses Engine Speed at Tenth Mass Point",
    37: "FFT Amplitude Sum Peaks for Elastomer Design 1 at 4500 RPM",
    38: "Increase in FFT Amplitude Sum at 4500 RPM for Both Mass Points of Elastomer Design 1",
    39: "Roller Design 1 and 2 FFT Amplitude Sum versus Engine Speed at the Nineteenth Mass Point",
    40: "Roller Design 1 and 2 FFT Amplitude Maximum versus Engine Speed at the Nineteenth Mass Point",
    41: "Roller Design 1 and 2 FFT Amplitude Sum verses Engine Speed at the Tenth Mass Point",
    42: "Roller Design 1 and 2 FFT Amplitude Maximum verses Engine Speed at the Tenth Mass Point",
    43: "Roller Design 4, 5, and 6 FFT Amplitude Sum verses Engine Speed at the Nineteenth Mass Point",
    44: "Roller Design 4, 5, and 6 FFT Amplitude Maximum versus Engine Speed at the Tenth Mass Point",
    45: "Roller Design 4, 5, and 6 FFT Amplitude Sum verses Engine Speed at the Tenth Mass Point",
    46: "Roller Design 4, 5, and 6 FFT Amplitude Maximum versus Engine Speed at the Tenth Mass Point",
    47: "Roller Design 7, 8, and 9 FFT Amplitude Sum versus Engine Speed for Nineteenth Mass Point",
    48: "Roller Design 7, 8, and 9 FFT Amplitude Maximum versus Engine Speed for Nineteenth Mass Point",
    49: "Roller Design 7, 8, and 9 FFT Amplitude Sum verses Engine Speed for the Tenth Mass Point",
    50: "Roller Design 7, 8, and 9 FFT Amplitude Maximum verses Engine Speed for the Tenth Mass Point",
    51: "Roller Design 9's FFT Amplitude Peaks for Tenth and Nineteenth Mass Points at 4500 RPM",
    52: "FFT Amplitude Increase for Both of Roller Design 9's Mass Points at 4500 RPM",
    53: "FFT Amplitude Sum versus Engine Speed for the Nineteenth Mass Point for the Comparison of Different Damper "
        "Designs",
    54: "FFT Amplitude Maximum versus Engine Speed for the Nineteenth Mass Point for Comparison of Different Damper "
        "Designs",
    55: "FFT Amplitude Sum verses Engine Speed for the Tenth Mass Point for Comparison of Different Damper Designs",
    56: "FFT Amplitude Maximum versus Engine Speed for the Tenth Mass Point for Comparison of Different Damper Designs",
}


@dataclass(frozen=True)
class StatisticFigure:
    """A figure of one statistic (``sum``/``max``) of mass ``point`` against engine speed for
    the blocks of published ``table`` (``points`` when one figure shows both points)."""

    number: int
    table: int
    statistic: str
    points: tuple[int, ...]
    note: str = ""


def _family(first: int, table: int) -> list[StatisticFigure]:
    """The thesis's order within a design family: sum 19, max 19, sum 10, max 10."""
    order = (("sum", 19), ("max", 19), ("sum", 10), ("max", 10))
    return [StatisticFigure(first + i, table, statistic, (point,)) for i, (statistic, point) in enumerate(order)]


#: The statistic-versus-speed figures, by number.
STATISTIC_FIGURES: dict[int, StatisticFigure] = {f.number: f for f in [
    StatisticFigure(22, 3, "sum", (10, 19)),
    StatisticFigure(23, 3, "max", (10, 19)),
    *_family(24, 3), *_family(29, 4), *_family(33, 5), *_family(39, 7),
    *[f if f.number != 44 else StatisticFigure(44, 8, "max", (19,), note=(
        "The printed title says the tenth mass point; the text (\"Figure 44 provides the FFT amplitude maximum "
        "for the nineteenth mass point\") and the order of Figures 43–46 say the nineteenth, which is drawn."))
      for f in _family(43, 8)],
    *_family(47, 9), *_family(53, 11),
]}

#: Figures 22–23 show only the Free End block of Table 3.
FREE_END_ONLY = (22, 23)

#: Figures that no data of ours can regenerate → why.
NOT_COMPUTED: dict[int, str] = {
    3: "a chart of Fourier coefficients taken from reference [12]; the thesis does not tabulate them.",
    4: "a curve from reference [12] (a measured single-cylinder torque); the thesis gives no data for it. "
       "Figure 5 is the simplification the program uses.",
    8: "a drawing of the elastomer damper's parts; its geometry is the design data of config/designs.yaml.",
    9: "a drawing of the viscous roller device; its geometry is the design data of config/designs.yaml.",
    10: "a sketch of the roller's motion, with no data.",
    11: "a sketch of the viscous shear between two plates, with no data.",
    12: "a textbook sketch of journal bearing geometry, with no data.",
}
