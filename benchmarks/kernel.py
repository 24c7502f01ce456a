"""Kernel speed: µs per RK4 step of one case and per case-step of lane batches, side by side in one run.

    python benchmarks/kernel.py [--steps 100000] [--repeat 5] [--lanes 1 8 16 32]
                                [--fidelity thesis corrected] [--structures] [--workflow-batches]

Prints, per fidelity, ``us_per_step fidelity=F VALUE`` (one case, ``simulate``: the batch of
one), then ``us_per_case_step fidelity=F batch=B VALUE`` for
each lane count B, with lanes sharing the speed (``shared``: one excitation, forces once
per stage) and not sharing it (``speeds``: every lane its own rpm), and the ratio to the
single case. Every variant runs ``--steps`` RK4 steps; the variants are interleaved
and repeated ``--repeat`` times and the best time is kept (the machines are shared and
noisy). Compilation is excluded (its time is printed once per specialisation).
``--structures`` adds the padding measurement: a roller batch, a free-end batch and the
two mixed in one padded batch. ``--workflow-batches`` times the batches the workflow runs
(:mod:`thesis_repro.scheduling`): full batches of the workflow's lane count (16 float32, 8
float64) of one structure at a time — free end and dampers, flywheels, rollers, elastomers —
spanning two speeds, each in its fidelity's kernel *family* (the one specialisation the
workflow compiles for all of them: padded to the family's union structure, the coefficients
every design shares baked), printed as ``variant=wf_STRUCTURE``; compare them with the
job-level numbers of ``benchmarks/workflow.py``.
"""

from __future__ import annotations

import argparse
import copy
import time

from thesis_repro.config.case import case_config
from thesis_repro.config.loader import load_config
from thesis_repro.solver import batch
from thesis_repro.solver.simulate import simulate as simulate_single

FAMILY = ["free_end", "ideal_1", "ideal_10", "ideal_100", "flywheel_1", "flywheel_2", "flywheel_3"]
SPEEDS = [1500, 2000, 2500, 3000, 3500, 4000, 4500, 5000, 5500, 6000]


