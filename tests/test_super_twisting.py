"""Super-twisting SMC against the theory of the super-twisting algorithm on a double integrator.

The plant is a 2 kg mass on a prismatic joint without gravity, and the controller's model is the
plant, so the computed-torque loop leaves ṡ = u + δ exactly: the super-twisting algorithm
(Levant 1993) in (s, w + δ), with δ the disturbance force divided by the mass.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

import pinarm

MASS = 2.0
LAM = 2.0

MASS_URDF = f"""<?xml version="1.0"?>
<robot name="mass">
  <link name="base"/>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="cart"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="100"/>
  </joint>
  <link name="cart">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="{MASS}"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
</robot>
"""


@pytest.fixture(scope="module")
def mass(tmp_path_factory: pytest.TempPathFactory) -> pinarm.Arm:
    """A double integrator: ``MASS`` kg on a prismatic joint, no gravity."""
    path = Path(tmp_path_factory.mktemp("mass")) / "mass.urdf"
    path.write_text(MASS_URDF)
    return pinarm.load_arm(path, gravity=0.0)


def run(arm, controller, step, dt, duration=4.0, disturbance=None):
    """The run's t, s and ṡ = ë + Λ ė (from the recorded accelerations)."""
    r = pinarm.simulate(
        arm,
        controller,
        pinarm.Step([step], initial=[0.0]),
        duration,
        dt=dt,
        disturbance=disturbance,
    )
    assert r.success and r.s is not None
    s_dot = (r.a - r.a_ref)[:, 0] + LAM * (r.v - r.v_ref)[:, 0]
    return r.t, r.s[:, 0], s_dot, r


def reaching_time(t: np.ndarray, s: np.ndarray, band: float) -> float:
    """The first time after which |s| stays within ``band``."""
    outside = np.flatnonzero(np.abs(s) > band)
    assert outside.size and outside[-1] + 1 < t.size, "never left or never entered the band"
    return float(t[outside[-1] + 1])


def moreno_osorio_bound(k1: float, k2: float, s0: float) -> float:
    """T ≤ 2 V(0)^½ λmax(P)^½ / λmin(Q) for Q = I, z(0) = 0 (Moreno & Osorio 2012)."""
    a = np.array([[-k1 / 2, 0.5], [-k2, 0.0]])
    p = scipy.linalg.solve_continuous_lyapunov(a.T, -np.eye(2))
    zeta = np.array([np.sign(s0) * np.sqrt(abs(s0)), 0.0])
    return float(2 * np.sqrt(zeta @ p @ zeta) * np.sqrt(np.linalg.eigvalsh(p).max()))


def test_s_and_s_dot_reach_zero_in_finite_time_within_the_lyapunov_bound(mass) -> None:
    """s reaches zero within Moreno & Osorio's bound, and the reaching time scales as the
    algorithm's homogeneity says: s0 × 4 → time × 2 (an exponential loop would add a constant)."""
    k1, k2, dt = 3.0, 4.0, 1e-3
    times = []
    for step in (0.5, 2.0):
        s0 = -LAM * step
        t, s, _, _ = run(mass, pinarm.SuperTwistingSMC(mass, LAM, k1, k2), step, dt)
        assert s[0] == pytest.approx(s0)
        times.append(reaching_time(t, s, 1e-3 * abs(s0)))
        assert times[-1] <= moreno_osorio_bound(k1, k2, s0)
    assert times[1] / times[0] == pytest.approx(2.0, rel=0.02)


def test_sampled_accuracy_is_second_order_in_s_and_first_order_in_s_dot(mass) -> None:
    """Sampled with period T, the sliding set is reached up to |s| = O(T²), |ṡ| = O(T)
    (Levant 1993): halving T divides the residual |s| by 4 and |ṡ| by 2."""
    tails = []
    for dt in (1e-3, 5e-4):
        t, s, s_dot, _ = run(mass, pinarm.SuperTwistingSMC(mass, LAM, 3.0, 4.0), 0.5, dt)
        tail = t > 3.0
        tails.append((np.abs(s[tail]).max(), np.abs(s_dot[tail]).max()))
    (s1, sd1), (s2, sd2) = tails
    assert s1 < 1e-5 and sd1 < 1e-2
    assert s1 / s2 == pytest.approx(4.0, rel=0.15)
    assert sd1 / sd2 == pytest.approx(2.0, rel=0.15)


