"""What urdfdom (ROS's URDF parser) accepts and pinarm reads the same way, with a warning.

Real files carry quirks that urdfdom, Gazebo and Drake read without complaint: pybullet writes
``<?xml version="0.0"?>``, some files put their XML declaration after a comment, a ``<material>``
lands inside ``<geometry>``, a joint is attached to a ``world`` link the file never declares. None
of them changes the dynamics, so :func:`pinarm.arm.parse_urdf` accepts them, each with a
:class:`~pinarm.errors.URDFWarning` naming the file, the element and what was done.

:class:`Report` is how the checks raise or warn: with ``strict=True`` a non-physical inertia and a
malformed visual raise :class:`~pinarm.errors.URDFError`; with ``strict=False`` the inertia is
accepted with a :class:`~pinarm.errors.PhysicsWarning` and the visual is dropped with a
:class:`~pinarm.errors.URDFWarning`.
"""

from __future__ import annotations

import re
import warnings
from dataclasses import dataclass

from lxml import etree

from pinarm.errors import PhysicsWarning, URDFError, URDFWarning

_DECLARATION = re.compile(rb"<\?xml\s[^>]*\?>")
_ENCODING = re.compile(rb"""encoding\s*=\s*["']([A-Za-z0-9._-]+)["']""")
_VERSION_1 = re.compile(rb"""^<\?xml\s+version\s*=\s*["']1\.[0-9]+["']""")
WORLD = "world"
"""The link name Gazebo and Drake read as the world frame when a file does not declare it."""


@dataclass(frozen=True)
class Report:
    """Raise or warn about a finding in the file ``path``, according to ``strict``."""

    path: str
    strict: bool = True

    def note(self, what: str, where: str | None = None) -> None:
        """Warn that something was ignored or reinterpreted (in both modes)."""
        warnings.warn(_where(self.path, where) + what, URDFWarning, stacklevel=5)

    def physics(self, problem: str, where: str | None, accepted: str) -> None:
        """Raise ``problem`` (strict) or warn that the value was ``accepted`` (not strict)."""
        if self.strict:
            raise URDFError(self.path, problem + "; or load it with strict=False", where)
        warnings.warn(_where(self.path, where) + accepted, PhysicsWarning, stacklevel=5)

    def drop(self, element: etree._Element, problem: str, where: str | None) -> None:
        """Raise ``problem`` (strict) or remove ``element`` (a visual, collision, material or mimic)
        and warn."""
        if self.strict:
            raise URDFError(self.path, problem, where)
        parent = element.getparent()
        if parent is not None:
            parent.remove(element)
        self.note(f"<{element.tag}> skipped (strict=False): {problem}", where)


def _where(path: str, where: str | None) -> str:
    return f"{path}: {where}: " if where else f"{path}: "


def xml_declarations(data: bytes, report: Report) -> bytes:
    """``data`` with XML declarations lxml would refuse removed (with a warning): a version other
    than 1.x (``<?xml version="0.0"?>``, as pybullet writes) or a declaration after a comment,
    in the file's prolog only (before its first element). A ``<?xml ...?>`` inside the markup or
    an attribute value is left for the XML parser to refuse: removing it there would change
    the numbers (``value="5<?xml ...?>0"`` is not 50). A declared encoding is honoured: the text
    is re-encoded as UTF-8."""
    found = _prolog_declarations(data)
    if not found:
        return data
    first = found[0]
    fine = len(found) == 1 and first[0] == 0 and _VERSION_1.match(data[first[0] : first[1]])
    if fine:
        return data
    encoding = _ENCODING.search(data[first[0] : first[1]])
    text = data
    if encoding is not None:
        try:
            text = data.decode(encoding.group(1).decode()).encode()
        except (LookupError, UnicodeDecodeError):
            return data  # lxml reports the encoding problem
        found = _prolog_declarations(text)
    declarations = [text[a:b].decode(errors="replace") for a, b in found]
    report.note(
        f"XML declaration {', '.join(declarations)} ignored (urdfdom ignores it too; lxml refuses "
        "a version other than 1.x or a declaration after other content)"
    )
    for a, b in reversed(found):
        text = text[:a] + text[b:]
    return text


def _prolog_declarations(data: bytes) -> list[tuple[int, int]]:
    """The (start, end) of each ``<?xml ...?>`` before the first element, skipping whitespace,
    comments and other processing instructions (a linear scan)."""
    out = []
    i, n = 0, len(data)
    while i < n:
        while i < n and data[i] in b" \t\r\n\xef\xbb\xbf":
            i += 1
        if data.startswith(b"<!--", i):
            end = data.find(b"-->", i + 4)
            if end < 0:
                break
            i = end + 3
        elif data.startswith(b"<?", i):
            m = _DECLARATION.match(data, i)
            end = data.find(b"?>", i + 2)
            if end < 0:
                break
            if m is not None:
                out.append((i, m.end()))
                i = m.end()
            else:
                i = end + 2
        else:
            break
    return out


def attach_world(root: etree._Element, report: Report) -> None:
    """Declare the link ``world`` when joints name it but no ``<link name="world">`` exists: the
    joint then attaches its child to the world, as Gazebo and Drake read it."""
    if any(link.get("name") == WORLD for link in root.findall("link")):
        return
    users = [
        joint.get("name")
        for joint in root.findall("joint")
        if any(el.get("link") == WORLD for el in joint.findall("parent"))
    ]
    if users:
        root.insert(0, etree.Element("link", name=WORLD))
        report.note(
            f"link {WORLD!r} is not declared; read as the world frame, so joint "
            f"{', '.join(map(repr, users))} attaches its child to the world (as Gazebo and Drake do)"
        )


def stray_materials(root: etree._Element, report: Report) -> None:
    """Remove ``<material>`` elements inside ``<geometry>`` (urdfdom reads only the shape)."""
    for geometry in root.iter("geometry"):
        for material in geometry.findall("material"):
            geometry.remove(material)
            report.note(
                f"<material name={material.get('name')!r}> inside <geometry> ignored (a material "
                "belongs in <visual>, beside <geometry>)",
                owner(geometry),
            )


def owner(el: etree._Element) -> str | None:
    """The link or joint that holds ``el``, as ``"link 'name'"``, or ``None`` at the top level."""
    node: etree._Element | None = el
    while node is not None:
        if node.tag in ("link", "joint"):
            return f"{node.tag} '{node.get('name')}'"
        node = node.getparent()
    return None
