"""The evidence for the corrected fidelity's numerics: RK4 time step and run length against the
exact periodic steady state (docs/corrected-numerics.md).

    python benchmarks/corrected_numerics.py [--designs free_end flywheel_3 elastomer_2 roller_8]
                                            [--speeds 1500 6000] [--revolutions 30 60 150 300]
                                            [--dt 1e-6 2e-6]

For every design: the RK4 stability limit of the time step from the linear model's eigenvalues
(:meth:`~thesis_repro.frequency.modal.Modes.rk4_step_limit`) and the slowest free motion's decay
time τ = −1/Re λ [s]. Then, for every design × speed × variant (each
``--dt`` at the fidelity's run length, and each ``--revolutions`` at the fidelity's time step; the
sampling interval ``sample_every × dt`` kept at the fidelity's 200 µs), the worst relative
difference of the band statistics (sum and max at points 10 and 19) between RK4 and the exact
steady state of the same case and window, and the RK4 steps the variant takes. The variants run
as one lane batch (``simulate_many``); the steady state is :func:`steady_state`.
"""

from __future__ import annotations

import argparse

import numpy as np

from thesis_repro.config.case import apply_overrides, case_config
from thesis_repro.config.loader import load_config
from thesis_repro.frequency.linear import linear_model
from thesis_repro.frequency.modal import modes
from thesis_repro.frequency.steady_state import steady_state
from thesis_repro.solver.simulate import simulate_many
from thesis_repro.spectral import THESIS_POINTS, band_statistics

FIDELITY = "corrected"


def worst_agreement(case: dict, result) -> float:
    """max over points 10, 19 and sum/max of |steady / RK4 − 1| (NaN if the run is not ok)."""
    if result.status != "ok":
        return float("nan")
    exact = steady_state(case, points=THESIS_POINTS).statistics()
    worst = 0.0
    for point in THESIS_POINTS:
        found = band_statistics(result.displacement[:, point - 1].astype(np.float64))
        for name in ("sum", "max"):
            worst = max(worst, abs(exact[f"{name}_{point}"] / getattr(found, name) - 1))
    return worst


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--designs", nargs="+", default=["free_end", "flywheel_3", "elastomer_2", "roller_8"])
    parser.add_argument("--speeds", nargs="+", type=float, default=[1500.0, 6000.0], help="rev/min")
    parser.add_argument("--revolutions", nargs="+", type=int, default=[30, 60, 150, 300])
    parser.add_argument("--dt", nargs="+", type=float, default=[1e-6, 2e-6], help="s")
    args = parser.parse_args()
    config = load_config()
    solver = config.fidelity(FIDELITY)["solver"]
    interval = solver["dt"] * solver["sample_every"]
    window_s = solver["n_samples"] * interval

    for design in args.designs:
        found = modes(linear_model(case_config(config, design, args.speeds[0], FIDELITY)))
        print(f"modes design={design} dt_stability_limit_us={found.rk4_step_limit() * 1e6:.3f} "
              f"slowest_tau_s={-1 / np.log(found.decay_factor(1.0)):.3g}", flush=True)

    variants = [(dt, solver["revolutions"]) for dt in args.dt] + \
               [(solver["dt"], n) for n in args.revolutions if n != solver["revolutions"]]
    plan, cases = [], []
    for design in args.designs:
        for rpm in args.speeds:
            for dt, revolutions in variants:
                if revolutions * 60.0 / rpm < window_s + interval:
                    continue  # the window does not fit in the run
                every = int(round(interval / dt))
                plan.append((design, rpm, dt, revolutions))
                cases.append(apply_overrides(case_config(config, design, rpm, FIDELITY),
                                             [f"dt={dt!r}", f"sample_every={every}", f"revolutions={revolutions}"]))
    for (design, rpm, dt, revolutions), case, result in zip(plan, cases, simulate_many(cases), strict=True):
        print(f"agreement design={design} rpm={rpm:g} dt_us={dt * 1e6:g} revolutions={revolutions} "
              f"steps={result.n_steps} worst_relative={worst_agreement(case, result):.3e}", flush=True)


if __name__ == "__main__":
    main()
