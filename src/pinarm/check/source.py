"""The URDF an arm was built from, read into per-link and per-joint facts for the checks.

The text is the one Pinocchio parsed (checked, with mesh paths resolved), kept by the arm's
geometry loader; an arm built otherwise (from a model) has no file facts, and the checks that need
them are skipped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from lxml import etree

from pinarm.arm import Arm
from pinarm.check.geometry import Solid, link_solid, placement

MOVABLE = ("revolute", "continuous", "prismatic")


@dataclass(frozen=True)
class LinkFacts:
    """A link as the file writes it, in the link frame.

    Attributes:
        name: the link's name.
        mass: [kg] (0 without ``<inertial>``).
        com: the centre of mass, shape (3,) [m].
        inertia: about the centre of mass, in the link frame's axes, shape (3, 3) [kg·m²].
        has_inertial: whether the link has an ``<inertial>``.
        moving: whether a movable joint is above it (its inertia enters the dynamics).
        carries: whether a movable joint is below it (it carries moving links).
        reach: the distance to its farthest child joint [m].
        on_movable: whether it is the child of a movable joint (not of a fixed one).
        visual: the solid of its visual shapes alone, when its collision shapes are all
            primitives (for the scale check: a visual mesh in millimetres beside boxes);
            ``None`` otherwise (collision meshes are checked in ``solid``, and reading the visual
            meshes too would double the time).
        solid: its geometry (:class:`~pinarm.check.geometry.Solid`), or ``None``.
    """

    name: str
    mass: float
    com: np.ndarray
    inertia: np.ndarray
    has_inertial: bool
    moving: bool
    carries: bool
    reach: float
    solid: Solid | None
    on_movable: bool = False
    visual: Solid | None = None


@dataclass(frozen=True)
class JointFacts:
    """A joint as the file writes it.

    Attributes:
        name, kind, parent, child: as in the file (``kind`` is the URDF type).
        axis: shape (3,), as written (default x).
        origin: the joint's position in its parent link, shape (3,) [m].
        limit: ``(lower, upper, effort, velocity)`` as written (NaN for an absent attribute),
            or ``None`` without ``<limit>``.
        mimic: ``(leader, multiplier, offset)`` or ``None``.
    """

    name: str
    kind: str
    parent: str
    child: str
    axis: np.ndarray
    origin: np.ndarray
    limit: tuple[float, float, float, float] | None
    mimic: tuple[str, float, float] | None


@dataclass
class Facts:
    """Every link and joint of the file, by name, in file order."""

    links: dict[str, LinkFacts] = field(default_factory=dict)
    joints: dict[str, JointFacts] = field(default_factory=dict)


def urdf_text(arm: Arm) -> str | None:
    """The URDF text the arm was built from (mesh paths resolved), or ``None``."""
    xml = getattr(arm._geometry_loader, "xml", None)  # GeometryBuilder's checked text
    return xml if isinstance(xml, str) else None


def read_facts(arm: Arm) -> Facts | None:
    """The links and joints of the arm's URDF, or ``None`` when it has none."""
    xml = urdf_text(arm)
    if xml is None:
        return None
    root = etree.fromstring(xml.encode(), etree.XMLParser(resolve_entities=False, no_network=True))
    facts = Facts()
    for joint in root.findall("joint"):
        facts.joints[joint.get("name", "")] = _joint(joint)
    below_movable: set[str] = set()
    parent_of = {j.child: j for j in facts.joints.values()}
    carries = {j.parent for j in facts.joints.values() if j.kind in MOVABLE}
    for name in parent_of:
        link, seen = name, 0
        while link in parent_of and seen <= len(parent_of):
            if parent_of[link].kind in MOVABLE:
                below_movable.add(name)
                break
            link, seen = parent_of[link].parent, seen + 1
    # a link carries moving links if a movable joint is anywhere below it
    carrying = set(carries)
    changed = True
    while changed:
        changed = False
        for j in facts.joints.values():
            if j.child in carrying and j.parent not in carrying:
                carrying.add(j.parent)
                changed = True
    reach: dict[str, float] = {}
    for j in facts.joints.values():
        reach[j.parent] = max(reach.get(j.parent, 0.0), float(np.linalg.norm(j.origin)))
    for link in root.findall("link"):
        name = link.get("name", "")
        mass, com, inertia, has = _inertial(link.find("inertial"))
        facts.links[name] = LinkFacts(
            name=name,
            mass=mass,
            com=com,
            inertia=inertia,
            has_inertial=has,
            moving=name in below_movable,
            carries=name in carrying,
            reach=reach.get(name, 0.0),
            solid=link_solid(link),
            on_movable=name in parent_of and parent_of[name].kind in MOVABLE,
            visual=link_solid(link, ("visual",)) if _primitive_collisions(link) else None,
        )
    return facts


def _primitive_collisions(link: etree._Element) -> bool:
    """Whether the link has collision shapes and none of them is a mesh."""
    shapes = link.findall("collision")
    return bool(shapes) and not any(c.find("geometry/mesh") is not None for c in shapes)


def _value(element: etree._Element | None, name: str, default: float = math.nan) -> float:
    if element is None or element.get(name) is None:
        return default
    try:
        return float(element.get(name) or "nan")
    except ValueError:
        return math.nan


def _vector(element: etree._Element | None, name: str, default: tuple[float, ...]) -> np.ndarray:
    text = element.get(name) if element is not None else None
    try:
        values = [float(x) for x in (text or "").split()]
    except ValueError:
        values = []
    return np.array(values if len(values) == 3 else default, dtype=float)


def _joint(joint: etree._Element) -> JointFacts:
    limit_el = joint.find("limit")
    limit = None
    if limit_el is not None:
        limit = tuple(_value(limit_el, k) for k in ("lower", "upper", "effort", "velocity"))
    mimic_el = joint.find("mimic")
    mimic = None
    if mimic_el is not None and mimic_el.get("joint"):
        mimic = (
            str(mimic_el.get("joint")),
            _value(mimic_el, "multiplier", 1.0),
            _value(mimic_el, "offset", 0.0),
        )
    parent, child = joint.find("parent"), joint.find("child")
    return JointFacts(
        name=joint.get("name", ""),
        kind=joint.get("type", ""),
        parent=parent.get("link", "") if parent is not None else "",
        child=child.get("link", "") if child is not None else "",
        axis=_vector(joint.find("axis"), "xyz", (1.0, 0.0, 0.0)),
        origin=_vector(joint.find("origin"), "xyz", (0.0, 0.0, 0.0)),
        limit=limit,  # type: ignore[arg-type]
        mimic=mimic,
    )


def _inertial(inertial: etree._Element | None) -> tuple[float, np.ndarray, np.ndarray, bool]:
    if inertial is None:
        return 0.0, np.zeros(3), np.zeros((3, 3)), False
    mass = _value(inertial.find("mass"), "value", 0.0)
    R, com = placement(inertial.find("origin"))
    el = inertial.find("inertia")
    ixx, ixy, ixz, iyy, iyz, izz = (
        _value(el, k, 0.0) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    )
    inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    return mass, com, R @ inertia @ R.T, True