def test_a_lipschitz_disturbance_is_rejected_where_the_boundary_layer_leaves_an_error(mass):
    """With |δ̇| ≤ L and Levant's sufficient condition (k2 > L, k1² ≥ 4L (k2 + L)/(k2 − L)), s
    still goes to zero; the sat-SMC with K > max|δ| stays at |s| ≈ |δ| Φ/K inside its layer."""
    amp, omega = 1.0, 2.0  # δ(t) = amp sin(ωt) [m/s²], so L = amp ω
    lip = amp * omega
    k2 = 2.0 * lip
    k1 = 1.01 * np.sqrt(4 * lip * (k2 + lip) / (k2 - lip))

    def force(t: float) -> np.ndarray:
        return np.array([MASS * amp * np.sin(omega * t)])

    t, s, _, r = run(mass, pinarm.SuperTwistingSMC(mass, LAM, k1, k2), 0.5, 1e-3, 6.0, force)
    tail = t > 4.0
    assert np.abs(s[tail]).max() < 1e-4
    assert abs(r.e[-1, 0]) < 1e-5  # on s = 0, e decays like exp(−Λ t)
    k, phi = 2.0 * amp, 0.1
    t, s, _, _ = run(mass, pinarm.SlidingMode(mass, LAM, k, phi), 0.5, 1e-3, 6.0, force)
    assert np.abs(s[tail]).max() == pytest.approx(amp * phi / k, rel=0.1)


def test_w_integrates_the_held_sign_over_the_time_between_calls(paper_arm) -> None:
    """w_k = w_{k−1} − k2 sign(s_{k−1}) (t_k − t_{k−1}); the first call after reset steps zero."""
    sta = pinarm.SuperTwistingSMC(paper_arm, lam=[5.0, 4.0], k1=2.0, k2=[10.0, 30.0])
    ref = pinarm.RefSample(np.array([0.5, -0.2]), np.zeros(2), np.zeros(2))
    sta(1.0, np.zeros(2), np.zeros(2), ref)
    assert sta.w.tolist() == [[0.0, 0.0]]  # one row: (rows, nv)
    sta(
        1.25, ref.q + np.array([0.1, -0.1]), np.zeros(2), ref
    )  # s changes sign; w uses the old sign
    assert sta.w[0] == pytest.approx([0.25 * 10.0, -0.25 * 30.0])
    sta(1.5, ref.q + np.array([0.1, -0.1]), np.zeros(2), ref)
    assert sta.w[0] == pytest.approx([0.0, 0.0])
    tau = sta(1.5, np.zeros(2), np.zeros(2), ref)  # a repeated time: no step
    a = -np.array([2.0, 2.0]) * np.sqrt(np.abs(sta.s[0])) * np.sign(sta.s[0])
    assert tau == pytest.approx(paper_arm.inverse_dynamics(np.zeros(2), np.zeros(2), a))
    sta.reset()
    assert sta.w.tolist() == [[0.0, 0.0]] and sta.s is None


def test_a_rerun_is_identical_and_results_carry_s(paper_arm) -> None:
    """simulate resets the controller, so a second run repeats the first exactly."""
    sta = pinarm.SuperTwistingSMC(paper_arm, lam=5.0, k1=6.0, k2=20.0)
    step = pinarm.Step([0.8, 0.4], initial=[-1.5708, 0.0])
    a, b = (pinarm.simulate(paper_arm, sta, step, duration=1.0) for _ in range(2))
    assert a.s is not None and np.array_equal(a.tau, b.tau) and np.array_equal(a.s, b.s)
    assert a.controller == "super-twisting SMC"


@pytest.mark.parametrize("bad", [{"k1": 0.0}, {"k2": -1.0}, {"lam": 0.0}, {"k1": [1.0, 2.0, 3.0]}])
def test_bad_gains_are_one_clear_error(paper_arm, bad) -> None:
    gains = {"lam": 5.0, "k1": 2.0, "k2": 3.0, **bad}
    with pytest.raises(pinarm.PinarmError, match=next(iter(bad))):
        pinarm.SuperTwistingSMC(paper_arm, **gains)
