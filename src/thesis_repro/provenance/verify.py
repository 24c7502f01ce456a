"""``thesis-repro verify``: were these numbers made by this code with these settings?

The source is a run crate (a directory with ``ro-crate-metadata.json``, or its ``.zip``) or a
results directory. Two checks (docs/provenance.md):

* **hashes** (always; alone with ``--hashes``): every file a crate lists against its SHA-256 in
  the crate, and every case file against its run record: the file's SHA-256 as written, else
  the SHA-256 of its data variables (:func:`thesis_repro.storage.tracking.data_sha256`). A file
  that no longer matches is named with the command that regenerates it.
* **re-run** (unless ``--hashes``): a sample of the cases (by default one per design type and
  fidelity, the fastest of each; ``--sample N`` more, ``--all`` every case) is simulated again
  from its recorded configuration in this environment and its data hash compared with the
  record's. The thesis fidelity must match bit for bit; the corrected fidelity may differ in
  the last bits under other numpy/numba/LLVM versions and passes within
  :data:`CORRECTED_RTOL` of each data variable's largest magnitude.
"""

from __future__ import annotations

import json
import tempfile
import zipfile
from collections import defaultdict
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import NamedTuple
from urllib.parse import unquote, urlparse

import numpy as np
import xarray as xr

from thesis_repro.config.case import config_hash
from thesis_repro.errors import ProvenanceError
from thesis_repro.provenance import project
from thesis_repro.provenance.run_crate import CONFIGURATION_FILE, README_FILE, WORKFLOW_FOLDER
from thesis_repro.solver.simulate import simulate_many
from thesis_repro.storage.netcdf import result_dataset
from thesis_repro.storage.provenance import package_versions
from thesis_repro.storage.tracking import data_sha256, file_sha256
from thesis_repro.storage.tracking.records import run_record_files

#: Largest difference of a re-run corrected case from its file, relative to each data
#: variable's largest magnitude: float64 rounding under another compiler, not physics.
CORRECTED_RTOL = 1e-9
#: The crate's own files (not outputs of the run: they carry no checksum to check).
CRATE_OWN_FILES = (README_FILE, project.METADATA_FILE)
#: The packages whose versions decide the bits of a re-run.
NUMERIC_PACKAGES = ("numpy", "numba", "llvmlite", "python")


class Case(NamedTuple):
    """A case file of the source: its path relative to the results, where it is, its run record."""

    relative: str
    path: Path
    record: dict

    @property
    def row(self) -> dict:
        return self.record.get("tracking", {}).get("row", {})

    @property
    def case(self) -> dict:
        return json.loads(self.row["config_json"])


class Source(NamedTuple):
    """What verify checks: the case files, every listed file with its SHA-256 (crates), and how a
    file is regenerated (``results_label``: the results directory as the workflow names it)."""

    label: str
    cases: list[Case]
    listed: dict[str, tuple[Path, str | None]]
    results_label: str


class Check(NamedTuple):
    """One checked file: ``ok`` or not, and what was found."""

    relative: str
    ok: bool
    detail: str


# --------------------------------------------------------------------------------------------
# The source: a crate (directory or zip) or a results directory
# --------------------------------------------------------------------------------------------


def _entity_path(crate_dir: Path, identifier: str) -> Path:
    if identifier.startswith("file://"):
        return Path(unquote(urlparse(identifier).path))
    return crate_dir / unquote(identifier)


def _crate_source(crate_dir: Path, label: str) -> Source:
    try:
        graph = {e["@id"]: e for e in json.loads((crate_dir / project.METADATA_FILE).read_text())["@graph"]}
        root = graph[graph[project.METADATA_FILE]["about"]["@id"]]
        workflow = graph[root["mainEntity"]["@id"]]
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise ProvenanceError(f"{label}: not an RO-Crate ({project.METADATA_FILE} unreadable: {error})") from None
    if str(workflow.get("name", "")).startswith(project.NAME) and CONFIGURATION_FILE not in graph:
        raise ProvenanceError(f"{label}: the repository's Workflow RO-Crate, not a run crate (write one with "
                              f"`thesis-repro crate RESULTS`)")
    if not str(workflow.get("name", "")).startswith(project.NAME):
        raise ProvenanceError(f"{label}: a crate of another project (its main workflow is "
                              f"{workflow.get('name', workflow['@id'])!r}, not thesis-repro's)")
    listed = {}
    for identifier, entity in graph.items():
        relative = entity.get("name", identifier) if identifier.startswith("file://") else unquote(identifier)
        if "File" not in np.atleast_1d(entity.get("@type", [])) or relative in CRATE_OWN_FILES or \
                relative.startswith(f"{WORKFLOW_FOLDER}/"):
            continue
        listed[relative] = (_entity_path(crate_dir, identifier), entity.get("sha256"))
    missing = [relative for relative, (path, _) in listed.items() if not path.is_file()]
    if missing:
        raise ProvenanceError(f"{label}: {len(missing)} of the {len(listed)} files the crate lists are missing "
                              f"(first: {missing[0]}); a published crate needs --include-data")
    cases = []
    for relative, (path, _) in sorted(listed.items()):
        record = relative[:-3] + ".json" if relative.endswith(".nc") else None
        if record in listed and Path(relative).parts[0] == "runs":
            cases.append(Case(relative, path, json.loads(listed[record][0].read_text())))
    configuration = json.loads((crate_dir / CONFIGURATION_FILE).read_text())
    return Source(label, cases, listed, str(configuration.get("results_dir", "results")))


