"""The operational-space controller: on an exact model the frame's error obeys the task-space PD
law (closed form), its sampled gap shrinks with the control period, and UR5 tracks in the null
space."""

from __future__ import annotations

import numpy as np
import pytest

import pinarm

POINTS = {"home": [1.2, 0.0, 0.6], "pick": [1.0, 0.0, -0.8], "place": [-0.5, 0.0, 1.0]}


def frame_error(arm, task, r):
    """e_x(t) = p(q(t)) − x_d(t), shape (N, 3), by forward kinematics."""
    p = np.array([arm.frame_position(arm.configuration(q), task.frame) for q in r.q])
    return p - np.array([task.task_sample(t)[0] for t in r.t])


def test_the_frame_error_is_the_critically_damped_closed_form(paper_arm) -> None:
    """Started 5 cm off the held first point, e_x(t) = e_x(0) (1 + ωt) e^{−ωt} on every axis
    (K_p = ω², K_d = 2ω), up to the zero-order hold: the gap halves with the period."""
    w = 6.0
    task = pinarm.CartesianPickAndPlace(paper_arm, "ee", POINTS, 1.0, 0.5, t0=1.0)
    q0 = task.start + np.array([0.05, -0.08])
    gaps = []
    for dt in (1e-3, 5e-4):
        osc = pinarm.OperationalSpaceController(paper_arm, task, kp=w * w, kd=2 * w)
        r = pinarm.simulate(paper_arm, osc, task, task.duration + 0.5, dt=dt, q0=q0)
        assert r.success
        e = frame_error(paper_arm, task, r)
        hold = r.t < task.t0
        closed = np.outer((1 + w * r.t[hold]) * np.exp(-w * r.t[hold]), e[0])
        gaps.append((np.abs(e[hold] - closed).max(), np.abs(e[r.t > 2.0]).max()))
    (hold1, move1), (hold2, move2) = gaps
    assert hold1 < 2e-3 * np.linalg.norm(e[0]) and move1 < 5e-3
    assert hold1 / hold2 == pytest.approx(2.0, rel=0.15)
    assert move1 / move2 == pytest.approx(2.0, rel=0.15)


def test_ur5_tracks_the_task_and_its_posture(ur5) -> None:
    """On a redundant arm the frame follows the line and the null space keeps the IK's joints."""
    seed = np.array([0.0, -1.0, 1.5, -0.5, 1.57, 0.0])
    p0 = ur5.end_effector_position(seed)
    points = p0 + np.array([[0.0, 0.0, 0.0], [0.1, 0.2, -0.3], [-0.2, -0.3, 0.1]])
    task = pinarm.CartesianPickAndPlace(ur5, None, points, 1.0, 0.3, seed=seed)
    osc = pinarm.OperationalSpaceController(ur5, task, kp=100.0, kd=20.0, null_kp=25.0)
    r = pinarm.simulate(ur5, osc, task, task.duration + 0.5)
    assert r.success
    assert np.abs(frame_error(ur5, task, r)).max() < 5e-4
    assert np.abs(r.e).max() < 5e-3


def test_a_task_of_another_arm_or_kind_is_one_clear_error(paper_arm, ur5) -> None:
    task = pinarm.CartesianPickAndPlace(paper_arm, "ee", POINTS, 1.0, 0.5)
    with pytest.raises(pinarm.ConfigurationError, match="written for 2 joints"):
        pinarm.OperationalSpaceController(ur5, task, kp=1.0, kd=1.0)
    with pytest.raises(pinarm.ConfigurationError, match="CartesianPickAndPlace"):
        pinarm.OperationalSpaceController(paper_arm, pinarm.Step([0.0, 0.0]), kp=1.0, kd=1.0)
    with pytest.raises(pinarm.PinarmError, match="kp"):
        pinarm.OperationalSpaceController(paper_arm, task, kp=[1.0, 2.0], kd=1.0)
