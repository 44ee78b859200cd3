"""The package imports and its public names exist."""

import pinarm


def test_every_name_in_all_exists() -> None:
    """Every name listed in ``pinarm.__all__`` is an attribute of the package, and the list is sorted."""
    for name in pinarm.__all__:
        assert hasattr(pinarm, name), name
    assert list(pinarm.__all__) == sorted(pinarm.__all__)


def test_every_module_all_exists() -> None:
    """In every pinarm module and subpackage that declares ``__all__``, each listed name exists."""
    import importlib
    import pkgutil

    modules = [pinarm] + [
        importlib.import_module(info.name)
        for info in pkgutil.walk_packages(pinarm.__path__, prefix="pinarm.")
    ]
    assert len(modules) > 5
    for module in modules:
        for name in getattr(module, "__all__", ()):
            assert hasattr(module, name), f"{module.__name__}.{name}"
