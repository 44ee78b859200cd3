"""``Identification.to_urdf``: the arm's own URDF file with the identified inertials and dynamics.

The file is read again with the project's safe XML settings (:func:`pinarm.arm.urdf.safe_parser`)
and changed in three ways only:

- each moving body's identified inertia goes to the ``<inertial>`` of the link its joint moves
  (origin at the centre of mass, ``rpy="0 0 0"``, inertia about the centre of mass); links fixed to
  that link (Pinocchio merges them into one body) lose their ``<inertial>``, whose mass is part of
  the identified body;
- each moving joint's ``<dynamics damping friction>`` (and ``armature`` when the arm has one) is
  the identified viscous and Coulomb friction;
- relative mesh file names become absolute, so that the file still finds its meshes wherever it
  is written (``package://`` names are left as they are).

Numbers are written with Python's shortest round-trip ``repr``, so the file reloads to the same
model up to the rounding of Pinocchio's change of reference point (about 1e-16 relative). It is
written to a temporary file first and renamed: a failure leaves nothing half-written.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pinocchio as pin
from lxml import etree

from pinarm.arm import Arm
from pinarm.arm.urdf import safe_parser
from pinarm.arm.urdf_tree import MOVABLE
from pinarm.arm.xacro_expand import is_xacro
from pinarm.errors import ConfigurationError


def _num(x: float) -> str:
    return repr(float(x))


def write_urdf(original: Arm, identified: Arm, path: Path) -> Path:
    """Write ``original``'s URDF file with ``identified``'s inertias and friction to ``path``."""
    source = original.urdf_path
    if source is None:
        raise ConfigurationError(
            "to_urdf: the arm was not loaded from a URDF file, so there is no file to rewrite; "
            "load it with pinarm.load_arm(PATH)"
        )
    if is_xacro(source):
        raise ConfigurationError(
            f"to_urdf: {source} is a xacro file; expand it to a URDF (xacro FILE > arm.urdf), "
            f"load that, and identify again"
        )
    if path.is_dir():
        raise ConfigurationError(f"to_urdf: {path} is a folder; give a file name (identified.urdf)")
    try:
        data = Path(source).read_bytes()
        root = etree.fromstring(data, parser=safe_parser(keep_comments=True))
    except (OSError, etree.XMLSyntaxError) as err:
        raise ConfigurationError(f"to_urdf: cannot read the arm's URDF {source}: {err}") from None
    links = {el.get("name"): el for el in root.findall("link")}
    movable = [j.get("name") for j in root.findall("joint") if j.get("type") in MOVABLE]
    missing = [name for name in movable if name not in original.joint_names]
    if missing:
        raise ConfigurationError(
            f"to_urdf: the arm's model has no joint {missing[0]!r} of {source} (locked or "
            f"mimic joints), so its links' inertias cannot be written back; identify the arm "
            f"as its URDF has it"
        )
    model = identified.model
    for j in range(1, model.njoints):
        body = [f.name for f in model.frames if f.type == pin.FrameType.BODY and f.parentJoint == j]
        if not body or body[0] not in links:
            raise ConfigurationError(
                f"to_urdf: no link of {source} is moved by joint {model.names[j]!r}"
            )
        _set_inertial(links[body[0]], model.inertias[j])
        for name in body[1:]:
            if name in links:
                for el in links[name].findall("inertial"):
                    links[name].remove(el)
    joints = {el.get("name"): el for el in root.findall("joint")}
    for i, name in enumerate(identified.joint_names):
        _set_dynamics(joints[name], identified, i)
    folder = Path(source).resolve().parent
    for mesh in root.iter("mesh"):
        name = mesh.get("filename") or ""
        if name and "://" not in name and not os.path.isabs(name):
            mesh.set("filename", str(folder / name))
    text = etree.tostring(root, encoding="utf-8", xml_declaration=True)
    return _write_atomically(path, text)


def _set_inertial(link: etree._Element, inertia: pin.Inertia) -> None:
    for el in link.findall("inertial"):
        link.remove(el)
    c, ic = np.array(inertia.lever), np.array(inertia.inertia)
    el = etree.Element("inertial")
    etree.SubElement(el, "origin", xyz=" ".join(map(_num, c)), rpy="0 0 0")
    etree.SubElement(el, "mass", value=_num(inertia.mass))
    etree.SubElement(el, "inertia", ixx=_num(ic[0, 0]), ixy=_num(ic[0, 1]), ixz=_num(ic[0, 2]),
                     iyy=_num(ic[1, 1]), iyz=_num(ic[1, 2]), izz=_num(ic[2, 2]))  # fmt: skip
    el.tail = link.text
    link.insert(0, el)


def _set_dynamics(joint: etree._Element, arm: Arm, i: int) -> None:
    damping, friction, armature = arm.damping[i], arm.friction[i], arm.armature[i]
    dynamics = joint.find("dynamics")
    if dynamics is None:
        if damping == 0 and friction == 0 and armature == 0:
            return
        dynamics = etree.SubElement(joint, "dynamics")
    dynamics.set("damping", _num(damping))
    dynamics.set("friction", _num(friction))
    if armature != 0 or dynamics.get("armature") is not None:
        dynamics.set("armature", _num(armature))


def _write_atomically(path: Path, text: bytes) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.part")
    try:
        tmp.write_bytes(text)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path
