"""Kernel speed: µs per RK4 step for one full case in each fidelity, side by side.

    python benchmarks/kernel.py [--design free_end] [--rpm 4000] [--repeat 3]

Prints one line per fidelity, ``us_per_step fidelity=NAME VALUE`` (best of --repeat runs,
compilation excluded), then the ratio of the two. Target on the 2-core project machines:
<= 0.5 µs per step (the original program built with gfortran -O2: about 0.9 µs).
"""

from __future__ import annotations

import argparse

from thesis_repro.config.case import case_config
from thesis_repro.config.loader import load_config
from thesis_repro.solver.simulate import simulate


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--design", default="free_end")
    parser.add_argument("--rpm", type=float, default=4000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    config = load_config()
    best = {}
    for fidelity in config["fidelities"]:
        case = case_config(config, args.design, args.rpm, fidelity)
        timings = [simulate(case) for _ in range(args.repeat)]
        best[fidelity] = min(result.us_per_step for result in timings)
        steps = timings[0].n_steps
        print(f"us_per_step fidelity={fidelity} {best[fidelity]:.3f}   ({steps} steps, "
              f"{args.design} at {args.rpm:g} rev/min)")
    names = list(best)
    if len(names) == 2:
        print(f"ratio {names[1]}/{names[0]} {best[names[1]] / best[names[0]]:.2f}")


if __name__ == "__main__":
    main()
