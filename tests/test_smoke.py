"""The package imports and its public names exist."""

import importlib
import inspect
import pkgutil
import re

import pytest

import pinarm

PACKAGES = (
    "pinarm",
    "pinarm.arm",
    "pinarm.controllers",
    "pinarm.references",
    "pinarm.metrics",
    "pinarm.simulation",
    "pinarm.viz",
    "pinarm.study",
    "pinarm.sweep",
    "pinarm.tuning",
)
"""The packages users import from: each declares ``__all__``."""


def isort_style(name: str) -> tuple[int, list[int | str]]:
    """The order ruff's RUF022 (selected in pyproject.toml) keeps ``__all__`` in.

    SCREAMING_SNAKE_CASE constants first, then CamelCase classes, then the rest; a natural sort
    within each group (digits compare as numbers).
    """
    group = 0 if len(name) > 1 and name.isupper() else 1 if name[:1].isupper() else 2
    natural = [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", name)]
    return group, natural


def test_isort_style_matches_ruff_on_an_example() -> None:
    """Constants, then classes, then functions; ``x2`` before ``x10``."""
    names = ["step", "Arm", "KINDS", "x10", "PID", "x2", "LABELS", "Step", "_private"]
    assert sorted(names, key=isort_style) == [
        "KINDS",
        "LABELS",
        "PID",
        "Arm",
        "Step",
        "_private",
        "step",
        "x2",
        "x10",
    ]


@pytest.mark.parametrize("package", PACKAGES)
def test_every_name_in_all_exists_and_all_is_sorted(package: str) -> None:
    """Each name in the package's ``__all__`` is an attribute of it, listed once, in sorted order.

    Sorted means ruff's RUF022 order, or plain ``sorted()`` where the ``__all__`` line says
    ``# noqa: RUF022`` (``pinarm`` and ``pinarm.controllers`` do).
    """
    module = importlib.import_module(package)
    names = list(module.__all__)
    assert names, f"{package}.__all__ is empty"
    missing = [name for name in names if not hasattr(module, name)]
    assert not missing, f"{package}.__all__ lists names it does not define: {missing}"
    assert len(set(names)) == len(names), f"{package}.__all__ lists a name twice"
    source = inspect.getsource(module)
    if re.search(r"^__all__ = .*# noqa: RUF022", source, flags=re.M):
        assert names == sorted(names), f"{package}.__all__ is not sorted (plain sorted())"
    else:
        assert names == sorted(names, key=isort_style), f"{package}.__all__ is not sorted (RUF022)"


def test_every_module_all_exists() -> None:
    """In every pinarm module and subpackage that declares ``__all__``, each listed name exists."""
    modules = [pinarm] + [
        importlib.import_module(info.name)
        for info in pkgutil.walk_packages(pinarm.__path__, prefix="pinarm.")
    ]
    assert len(modules) > 5
    for module in modules:
        for name in getattr(module, "__all__", ()):
            assert hasattr(module, name), f"{module.__name__}.{name}"
