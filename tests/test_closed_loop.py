"""Closed-loop properties of the controllers on the paper's arm, checked against closed forms."""

from __future__ import annotations

import numpy as np

import pinarm
from pinarm import PID, ComputedTorquePD, SlidingMode, Step, analytic, simulate

ARM = pinarm.load_arm(gravity=9.8)
TARGET = np.array([0.5, -0.3])


def test_smc_reaches_the_boundary_layer_at_the_predicted_time() -> None:
    """With an exact model, ṡ = −K sign(s) outside the layer: |s| reaches Φ at (|s0| − Φ)/K and stays."""
    lam, k, phi = 2.0, 10.0, 0.05
    r = simulate(ARM, SlidingMode(ARM, lam, k, phi), Step(TARGET), 1.0)
    assert r.s is not None
    s0 = lam * (0.0 - TARGET)  # starts at rest at q = 0
    np.testing.assert_allclose(r.s[0], s0)
    for j in range(2):
        inside = np.abs(r.s[:, j]) <= phi * (1 + 1e-9)
        first = int(np.argmax(inside))
        assert abs(r.t[first] - (abs(s0[j]) - phi) / k) <= 1.5e-3
        assert inside[first:].all()


def test_smc_error_decays_like_exp_minus_lambda_t_on_the_surface() -> None:
    """Once s ≈ 0, ė = −Λe: log|e| falls with slope −Λ (per joint Λ = 2 and 3)."""
    lam = np.array([2.0, 3.0])
    r = simulate(ARM, SlidingMode(ARM, lam, 10.0, 0.05), Step(TARGET), 3.0)
    late = r.t >= 1.0
    for j in range(2):
        slope = np.polyfit(r.t[late], np.log(np.abs(r.e[late, j])), 1)[0]
        np.testing.assert_allclose(slope, -lam[j], rtol=1e-3)


def test_recorded_s_is_the_sliding_variable() -> None:
    """The recorded s equals ė + Λe computed from the recorded state and reference."""
    lam = 1.5
    r = simulate(ARM, SlidingMode(ARM, lam, 3.0, 0.1, "tanh"), pinarm.Sinusoid(0.3, 0.5, n=2), 0.5)
    assert r.s is not None
    np.testing.assert_allclose(r.s, (r.v - r.v_ref) + lam * (r.q - r.q_ref), atol=1e-12)


def test_computed_torque_gives_the_critically_damped_response() -> None:
    """CTC-PD with an exact model and Kp = ω², Kd = 2ω gives e(t) = e0 (1 + ωt) e^(−ωt)."""
    w = 4.0
    r = simulate(ARM, ComputedTorquePD(ARM, w * w, 2 * w), Step(TARGET), 1.0, dt=2.5e-4)
    expected = np.outer((1 + w * r.t) * np.exp(-w * r.t), r.e[0])
    np.testing.assert_allclose(r.e, expected, atol=2e-4)


def test_pid_without_integral_keeps_the_gravity_offset() -> None:
    """A PD holds a step with the offset e = −g(q)/Kp that balances gravity (closed-form g)."""
    kp = 100.0
    r = simulate(ARM, PID(kp, 0.0, 20.0), Step(TARGET), 6.0, dt=2e-3)
    np.testing.assert_allclose(r.e[-1], -analytic.gravity(r.q[-1]) / kp, rtol=1e-6)
    assert np.abs(r.e[-1]).min() > 0.01


def test_pid_with_integral_holds_a_step_with_zero_error() -> None:
    """With Ki > 0 the integral removes the gravity offset: the step is held with zero error."""
    r = simulate(ARM, PID(100.0, 100.0, 20.0), Step(TARGET), 10.0, dt=2e-3)
    assert r.success
    np.testing.assert_allclose(r.e[-500:], 0.0, atol=1e-5)  # the PD offset is ~0.1 rad
    np.testing.assert_allclose(r.v[-1], 0.0, atol=1e-6)


def test_anti_windup_reduces_overshoot_under_saturation() -> None:
    """Under a tight torque limit, clamping the integral overshoots far less than letting it wind up."""
    arm = pinarm.load_arm(gravity=0.0)
    target = np.array([1.0, 1.0])
    overshoot = {}
    for aw in (True, False):
        pid = PID(50.0, 50.0, 10.0, anti_windup=aw)
        r = simulate(arm, pid, Step(target), 6.0, dt=2e-3, torque_limit=2.0)
        overshoot[aw] = float((r.q[:, 0] - target[0]).max())
    assert overshoot[True] < 0.5 * overshoot[False]


def test_smc_keeps_tracking_an_unknown_payload() -> None:
    """With a nominal model on a plant carrying 0.2 kg, the SMC's error stays within a few Φ/Λ."""
    lam, phi = 5.0, 0.05
    plant = ARM.with_payload(0.2)
    smc = SlidingMode(ARM, lam, 30.0, phi)
    ref = pinarm.Sinusoid([0.4, 0.3], 0.5, offset=[0.3, -0.2])
    r = simulate(plant, smc, ref, 3.0, q0=ref.start)
    assert np.abs(r.e[r.t > 1.0]).max() < 2 * phi / lam
