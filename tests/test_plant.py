"""The plant's friction, armature and joint stops, against energy, linear algebra and free runs."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from scipy.integrate import simpson

import pinarm
from pinarm.errors import ConfigurationError, PinarmError

RAISED = np.array([0.6, -0.4])


def _energy(arm: pinarm.Arm, run: pinarm.SimulationResult) -> np.ndarray:
    return np.array(
        [
            arm.kinetic_energy(q, v) + arm.potential_energy(q)
            for q, v in zip(run.q, run.v, strict=True)
        ]
    )


@pytest.mark.parametrize("viscous, coulomb", [(0.2, 0.0), (0.0, 0.3), ([0.1, 0.05], [0.2, 0.1])])
def test_friction_dissipates_exactly_the_work_of_its_torque(paper_arm, viscous, coulomb) -> None:
    """E(T) − E(0) = ∫ τ_f · q̇ dt for the unactuated arm, τ_f = −b q̇ − F_c tanh(q̇ / v_s)
    computed here from the recorded velocities (Simpson's rule on 1 ms samples)."""
    v_s = 0.05
    friction = pinarm.Friction(viscous=viscous, coulomb=coulomb, v_s=v_s)
    run = pinarm.simulate(
        paper_arm, pinarm.ZeroTorque(), None, 3.0, dt=5e-4, q0=RAISED, friction=friction
    )
    b, fc = np.broadcast_to(viscous, 2), np.broadcast_to(coulomb, 2)
    tau_f = -b * run.v - fc * np.tanh(run.v / v_s)
    np.testing.assert_allclose(run.tau_friction, tau_f, rtol=1e-12, atol=1e-12)
    work = simpson(np.sum(tau_f * run.v, axis=1), x=run.t)
    energy = _energy(paper_arm, run)
    assert work < -0.5  # the arm swings: friction takes a good part of its energy
    assert energy[-1] - energy[0] == pytest.approx(work, rel=1e-6, abs=1e-7)


def test_the_adaptive_integrator_sees_the_same_friction(paper_arm) -> None:
    """solve_ivp (rtol 1e-9) with friction in its right-hand side: the same energy balance."""
    friction = pinarm.Friction(viscous=0.1, coulomb=0.2, v_s=0.05)
    run = pinarm.simulate(
        paper_arm,
        pinarm.ZeroTorque(),
        None,
        1.0,
        dt=1e-3,
        q0=RAISED,
        friction=friction,
        integrator="adaptive",
    )
    work = simpson(np.sum(run.tau_friction * run.v, axis=1), x=run.t)
    energy = _energy(paper_arm, run)
    assert work < -0.05
    assert energy[-1] - energy[0] == pytest.approx(work, rel=1e-5)


def test_without_friction_the_unactuated_arm_keeps_its_energy(paper_arm) -> None:
    run = pinarm.simulate(
        paper_arm, pinarm.ZeroTorque(), None, 3.0, dt=5e-4, q0=RAISED, friction=pinarm.Friction()
    )
    energy = _energy(paper_arm, run)
    assert np.ptp(energy) < 1e-7
    assert run.tau_friction is None  # all-zero friction takes the ideal arm's path


def test_armature_is_added_to_the_mass_matrix_of_the_plant_only(paper_arm) -> None:
    """a = (M + diag(I_a))⁻¹ (τ − h) at every sample; the arm's own model is unchanged."""
    armature = np.array([0.3, 0.1])
    run = pinarm.simulate(
        paper_arm,
        pinarm.ZeroTorque(),
        None,
        0.5,
        q0=RAISED,
        friction=pinarm.Friction(armature=armature),
    )
    assert not paper_arm.model.armature.any()
    for i in (0, 200, 500):
        q, v = run.q[i], run.v[i]
        M = paper_arm.mass_matrix(q) + np.diag(armature)
        h = paper_arm.bias(q, v)
        np.testing.assert_allclose(run.a[i], np.linalg.solve(M, -h), rtol=1e-10)


def test_urdf_friction_is_the_dynamics_tag(tmp_path) -> None:
    """friction="urdf" on the Panda (damping 0.003 on the arm joints, 0.3 on the fingers) runs
    like Friction(viscous=damping, coulomb=friction)."""
    arm = pinarm.load_arm("panda", gravity=9.8)
    damping = np.array(arm.model.damping)
    assert damping.any()
    common = dict(duration=0.3, q0=arm.neutral())
    a = pinarm.simulate(arm, pinarm.ZeroTorque(), None, friction="urdf", **common)
    b = pinarm.simulate(
        arm,
        pinarm.ZeroTorque(),
        None,
        friction=pinarm.Friction(viscous=damping, coulomb=np.array(arm.model.friction)),
        **common,
    )
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_allclose(a.tau_friction, -damping * a.v, atol=1e-15)


def _limited(arm: pinarm.Arm, lower: list[float], upper: list[float]) -> pinarm.Arm:
    out = arm.copy()
    out.model.lowerPositionLimit = np.array(lower)
    out.model.upperPositionLimit = np.array(upper)
    return out


@pytest.mark.parametrize("integrator", ["rk4", "euler", "adaptive"])
def test_a_stop_is_never_passed_and_each_hit_is_recorded_once(paper_arm, integrator) -> None:
    """The arm falls from horizontal onto a stop at −0.8 rad, its elbow swings into one at 0.05 rad: no recorded q is beyond
    a limit (the clamp's tolerance is 0), the run equals the free run up to the first sample
    that crosses, and that sample's time is the first event."""
    arm = _limited(paper_arm, [-0.8, -0.3], [np.pi, 0.05])
    q0 = np.zeros(2)
    common = dict(duration=1.5, q0=q0, integrator=integrator, dt=1e-3)
    free = pinarm.simulate(arm, pinarm.ZeroTorque(), None, **common)
    run = pinarm.simulate(arm, pinarm.ZeroTorque(), None, joint_limits=True, **common)
    assert (run.q >= arm.lower).all() and (run.q <= arm.upper).all()
    below, above = free.q < arm.lower, free.q > arm.upper
    crossed = np.flatnonzero((below | above).any(axis=1))[0]
    np.testing.assert_array_equal(run.q[:crossed], free.q[:crossed])
    first = run.events[0]
    k = int(np.argmax(below[crossed] | above[crossed]))
    kind = "lower" if below[crossed, k] else "upper"
    assert (first.t, first.joint, first.kind) == (crossed * 1e-3, arm.joint_names[k], kind)
    assert first.value * (1 if kind == "upper" else -1) > 0  # the impact speed, into the stop
    j = 0
    # joint1 stays pressed against its stop (one event); joint2 swings up into its upper stop
    kinds = [(ev.joint, ev.kind) for ev in run.events]
    assert kinds.count(("joint1", "lower")) == 1 and ("joint2", "upper") in kinds
    assert run.q[-1][j] == arm.lower[j] and run.v[-1][j] == 0.0
    assert (run.q[:, 1] == arm.upper[1]).any()


def test_velocity_limits_are_reported_not_enforced(paper_arm) -> None:
    """The URDF's 10 rad/s: a fast fall from upright exceeds it; the run is not changed."""
    arm = paper_arm.copy()
    arm.model.velocityLimit = np.array([2.0, 2.0])
    q0 = np.array([1.5, 0.0])
    free = pinarm.simulate(arm, pinarm.ZeroTorque(), None, 1.0, q0=q0)
    run = pinarm.simulate(arm, pinarm.ZeroTorque(), None, 1.0, q0=q0, joint_limits=True)
    np.testing.assert_array_equal(run.q, free.q)
    fast = [ev for ev in run.events if ev.kind == "velocity"]
    assert fast
    ev = fast[0]
    i = round(ev.t / 1e-3)
    j = arm.joint_names.index(ev.joint)
    assert abs(free.v[i, j]) > 2.0 and (np.abs(free.v[:i]) <= 2.0).all()
    assert "velocity limits exceeded" in str(pinarm.metrics.verdict(run))


def test_limits_off_changes_nothing(paper_arm) -> None:
    smc = pinarm.SlidingMode(paper_arm, lam=5.0, k=20.0, phi=0.2)
    a = pinarm.simulate(paper_arm, smc, pinarm.Step([0.8, 0.4]), 1.0)
    b = pinarm.simulate(paper_arm, smc, pinarm.Step([0.8, 0.4]), 1.0, joint_limits=True)
    np.testing.assert_array_equal(a.q, b.q)
    assert a.events == b.events == ()
    assert a.tau_friction is None and a.q_measured is None


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"friction": pinarm.Friction}, "friction: expected None, 'urdf' or a pinarm.Friction"),
        ({"friction": "dry"}, "friction: expected None, 'urdf'"),
        ({"joint_limits": "on"}, "joint_limits: expected True or False"),
        ({"joint_limits": True, "q0": [4.0, 0.0]}, "outside its limits"),
        ({"sensor": 0.1}, "sensor: expected None or a pinarm.Sensor"),
        ({"friction": pinarm.Friction(viscous=[0.1, 0.2, 0.3])}, "Friction viscous"),
    ],
)
def test_bad_plant_options_are_one_clear_line(paper_arm, kwargs, words) -> None:
    with pytest.raises(PinarmError, match=words) as err:
        pinarm.simulate(paper_arm, pinarm.ZeroTorque(), None, 0.01, **kwargs)
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("name", ["viscous", "coulomb", "armature", "v_s"])
def test_negative_friction_is_refused(name) -> None:
    with pytest.raises(ConfigurationError, match=f"Friction {name}: every entry must be") as err:
        pinarm.Friction(**{name: -0.1})
    assert "\n" not in str(err.value)


def test_pinocchio_aba_honours_the_armature(paper_arm) -> None:
    """The premise of ``Friction(armature=...)``: ABA with model.armature solves (M + I_a) a."""
    model = pin.Model(paper_arm.model)
    model.armature = np.array([0.2, 0.4])
    q, v, tau = RAISED, np.array([0.3, -0.1]), np.array([1.0, 0.5])
    a = pin.aba(model, model.createData(), q, v, tau)
    M = paper_arm.mass_matrix(q) + np.diag(model.armature)
    np.testing.assert_allclose(a, np.linalg.solve(M, tau - paper_arm.bias(q, v)))
