"""CartesianPickAndPlace: task-space points through closed-loop IK on the paper arm and UR5.

Independent truths: the forward kinematics of q_d (Pinocchio's frame placement, not the IK) at the
arrival times hits the points; central differences of q_d and q̇_d match q̇_d and q̈_d; the frame
stays on the straight line between points; the joints stay within their limits.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import pinarm
from pinarm.references.ik import joint_bounds

PAPER_POINTS = {"home": [1.2, 0.0, 0.6], "pick": [1.0, 0.0, -0.8], "place": [-0.5, 0.0, 1.0]}
UR5_SEED = np.array([0.0, -1.0, 1.5, -0.5, 1.57, 0.0])


def ur5_points(ur5: pinarm.Arm) -> np.ndarray:
    p0 = ur5.end_effector_position(UR5_SEED)
    return p0 + np.array([[0.0, 0.0, 0.0], [0.1, 0.2, -0.3], [-0.2, -0.3, 0.1]])


@pytest.fixture(scope="module")
def tasks(paper_arm, ur5):
    """(arm, task) for the paper arm and UR5."""
    return [
        (paper_arm, pinarm.CartesianPickAndPlace(paper_arm, "ee", PAPER_POINTS, 1.0, 0.5)),
        (ur5, pinarm.CartesianPickAndPlace(ur5, None, ur5_points(ur5), 0.8, 0.2, seed=UR5_SEED)),
    ]


def check_task(arm: pinarm.Arm, task: pinarm.CartesianPickAndPlace) -> None:
    """The properties every task must have (module docstring)."""
    route = [*range(len(task.points)), 0]
    for k, t in enumerate(task.arrival_times):
        got = arm.frame_position(arm.configuration(task(t).q), task.frame)
        assert np.linalg.norm(got - task.points[route[k + 1]]) < 1e-6
    assert np.linalg.norm(arm.frame_position(task.start, task.frame) - task.points[0]) < 1e-6
    lo, hi = joint_bounds(arm)
    h = 1e-7
    for t in np.linspace(task.t0, task.duration, 401)[1:-1] + 1.234e-4:  # off the junctions
        r, rp, rm = task(t), task(t + h), task(t - h)
        scale_v, scale_a = 1 + np.abs(r.v).max(), 1 + np.abs(r.a).max()
        assert np.abs((rp.q - rm.q) / (2 * h) - r.v).max() < 1e-6 * scale_v
        assert np.abs((rp.v - rm.v) / (2 * h) - r.a).max() < 1e-5 * scale_a
        assert np.all(r.q >= lo - 1e-9) and np.all(r.q <= hi + 1e-9)
    for k, (a, b) in enumerate(itertools.pairwise(route)):
        start = task.arrival_times[k] - task.move_time
        pa, pb = task.points[a], task.points[b]
        d = (pb - pa) / np.linalg.norm(pb - pa)
        for t in np.linspace(start, task.arrival_times[k], 97):
            x = arm.frame_position(arm.configuration(task(t).q), task.frame) - pa
            assert np.linalg.norm(x - (x @ d) * d) < 1e-5  # on the straight line
        for t in (start, task.arrival_times[k]):
            assert np.abs(task(t).v).max() < 1e-12 and np.abs(task(t).a).max() < 1e-12


def test_the_points_are_hit_and_the_derivatives_are_consistent(tasks) -> None:
    for arm, task in tasks:
        check_task(arm, task)


def test_computed_torque_carries_the_frame_through_the_points(paper_arm, tasks) -> None:
    """Closed loop: an exact-model computed-torque PD on the paper arm tracks the reference, so the
    end effector passes within 0.1 mm of each point."""
    task = tasks[0][1]
    ctc = pinarm.ComputedTorquePD(paper_arm, kp=400.0, kd=40.0)
    r = pinarm.simulate(paper_arm, ctc, task, task.duration, dt=1e-3)
    assert r.success
    for k, t in enumerate(task.arrival_times):
        i = round(t / r.dt)
        got = paper_arm.frame_position(r.q[i], "ee")
        assert np.linalg.norm(got - task.points[[1, 2, 0][k]]) < 1e-4


@pytest.mark.parametrize("arm_name", ["paper", "ur5"])
def test_random_reachable_points_are_reached(paper_arm, ur5, arm_name) -> None:
    """Points placed by forward kinematics of random poses within the limits are reachable: the
    task is built and has every property, or the error says which straight move fails."""
    arm = paper_arm if arm_name == "paper" else ur5
    rng = np.random.default_rng(1)
    built = 0
    for _ in range(6):
        poses = [arm.random_configuration(rng) for _ in range(2)]
        points = [arm.end_effector_position(q) for q in poses]
        try:
            task = pinarm.CartesianPickAndPlace(
                arm, None, points, 1.0, 0.0, seed=arm.angles(poses[0])
            )
        except pinarm.ConfigurationError as err:
            assert "the straight move from" in str(err)
            continue
        check_task(arm, task)
        built += 1
    assert built >= 3


def test_an_unreachable_point_names_it_and_the_closest_distance(paper_arm) -> None:
    """(3, 0, 0) m is 1.2 m beyond the arm's 1.8 m reach; (1, 0.3, 0) is 0.3 m off its plane."""
    for point, distance in (([3.0, 0.0, 0.0], 1.2), ([1.0, 0.3, 0.0], 0.3)):
        with pytest.raises(pinarm.ConfigurationError) as info:
            pinarm.CartesianPickAndPlace(
                paper_arm, "ee", {"home": [1.2, 0, 0.6], "far": point}, 1, 0
            )
        text = str(info.value)
        assert "point 'far'" in text and "out of reach" in text
        assert f"{distance:.4g} m away" in text and len(text.splitlines()) == 1


