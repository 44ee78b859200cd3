"""The kinematic tree of a URDF: its joints, one root, no cycle, and mass beyond every joint.

:func:`check_tree` is the part of :func:`pinarm.arm.urdf.parse_urdf` that reads ``<joint>``
elements: each joint's name, type, parent and child links, origin, axis and limits, then the tree
they form (one root link, no cycle) and, for every movable joint, that something with mass moves
with it (otherwise the mass matrix is singular).
"""

from __future__ import annotations

from lxml import etree

from pinarm.arm.guard import norm
from pinarm.arm.urdf_attributes import floats, number, unique_name
from pinarm.arm.urdf_lenient import Report
from pinarm.errors import URDFError

JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
MOVABLE = ("revolute", "continuous", "prismatic")


def check_tree(
    root: etree._Element, path: str, masses: dict[str, float], report: Report | None = None
) -> tuple[list[str], list[str]]:
    """Check every joint and the tree they form; return the links that move.

    Args:
        root: the ``<robot>`` element.
        path: the file's name, for messages.
        masses: every link's mass [kg], by name.
        report: where warnings go (a joint whose lower limit exceeds its upper one).

    Returns:
        The links beyond a movable joint (the ones whose inertia enters the dynamics), and the
        joints whose limits read as "no position limit" (lower > upper, pybullet's convention).

    Raises:
        URDFError: a malformed or free-floating joint, a link that is the child of two joints,
            several roots or a cycle, no movable joint, or a joint that moves no mass.
    """
    report = report or Report(path)
    unlimited: list[str] = []
    parent_of: dict[str, str] = {}
    children: dict[str, list[tuple[str, str, str]]] = {}
    names: set[str] = set()
    for joint in root.findall("joint"):
        jname, where = unique_name(joint, names, path)
        names.add(jname)
        jtype = joint.get("type")
        if jtype not in JOINT_TYPES:
            raise URDFError(
                path,
                f"type {jtype!r} is not a URDF joint type; use one of {', '.join(JOINT_TYPES)}",
                where,
            )
        if jtype in ("floating", "planar"):
            raise URDFError(
                path,
                f"a {jtype} joint makes the robot free-floating; pinarm models fixed-base arms. "
                "Remove this joint (fix the base to the world) or load a fixed-base URDF.",
                where,
            )
        links = []
        for tag in ("parent", "child"):
            el = joint.find(tag)
            lname = el.get("link") if el is not None else None
            if not lname:
                raise URDFError(path, f'<{tag} link="..."/> is missing', where)
            if lname not in masses:
                raise URDFError(
                    path,
                    f'the {tag} link {lname!r} does not exist; declare <link name="{lname}">',
                    where,
                )
            links.append(lname)
        parent, child = links
        if child in parent_of:
            raise URDFError(
                path, f"link {child!r} is the child of two joints; a URDF must be a tree", where
            )
        parent_of[child] = parent
        children.setdefault(parent, []).append((child, jname, jtype))
        origin = joint.find("origin")
        if origin is not None:
            for attr in ("xyz", "rpy"):
                if origin.get(attr) is not None:
                    floats(origin.get(attr), 3, path, where, f"origin {attr}")
        if jtype in MOVABLE and _check_movable(joint, jtype, path, where, report):
            unlimited.append(jname)
    roots = [name for name in masses if name not in parent_of]
    if not roots:
        raise URDFError(
            path,
            "every link is the child of a joint, so the joints form a cycle; a URDF must be a "
            "tree with one root link (the base) that no joint has as its child",
        )
    if len(roots) > 1:
        raise URDFError(
            path,
            f"the links form {len(roots)} separate trees (roots: {', '.join(roots)}); "
            "a URDF arm must have exactly one root link: connect the others with joints",
        )
    subtree_mass = _subtree_masses(roots[0], children, masses, path)
    movable = [
        (jname, child)
        for kids in children.values()
        for child, jname, jtype in kids
        if jtype in MOVABLE
    ]
    if not movable:
        raise URDFError(
            path,
            "the robot has no movable joint (revolute, continuous or prismatic); "
            "an arm needs at least one",
        )
    for jname, child in movable:
        if subtree_mass[child] <= 0:
            raise URDFError(
                path,
                f"nothing with mass moves with this joint (child link {child!r} and all links "
                "beyond it are massless), so the mass matrix would be singular; give a link "
                "downstream of the joint a positive mass",
                f"joint '{jname}'",
            )
    return _descendants([child for _, child in movable], children), unlimited


def _descendants(tops: list[str], children: dict[str, list[tuple[str, str, str]]]) -> list[str]:
    """The links ``tops`` and every link below them, each visited once (linear in the links)."""
    seen: dict[str, None] = {}
    stack = list(tops)
    while stack:
        link = stack.pop()
        if link not in seen:
            seen[link] = None
            stack.extend(child for child, _, _ in children.get(link, []))
    return list(seen)


def _check_movable(
    joint: etree._Element, jtype: str, path: str, where: str, report: Report
) -> bool:
    """Check a movable joint's axis and limits; ``True`` if lower > upper reads as no limit."""
    axis_el = joint.find("axis")
    if axis_el is not None:
        axis = floats(axis_el.get("xyz"), 3, path, where, "axis xyz")
        if norm(axis) < 1e-12:
            raise URDFError(path, "the joint axis is the zero vector; give a unit axis", where)
    limit = joint.find("limit")
    if limit is None:
        if jtype == "continuous":
            return False
        raise URDFError(
            path,
            f'a {jtype} joint needs <limit lower="..." upper="..." effort="..." velocity="..."/>',
            where,
        )
    lower = number(limit, "lower", path, where, 0.0)
    upper = number(limit, "upper", path, where, 0.0)
    for attr in ("effort", "velocity"):
        if number(limit, attr, path, where, None) < 0:
            raise URDFError(path, f"limit {attr} must be >= 0", where)
    if jtype != "continuous" and lower > upper:
        report.note(
            f"limit lower={lower:g} exceeds upper={upper:g}: read as no position limit "
            "(pybullet's way of writing it); swap them if the joint has limits",
            where,
        )
        return True
    return False


def _subtree_masses(
    root: str, children: dict[str, list[tuple[str, str, str]]], masses: dict[str, float], path: str
) -> dict[str, float]:
    total: dict[str, float] = {}
    order: list[str] = []
    stack = [root]
    seen: set[str] = set()
    while stack:
        link = stack.pop()
        if link in seen:
            raise URDFError(
                path, "the joints form a cycle; a URDF must be a tree", f"link '{link}'"
            )
        seen.add(link)
        order.append(link)
        stack.extend(child for child, _, _ in children.get(link, []))
    unreached = [link for link in masses if link not in seen]
    if unreached:
        raise URDFError(
            path,
            f"links {', '.join(unreached)} cannot be reached from the root link {root!r}: their "
            "joints form a cycle; a URDF must be a tree",
            f"link '{unreached[0]}'",
        )
    for link in reversed(order):
        total[link] = masses[link] + sum(total[c] for c, _, _ in children.get(link, []))
    return total
