"""Data of the report's sections beyond the thesis, as NetCDF files under
``results/beyond/`` written by the workflow (``workflow/rules/report.smk``).

* :func:`modes_dataset` — damped natural frequencies [Hz], damping ratios and displacement
  mode shapes of each design at one speed (:mod:`thesis_repro.frequency.modal`);
* :func:`campbell_dataset` — natural frequencies against speed with the critical speeds
  (:mod:`thesis_repro.frequency.campbell`);
* :func:`agreement_dataset` — band statistics of the workflow's corrected RK4 runs against
  the exact periodic steady state (:mod:`thesis_repro.frequency.steady_state`);
* :func:`sweep_dataset` — the dense sweep of one design (:func:`thesis_repro.frequency.steady_state.sweep`);
* :func:`tuning_dataset` — the tuned absorber of one design for each speed range, with the
  free end's objective and the RK4 check of the winner (:mod:`thesis_repro.frequency.tuning`).

All of it is the corrected fidelity's linear machine (float64, exact time, real moments). A
design whose machine has a rigid-body mode (a zero eigenvalue, e.g. an absorber ring on a damper
alone) has no natural frequencies and no steady state: each analysis leaves it out, names it in
the dataset's ``skipped`` attribute (:func:`rigid_body_skip`) and goes on with the others.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from thesis_repro.config.case import case_config
from thesis_repro.config.configuration import Config
from thesis_repro.frequency.campbell import LINEAR_FIDELITY, campbell, critical_grid, critical_speeds, engine_orders
from thesis_repro.frequency.linear import linear_model
from thesis_repro.frequency.modal import RigidBodyModeError, modes
from thesis_repro.frequency.steady_state import responses, sweep
from thesis_repro.frequency.tuning import band_energy, tune, verify
from thesis_repro.model.absorbers.registry import absorber_type
from thesis_repro.reproduction.band_tables import STATISTIC_FIELDS, read_rows
from thesis_repro.spectral import THESIS_POINTS
from thesis_repro.storage.layout import Layout, run_file

#: The design the tuned absorbers are compared with.
BASELINE_DESIGN = "free_end"
#: Agreement required between RK4 and the steady state (1e-3 relative): the report's check of
#: agreement.nc and the robustness study's refusal (thesis_repro.studies.robustness.outcomes).
AGREEMENT = 1e-3


@dataclass(frozen=True)
class ResonanceEvidence:
    """The thesis's resonance (``frequency_hz`` [Hz] at ``rpm`` [rev/min]) against a Campbell
    diagram: its engine order ``order`` (frequency over the speed in rev/s), the nearest half
    order ``nearest_order``, and the natural frequency ``nearest_hz`` [Hz] of ``design`` nearest
    to it at that speed."""

    frequency_hz: float
    rpm: float
    order: float
    nearest_order: float
    design: str
    nearest_hz: float


def resonance_evidence(campbell_data: xr.Dataset, resonance: dict) -> ResonanceEvidence:
    """Where the thesis's ``resonance`` (``{"rpm", "frequency_hz"}``, config/report.yaml) lies in
    ``campbell_data`` (:func:`campbell_dataset`): the free end's natural frequencies, or the first
    design's without it, interpolated at its speed."""
    data = campbell_data
    rpm, hz = float(resonance["rpm"]), float(resonance["frequency_hz"])
    order = hz / (rpm / 60.0)
    nearest_order = round(order * 2) / 2
    design = "free_end" if "free_end" in data["design"].values else str(data["design"].values[0])
    frequencies = data["frequency_hz"].sel(design=design).interp(rpm=rpm).values
    nearest = float(frequencies[np.nanargmin(np.abs(frequencies - hz))])
    return ResonanceEvidence(hz, rpm, order, nearest_order, design, nearest)


def _designs(config: Config, designs) -> list[str]:
    designs = list(designs)
    unknown = [d for d in designs if d not in config.design_table]
    if not designs or unknown:
        raise ValueError(f"designs: need designs of the designs file; unknown: {', '.join(unknown) or 'none given'}")
    return designs


def rigid_body_skip(design: str, error: RigidBodyModeError) -> str:
    """One line naming ``design`` and why the frequency-domain analyses skip it."""
    return f"design {design}: skipped by the frequency-domain analyses: its linear model ({LINEAR_FIDELITY}) {error}"


def _skipped_attrs(skipped: list[str]) -> dict:
    return {"skipped": "; ".join(skipped)} if skipped else {}


def real_shapes(shapes: np.ndarray, n_points: int) -> np.ndarray:
    """Displacement parts (first ``n_points`` rows) of complex mode shapes, each rotated to
    be real at its largest displacement and scaled to 1 there: (n_points, n_modes)."""
    y = shapes[:n_points]
    largest = y[np.argmax(np.abs(y), axis=0), np.arange(y.shape[1])]
    return np.real(y / largest)


