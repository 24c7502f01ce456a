"""Mutation testing of the physics checks: apply each declared one-line mutation to a copy of
``src/``, run the tests declared to catch it, and report the survivors.

Usage (from anywhere; about 20-40 s per mutation on a 2-core machine, most of it numba
compiling the mutated copy's kernel)::

    python mutation/run.py                  # every mutation of mutation/mutations.yaml
    python mutation/run.py --only kernel-stage4-force-time diff-half-digit-slack
    python mutation/run.py --list           # ids, files and the tests that must catch them

Each mutation (``mutations.yaml``) names a file under ``src/thesis_repro/``, a text that occurs
exactly once in it and lies on one line, its replacement, the test selection (pytest arguments)
that must fail, and why the change is a meaningful error. A mutation is *killed* when that
selection fails (pytest exit code 1). Every mutation runs in its own temporary copy of ``src/``
with ``PYTHONPATH`` pointing at it (checked: the copy is what ``import thesis_repro`` loads) and
its own empty ``NUMBA_CACHE_DIR`` and kernel cache (``THESIS_REPRO_KERNEL_CACHE``: the generated
kernel sources), so a mutated kernel is really recompiled (numba's cache
does not see changes in the modules a jitted function inlines or in the constants it reads).
First every selection runs on an unmutated copy: it must pass.

Prints one line per mutation, the survivors with their reason, the score (killed / total) and
the run time; exits 1 if any mutation survived or errored.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

REPO_ROOT = Path(__file__).resolve().parents[1]
MUTATIONS_FILE = Path(__file__).with_name("mutations.yaml")
FIELDS = ("id", "file", "find", "replace", "tests", "why")


def load_mutations(path: Path = MUTATIONS_FILE) -> list[dict]:
    """The declared mutations, checked against the source (ValueError naming the bad entry)."""
    mutations = yaml.safe_load(path.read_text())
    seen = set()
    for entry in mutations:
        name = entry.get("id", "?")
        if set(entry) != set(FIELDS):
            raise ValueError(f"{path}: mutation {name!r}: fields must be exactly {', '.join(FIELDS)}")
        if name in seen:
            raise ValueError(f"{path}: mutation id {name!r} is declared twice")
        seen.add(name)
        if "\n" in entry["find"] or "\n" in entry["replace"] or entry["find"] == entry["replace"]:
            raise ValueError(f"{path}: mutation {name!r}: find and replace must differ and each lie on one line")
        text = (REPO_ROOT / "src" / "thesis_repro" / entry["file"]).read_text()
        if text.count(entry["find"]) != 1:
            raise ValueError(f"{path}: mutation {name!r}: the text occurs {text.count(entry['find'])} times in "
                             f"{entry['file']} (must be exactly once)")
        if not isinstance(entry["tests"], list) or not entry["tests"]:
            raise ValueError(f"{path}: mutation {name!r}: tests must be a non-empty list of pytest arguments")
    return mutations


def make_copy(workdir: Path, mutation: dict | None) -> dict:
    """Copy ``src/`` into ``workdir``, apply ``mutation``, return the environment that runs the copy."""
    shutil.copytree(REPO_ROOT / "src", workdir / "src", ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    if mutation is not None:
        target = workdir / "src" / "thesis_repro" / mutation["file"]
        target.write_text(target.read_text().replace(mutation["find"], mutation["replace"]))
    env = dict(os.environ)
    env.update(PYTHONPATH=str(workdir / "src"), NUMBA_CACHE_DIR=str(workdir / "numba-cache"),
               THESIS_REPRO_KERNEL_CACHE=str(workdir / "kernel-cache"),
               PYTHONDONTWRITEBYTECODE="1")
    env.pop("CI", None)
    loaded = subprocess.run([sys.executable, "-c", "import thesis_repro; print(thesis_repro.__file__)"],
                            env=env, cwd=REPO_ROOT, capture_output=True, text=True)
    if not loaded.stdout.strip().startswith(str(workdir / "src")):
        raise RuntimeError(f"the copy is not what python imports: {loaded.stdout.strip()} {loaded.stderr.strip()}")
    return env


def run_tests(tests: list[str], env: dict, timeout_s: float) -> tuple[int | None, str]:
    """pytest's exit code (None on timeout) and the tail of its output."""
    command = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *tests]
    try:
        done = subprocess.run(command, env=env, cwd=REPO_ROOT, capture_output=True, text=True, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        return None, f"timed out after {timeout_s:.0f} s"
    return done.returncode, "\n".join((done.stdout + done.stderr).strip().splitlines()[-15:])


def outcome(code: int | None) -> str:
    """killed (the tests failed), survived (they passed), timeout, or error (collection/usage/...)."""
    if code is None:
        return "timeout"
    return {0: "survived", 1: "killed"}.get(code, "error")


def run_one(mutation: dict | None, selections: list[list[str]], timeout_s: float, keep: bool) -> tuple[str, float, str]:
    """(outcome, seconds, output tail) of one mutation (``None``: the unmutated baseline), running
    each test selection in turn in the same copy (the baseline has many; a mutation has one)."""
    start = time.perf_counter()
    workdir = Path(tempfile.mkdtemp(prefix="thesis-repro-mutation-"))
    try:
        env = make_copy(workdir, mutation)
        for tests in selections:
            code, tail = run_tests(tests, env, timeout_s)
            if code != 0:
                break
    finally:
        if keep:
            print(f"  kept {workdir}")
        else:
            shutil.rmtree(workdir, ignore_errors=True)
    return outcome(code), time.perf_counter() - start, tail


def main(argv=None) -> int:
    """Command line: run the mutations, print the report; exit 1 on a survivor or error."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--only", nargs="+", metavar="ID", help="run only these mutations")
    parser.add_argument("--list", action="store_true", help="list the mutations and exit")
    parser.add_argument("--timeout", type=float, default=900.0, help="seconds per mutation (default 900)")
    parser.add_argument("--keep", action="store_true", help="keep the temporary copies (their paths are printed)")
    parser.add_argument("--no-baseline", action="store_true", help="skip the unmutated run of all selections")
    args = parser.parse_args(argv)
    mutations = load_mutations()
    if args.only:
        unknown = set(args.only) - {m["id"] for m in mutations}
        if unknown:
            parser.error(f"unknown mutation id(s): {', '.join(sorted(unknown))}")
        mutations = [m for m in mutations if m["id"] in args.only]
    if args.list:
        for m in mutations:
            print(f"{m['id']:40s} {m['file']:34s} {' '.join(m['tests'])}")
        return 0
    started = time.perf_counter()
    if not args.no_baseline:
        selections = [list(s) for s in dict.fromkeys(tuple(m["tests"]) for m in mutations)]
        result, seconds, tail = run_one(None, selections, args.timeout, args.keep)
        print(f"baseline (unmutated, {len(selections)} selections): {result.replace('survived', 'passes')} "
              f"in {seconds:.0f} s", flush=True)
        if result != "survived":
            print(tail)
            print("the unmutated copy must pass every selection; fix that first")
            return 1
    results = []
    for index, mutation in enumerate(mutations, 1):
        result, seconds, tail = run_one(mutation, [mutation["tests"]], args.timeout, args.keep)
        results.append((mutation, result, seconds, tail))
        print(f"[{index:2d}/{len(mutations)}] {result:8s} {seconds:6.0f} s  {mutation['id']}", flush=True)
    killed = [r for r in results if r[1] in ("killed", "timeout")]
    bad = [r for r in results if r[1] not in ("killed", "timeout")]
    for mutation, result, _, tail in bad:
        print(f"\n{result.upper()}: {mutation['id']} ({mutation['file']}: {mutation['find']!r} -> "
              f"{mutation['replace']!r})\n  why it matters: {mutation['why']}\n  tests: {' '.join(mutation['tests'])}")
        if result == "error":
            print("  " + tail.replace("\n", "\n  "))
    total = time.perf_counter() - started
    print(f"\nscore: {len(killed)}/{len(results)} killed ({len(bad)} survived or errored); "
          f"run time {total / 60:.1f} min")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
