"""Test your own arm's model with pytest and pinarm.testing.

Copy this file into your test folder and run it on your URDF (pinarm's pytest plugin gives the
``pinarm_arm`` fixture, one test per ``--pinarm-arm``)::

    pytest test_my_arm.py --pinarm-arm my_arm.urdf

or run the ready-made suite without writing a test: ``pytest --pyargs pinarm.testing.suite
--pinarm-arm my_arm.urdf``. Run as a script, this file tests the paper's arm and the xArm 7.
"""

from __future__ import annotations

import math
import sys
from typing import Any

import pinarm
from pinarm.testing import (
    assert_dynamics_consistent,
    assert_inertias_plausible,
    assert_matches_closed_form,
    assert_same_dynamics,
)


def test_dynamics_are_consistent(pinarm_arm: Any) -> None:
    """M SPD, Ṁ − 2C skew, RNEA(ABA(τ)) = τ, g = ∂V/∂q, energy kept, at random states."""
    assert_dynamics_consistent(pinarm_arm, samples=8)


def test_inertias_are_plausible(pinarm_arm: Any) -> None:
    """Every link's inertia fits its mass and geometry; limits and axes are sound."""
    assert_inertias_plausible(pinarm_arm)


def test_a_payload_of_nothing_changes_nothing(pinarm_arm: Any) -> None:
    """An edited copy (a 0 kg payload) has the same dynamics, joints matched by name."""
    assert_same_dynamics(pinarm_arm, pinarm_arm.with_payload(0.0))


def test_paper_arm_matches_its_equations() -> None:
    """The paper's arm (point masses m at the tips of l1, l2) against its Euler-Lagrange model."""
    m, l1, l2, g0 = 0.5, 1.0, 0.8, 9.81

    def M(q: Any) -> list[list[float]]:
        c2 = math.cos(q[1])
        m12 = m * (l2 * l2 + l1 * l2 * c2)
        return [[m * l1 * l1 + m * (l1 * l1 + l2 * l2 + 2 * l1 * l2 * c2), m12], [m12, m * l2 * l2]]

    def g(q: Any) -> list[float]:
        c1, c12 = math.cos(q[0]), math.cos(q[0] + q[1])
        return [(2 * m * l1 * c1 + m * l2 * c12) * g0, m * l2 * c12 * g0]

    assert_matches_closed_form(pinarm.load_arm(), M=M, g=g)


if __name__ == "__main__":
    from importlib.metadata import entry_points

    import pytest

    # an installed pinarm registers the plugin itself; a source checkout loads it with -p
    installed = any(e.value == "pinarm.testing.plugin" for e in entry_points(group="pytest11"))
    load = [] if installed else ["-p", "pinarm.testing.plugin"]
    args = [__file__, "-q", *load, "-p", "no:cacheprovider"]
    sys.exit(pytest.main([*args, "--pinarm-arm", "two_link", "--pinarm-arm", "xarm7"]))
