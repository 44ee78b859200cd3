"""A corpus of planted defects for ``pinarm check``: real arms and a primitive-geometry arm, each
defect of the kinds real URDF files carry planted on one link or joint.

``planted(arm_name)`` yields :class:`Defect` s (the kind, the element it is planted on, the URDF
text); ``detected(report, defect)`` says whether the report flags that element. The arms are read
as pinarm loads them (mesh paths resolved to absolute paths), so that the files load from a
temporary folder. Used by ``tests/test_check_corpus.py`` and ``benchmarks/check_detection.py``.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from lxml import etree

import pinarm
from pinarm.check.geometry import link_solid, placement
from pinarm.check.source import urdf_text

KINDS = (
    "inertia_kg_mm2",
    "mass_grams",
    "inertia_about_link_frame",
    "inertia_rotated_90",
    "com_outside",
    "effort_too_low",
    "mesh_in_mm",
    "limits_inverted",
    "limits_zero_width",
    "axis_not_unit",
    "mimic_out_of_range",
)


@dataclass(frozen=True)
class Defect:
    """One planted defect: the arm, its kind, the link or joint it is on, the URDF text."""

    arm: str
    kind: str
    element: str
    urdf: str


PRIMITIVE_ARM = """<?xml version="1.0"?>
<robot name="primitive_arm">
  <link name="base"><visual><geometry><cylinder radius="0.08" length="0.1"/></geometry></visual>
    <collision><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.08" length="0.1"/></geometry></collision>
    <inertial><origin xyz="0 0 0.05"/><mass value="5.4"/>
      <inertia ixx="0.01314" iyy="0.01314" izz="0.01728" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="shoulder_yaw" type="revolute"><parent link="base"/><child link="turret"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="80" velocity="2"/></joint>
  <link name="turret"><collision><origin xyz="0 0 0.05"/><geometry><box size="0.12 0.12 0.1"/></geometry></collision>
    <inertial><origin xyz="0 0 0.05"/><mass value="3.888"/>
      <inertia ixx="0.0079" iyy="0.0079" izz="0.009331" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="shoulder_pitch" type="revolute"><parent link="turret"/><child link="upper_arm"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="120" velocity="2"/></joint>
  <link name="upper_arm"><collision><origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="0.4"/></geometry></collision>
    <inertial><origin xyz="0.2 0 0"/><mass value="5.429"/>
      <inertia ixx="0.004343" iyy="0.07456" izz="0.07456" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="elbow" type="revolute"><parent link="upper_arm"/><child link="forearm"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="60" velocity="3"/></joint>
  <link name="forearm"><collision><origin xyz="0.15 0 0"/><geometry><box size="0.3 0.06 0.06"/></geometry></collision>
    <inertial><origin xyz="0.15 0 0"/><mass value="2.916"/>
      <inertia ixx="0.0017496" iyy="0.022745" izz="0.022745" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="wrist" type="revolute"><parent link="forearm"/><child link="hand"/>
    <origin xyz="0.3 0 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="20" velocity="4"/></joint>
  <link name="hand"><collision><origin xyz="0.04 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
    <inertial><origin xyz="0.04 0 0"/><mass value="0.724"/>
      <inertia ixx="0.000463" iyy="0.000463" izz="0.000463" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="finger_left" type="prismatic"><parent link="hand"/><child link="finger_l"/>
    <origin xyz="0.08 0.01 0"/><axis xyz="0 1 0"/><limit lower="0" upper="0.03" effort="20" velocity="0.1"/></joint>
  <link name="finger_l"><collision><origin xyz="0.02 0 0"/><geometry><box size="0.04 0.01 0.02"/></geometry></collision>
    <inertial><origin xyz="0.02 0 0"/><mass value="0.0216"/>
      <inertia ixx="9.0e-7" iyy="3.6e-6" izz="3.06e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="finger_right" type="prismatic"><parent link="hand"/><child link="finger_r"/>
    <origin xyz="0.08 -0.01 0"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.03" effort="20" velocity="0.1"/>
    <mimic joint="finger_left" multiplier="1" offset="0"/></joint>
  <link name="finger_r"><collision><origin xyz="0.02 0 0"/><geometry><box size="0.04 0.01 0.02"/></geometry></collision>
    <inertial><origin xyz="0.02 0 0"/><mass value="0.0216"/>
      <inertia ixx="9.0e-7" iyy="3.6e-6" izz="3.06e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>
