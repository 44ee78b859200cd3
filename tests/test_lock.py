"""Locking joints gives Pinocchio's reduced model: the locked joints' links ride rigidly."""

from __future__ import annotations

import json
import pickle

import numpy as np
import pinocchio as pin
import pytest

import pinarm
from pinarm.cli import main


def test_panda_with_locked_fingers_is_the_reduced_model(panda: pinarm.Arm) -> None:
    """locked={finger: 0.02, ...} has nv = 7 and M, g equal to buildReducedModel's."""
    locked = {"panda_finger_joint1": 0.02, "panda_finger_joint2": 0.02}
    arm = pinarm.load_arm("panda", locked=locked)
    assert (arm.nq, arm.nv) == (7, 7)
    assert "panda_finger_joint1" not in arm.joint_names
    full = panda.model
    q_ref = pin.neutral(full)
    q_ref[7:] = 0.02
    ids = [full.getJointId(n) for n in locked]
    reduced = pin.buildReducedModel(full, ids, q_ref)
    data = reduced.createData()
    q = np.linspace(-0.5, 0.5, 7)
    np.testing.assert_allclose(arm.mass_matrix(q), pin.crba(reduced, data, q), rtol=0, atol=1e-14)
    np.testing.assert_allclose(
        arm.gravity(q), pin.computeGeneralizedGravity(reduced, data, q), rtol=0, atol=1e-14
    )
    assert arm.total_mass == pytest.approx(panda.total_mass)


def test_the_registry_has_panda_arm_with_seven_joints() -> None:
    """``panda_arm`` is Panda with both fingers locked: 7 joints, hand at the end, meshes kept."""
    arm = pinarm.load_arm("panda_arm")
    assert arm.nv == 7 and arm.ee_frame == "panda_hand"
    assert "panda_arm" in pinarm.robot_names()
    assert len(arm.visual_model.geometryObjects) > 0


def test_locking_by_name_uses_the_neutral_position(paper_arm: pinarm.Arm) -> None:
    """locked=["joint2"]: a one-joint arm whose M is the paper arm's M11 at q2 = 0."""
    arm = pinarm.load_arm(gravity=9.8, locked=["joint2"])
    assert arm.joint_names == ("joint1",)
    np.testing.assert_allclose(arm.mass_matrix([0.3]), paper_arm.mass_matrix([0.3, 0.0])[:1, :1])


@pytest.mark.parametrize(
    ("locked", "match"),
    [
        ({"nope": None}, "'nope' is not a moving joint of the arm; its joints are: joint1, joint2"),
        ({"joint1": 7.0}, "outside its limits"),
        (["joint1", "joint2"], "every joint is locked"),
        ({"joint1": "x"}, "expected a position"),
    ],
)
def test_bad_locks_are_configuration_errors(locked: object, match: str) -> None:
    """An unknown joint, a position outside the limits, locking all, a non-number: one clear line."""
    with pytest.raises(pinarm.ConfigurationError, match=match):
        pinarm.load_arm(locked=locked)  # type: ignore[arg-type]


def test_cli_lock_flag(capsys: pytest.CaptureFixture[str]) -> None:
    """``pinarm info panda --lock panda_finger_joint1=0.02 --lock panda_finger_joint2`` has nv = 7."""
    argv = ["info", "panda", "--lock", "panda_finger_joint1=0.02", "--lock", "panda_finger_joint2"]
    assert main(argv) == 0
    assert "nq = 7, nv = 7" in capsys.readouterr().out
    assert main(["info", "--lock", "elbow"]) == 2
    assert "pinarm info: error: --lock: 'elbow' is not a moving joint" in capsys.readouterr().err


def test_locking_keeps_the_mimic_pairs_it_does_not_touch(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Locking the elbow of the mixed arm keeps twin_slide following slide: nv = 2 and slide's
    M entry is tool's mass + (1/2)² twin's mass (0.3 + 0.25 · 0.2 kg)."""
    from mixed_arm import write_mixed_arm

    arm = pinarm.load_arm(write_mixed_arm(tmp_path), locked=["elbow"])
    assert arm.joint_names == ("shoulder", "slide") and arm.mimic_joints
    assert arm.mass_matrix([0.0, 0.1])[1, 1] == pytest.approx(0.3 + 0.25 * 0.2, rel=1e-12)


def test_pinarm_info_shows_the_locked_joints_where_they_are_welded(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """``panda_arm`` (fingers locked by the registry) and ``--lock panda_joint7=0.5``: the arm
    records each weld, its copies and pickles keep it, and ``pinarm info`` lists it with its unit
    (text and JSON); the <dynamics> note says the simulator applies them with --friction urdf."""
    arm = pinarm.load_arm("panda", locked={"panda_joint7": 0.5, "panda_finger_joint1": 0.01})
    assert arm.locked_joints == pytest.approx(
        {"panda_joint7": 0.5, "panda_finger_joint1": 0.01, "panda_finger_joint2": 0.01}
    )  # the mimic follower is welded with its leader
    assert pickle.loads(pickle.dumps(arm)).locked_joints == arm.locked_joints
    assert arm.with_payload(1.0).locked_joints == arm.locked_joints
    assert pinarm.load_arm("panda").locked_joints == {}
    assert main(["info", "panda_arm"]) == 0
    text = capsys.readouterr().out
    assert "panda_finger_joint1 is locked at 0 m" in text and "not applied" not in text
    assert "applies them with --friction urdf" in text
    assert main(["info", "panda", "--lock", "panda_joint7=0.5", "--json"]) == 0
    locked = json.loads(capsys.readouterr().out)["locked"]
    assert locked == [{"name": "panda_joint7", "position": 0.5, "unit": "rad"}]
