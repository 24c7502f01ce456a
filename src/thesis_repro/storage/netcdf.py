"""NetCDF output of a case: the time series, CF-style attributes and full provenance.

Layout of ``results/runs/{fidelity}/{design}/{rpm}.nc``:

* dimensions ``sample`` (the output samples) and ``point`` (mass points 1…n), and
  ``absorber_dof`` when the absorber adds rotational DOFs;
* coordinates ``time`` (true time t = step × dt, s; along ``sample``), ``point``, ``step``;
* data variables ``displacement`` (in) and ``rotation`` (rad) of every point,
  ``listing_time`` (the program's T, s, which drifts in float32), and
  ``absorber_rotation`` (rad) for extra DOFs;
* global attributes: design, rpm, fidelity, every switch and solver setting, the design
  parameters as designed (``design_*``) and as run (``effective_*``, with ``design_changes``
  saying what a switch changed), the effective configuration (JSON) and its SHA-256, code version, package
  versions, host, wall time and µs per RK4 step.

Files are written atomically (temporary file in the same folder, then rename).

Beside each case file the workflow keeps a *run record* ``{rpm}.json`` (:func:`write_run_record`):
the case's status (``ok``, ``window_incomplete`` or ``diverged``), its config hash, and for a
diverged case the error, step and time. A diverged case of the workflow also gets a
*status-only* case file (:func:`diverged_dataset`: the attributes ``status = "diverged"``,
``error``, ``diverged_step``, ``diverged_time_s`` and the case's provenance, no data variables),
so that every case has both of its declared output files; the printed elastomer program
diverges, and that is a result the tables and the report show.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
from pathlib import Path

import numpy as np
import xarray as xr

from thesis_repro.config.case import Case
from thesis_repro.errors import DivergenceError
from thesis_repro.solver.result import SimulationResult
from thesis_repro.storage.atomic import interrupts_deferred
from thesis_repro.storage.provenance import code_version, host, package_versions

FORMAT_VERSION = "2"  # 2: dimension sample (was time), CF-1.8 compliant


def cf_attributes(history: str, source: str) -> dict:
    """The CF-1.8 global attributes of every NetCDF file of thesis-repro: ``Conventions``,
    ``history`` (UTC time stamp, what wrote the file, the package version) and ``source``."""
    created = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    version = package_versions()["thesis-repro"]
    return {"Conventions": "CF-1.8", "history": f"{created} {history} (thesis-repro {version})", "source": source}


def _attr(value):
    """netCDF attributes cannot be booleans or None: store those as int / text."""
    if isinstance(value, bool):
        return int(value)
    if value is None:
        return "none"
    if isinstance(value, (int, float, str, np.integer, np.floating)):
        return value
    return json.dumps(value)


def _int32(values: np.ndarray, name: str) -> np.ndarray:
    """``values`` as int32 (CF 1.8 has no 64-bit integers); a value beyond int32 raises ValueError."""
    if values.size and int(np.abs(values).max()) > np.iinfo(np.int32).max:
        raise ValueError(f"{name}: {int(np.abs(values).max())} does not fit the int32 of a CF-1.8 NetCDF file")
    return values.astype(np.int32)


def _title(case: Case) -> str:
    return (f"thesis-repro: {case.absorber.get('title', case.design)} at {case.rpm} rev/min, "
            f"{case.fidelity} fidelity")


def _identity(case: Case, status: str) -> dict:
    """The attributes naming the case a file holds (design, rpm [rev/min], fidelity) and its ``status``."""
    return {"format_version": FORMAT_VERSION, "design": case.design, "design_type": case.absorber["type"],
            "rpm": float(case.rpm), "rpm_units": "rev/min", "fidelity": case.fidelity, "status": status}


def _configuration(case: Case) -> dict:
    """The effective configuration (JSON), its SHA-256 and the time the file was made (UTC)."""
    return {"config_hash": case.config_hash, "config_json": json.dumps(case.to_dict(), sort_keys=True),
            "created": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")}


def _prefixed(prefix: str, values: dict) -> dict:
    """``values`` as attributes ``{prefix}_{key}`` (booleans and None made storable, :func:`_attr`)."""
    return {f"{prefix}_{k}": _attr(v) for k, v in values.items()}


def result_dataset(result: SimulationResult, case: Case, allow_incomplete: bool = False) -> xr.Dataset:
    """An :class:`xarray.Dataset` of one case with CF-style attributes and provenance.

    ``allow_incomplete`` (the user asked to keep a run whose window did not fill) is recorded
    as the attribute ``window_incomplete_allowed`` (0 or 1).
    """
    n = result.n_points
    points = np.arange(1, n + 1, dtype=np.int32)
    data_vars = {
        "displacement": (("sample", "point"), result.displacement, {
            "units": "in", "long_name": "vertical displacement of the mass point"}),
        "rotation": (("sample", "point"), result.rotation, {
            "units": "rad", "long_name": "rotation (slope) of the mass point"}),
        "listing_time": (("sample",), result.listing_time, {
            "units": "s", "long_name": "time variable T of the program at the sample",
            "comment": "accumulated as T = T + D1*.5 in the working precision; in float32 it runs at "
                       "0.953674 x real time for 0.5 s <= T < 8 s (time_drift switch)"}),
    }
    coords = {
        # elapsed model time, not a calendar: units "s" and neither standard_name "time" nor
        # axis "T", with which CF 4.4 asks for "<unit> since <epoch>" (README, Outputs)
        "time": ("sample", result.true_time, {"units": "s", "long_name": "time since start, t = step * dt"}),
        "point": ("point", points, {"long_name": "mass point number (1 = pulley end)", "units": "1"}),
        "step": ("sample", _int32(result.step, "step"), {"long_name": "RK4 step number of the sample", "units": "1"}),
    }
    if result.extra_dof_names:
        data_vars["absorber_rotation"] = (("sample", "absorber_dof"), result.positions[:, 2 * n:], {
            "units": "rad", "long_name": "rotation of the absorber's extra degrees of freedom"})
        coords["absorber_dof"] = ("absorber_dof", list(result.extra_dof_names))
    attrs = {
        "title": _title(case),
        **cf_attributes(f"{case.design} at {case.rpm} rev/min ({case.fidelity}) simulated",
                        "W. S. Pope (1997), Appendix A listings; see docs/fidelity-switches.md"),
        **_identity(case, result.status),
        "window_incomplete_allowed": int(allow_incomplete),
        "n_steps": result.n_steps,
        "wall_time_s": result.wall_time_s,
        "us_per_step": result.us_per_step,
        **_configuration(case),
        **_prefixed("switch", case.switches),
        **_prefixed("solver", case.solver),
        **_prefixed("design", {k: v for k, v in case.absorber.items() if k not in ("title", "description")}),
    }
    # the values the absorber ran with: the design's own unless a switch changed them (then a note says how)
    designed = {k: v for k, v in case.absorber.items() if k not in ("type", "title", "description")}
    attrs.update(_prefixed("effective", {**designed, **result.effective}))
    attrs["design_changes"] = "; ".join(result.notes) or "none: the design runs as designed"
    attrs.update(_prefixed("code", code_version()))
    attrs.update({f"version_{k.replace('-', '_')}": v for k, v in package_versions().items()})  # CF 2.3 names
    attrs.update(_prefixed("host", host()))
    return xr.Dataset(data_vars=data_vars, coords=coords, attrs=attrs)


def diverged_dataset(case: Case, error: DivergenceError) -> xr.Dataset:
    """The status-only case file of a diverged case: no data variables, the attributes
    ``status`` (``diverged``), ``error``, ``diverged_step``, ``diverged_time_s`` [s] and the
    case's identity and provenance (design, rpm [rev/min], fidelity, config hash and JSON)."""
    return xr.Dataset(attrs={
        "title": _title(case) + " (diverged: no time series)",
        "Conventions": "CF-1.8",
        **_identity(case, "diverged"),
        "error": str(error),
        "diverged_step": int(error.step),
        "diverged_time_s": float(error.time_s),
        "diverged_time_s_units": "s",
        **_configuration(case),
        **_prefixed("solver", case.solver),
        **_prefixed("code", code_version()),
        **_prefixed("host", host()),
    })


def write_atomic(dataset: xr.Dataset, path: Path | str) -> Path:
    """Write ``dataset`` to ``path`` via a temporary file and a rename.

    A killed or failed write leaves at most a ``.tmp`` file, never a file at ``path``
    that looks complete.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    # CF 2.5.1: no _FillValue on coordinate variables (xarray adds NaN to float ones)
    encoding = {name: {"_FillValue": None} for name in dataset.coords if dataset[name].dtype.kind == "f"}
    try:
        with interrupts_deferred():  # a Ctrl-C inside to_netcdf would deadlock xarray's file lock
            dataset.to_netcdf(temporary, engine="netcdf4", encoding=encoding)
            os.replace(temporary, path)
    finally:
        if temporary.exists():
            temporary.unlink()
    return path