def modes_dataset(config: Config, designs, rpm: float, n_modes: int) -> xr.Dataset:
    """Lowest ``n_modes`` damped modes of each design at ``rpm`` [rev/min]: ``frequency_hz``,
    ``natural_frequency_hz`` [Hz], ``damping_ratio`` [-] (design, mode) and ``shape``
    (design, mode, point) [normalised displacement] of the chain points 1…19."""
    found_modes, skipped = {}, []
    for design in _designs(config, designs):
        try:
            found_modes[design] = modes(linear_model(case_config(config, design, float(rpm), LINEAR_FIDELITY)))
        except RigidBodyModeError as error:
            skipped.append(rigid_body_skip(design, error))
    designs = list(found_modes)
    n_points = int(config.model["shaft"]["n_points"])
    values = {name: np.full((len(designs), n_modes), np.nan)
              for name in ("frequency_hz", "natural_frequency_hz", "damping_ratio")}
    shape = np.full((len(designs), n_modes, n_points), np.nan)
    for i, design in enumerate(designs):
        found = found_modes[design]
        count = min(n_modes, found.frequency_hz.size)
        values["frequency_hz"][i, :count] = found.frequency_hz[:count]
        values["natural_frequency_hz"][i, :count] = found.natural_frequency_hz[:count]
        values["damping_ratio"][i, :count] = found.damping_ratio[:count]
        shape[i, :count] = real_shapes(found.shapes[:, :count], n_points).T
    units = {"frequency_hz": "Hz", "natural_frequency_hz": "Hz", "damping_ratio": "1"}
    return xr.Dataset(
        {**{name: (("design", "mode"), array, {"units": units[name]}) for name, array in values.items()},
         "shape": (("design", "mode", "point"), shape, {"units": "1", "long_name": "displacement mode shape, "
                                                                                  "largest component 1"})},
        coords={"design": designs, "mode": np.arange(1, n_modes + 1), "point": np.arange(1, n_points + 1)},
        attrs={"rpm": float(rpm), "fidelity": LINEAR_FIDELITY, **_skipped_attrs(skipped)})


def campbell_dataset(config: Config, designs, rpms, n_modes: int) -> xr.Dataset:
    """Campbell diagram of each design over ``rpms`` [rev/min]: ``frequency_hz``,
    ``damping_ratio`` (design, rpm, mode), the order lines ``order_frequency_hz`` (rpm,
    order), and the critical speeds along ``critical`` (design, order, mode, rpm, Hz, ζ)."""
    rpms = np.asarray(rpms, dtype=np.float64)
    orders = engine_orders(550.0, float(rpms[-1]))
    speed_range = (float(rpms[0]), float(rpms[-1]))
    by_design, found, skipped = {}, [], []
    for design in _designs(config, designs):
        try:
            by_design[design] = campbell(config, design, rpms, n_modes=n_modes, orders=orders)
            # the critical speeds bracket on their own 50 rev/min grid: the table above when it is that grid
            same_grid = np.array_equal(critical_grid(speed_range), rpms)
            found += [(design, c) for c in critical_speeds(config, design, speed_range, orders=orders, n_modes=n_modes,
                                                           table=by_design[design] if same_grid else None)]
        except RigidBodyModeError as error:
            skipped.append(rigid_body_skip(design, error))
    if not by_design:
        raise ValueError("; ".join(skipped))
    designs, tables = list(by_design), list(by_design.values())
    critical = {"critical_design": np.array([d for d, _ in found], dtype=object),
                **{f"critical_{name}": np.array([getattr(c, name) for _, c in found], dtype=np.float64)
                   for name in ("order", "rpm", "frequency_hz", "damping_ratio")},
                "critical_mode": np.array([c.mode for _, c in found], dtype=np.int32)}
    return xr.Dataset(
        {"frequency_hz": (("design", "rpm", "mode"), np.stack([t["frequency_hz"].values for t in tables]),
                          {"units": "Hz", "long_name": "damped natural frequency"}),
         "damping_ratio": (("design", "rpm", "mode"), np.stack([t["damping_ratio"].values for t in tables]),
                           {"units": "1"}),
         "order_frequency_hz": (("rpm", "order"), tables[0]["order_frequency_hz"].values, {"units": "Hz"}),
         **{name: (("critical",), values) for name, values in critical.items()}},
        coords={"design": designs, "rpm": ("rpm", rpms, {"units": "rev/min"}), "mode": tables[0]["mode"].values,
                "order": ("order", orders, {"units": "1"})},
        attrs={"fidelity": LINEAR_FIDELITY, **_skipped_attrs(skipped)})