"""
"""Boxes, cylinders and spheres of aluminium (2,700 kg/m³), each link's inertia that of its
shape about its centre (a parallel gripper whose right finger mimics the left)."""

ARMS = ("two_link", "primitive_arm", "ur5", "panda")
"""The arms the corpus plants defects on: the paper's, primitives, two real arms with meshes."""


def clean_text(arm: str) -> str:
    """The arm's URDF text as pinarm read it (absolute mesh paths)."""
    if arm == "primitive_arm":
        return PRIMITIVE_ARM
    text = urdf_text(pinarm.load_arm(arm))
    assert text is not None
    return text


def planted(
    arm: str, kinds: tuple[str, ...] = KINDS, per_kind: int | None = None
) -> Iterator[Defect]:
    """Every defect of ``kinds`` on every eligible element of ``arm`` (at most ``per_kind`` of
    each, spread evenly over the elements)."""
    text = clean_text(arm)
    loaded = pinarm.load_arm(arm) if arm != "primitive_arm" else _from_text(text)
    for kind in kinds:
        root = _root(text)
        targets = list(ELIGIBLE[kind](root, loaded))
        if per_kind is not None and len(targets) > per_kind:
            step = len(targets) / per_kind
            targets = [targets[int(k * step)] for k in range(per_kind)]
        for name in targets:
            root = _root(text)
            PLANT[kind](root, name, loaded)
            yield Defect(arm, kind, name, etree.tostring(root, encoding="unicode"))


def detected(
    report: pinarm.check.CheckReport,
    defect: Defect,
    clean: pinarm.check.CheckReport | None = None,
) -> bool:
    """Whether the report flags (warn or fail) the defect's element by name, with a finding the
    clean arm's report (``clean``) does not already have at that status."""
    before = {(c.check, c.element, c.status) for c in clean.checks} if clean is not None else set()
    return any(
        c.status != "pass"
        and c.element is not None
        and defect.element in c.element.split(", ")
        and (c.check, c.element, c.status) not in before
        for c in report.checks
    )


def clean_report(arm: str, samples: int = 4) -> pinarm.check.CheckReport:
    """The check of the arm's clean text, loaded from a file as the defects are."""
    import tempfile
    from pathlib import Path

    from pinarm.check import check_arm

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"{arm}.urdf"
        path.write_text(clean_text(arm))
        return check_arm(path, samples=samples)


def _from_text(text: str) -> pinarm.Arm:
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "arm.urdf"
        path.write_text(text)
        return pinarm.load_arm(path)


def _root(text: str) -> etree._Element:
    return etree.fromstring(text.encode())


def _links(root: etree._Element) -> dict[str, etree._Element]:
    return {el.get("name"): el for el in root.findall("link")}


def _joints(root: etree._Element) -> dict[str, etree._Element]:
    return {el.get("name"): el for el in root.findall("joint")}


