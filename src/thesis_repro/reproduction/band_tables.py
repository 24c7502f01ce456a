"""Per-case statistics and the per-design result tables under ``results/tables/``.

For each case file (``results/runs/…/{rpm}.nc``, layout of :mod:`thesis_repro.storage.netcdf`) the
thesis's four statistics (``sum_10``, ``max_10``, ``sum_19``, ``max_19``: sum and largest
FFT amplitude of the displacement of mass points 10 and 19 in the 150–550 Hz band, inch,
PSPlot convention of :mod:`thesis_repro.spectral`) and the band peaks of both points
(frequency in Hz, amplitude in inch; Tables 6 and 10) are computed by :func:`run_statistics`.

One table per fidelity and design gathers every case of that design (plain runs and
variants), written by :func:`write_design_table` as

* ``tables/{fidelity}/{design}.csv`` — one row per case (:data:`ROW_FIELDS`);
* ``tables/{fidelity}/{design}.peaks.csv`` — one row per band peak (:data:`PEAK_FIELDS`);
* ``tables/{fidelity}/{design}.nc`` — both, dimensions ``case`` and ``peak``.

Every file is written atomically (temporary file + rename).
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from thesis_repro.errors import StatisticsError
from thesis_repro.spectral import THESIS_POINTS, band_peaks, file_window_analysis, window_statistics
from thesis_repro.storage.atomic import write_text_atomic
from thesis_repro.storage.layout import Layout, design_table_paths, record_path
from thesis_repro.storage.netcdf import cf_attributes, write_atomic
from thesis_repro.storage.run_records import read_run_record

__all__ = [
    "PEAK_FIELDS",
    "ROW_FIELDS",
    "STATISTIC_FIELDS",
    "RunStatistics",
    "StatisticsError",
    "design_table_paths",
    "read_peaks",
    "read_rows",
    "run_statistics",
    "write_design_table",
    "write_tables",
    "write_text_atomic",
]

#: The four statistics of a case, in the thesis's column order (inch).
STATISTIC_FIELDS: tuple[str, ...] = tuple(f"{s}_{p}" for p in THESIS_POINTS for s in ("sum", "max"))
#: Columns of a design table.
ROW_FIELDS: tuple[str, ...] = ("file", "design", "variant", "rpm", "fidelity", "status", "t_skip",
                               "config_hash", *STATISTIC_FIELDS)
#: Columns of a peaks table.
PEAK_FIELDS: tuple[str, ...] = ("file", "point", "frequency_hz", "amplitude")




@dataclass(frozen=True)
class RunStatistics:
    """Statistics of one case file.

    ``file`` is the path as given (relative to the results directory in the tables),
    ``variant`` ``plain`` for a workflow run, ``rpm`` in rev/min, ``t_skip`` in s,
    ``status`` the run's (``ok`` or ``window_incomplete``); ``statistics`` maps
    :data:`STATISTIC_FIELDS` to inch (NaN unless ``status == "ok"``), ``peaks`` lists
    ``(point, frequency_hz, amplitude_in)``.
    """

    file: str
    design: str
    variant: str
    rpm: float
    fidelity: str
    status: str
    t_skip: float
    config_hash: str
    statistics: dict[str, float]
    peaks: tuple[tuple[int, float, float], ...]

    def row(self) -> dict:
        """The design-table row of this case (keys :data:`ROW_FIELDS`)."""
        return {"file": self.file, "design": self.design, "variant": self.variant, "rpm": self.rpm,
                "fidelity": self.fidelity, "status": self.status, "t_skip": self.t_skip,
                "config_hash": self.config_hash, **self.statistics}


def _variant_of(file: str) -> str:
    """``plain`` for ``runs/{fidelity}/{design}/{rpm}.nc``, else the variant directory name."""
    parts = Path(file).parts
    if len(parts) >= 5 and parts[-5] == "runs":
        return parts[-2]
    return "plain"


def run_statistics(path: Path | str, file: str | None = None) -> RunStatistics:
    """The four band statistics (inch) and the band peaks (Hz, inch) of one case file.

    ``path`` is a NetCDF file written by :mod:`thesis_repro.storage.netcdf`; ``file`` is the name to
    record (default: ``path``). A run whose window did not fill (``status`` attribute
    ``window_incomplete``) gets NaN statistics and no peaks, and so does a diverged case
    (its status-only case file, status ``diverged``, has no data variables). Raises
    :class:`StatisticsError` if the file is missing or is not a case result.
    """

    path = Path(path)
    if not path.is_file():
        raise StatisticsError(f"{path}: no such file")
    try:
        dataset = xr.open_dataset(path, engine="netcdf4")
    except (OSError, ValueError):
        raise StatisticsError(f"{path}: not a NetCDF file of thesis-repro (a case file written by "
                              f"'thesis-repro simulate' or the workflow)") from None
    with dataset:
        return dataset_statistics(dataset, str(file if file is not None else path), path)


def dataset_statistics(dataset: xr.Dataset, file: str, source: Path | str | None = None) -> RunStatistics:
    """:func:`run_statistics` of a case dataset (as a case file holds it, e.g. the one a
    simulation job is about to write: its statistics then travel in the case's run record,
    :func:`record_statistics`); ``file`` is the name to record, ``source`` names the dataset
    in an error (default ``file``)."""
    source = file if source is None else source
    missing = [key for key in ("design", "rpm", "fidelity", "status", "config_hash") if key not in dataset.attrs]
    diverged = dataset.attrs.get("status") == "diverged"
    if ("displacement" not in dataset and not diverged) or missing:
        raise StatisticsError(f"{source}: not a thesis-repro case file (needs the 'displacement' variable and "
                              f"the attributes design, rpm, fidelity, status, config_hash; missing: "
                              f"{', '.join(missing) or 'displacement'})")
    status = str(dataset.attrs["status"])
    statistics = dict.fromkeys(STATISTIC_FIELDS, math.nan)
    peaks: list[tuple[int, float, float]] = []
    if status == "ok":
        try:
            analysis = file_window_analysis(dataset)
            statistics = window_statistics(dataset, analysis)
            for point in analysis.points:
                signal = dataset["displacement"].sel(point=point).values
                peaks.extend((point, f, a) for f, a in band_peaks(
                    signal, analysis.n_samples, analysis.sample_rate_hz, analysis.band_hz, analysis.convention))
        except ValueError as error:
            raise StatisticsError(f"{source}: {error}") from None
    return RunStatistics(
        file=file, design=str(dataset.attrs["design"]), variant=_variant_of(file), rpm=float(dataset.attrs["rpm"]),
        fidelity=str(dataset.attrs["fidelity"]), status=status,
        t_skip=float(dataset.attrs.get("solver_t_skip", math.nan)),
        config_hash=str(dataset.attrs["config_hash"]),
        statistics={k: float(statistics[k]) for k in STATISTIC_FIELDS}, peaks=tuple(peaks))


#: Key of a run record (``{rpm}.json``) holding the case's :class:`RunStatistics`.
RECORD_KEY = "band_statistics"


def record_statistics(statistics: RunStatistics) -> dict:
    """The run-record entry (:data:`RECORD_KEY`) of a case's statistics: JSON, every float exact."""
    return {"row": statistics.row(), "peaks": [list(peak) for peak in statistics.peaks]}


