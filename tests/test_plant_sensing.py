"""The sensor: a delay of exactly d control periods, seeded noise, quantisation, filtered velocity."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import lfilter

import pinarm
from pinarm.errors import ConfigurationError

RAISED = np.array([0.6, -0.4])
TINY = 1e-200
"""A torque limit that makes the plant's motion independent of the controller's torque."""


class Recorder:
    """A controller τ = −K q − D v that keeps what it saw (ignores the reference)."""

    def __init__(self) -> None:
        self.seen: list[tuple[np.ndarray, np.ndarray]] = []

    def __call__(self, t, q, v, ref):
        self.seen.append((np.array(q), np.array(v)))
        return -3.0 * np.asarray(q) - 0.5 * np.asarray(v)

    def reset(self) -> None:
        self.seen = []


def _run(arm, sensor, *, control_dt=2e-3, duration=0.6, controller=None):
    return pinarm.simulate(
        arm,
        controller or Recorder(),
        None,
        duration,
        dt=1e-3,
        control_dt=control_dt,
        q0=RAISED,
        torque_limit=TINY,
        sensor=sensor,
    )


@pytest.mark.parametrize("d", [1, 2, 5])
def test_the_delay_shifts_the_torque_by_exactly_d_control_periods(paper_arm, d) -> None:
    """τ_cmd with a delay of d periods (2 samples each) is τ_cmd without it, 2d samples later;
    before that, the torque of the first measurement."""
    ratio = 2
    a = _run(paper_arm, None)
    b = _run(paper_arm, pinarm.Sensor(delay=d))
    np.testing.assert_array_equal(a.q, b.q)  # the same plant motion (TINY limit)
    shift = d * ratio
    np.testing.assert_array_equal(b.tau_cmd[shift:], a.tau_cmd[:-shift])
    np.testing.assert_array_equal(b.tau_cmd[:shift], np.broadcast_to(a.tau_cmd[0], (shift, 2)))


def test_the_controller_sees_the_state_of_d_updates_ago(paper_arm) -> None:
    rec = Recorder()
    run = _run(paper_arm, pinarm.Sensor(delay=3), controller=rec, control_dt=1e-3)
    seen = np.array([q for q, _ in rec.seen])  # reset() after the probe call cleared it
    np.testing.assert_array_equal(seen[3:], run.q[:-3])
    np.testing.assert_array_equal(run.q_measured[3:], run.q[:-3])
    np.testing.assert_array_equal(run.v_measured[3:], run.v[:-3])
    assert run.delay == 3


def test_noise_is_gaussian_seeded_and_only_on_the_position(paper_arm) -> None:
    sigma = 1e-3
    sensor = pinarm.Sensor(noise=sigma, seed=7)
    a = _run(paper_arm, sensor, control_dt=1e-3, duration=4.0)
    b = _run(paper_arm, sensor, control_dt=1e-3, duration=4.0)
    c = _run(paper_arm, pinarm.Sensor(noise=sigma, seed=8), control_dt=1e-3, duration=4.0)
    np.testing.assert_array_equal(a.q_measured, b.q_measured)
    assert not np.array_equal(a.q_measured, c.q_measured)
    n = a.q_measured - a.q
    assert n.shape[0] == 4001
    assert abs(n.mean()) < 4 * sigma / math.sqrt(n.size)
    assert n.std() == pytest.approx(sigma, rel=0.03)
    np.testing.assert_array_equal(a.v_measured, a.v)


def test_quantisation_rounds_to_the_encoder_step(paper_arm) -> None:
    step = 2 * math.pi / 4096  # a 12-bit encoder
    run = _run(paper_arm, pinarm.Sensor(quantization=step), control_dt=1e-3)
    counts = run.q_measured / step
    np.testing.assert_allclose(counts, np.round(counts), atol=1e-9)
    assert np.abs(run.q_measured - run.q).max() <= step / 2 * (1 + 1e-12)


def test_filtered_velocity_is_a_low_passed_finite_difference(paper_arm) -> None:
    """v_m[k] = v_m[k−1] + α((q_m[k] − q_m[k−1]) / T − v_m[k−1]), from the true v0 = 0, as
    scipy's lfilter computes it from the recorded true positions at the control instants."""
    T, fc = 2e-3, 20.0
    run = _run(paper_arm, pinarm.Sensor(velocity="filtered", cutoff=fc), control_dt=T)
    q = run.q[::2]
    alpha = T / (T + 1 / (2 * math.pi * fc))
    expected = lfilter([alpha], [1.0, alpha - 1.0], np.diff(q, axis=0) / T, axis=0)
    np.testing.assert_allclose(run.v_measured[2::2], expected, rtol=1e-9, atol=1e-12)
    assert not run.v_measured[0].any()
    # a low-pass lags: the filtered speed trails the true one while the arm speeds up
    assert np.abs(run.v_measured[100]).max() < np.abs(run.v[100]).max()


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"delay": 1.5}, "Sensor delay: must be a whole number of control periods"),
        ({"delay": -1}, "Sensor delay: must be a whole number"),
        ({"delay": True}, "Sensor delay: must be a whole number"),
        ({"noise": -0.1}, "Sensor noise: every entry must be >= 0"),
        ({"quantization": -1e-3}, "Sensor quantization: every entry must be >= 0"),
        ({"velocity": "estimated"}, "Sensor velocity: expected one of 'true', 'filtered'"),
        ({"cutoff": 0.0}, "Sensor cutoff: every entry must be > 0"),
        ({"seed": 1.5}, "Sensor seed: expected a whole number"),
        ({"seed": -1}, "Sensor seed: expected a whole number >= 0"),
        ({"delay": 10**9}, "more than 100000"),
    ],
)
def test_bad_sensors_are_one_clear_line(kwargs, words) -> None:
    with pytest.raises(ConfigurationError, match=words) as err:
        pinarm.Sensor(**kwargs)
    assert "\n" not in str(err.value)


def test_a_whole_float_delay_is_accepted() -> None:
    assert pinarm.Sensor(delay=2.0).delay == 2


def test_noise_without_a_seed_is_refused_where_reproducibility_is_asked() -> None:
    pinarm.Sensor(noise=1e-3, seed=0).require_seed()
    pinarm.Sensor(quantization=1e-3).require_seed()  # nothing random: nothing to seed
    with pytest.raises(ConfigurationError, match="noise without a seed cannot be reproduced"):
        pinarm.Sensor(noise=1e-3).require_seed()


def test_continuous_joints_are_measured_as_joint_positions() -> None:
    """On the Kinova (a continuous joint, nq = 9, nv = 6) q_measured has the shape of q and is
    q of two updates ago plus the noise."""
    arm = pinarm.load_arm("kinova")
    assert arm.nq != arm.nv
    q0 = arm.random_configuration(np.random.default_rng(0))
    sensor = pinarm.Sensor(noise=1e-4, delay=2, seed=1)
    run = pinarm.simulate(arm, pinarm.ZeroTorque(), None, 0.3, q0=q0, sensor=sensor)
    assert run.q_measured.shape == run.q.shape == (301, 6)
    assert np.abs(run.q_measured[2:] - run.q[:-2]).max() < 6e-4
