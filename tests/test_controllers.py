"""Controllers called by hand: their formulas against independent computations, and bad input."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pinarm
from pinarm import PID, ComputedTorquePD, RefSample, SlidingMode, ZeroTorque, analytic
from pinarm.errors import ConfigurationError, PinarmError, ShapeError

ARM = pinarm.load_arm(gravity=9.8)
Q = np.array([0.4, -0.7])
V = np.array([0.3, -1.1])
REF = (np.array([0.1, 0.2]), np.array([-0.5, 0.4]), np.array([2.0, -1.0]))


def test_pid_is_the_papers_eqs_15_16() -> None:
    """The PID torque is Kp (q_d − q) − Kd q̇ + Ki Σ (q_d − q) Δt over the calls' time steps."""
    kp, ki, kd = np.array([30.0, 20.0]), np.array([5.0, 3.0]), np.array([4.0, 2.0])
    pid = PID(kp, ki, kd)
    integral = np.zeros(2)
    t_last = None
    rng = np.random.default_rng(1)
    for t in (0.0, 0.01, 0.03, 0.035, 0.1):
        q, v = rng.normal(size=2), rng.normal(size=2)
        e = REF[0] - q
        integral += e * (0.0 if t_last is None else t - t_last)
        t_last = t
        expected = kp * e - kd * v + ki * integral
        np.testing.assert_allclose(pid(t, q, v, REF), expected, rtol=1e-14)
    pid.reset()
    np.testing.assert_allclose(pid(1.0, Q, V, REF), kp * (REF[0] - Q) - kd * V, rtol=1e-14)


def test_pid_error_derivative() -> None:
    """With derivative="error" the damping acts on q̇_d − q̇ instead of −q̇."""
    pid = PID(10.0, 0.0, 3.0, derivative="error")
    np.testing.assert_allclose(pid(0.0, Q, V, REF), 10 * (REF[0] - Q) + 3 * (REF[1] - V))


def test_pid_anti_windup_holds_the_integral_only_while_clamped() -> None:
    """Under a torque limit, a joint's integral stops growing while its torque saturates the same way."""
    pid = PID([100.0, 1.0], [10.0, 10.0], 0.0)
    pid.bind(ARM, torque_limit=[5.0, 5.0])
    pid.reset()
    q = np.zeros(2)
    ref = RefSample(np.array([1.0, 0.1]), np.zeros(2), np.zeros(2))
    for t in np.arange(0.0, 1.0, 0.01):
        pid.compute(float(t), q[None], np.zeros((1, 2)), ref)
    assert pid.integral is not None and pid.integral.shape == (1, 2)
    integral = pid.integral[0]
    # joint 1: Kp e = 100 N·m saturates from the start, so its integral never grows;
    # joint 2: 1·0.1 + 10·I stays below 5 N·m until I = 0.49, and I reaches 0.099 by t = 0.99 s.
    assert integral[0] == 0.0
    np.testing.assert_allclose(integral[1], 0.1 * 0.99, rtol=1e-12)


def _smc_by_hand(lam: float, k: float, phi: float, switching: str) -> np.ndarray:
    e, ed = Q - REF[0], V - REF[1]
    s = ed + lam * e
    fn = {
        "sign": np.sign(s),
        "sat": np.where(np.abs(s) <= phi, s / phi, np.sign(s)),
        "tanh": np.tanh(s / phi),
    }[switching]
    a = REF[2] - lam * ed - k * fn
    M = analytic.mass_matrix(Q)
    h = analytic.coriolis_matrix(Q, V) @ V + analytic.gravity(Q)
    return M @ a + h


@pytest.mark.parametrize("switching", ["sign", "sat", "tanh"])
@pytest.mark.parametrize("phi", [0.1, 10.0])
def test_sliding_mode_is_computed_torque_with_switching(switching: str, phi: float) -> None:
    """SMC torque is M(q)(q̈_d − Λė − K φ(s)) + C q̇ + g with the closed-form two-link model."""
    smc = SlidingMode(ARM, lam=2.5, k=4.0, phi=phi, switching=switching)
    tau = smc(0.0, Q, V, REF)
    np.testing.assert_allclose(tau, _smc_by_hand(2.5, 4.0, phi, switching), rtol=1e-12)
    assert smc.s is not None
    np.testing.assert_allclose(smc.s[0], (V - REF[1]) + 2.5 * (Q - REF[0]), rtol=1e-14)


def test_computed_torque_pd() -> None:
    """CTC-PD torque is M(q)(q̈_d − Kd ė − Kp e) + C q̇ + g with the closed-form model."""
    ctc = ComputedTorquePD(ARM, kp=[16.0, 9.0], kd=[8.0, 6.0])
    a = REF[2] - np.array([8.0, 6.0]) * (V - REF[1]) - np.array([16.0, 9.0]) * (Q - REF[0])
    expected = analytic.inverse_dynamics(Q, V, a)
    np.testing.assert_allclose(ctc(0.0, Q, V, REF), expected, rtol=1e-12)
    assert ctc.s is None


def test_zero_torque() -> None:
    """The uncompensated controller applies no torque."""
    np.testing.assert_array_equal(ZeroTorque()(0.0, Q, V, REF), [0.0, 0.0])


def test_calls_return_fresh_arrays() -> None:
    """The checked call returns a new array each time, which the caller may keep."""
    smc = SlidingMode(ARM, 1.0, 1.0, 1.0)
    first = smc(0.0, Q, V, REF)
    kept = first.copy()
    smc(0.0, Q + 1.0, V, REF)
    np.testing.assert_array_equal(first, kept)


