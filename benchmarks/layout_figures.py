"""Throwaway: the layout figures for issue 8's closing note (run before and after the refactor).

Prints the number of top-level modules in src/pinarm, the largest module, the modules over 350
lines, the import cycles (strongly connected components of size > 1, counting imports inside
functions and under TYPE_CHECKING) and the imports against the layers, as ``tests/test_layers.py``
defines them (that test is the single owner of the graph and the layers; this script only counts).

    python benchmarks/layout_figures.py
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

import test_layers as layers  # noqa: E402  (tests/ is put on the path just above)

LONG = 350
"""A module over this many lines is "too long" (the style guide's ~350)."""


def main() -> None:
    """Print the figures, one per line."""
    src = ROOT / "src"
    modules = layers.modules(src)
    lines = {path: len(path.read_text(encoding="utf-8").splitlines()) for path in modules.values()}
    top_level = sorted(p.name for p in (src / "pinarm").glob("*.py"))
    packages = sorted(p.parent.name for p in (src / "pinarm").glob("*/__init__.py"))
    largest = max(lines, key=lambda p: lines[p])
    long = sorted((n, p.relative_to(ROOT).as_posix()) for p, n in lines.items() if n > LONG)
    edges = layers.edges(src)
    cycles = layers.cycles(edges)
    violations = layers.layer_violations(edges)
    back = {tuple(v.split("  (")[0].split(" -> ")) for v in violations}
    print(f"top-level modules in src/pinarm: {len(top_level)} ({', '.join(top_level)})")
    print(
        f"subpackages: {len(packages)} ({', '.join(packages)}); modules in all: {len(modules)}, "
        f"{sum(lines.values())} lines"
    )
    print(f"largest module: {largest.relative_to(ROOT).as_posix()} ({lines[largest]} lines)")
    print(f"modules over {LONG} lines: {len(long)}" + "".join(f"\n  {p} ({n})" for n, p in long))
    print(f"import cycles (SCCs of size > 1): {len(cycles)}")
    for component in cycles:
        print(f"  {', '.join(component)}")
    print(f"imports against the layers: {len(violations)} statements, {len(back)} module pairs")
    for v in violations:
        print(f"  {v}")


if __name__ == "__main__":
    main()