def _tensor(link: etree._Element) -> tuple[float, np.ndarray, np.ndarray]:
    inertial = link.find("inertial")
    mass = float(inertial.find("mass").get("value"))
    R, com = placement(inertial.find("origin"))
    el = inertial.find("inertia")
    v = {k: float(el.get(k, "0")) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
    inertia = np.array(
        [
            [v["ixx"], v["ixy"], v["ixz"]],
            [v["ixy"], v["iyy"], v["iyz"]],
            [v["ixz"], v["iyz"], v["izz"]],
        ]
    )
    return mass, com, R @ inertia @ R.T


def _write_tensor(link: etree._Element, com: np.ndarray, inertia: np.ndarray) -> None:
    inertial = link.find("inertial")
    origin = inertial.find("origin")
    if origin is None:
        origin = etree.SubElement(inertial, "origin")
    origin.set("xyz", " ".join(repr(float(x)) for x in com))
    origin.set("rpy", "0 0 0")
    el = inertial.find("inertia")
    for key, (i, j) in zip(
        ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"),
        ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)),
        strict=True,
    ):
        el.set(key, repr(float(inertia[i, j])))


def _massive(root: etree._Element, _arm: pinarm.Arm) -> Iterator[str]:
    for name, link in _links(root).items():
        inertial = link.find("inertial")
        if inertial is not None and float(inertial.find("mass").get("value")) > 0:
            yield name


def _with_inertia(root: etree._Element, arm: pinarm.Arm) -> Iterator[str]:
    for name in _massive(root, arm):
        _, _, inertia = _tensor(_links(root)[name])
        if np.linalg.eigvalsh(inertia).max() > 0:
            yield name


def _offset_com(root: etree._Element, arm: pinarm.Arm) -> Iterator[str]:
    """Links where the inertia about the link frame differs from the one about the centre of mass
    by more than the inertia itself (elsewhere the mistake changes nothing that matters)."""
    for name in _with_inertia(root, arm):
        mass, com, inertia = _tensor(_links(root)[name])
        if mass * float(com @ com) > np.linalg.eigvalsh(inertia).max():
            yield name


def _anisotropic(root: etree._Element, arm: pinarm.Arm) -> Iterator[str]:
    for name in _with_inertia(root, arm):
        m = np.linalg.eigvalsh(_tensor(_links(root)[name])[2])
        if max(m[1] - m[0], m[2] - m[1]) / m[2] > 0.5:  # a clearly elongated or flat body
            yield name


def _with_mesh(root: etree._Element, _arm: pinarm.Arm) -> Iterator[str]:
    for name, link in _links(root).items():
        if link.find(".//mesh") is not None and link.find("inertial") is not None:
            yield name


def _revolute(root: etree._Element, _arm: pinarm.Arm) -> Iterator[str]:
    for name, joint in _joints(root).items():
        if joint.get("type") in ("revolute", "prismatic") and joint.find("mimic") is None:
            yield name


def _moving(root: etree._Element, _arm: pinarm.Arm) -> Iterator[str]:
    for name, joint in _joints(root).items():
        if joint.get("type") in ("revolute", "prismatic", "continuous"):
            yield name


def _loaded_joints(root: etree._Element, arm: pinarm.Arm) -> Iterator[str]:
    """Joints that hold up a noticeable gravity torque (≥ 1 % of the largest)."""
    rng = np.random.default_rng(3)
    peak = np.abs([arm.gravity(arm.random_configuration(rng)) for _ in range(64)]).max(axis=0)
    for i, name in enumerate(arm.joint_names):
        if (
            peak[i] > 0.01 * peak.max()
            and math.isfinite(arm.effort_limit[i])
            and arm.effort_limit[i] > 0
        ):
            yield name


def _mimics(root: etree._Element, _arm: pinarm.Arm) -> Iterator[str]:
    for name, joint in _joints(root).items():
        if joint.find("mimic") is not None and joint.find("limit") is not None:
            yield name


def _scale_inertia(root: etree._Element, name: str, _arm: pinarm.Arm) -> None:
    el = _links(root)[name].find("inertial/inertia")
    for key in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
        el.set(key, repr(float(el.get(key, "0")) * 1e6))


def _grams(root: etree._Element, name: str, _arm: pinarm.Arm) -> None:
    el = _links(root)[name].find("inertial/mass")
    el.set("value", repr(float(el.get("value")) * 1000))


