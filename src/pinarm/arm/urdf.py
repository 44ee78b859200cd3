"""Reading a URDF safely and checking it before Pinocchio's C++ parser sees it.

:func:`parse_urdf` parses the XML with no DTD, no entity expansion and no network access, checks
the ``<robot>`` element and every link's mass and inertia, then the kinematic tree
(:func:`pinarm.arm.urdf_tree.check_tree`), the physical plausibility of every moving link and every
value urdfdom would parse (:func:`pinarm.arm.urdf_attributes.check_values`), raising
:class:`~pinarm.errors.URDFError` with the file, the element and the fix.
Mesh paths are resolved by :func:`pinarm.arm.meshes.resolve_meshes`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from lxml import etree

from pinarm.arm.guard import check_document, norm
from pinarm.arm.urdf_attributes import check_values, floats, number, unique_name
from pinarm.arm.urdf_lenient import Report, attach_world, stray_materials, xml_declarations
from pinarm.arm.urdf_tree import MOVABLE, check_tree
from pinarm.errors import URDFError

MAX_URDF_BYTES = 64 * 1024 * 1024
INERTIA_RTOL = 1e-9
"""Inertia checks' tolerance, relative to the link's own scale ``max(|I|, m·L²)``, where L is the
farthest of the link's centre of mass and its child joints from the link frame [m]."""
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
        unlimited: the joints whose limits read as "no position limit" (lower > upper).
        strict: whether the document was checked with ``strict=True``.
    """

    path: str
    root: etree._Element
    name: str
    link_masses: dict[str, float]
    unlimited: tuple[str, ...] = ()
    strict: bool = True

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

    def joint_armature(self) -> dict[str, float]:
        """Every joint's ``<dynamics armature>`` [kg·m² or kg], where the file gives one."""
        out: dict[str, float] = {}
        for joint in self.root.findall("joint"):
            dynamics = joint.find("dynamics")
            if dynamics is not None and dynamics.get("armature") is not None:
                out[joint.get("name", "")] = float(dynamics.get("armature", "0"))
        return out

    def to_string(self) -> str:
        """The (possibly rewritten) XML as text, for Pinocchio's parser."""
        return etree.tostring(self.root, encoding="unicode")


def safe_parser(*, keep_comments: bool = False) -> etree.XMLParser:
    """The XML parser of every URDF read: no DTD, no entity expansion, no network, no huge trees
    (comments dropped unless ``keep_comments``, for a file that is written back)."""
    return etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_comments=not keep_comments,
        remove_pis=True,
    )


def parse_urdf(
    text: bytes | str, path: str | Path = "<string>", *, strict: bool = True
) -> URDFDocument:
    """Parse and check a URDF.

    What urdfdom accepts and does not change the dynamics loads, with a
    :class:`~pinarm.errors.URDFWarning` where something is ignored or reinterpreted
    (:mod:`pinarm.arm.urdf_lenient`).

    Args:
        text: the file's content.
        path: the file's name, for messages.
        strict: refuse a non-physical inertia (triangle inequality, negative principal moment)
            and a malformed visual or collision; with ``False`` the inertia is accepted with a
            :class:`~pinarm.errors.PhysicsWarning` and the visual is skipped with a warning.

    Raises:
        URDFError: unsafe or malformed XML, a broken tree, or an implausible link.
    """
    path = str(path)
    report = Report(path, strict)
    data = text.encode() if isinstance(text, str) else text
    if len(data) > MAX_URDF_BYTES:
        raise URDFError(path, f"the file is larger than {MAX_URDF_BYTES // 2**20} MiB")
    if b"<!DOCTYPE" in data or b"<!ENTITY" in data:
        # refused before parsing: an entity bomb or an external entity never reaches libxml2
        raise URDFError(path, NO_DTD)
    data = xml_declarations(data, report)
    parser = safe_parser()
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
    check_document(root, path)
    stray_materials(root, report)
    attach_world(root, report)
    masses, principal = _check_links(root, path)
    moving, unlimited = check_tree(root, path, masses, report)
    for link in moving:
        if link in principal:
            _check_inertia(principal[link], path, f"link '{link}'", report)
    check_values(root, path, report)
    return URDFDocument(
        path=path,
        root=root,
        name=name,
        link_masses=masses,
        unlimited=tuple(unlimited),
        strict=strict,
    )