def agreement_dataset(config: Config, results_dir, designs) -> xr.Dataset:
    """RK4 (the workflow's corrected runs, from ``results/tables/corrected``) against the
    exact steady state, for every design and workflow speed with an ``ok`` run of the same
    configuration: ``rk4_{stat}``, ``steady_{stat}`` [in] and ``relative_{stat}`` =
    steady / RK4 − 1 along ``case`` (with ``design``, ``rpm``)."""
    rows, skipped = [], []
    for design in _designs(config, designs):
        table_path = Layout(results_dir).table(LINEAR_FIDELITY, design)[0]
        table = read_rows(table_path) if table_path.is_file() else {}
        checked = []
        for rpm in config.speeds_rpm:
            case = case_config(config, design, rpm, LINEAR_FIDELITY)  # the workflow's value: its hash
            row = table.get(run_file(LINEAR_FIDELITY, design, rpm))
            if row is not None and row["status"] == "ok" and row["config_hash"] == case.config_hash:
                checked.append((case, row))
        if not checked:
            continue
        try:  # every speed of the design from one linear model (steady_state.responses)
            states = list(responses(checked[0][0], [case.rpm for case, _ in checked], points=THESIS_POINTS))
        except RigidBodyModeError as error:
            skipped.append(rigid_body_skip(design, error))
            continue
        rows += [(design, float(case.rpm), {k: row[k] for k in STATISTIC_FIELDS}, state.statistics())
                 for (case, row), state in zip(checked, states, strict=True)]
    data = {"design": (("case",), np.array([r[0] for r in rows], dtype=object)),
            "rpm": (("case",), np.array([r[1] for r in rows]), {"units": "rev/min"})}
    for name in STATISTIC_FIELDS:
        rk4 = np.array([r[2][name] for r in rows])
        steady = np.array([r[3][name] for r in rows])
        data[f"rk4_{name}"] = (("case",), rk4, {"units": "in"})
        data[f"steady_{name}"] = (("case",), steady, {"units": "in"})
        data[f"relative_{name}"] = (("case",), steady / rk4 - 1 if rows else rk4, {"units": "1"})
    return xr.Dataset(data, attrs={"fidelity": LINEAR_FIDELITY,
                                   "comment": "RK4: 150 revolutions from rest, last 4096 samples; steady: exact "
                                              "periodic solution, same sample times", **_skipped_attrs(skipped)})


def sweep_dataset(config: Config, design: str, rpms, max_order: float) -> xr.Dataset:
    """The dense sweep of ``design`` over ``rpms`` [rev/min]
    (:func:`thesis_repro.frequency.steady_state.sweep`), or, for a design with a rigid-body
    mode, a dataset without data whose ``skipped`` attribute says so."""
    try:
        return sweep(config, design, rpms, max_order=max_order)
    except RigidBodyModeError as error:
        return xr.Dataset(attrs={"design": design, "fidelity": LINEAR_FIDELITY,
                                 "skipped": rigid_body_skip(design, error)})


def tuning_dataset(config: Config, design: str, bounds: dict, ranges, n_speeds: int,
                   max_evaluations: int) -> xr.Dataset:
    """The tuned ``design`` for each speed range of ``ranges`` [rev/min]: ``best`` (range,
    parameter) in the parameters' units; ``objective``, ``start_objective``,
    ``baseline_objective`` (the free end) J [in]; the RK4 check at mid range: ``check_rpm``,
    ``check_steady``, ``check_rk4`` [in]; ``evaluations``."""
    names = list(bounds)
    parameters = absorber_type(config.design(design)["type"]).PARAMETERS
    best, found = [], {k: [] for k in ("objective", "start_objective", "baseline_objective", "check_rpm",
                                       "check_steady", "check_rk4", "evaluations")}
    results, middles = [], []
    for low, high in ranges:
        result = tune(config, design, bounds, (low, high), n_speeds=n_speeds, max_evaluations=max_evaluations)
        results.append(result)
        middles.append(float(result.rpms[len(result.rpms) // 2]))
    checks = verify(config, design, [(result.parameters, middle) for result, middle in zip(results, middles,
                                                                                             strict=True)])
    for result, (rpm, steady, rk4) in zip(results, checks, strict=True):
        best.append([float(result.parameters[n]) for n in names])
        for key, value in (("objective", result.objective), ("start_objective", result.start_objective),
                           ("baseline_objective", band_energy(config, BASELINE_DESIGN, result.rpms)),
                           ("check_rpm", rpm), ("check_steady", steady), ("check_rk4", rk4),
                           ("evaluations", result.evaluations)):
            found[key].append(value)
    ranges = np.asarray(ranges, dtype=np.float64)
    return xr.Dataset(
        {"best": (("range", "parameter"), np.array(best)),
         "lower_bound": (("parameter",), np.array([bounds[n][0] for n in names])),
         "upper_bound": (("parameter",), np.array([bounds[n][1] for n in names])),
         "start": (("parameter",), np.array([float(config.design(design)[n]) for n in names])),
         "unit": (("parameter",), np.array([parameters[n].unit for n in names], dtype=object)),
         **{key: (("range",), np.array(values), {"units": "in"} if key not in ("check_rpm", "evaluations")
                  else {}) for key, values in found.items()},
         "range_low": (("range",), ranges[:, 0], {"units": "rev/min"}),
         "range_high": (("range",), ranges[:, 1], {"units": "rev/min"})},
        coords={"range": np.arange(len(ranges)), "parameter": names},
        attrs={"design": design, "design_type": config.design(design)["type"],
               "baseline": BASELINE_DESIGN, "n_speeds": n_speeds, "max_evaluations": max_evaluations,
               "objective": "mean over the range's speeds of the band sum at point 19 (in)"})
