"""The simulator: integrator accuracy, zero-order hold, limits, disturbances, failures, bad input."""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import pinarm
from pinarm import PID, SlidingMode, Step, ZeroTorque, analytic, simulate
from pinarm.errors import ConfigurationError, NonFiniteError, PinarmError, ShapeError

RAISED = np.array([1.0, 0.5])
TARGET = np.array([0.5, -0.3])


def _closed_form_fall(q0: np.ndarray, duration: float) -> np.ndarray:
    """The zero-torque state (q, v) at ``duration`` from rest at q0, by DOP853 on the closed form."""
    sol = solve_ivp(
        lambda _t, y: np.concatenate((y[2:], analytic.forward_dynamics(y[:2], y[2:], [0, 0]))),
        (0.0, duration),
        np.concatenate((q0, [0.0, 0.0])),
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
    )
    return np.asarray(sol.y[:, -1])


def _final_errors(
    arm: pinarm.Arm, integrator: str, dts: list[float], duration: float = 0.5
) -> list[float]:
    exact = _closed_form_fall(RAISED, duration)
    errors = []
    for dt in dts:
        r = simulate(arm, ZeroTorque(), None, duration, dt=dt, q0=RAISED, integrator=integrator)
        errors.append(float(np.abs(np.concatenate((r.q[-1], r.v[-1])) - exact).max()))
    return errors


def test_rk4_is_fourth_order(paper_arm: pinarm.Arm) -> None:
    """Halving dt divides RK4's error (against DOP853 at 1e-12 on the closed form) by about 16."""
    e = _final_errors(paper_arm, "rk4", [0.01, 0.005, 0.0025])
    for coarse, fine in itertools.pairwise(e):
        assert 14.0 < coarse / fine < 18.0, e


def test_semi_implicit_euler_is_first_order(paper_arm: pinarm.Arm) -> None:
    """Halving dt halves the semi-implicit Euler error."""
    e = _final_errors(paper_arm, "euler", [0.001, 0.0005, 0.00025])
    for coarse, fine in itertools.pairwise(e):
        assert 1.8 < coarse / fine < 2.2, e


def test_adaptive_matches_the_closed_form(paper_arm: pinarm.Arm) -> None:
    """The solve_ivp cross-check at tight tolerances lands on the closed-form solution."""
    exact = _closed_form_fall(RAISED, 0.5)
    r = simulate(
        paper_arm,
        ZeroTorque(),
        None,
        0.5,
        dt=0.01,
        q0=RAISED,
        integrator="adaptive",
        rtol=1e-11,
        atol=1e-11,
    )
    np.testing.assert_allclose(np.concatenate((r.q[-1], r.v[-1])), exact, atol=1e-8)


def test_adaptive_agrees_with_rk4_in_closed_loop(paper_arm: pinarm.Arm) -> None:
    """With the same zero-order-held SMC torque, "adaptive" and "rk4" give the same run."""
    runs = {
        name: simulate(
            paper_arm, SlidingMode(paper_arm, 3.0, 8.0, 0.1), Step(TARGET), 0.5, integrator=name
        )
        for name in ("rk4", "adaptive")
    }
    np.testing.assert_allclose(runs["rk4"].q, runs["adaptive"].q, atol=1e-9)
    np.testing.assert_allclose(runs["rk4"].tau, runs["adaptive"].tau, atol=1e-7)


def test_zero_torque_conserves_energy(paper_arm: pinarm.Arm) -> None:
    """Falling freely, the arm's kinetic plus potential energy (closed form) stays constant."""
    r = simulate(paper_arm, ZeroTorque(), None, 3.0, q0=RAISED)
    energy = [
        analytic.kinetic_energy(q, v) + analytic.potential_energy(q)
        for q, v in zip(r.q, r.v, strict=True)
    ]
    assert np.ptp(r.q[:, 1]) > 1.0  # the arm really moved
    np.testing.assert_allclose(energy, energy[0], atol=1e-7)


def test_zero_order_hold_keeps_the_torque_constant_between_updates(paper_arm: pinarm.Arm) -> None:
    """With control_dt = 10 dt the recorded torque is constant over each block of 10 samples."""
    r = simulate(paper_arm, PID(20.0, 5.0, 3.0), Step(TARGET), 0.2, dt=1e-3, control_dt=1e-2)
    blocks = r.tau[:200].reshape(20, 10, 2)
    np.testing.assert_array_equal(blocks, np.repeat(blocks[:, :1], 10, axis=1))
    assert (np.abs(np.diff(blocks[:, 0], axis=0)) > 0).all()
    assert r.control_dt == pytest.approx(1e-2)


