"""Fixtures shared by several test modules, and the ``slow`` marks of tests in others' modules.

The arm fixtures are loaded once per session and shared: a test must not change them (call
``arm.copy()`` first, or use ``with_payload`` / ``with_scaled_masses``, which return new arms).
"""

from __future__ import annotations

import pytest

import pinarm
from pinarm.study import compare, config_from_dict

SHORT = {
    "uncompensated": {"duration": 2.0},
    "regulation": {"move_duration": 4.0},
    "tracking": {"duration": 3.0, "transient": 1.5},
    "chattering": {"duration": 1.5, "window_start": 1.0},
    "robustness": {"duration": 4.0, "disturbance_time": 2.5},
    "fairness": {"duration": 3.0},
    "real_plant": {"duration": 1.5, "window_start": 1.0},
    "identification": {"excitation_duration": 8.0, "duration": 2.0, "window_start": 1.0},
}
"""A study with short durations: every experiment, a few seconds of simulated time each."""


@pytest.fixture(scope="session")
def short_run(tmp_path_factory):
    """A short study's results and its output folder (report, figures and animations)."""
    out = tmp_path_factory.mktemp("compare")
    results = compare(config_from_dict(SHORT), out)
    return results, out


@pytest.fixture(scope="session")
def paper_arm() -> pinarm.Arm:
    """The paper's two-link arm (Table 1), ``load_arm(gravity=9.8)``; do not mutate.

    Point masses m1 = m2 = 0.5 kg at the ends of links l1 = 1.0 m and l2 = 0.8 m, joint axes −y,
    so positive angles raise the arm in the x-z plane. nq = nv = 2, joints ``joint1``, ``joint2``,
    total mass 1.0 kg. At q = 0 (both links along +x):

    - M(0) = [[2.12, 0.72], [0.72, 0.32]] kg·m² (M11 = m1 l1² + m2 (l1 + l2)²);
    - g(0) = [13.72, 3.92] N·m (g1 = (m1 + m2) g l1 + m2 g l2, g2 = m2 g l2);
    - the end effector ``ee`` at (1.8, 0, 0) m.
    """
    return pinarm.load_arm(gravity=9.8)


@pytest.fixture(scope="session")
def ur5() -> pinarm.Arm:
    """UR5 from example-robot-data, ``load_arm("ur5")`` (gravity 9.81 m/s²); do not mutate.

    nq = nv = 6 revolute joints (``shoulder_pan_joint`` … ``wrist_3_joint``), end effector
    ``tool0``, total mass 20.99 kg (16.99 kg moving), effort limits [150, 150, 150, 28, 28, 28]
    N·m. At q = 0: M11 = 4.3766 kg·m², g(0) = [0, −59.171, −15.684, 0, 0, 0] N·m, ``tool0`` at
    (0.8173, 0.1914, −0.0055) m.
    """
    return pinarm.load_arm("ur5")


@pytest.fixture(scope="session")
def panda() -> pinarm.Arm:
    """Franka Panda from example-robot-data, ``load_arm("panda")`` (gravity 9.81 m/s²); do not mutate.

    nq = nv = 8: seven arm joints and the first finger joint (the second finger mimics it: it
    follows with no coordinate of its own), end effector ``panda_hand``, total mass 17.45 kg. At
    q = 0: M11 = 0.1211 kg·m², g(0) = [0, −4.04, 0, −3.267, 0, 2.3, 0, 0] N·m, ``panda_hand``
    at (0.088, 0, 0.926) m.
    """
    return pinarm.load_arm("panda")


SLOW = (
    "tests/test_study_compare.py::test_full_default_run_",
    "tests/test_readme.py::test_command_runs[pinarm compare ",
)
"""Node-id prefixes of the full default study's tests, marked ``slow`` here so that their modules
need not change (the notebooks' test carries its own ``@pytest.mark.slow``)."""


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Mark the ``SLOW`` tests ``slow`` (``pytest -m "not slow"`` is the quick loop); skip the
    long ``fuzz`` runs unless ``-m`` names them (``pytest -m fuzz``)."""
    long_fuzz = "fuzz" in (config.option.markexpr or "")
    for item in items:
        if item.nodeid.startswith(SLOW):
            item.add_marker(pytest.mark.slow)
        if "fuzz" in item.keywords and not long_fuzz:
            item.add_marker(pytest.mark.skip(reason="a long fuzz run: select it with -m fuzz"))
