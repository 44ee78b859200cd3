"""Arm variants for model mismatch: a payload at the end effector and scaled link masses."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

import pinarm
from pinarm import analytic

ARM = pinarm.load_arm(gravity=9.8)
RNG = np.random.default_rng(7)


def test_payload_on_the_paper_arm_is_a_heavier_tip_mass() -> None:
    """A 0.3 kg payload at the paper arm's tip gives the closed-form model with m2 = 0.8 kg."""
    heavy = ARM.with_payload(0.3)
    p = analytic.TwoLinkParameters(m2=0.8)
    assert heavy.moving_mass == ARM.moving_mass + 0.3
    for _ in range(5):
        q = RNG.uniform(-np.pi, np.pi, 2)
        np.testing.assert_allclose(heavy.mass_matrix(q), analytic.mass_matrix(q, p), atol=1e-12)
        np.testing.assert_allclose(heavy.gravity(q), analytic.gravity(q, p), atol=1e-12)
    np.testing.assert_allclose(ARM.mass_matrix([0.2, 0.3]), analytic.mass_matrix([0.2, 0.3]))


def test_payload_adds_the_point_mass_term_to_m() -> None:
    """On UR5, a payload m at the end effector changes M(q) by m Jᵀ J (J: its linear Jacobian)."""
    ur5 = pinarm.load_arm("ur5")
    mass = 2.0
    heavy = ur5.with_payload(mass)
    fid = ur5.frame_id(ur5.ee_frame)
    for _ in range(3):
        q = ur5.random_configuration(RNG)
        J = pin.computeFrameJacobian(
            ur5.model, ur5.data, q, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )[:3]
        np.testing.assert_allclose(
            heavy.mass_matrix(q) - ur5.mass_matrix(q), mass * J.T @ J, atol=1e-10
        )


def test_scaled_masses_scale_the_closed_form_model() -> None:
    """Scaling the paper arm's link masses by (2, 3) gives the closed form with m1 = 1, m2 = 1.5."""
    scaled = ARM.with_scaled_masses([2.0, 3.0])
    p = analytic.TwoLinkParameters(m1=1.0, m2=1.5)
    q = np.array([0.7, -1.2])
    np.testing.assert_allclose(scaled.mass_matrix(q), analytic.mass_matrix(q, p), atol=1e-12)
    np.testing.assert_allclose(scaled.gravity(q), analytic.gravity(q, p), atol=1e-12)
    np.testing.assert_allclose(ARM.mass_matrix(q), analytic.mass_matrix(q), atol=1e-12)