def statistics_from_record(record: dict, file: str) -> RunStatistics | None:
    """The :class:`RunStatistics` a simulation job put in a case's run ``record``
    (:func:`record_statistics`), or None if it has none for ``file``."""
    entry = record.get(RECORD_KEY)
    if not entry or entry["row"]["file"] != file:
        return None
    row = entry["row"]
    return RunStatistics(
        file=row["file"], design=row["design"], variant=row["variant"], rpm=float(row["rpm"]),
        fidelity=row["fidelity"], status=row["status"], t_skip=float(row["t_skip"]), config_hash=row["config_hash"],
        statistics={k: float(row[k]) for k in STATISTIC_FIELDS},
        peaks=tuple((int(p), float(f), float(a)) for p, f, a in entry["peaks"]))


def _csv_text(fields: tuple[str, ...], rows: list[dict]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=fields, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()})
    return buffer.getvalue()




def write_design_table(cases: list[RunStatistics], directory: Path | str, design: str) -> tuple[Path, Path, Path]:
    """Write one design's table (rows CSV, peaks CSV and NetCDF) into ``directory``.

    ``cases`` are that design's :class:`RunStatistics`; rows are sorted by variant and
    speed. Returns the three paths (:func:`design_table_paths`).
    """


    cases = sorted(cases, key=lambda c: (c.variant != "plain", c.variant, c.rpm))
    rows_path, peaks_path, nc_path = design_table_paths(directory, design)
    peak_rows = [{"file": c.file, "point": p, "frequency_hz": f, "amplitude": a} for c in cases for p, f, a in c.peaks]
    case_index = [i for i, c in enumerate(cases) for _ in c.peaks]
    inch = {"units": "in", "comment": "plain |X_k| of the 4096-sample DFT (no 1/N), PSPlot convention"}
    dataset = xr.Dataset(
        data_vars={
            **{name: (("case",), np.array([c.statistics[name] for c in cases], dtype=np.float64),
                      {**inch, "long_name": f"FFT amplitude {name.split('_')[0]} of point {name.split('_')[1]}, "
                                            f"150-550 Hz band"}) for name in STATISTIC_FIELDS},
            "file": (("case",), np.array([c.file for c in cases], dtype=object), {"long_name": "case file"}),
            "variant": (("case",), np.array([c.variant for c in cases], dtype=object)),
            "status": (("case",), np.array([c.status for c in cases], dtype=object)),
            "config_hash": (("case",), np.array([c.config_hash for c in cases], dtype=object)),
            "t_skip": (("case",), np.array([c.t_skip for c in cases]),
                       {"units": "s", "long_name": "skipped listing time T before the output window"}),
            "peak_case": (("peak",), np.array(case_index, dtype=np.int32), {"long_name": "index along case"}),
            "peak_point": (("peak",), np.array([r["point"] for r in peak_rows], dtype=np.int32),
                           {"long_name": "mass point of the peak"}),
            "peak_frequency": (("peak",), np.array([r["frequency_hz"] for r in peak_rows], dtype=np.float64),
                               {"units": "Hz", "long_name": "frequency of the peak"}),
            "peak_amplitude": (("peak",), np.array([r["amplitude"] for r in peak_rows], dtype=np.float64),
                               {**inch, "long_name": "FFT amplitude of the peak"}),
        },
        # UDUNITS has no "rev/min": "revolution/min" is the same unit, spelled as CF accepts it
        coords={"rpm": (("case",), np.array([c.rpm for c in cases]),
                        {"units": "revolution/min", "long_name": "engine speed"})},
        attrs={"title": f"thesis-repro: statistics of design {design}", "design": design,
               **cf_attributes(f"band statistics of design {design} tabulated",
                               "the thesis-repro case files named by the variable file"),
               "fidelities": ",".join(sorted({c.fidelity for c in cases}))},
    )
    write_text_atomic(_csv_text(ROW_FIELDS, [c.row() for c in cases]), rows_path)
    write_text_atomic(_csv_text(PEAK_FIELDS, peak_rows), peaks_path)
    write_atomic(dataset, nc_path)
    return rows_path, peaks_path, nc_path


