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

from pinarm.arm.guard import check_document
from pinarm.arm.urdf_attributes import check_values, number, unique_name
from pinarm.arm.urdf_tree import MOVABLE, check_tree
from pinarm.errors import URDFError

MAX_URDF_BYTES = 64 * 1024 * 1024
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
    check_document(root, path)
    masses, principal = _check_links(root, path)
    for link in check_tree(root, path, masses):
        if link in principal:
            _check_inertia(principal[link], path, f"link '{link}'")
    check_values(root, path)
    return URDFDocument(path=path, root=root, name=name, link_masses=masses)


def _check_links(root: etree._Element, path: str) -> tuple[dict[str, float], dict[str, np.ndarray]]:
    """Every link's mass [kg] and principal moments of inertia [kg·m²] (links with an inertia)."""
    masses: dict[str, float] = {}
    principal: dict[str, np.ndarray] = {}
    for link in root.findall("link"):
        lname, where = unique_name(link, masses, path)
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
