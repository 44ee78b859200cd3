"""What the subcommands share: defaults read from the library, CLI words, and one task builder."""

from __future__ import annotations

import argparse
import inspect
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import pinarm
from pinarm.cli import build_parser, main
from pinarm.cli._shared import build_task

ONE_LINK_WITH_A_MISSING_MESH = """<?xml version="1.0"?>
<robot name="one_link">
  <link name="base"/>
  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual><geometry><mesh filename="package://nopkg/meshes/gone.stl"/></geometry></visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="5"/>
  </joint>
</robot>
"""


def _parsed(*argv: str) -> argparse.Namespace:
    return build_parser().parse_args(list(argv))


def test_gravity_defaults_come_from_the_library() -> None:
    """pinarm info and simulate take load_arm's gravity; pinarm animate (the study's task) takes
    the study's configuration's."""
    from pinarm.study.config import ArmSettings

    load_arm_g = inspect.signature(pinarm.load_arm).parameters["gravity"].default
    assert _parsed("info").gravity == load_arm_g
    assert _parsed("simulate").gravity == load_arm_g
    assert _parsed("animate").gravity == ArmSettings().gravity
    assert _parsed("animate", "--gravity", "3").gravity == 3.0


@pytest.mark.parametrize(("command", "shown"), [("simulate", "9.81"), ("animate", "9.8")])
def test_help_shows_the_real_gravity_default(
    command: str, shown: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """--help shows the number the command will use, and the gain rule's default."""
    with pytest.raises(SystemExit):
        main([command, "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert f"gravity [m/s²] (default {shown}," in text
    assert "(default design)" in text


@pytest.mark.parametrize("command", ["info", "simulate", "animate", "compare"])
def test_an_unknown_option_is_blamed_on_its_subcommand(
    command: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """``pinarm simulate --foo``: exit status 2 and 'pinarm simulate: error: unrecognized
    arguments: --foo' (not 'pinarm: error')."""
    with pytest.raises(SystemExit) as stop:
        main([command, "--foo"])
    assert stop.value.code == 2
    last = capsys.readouterr().err.strip().splitlines()[-1]
    assert last == f"pinarm {command}: error: unrecognized arguments: --foo"


def test_mesh_warnings_name_the_flag(tmp_path: Path) -> None:
    """A missing mesh: the CLI's warning says --package-dir DIR where the library (for Python
    users) says package_dirs=[...]."""
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(ONE_LINK_WITH_A_MISSING_MESH)
    with pytest.warns(pinarm.MeshNotFoundWarning, match=r"package_dirs=\[\.\.\.\]"):
        pinarm.load_arm(urdf)
    script = Path(sys.executable).parent / "pinarm"
    run = subprocess.run(
        [str(script), "info", str(urdf)], capture_output=True, text=True, timeout=120, check=False
    )
    assert run.returncode == 0, run.stderr
    (warning,) = [ln for ln in run.stderr.splitlines() if ln.startswith("pinarm: warning:")]
    assert "gone.stl" in warning and "Pass --package-dir DIR with the folder" in warning
    assert "package_dirs" not in run.stderr


def test_a_package_dir_that_is_not_a_folder_names_the_flag(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """--package-dir naming no folder is one error line about --package-dir, exit status 2."""
    missing = tmp_path / "missing"
    assert main(["info", "--package-dir", str(missing)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"pinarm info: error: --package-dir: {missing} is not a folder"


def test_the_task_builder_gives_each_task_its_largest_step() -> None:
    """The largest step per joint: a step's target − start, a sine's amplitude, and a
    pick-and-place's largest leg (pick → place is twice the swing)."""
    arm = pinarm.load_arm()
    step = build_task(arm, "step", start=[0.1, 0.2], target=[0.4, -0.3])
    np.testing.assert_allclose(step.largest_step, [0.3, 0.5])
    np.testing.assert_allclose(step.start, [0.1, 0.2])
    assert step.duration == 5.0
    sine = build_task(arm, "sine", amplitude=[0.2, 0.7])
    np.testing.assert_allclose(sine.largest_step, [0.2, 0.7])
    pick = build_task(arm, "pick-place", move_time=1.0, dwell_time=0.5)
    np.testing.assert_allclose(pick.largest_step, [1.0, 1.0])  # +0.5 → −0.5 and −0.5 → +0.5
    assert pick.duration == pytest.approx(3 * 1.5 - 0.5 + 1.0)


def test_animate_uses_the_design_rule_by_default(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """pinarm animate tunes its controllers by the design rule unless --gain-rule says otherwise."""
    import pinarm.cli.animate as animate

    rules = []
    real = animate.task_gains

    def spy(arm, kind, task, args, control_period):  # type: ignore[no-untyped-def]
        rules.append(args.gain_rule)
        return real(arm, kind, task, args, control_period)

    monkeypatch.setattr(animate, "task_gains", spy)
    out = str(tmp_path / "a.html")
    assert main(["animate", "--duration", "0.1", "--out", out]) == 0
    assert main(["animate", "--duration", "0.1", "--gain-rule", "bandwidth", "--out", out]) == 0
    assert rules == ["design", "bandwidth"]


def test_a_target_or_place_beyond_a_joint_limit_is_a_named_error() -> None:
    """--target (or --place) outside a joint's limits names the joint and its limits (23.6),
    like --start; the defaults are kept inside the limits."""
    import pinarm
    from pinarm.errors import ConfigurationError

    arm = pinarm.load_arm("ur5")
    _, hi = arm.joint_limits()
    beyond = [float(hi[0]) + 1.0, *[0.0] * (arm.nv - 1)]
    with pytest.raises(ConfigurationError, match=r"--target: joint .* is outside its limits"):
        build_task(arm, "step", target=beyond)
    with pytest.raises(ConfigurationError, match=r"--place: joint .* is outside its limits"):
        build_task(arm, "pick-place", place=beyond)
    task = build_task(arm, "pick-place")
    assert task.duration > 0
