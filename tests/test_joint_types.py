"""An arm of revolute, continuous, prismatic, fixed and mimic joints runs end to end, in its units:
simulate → step_info → viz.record → ``pinarm simulate`` → ``pinarm animate``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import pinarm
from mixed_arm import write_mixed_arm
from pinarm.cli import main
from pinarm.metrics import step_info

TARGET = [0.4, 2.0, 0.15]
"""Shoulder 0.4 rad, elbow 2 rad, slide 0.15 m (inside its 0 … 0.2 m)."""


@pytest.fixture(scope="module")
def arm(tmp_path_factory: pytest.TempPathFactory) -> pinarm.Arm:
    return pinarm.load_arm(write_mixed_arm(tmp_path_factory.mktemp("mixed")))


def test_the_arm_has_its_joint_types_and_units(arm: pinarm.Arm) -> None:
    """nq = 4, nv = 3; units rad/rad/m, N·m/N·m/N; the fixed joint is no degree of freedom."""
    assert (arm.nq, arm.nv) == (4, 3)
    assert arm.joint_names == ("shoulder", "elbow", "slide")
    assert arm.position_units == ("rad", "rad", "m")
    assert arm.velocity_units == ("rad/s", "rad/s", "m/s")
    assert arm.effort_units == ("N·m", "N·m", "N")


def test_methods_take_joint_positions_or_configurations(arm: pinarm.Arm) -> None:
    """M, g, RNEA and forward kinematics agree whether q is given as nv positions or as the nq
    configuration; any other length is a ShapeError naming both."""
    q = np.array([0.3, 2.5, 0.1])
    c = arm.configuration(q)
    assert c.shape == (4,)
    np.testing.assert_array_equal(arm.mass_matrix(q), arm.mass_matrix(c))
    np.testing.assert_array_equal(arm.gravity(q), arm.gravity(c))
    np.testing.assert_array_equal(arm.end_effector_position(q), arm.end_effector_position(c))
    v, a = np.array([0.1, -0.2, 0.3]), np.array([1.0, 0.5, -1.0])
    np.testing.assert_array_equal(arm.inverse_dynamics(q, v, a), arm.inverse_dynamics(c, v, a))
    np.testing.assert_allclose(arm.angles(c), q, atol=1e-15)
    with pytest.raises(pinarm.ShapeError, match=r"configuration \(nq=4,\) or joint positions"):
        arm.gravity([0.0, 0.0])


def test_simulate_gives_joint_positions_and_step_info_works(arm: pinarm.Arm) -> None:
    """result.q is (N, nv) joint positions reaching the target; result.configuration is (N, nq);
    step_info takes result.q as it is."""
    ctc = pinarm.ComputedTorquePD(arm, kp=100.0, kd=20.0)
    result = pinarm.simulate(arm, ctc, pinarm.Step(TARGET), 2.0)
    assert result.success
    assert result.q.shape == (result.n_samples, 3)
    assert result.configuration.shape == (result.n_samples, 4)
    np.testing.assert_allclose(result.q[-1], TARGET, atol=1e-3)
    assert result.position_units == ("rad", "rad", "m") and result.effort_units[2] == "N"
    info = step_info(result.t, result.q, 0.0, TARGET)
    assert len(info) == 3 and all(np.isfinite(i.settling_time) for i in info)
    recording = pinarm.viz.record(arm, result, fps=30)
    assert recording.frames > 1


def test_pinarm_simulate_and_animate_run_with_the_right_units(
    arm: pinarm.Arm, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``pinarm simulate`` writes metrics.json with each joint's units and prints them in its
    table; the default step target keeps the slide inside 0 … 0.2 m; ``pinarm animate`` writes
    its page."""
    urdf = str(arm.urdf_path)
    out = tmp_path / "run"
    assert main(["simulate", "--arm", urdf, "--controller", "ctc", "--duration", "1.5",
                 "--out", str(out)]) == 0  # fmt: skip
    table = capsys.readouterr().out
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["units"]["joints"]["position"] == ["rad", "rad", "m"]
    assert metrics["units"]["joints"]["effort"] == ["N*m", "N*m", "N"]
    assert metrics["units"]["error"] == "rad or m"
    assert "rad, N·m" in table and "m, N" in table
    target = metrics["step_info"]
    assert target[2] is not None  # the slide moved
    lo, hi = arm.joint_limits()
    assert lo[2] <= json.loads(json.dumps(metrics["setup"]["start"]))[2] <= hi[2]
    page = tmp_path / "mixed.html"
    assert main(["animate", "--arm", urdf, "--controller", "ctc", "--reference", "step",
                 "--duration", "1", "--out", str(page)]) == 0  # fmt: skip
    assert page.stat().st_size > 0


