"""Pinocchio's forward kinematics agrees with a second, independent URDF library: yourdfpy.

Both honour ``<mimic>`` (pinarm builds Pinocchio's model with ``mimic=True``: Panda's second finger
follows the first and has no coordinate of its own); the tests give yourdfpy a mimicking joint's
value from the joint it mimics, as pinarm's model does.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

import pinarm


@pytest.fixture(scope="module", params=["paper", "ur5", "panda"])
def arms(request: pytest.FixtureRequest) -> tuple[pinarm.Arm, yourdfpy.URDF]:
    """The arm loaded by pinarm and the same URDF file loaded by yourdfpy (no meshes)."""
    arm: pinarm.Arm = request.getfixturevalue(
        {"paper": "paper_arm"}.get(request.param, request.param)
    )
    assert arm.urdf_path is not None
    robot = yourdfpy.URDF.load(
        str(arm.urdf_path),
        build_scene_graph=True,
        load_meshes=False,
        build_collision_scene_graph=False,
        load_collision_meshes=False,
    )
    return arm, robot


def joint_values(arm: pinarm.Arm, robot: yourdfpy.URDF, q: np.ndarray) -> dict[str, float]:
    """Each moving joint's scalar position [rad or m] from Pinocchio's q (continuous: atan2; a
    mimic joint, which has no coordinate: multiplier · its leader's + offset)."""
    values = {}
    for name, joint in zip(arm.model.names[1:], arm.model.joints[1:], strict=True):
        if joint.nq == 1:
            values[name] = float(q[joint.idx_q])
        elif joint.nq == 2:  # a continuous joint stored as (cos, sin)
            values[name] = float(np.arctan2(q[joint.idx_q + 1], q[joint.idx_q]))
    for name, joint in robot.joint_map.items():
        if joint.mimic is not None and name not in values:
            values[name] = joint.mimic.multiplier * values[joint.mimic.joint] + joint.mimic.offset
    return values


def test_same_moving_joints(arms: tuple[pinarm.Arm, yourdfpy.URDF]) -> None:
    """Both libraries see the same links and the same independent joints (mimic joints follow)."""
    arm, robot = arms
    assert set(robot.actuated_joint_names) == set(arm.joint_names)
    body_frames = {f.name for f in arm.model.frames if f.type == pin.FrameType.BODY}
    assert set(robot.link_map) <= body_frames | {"universe"}


def test_every_link_pose_matches(arms: tuple[pinarm.Arm, yourdfpy.URDF]) -> None:
    """At random q, every link's pose (position and rotation) in the root frame is the same in both."""
    arm, robot = arms
    model, data = arm.model, arm.data
    root = robot.base_link
    ids = {link: model.getFrameId(link, pin.FrameType.BODY) for link in robot.link_map}
    root_id = ids[root]
    rng = np.random.default_rng(11)
    for _ in range(20):
        q = arm.random_configuration(rng)
        values = joint_values(arm, robot, q)
        robot.update_cfg({name: values[name] for name in robot.actuated_joint_names})
        pin.framesForwardKinematics(model, data, q)
        world_to_root = data.oMf[root_id].inverse()
        for link, fid in ids.items():
            expected = robot.get_transform(link, root)
            got = (world_to_root * data.oMf[fid]).homogeneous
            np.testing.assert_allclose(got[:3, :3], expected[:3, :3], atol=1e-12, err_msg=link)
            np.testing.assert_allclose(got[:3, 3], expected[:3, 3], atol=1e-12, err_msg=link)


def test_paper_arm_positive_angles_raise_the_arm(paper_arm: pinarm.Arm) -> None:
    """In yourdfpy as well, θ1 = π/2 points link 1 straight up (+z): the joint axes are −y."""
    robot = yourdfpy.URDF.load(str(paper_arm.urdf_path), load_meshes=False)
    robot.update_cfg({"joint1": np.pi / 2, "joint2": 0.0})
    np.testing.assert_allclose(robot.get_transform("ee", "base")[:3, 3], [0, 0, 1.8], atol=1e-12)
