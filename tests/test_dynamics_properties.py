"""Identities every rigid-body model satisfies, checked on the paper's arm, UR5 and Panda.

Each test draws random states from a fixed seed: q from ``Arm.random_configuration`` (within the
joint limits), |v| ≤ 2 rad/s, |a| ≤ 5 rad/s². Finite differences step along the configuration
manifold with ``pin.integrate``, so they also hold for arms whose ``nq`` differs from ``nv``.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pinocchio as pin
import pytest

import pinarm

N_STATES = 50
EPS = 1e-6
"""Central finite-difference step [rad or m]; truncation ~EPS², round-off ~1e-16/EPS."""


@pytest.fixture(scope="module", params=["paper", "ur5", "panda"])
def arm(request: pytest.FixtureRequest) -> pinarm.Arm:
    """The session's arm fixture: ``paper_arm`` (gravity 9.8 m/s²), ``ur5`` or ``panda`` (9.81)."""
    return request.getfixturevalue({"paper": "paper_arm"}.get(request.param, request.param))


def random_states(arm: pinarm.Arm, seed: int = 7) -> Iterator[tuple[np.ndarray, ...]]:
    """``N_STATES`` random (q, v, a, τ) for the arm."""
    rng = np.random.default_rng(seed)
    for _ in range(N_STATES):
        yield (
            arm.random_configuration(rng),
            rng.uniform(-2.0, 2.0, arm.nv),
            rng.uniform(-5.0, 5.0, arm.nv),
            rng.uniform(-10.0, 10.0, arm.nv),
        )


def close(x: np.ndarray, y: np.ndarray, rtol: float, floor: float = 1e-6) -> bool:
    """‖x − y‖ ≤ rtol · max(‖y‖, floor)."""
    return bool(np.linalg.norm(x - y) <= rtol * max(float(np.linalg.norm(y)), floor))


def test_mass_matrix_symmetric_positive_definite(arm: pinarm.Arm) -> None:
    """M(q) is positive definite and equals, column by column, rnea(q, 0, eᵢ) − g(q) (so it is symmetric)."""
    identity = np.eye(arm.nv)
    zero = np.zeros(arm.nv)
    for q, _, _, _ in random_states(arm):
        M = arm.mass_matrix(q)
        g = arm.gravity(q)
        by_rnea = np.column_stack([arm.inverse_dynamics(q, zero, e) - g for e in identity])
        assert close(M, by_rnea, 1e-12)
        np.testing.assert_allclose(by_rnea, by_rnea.T, rtol=0, atol=1e-12 * np.abs(M).max())
        assert np.linalg.eigvalsh(M).min() > 0
        np.linalg.cholesky(M)


def test_rnea_is_mass_matrix_times_a_plus_bias(arm: pinarm.Arm) -> None:
    """rnea(q, v, a) = M(q) a + h(q, v)."""
    for q, v, a, _ in random_states(arm):
        assert close(arm.inverse_dynamics(q, v, a), arm.mass_matrix(q) @ a + arm.bias(q, v), 1e-12)


def test_rnea_at_rest_is_gravity(arm: pinarm.Arm) -> None:
    """rnea(q, 0, 0) = g(q), and the bias at zero velocity is g(q) as well."""
    zero = np.zeros(arm.nv)
    for q, _, _, _ in random_states(arm):
        g = arm.gravity(q)
        assert close(arm.inverse_dynamics(q, zero, zero), g, 1e-13)
        assert close(arm.bias(q, zero), g, 1e-13)


def test_aba_inverts_rnea(arm: pinarm.Arm) -> None:
    """aba(q, v, rnea(q, v, a)) = a, and rnea(q, v, aba(q, v, τ)) = τ."""
    for q, v, a, tau in random_states(arm):
        assert close(arm.forward_dynamics(q, v, arm.inverse_dynamics(q, v, a)), a, 1e-11)
        assert close(arm.inverse_dynamics(q, v, arm.forward_dynamics(q, v, tau)), tau, 1e-11)


