"""``pinarm check``: each check measures what it says (closed forms, planted defects), the arms
pinarm ships are reported as they are, and bad input gives one line."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from lxml import etree

import pinarm
from check_defects import KINDS, PRIMITIVE_ARM, clean_report, detected, planted
from pinarm.check import check_arm
from pinarm.check.geometry import link_solid, mesh_part
from pinarm.check.page import box_sides
from pinarm.cli import main

SRC = Path(__file__).resolve().parents[1] / "src"


def _write(tmp_path: Path, text: str, name: str = "arm.urdf") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_box_solid_is_the_closed_form_rotated() -> None:
    """A box a × b × c turned 90° about z: volume abc, inertia V/12 diag(b²+c², a²+c², a²+b²)
    with the x and y moments swapped, centred at its origin's xyz."""
    link = etree.fromstring(
        '<link name="l"><collision><origin xyz="0.1 0.2 0.3" rpy="0 0 1.5707963267948966"/>'
        '<geometry><box size="0.4 0.2 0.1"/></geometry></collision></link>'
    )
    solid = link_solid(link)
    assert solid is not None
    a, b, c = 0.4, 0.2, 0.1
    V = a * b * c
    np.testing.assert_allclose(solid.volume, V)
    np.testing.assert_allclose(solid.centroid, [0.1, 0.2, 0.3], atol=1e-12)
    expected = V / 12 * np.diag([a * a + c * c, b * b + c * c, a * a + b * b])
    np.testing.assert_allclose(solid.inertia, expected, atol=1e-12)
    np.testing.assert_allclose(solid.upper - solid.lower, [b, a, c], atol=1e-12)


def test_mesh_solid_is_its_box(tmp_path: Path) -> None:
    """A closed STL box in millimetres at scale 0.001 has the volume and inertia of the box in
    metres (trimesh's integral against the closed form)."""
    import trimesh

    path = tmp_path / "box.stl"
    trimesh.creation.box(extents=(300.0, 100.0, 50.0)).export(path)
    part = mesh_part(str(path), (0.001, 0.001, 0.001))
    assert part is not None
    V = 0.3 * 0.1 * 0.05
    np.testing.assert_allclose(part.volume, V, rtol=1e-9)
    expected = V / 12 * np.diag([0.1**2 + 0.05**2, 0.3**2 + 0.05**2, 0.3**2 + 0.1**2])
    np.testing.assert_allclose(part.inertia, expected, rtol=1e-9, atol=1e-15)


def test_aligned_ratio_sees_scale_and_turn() -> None:
    """aligned_ratio is 1 for equal tensors, k for a tensor scaled by k (either way), and the
    anisotropy of a rod turned 90° although its principal moments are unchanged."""
    from pinarm.check.moments import aligned_ratio

    rod = np.diag([1.0, 10.0, 10.0])
    turned = np.diag([10.0, 1.0, 10.0])
    assert aligned_ratio(rod, rod) == pytest.approx(1.0)
    assert aligned_ratio(3 * rod, rod) == pytest.approx(3.0)
    assert aligned_ratio(rod / 3, rod) == pytest.approx(3.0)
    assert aligned_ratio(turned, rod) == pytest.approx(10.0)


def test_equivalent_box_has_the_moments() -> None:
    """The page's equivalent box of mass m and sides s has the moments it was made from."""
    m, moments = 2.0, np.array([0.01, 0.02, 0.025])
    x, y, z = box_sides(m, moments)
    back = m / 12 * np.array([y * y + z * z, x * x + z * z, x * x + y * y])
    np.testing.assert_allclose(back, moments)


def test_paper_arm_and_primitive_arm_pass(tmp_path: Path) -> None:
    """The paper's arm (point masses) and the aluminium primitive arm have no finding at all."""
    assert check_arm(None, samples=4).verdict == "pass"
    report = check_arm(_write(tmp_path, PRIMITIVE_ARM), samples=4)
    assert report.flagged() == [], report.table()


def test_shipped_arms_fail_only_on_ur5_wrists() -> None:
    """No arm pinarm knows by name fails, except UR5, whose three wrist links carry inertias 140×
    and 260× those of their geometry at their mass (example-robot-data's file)."""
    failures = {}
    for name in pinarm.robot_names():
        report = check_arm(name, samples=4)
        failures[name] = sorted((c.check, c.element) for c in report.failures())
        for c in report.warnings():
            assert (c.message and c.element is not None) or c.check.startswith("load")
    assert failures.pop("ur5") == [
        ("inertia.geometry", "wrist_1_link"),
        ("inertia.geometry", "wrist_2_link"),
        ("inertia.geometry", "wrist_3_link"),
    ]
    assert all(not f for f in failures.values()), failures