def test_torque_limits_are_respected(paper_arm: pinarm.Arm) -> None:
    """The recorded torque never exceeds the limit, while the controller asked for more."""
    limit = np.array([4.0, 1.5])
    r = simulate(paper_arm, PID(100.0, 10.0, 10.0), Step(TARGET), 0.5, torque_limit=limit)
    assert r.tau_cmd is not None
    assert (np.abs(r.tau) <= limit).all()
    assert (np.abs(r.tau_cmd).max(axis=0) > 2 * limit).all()
    np.testing.assert_array_equal(r.tau, np.clip(r.tau_cmd, -limit, limit))
    urdf = simulate(paper_arm, PID(1000.0, 0.0, 0.0), Step(TARGET), 0.01, torque_limit="urdf")
    np.testing.assert_allclose(np.abs(urdf.tau[0]), paper_arm.effort_limit)


def test_disturbance_adds_to_the_plant_torque_unclipped(paper_arm: pinarm.Arm) -> None:
    """The plant's acceleration is the closed-form forward dynamics of τ + τ_ext, τ_ext not clipped."""

    def disturbance(t: float) -> np.ndarray:
        return np.array([3.0, -2.0]) if t >= 0.05 else np.zeros(2)

    r = simulate(
        paper_arm, PID(5.0, 0.0, 1.0), Step(TARGET), 0.1, torque_limit=0.5, disturbance=disturbance
    )
    assert r.tau_ext is not None
    np.testing.assert_array_equal(r.tau_ext[60], [3.0, -2.0])
    np.testing.assert_array_equal(r.tau_ext[10], [0.0, 0.0])
    for i in (0, 49, 50, 100):
        expected = analytic.forward_dynamics(r.q[i], r.v[i], r.tau[i] + r.tau_ext[i])
        np.testing.assert_allclose(r.a[i], expected, rtol=1e-10, atol=1e-10)


def test_a_diverging_run_is_reported(paper_arm: pinarm.Arm) -> None:
    """An unstable run stops with success False, a message naming the time and joint, and no NaN."""
    r = simulate(paper_arm, PID(5e4, 0.0, 0.0), Step(TARGET), 2.0, dt=1e-2)
    assert not r.success
    assert "t = " in r.message and "joint" in r.message
    assert any(name in r.message for name in paper_arm.joint_names)
    assert 1 < r.t.size < 201
    for name in ("t", "q", "v", "a", "tau", "q_ref", "e"):
        arr = getattr(r, name)
        assert arr.shape[0] == r.t.size and np.isfinite(arr).all(), name


def test_a_non_finite_torque_is_reported(paper_arm: pinarm.Arm) -> None:
    """A controller that returns NaN stops the run with a message about the torque."""

    class Broken(ZeroTorque):
        def compute(self, *args: Any) -> np.ndarray:
            return np.array([0.0, np.nan])

    r = simulate(paper_arm, Broken(), Step(TARGET), 0.1)
    assert not r.success and "torque on joint 'joint2'" in r.message
    assert r.t.size == 0 and np.isfinite(r.q).all()


def test_result_shapes_times_and_immutability(paper_arm: pinarm.Arm) -> None:
    """t[i] = i·dt over ⌊duration/dt⌋ + 1 samples (never past duration), arrays are (N, nv), and
    the result is read-only."""
    r = simulate(paper_arm, SlidingMode(paper_arm, 1.0, 1.0, 0.1), Step(TARGET), 0.0105, dt=1e-3)
    assert r.success and r.t.shape == (11,) and r.t[-1] <= 0.0105
    np.testing.assert_allclose(r.t, np.arange(11) * 1e-3)
    for name in ("q", "v", "a", "tau", "q_ref", "v_ref", "a_ref", "e", "s"):
        assert getattr(r, name).shape == (11, 2), name
    assert simulate(paper_arm, ZeroTorque(), None, 0.3, dt=0.1).t.size == 4  # 0.3 / 0.1 = 2.9999...
    with pytest.raises(ValueError):
        r.q[0, 0] = 1.0
    assert r.tau_cmd is None and r.tau_ext is None
    assert simulate(paper_arm, PID(1.0, 0.0, 0.0), Step(TARGET), 0.01).s is None


def test_default_start_is_the_reference_start(paper_arm: pinarm.Arm) -> None:
    """Without q0 the arm starts at rest where the reference starts."""
    ref = pinarm.Quintic([0.2, 0.4], TARGET, 1.0)
    r = simulate(paper_arm, ZeroTorque(), ref, 0.01)
    np.testing.assert_array_equal(r.q[0], [0.2, 0.4])
    np.testing.assert_array_equal(r.v[0], [0.0, 0.0])


def _continuous_arm(tmp_path: Path) -> pinarm.Arm:
    text = (
        pinarm.arm.robots.default_urdf().read_text().replace('type="revolute"', 'type="continuous"')
    )
    path = tmp_path / "two_link_continuous.urdf"
    path.write_text(text)
    return pinarm.load_arm(path, gravity=9.8)


