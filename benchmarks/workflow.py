"""The full reproduction's wall time, cold and warm, from an empty results directory; job time per rule.

    python benchmarks/workflow.py [--cores 2] [--workdir DIR] [--keep] [--cold] [--warm] [-- EXTRA SNAKEMAKE ARGS]

Runs ``snakemake -j CORES`` of the repository's Snakefile in an empty working directory (a
temporary one unless ``--workdir``), as a new user gets it, and prints for each run

* ``workflow_wall_s run=RUN VALUE``: the wall time of the whole run [s] (RUN ``cold``: an
  empty kernel cache, ``--cold``; ``warm``: the kernels cached; ``as_is``: the kernel cache
  as it is);
* ``rule_job_s run=RUN rule=NAME jobs=N VALUE``: the summed wall time of the jobs of each rule
  [s], ``rule_max_rss_mb …`` the largest peak memory of one of its jobs [MB] (what a cluster
  allocation must hold beside Snakemake itself) and ``rule_longest_job_s …``, from
  Snakemake's own benchmark files of the jobs (``{results}/benchmarks/``), largest time first;
  the simulation jobs are grouped by kernel family (``simulate_thesis_f32int_19p`` …);
* ``compile_s run=RUN VALUE``: the time the simulation jobs spent generating, compiling or
  loading kernels (from the job logs), part of the job times above;
* ``sim_us_per_case_step run=RUN family=F job_level=A kernel=B``: per kernel family, the
  simulation jobs' whole wall time per case-step (a case-step: one RK4 step of one
  trajectory) beside the kernel's own integration time per case-step in those jobs (their
  logs), and the ratio; compare ``kernel`` with ``benchmarks/kernel.py --workflow-batches``.

``--cold`` points ``THESIS_REPRO_KERNEL_CACHE`` at a new empty folder; ``--warm`` (after
``--cold``, or with the cache as it is) runs again from another empty results directory with
that cache. Without either, one run with the kernel cache as it is.
"""

from __future__ import annotations

import argparse
import csv
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
COMPILING = re.compile(r"\(\+ ([\d.]+) s compiling or loading the kernels\)")
INTEGRATED = re.compile(r"(\d+) case-steps \(([\d.]+) us per case-step\) in ([\d.]+) s")
FAMILY = re.compile(r"^(simulate_.+)_\d+$")


def rule_benchmarks(directory: Path) -> dict[str, list[tuple[float, float]]]:
    """``(s, max_rss MB)`` of every job, grouped by rule, from the benchmark files under
    ``directory``: ``{rule}.tsv`` for a rule of one job, ``{rule}/{job}.tsv`` for the others
    (the simulation jobs ``simulate/{job}.tsv`` grouped by their kernel family)."""
    per_rule: dict[str, list[tuple[float, float]]] = defaultdict(list)
    for path in sorted(directory.rglob("*.tsv")):
        parts = path.relative_to(directory).parts
        rule = parts[0].removesuffix(".tsv")
        if rule == "simulate" and len(parts) > 1 and (match := FAMILY.match(path.stem)):
            rule = match.group(1)
        with path.open() as handle:
            for row in csv.DictReader(handle, delimiter="\t"):
                rss = float(row["max_rss"]) if row["max_rss"] not in ("", "-", "NA") else float("nan")
                per_rule[rule].append((float(row["s"]), rss))
    return per_rule


def simulation_speed(results: Path) -> dict[str, tuple[float, float]]:
    """Per kernel family: (job wall µs, kernel µs) per case-step of its simulation jobs, from
    their benchmark files and logs (``integrated … case-steps … in … s``)."""
    totals: dict[str, list[float]] = defaultdict(lambda: [0.0, 0.0, 0.0])
    for log in sorted((results / "logs" / "simulate").glob("*.log")):
        match = INTEGRATED.search(log.read_text(errors="replace"))
        bench = results / "benchmarks" / "simulate" / f"{log.stem}.tsv"
        family = FAMILY.match(log.stem)
        if not (match and bench.is_file() and family):
            continue
        with bench.open() as handle:
            job_s = sum(float(row["s"]) for row in csv.DictReader(handle, delimiter="\t"))
        total = totals[family.group(1)]
        total[0] += int(match.group(1))
        total[1] += job_s
        total[2] += float(match.group(3))
    return {family: (s * 1e6 / steps, kernel * 1e6 / steps) for family, (steps, s, kernel) in totals.items() if steps}


def run(label: str, workdir: Path, cores: int, extra: list[str], env: dict) -> None:
    """One ``snakemake -j cores`` run in ``workdir`` (empty), and its report lines."""
    workdir.mkdir(parents=True, exist_ok=True)
    command = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile"), "--directory", str(workdir),
               "-j", str(cores), *extra]
    print("#", label, " ".join(command), f"(kernel cache {env.get('THESIS_REPRO_KERNEL_CACHE', 'default')})",
          flush=True)
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - start
    log = done.stdout + done.stderr
    (workdir / "benchmark-snakemake.log").write_text(log)
    if done.returncode != 0:
        print(log[-3000:], file=sys.stderr)
        raise SystemExit(f"snakemake failed (exit {done.returncode}); log in {workdir}/benchmark-snakemake.log")
    print(f"workflow_wall_s run={label} {wall:.1f}")
    results = workdir / "results"
    benchmarks = rule_benchmarks(results / "benchmarks")
    for rule, jobs in sorted(benchmarks.items(), key=lambda item: -sum(s for s, _ in item[1])):
        print(f"rule_job_s run={label} rule={rule} jobs={len(jobs)} {sum(s for s, _ in jobs):.1f}")
    for rule, jobs in sorted(benchmarks.items()):
        print(f"rule_max_rss_mb run={label} rule={rule} jobs={len(jobs)} {max(rss for _, rss in jobs):.0f}")
        print(f"rule_longest_job_s run={label} rule={rule} {max(s for s, _ in jobs):.1f}")
    compile_s = sum(float(m.group(1)) for path in (results / "logs").rglob("*.log")
                    for m in COMPILING.finditer(path.read_text(errors="replace")))
    print(f"compile_s run={label} {compile_s:.1f}")
    for family, (job_us, kernel_us) in sorted(simulation_speed(results).items()):
        print(f"sim_us_per_case_step run={label} family={family} job_level={job_us:.3f} kernel={kernel_us:.3f} "
              f"(ratio {job_us / kernel_us:.2f}x)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--workdir", type=Path, help="working directory (default: a new temporary one)")
    parser.add_argument("--keep", action="store_true", help="keep the temporary working directory")
    parser.add_argument("--cold", action="store_true", help="first run with an empty kernel cache")
    parser.add_argument("--warm", action="store_true", help="then run again with the kernels cached")
    parser.add_argument("extra", nargs="*", help="more snakemake arguments (after --)")
    args = parser.parse_args()
    root = args.workdir or Path(tempfile.mkdtemp(prefix="thesis-repro-workflow-"))
    env = dict(os.environ)
    runs = []
    if args.cold:
        env["THESIS_REPRO_KERNEL_CACHE"] = str(root / "kernel-cache")
        runs.append("cold")
    if args.warm:
        runs.append("warm")
    for label in runs or ["as_is"]:
        run(label, root / label if len(runs) > 1 else root, args.cores, args.extra, env)
    if args.workdir is None and not args.keep:
        shutil.rmtree(root)


if __name__ == "__main__":
    main()
