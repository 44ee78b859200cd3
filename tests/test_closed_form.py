"""Pinocchio's dynamics terms equal the hand-written Euler–Lagrange model of the two-link arm.

Agreement is measured norm-relative with a small absolute floor: a Pinocchio value ``x`` and the
closed form ``y`` agree when ``‖x − y‖ ≤ RTOL · max(‖y‖, FLOOR)`` (Frobenius norm for matrices), so
that terms which vanish at a state (C at sin θ2 = 0) are compared to 1e-16 absolute instead of to
nothing. C(q, v) v is taken from an arm loaded with zero gravity, where the bias is exactly C v, so
it is not the difference of two larger numbers.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest

import pinarm
from pinarm import analytic
from pinarm.analytic import PAPER, TwoLinkParameters
from two_link_urdf import write_two_link_urdf

RTOL = 1e-10
FLOOR = 1e-6
N_STATES = 1000

GENERAL = TwoLinkParameters(
    m1=1.3, m2=0.7, l1=0.9, l2=0.6, lc1=0.4, lc2=0.25, I1=0.05, I2=0.02, g=3.7
)
"""Not the paper's arm: centres of mass inside the links, rotational inertia, another gravity."""


@dataclass(frozen=True)
class Case:
    """An arm loaded by Pinocchio, the same arm without gravity, and its closed-form parameters."""

    arm: pinarm.Arm
    arm_no_gravity: pinarm.Arm
    params: TwoLinkParameters


@pytest.fixture(scope="module", params=["paper", "general"])
def case(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Case:
    """The paper's arm (``urdf/two_link.urdf``) or a two-link URDF written from ``GENERAL``."""
    if request.param == "paper":
        source: Any = None
        params = PAPER
    else:
        source = write_two_link_urdf(tmp_path_factory.mktemp("general"), GENERAL)
        params = GENERAL
    arm = request.getfixturevalue("paper_arm") if source is None else None
    return Case(
        arm if arm is not None else pinarm.load_arm(source, gravity=params.g),
        pinarm.load_arm(source, gravity=0.0),
        params,
    )


def states(n: int = N_STATES) -> list[tuple[np.ndarray, ...]]:
    """Random (q, v, a, tau): angles in [−π, π], |v| ≤ 5 rad/s, |a| ≤ 20 rad/s², |τ| ≤ 20 N·m."""
    rng = np.random.default_rng(20240601)
    return [
        (
            rng.uniform(-np.pi, np.pi, 2),
            rng.uniform(-5.0, 5.0, 2),
            rng.uniform(-20.0, 20.0, 2),
            rng.uniform(-20.0, 20.0, 2),
        )
        for _ in range(n)
    ]


STATES = states()


def relative_error(x: np.ndarray, y: np.ndarray) -> float:
    """‖x − y‖ / max(‖y‖, FLOOR)."""
    return float(np.linalg.norm(x - y) / max(float(np.linalg.norm(y)), FLOOR))


def max_error(pair: Callable[[tuple[np.ndarray, ...]], tuple[np.ndarray, np.ndarray]]) -> float:
    """The largest relative error of ``pair(state) = (pinocchio, closed form)`` over the states."""
    return max(relative_error(*pair(s)) for s in STATES)


def test_mass_matrix(case: Case) -> None:
    """CRBA's M(q) equals the closed-form M(q) to 1e-10 relative at 1000 random states."""
    p = case.params
    assert max_error(lambda s: (case.arm.mass_matrix(s[0]), analytic.mass_matrix(s[0], p))) < RTOL


def test_coriolis_torque(case: Case) -> None:
    """RNEA's bias without gravity, C(q, v) v, equals the closed form to 1e-10 relative."""
    p = case.params

    def pair(s: tuple[np.ndarray, ...]) -> tuple[np.ndarray, np.ndarray]:
        q, v = s[0], s[1]
        return case.arm_no_gravity.bias(q, v), analytic.coriolis_matrix(q, v, p) @ v

    assert max_error(pair) < RTOL


def test_coriolis_matrix(case: Case) -> None:
    """Pinocchio's Coriolis matrix equals the closed form's Christoffel-symbol C(q, v) entrywise."""
    p = case.params

    def pair(s: tuple[np.ndarray, ...]) -> tuple[np.ndarray, np.ndarray]:
        return case.arm.coriolis_matrix(s[0], s[1]), analytic.coriolis_matrix(s[0], s[1], p)

    assert max_error(pair) < RTOL


def test_gravity(case: Case) -> None:
    """Pinocchio's generalized gravity equals the closed-form g(q) to 1e-10 relative."""
    p = case.params
    assert max_error(lambda s: (case.arm.gravity(s[0]), analytic.gravity(s[0], p))) < RTOL


def test_bias_is_coriolis_plus_gravity(case: Case) -> None:
    """The bias h(q, v) with gravity equals the closed-form C(q, v) v + g(q)."""
    p = case.params

    def pair(s: tuple[np.ndarray, ...]) -> tuple[np.ndarray, np.ndarray]:
        q, v = s[0], s[1]
        return case.arm.bias(q, v), analytic.coriolis_matrix(q, v, p) @ v + analytic.gravity(q, p)

    assert max_error(pair) < RTOL


def test_inverse_dynamics(case: Case) -> None:
    """RNEA's τ(q, v, a) equals the closed-form M a + C v + g to 1e-10 relative."""
    p = case.params

    def pair(s: tuple[np.ndarray, ...]) -> tuple[np.ndarray, np.ndarray]:
        q, v, a, _ = s
        return case.arm.inverse_dynamics(q, v, a), analytic.inverse_dynamics(q, v, a, p)

    assert max_error(pair) < RTOL


def test_forward_dynamics(case: Case) -> None:
    """ABA's q̈(q, v, τ) equals the closed-form M⁻¹ (τ − C v − g) to 1e-10 relative."""
    p = case.params

    def pair(s: tuple[np.ndarray, ...]) -> tuple[np.ndarray, np.ndarray]:
        q, v, _, tau = s
        return case.arm.forward_dynamics(q, v, tau), analytic.forward_dynamics(q, v, tau, p)

    assert max_error(pair) < RTOL


def test_energies(case: Case) -> None:
    """Pinocchio's kinetic and potential energies equal ½ vᵀ M v and Σ m g y of the closed form."""
    p = case.params
    for q, v, _, _ in STATES[:200]:
        kinetic = analytic.kinetic_energy(q, v, p)
        potential = analytic.potential_energy(q, p)
        assert relative_error(np.array(case.arm.kinetic_energy(q, v)), np.array(kinetic)) < RTOL
        assert relative_error(np.array(case.arm.potential_energy(q)), np.array(potential)) < RTOL


def test_paper_arm_tip_positions(paper_arm: pinarm.Arm) -> None:
    """The paper's arm's elbow and end effector sit where the closed-form kinematics put them."""
    arm = paper_arm
    assert arm.gravity_magnitude == PAPER.g
    for q, _, _, _ in STATES[:200]:
        elbow, tip = analytic.positions(q, PAPER)
        # the arm's plane is x-z; the closed form's (x, y) are Pinocchio's (x, z)
        np.testing.assert_allclose(arm.frame_position(q, "link2")[[0, 2]], elbow, atol=1e-14)
        np.testing.assert_allclose(arm.end_effector_position(q)[[0, 2]], tip, atol=1e-14)
        assert abs(arm.end_effector_position(q)[1]) < 1e-15
