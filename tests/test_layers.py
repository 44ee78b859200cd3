"""The import contract: imports in ``src/pinarm`` only go down the flow, and none forms a cycle.

Every ``pinarm`` import is counted, wherever it is written: at module level, inside functions and
methods, and under ``if TYPE_CHECKING:`` (a type-only import is still a dependency that the layers
forbid, and it turns into a real one the day someone moves it out). ``from pinarm.x import y`` is an
edge to ``pinarm.x.y`` when that is a module, to ``pinarm.x`` otherwise; relative imports are
resolved. The parent packages that Python initializes on the way (``import pinarm.a.b`` runs
``pinarm/__init__.py`` and ``pinarm/a/__init__.py``) are not edges, or everything would cycle
through the root.

The layers, from top to bottom (a module may import its own layer package and lower layers; the
``|`` siblings are independent and may not import each other):

    pinarm.cli > pinarm.study > pinarm.tuning > pinarm.sweep > pinarm.viz | pinarm.plots
    > pinarm.simulation > pinarm.controllers > pinarm.references
    > pinarm.arm | pinarm.metrics | pinarm.analytic
    > pinarm.style | pinarm._validate > pinarm.errors

The package root ``pinarm/__init__.py`` (the public API) is exempt; nothing else may import the
root itself. The simulator, though above metrics and plotting, imports neither.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
ROOT = "pinarm"

LAYERS: tuple[tuple[str, ...], ...] = (
    ("pinarm.cli",),
    ("pinarm.study",),
    ("pinarm.tuning",),
    ("pinarm.sweep",),
    ("pinarm.viz", "pinarm.plots"),
    ("pinarm.simulation",),
    ("pinarm.controllers",),
    ("pinarm.references",),
    ("pinarm.arm", "pinarm.metrics", "pinarm.analytic"),
    ("pinarm.style", "pinarm._validate"),
    ("pinarm.errors", "pinarm._version"),
)
"""Top to bottom. Each name is a top-level module or subpackage of pinarm (its layer package)."""

FORBIDDEN: tuple[tuple[str, str], ...] = (
    ("pinarm.simulation", "pinarm.metrics"),
    ("pinarm.simulation", "pinarm.plots"),
)
"""(importer, imported) layer packages that may not depend on each other although layered."""


@dataclass(frozen=True)
class Edge:
    """One import statement of a pinarm module, resolved to the pinarm module it loads."""

    source: str
    target: str
    path: str
    line: int
    where: str  # "module level", "in a function" or "under TYPE_CHECKING"

    def __str__(self) -> str:
        return f"{self.source} -> {self.target}  ({self.path}:{self.line}, {self.where})"


def modules(src: Path = SRC) -> dict[str, Path]:
    """Every module of the package, by dotted name (a package by its ``__init__.py``)."""
    found = {}
    for path in sorted((src / ROOT).rglob("*.py")):
        parts = path.relative_to(src).with_suffix("").parts
        found[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return found


def _statements(tree: ast.AST) -> Iterator[tuple[ast.Import | ast.ImportFrom, str]]:
    """Every import statement in ``tree`` with where it is written."""

    def visit(node: ast.AST, where: str) -> Iterator[tuple[ast.Import | ast.ImportFrom, str]]:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.Import, ast.ImportFrom)):
                yield child, where
            inner = where
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
                inner = "in a function" if where == "module level" else where
            elif isinstance(child, ast.If) and "TYPE_CHECKING" in ast.unparse(child.test):
                inner = "under TYPE_CHECKING"
            yield from visit(child, inner)

    return visit(tree, "module level")


def edges(src: Path = SRC) -> list[Edge]:
    """Every pinarm → pinarm import edge (self-imports dropped)."""
    known = modules(src)

    def resolve(name: str) -> str | None:
        while name and name not in known:
            name = name.rpartition(".")[0]
        return name or None

    out = []
    for name, path in known.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        rel = path.relative_to(src.parent).as_posix()
        for node, where in _statements(ast.parse(path.read_text(encoding="utf-8"))):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            else:
                base = node.module or ""
                if node.level:
                    anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                    base = ".".join([*anchor, *([base] if base else [])])
                targets = [f"{base}.{alias.name}" for alias in node.names]
                targets = [t if t in known else base for t in targets]
            for target in dict.fromkeys(targets):
                resolved = resolve(target) if target.split(".")[0] == ROOT else None
                if resolved and resolved != name:
                    out.append(Edge(name, resolved, rel, node.lineno, where))
    return out


def layer_package(module: str) -> str:
    """``pinarm.arm.load`` → ``pinarm.arm``; the root stays ``pinarm``."""
    return ".".join(module.split(".")[:2])


def layer_violations(all_edges: list[Edge]) -> list[str]:
    """Every edge against the layers or the forbidden pairs, with the reason."""
    rank = {name: k for k, layer in enumerate(LAYERS) for name in layer}
    bad = []
    for e in all_edges:
        src, dst = layer_package(e.source), layer_package(e.target)
        if e.source == ROOT or src == dst:
            continue
        if dst == ROOT:
            bad.append(f"{e}: imports the package root; import the module that defines the name")
        elif src not in rank or dst not in rank:
            missing = src if src not in rank else dst
            bad.append(f"{e}: {missing} is in no layer; add it to LAYERS")
        elif rank[src] == rank[dst]:
            bad.append(f"{e}: {src} and {dst} are independent siblings")
        elif rank[src] > rank[dst]:
            bad.append(f"{e}: {src} is below {dst}")
        elif (src, dst) in FORBIDDEN:
            bad.append(f"{e}: {src} must not import {dst}")
    return bad


def cycles(all_edges: list[Edge]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan), each sorted."""
    graph: dict[str, set[str]] = {}
    for e in all_edges:
        graph.setdefault(e.source, set()).add(e.target)
        graph.setdefault(e.target, set())
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def connect(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            connect(v)
    return sorted(found)


def cycle_path(component: list[str], all_edges: list[Edge]) -> list[Edge]:
    """One closed path through the component's first module, as the import edges that make it."""
    inside = set(component)
    first: dict[tuple[str, str], Edge] = {}
    for e in all_edges:
        if e.source in inside and e.target in inside:
            first.setdefault((e.source, e.target), e)
    start = component[0]
    paths: dict[str, list[Edge]] = {start: []}
    frontier = [start]
    while frontier:
        nxt = []
        for v in frontier:
            for (a, b), e in sorted(first.items()):
                if a != v:
                    continue
                if b == start:
                    return [*paths[v], e]
                if b not in paths:
                    paths[b] = [*paths[v], e]
                    nxt.append(b)
        frontier = nxt
    raise AssertionError(f"no cycle through {start}")  # pragma: no cover: an SCC has one


def describe_cycle(component: list[str], all_edges: list[Edge]) -> str:
    """The component's modules, one closed path through it, and every import among its modules."""
    inside = set(component)
    path = cycle_path(component, all_edges)
    among = [e for e in all_edges if e.source in inside and e.target in inside]
    lines = [f"- {len(component)} modules: {', '.join(component)}", "  a closed path:"]
    lines += [f"    {e}" for e in path]
    if len(among) > len(path):
        lines += ["  every import among them:", *(f"    {e}" for e in among)]
    return "\n".join(lines)


def test_no_import_cycles() -> None:
    """No two pinarm modules import each other, directly or through others."""
    all_edges = edges()
    found = cycles(all_edges)
    assert not found, f"{len(found)} import cycle(s):\n" + "\n".join(
        describe_cycle(c, all_edges) for c in found
    )


def test_imports_only_go_down_the_layers() -> None:
    """Every import goes to the module's own layer package or to a lower layer."""
    bad = layer_violations(edges())
    assert not bad, f"{len(bad)} import(s) against the layers:\n" + "\n".join(bad)


def test_every_layer_package_is_a_pinarm_module() -> None:
    """The layers name real modules (``pinarm.plots`` may be absent), and every module is placed."""
    placed = {name for layer in LAYERS for name in layer}
    present = {layer_package(m) for m in modules()} - {ROOT}
    assert present <= placed, f"modules in no layer: {sorted(present - placed)}"
    assert placed - present <= {"pinarm.plots"}, f"unknown layers: {sorted(placed - present)}"


def test_the_checker_sees_every_kind_of_import(tmp_path: Path) -> None:
    """Relative, in-function, TYPE_CHECKING and submodule-attribute imports all become edges."""
    pkg = tmp_path / ROOT
    (pkg / "arm").mkdir(parents=True)
    (pkg / "__init__.py").write_text("from pinarm.arm import thing\n")
    (pkg / "errors.py").write_text("def f():\n    from pinarm.arm import load\n")
    (pkg / "arm" / "__init__.py").write_text("from .load import thing\n")
    (pkg / "arm" / "load.py").write_text(
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .. import errors\n"
        "from pinarm import metrics\nthing = 1\n"
    )
    (pkg / "metrics.py").write_text("import pinarm.errors\nimport numpy\n")
    got = {(e.source, e.target, e.where) for e in edges(tmp_path)}
    assert got == {
        ("pinarm", "pinarm.arm", "module level"),
        ("pinarm.errors", "pinarm.arm.load", "in a function"),
        ("pinarm.arm", "pinarm.arm.load", "module level"),
        ("pinarm.arm.load", "pinarm.errors", "under TYPE_CHECKING"),
        ("pinarm.arm.load", "pinarm.metrics", "module level"),
        ("pinarm.metrics", "pinarm.errors", "module level"),
    }
    all_edges = edges(tmp_path)
    assert cycles(all_edges) == [["pinarm.arm.load", "pinarm.errors", "pinarm.metrics"]]
    assert [str(e).split("  ")[0] for e in cycle_path(cycles(all_edges)[0], all_edges)] == [
        "pinarm.arm.load -> pinarm.errors",
        "pinarm.errors -> pinarm.arm.load",
    ]
    bad = layer_violations(all_edges)
    assert len(bad) == 2 and all("below" in b or "siblings" in b for b in bad), bad