@pytest.mark.parametrize("kind", [k for k in KINDS if k != "mesh_in_mm"])
def test_each_defect_kind_is_found_on_the_primitive_arm(kind: str, tmp_path: Path) -> None:
    """A defect planted on a link or joint of the primitive arm is flagged under that name."""
    defects = list(planted("primitive_arm", (kind,), per_kind=2))
    assert defects
    for k, defect in enumerate(defects):
        report = check_arm(_write(tmp_path, defect.urdf, f"{k}.urdf"), samples=4)
        assert detected(report, defect), (defect.element, report.table())


def test_planted_defects_on_real_arms_are_found(tmp_path: Path) -> None:
    """At least 90 % of the corpus's defects (one per kind and arm, UR5 and Panda with meshes)
    are flagged naming their link or joint, by a finding the clean file does not have."""
    found = total = 0
    for arm in ("ur5", "panda"):
        clean = clean_report(arm, samples=2)
        for k, defect in enumerate(planted(arm, per_kind=1)):
            report = check_arm(_write(tmp_path, defect.urdf, f"{arm}{k}.urdf"), samples=2)
            total += 1
            found += detected(report, defect, clean)
    assert total >= 18 and found >= 0.9 * total, (found, total)


def test_inverted_limits_name_the_joint(tmp_path: Path) -> None:
    """Swapped limits warn under joint.limits naming the joint, as JSON's ``element`` (a warning:
    pybullet's files use lower > upper for "no limit", which pinarm reads the same way)."""
    text = PRIMITIVE_ARM.replace('lower="-2.5" upper="2.5"', 'lower="2.5" upper="-2.5"')
    (finding,) = [
        c
        for c in check_arm(_write(tmp_path, text), samples=2).warnings()
        if c.check == "joint.limits"
    ]
    assert finding.element == "elbow" and finding.value == pytest.approx(-5.0)
    assert "swap" in finding.message


HANGING = """<robot name="hanging">
  <link name="base"/>
  <joint name="hip" type="revolute"><parent link="base"/><child link="thigh"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/></joint>
  <link name="thigh"><inertial><origin xyz="0 0 -0.25"/><mass value="2"/>
    <inertia ixx="0.0425" iyy="0.0425" izz="0.0025" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="knee" type="revolute"><parent link="thigh"/><child link="shank"/>
    <origin xyz="0 0 -0.5"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="100" velocity="1"/></joint>
  <link name="shank"><inertial><origin xyz="0 0 -0.2"/><mass value="1"/>
    <inertia ixx="0.0135" iyy="0.0135" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>"""
"""A two-link leg hanging straight down at q = 0, where g(q) = 0 exactly."""


def test_gravity_identity_holds_where_gravity_vanishes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """At q = 0 the hanging leg's g is 0; with rounding of 1e-15 N·m there (as Pinocchio leaves
    on Minitaur's legs) the gravity identity still passes: its error is relative to the gravity
    torque over all states, not to that state's own |g| (which made it 10⁷× its tolerance)."""
    arm = pinarm.load_arm(_write(tmp_path, HANGING))
    exact = arm.gravity
    assert np.abs(exact(arm.neutral())).max() == 0.0
    monkeypatch.setattr(arm, "gravity", lambda q: exact(q) + 1e-15)
    report = check_arm(arm, samples=4)
    (c,) = [c for c in report.checks if c.check == "dynamics.gravity"]
    assert c.status == "pass", c.message


def test_dynamics_identities_can_fail(monkeypatch: pytest.MonkeyPatch) -> None:
    """With g(q) scaled by 1.1 the gravity identity (g = ∂V/∂q) and the CRBA-RNEA identity fail;
    with a wrong Coriolis matrix the skew-symmetry fails."""
    arm = pinarm.load_arm()
    original = arm.gravity
    monkeypatch.setattr(arm, "gravity", lambda q: 1.1 * original(q))
    failed = {c.check for c in check_arm(arm, samples=3).failures()}
    assert {"dynamics.gravity", "dynamics.crba_rnea"} <= failed
    monkeypatch.setattr(arm, "gravity", original)
    coriolis = arm.coriolis_matrix
    monkeypatch.setattr(arm, "coriolis_matrix", lambda q, v: coriolis(q, v) + np.eye(2))
    assert "dynamics.skew" in {c.check for c in check_arm(arm, samples=3).failures()}


