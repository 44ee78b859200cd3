"""A test suite to run as is on any arm: ``pytest --pyargs pinarm.testing.suite --pinarm-arm ARM``.

Every test takes the ``pinarm_arm`` fixture (:mod:`pinarm.testing.plugin`), so it runs once per
arm named; with the plugin not registered, add ``-p pinarm.testing.plugin``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from pinarm.testing.assertions import assert_dynamics_consistent, assert_inertias_plausible

if TYPE_CHECKING:
    from pinarm.arm import Arm


def test_dynamics_are_consistent(pinarm_arm: Arm) -> None:
    """M is symmetric positive definite, Ṁ − 2C skew, RNEA(ABA(τ)) = τ, CRBA = RNEA's columns,
    g = ∂V/∂q and a passive run keeps its energy, at random states within the limits."""
    assert_dynamics_consistent(pinarm_arm)


def test_inertias_are_plausible(pinarm_arm: Arm) -> None:
    """Every link's inertia is positive definite, satisfies the triangle inequality and fits its
    geometry; the joints' limits and axes are sound."""
    assert_inertias_plausible(pinarm_arm)


def test_gravity_within_effort_limits(pinarm_arm: Arm) -> None:
    """Every joint can hold the arm against gravity anywhere within its limits."""
    from pinarm.check.actuation import actuation_checks

    failed = [c for c in actuation_checks(pinarm_arm, 16, 0) if c.status == "fail"]
    assert not failed, "\n".join(f"{c.element}: {c.message}" for c in failed)
