"""The analysis (spectral) settings of a case's metrics, and the checks made before
anything runs: FFT length a power of two, band below Nyquist.
"""

from __future__ import annotations

from dataclasses import asdict

from thesis_repro.config.case import Case, case_config
from thesis_repro.config.configuration import Config
from thesis_repro.errors import ConfigError
from thesis_repro.solver.window import check_window
from thesis_repro.spectral import band_bins, window_analysis, window_statistics

# --------------------------------------------------------------------------------------------
# Analysis (spectral) settings of the metrics, and the checks made before anything runs
# --------------------------------------------------------------------------------------------


def analysis_settings(case: Case) -> dict:
    """Settings of the band statistics of a case's output window.

    ``n_samples`` = ``solver.n_samples`` (FFT length N, a power of two),
    ``sample_rate_hz`` = 1 / (``solver.sample_every`` × ``solver.dt``) [Hz] (5000 Hz in the
    thesis), ``band_hz`` = the thesis band (150, 550) [Hz], ``convention`` = ``"psplot"``,
    ``points`` = (10, 19).
    """
    solver = case.solver
    analysis = asdict(window_analysis(solver["n_samples"], solver["sample_every"], solver["dt"]))
    return {**analysis, "n_samples": solver["n_samples"], "band_hz": list(analysis["band_hz"]),
            "points": list(analysis["points"])}


def _source_of(case: Case, config: Config | None, key: str) -> str:
    """Where a solver value of a case came from: the fidelities file, or a --set override."""
    if config is not None:
        entry = config.fidelity_table.get(case.fidelity, {}).get("solver", {})
        if entry.get(key) == case.solver[key]:
            return config.sources.fidelities
        return f"--set {key}={case.solver[key]!r} (case {case.design} at {case.rpm:g} rev/min)"
    return f"case {case.design} at {case.rpm:g} rev/min"


def check_analysis_settings(case: Case, config: Config | None = None) -> None:
    """Reject a case whose output window cannot give the band statistics.

    The FFT length ``solver.n_samples`` must be a power of two, and the band (150–550 Hz)
    must lie below the Nyquist frequency of the sample rate 1 / (``sample_every`` × ``dt``).
    Raises :class:`~thesis_repro.errors.ConfigError` naming the file (the fidelities file,
    or the ``--set`` override when ``config`` shows the value was overridden), the entry
    (the fidelity) and the field.
    """
    settings = analysis_settings(case)
    solver = case.solver
    fidelity = case.fidelity
    n = solver["n_samples"]
    if isinstance(n, float) and n.is_integer():
        n = int(n)
    if isinstance(n, bool) or not isinstance(n, int) or n < 2 or n & (n - 1):
        raise ConfigError(f"{_source_of(case, config, 'n_samples')}: {fidelity}.solver.n_samples: {n!r} is not a "
                          f"power of two; the FFT of the band statistics needs N = 2^k samples (thesis: 4096)")
    rate = settings["sample_rate_hz"]
    low, high = settings["band_hz"]
    if high > rate / 2:
        longest = int(1.0 / (2 * high * solver["dt"]))
        raise ConfigError(
            f"{_source_of(case, config, 'sample_every')}: {fidelity}.solver.sample_every: "
            f"{solver['sample_every']} steps of dt = {solver['dt']:g} s sample at {rate:g} Hz, whose Nyquist "
            f"frequency {rate / 2:g} Hz is below the band {low:g}-{high:g} Hz; allowed: sample_every <= {longest}")
    try:
        band_bins(n, rate, tuple(settings["band_hz"]), settings["convention"])
    except ValueError as error:  # anything else the spectral module refuses
        raise ConfigError(f"{_source_of(case, config, 'n_samples')}: {fidelity}.solver: {error}") from None


def check_workflow(settings: Config) -> None:
    """Check every case of a workflow configuration before any job is scheduled.

    For each fidelity × design × speed of ``settings`` (from
    :func:`thesis_repro.config.loader.load_workflow_config`): the output window fills before
    the run ends (:func:`thesis_repro.solver.window.check_window`; it depends on the fidelity's
    solver settings and the speed, not on the design) and :func:`check_analysis_settings`
    passes. Raises :class:`ConfigError` naming the file, the entry and the field.
    """
    fidelities_file = settings.sources.fidelities
    for fidelity in settings.fidelities:
        for rpm in settings.speeds_rpm:
            for index, design in enumerate(settings.designs):
                case = case_config(settings, design, rpm, fidelity)
                check_analysis_settings(case, settings)
                if index == 0:
                    try:
                        check_window(case)
                    except ValueError as error:
                        raise ConfigError(f"{fidelities_file}: {fidelity}.solver: {error} (design {design!r})") \
                            from None


def case_metrics(case: Case, result, dataset) -> tuple[dict[str, float], dict | None]:
    """Band statistics of a simulated case and their settings, or ``({}, None)``.

    Computed (:func:`thesis_repro.spectral.window_statistics`, FFT amplitude in inch) when
    the output window is complete: status ``ok`` and ``solver.n_samples`` samples (4096 in
    the thesis) with a valid FFT length and band.
    """
    settings = analysis_settings(case)
    solver = case.solver
    if result.status != "ok" or dataset.sizes.get("sample") != settings["n_samples"]:
        return {}, None
    try:
        metrics = window_statistics(dataset, window_analysis(solver["n_samples"], solver["sample_every"],
                                                             solver["dt"]))
    except ValueError:  # not analysable (e.g. not a power of two): record no metrics
        return {}, None
    return metrics, settings