def _results_source(results_dir: Path, label: str) -> Source:
    cases = []
    for record in run_record_files(results_dir):
        content = json.loads(record.read_text())
        path = record.with_name(content.get("netcdf", record.stem + ".nc"))
        cases.append(Case(path.relative_to(results_dir).as_posix(), path, content))
    if not cases:
        raise ProvenanceError(f"{label}: no run records under runs/ (not the results of `snakemake -j2`)")
    return Source(label, cases, {}, label)


def open_source(path: Path | str, workspace: Path) -> Source:
    """The :class:`Source` at ``path``: a crate directory, a crate ``.zip`` (extracted into
    ``workspace``) or a results directory; bad input raises :class:`ProvenanceError`."""
    path = Path(path)
    label = str(path)
    if path.is_file() and zipfile.is_zipfile(path):
        with zipfile.ZipFile(path) as archive:
            archive.extractall(workspace)
        path = workspace
    if not path.exists():
        raise ProvenanceError(f"{label}: no such file or directory")
    if (path / project.METADATA_FILE).is_file():
        return _crate_source(path, label)
    if path.is_dir() and (path / "runs").is_dir():
        return _results_source(path, label)
    raise ProvenanceError(f"{label}: neither a run crate ({project.METADATA_FILE}, or its .zip) nor a results "
                          f"directory (runs/)")


# --------------------------------------------------------------------------------------------
# Hashes
# --------------------------------------------------------------------------------------------


def stored_data_sha256(path: Path) -> str:
    """The data hash of a case file as stored (no CF decoding), as the run record computed it."""
    with xr.open_dataset(path, mask_and_scale=False, decode_times=False, decode_timedelta=False) as dataset:
        return data_sha256(dataset.load())


def regenerate_command(source: Source, relative: str) -> str:
    """The command that writes ``relative`` (a results file) again."""
    return f"snakemake -j2 --forcerun {source.results_label}/{relative}"


def _case_hash(case: Case, file_sha: str) -> Check:
    row = case.row
    if case.record.get("status") == "diverged":
        return Check(case.relative, True, "diverged case: status-only file (no data to hash)")
    if row.get("output_sha256") == file_sha:
        return Check(case.relative, True, "file as written (SHA-256 of the run record)")
    try:
        data = stored_data_sha256(case.path)
    except (OSError, ValueError, KeyError) as error:
        return Check(case.relative, False, f"unreadable as NetCDF ({type(error).__name__})")
    if data == row.get("data_sha256"):
        return Check(case.relative, True, "data as written (its attributes changed since)")
    recorded = str(row.get("data_sha256"))[:12]
    return Check(case.relative, False, f"data hash {data[:12]}… is not the run record's {recorded}…")


def check_hashes(source: Source) -> list[Check]:
    """Every file the crate lists against its SHA-256, and every case file against its run record."""
    paths = {relative: path for relative, (path, _) in source.listed.items()}
    paths.update({case.relative: case.path for case in source.cases})
    present = {relative: path for relative, path in paths.items() if path.is_file()}
    with ThreadPoolExecutor(max_workers=4) as pool:
        sha = dict(zip(present, pool.map(file_sha256, present.values()), strict=True))
    checks = []
    case_files = {case.relative for case in source.cases}
    for relative, (_, expected) in sorted(source.listed.items()):
        if expected is None:
            checks.append(Check(relative, False, "the crate records no SHA-256 for it"))
        elif relative not in case_files:
            checks.append(Check(relative, True, "SHA-256 of the crate") if sha.get(relative) == expected else
                          Check(relative, False, f"SHA-256 is not the crate's {expected[:12]}…"))
    for case in source.cases:
        if case.relative not in sha:
            checks.append(Check(case.relative, False, "missing"))
            continue
        check = _case_hash(case, sha[case.relative])
        listed = source.listed.get(case.relative)
        if check.ok and listed is not None and listed[1] is not None and listed[1] != sha[case.relative]:
            check = Check(case.relative, False, f"SHA-256 is not the crate's {listed[1][:12]}…")
        checks.append(check)
    return checks


# --------------------------------------------------------------------------------------------
# Re-running a sample
# --------------------------------------------------------------------------------------------


