"""The workflow's rules write no results path of their own: every one comes from the
results layout (``LAYOUT``, a :class:`thesis_repro.storage.layout.Layout`, in
workflow/rules/common.smk), and a rule names another rule's output by name
(``rules.diff.output.json``), never by position in a list of paths.

The string literals of the Snakefile and every ``workflow/rules/*.smk`` are read with Python's
tokenizer (comments and docstrings are not paths): none may join ``RESULTS`` itself or name a
results folder or file of the layout. A job's log and benchmark are named by the job
(``LAYOUT.log("tables/{fidelity}")``): the argument of ``.log(`` or ``.benchmark(`` is a name,
not a path.
"""

from __future__ import annotations

import io
import re
import tokenize
from pathlib import Path

import pytest

from helpers import REPO_ROOT
from helpers.layout import EXPECTED

RULE_FILES = [REPO_ROOT / "Snakefile", *sorted((REPO_ROOT / "workflow" / "rules").glob("*.smk"))]
#: The results folders and files at the top of the layout (tests/storage/test_layout.py spells them out).
TOP_LEVEL = sorted({Path(expected).parts[1] for _, expected in EXPECTED.values()})
#: Rules that pick one output out of a list by position (``DIFF_OUTPUTS[1]``).
BY_POSITION = re.compile(r"\b[A-Z_]*OUTPUTS?\[\d+\]")


def path_literals(source: str) -> list[tuple[int, str]]:
    """(line, text) of every string literal of ``source`` that is neither a docstring (a
    triple-quoted string) nor the name given to ``.log(…)`` or ``.benchmark(…)``."""
    tokens = [t for t in tokenize.generate_tokens(io.StringIO(source).readline)
              if t.type not in (tokenize.NL, tokenize.NEWLINE, tokenize.COMMENT, tokenize.INDENT, tokenize.DEDENT)]
    found = []
    for index, token in enumerate(tokens):
        if token.type != tokenize.STRING:
            continue
        body = token.string.lstrip("rRbBfFuU")
        if body.startswith(('"""', "'''")):
            continue
        before = [t.string for t in tokens[max(0, index - 3):index]]
        if before[-3:] in ([".", "log", "("], [".", "benchmark", "("]):
            continue
        found.append((token.start[0], token.string))
    return found


def results_path_problems(source: str) -> list[str]:
    """Every results path a rule file writes itself, and every output picked by position."""
    problems = []
    for line, text in path_literals(source):
        body = text.lstrip("rRbBfFuU")[1:-1]
        named = [name for name in TOP_LEVEL
                 if body == name or body.startswith(f"{name}/") or f"/{name}/" in body or body.endswith(f"/{name}")]
        if "{RESULTS}" in body or body.startswith("results/"):
            problems.append(f"line {line}: {text} joins the results directory itself")
        elif named:
            problems.append(f"line {line}: {text} names the layout's {named[0]!r}")
    for number, text in enumerate(source.splitlines(), start=1):
        if BY_POSITION.search(text.split("#")[0]):
            problems.append(f"line {number}: {text.strip()} picks an output by position")
    return problems


@pytest.mark.parametrize("rule_file", RULE_FILES, ids=lambda p: p.relative_to(REPO_ROOT).as_posix())
def test_a_rule_file_takes_every_results_path_from_the_layout(rule_file):
    assert results_path_problems(rule_file.read_text()) == []


def test_the_check_finds_a_results_path_written_by_hand():
    rule = '''
rule diff:
    """Writes results/diff.md (a docstring is no path)."""
    output:
        markdown=f"{RESULTS}/diff.md",  # a comment with "results/diff.json" is no path either
        json=os.path.join(RESULTS, "diff.json"),
        agreement="results/beyond/agreement.nc",
    log:
        LAYOUT.log("tables/{fidelity}"),
    input:
        DIFF_OUTPUTS[1],
'''
    problems = results_path_problems(rule)
    assert [p.split(":")[0] for p in problems] == ["line 5", "line 6", "line 7", "line 11"], problems
    assert "joins the results directory" in problems[0] and "'diff.json'" in problems[1]
    assert "picks an output by position" in problems[-1]
    named = '    output:\n        LAYOUT.diff_json,\n    log:\n        LAYOUT.log("diff"),\n'
    assert results_path_problems(named) == []


def test_every_rule_file_is_read():
    assert {p.name for p in RULE_FILES} >= {"Snakefile", "common.smk", "tables.smk", "report.smk", "crate.smk"}
    scripts = {text for p in RULE_FILES for _, text in path_literals(p.read_text()) if text.startswith('"../scripts/')}
    assert '"../scripts/diff.py"' in scripts
    assert len(scripts) == len(list((REPO_ROOT / "workflow" / "scripts").glob("*.py")))
