"""``pinarm info [SOURCE] [--json] [--gravity G]`` describes the arm; its JSON matches the closed form."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from pinarm import PhysicsWarning, analytic
from pinarm.analytic import PAPER, TwoLinkParameters
from pinarm.cli import main
from pinarm.cli._shared import speak_cli
from two_link_urdf import write_two_link_urdf

ZERO = np.zeros(2)


def info(capsys: pytest.CaptureFixture[str], *args: str) -> str:
    """Run ``pinarm info ARGS``; check it succeeds silently on stderr; return its stdout."""
    assert main(["info", *args]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    return out


def info_json(capsys: pytest.CaptureFixture[str], *args: str) -> dict[str, Any]:
    """``pinarm info ARGS --json``, parsed."""
    summary: dict[str, Any] = json.loads(info(capsys, *args, "--json"))
    return summary


def test_text_for_the_paper_arm(capsys: pytest.CaptureFixture[str]) -> None:
    """``pinarm info`` prints the paper's arm: its joints, links with masses and the total mass."""
    out = info(capsys)
    assert out.startswith("two_link")
    for word in ("joint1", "joint2", "revolute", "link1", "link2", "total mass: 1 kg", "9.81"):
        assert word in out


def test_text_for_ur5(capsys: pytest.CaptureFixture[str]) -> None:
    """``pinarm info ur5`` prints UR5's six joints."""
    out = info(capsys, "ur5")
    assert out.startswith("ur5")
    for joint in ("shoulder_pan_joint", "elbow_joint", "wrist_3_joint"):
        assert joint in out
    assert "nq = 6, nv = 6" in out


@pytest.mark.parametrize("gravity", [None, 9.8, 3.7])
def test_json_matches_closed_form(
    capsys: pytest.CaptureFixture[str], gravity: float | None
) -> None:
    """The JSON's mass_matrix and gravity_torque are the closed-form M(0) and g(0) (default 9.81)."""
    args = [] if gravity is None else ["--gravity", str(gravity)]
    summary = info_json(capsys, *args)
    p = dataclasses.replace(PAPER, g=9.81 if gravity is None else gravity)
    np.testing.assert_allclose(summary["mass_matrix"], analytic.mass_matrix(ZERO, p), rtol=1e-12)
    np.testing.assert_allclose(summary["gravity_torque"], analytic.gravity(ZERO, p), rtol=1e-12)
    assert summary["gravity"] == p.g
    assert (summary["nq"], summary["nv"]) == (2, 2)
    assert summary["total_mass"] == pytest.approx(p.m1 + p.m2)
    assert [j["name"] for j in summary["joints"]] == ["joint1", "joint2"]
    np.testing.assert_allclose(summary["end_effector"], [p.l1 + p.l2, 0, 0], atol=1e-15)


def test_json_for_a_urdf_path(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """``pinarm info PATH --json`` on a two-link file of other parameters gives their closed form."""
    p = TwoLinkParameters(m1=2.0, m2=1.5, l1=0.7, l2=0.5, lc1=0.3, lc2=0.2, I1=0.04, I2=0.01)
    path = write_two_link_urdf(tmp_path, p)
    summary = info_json(capsys, str(path), "--gravity", str(p.g))
    assert summary["urdf"] == str(path)
    np.testing.assert_allclose(summary["mass_matrix"], analytic.mass_matrix(ZERO, p), rtol=1e-12)
    np.testing.assert_allclose(summary["gravity_torque"], analytic.gravity(ZERO, p), rtol=1e-12)
    assert {link["name"]: link["mass"] for link in summary["links"]} == {
        "base": 0.0,
        "link1": 2.0,
        "link2": 1.5,
    }
    assert "two_link_test" in info(capsys, str(path))


def test_json_for_ur5_is_consistent(capsys: pytest.CaptureFixture[str]) -> None:
    """UR5's JSON lists six revolute joints with limits, and a symmetric positive definite M."""
    summary = info_json(capsys, "ur5")
    assert [j["type"] for j in summary["joints"]] == ["revolute"] * 6
    assert all(j["effort"] is not None and j["lower"] is not None for j in summary["joints"])
    M = np.array(summary["mass_matrix"])
    np.testing.assert_array_equal(M, M.T)
    assert np.linalg.eigvalsh(M).min() > 0
    assert summary["total_mass"] == pytest.approx(sum(link["mass"] for link in summary["links"]))


def test_no_strict_loads_a_non_physical_inertia_with_a_warning(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``pinarm info`` refuses a triangle-inequality violation, pointing at ``--no-strict``; with
    ``--no-strict`` it prints the arm and the PhysicsWarning on stderr."""
    from bad_urdfs import INERTIA, VALID

    path = tmp_path / "thin.urdf"
    path.write_text(
        VALID.replace(INERTIA, 'ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.01"')
    )
    assert main(["info", str(path)]) != 0
    err = capsys.readouterr().err
    assert "triangle inequality" in err and "load it with --no-strict" in err
    with pytest.warns(PhysicsWarning, match="80 % below I3") as caught:
        assert main(["info", str(path), "--no-strict"]) == 0
    assert capsys.readouterr().out.startswith("probe")
    assert "(--no-strict)" in speak_cli(str(caught[0].message))


@pytest.mark.parametrize("command", ["info", "simulate", "animate"])
def test_every_loading_command_has_no_strict(
    command: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """``--no-strict`` is an option of every command that loads an arm."""
    with pytest.raises(SystemExit):
        main([command, "--help"])
    assert "--no-strict" in capsys.readouterr().out