def test_a_start_outside_the_limits_is_refused_naming_the_joint(
    arm: pinarm.Arm, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """--start with the slide at 0.5 m (limit 0.2 m) is refused, naming the joint and the unit."""
    argv = ["simulate", "--arm", str(arm.urdf_path), "--start", "0,0,0.5", "--out", str(tmp_path)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "--start: joint 'slide' at 0.5 m is outside its limits [0, 0.2] m" in err


def test_the_default_start_is_inside_kinovas_limits() -> None:
    """Kinova's neutral pose is outside the limits of joints 2, 3 and 5: the CLI's default start
    moves those joints inside, and its step target stays inside too."""
    from pinarm.cli._shared import build_task

    kinova = pinarm.load_arm("kinova")
    task = build_task(kinova, "step")
    lo, hi = kinova.joint_limits()
    for pose in (task.start, task.reference.target):
        assert np.all((lo <= pose) & (pose <= hi)), pose


def test_pinarm_info_states_units_and_the_fixed_base(
    arm: pinarm.Arm, capsys: pytest.CaptureFixture[str]
) -> None:
    """``pinarm info`` shows the slide in m and N, q0 as 3 joint positions and the fixed base."""
    assert main(["info", str(arm.urdf_path)]) == 0
    out = capsys.readouterr().out
    assert "m, N, m/s" in out and "rad, N·m, rad/s" in out
    assert "fixed base: the root link 'base' is bolted to the world" in out
    assert "q0 = [0. 0. 0.] [rad or m]" in out


def test_joint_dynamics_are_read_from_the_urdf(arm: pinarm.Arm, tmp_path: Path) -> None:
    """Arm.damping, Arm.friction and Arm.armature (nv,) hold <dynamics damping friction
    armature>, 0 where absent; copies and locked arms keep them; ``pinarm info`` shows them."""
    np.testing.assert_array_equal(arm.damping, [0.1, 0.0, 2.0])
    np.testing.assert_array_equal(arm.friction, [0.05, 0.0, 0.0])
    np.testing.assert_array_equal(arm.armature, [0.0, 0.0, 0.0])
    text = Path(arm.urdf_path).read_text().replace('damping="2.0"', 'damping="2.0" armature="0.3"')
    path = tmp_path / "armature.urdf"
    path.write_text(text)
    geared = pinarm.load_arm(path)
    np.testing.assert_array_equal(geared.armature, [0.0, 0.0, 0.3])
    np.testing.assert_array_equal(geared.with_payload(0.5).armature, [0.0, 0.0, 0.3])
    locked = pinarm.load_arm(path, locked=["elbow"])
    np.testing.assert_array_equal(locked.damping, [0.1, 2.0])
    np.testing.assert_array_equal(locked.armature, [0.0, 0.3])
    np.testing.assert_array_equal(geared.mass_matrix([0, 0, 0]), arm.mass_matrix([0, 0, 0]))
    summary = pinarm.arm.arm_summary(geared)
    assert [j["damping"] for j in summary["joints"]] == [0.1, 0.0, 2.0]
    assert "armature" in pinarm.arm.format_summary(summary)


def test_joint_error_takes_joint_positions_too(arm: pinarm.Arm) -> None:
    """e = q ⊖ q_d is the same for q given as joint positions (nv,) or rows (N, nv)."""
    q, q_d = np.array([0.3, 3.0, 0.1]), np.array([0.1, -3.0, 0.05])
    e = arm.joint_error(arm.configuration(q), q_d)
    np.testing.assert_allclose(arm.joint_error(q, q_d), e, atol=1e-15)
    np.testing.assert_allclose(e, [0.2, 6.0 - 2 * np.pi, 0.05], atol=1e-12)  # wrapped elbow
    np.testing.assert_allclose(arm.joint_error(np.stack([q, q]), np.stack([q_d, q_d])), [e, e])


def test_the_mimic_joint_follows_its_leader(arm: pinarm.Arm) -> None:
    """twin_slide has no coordinate; its link moves by half of slide's displacement along z."""
    assert arm.mimic_joints == {"twin_slide": ("slide", 0.5, 0.0)}
    a = arm.frame_position([0.0, 0.0, 0.0], "twin")
    b = arm.frame_position([0.0, 0.0, 0.2], "twin")
    np.testing.assert_allclose(b - a, [0.0, 0.0, 0.1], atol=1e-12)


def test_the_panel_and_the_verdict_take_their_units_from_the_joints(arm: pinarm.Arm) -> None:
    """The recording's plot panel gives the revolute joints' e in rad and τ in N·m and the slide's
    in m and N, each unit its own plot (one axis cannot carry two); the verdict's band and error
    are printed in each joint's unit, and a run that does not settle names its worst joint."""
    ctc = pinarm.ComputedTorquePD(arm, kp=100.0, kd=20.0)
    result = pinarm.simulate(arm, ctc, pinarm.Step(TARGET), 2.0)
    panel = pinarm.viz.record(arm, result, fps=30).panel
    assert panel is not None
    plots = [(p["title"], p["unit"], len(p["lines"])) for p in panel["plots"]]
    assert plots == [
        ("joint error e", "rad", 2), ("joint error e", "m", 1),
        ("torque \u03c4", "N\u00b7m", 2), ("torque \u03c4", "N", 1),
    ]  # fmt: skip
    slide = next(p for p in panel["plots"] if p["unit"] == "m")["lines"][0]["y"]
    assert max(np.abs(slide)) == pytest.approx(np.abs(result.e[:, 2]).max(), rel=1e-3)
    v = pinarm.metrics.verdict(result)
    assert v.settled and v.units == ("rad", "rad", "m")
    assert v.headline.startswith("settled within 0.01 rad on revolute, 0.01 m on prismatic joints")
    short = pinarm.simulate(arm, ctc, pinarm.Step(TARGET), 0.05)  # stopped mid-move
    line = pinarm.metrics.verdict(short).headline
    worst = int(np.argmax(np.abs(short.e[-max(1, short.n_samples // 10) :]).max(axis=0)))
    unit, name = ("rad", "m")[worst == 2], arm.joint_names[worst]
    assert line.startswith("NOT SETTLED: max |e| = ") and f" {unit} ({name}) over the last" in line


def test_joint_colors_stay_distinct_beyond_the_palette() -> None:
    """Every joint of a 40-joint arm gets its own color and, in a comparison, its own dashes."""
    from pinarm.viz.panel import JOINT_COLORS, joint_color, joint_dash

    colors = [joint_color(j) for j in range(40)]
    assert colors[: len(JOINT_COLORS)] == list(JOINT_COLORS)
    assert len(set(colors)) == 40 and all(len(c) == 7 and c.startswith("#") for c in colors)
    assert len({joint_dash(j) for j in range(40)}) == 40
