"""``thesis-repro verify``: the hash check and the re-run of a sample, and what they found."""

from __future__ import annotations

import tempfile
from pathlib import Path

from thesis_repro.provenance.verify.hashes import check_hashes, regenerate_command
from thesis_repro.provenance.verify.rerun import rerun, sample
from thesis_repro.provenance.verify.source import open_source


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