@pytest.mark.parametrize(
    ("build", "error", "words"),
    [
        (lambda: PID(-1.0, 0.0, 0.0), ConfigurationError, "kp: every entry must be >= 0"),
        (lambda: PID(1.0, [1.0, 2.0], [1.0, 2.0, 3.0]), ShapeError, "kd"),
        (lambda: PID(1.0, 1.0, 1.0, derivative="rate"), ConfigurationError, "derivative"),
        (
            lambda: SlidingMode(ARM, 1.0, 1.0, 0.0),
            ConfigurationError,
            "phi: every entry must be > 0",
        ),
        (lambda: SlidingMode(ARM, 1.0, 1.0, -0.1), ConfigurationError, "phi"),
        (lambda: SlidingMode(ARM, 0.0, 1.0, 0.1), ConfigurationError, "lam"),
        (lambda: SlidingMode(ARM, 1.0, -1.0, 0.1), ConfigurationError, "k:"),
        (
            lambda: SlidingMode(ARM, [1.0, 2.0, 3.0], 1.0, 0.1),
            ShapeError,
            r"lam: expected shape \(2,\)",
        ),
        (
            lambda: SlidingMode(ARM, 1.0, 1.0, 0.1, switching="smooth"),
            ConfigurationError,
            "switching",
        ),
        (lambda: SlidingMode("two_link", 1.0, 1.0, 0.1), ConfigurationError, "model_arm"),  # type: ignore[arg-type]
        (lambda: ComputedTorquePD(ARM, [1.0, 2.0, 3.0], 1.0), ShapeError, "kp"),
        (lambda: ComputedTorquePD(ARM, 1.0, np.inf), ConfigurationError, "kd"),
    ],
)
def test_bad_parameters_raise(build: object, error: type[PinarmError], words: str) -> None:
    """Negative gains, a non-positive Φ or Λ, wrong sizes and unknown options are PinarmErrors."""
    with pytest.raises(error, match=words):
        build()  # type: ignore[operator]


def test_bad_call_arguments_raise() -> None:
    """A state or reference of the wrong size is a ShapeError, a malformed ref a ConfigurationError."""
    smc = SlidingMode(ARM, 1.0, 1.0, 0.1)
    with pytest.raises(ShapeError, match=r"q: expected shape \(2,\), got \(3,\)"):
        smc(0.0, [0.0, 0.0, 0.0], V, REF)
    with pytest.raises(ShapeError, match="qd_d"):
        smc(0.0, Q, V, (REF[0], np.zeros(3), REF[2]))
    with pytest.raises(ConfigurationError, match="ref"):
        smc(0.0, Q, V, REF[0])  # type: ignore[arg-type]


def test_binding_to_an_arm_of_another_size_raises() -> None:
    """A controller built for one number of joints refuses an arm with another."""
    with pytest.raises(ConfigurationError, match="nv = 3"):
        PID([1.0, 1.0, 1.0], 0.0, 0.0).bind(ARM)
    PID(1.0, 0.0, 0.0).bind(ARM)  # scalar gains fit any arm


def test_per_joint_gains_of_different_sizes_name_both() -> None:
    """PID gains with 3 and 2 entries are refused with a message naming both gains and sizes."""
    from pinarm import PID
    from pinarm.errors import ShapeError

    with pytest.raises(ShapeError, match=r"ki \(per-joint gains must agree, kp has 3\)"):
        PID([1.0, 2.0, 3.0], [1.0, 2.0], 0.0)


def test_model_based_controllers_own_their_pinocchio_data() -> None:
    """SlidingMode evaluates its model arm with its own Pinocchio data: inverse_dynamics is
    M(q) a + C q̇ + g and gravity is g(q) of the closed-form model, without the arm's data."""
    smc = SlidingMode(ARM, 1.0, 1.0, 1.0)
    assert smc.model is ARM.model and smc.data is not ARM.data
    a = np.array([0.7, -1.3])
    np.testing.assert_allclose(smc.inverse_dynamics(Q, V, a), analytic.inverse_dynamics(Q, V, a))
    np.testing.assert_allclose(smc.gravity(Q), analytic.gravity(Q), rtol=1e-12)


def test_errors_on_continuous_joints_wrap_the_angle(tmp_path: Path) -> None:
    """On an arm with continuous joints (nq = 4), the PID and the SMC see the error from π − 0.1
    to −π + 0.1 rad as 0.2 rad the short way, as Arm.joint_error does."""
    path = tmp_path / "continuous.urdf"
    path.write_text(
        pinarm.arm.robots.default_urdf().read_text().replace('type="revolute"', 'type="continuous"')
    )
    cont = pinarm.load_arm(path, gravity=9.8)
    q = cont.configuration([np.pi - 0.1, 0.3])
    ref = RefSample(np.array([-np.pi + 0.1, 0.3]), np.zeros(2), np.zeros(2))
    pid = PID(10.0, 0.0, 0.0)
    pid.bind(cont)
    np.testing.assert_allclose(pid(0.0, q, np.zeros(2), ref), [2.0, 0.0], atol=1e-12)
    smc = SlidingMode(cont, lam=3.0, k=0.0, phi=1.0)
    smc(0.0, q, np.zeros(2), ref)
    assert smc.s is not None
    np.testing.assert_allclose(smc.s[0], 3.0 * cont.joint_error(q, ref.q), atol=1e-12)
    np.testing.assert_allclose(smc.s[0], [-0.6, 0.0], atol=1e-12)
