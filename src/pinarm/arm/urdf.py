"""Reading a URDF safely and checking it before Pinocchio's C++ parser sees it.

:func:`parse_urdf` parses the XML with no DTD, no entity expansion and no network access, then
checks the kinematic structure, every value urdfdom would parse and the physical plausibility
of every moving link, raising :class:`~pinarm.errors.URDFError` with the file, the element and
the fix.
Mesh paths are resolved by :func:`pinarm.arm.meshes.resolve_meshes`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from lxml import etree

from pinarm.arm.urdf_attributes import check_values
from pinarm.errors import URDFError

MAX_URDF_BYTES = 64 * 1024 * 1024
JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
MOVABLE = ("revolute", "continuous", "prismatic")
INERTIA_RTOL = 1e-9
INERTIA_ATOL = 1e-18
"""[kg·m²]: rounding noise in a zero tensor (``ixz="2.4e-35"``) is not an error."""
NO_DTD = (
    "the file declares a DOCTYPE; pinarm refuses DTDs and entities in URDF files "
    "(they can read local files or expand without bound). Remove the <!DOCTYPE ...> block."
)


@dataclass(frozen=True)
class URDFDocument:
    """A parsed and checked URDF.

    Attributes:
        path: the file, or ``"<string>"``.
        root: the ``<robot>`` element.
        name: the robot's name.
        link_masses: every link's mass [kg], 0 for links without ``<inertial>``.
    """

    path: str
    root: etree._Element
    name: str
    link_masses: dict[str, float]

    def joint_axes(self) -> dict[str, tuple[str, tuple[float, float, float]]]:
        """Every movable joint's URDF type and axis (in the joint frame), by joint name."""
        out: dict[str, tuple[str, tuple[float, float, float]]] = {}
        for joint in self.root.findall("joint"):
            jtype = joint.get("type", "")
            if jtype in MOVABLE:
                axis_el = joint.find("axis")
                raw = axis_el.get("xyz") if axis_el is not None else None
                x, y, z = (float(a) for a in (raw or "1 0 0").split())
                out[joint.get("name", "")] = (jtype, (x, y, z))
        return out

    def to_string(self) -> str:
        """The (possibly rewritten) XML as text, for Pinocchio's parser."""
        return etree.tostring(self.root, encoding="unicode")


def parse_urdf(text: bytes | str, path: str | Path = "<string>") -> URDFDocument:
    """Parse and check a URDF.

    Args:
        text: the file's content.
        path: the file's name, for messages.

    Raises:
        URDFError: unsafe or malformed XML, a broken tree, or an implausible link.
    """
    path = str(path)
    data = text.encode() if isinstance(text, str) else text
    if len(data) > MAX_URDF_BYTES:
        raise URDFError(path, f"the file is larger than {MAX_URDF_BYTES // 2**20} MiB")
    if b"<!DOCTYPE" in data or b"<!ENTITY" in data:
        # refused before parsing: an entity bomb or an external entity never reaches libxml2
        raise URDFError(path, NO_DTD)
    parser = etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_comments=True,
        remove_pis=True,
    )
    try:
        tree = etree.fromstring(data, parser=parser).getroottree()
    except etree.XMLSyntaxError as err:
        if "entity" in str(err).lower():  # a DTD in an encoding the byte check cannot see
            raise URDFError(path, NO_DTD) from err
        raise URDFError(path, f"not well-formed XML: {err}; fix the XML syntax") from err
    if tree.docinfo.internalDTD is not None or tree.docinfo.doctype:
        raise URDFError(path, NO_DTD)
    root = tree.getroot()
    if any(isinstance(node, etree._Entity) for node in root.iter()):
        raise URDFError(path, "the file uses XML entities; replace them by their text")
    if root.tag != "robot":
        raise URDFError(path, f'the root element is <{root.tag}>, expected <robot name="...">')
    name = root.get("name")
    if not name:
        raise URDFError(path, 'the <robot> element has no name attribute; add name="..."')
    masses, principal = _check_links(root, path)
    for link in _check_joints(root, path, masses):
        if link in principal:
            _check_inertia(principal[link], path, f"link '{link}'")
    check_values(root, path)
    return URDFDocument(path=path, root=root, name=name, link_masses=masses)


def _floats(text: str | None, n: int, path: str, where: str, what: str) -> np.ndarray:
    try:
        values = np.array([float(x) for x in (text or "").split()], dtype=float)
    except ValueError as err:
        raise URDFError(path, f"{what} must be {n} numbers, got {text!r}", where) from err
    if values.shape != (n,) or not np.isfinite(values).all():
        raise URDFError(path, f"{what} must be {n} finite numbers, got {text!r}", where)
    return values


def _number(el: etree._Element, attr: str, path: str, where: str, default: float | None) -> float:
    raw = el.get(attr)
    if raw is None:
        if default is None:
            raise URDFError(path, f'<{el.tag}> has no {attr} attribute; add {attr}="..."', where)
        return default
    try:
        value = float(raw)
    except ValueError as err:
        raise URDFError(path, f'<{el.tag} {attr}="{raw}"> is not a number', where) from err
    if not math.isfinite(value):
        raise URDFError(path, f'<{el.tag} {attr}="{raw}"> must be finite', where)
    return value