def _check_links(
    root: etree._Element, path: str
) -> tuple[dict[str, float], dict[str, tuple[np.ndarray, float]]]:
    """Every link's mass [kg], and its principal moments of inertia [kg·m²] with their scale
    (:data:`INERTIA_RTOL`) for links with an inertia."""
    masses: dict[str, float] = {}
    principal: dict[str, tuple[np.ndarray, float]] = {}
    reach = _child_joint_reach(root)
    for link in root.findall("link"):
        lname, where = unique_name(link, masses, path)
        masses[lname], moments, com = _check_inertial(link.find("inertial"), path, where)
        if moments is not None:
            length = max(com, reach.get(lname, 0.0))
            principal[lname] = moments, max(float(np.abs(moments).max()), masses[lname] * length**2)
    if not masses:
        raise URDFError(path, "the robot has no <link>; a URDF arm needs links joined by joints")
    return masses, principal


def _child_joint_reach(root: etree._Element) -> dict[str, float]:
    """The distance from each link's frame to its farthest child joint [m] (where finite)."""
    reach: dict[str, float] = {}
    for joint in root.findall("joint"):
        parent, origin = joint.find("parent"), joint.find("origin")
        try:
            xyz = (
                [float(x) for x in (origin.get("xyz") or "").split()] if origin is not None else []
            )
        except ValueError:
            continue  # reported by check_tree
        if parent is not None and len(xyz) == 3 and np.isfinite(xyz).all():
            name = parent.get("link") or ""
            reach[name] = max(reach.get(name, 0.0), norm(xyz))
    return reach


def _check_inertial(
    inertial: etree._Element | None, path: str, where: str
) -> tuple[float, np.ndarray | None, float]:
    """The mass [kg], the principal moments [kg·m²] and the centre of mass's distance from the
    link frame [m]."""
    if inertial is None:
        return 0.0, None, 0.0
    mass_el = inertial.find("mass")
    if mass_el is None:
        raise URDFError(path, '<inertial> has no <mass value="..."/>; add it', where)
    mass = number(mass_el, "value", path, where, None)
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
    ixx, ixy, ixz, iyy, iyz, izz = (number(inertia_el, k, path, where, None) for k in keys)
    inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    origin = inertial.find("origin")
    raw = origin.get("xyz") if origin is not None else None
    com = norm(floats(raw, 3, path, where, "origin xyz")) if raw else 0.0
    return mass, np.linalg.eigvalsh(inertia), com


def _check_inertia(
    principal: tuple[np.ndarray, float], path: str, where: str, report: Report
) -> None:
    """A moving link's inertia tensor must be positive semi-definite and satisfy the triangle
    inequality, to a tolerance relative to the link's scale (links fixed to the world do not
    enter the dynamics and are not checked). With ``report.strict`` false a violation warns."""
    moments, scale = principal
    tol = INERTIA_RTOL * scale + INERTIA_ATOL
    shown = _moments(moments, tol)
    if moments.min() < -tol:
        size = f"{-moments.min():.3g} kg·m² below zero"
        report.physics(
            f"the inertia tensor is not positive semi-definite (principal moments {shown} kg·m², "
            f"{size}); check the signs of ixx, iyy, izz and the products of inertia",
            where,
            f"the inertia tensor is not positive semi-definite (principal moments {shown} kg·m², "
            f"{size}); loaded as written (strict=False)",
        )
        return
    a, b, c = moments
    if a + b < c - tol:
        size = f"I1 + I2 is {100 * (c - a - b) / c:.3g} % below I3"
        report.physics(
            f"the principal moments of inertia {shown} kg·m² violate the triangle inequality "
            f"(I1 + I2 >= I3; {size}), which every real body satisfies; recompute the inertia "
            "tensor",
            where,
            f"the principal moments of inertia {shown} kg·m² violate the triangle inequality "
            f"(I1 + I2 >= I3; {size}); loaded as written (strict=False)",
        )


def _moments(moments: np.ndarray, tol: float) -> str:
    """The principal moments as text, those within ``tol`` of zero shown as 0 (never -0)."""
    return "[" + ", ".join("0" if abs(m) <= tol else f"{m:.6g}" for m in moments) + "]"
