"""The package imports and its public names exist."""

import pinarm


def test_every_name_in_all_exists() -> None:
    """Every name listed in ``pinarm.__all__`` is an attribute of the package, and the list is sorted."""
    for name in pinarm.__all__:
        assert hasattr(pinarm, name), name
    assert list(pinarm.__all__) == sorted(pinarm.__all__)