def _check_links(root: etree._Element, path: str) -> tuple[dict[str, float], dict[str, np.ndarray]]:
    """Every link's mass [kg] and principal moments of inertia [kg·m²] (links with an inertia)."""
    masses: dict[str, float] = {}
    principal: dict[str, np.ndarray] = {}
    for link in root.findall("link"):
        lname = link.get("name")
        if not lname:
            raise URDFError(path, "a <link> has no name attribute; give every link a unique name")
        where = f"link '{lname}'"
        if lname in masses:
            raise URDFError(path, "the link name is used twice; link names must be unique", where)
        masses[lname], moments = _check_inertial(link.find("inertial"), path, where)
        if moments is not None:
            principal[lname] = moments
    if not masses:
        raise URDFError(path, "the robot has no <link>; a URDF arm needs links joined by joints")
    return masses, principal


def _check_inertial(
    inertial: etree._Element | None, path: str, where: str
) -> tuple[float, np.ndarray | None]:
    if inertial is None:
        return 0.0, None
    mass_el = inertial.find("mass")
    if mass_el is None:
        raise URDFError(path, '<inertial> has no <mass value="..."/>; add it', where)
    mass = _number(mass_el, "value", path, where, None)
    if mass < 0:
        raise URDFError(path, f"mass {mass} kg is negative; a mass must be >= 0 kg", where)
    inertia_el = inertial.find("inertia")
    if inertia_el is None:
        raise URDFError(
            path,
            '<inertial> has no <inertia ixx="..." .../>; add it (all zeros for a point mass)',
            where,
        )
    keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    ixx, ixy, ixz, iyy, iyz, izz = (_number(inertia_el, k, path, where, None) for k in keys)
    inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    return mass, np.linalg.eigvalsh(inertia)


def _check_inertia(principal: np.ndarray, path: str, where: str) -> None:
    """A moving link's inertia tensor must be positive semi-definite and satisfy the triangle
    inequality (links fixed to the world do not enter the dynamics and are not checked)."""
    tol = INERTIA_RTOL * float(np.abs(principal).max()) + INERTIA_ATOL
    if principal.min() < -tol:
        raise URDFError(
            path,
            f"the inertia tensor is not positive semi-definite (principal moments "
            f"{np.round(principal, 12).tolist()} kg·m²); check the signs of ixx, iyy, izz and the "
            "products of inertia",
            where,
        )
    a, b, c = principal
    if a + b < c - tol:
        raise URDFError(
            path,
            f"the principal moments of inertia {np.round(principal, 12).tolist()} kg·m² violate the "
            "triangle inequality (I1 + I2 >= I3), which every real body satisfies; recompute the "
            "inertia tensor",
            where,
        )


def _check_joints(root: etree._Element, path: str, masses: dict[str, float]) -> list[str]:
    """Check the tree and every joint; return the links that move (beyond a movable joint)."""
    parent_of: dict[str, str] = {}
    children: dict[str, list[tuple[str, str, str]]] = {}
    names: set[str] = set()
    for joint in root.findall("joint"):
        jname = joint.get("name")
        if not jname:
            raise URDFError(path, "a <joint> has no name attribute; give every joint a unique name")
        where = f"joint '{jname}'"
        if jname in names:
            raise URDFError(path, "the joint name is used twice; joint names must be unique", where)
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
                    _floats(origin.get(attr), 3, path, where, f"origin {attr}")
        if jtype in MOVABLE:
            _check_movable(joint, jtype, path, where)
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
    return _descendants([child for _, child in movable], children)


def _descendants(tops: list[str], children: dict[str, list[tuple[str, str, str]]]) -> list[str]:
    """The links ``tops`` and every link below them."""
    out: list[str] = []
    stack = list(tops)
    while stack:
        link = stack.pop()
        out.append(link)
        stack.extend(child for child, _, _ in children.get(link, []))
    return list(dict.fromkeys(out))


def _check_movable(joint: etree._Element, jtype: str, path: str, where: str) -> None:
    axis_el = joint.find("axis")
    if axis_el is not None:
        axis = _floats(axis_el.get("xyz"), 3, path, where, "axis xyz")
        if np.linalg.norm(axis) < 1e-12:
            raise URDFError(path, "the joint axis is the zero vector; give a unit axis", where)
    limit = joint.find("limit")
    if limit is None:
        if jtype == "continuous":
            return
        raise URDFError(
            path,
            f'a {jtype} joint needs <limit lower="..." upper="..." effort="..." velocity="..."/>',
            where,
        )
    lower = _number(limit, "lower", path, where, 0.0)
    upper = _number(limit, "upper", path, where, 0.0)
    if jtype != "continuous" and lower > upper:
        raise URDFError(path, f"limit lower={lower} exceeds upper={upper}; swap them", where)
    for attr in ("effort", "velocity"):
        if _number(limit, attr, path, where, None) < 0:
            raise URDFError(path, f"limit {attr} must be >= 0", where)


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
