"""The hash check of ``thesis-repro verify``: every file a crate lists against its SHA-256, every
case file against its run record (as written, else its data variables)."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import xarray as xr

from thesis_repro.provenance.verify.source import Case, Check, Source
from thesis_repro.storage.tracking import data_sha256, file_sha256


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
