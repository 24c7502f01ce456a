"""Dense speed sweep: batched against per-speed frequency-domain steady state, and against RK4.

    python benchmarks/steady_state.py [--design free_end] [--step 10] [--rk4-rpm 3000 5000]

Runs the frequency-domain sweep 1500–6000 rev/min every --step rev/min
(:func:`thesis_repro.frequency.steady_state.sweep`, compilation and the one-off force series excluded:
one linear model and one eigendecomposition per design, the Woodbury update for a speed-dependent
machine), then the same speeds one :func:`~thesis_repro.frequency.steady_state.steady_state` at a
time (a linear model and an eigendecomposition per speed: what the sweep did for the rollers and
elastomers before), side by side, with the largest relative difference of their band statistics;
then one corrected-fidelity RK4 case at each --rk4-rpm speed. RK4 time scales with the number
of steps, 150 revolutions / (rpm/60) / dt, so the RK4 time of the whole sweep is estimated as
(measured µs per step) × (total steps of all its speeds). Prints both times and their ratio.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from thesis_repro.config.case import case_config
from thesis_repro.config.loader import load_config
from thesis_repro.frequency.steady_state import steady_state, sweep
from thesis_repro.solver.inputs import run_end_time
from thesis_repro.solver.simulate import simulate


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--design", default="free_end")
    parser.add_argument("--step", type=float, default=10.0, help="rev/min between sweep speeds")
    parser.add_argument("--rk4-rpm", type=float, nargs="+", default=[3000.0, 5000.0])
    args = parser.parse_args()
    config = load_config()
    rpms = np.arange(1500.0, 6000.0 + args.step / 2, args.step)

    steady_state(case_config(config, args.design, 3000.0, "corrected"))  # force series, numba, caches
    start = time.perf_counter()
    table = sweep(config, args.design, rpms)
    sweep_s = time.perf_counter() - start
    print(f"frequency_domain_sweep_s {sweep_s:.2f}   ({rpms.size} speeds, {args.design}, batched)")
    start = time.perf_counter()
    single = [steady_state(case_config(config, args.design, float(rpm), "corrected")).statistics() for rpm in rpms]
    single_s = time.perf_counter() - start
    gap = max(abs(table[stat].sel(point=p).values[i] / row[f"{stat}_{p}"] - 1)
              for i, row in enumerate(single) for stat in ("sum", "max") for p in table["point"].values)
    print(f"per_speed_steady_states_s {single_s:.2f}   (ratio per-speed/batched {single_s / sweep_s:.1f}; largest "
          f"relative difference of the band statistics {gap:.1e})")

    per_step = []
    for rpm in args.rk4_rpm:
        result = simulate(case_config(config, args.design, rpm, "corrected"))
        per_step.append(result.wall_time_s / result.n_steps)
        print(f"rk4_case_s rpm={rpm:g} {result.wall_time_s:.2f}   ({result.n_steps} steps, "
              f"{1e6 * per_step[-1]:.3f} us/step)")
    solver = case_config(config, args.design, 3000.0, "corrected")["solver"]
    steps = sum(run_end_time(case_config(config, args.design, float(rpm), "corrected")) / solver["dt"]
                for rpm in rpms)
    rk4_s = float(np.mean(per_step)) * steps
    print(f"rk4_sweep_estimated_s {rk4_s:.1f}   ({steps:.3g} steps at {1e6 * np.mean(per_step):.3f} us/step)")
    print(f"ratio rk4/frequency_domain {rk4_s / sweep_s:.0f}")


if __name__ == "__main__":
    main()
