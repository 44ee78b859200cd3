"""The layout figures for the closing notes (issues 8 and 23; run before and after a refactor).

Prints the number of top-level modules in src/pinarm, the largest module, the modules over 350
and over 400 lines, the import cycles (strongly connected components of size > 1, counting
imports inside functions and under TYPE_CHECKING), the cycles between the parts of a package
(its modules and subpackages), the imports against the layers, as ``tests/test_layers.py``
defines them (that test is the single owner of the graph and the layers; this script only
counts), and the uses of ``typing.Any`` (every ``Any`` name in the code, imports left out).

    python benchmarks/layout_figures.py              # this checkout
    python benchmarks/layout_figures.py --src DIR    # another tree's src/ (e.g. a git archive)
"""

from __future__ import annotations

import argparse
import ast
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

import test_layers as layers  # noqa: E402  (tests/ is put on the path just above)

LONG = 350
"""A module over this many lines is "too long" (the style guide's ~350)."""

SPLIT = 400
"""A module over this many lines is split (the developers' guide)."""


def any_uses(path: Path) -> int:
    """The ``Any`` names in a module's code (annotations, casts, aliases), imports left out."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    names = sum(isinstance(n, ast.Name) and n.id == "Any" for n in ast.walk(tree))
    attrs = sum(isinstance(n, ast.Attribute) and n.attr == "Any" for n in ast.walk(tree))
    strings = 0  # annotations written as strings ("dict[str, Any]") count too
    for n in ast.walk(tree):
        if isinstance(n, ast.Constant) and isinstance(n.value, str) and "Any" in n.value:
            try:
                inner = ast.parse(n.value, mode="eval")
            except SyntaxError:
                continue
            strings += sum(isinstance(m, ast.Name) and m.id == "Any" for m in ast.walk(inner))
    return names + attrs + strings


def main() -> None:
    """Print the figures, one per line."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--src", type=Path, default=ROOT / "src", help="the src/ folder to count")
    src = parser.parse_args().src.resolve()
    modules = layers.modules(src)
    lines = {path: len(path.read_text(encoding="utf-8").splitlines()) for path in modules.values()}
    top_level = sorted(p.name for p in (src / "pinarm").glob("*.py"))
    packages = sorted(p.parent.name for p in (src / "pinarm").glob("*/__init__.py"))
    largest = max(lines, key=lambda p: lines[p])
    long = sorted((n, p.relative_to(src.parent).as_posix()) for p, n in lines.items() if n > LONG)
    over = [(n, p) for n, p in long if n > SPLIT]
    edges = layers.edges(src)
    cycles = layers.cycles(edges)
    violations = layers.layer_violations(edges)
    back = {tuple(v.split("  (")[0].split(" -> ")) for v in violations}
    print(f"top-level modules in src/pinarm: {len(top_level)} ({', '.join(top_level)})")
    print(
        f"subpackages: {len(packages)} ({', '.join(packages)}); modules in all: {len(modules)}, "
        f"{sum(lines.values())} lines"
    )
    print(f"largest module: {largest.relative_to(src.parent).as_posix()} ({lines[largest]} lines)")
    print(f"modules over {LONG} lines: {len(long)}" + "".join(f"\n  {p} ({n})" for n, p in long))
    print(f"modules over {SPLIT} lines: {len(over)}")
    print(f"import cycles (SCCs of size > 1): {len(cycles)}")
    for component in cycles:
        print(f"  {', '.join(component)}")
    parts = layers.part_cycles(edges, src) if hasattr(layers, "part_cycles") else {}
    print(f"cycles between the parts of a package: {sum(len(c) for c in parts.values())}")
    for package, components in parts.items():
        for component in components:
            print(f"  in {package}: {', '.join(component)}")
    print(f"imports against the layers: {len(violations)} statements, {len(back)} module pairs")
    for v in violations:
        print(f"  {v}")
    uses = {name: any_uses(path) for name, path in modules.items()}
    top = sorted(((n, m) for m, n in uses.items() if n), reverse=True)[:8]
    print(
        f"typing.Any uses: {sum(uses.values())} in {sum(1 for n in uses.values() if n)} modules "
        f"(most: {', '.join(f'{m} {n}' for n, m in top)})"
    )


if __name__ == "__main__":
    main()
