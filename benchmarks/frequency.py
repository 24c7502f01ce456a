"""The frequency-domain work of the workflow: modes and Campbell, the dense sweeps, the tuning.

    python benchmarks/frequency.py [--designs free_end roller_1] [--tuning-designs roller_7]
                                   [--range 1500 6000] [--repeat 3]

Old against new, side by side: run the same script on both checkouts in turn, e.g.

    farm-bench -n 3 --timeout 3000 --vs "sh -c 'PYTHONPATH=OLD/src exec python benchmarks/frequency.py \
        --repeat 1 >>/tmp/old.txt 2>&1'" -- sh -c 'PYTHONPATH=NEW/src exec python benchmarks/frequency.py \
        --repeat 1 >>/tmp/new.txt 2>&1'

(only public functions are timed, so the script runs on either). Prints the wall-clock time [s]
(best of --repeat, with the CPU time of that run) of

* the modal table and the Campbell diagram with its critical speeds of the designs, as rule
  ``beyond_modes`` computes them (:func:`thesis_repro.studies.beyond_thesis.modes_dataset`,
  :func:`~thesis_repro.studies.beyond_thesis.campbell_dataset`);
* the dense sweep of each design (default: every workflow design) over the report's grid
  (``beyond.sweep_rpm`` of config/report.yaml, 451 speeds), as rule ``beyond_sweep`` runs it
  (:func:`thesis_repro.frequency.steady_state.sweep`);
* one speed range (default 1500–6000 rev/min, the widest of ``tuning.ranges_rpm``) of each
  tuned design, with the report's bounds, ``n_speeds`` and ``max_evaluations``
  (:func:`thesis_repro.frequency.tuning.tune`, as ``tuning_dataset`` calls it per range,
  without its RK4 check);

then an estimate of all ``beyond_sweep`` and ``beyond_tuning`` jobs: the sum of the sweeps plus,
per tuned design, the number of configured ranges times its one-range time. Compilation, the
force series and the caches are warmed up first.
"""

from __future__ import annotations

import argparse
import time
from functools import partial

import numpy as np

from thesis_repro.config.case import case_config
from thesis_repro.config.loader import load_config
from thesis_repro.frequency.steady_state import steady_state, sweep
from thesis_repro.frequency.tuning import tune
from thesis_repro.studies.beyond_thesis import campbell_dataset, modes_dataset
from thesis_repro.studies.settings import load_report_settings


def best_time(work, repeat: int) -> tuple[float, float]:
    """The shortest of ``repeat`` wall-clock times [s] of ``work()``, and the process CPU time
    [s] of that run (on a shared machine the CPU time is the steadier of the two)."""
    times = []
    for _ in range(repeat):
        start, cpu = time.perf_counter(), time.process_time()
        work()
        times.append((time.perf_counter() - start, time.process_time() - cpu))
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", nargs="+", help="designs to sweep (default: the workflow's)")
    parser.add_argument("--tuning-designs", nargs="*", help="tuned designs to time (default: the report's)")
    parser.add_argument("--range", type=float, nargs=2, default=(1500.0, 6000.0), metavar=("LOW", "HIGH"),
                        help="speed range of the timed tuning [rev/min]")
    parser.add_argument("--repeat", type=int, default=3, help="runs per measurement (the best is printed)")
    args = parser.parse_args()
    config = load_config()
    settings = load_report_settings(config)
    designs = args.designs or list(config.designs)
    tuned = settings.tuning_designs if args.tuning_designs is None else args.tuning_designs

    steady_state(case_config(config, "free_end", 3000.0, "corrected"))  # force series, numba, caches
    for name, work in (("modes_s", partial(modes_dataset, config, designs, settings.modes_rpm, settings.n_modes)),
                       ("campbell_s", partial(campbell_dataset, config, designs, settings.campbell_rpm,
                                              settings.n_modes))):
        seconds = best_time(work, args.repeat)
        print(f"{name} {seconds[0]:.2f}   (cpu {seconds[1]:.2f}; {len(designs)} designs)", flush=True)
    sweeps = np.zeros(2)
    for design in designs:
        seconds = best_time(partial(sweep, config, design, settings.sweep_rpm, max_order=settings.sweep_max_order),
                            args.repeat)
        sweeps += seconds
        print(f"sweep_s design={design} {seconds[0]:.2f}   (cpu {seconds[1]:.2f}; {settings.sweep_rpm.size} speeds)",
              flush=True)
    tuning = np.zeros(2)
    for design in tuned:
        seconds = best_time(partial(tune, config, design, settings.tuning_designs[design], tuple(args.range),
                                    n_speeds=settings.tuning_n_speeds, max_evaluations=settings.tuning_max_evaluations),
                            args.repeat)
        tuning += len(settings.tuning_ranges) * np.array(seconds)
        print(f"tuning_range_s design={design} {seconds[0]:.2f}   (cpu {seconds[1]:.2f}; {args.range[0]:g}-"
              f"{args.range[1]:g} rev/min, {settings.tuning_n_speeds} speeds, <= {settings.tuning_max_evaluations} "
              f"evaluations)", flush=True)
    total = sweeps + tuning
    print(f"estimated_jobs_s {total[0]:.1f}   (cpu {total[1]:.1f}; sweeps {sweeps[0]:.1f}, cpu {sweeps[1]:.1f}; tuning "
          f"{tuning[0]:.1f}, cpu {tuning[1]:.1f}: {len(settings.tuning_ranges)} ranges per tuned design, without "
          f"the RK4 checks)")


if __name__ == "__main__":
    main()
