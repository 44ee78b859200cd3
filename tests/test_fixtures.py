"""The shared arm fixtures have the numbers their docstrings in ``conftest.py`` promise."""

from __future__ import annotations

import numpy as np

import pinarm


def test_paper_arm_numbers(paper_arm: pinarm.Arm) -> None:
    """M(0), g(0) and the tip at q = 0 are the point-mass closed form's, computed by hand."""
    m1 = m2 = 0.5
    l1, l2, g = 1.0, 0.8, 9.8
    q = np.zeros(2)
    m11 = m1 * l1**2 + m2 * (l1 + l2) ** 2  # 0.5 + 1.62 = 2.12
    m12 = m2 * (l2**2 + l1 * l2)  # 0.72
    np.testing.assert_allclose(
        paper_arm.mass_matrix(q), [[m11, m12], [m12, m2 * l2**2]], atol=1e-12
    )
    np.testing.assert_allclose(paper_arm.mass_matrix(q)[0, 0], 2.12, atol=1e-12)
    np.testing.assert_allclose(
        paper_arm.gravity(q), [(m1 + m2) * g * l1 + m2 * g * l2, m2 * g * l2], atol=1e-12
    )
    np.testing.assert_allclose(paper_arm.end_effector_position(q), [1.8, 0.0, 0.0], atol=1e-12)
    assert (paper_arm.nq, paper_arm.nv, paper_arm.total_mass) == (2, 2, 1.0)
    assert paper_arm.gravity_magnitude == 9.8


def test_ur5_numbers(ur5: pinarm.Arm) -> None:
    """UR5's size, end effector, limits and M11, g(0), tip at q = 0 as documented."""
    q = np.zeros(6)
    assert (ur5.nq, ur5.nv, ur5.ee_frame, ur5.gravity_magnitude) == (6, 6, "tool0", 9.81)
    np.testing.assert_allclose(ur5.effort_limit, [150, 150, 150, 28, 28, 28])
    np.testing.assert_allclose(ur5.total_mass, 20.99, atol=5e-3)
    np.testing.assert_allclose(ur5.mass_matrix(q)[0, 0], 4.3766, atol=5e-5)
    np.testing.assert_allclose(ur5.gravity(q), [0, -59.171, -15.684, 0, 0, 0], atol=5e-4)
    np.testing.assert_allclose(ur5.end_effector_position(q), [0.8173, 0.1914, -0.0055], atol=5e-5)


def test_panda_numbers(panda: pinarm.Arm) -> None:
    """Panda's size (the second finger mimics the first), end effector and M11, g(0), tip at q = 0;
    the finger's M entry is both fingers' mass, since both slide with it."""
    q = np.zeros(8)
    assert (panda.nq, panda.nv, panda.ee_frame, panda.gravity_magnitude) == (
        8,
        8,
        "panda_hand",
        9.81,
    )
    np.testing.assert_allclose(panda.total_mass, 17.45, atol=5e-3)
    np.testing.assert_allclose(panda.mass_matrix(q)[0, 0], 0.1211, atol=5e-5)
    np.testing.assert_allclose(panda.gravity(q), [0, -4.04, 0, -3.267, 0, 2.3, 0, 0], atol=5e-4)
    np.testing.assert_allclose(panda.end_effector_position(q), [0.088, 0, 0.926], atol=5e-4)
    fingers = panda.link_masses["panda_leftfinger"] + panda.link_masses["panda_rightfinger"]
    np.testing.assert_allclose(panda.mass_matrix(q)[7, 7], fingers, rtol=1e-12)


def test_the_slow_node_ids_name_existing_tests() -> None:
    """Each prefix in conftest's ``SLOW`` still names a test, so a rename cannot unmark it."""
    from pathlib import Path

    from conftest import SLOW

    root = Path(__file__).resolve().parents[1]
    readme = (root / "README.md").read_text(encoding="utf-8")
    for prefix in SLOW:
        path, _, name = prefix.partition("::")
        function, _, param = name.partition("[")
        assert f"def {function}" in (root / path).read_text(encoding="utf-8"), prefix
        if param:
            assert f"\n{param}" in readme, prefix  # the README command the test runs
