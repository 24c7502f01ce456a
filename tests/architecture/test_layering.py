"""The folders are the architecture: every import in src/ goes down the layers, and none forms a cycle.

The layers, lowest first (docs/architecture.md): errors, model, config, solver, spectral,
frequency, storage, execution, reproduction, studies, report, provenance, and on top jobs and cli (the
only modules that may import every layer). A module may import its own layer and the layers
below; imports inside functions count like any other. The report renders only: no module of
report/ imports a simulating or analysing module (REPORT_FORBIDDEN).
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import pytest

from helpers import REPO_ROOT

PACKAGE = REPO_ROOT / "src" / "thesis_repro"

#: Layer of every top-level module or folder of the package, lowest first.
LAYERS = ("errors", "model", "config", "solver", "spectral", "frequency", "storage", "execution",
          "reproduction", "studies", "report", "provenance", ("scheduling", "jobs", "cli"), ("__init__", "__main__"))


def layer_rank(module: str) -> int:
    """Rank of ``thesis_repro.X...`` by its top-level part X (ValueError when X is no layer)."""
    top = module.split(".")[1] if "." in module else "__init__"
    for rank, names in enumerate(LAYERS):
        if top in ((names,) if isinstance(names, str) else names):
            return rank
    raise ValueError(f"{module}: {top!r} is not a layer of docs/architecture.md; add it to LAYERS")


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports_of(path: Path) -> set[str]:
    """Every ``thesis_repro`` module that ``path`` imports, anywhere in the file."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("thesis_repro"))
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[: len(parts) - node.level + 1] + ([base] if base else []))
            if not base.startswith("thesis_repro"):
                continue
            for alias in node.names:  # "from pkg import submodule" imports the submodule
                candidate = f"{base}.{alias.name}"
                found.add(candidate if candidate in MODULES else base)
    return found - {name}


MODULES = {module_name(p): p for p in PACKAGE.rglob("*.py")}
GRAPH = {name: imports_of(path) for name, path in MODULES.items()}


def test_every_module_belongs_to_a_layer():
    for name in MODULES:
        layer_rank(name)