def short_case(config, design, rpm, fidelity, steps, tag=0):
    """A case that runs exactly ``steps`` steps: a window of steps/200 samples from step 1.

    ``tag`` changes the amplitude limit by a harmless amount so that equal cases stay
    separate lanes (identical cases would share one lane)."""
    case = copy.deepcopy(case_config(config, design, rpm, fidelity))
    solver = case.solver
    solver.update(window="after_skip", t_skip=-1.0, revolutions=1e6,
                  n_samples=steps // solver["sample_every"], amplitude_limit=1.0 + 1e-3 * tag)
    return case


def lane_cases(config, fidelity, lanes, shared, steps, designs=FAMILY):
    """``lanes`` cases of one structure: the designs in turn, at 4000 rev/min or at
    ``SPEEDS`` in turn (each lane its own speed when ``lanes`` <= 10, else repeated)."""
    cases = []
    for i in range(lanes):
        rpm = 4000 if shared else SPEEDS[i % len(SPEEDS)] + 10 * (i // len(SPEEDS))
        cases.append(short_case(config, designs[i % len(designs)], rpm, fidelity, steps, tag=i))
    return cases


#: The designs of each structure of the workflow (``--workflow-batches``).
WORKFLOW_STRUCTURES = {
    "plain": ["free_end", "ideal_1", "ideal_10", "ideal_100"],
    "flywheel": ["flywheel_1", "flywheel_2", "flywheel_3"],
    "roller": ["roller_1", "roller_2", "roller_4", "roller_5", "roller_6", "roller_7", "roller_8", "roller_9"],
    "elastomer": ["elastomer_1", "elastomer_2"],
}


def family_specs(config, fidelity, steps):
    """The kernel family of each chain length of ``fidelity`` as the workflow builds it: the
    specification :func:`thesis_repro.solver.batch.plan` gives all designs across speeds."""
    cases = [short_case(config, design, rpm, fidelity, steps, tag=k)
             for k, (design, rpm) in enumerate((d, r) for ds in WORKFLOW_STRUCTURES.values() for d in ds
                                               for r in (SPEEDS[0], SPEEDS[-1]))]
    batches, _ = batch.plan(cases)
    return {b.spec.n_points: b.spec for b in batches}


def workflow_batch(config, fidelity, structure, steps, specs):
    """A full workflow batch of ``structure``: the family's lane count, two speeds, and its spec."""
    designs = WORKFLOW_STRUCTURES[structure]
    probe = batch.plan([short_case(config, designs[0], 4000, fidelity, steps)])[0][0]
    spec = specs[probe.spec.n_points]
    cases = [short_case(config, designs[i % len(designs)], SPEEDS[3 + (2 * i) // spec.lanes], fidelity, steps, tag=i)
             for i in range(spec.lanes)]
    return cases, spec


def time_batch(cases, **options):
    """Seconds per case-step of one batch (compilation excluded)."""
    batches, inputs = batch.plan(cases, **options)
    assert len(batches) == 1, f"{len(batches)} batches"
    results = batch.run_batch(batches[0], inputs)
    total = sum(r.wall_time_s for _, r in results)  # wall shared among lanes: sum = batch wall
    steps = max(r.n_steps for _, r in results)
    return total / steps / len(batches[0].lanes)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--lanes", type=int, nargs="+", default=[1, 8, 16, 32])
    parser.add_argument("--fidelity", nargs="+", default=["thesis", "corrected"])
    parser.add_argument("--structures", action="store_true")
    parser.add_argument("--workflow-batches", action="store_true")
    args = parser.parse_args()
    config = load_config()
    variants = {}
    for fidelity in args.fidelity:
        variants[(fidelity, "single", 1)] = lambda f=fidelity: simulate_single(
            short_case(config, "free_end", 4000, f, args.steps)).us_per_step * 1e-6
        for lanes in args.lanes:
            for mode in ("shared", "speeds"):
                if lanes == 1 and mode == "speeds":
                    continue
                cases = lane_cases(config, fidelity, lanes, mode == "shared", args.steps)
                variants[(fidelity, mode, lanes)] = lambda c=cases, n=lanes: time_batch(c, lanes=n)
        if args.structures:
            roller = [f"roller_{k}" for k in (1, 2, 4, 5, 6, 7, 8, 9)]
            free = lane_cases(config, fidelity, 8, True, args.steps)
            rollers = lane_cases(config, fidelity, 8, True, args.steps, designs=roller)
            variants[(fidelity, "free8", 8)] = lambda c=free: time_batch(c, lanes=8)
            variants[(fidelity, "roller8", 8)] = lambda c=rollers: time_batch(c, lanes=8)
            variants[(fidelity, "padded16", 16)] = lambda c=free + rollers: time_batch(c, lanes=16, mix="pad")
            cases16 = lane_cases(config, fidelity, 16, True, args.steps)
            variants[(fidelity, "perlane16", 16)] = lambda c=cases16: time_batch(c, lanes=16, bake=False)
            if fidelity == "corrected":
                variants[(fidelity, "reciprocal16", 16)] = lambda c=cases16: time_batch(
                    c, lanes=16, division="reciprocal")
        if args.workflow_batches:
            specs = family_specs(config, fidelity, args.steps)
            for structure in WORKFLOW_STRUCTURES:
                if fidelity == "thesis" and structure == "elastomer":
                    continue  # the thesis elastomer diverges within 100 steps: nothing to time
                cases, spec = workflow_batch(config, fidelity, structure, args.steps, specs)
                variants[(fidelity, f"wf_{structure}", spec.lanes)] = lambda c=cases, s=spec: time_batch(c, spec=s)
    # compile (or load) everything first and report the time per specialisation
    for key, run in variants.items():
        start = time.perf_counter()
        run()
        print(f"# first run (compile or load + run) {key}: {time.perf_counter() - start:.1f} s", flush=True)
    best = {key: float("inf") for key in variants}
    for _ in range(args.repeat):
        for key, run in variants.items():
            best[key] = min(best[key], run())
    for fidelity in args.fidelity:
        single = best[(fidelity, "single", 1)] * 1e6
        print(f"us_per_step fidelity={fidelity} {single:.3f}")
        for key, value in best.items():
            if key[0] != fidelity or key[1] == "single":
                continue
            us = value * 1e6
            name = "" if key[1] in ("shared", "speeds") else f" variant={key[1]}"
            mode = key[1] if key[1] in ("shared", "speeds") else "shared"
            print(f"us_per_case_step fidelity={fidelity} batch={key[2]} {us:.4f}   ({mode}{name}; "
                  f"ratio to single {single / us:.2f}x)")


if __name__ == "__main__":
    main()
