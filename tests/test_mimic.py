"""Mimic joints follow their leader (q_m = r·q + offset): nv counts the independent joints and the
dynamics are the projected ones, checked against the closed form and by energy conservation."""

from __future__ import annotations

import numpy as np
import pytest

import pinarm
from pinarm import analytic
from pinarm.analytic import PAPER

R, OFFSET = 0.5, 0.3
G = np.array([1.0, R])
"""∂(θ1, θ2)/∂θ: joint2 = 0.5·joint1 + 0.3 rad."""


@pytest.fixture(scope="module")
def mimic_arm(tmp_path_factory: pytest.TempPathFactory) -> pinarm.Arm:
    """The paper's arm with joint2 mimicking joint1."""
    text = pinarm.arm.default_urdf().read_text()
    marker = '<joint name="joint2"'
    head, tail = text.split(marker)
    end = tail.index("</joint>")
    tail = (tail[:end] + f'<mimic joint="joint1" multiplier="{R}" offset="{OFFSET}"/>'
            + tail[end:])  # fmt: skip
    path = tmp_path_factory.mktemp("mimic") / "two_link_mimic.urdf"
    path.write_text(head + marker + tail)
    return pinarm.load_arm(path, gravity=PAPER.g)


def full(theta: float) -> np.ndarray:
    return np.array([theta, R * theta + OFFSET])


def test_nv_counts_the_independent_joints(mimic_arm: pinarm.Arm) -> None:
    """One independent joint: nq = nv = 1, joint_names = ('joint1',)."""
    assert (mimic_arm.nq, mimic_arm.nv) == (1, 1)
    assert mimic_arm.joint_names == ("joint1",)


@pytest.mark.parametrize("theta", [-1.2, 0.0, 0.7, 2.5])
def test_projected_dynamics_equal_the_closed_form(mimic_arm: pinarm.Arm, theta: float) -> None:
    """M = Gᵀ M_full G, g = Gᵀ g_full, h = Gᵀ h_full(G v), C v = h − g and ABA = M⁻¹(τ − h),
    with the two-link closed form at θ2 = r θ1 + offset."""
    q, v, tau = np.array([theta]), np.array([0.8]), np.array([1.5])
    qf, vf = full(theta), G * v[0]
    M = G @ analytic.mass_matrix(qf, PAPER) @ G
    g = G @ analytic.gravity(qf, PAPER)
    h = G @ (analytic.coriolis_matrix(qf, vf, PAPER) @ vf) + g
    np.testing.assert_allclose(mimic_arm.mass_matrix(q), [[M]], rtol=1e-12)
    np.testing.assert_allclose(mimic_arm.gravity(q), [g], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(mimic_arm.bias(q, v), [h], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(mimic_arm.coriolis_matrix(q, v) @ v, [h - g], atol=1e-12)
    np.testing.assert_allclose(
        mimic_arm.forward_dynamics(q, v, tau), [(tau[0] - h) / M], rtol=1e-12
    )
    np.testing.assert_allclose(
        mimic_arm.kinetic_energy(q, v), analytic.kinetic_energy(qf, vf, PAPER), rtol=1e-12
    )


def test_mdot_minus_2c_is_skew(mimic_arm: pinarm.Arm) -> None:
    """Ṁ − 2C is skew-symmetric (zero for one joint), Ṁ by central differences."""
    q, v, eps = np.array([0.4]), np.array([1.1]), 1e-6
    Mdot = (mimic_arm.mass_matrix(q + eps * v) - mimic_arm.mass_matrix(q - eps * v)) / (2 * eps)
    np.testing.assert_allclose(Mdot - 2 * mimic_arm.coriolis_matrix(q, v), 0.0, atol=1e-8)


def test_a_free_fall_conserves_energy(mimic_arm: pinarm.Arm) -> None:
    """Without torque the mimic arm swings with kinetic + potential energy constant (RK4)."""
    result = pinarm.simulate(mimic_arm, pinarm.ZeroTorque(), None, 2.0, q0=[0.5])
    assert result.success
    energy = [
        mimic_arm.kinetic_energy(q, v) + mimic_arm.potential_energy(q)
        for q, v in zip(result.q[::50], result.v[::50], strict=True)
    ]
    assert np.ptp(energy) < 1e-6 * max(1.0, abs(energy[0]))
    assert np.ptp(result.q[:, 0]) > 0.5  # it moved


def test_panda_has_eight_degrees_of_freedom(panda: pinarm.Arm) -> None:
    """Panda's second finger mimics the first: nv = 8, not 9."""
    assert panda.nv == 8
    assert "panda_finger_joint2" not in panda.joint_names
    assert panda.position_units[-1] == "m"


def test_pinarm_info_says_which_joint_follows_which(panda: pinarm.Arm) -> None:
    """Arm.mimic_joints and ``pinarm info`` name the follower, its leader, multiplier, offset."""
    assert panda.mimic_joints == {"panda_finger_joint2": ("panda_finger_joint1", 1.0, 0.0)}
    summary = pinarm.arm.arm_summary(panda)
    assert summary["mimic"] == [
        {"name": "panda_finger_joint2", "leader": "panda_finger_joint1", "multiplier": 1.0,
         "offset": 0.0}
    ]  # fmt: skip
    assert "panda_finger_joint2 follows panda_finger_joint1" in pinarm.arm.format_summary(summary)