def sample(cases: list[Case], size: int | None) -> list[Case]:
    """The cases to re-run: every one for ``size`` None; else one per (design type, fidelity),
    the fewest RK4 steps of each first (a diverged case, whose re-run checks only its divergence
    step, after the cases that ran to the end), round robin over the groups up to ``size`` (at least one
    per group)."""
    runnable = [c for c in cases if c.record.get("status") in ("ok", "diverged") and c.row.get("config_json")]
    if size is None:
        return runnable
    groups = defaultdict(list)
    for case in sorted(runnable, key=lambda c: (c.record.get("status") != "ok",  # a diverged case only if no other
                                                c.record.get("n_steps") or c.row.get("n_steps") or 0, c.relative)):
        groups[(case.case["absorber"]["type"], case.case["fidelity"])].append(case)
    chosen, rank = [], 0
    while len(chosen) < max(size, len(groups)) and any(rank < len(g) for g in groups.values()):
        chosen += [g[rank] for _, g in sorted(groups.items()) if rank < len(g)]
        rank += 1
    return chosen[:max(size, len(groups))]


def _versions_note(case: Case) -> str:
    recorded = json.loads(case.row.get("package_versions") or "{}")
    here = package_versions()
    changed = [f"{name} {recorded.get(name)} -> {here.get(name)}" for name in NUMERIC_PACKAGES
               if recorded.get(name) != here.get(name)]
    return ("; expected with other versions than the run's: " + ", ".join(changed)) if changed else \
        "; same numpy/numba/llvmlite/python versions as the run: not expected"


def _close(case: Case, dataset: xr.Dataset) -> float:
    """The largest difference of ``dataset`` from the stored case file, relative to each data
    variable's largest magnitude."""
    worst = 0.0
    with xr.open_dataset(case.path, mask_and_scale=False, decode_times=False, decode_timedelta=False) as stored:
        for name in dataset.data_vars:
            new, old = np.asarray(dataset[name].values, float), np.asarray(stored[name].values, float)
            if new.shape != old.shape:
                return float("inf")
            scale = float(np.max(np.abs(old))) or 1.0
            worst = max(worst, float(np.max(np.abs(new - old))) / scale)
    return worst


def rerun(cases: list[Case]) -> list[Check]:
    """Simulate ``cases`` again from their recorded configurations and compare."""
    configurations = []
    for case in cases:
        configuration = case.case
        if config_hash(configuration) != case.row.get("config_hash"):
            raise ProvenanceError(f"{case.relative}: its run record's configuration does not have its config hash")
        configurations.append(configuration)
    checks = []
    for case, configuration, result in zip(cases, configurations, simulate_many(configurations), strict=True):
        if case.record.get("status") == "diverged":
            same = result.status == "diverged" and result.n_steps == case.record.get("step")
            checks.append(Check(case.relative, same, f"re-run diverged at step {result.n_steps} "
                                                     f"(recorded {case.record.get('step')})"))
            continue
        dataset = result_dataset(result, configuration)
        data = data_sha256(dataset)
        if data == case.row.get("data_sha256"):
            checks.append(Check(case.relative, True, "re-run bit for bit (data hash)"))
        elif configuration["fidelity"] == "corrected" and (worst := _close(case, dataset)) <= CORRECTED_RTOL:
            checks.append(Check(case.relative, True, f"re-run within {CORRECTED_RTOL:g} (largest relative difference "
                                                     f"{worst:.1e}){_versions_note(case)}"))
        else:
            checks.append(Check(case.relative, False, f"re-run data hash {data[:12]}… is not the record's "
                                                      f"{case.row.get('data_sha256', '')[:12]}…{_versions_note(case)}"))
    return checks


def verify(path: Path | str, size: int | None = 8, hashes_only: bool = False, out=print) -> int:
    """Check ``path`` (crate or results) and print what matched; 0 only when everything matches."""
    with tempfile.TemporaryDirectory(prefix="thesis-repro-verify-") as workspace:
        source = open_source(path, Path(workspace))
        checks = check_hashes(source)
        bad = [c for c in checks if not c.ok]
        out(f"hashes: {len(checks)} files checked, {len(checks) - len(bad)} match, {len(bad)} do not")
        for check in bad:
            out(f"  DIFFERS {check.relative}: {check.detail}; regenerate: {regenerate_command(source, check.relative)}")
        reruns = [] if hashes_only else rerun(sample(source.cases, size))
        if reruns:
            failed = [c for c in reruns if not c.ok]
            out(f"re-run: {len(reruns)} cases in this environment, {len(reruns) - len(failed)} match, "
                f"{len(failed)} differ")
            for check in reruns:
                out(f"  {'match  ' if check.ok else 'DIFFERS'} {check.relative}: {check.detail}")
            bad += failed
    out("verify: everything checked matches" if not bad else f"verify: {len(bad)} file(s) do not match")
    return 0 if not bad else 1