@pytest.mark.parametrize(
    ("points", "words"),
    [
        (
            {"home": [1.2, 0, 0.6], "bad": [np.nan, 0, 0]},
            "point 'bad' = [nan, 0.0, 0.0] is not finite",
        ),
        ([[1.2, 0, 0.6]], "k >= 2 points"),
        ([[1.2, 0.6], [1.0, 0.5]], "3 coordinates"),
        ("abc", "points"),
    ],
)
def test_bad_points_are_one_clear_error(paper_arm, points, words) -> None:
    with pytest.raises(pinarm.ConfigurationError, match=None) as info:
        pinarm.CartesianPickAndPlace(paper_arm, "ee", points, 1.0, 0.5)
    assert words in str(info.value)


def test_a_move_the_joint_limits_block_is_named(paper_arm) -> None:
    with pytest.raises(pinarm.ConfigurationError, match="cannot be followed within the joint"):
        pinarm.CartesianPickAndPlace(paper_arm, "ee", [[1.0, 0, 0.5], [-1.0, 0, 0.5]], 1.0, 0.5)


def test_an_unknown_frame_and_bad_times(paper_arm) -> None:
    with pytest.raises(pinarm.FrameNotFound):
        pinarm.CartesianPickAndPlace(paper_arm, "nope", PAPER_POINTS, 1.0, 0.5)
    with pytest.raises(pinarm.ConfigurationError, match="move_time"):
        pinarm.CartesianPickAndPlace(paper_arm, "ee", PAPER_POINTS, 0.0, 0.5)


def test_the_task_sample_is_the_frame_of_the_joint_reference(tasks) -> None:
    """task_sample(t) is where q_d(t) puts the frame, and its derivatives are consistent."""
    h = 1e-6
    for arm, task in tasks:
        for t in np.linspace(-0.5, task.duration + 0.5, 157) + 1.234e-4:
            x, xd, xdd = task.task_sample(t)
            fk = arm.frame_position(arm.configuration(task(t).q), task.frame)
            assert np.linalg.norm(fk - x) < 1e-5
            (xp, xdp, _), (xm, xdm, _) = task.task_sample(t + h), task.task_sample(t - h)
            assert np.abs((xp - xm) / (2 * h) - xd).max() < 1e-6 * (1 + np.abs(xd).max())
            assert np.abs((xdp - xdm) / (2 * h) - xdd).max() < 1e-5 * (1 + np.abs(xdd).max())