def _read_csv(path: Path | str, fields: tuple[str, ...]) -> list[dict]:
    """The rows of a table written by this module; :class:`StatisticsError` if its header differs."""
    with Path(path).open(newline="") as handle:
        reader = csv.DictReader(handle)
        if tuple(reader.fieldnames or ()) != fields:
            raise StatisticsError(f"{path}: not a thesis-repro table (columns must be {','.join(fields)}); "
                                  f"re-run snakemake")
        return list(reader)


def read_rows(path: Path | str) -> dict[str, dict]:
    """A design table's rows by ``file``; statistics, ``rpm`` and ``t_skip`` as floats."""
    numeric = ("rpm", "t_skip", *STATISTIC_FIELDS)
    return {row["file"]: {k: (float(v) if k in numeric else v) for k, v in row.items()}
            for row in _read_csv(path, ROW_FIELDS)}


def read_peaks(path: Path | str) -> dict[tuple[str, int], list[tuple[float, float]]]:
    """A peaks table as ``{(file, point): [(frequency_hz, amplitude_in), ...]}``."""
    peaks: dict[tuple[str, int], list[tuple[float, float]]] = {}
    for row in _read_csv(path, PEAK_FIELDS):
        peaks.setdefault((row["file"], int(row["point"])), []).append(
            (float(row["frequency_hz"]), float(row["amplitude"])))
    return peaks


def _case_statistics(layout: Layout, file: str) -> RunStatistics:
    """The statistics of case ``file``: from its run record when the simulation job that
    wrote the case file put them there (for the case file's configuration hash), else
    computed from the case file."""
    record_file = record_path(layout.path(file))
    if record_file.is_file():
        try:
            record = read_run_record(record_file)
        except ValueError:
            record = {}
        statistics = statistics_from_record(record, file)
        if statistics is not None and statistics.config_hash == record.get("config_hash"):
            return statistics
    return run_statistics(layout.path(file), file=file)


def write_tables(results_dir: Path | str, fidelity: str, files_by_design: dict[str, list[str]]) -> list[Path]:
    """Compute and write the table of each design of ``fidelity`` from its cases.

    ``files_by_design`` maps a design to its case files, relative to ``results_dir``; the
    tables go to ``{results_dir}/tables/{fidelity}/``. A case's statistics come from its run
    record when its simulation job computed them (:func:`record_statistics`: the same
    numbers, without reading the case file again), else from its case file. Returns every
    path written.
    """
    layout = Layout(results_dir)
    written: list[Path] = []
    for design, files in files_by_design.items():
        cases = [_case_statistics(layout, file) for file in files]
        written.extend(write_design_table(cases, layout.tables_dir(fidelity), design))
    return written