def test_json_and_exit_status(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--json prints the documented schema; the status is 0 without failures, 1 with them, 2
    when the arm cannot be loaded (one line on stderr)."""
    assert main(["check", "two_link", "--json", "--samples", "2"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(doc) == {"arm", "file", "verdict", "checks"} and doc["verdict"] == "pass"
    for c in doc["checks"]:
        assert set(c) == {"check", "element", "status", "value", "threshold", "message"}
        assert c["status"] in ("pass", "warn", "fail") and isinstance(c["message"], str)
        assert c["value"] is None or math.isfinite(c["value"])
    bad = PRIMITIVE_ARM.replace('<mass value="2.916"/>', '<mass value="2916"/>')
    assert main(["check", str(_write(tmp_path, bad)), "--samples", "2"]) == 1
    out = capsys.readouterr().out
    assert "FAIL  inertia.density" in out and "forearm" in out
    assert main(["check", str(tmp_path / "missing.urdf")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("pinarm check: error:")


@pytest.mark.parametrize(
    ("flags", "words"),
    [
        (["--samples", "0"], "--samples: expected a whole number"),
        (["--payload", "-1"], "--payload: expected a mass >= 0"),
        (["--payload", "nan"], "--payload: expected a mass >= 0"),
        (["--against", "drake"], "--against: invalid choice"),
        (["--seed", "-3"], "--seed: expected a whole number >= 0"),
    ],
)
def test_bad_options_are_one_line(
    flags: list[str], words: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """A bad option value exits 2 with one line naming the flag."""
    with pytest.raises(SystemExit) as exit_:
        main(["check", "two_link", *flags])
    assert exit_.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0]


def test_strict_refusal_is_a_finding(tmp_path: Path) -> None:
    """A triangle-inequality violation, which the strict loader refuses, is checked anyway: the
    refusal is the failed check load.strict naming the link, and the rest still runs."""
    text = PRIMITIVE_ARM.replace(
        'ixx="0.0017496" iyy="0.022745" izz="0.022745"',
        'ixx="0.0017496" iyy="0.002" izz="0.022745"',
    )
    report = check_arm(_write(tmp_path, text), samples=2)
    failed = {(c.check, c.element) for c in report.failures()}
    assert ("load.strict", "forearm") in failed and ("inertia.triangle", "forearm") in failed
    assert any(c.check.startswith("dynamics.") for c in report.checks)


def test_hostile_files_give_a_named_error_or_a_report(tmp_path: Path) -> None:
    """Every broken file of the error corpus and 40 fuzzed mutants of the paper's arm end in a
    report or a PinarmError, never another exception."""
    from bad_urdfs import BAD_URDFS
    from fuzz_urdf import mutate

    rng = np.random.default_rng(19)
    original = pinarm.arm.default_urdf().read_text()
    texts = [b.text for b in BAD_URDFS] + [mutate(original, rng) for _ in range(40)]
    for k, text in enumerate(texts):
        path = _write(tmp_path, text, f"h{k}.urdf")
        try:
            report = check_arm(path, samples=2)
        except pinarm.PinarmError:
            continue
        assert report.verdict in ("pass", "warn", "fail")


def test_page_is_self_contained_and_marks_the_failing_links(tmp_path: Path) -> None:
    """--html writes a page that plays offline and names the failing links in its legend."""
    from viz_support import assert_self_contained

    out = tmp_path / "ur5.html"
    assert main(["check", "ur5", "--html", str(out), "--samples", "2"]) == 1
    page = out.read_text()
    assert_self_contained(page)
    assert "FAIL wrist_1_link" in page and "pinarm check: ur5" in page


mujoco = pytest.importorskip("mujoco")


def test_mujoco_agrees_on_the_primitive_arm(tmp_path: Path) -> None:
    """MuJoCo's compiler of the same file gives the same M and g (to 1e-6) through the mimic
    map, and the dropped mimic joint is a warning naming the follower."""
    report = check_arm(_write(tmp_path, PRIMITIVE_ARM), samples=4, against="mujoco")
    by_name = {c.check: c for c in report.checks}
    assert by_name["mujoco.M"].status == "pass" and by_name["mujoco.g"].status == "pass"
    assert by_name["mujoco.mimic"].status == "warn"
    assert by_name["mujoco.mimic"].element == "finger_right"


def test_mujoco_agrees_on_ur5_rnea() -> None:
    """On UR5 (no mimic) the two engines' M, g and RNEA's τ agree to 1e-6."""
    report = check_arm("ur5", samples=4, against="mujoco")
    for term in ("mujoco.M", "mujoco.g", "mujoco.tau"):
        (c,) = [c for c in report.checks if c.check == term]
        assert c.status == "pass", c.message


def test_mujoco_agrees_with_joints_locked_off_neutral() -> None:
    """UR5 with two joints welded away from zero: MuJoCo's model of the file with those joints
    made fixed at their angles has the reduced arm's M, g and τ (to 1e-6)."""
    arm = pinarm.load_arm("ur5", locked={"elbow_joint": 0.7, "wrist_2_joint": -1.2})
    report = check_arm(arm, samples=4, against="mujoco")
    found = {c.check: c.status for c in report.checks if c.check.startswith("mujoco")}
    assert found == {"mujoco.M": "pass", "mujoco.g": "pass", "mujoco.tau": "pass"}


def test_mujoco_difference_fails() -> None:
    """An arm whose model is not its file's (a 2 kg payload added in Python) differs from MuJoCo's
    model of the file: M, g and τ fail, no import rule explaining it."""
    arm = pinarm.load_arm("ur5").with_payload(2.0)
    report = check_arm(arm, samples=4, against="mujoco")
    failed = {c.check for c in report.failures()}
    assert {"mujoco.M", "mujoco.g", "mujoco.tau"} <= failed


def test_mujoco_agrees_on_a_rotated_fixed_child(tmp_path: Path) -> None:
    """A tool on a fixed joint with a rotated origin and a rotated inertial: MuJoCo's merge of the
    fixed link (fusestatic) gives Pinocchio's M, g and τ (the importer bug the issue names is not
    in MuJoCo 3)."""
    tool = PRIMITIVE_ARM.replace(
        "</robot>",
        '<joint name="tool_fix" type="fixed"><parent link="forearm"/><child link="tool"/>'
        '<origin xyz="0.3 0 0" rpy="0.3 1.1 0.5"/></joint><link name="tool"><inertial>'
        '<origin xyz="0.05 0.02 0" rpy="0.4 0.2 0.9"/><mass value="2"/>'
        '<inertia ixx="0.011" iyy="0.01" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>'
        "</link></robot>",
    )
    report = check_arm(_write(tmp_path, tool), samples=4, against="mujoco")
    found = {c.check: c.status for c in report.checks if c.check in ("mujoco.M", "mujoco.g")}
    assert found == {"mujoco.M": "pass", "mujoco.g": "pass"}


def test_mujoco_missing_is_one_line(monkeypatch: pytest.MonkeyPatch) -> None:
    """Without MuJoCo the comparison is skipped with the install command; the rest runs."""
    monkeypatch.setitem(sys.modules, "mujoco", None)
    report = check_arm(None, samples=2, against="mujoco")
    assert report.verdict == "pass" and len(report.checks) > 10
    assert any("pip install 'pinarm[mujoco]'" in s for s in report.skipped)


def test_plugin_runs_the_suite_per_arm(tmp_path: Path) -> None:
    """``pytest --pyargs pinarm.testing.suite --pinarm-arm ARM`` runs every suite test once per
    arm named; with none named they are skipped saying how to name one."""
    env = {"PYTHONPATH": str(SRC), "PATH": "/usr/bin:/bin", "PYTEST_DISABLE_PLUGIN_AUTOLOAD": "1"}
    base = [sys.executable, "-m", "pytest", "-p", "pinarm.testing.plugin", "-p", "no:cacheprovider"]
    args = ["--pyargs", "pinarm.testing.suite", "-q", "--rootdir", str(tmp_path)]
    run = subprocess.run(
        [*base, *args, "--pinarm-arm", "two_link", "--pinarm-arm", "xarm7"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert run.returncode == 0, run.stdout + run.stderr
    assert "6 passed" in run.stdout
    run = subprocess.run(
        [*base, *args, "-rs"], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300
    )
    assert "3 skipped" in run.stdout and "--pinarm-arm PATH_OR_NAME" in run.stdout


def test_plugin_entry_point_is_declared() -> None:
    """pyproject.toml registers the plugin for pytest (``pytest11``) by a module that exists; where
    pinarm is installed, pytest finds it there."""
    import importlib

    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib

    project = tomllib.loads((SRC.parent / "pyproject.toml").read_text())["project"]
    target = project["entry-points"]["pytest11"]["pinarm"]
    assert target == "pinarm.testing.plugin"
    assert hasattr(importlib.import_module(target), "pinarm_arm")


def test_pin_model_is_untouched_by_checks() -> None:
    """Checking an arm leaves its model as it was (the checks work on copies and scratch data)."""
    arm = pinarm.load_arm("ur5")
    before = [np.array(i.toDynamicParameters()) for i in arm.model.inertias]
    check_arm(arm, samples=2, payload=1.0)
    after = [np.array(i.toDynamicParameters()) for i in arm.model.inertias]
    np.testing.assert_array_equal(np.array(before), np.array(after))
    assert isinstance(arm.model, pin.Model)