def test_mass_matrix_derivative_minus_twice_coriolis_is_skew(arm: pinarm.Arm) -> None:
    """Ṁ − 2C is skew-symmetric, with Ṁ = dM/dt along v by central finite differences."""
    model = arm.model
    for q, v, _, _ in random_states(arm):
        plus = arm.mass_matrix(pin.integrate(model, q, EPS * v))
        minus = arm.mass_matrix(pin.integrate(model, q, -EPS * v))
        M_dot = (plus - minus) / (2 * EPS)
        S = M_dot - 2 * arm.coriolis_matrix(q, v)
        scale = np.linalg.norm(arm.mass_matrix(q)) * np.linalg.norm(v)
        assert np.linalg.norm(S + S.T) <= 1e-7 * scale
        # Ṁ itself is C + Cᵀ: the skew test is not passed by a C that is merely zero
        assert close(M_dot, arm.coriolis_matrix(q, v) + arm.coriolis_matrix(q, v).T, 1e-6, 1e-3)


def test_gravity_is_gradient_of_potential_energy(arm: pinarm.Arm) -> None:
    """g(q) = ∂P/∂q, with the derivative by central finite differences along each joint."""
    model = arm.model
    identity = np.eye(arm.nv)
    for q, _, _, _ in random_states(arm):
        grad = np.array(
            [
                arm.potential_energy(pin.integrate(model, q, EPS * e))
                - arm.potential_energy(pin.integrate(model, q, -EPS * e))
                for e in identity
            ]
        ) / (2 * EPS)
        assert close(grad, arm.gravity(q), 1e-7, 1e-3)


def rk4_free_motion(
    arm: pinarm.Arm, q: np.ndarray, v: np.ndarray, dt: float, steps: int, every: int
) -> tuple[np.ndarray, np.ndarray]:
    """Integrate the unactuated arm (τ = 0) with classic RK4 on the arm's own forward dynamics;
    positions advance by ``pin.integrate``.

    Returns:
        The kinetic and the potential energy [J] every ``every`` steps, the initial state first.
    """
    model = arm.model
    zero = np.zeros(arm.nv)
    half = 0.5 * dt
    aba = arm.forward_dynamics  # Pinocchio's ABA, projected for Panda's mimic finger
    kinetic = [arm.kinetic_energy(q, v)]
    potential = [arm.potential_energy(q)]
    for k in range(1, steps + 1):
        a1 = aba(q, v, zero)
        v2 = v + half * a1
        a2 = aba(pin.integrate(model, q, half * v), v2, zero)
        v3 = v + half * a2
        a3 = aba(pin.integrate(model, q, half * v2), v3, zero)
        v4 = v + dt * a3
        a4 = aba(pin.integrate(model, q, dt * v3), v4, zero)
        q = pin.integrate(model, q, (dt / 6) * (v + 2 * v2 + 2 * v3 + v4))
        v = v + (dt / 6) * (a1 + 2 * a2 + 2 * a3 + a4)
        if k % every == 0:
            kinetic.append(arm.kinetic_energy(q, v))
            potential.append(arm.potential_energy(q))
    return np.array(kinetic), np.array(potential)


def test_energy_conserved_without_torque(arm: pinarm.Arm) -> None:
    """With τ = 0, RK4 at dt = 1e-4 s keeps T + P constant over 5 s to 1e-6 of the largest T reached."""
    rng = np.random.default_rng(3)
    q0 = arm.random_configuration(rng)
    v0 = rng.uniform(-1.0, 1.0, arm.nv)
    kinetic, potential = rk4_free_motion(arm.copy(), q0, v0, dt=1e-4, steps=50_000, every=100)
    energy = kinetic + potential
    # the motion is not trivial: energy flows between kinetic and potential
    assert np.ptp(potential) > 0.1 * kinetic.max()
    drift = np.abs(energy - energy[0]).max()
    assert drift < 1e-6 * kinetic.max()
