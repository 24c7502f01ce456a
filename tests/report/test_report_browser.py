"""The report in a real browser: headless Chromium renders it offline, from the file.

Chromium (Debian's ``chromium``) is installed by ``.ci/run``; without it the test is skipped
with the reason. The page must open from ``file://`` with no server, every thesis table and
figure anchor must be in the rendered DOM, no id may repeat, every in-page link and SVG
reference (``href="#…"``, ``url(#…)``) must have its target, no image may fail to load (the
page's own load handler counts them into ``data-broken-images``), and a screenshot is saved.
"""

from __future__ import annotations

import re
import shutil
import subprocess

import pytest

import helpers.report as report_support
from thesis_repro.report.catalogue import FIGURES, TABLES

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
#: Give up on a browser that has not finished after this long (a hang, not a timing check).
TIMEOUT_S = 300

pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed (.ci/run installs Debian's "
                                                         "chromium: apt-get install -y chromium)")


def chromium(profile, *args: str) -> subprocess.CompletedProcess:
    """Run headless Chromium offline with a throw-away profile."""
    command = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
               "--disable-background-networking", "--disable-component-update", "--disable-sync",
               "--disable-dev-shm-usage", f"--user-data-dir={profile}", "--virtual-time-budget=20000", *args]
    return subprocess.run(command, capture_output=True, text=True, timeout=TIMEOUT_S)


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    return report_support.small_results(tmp_path_factory)


def test_report_renders_offline_with_every_anchor(small, tmp_path):
    url = small.report.resolve().as_uri()
    done = chromium(tmp_path / "profile-dom", "--dump-dom", url)
    assert done.returncode == 0, done.stderr[-2000:]
    dom = done.stdout
    assert "<title>Pope (1997) regenerated" in dom
    all_ids = re.findall(r'\bid="([^"]+)"', dom)
    ids = set(all_ids)
    assert len(all_ids) > 1000 and len(ids) == len(all_ids), \
        f"ids repeat: {sorted(i for i in ids if all_ids.count(i) > 1)[:20]}"
    missing = [f"table-{n}" for n in TABLES if f"table-{n}" not in ids]
    missing += [f"figure-{n}" for n in FIGURES if f"figure-{n}" not in ids]
    assert not missing, f"anchors missing from the rendered page: {missing}"
    for anchor in re.findall(r'href="#([^"]+)"', dom):  # contents links and SVG xlink:href
        assert anchor in ids, f"link to #{anchor} has no target"
    for anchor in re.findall(r'url\(#([^)]+)\)', dom):  # SVG clip paths and markers
        assert anchor in ids, f"url(#{anchor}) has no target"
    match = re.search(r'<body[^>]*data-broken-images="(\d+)"', dom)
    assert match, "the page's load handler did not run (no data-broken-images on <body>)"
    assert match.group(1) == "0"
    images = re.findall(r"<img\b[^>]*>", dom)
    assert re.search(r'data-images="(\d+)"', dom).group(1) == str(len(images))
    assert dom.count("<svg") >= 40  # the computed figures, inline


def test_report_screenshot(small, tmp_path):
    shot = tmp_path / "report.png"
    done = chromium(tmp_path / "profile-shot", "--hide-scrollbars", "--window-size=1280,2400",
                    f"--screenshot={shot}", small.report.resolve().as_uri())
    assert done.returncode == 0, done.stderr[-2000:]
    data = shot.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert (width, height) == (1280, 2400)
    assert len(data) > 50_000  # a rendered page, not a blank one
    shutil.copy(shot, small.root / "report.png")  # kept beside the test report for a look