def _about_frame(root: etree._Element, name: str, _arm: pinarm.Arm) -> None:
    link = _links(root)[name]
    mass, com, inertia = _tensor(link)
    _write_tensor(link, com, inertia + mass * (float(com @ com) * np.eye(3) - np.outer(com, com)))


def _rotated(root: etree._Element, name: str, _arm: pinarm.Arm) -> None:
    link = _links(root)[name]
    _, com, inertia = _tensor(link)
    best = max(
        (pin.rpy.rpyToMatrix(*(math.pi / 2 * e)) for e in np.eye(3)),
        key=lambda R: float(np.abs(R @ inertia @ R.T - inertia).max()),
    )
    _write_tensor(link, com, best @ inertia @ best.T)


def _outside(root: etree._Element, name: str, _arm: pinarm.Arm) -> None:
    link = _links(root)[name]
    _, com, inertia = _tensor(link)
    solid = link_solid(link)
    size = solid.size if solid is not None else max(float(np.linalg.norm(com)), 0.1)
    centre = solid.centroid if solid is not None else com
    _write_tensor(link, centre + np.array([2.0 * size, 0.0, 0.0]), inertia)


def _mm(root: etree._Element, name: str, _arm: pinarm.Arm) -> None:
    for mesh in _links(root)[name].iter("mesh"):
        scale = [float(x) for x in (mesh.get("scale") or "1 1 1").split()]
        mesh.set("scale", " ".join(repr(s * 1000) for s in scale))


def _weak(root: etree._Element, name: str, arm: pinarm.Arm) -> None:
    rng = np.random.default_rng(3)
    i = arm.joint_names.index(name)
    peak = max(abs(arm.gravity(arm.random_configuration(rng))[i]) for _ in range(64))
    _joints(root)[name].find("limit").set("effort", repr(float(0.3 * peak)))


def _inverted(root: etree._Element, name: str, _arm: pinarm.Arm) -> None:
    limit = _joints(root)[name].find("limit")
    lower, upper = limit.get("lower", "0"), limit.get("upper", "0")
    limit.set("lower", upper)
    limit.set("upper", lower)


def _zero_width(root: etree._Element, name: str, _arm: pinarm.Arm) -> None:
    limit = _joints(root)[name].find("limit")
    limit.set("upper", limit.get("lower", "0"))


def _long_axis(root: etree._Element, name: str, _arm: pinarm.Arm) -> None:
    axis = _joints(root)[name].find("axis")
    if axis is None:
        axis = etree.SubElement(_joints(root)[name], "axis", xyz="1 0 0")
    axis.set("xyz", " ".join(repr(float(x) * 1.5) for x in axis.get("xyz", "1 0 0").split()))


def _mimic_range(root: etree._Element, name: str, _arm: pinarm.Arm) -> None:
    _joints(root)[name].find("mimic").set("multiplier", "2.5")


ELIGIBLE = {
    "inertia_kg_mm2": _with_inertia,
    "mass_grams": _massive,
    "inertia_about_link_frame": _offset_com,
    "inertia_rotated_90": _anisotropic,
    "com_outside": _massive,
    "effort_too_low": _loaded_joints,
    "mesh_in_mm": _with_mesh,
    "limits_inverted": _revolute,
    "limits_zero_width": _revolute,
    "axis_not_unit": _moving,
    "mimic_out_of_range": _mimics,
}
PLANT = {
    "inertia_kg_mm2": _scale_inertia,
    "mass_grams": _grams,
    "inertia_about_link_frame": _about_frame,
    "inertia_rotated_90": _rotated,
    "com_outside": _outside,
    "effort_too_low": _weak,
    "mesh_in_mm": _mm,
    "limits_inverted": _inverted,
    "limits_zero_width": _zero_width,
    "axis_not_unit": _long_axis,
    "mimic_out_of_range": _mimic_range,
}
