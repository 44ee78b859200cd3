"""pinarm's pytest plugin: the ``pinarm_arm`` fixture, one test per arm the user names.

``--pinarm-arm PATH_OR_NAME`` (repeatable) or the ini option ``pinarm_arm`` (one per line) names
the arms: URDF files or robot names, loaded with :func:`pinarm.load_arm` once per session. A test
that uses ``pinarm_arm`` runs once per arm; with no arm named it is skipped, saying how to name one.
Registered by pinarm's ``pytest11`` entry point; without the installed package, ``-p
pinarm.testing.plugin`` loads it.
"""

from __future__ import annotations

from typing import Any

import pytest

OPTION = "--pinarm-arm"
INI = "pinarm_arm"
_LOADED: dict[str, Any] = {}


def pytest_addoption(parser: pytest.Parser) -> None:
    """``--pinarm-arm`` and the ini option ``pinarm_arm``."""
    group = parser.getgroup("pinarm", "pinarm: the arm the pinarm_arm fixture loads")
    group.addoption(
        OPTION,
        action="append",
        default=[],
        metavar="PATH_OR_NAME",
        dest="pinarm_arm",
        help="a URDF file or a robot name for the pinarm_arm fixture (repeatable)",
    )
    parser.addini(INI, "URDF files or robot names for the pinarm_arm fixture", type="linelist")


def arms(config: pytest.Config) -> list[str]:
    """The arms named on the command line, else in the ini file."""
    given = list(config.getoption("pinarm_arm") or [])
    return given or [str(a) for a in config.getini(INI) or []]


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    """Parametrise every test that uses ``pinarm_arm`` by the arms named."""
    if "pinarm_arm" not in metafunc.fixturenames:
        return
    names = arms(metafunc.config)
    if names:
        metafunc.parametrize("pinarm_arm", names, indirect=True, ids=names)
    else:
        reason = f"no arm named: pass {OPTION} PATH_OR_NAME or set {INI} in the ini file"
        metafunc.parametrize(
            "pinarm_arm", [pytest.param(None, marks=pytest.mark.skip(reason=reason))], indirect=True
        )


@pytest.fixture
def pinarm_arm(request: pytest.FixtureRequest) -> Any:
    """The arm named by ``--pinarm-arm`` (or the ini option), loaded once per session."""
    source = request.param
    if source not in _LOADED:
        from pinarm.arm import load_arm
        from pinarm.errors import PinarmError

        try:
            _LOADED[source] = load_arm(source)
        except PinarmError as err:
            pytest.fail(f"{OPTION} {source}: {err}", pytrace=False)
    return _LOADED[source]