def test_continuous_joints_match_revolute_joints(paper_arm: pinarm.Arm, tmp_path: Path) -> None:
    """An arm with continuous joints (nq = 4, nv = 2) falls exactly like its revolute twin."""
    cont = _continuous_arm(tmp_path)
    assert (cont.nq, cont.nv) == (4, 2)
    a = simulate(cont, ZeroTorque(), None, 1.0, q0=RAISED)
    b = simulate(paper_arm, ZeroTorque(), None, 1.0, q0=RAISED)
    assert a.configuration.shape == (1001, 4)
    assert a.q.shape == a.q_ref.shape == (1001, 2)  # joint angles, like the revolute twin's
    angles = np.arctan2(a.configuration[:, 1::2], a.configuration[:, 0::2])
    np.testing.assert_allclose(np.angle(np.exp(1j * (angles - b.q))), 0.0, atol=1e-10)
    np.testing.assert_allclose(a.q, b.q, atol=1e-10)  # unwrapped: no jump at ±π
    np.testing.assert_allclose(a.v, b.v, atol=1e-10)


def test_continuous_joints_track_across_pi(tmp_path: Path) -> None:
    """On continuous joints the SMC tracks a reference through ±π, with the wrapped error small."""
    cont = _continuous_arm(tmp_path)
    ref = pinarm.Quintic([2.8, 0.0], [3.6, 0.5], 1.0)
    r = simulate(cont, SlidingMode(cont, 5.0, 10.0, 0.05), ref, 1.5, integrator="euler")
    assert r.success
    assert np.abs(r.e).max() < 1e-2
    c = r.configuration[-1]
    np.testing.assert_allclose(np.arctan2(c[1], c[0]), 3.6 - 2 * np.pi, atol=1e-3)
    np.testing.assert_allclose(r.q[-1], [3.6, 0.5], atol=1e-3)  # the angle, unwrapped past π


@pytest.mark.parametrize(
    ("kwargs", "error", "words"),
    [
        ({"dt": 0.0}, ConfigurationError, "dt: must be a finite time > 0"),
        ({"duration": -1.0}, ConfigurationError, "duration"),
        ({"integrator": "rk45"}, ConfigurationError, "integrator"),
        ({"control_dt": 2.5e-3}, ConfigurationError, "whole multiple of dt"),
        ({"torque_limit": -1.0}, ConfigurationError, "torque_limit"),
        ({"torque_limit": [1.0, 2.0, 3.0]}, ShapeError, "torque_limit"),
        ({"torque_limit": "effort"}, ConfigurationError, "'urdf'"),
        ({"q0": [0.0, 0.0, 0.0]}, ShapeError, "q0"),
        ({"q0": [0.0, np.nan]}, NonFiniteError, "q0"),
        ({"v0": [0.0]}, ShapeError, "v0"),
        ({"reference": Step([1.0, 2.0, 3.0])}, ShapeError, "reference"),
        ({"reference": [1.0, 2.0]}, ConfigurationError, "reference"),
        ({"disturbance": lambda t: np.zeros(3)}, ShapeError, "disturbance"),
        ({"disturbance": 3.0}, ConfigurationError, "disturbance"),
        ({"controller": 3.0}, ConfigurationError, "controller"),
        ({"duration": 5e-4}, ConfigurationError, "shorter than one step"),
        ({"duration": 1e9, "dt": 1e-9}, ConfigurationError, r"1e\+18 samples.*EiB of memory"),
        ({"reference": lambda t: ([0.0] * 3, [0.0] * 3, [0.0] * 3)}, ShapeError, "q_d"),
        ({"reference": lambda t: [0.0, 0.0]}, ConfigurationError, "three vectors"),
        ({"arm": "two_link"}, ConfigurationError, "arm"),
    ],
)
def test_bad_input_raises(
    paper_arm: pinarm.Arm, kwargs: dict[str, Any], error: type[PinarmError], words: str
) -> None:
    """Every bad argument of simulate() raises the matching PinarmError, naming the argument."""
    args: dict[str, Any] = {
        "arm": paper_arm,
        "controller": PID(1.0, 0.0, 0.0),
        "reference": Step(TARGET),
        "duration": 0.01,
    }
    args.update(kwargs)
    with pytest.raises(error, match=words):
        simulate(**args)


def test_a_controller_built_for_another_arm_is_refused(
    paper_arm: pinarm.Arm, ur5: pinarm.Arm
) -> None:
    """A controller bound to UR5 (nv = 6) cannot drive the paper's arm (nv = 2)."""
    with pytest.raises(ConfigurationError, match="nv = 6"):
        simulate(paper_arm, SlidingMode(ur5, 1.0, 1.0, 1.0), Step(TARGET), 0.01)


def test_a_controller_returning_the_wrong_size_is_refused(paper_arm: pinarm.Arm) -> None:
    """A controller whose fast path returns a torque of the wrong size fails before the run."""

    class Wrong(ZeroTorque):
        def compute(self, *args: Any) -> np.ndarray:
            return np.zeros(3)

    with pytest.raises(ShapeError, match=r"compute\(\): expected shape \(2,\), got \(3,\)"):
        simulate(paper_arm, Wrong(), Step(TARGET), 0.01)