@pytest.mark.parametrize("name", sorted(GRAPH))
def test_imports_go_down_the_layers(name):
    rank = layer_rank(name)
    upward = [target for target in sorted(GRAPH[name]) if layer_rank(target) > rank]
    assert not upward, f"{name} imports a higher layer: {', '.join(upward)}"


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle of ``graph`` as a list of modules (first = last), or None."""
    state: dict[str, int] = {}  # 1 = on the current path, 2 = done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for target in sorted(graph.get(node, ())):
            if state.get(target) == 1:
                return path[path.index(target):] + [target]
            if target not in state and (cycle := visit(target)):
                return cycle
        path.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state and (cycle := visit(node)):
            return cycle
    return None


def test_no_import_cycle():
    cycle = find_cycle(GRAPH)
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_the_checks_catch_an_upward_import_and_a_cycle():
    """Negative controls: the checks above fail on a graph with an upward import or a cycle."""
    assert layer_rank("thesis_repro.report.build") > layer_rank("thesis_repro.model.crankshaft")
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None
    with pytest.raises(ValueError, match="not a layer"):
        layer_rank("thesis_repro.somewhere_new")


def test_no_module_is_named_after_a_standard_library_module():
    names = {path.stem for path in PACKAGE.rglob("*.py")} | {path.name for path in PACKAGE.rglob("*") if path.is_dir()}
    shadowing = sorted(names & set(sys.stdlib_module_names) - {"__init__", "__main__"})
    assert not shadowing, f"modules or folders named after the standard library: {', '.join(shadowing)}"


#: The packages split into single-purpose modules, each module's job, lowest first: a module
#: imports only the modules listed before it in its package (the writers never feed the
#: computation, the validation never resolves, the presentation never parses arguments).
SPLIT_PACKAGES = {
    "thesis_repro.config": ("configuration", "design_grid", "loader", "case", "robustness"),
    "thesis_repro.reproduction.run_plan": ("plan", "validation", "resolution"),
    "thesis_repro.reproduction.diff": ("cells", "compute", ("markdown", "csv_table", "json_document"), "files"),
    "thesis_repro.studies.forensics": ("space", ("loading", "cases"), "ranking"),
    "thesis_repro.cli.runs": ("presentation", "commands"),
    "thesis_repro.provenance.verify": ("source", ("hashes", "rerun"), "command"),
    "thesis_repro.jobs": ("guard", ("simulation", "tables", "beyond", "forensics", "robustness", "crate"), "pages"),
}


def _order(package: str) -> dict[str, int]:
    return {f"{package}.{name}": rank for rank, names in enumerate(SPLIT_PACKAGES[package])
            for name in ((names,) if isinstance(names, str) else names)}


def lateral_imports(package: str, graph: dict[str, set[str]]) -> list[str]:
    """``a -> b`` for every import inside ``package`` from a module to one of the same or a later rank."""
    order = _order(package)
    return [f"{name} -> {target}" for name, rank in order.items() for target in sorted(graph.get(name, ()))
            if target in order and order[target] >= rank]


@pytest.mark.parametrize("package", sorted(SPLIT_PACKAGES))
def test_split_packages_hold_their_declared_modules_and_import_downwards(package):
    modules = {name for name in MODULES if name.startswith(package + ".")}
    assert modules == set(_order(package)), f"{package}: modules differ from SPLIT_PACKAGES"
    assert GRAPH[package] == set(), f"{package}/__init__.py imports nothing (a docstring, no re-exports)"
    assert lateral_imports(package, GRAPH) == []


def test_the_package_order_check_catches_an_upward_import():
    """Negative control: a computation importing its writer is reported."""
    package = "thesis_repro.reproduction.diff"
    graph = {**GRAPH, f"{package}.cells": {f"{package}.markdown"}}
    assert lateral_imports(package, graph) == [f"{package}.cells -> {package}.markdown"]


#: What the report may not import: it renders results, it never simulates or analyses (the
#: analyses are in reproduction/ and studies/; docs/architecture.md).
REPORT_FORBIDDEN = ("thesis_repro.solver", "thesis_repro.frequency", "thesis_repro.execution",
                    "thesis_repro.model.crankshaft", "thesis_repro.model.excitation")
REPORT_FORBIDDEN_LIBRARIES = ("scipy", "numba")


def libraries_of(path: Path) -> set[str]:
    """The top-level names of every package ``path`` imports (absolute imports), anywhere in the file."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            found.add(node.module.split(".")[0])
    return found


def analysing_imports(graph: dict[str, set[str]], libraries: dict[str, set[str]]) -> list[str]:
    """``module -> target`` for every import of a report module that simulates or analyses."""
    report = sorted(name for name in graph if name == "thesis_repro.report" or name.startswith("thesis_repro.report."))
    return [f"{name} -> {target}" for name in report
            for target in sorted(graph[name]) + sorted(libraries.get(name, ()))
            if any(target == f or target.startswith(f + ".") for f in (*REPORT_FORBIDDEN, *REPORT_FORBIDDEN_LIBRARIES))]


def test_the_report_renders_only():
    libraries = {name: libraries_of(path) for name, path in MODULES.items()}
    assert analysing_imports(GRAPH, libraries) == []
    # negative controls: a report module importing the solver, or scipy, is reported
    graph = {**GRAPH, "thesis_repro.report.findings": {*GRAPH["thesis_repro.report.findings"],
                                                      "thesis_repro.solver.simulate"}}
    assert analysing_imports(graph, libraries) == ["thesis_repro.report.findings -> thesis_repro.solver.simulate"]
    assert analysing_imports(GRAPH, {**libraries, "thesis_repro.report.beyond": {"scipy"}}) == [
        "thesis_repro.report.beyond -> scipy"]
    assert "scipy" in libraries["thesis_repro.studies.spectrum_features"]  # the library check sees imports
