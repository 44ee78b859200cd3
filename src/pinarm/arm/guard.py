"""The limits a URDF must stay within before Pinocchio sees it, and an audit of the model it builds.

Pinocchio's URDF parser recurses once per link (its C stack overflows past about 3,600 links,
killing the process with no message) and its ``Data`` grows like nv³ (measured with
``benchmarks/fuzz_urdf.py --data-memory``: 6 MiB at nv = 50, 37 MiB at 100, 115 MiB at 150,
264 MiB at 200; 856 MiB at 300). :func:`check_document` therefore counts the links, the joints,
the moving joints and the depth of the tree — with loops, no recursion, in linear time — and
refuses a file beyond :data:`limits` before any C++ code runs. The limits are stated here and
adjustable::

    import pinarm.arm
    pinarm.arm.limits.max_nv = 300   # accept bigger arms (each Data then takes ~860 MiB)

:func:`check_document` also refuses names Pinocchio reserves (:data:`RESERVED_NAMES`): a fixed joint
named ``universe`` makes Pinocchio drop its child link's inertia without a word. After the model is
built, :func:`audit_model` compares it with the URDF — every link and joint present, the mass each
joint carries and the total mass — so that no other silent change goes unnoticed.
"""

from __future__ import annotations

import math
import os
import stat
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np
import numpy.typing as npt
import pinocchio as pin
from lxml import etree

from pinarm.errors import URDFError


class URDFDocument(Protocol):
    """What :func:`audit_model` reads of a :class:`pinarm.arm.urdf.URDFDocument` (a protocol,
    so that this module, which :mod:`pinarm.arm.urdf` imports, does not import it back)."""

    @property
    def root(self) -> etree._Element: ...
    @property
    def path(self) -> str: ...
    @property
    def link_masses(self) -> dict[str, float]: ...


MOVABLE = ("revolute", "continuous", "prismatic")


@dataclass
class Limits:
    """The size limits of an arm, checked before Pinocchio parses its URDF.

    Attributes:
        max_links: the most ``<link>`` (and ``<joint>``) elements a URDF may hold.
        max_nv: the most moving joints (degrees of freedom); Pinocchio's ``Data`` takes about
            37 MiB at 100, 264 MiB at 200 and grows like nv³ (256 allows
            example-robot-data's largest robot, Tiago dual, 101).
        max_depth: the most joints between the root link and any link; Pinocchio's parser recurses
            once per level and overflows the C stack past about 3,600.
        max_file_bytes: the largest URDF file [bytes] read.
        max_mesh_bytes: the largest mesh file [bytes] loaded (a larger one's visual or
            collision is skipped with a warning).
        max_mesh_triangles: the most triangles a binary STL may declare (checked from its
            header before loading).
    """

    max_links: int = 1000
    max_nv: int = 256
    max_depth: int = 1000
    max_file_bytes: int = 64 * 2**20
    max_mesh_bytes: int = 256 * 2**20
    max_mesh_triangles: int = 5_000_000


limits = Limits()
"""The limits in force (change its attributes to adjust them)."""

MAX_GRAVITY = 1e6
"""The largest gravity [m/s²] (10⁵ g): beyond it the dynamics' numbers overflow (the norm of
the gravity vector is infinite past ~1.3e154) long before any arm is plausible."""

RESERVED_NAMES = ("universe",)
"""Names Pinocchio gives its world joint and frame. A fixed joint of that name loses its child's
inertia; a moving joint or a link of that name is confused with the world by name lookups.
(``root_joint`` is reserved only when a root joint is added, which pinarm never does.)"""


def norm(x: npt.ArrayLike) -> float:
    """The Euclidean norm of numbers read from a file, ``inf`` (no numpy warning) if it overflows."""
    with np.errstate(over="ignore"):
        return float(np.linalg.norm(x))


def check_source(path: Path) -> None:
    """Refuse a path the file system cannot look up (a name over 255 bytes, a NUL byte) or that
    names a pipe, a socket or a device; a missing path passes (it may be a robot's name)."""
    try:
        info = os.stat(path)
    except (FileNotFoundError, NotADirectoryError):
        return
    except (OSError, ValueError) as err:
        reason = err.strerror if isinstance(err, OSError) and err.strerror else str(err)
        raise URDFError(path, f"cannot look the file up: {reason}") from None
    if not (stat.S_ISREG(info.st_mode) or stat.S_ISDIR(info.st_mode)):
        raise URDFError(path, "is not a regular file (a pipe, socket or device); give a URDF file")


def check_file(path: Path) -> None:
    """Refuse a path that is not a regular file, or a file larger than ``limits.max_file_bytes``,
    before reading it (a FIFO or a device would block or never end)."""
    try:
        info = os.stat(path)
    except OSError as err:
        raise URDFError(path, f"cannot read the file: {err.strerror or err}") from err
    if not stat.S_ISREG(info.st_mode):
        raise URDFError(path, "is not a regular file (a pipe, socket or device); give a URDF file")
    if info.st_size > limits.max_file_bytes:
        raise URDFError(
            path,
            f"the file has {info.st_size} bytes, more than the limit of {limits.max_file_bytes} "
            "(pinarm.arm.limits.max_file_bytes)",
        )


def quietly(
    find: Callable[[str, Sequence[Path]], Path | None], name: str, dirs: Sequence[Path]
) -> Path | None:
    """``find(name, dirs)``, or ``None`` where the file system refuses the name (longer than 255
    bytes, a NUL byte, a loop of links): such a file cannot exist, so it is not found."""
    try:
        return find(name, dirs)
    except (OSError, ValueError):
        return None


def check_document(root: etree._Element, path: str) -> None:
    """Refuse a URDF beyond :data:`limits` or using a name in :data:`RESERVED_NAMES`.

    Linear in the file's size; runs before the detailed checks and long before Pinocchio.
    """
    links = root.findall("link")
    joints = root.findall("joint")
    for kind, elements in (("link", links), ("joint", joints)):
        if len(elements) > limits.max_links:
            raise URDFError(path, _too_many(f"{len(elements)} {kind}s", "max_links"))
        for el in elements:
            if el.get("name") in RESERVED_NAMES:
                raise URDFError(
                    path,
                    f"the name {el.get('name')!r} is reserved by Pinocchio (its world frame), "
                    f"which would silently change the model; rename this {kind}",
                    f"{kind} '{el.get('name')}'",
                )
    nv = sum(j.get("type") in MOVABLE for j in joints)
    if nv > limits.max_nv:
        raise URDFError(path, _too_many(f"{nv} moving joints", "max_nv"))
    parent_of = {}
    for joint in joints:
        parent, child = joint.find("parent"), joint.find("child")
        if parent is not None and child is not None:
            parent_of[child.get("link")] = parent.get("link")
    depth = tree_depth(parent_of)
    if depth > limits.max_depth:
        raise URDFError(path, _too_many(f"a chain {depth} joints deep", "max_depth"))


def _too_many(what: str, attr: str) -> str:
    value = getattr(limits, attr)
    return (
        f"the robot has {what}, more than the limit of {value} (pinarm.arm.limits.{attr}; "
        "raise it only if the machine has the memory and stack for it)"
    )


def tree_depth(parent_of: dict[str | None, str | None]) -> int:
    """The most parent steps from any link to its root, in O(links); a cycle counts its length
    (the tree checks refuse it afterwards)."""
    depth: dict[str | None, int] = {}
    for start in parent_of:
        path: list[str | None] = []
        link: str | None = start
        on_path: set[str | None] = set()
        while link in parent_of and link not in depth and link not in on_path:
            on_path.add(link)
            path.append(link)
            link = parent_of[link]
        base = depth.get(link, 0)
        for k, name in enumerate(reversed(path), start=1):
            depth[name] = base + k
    return max(depth.values(), default=0)


MASS_RTOL = 1e-9


def audit_model(model: pin.Model, doc: URDFDocument) -> None:
    """Refuse a model that differs from its URDF: a link or joint missing, or a mass moved or lost.

    Every URDF link must be a body frame, every fixed joint a frame and every moving joint a
    joint; the mass each joint carries (its link and the links fixed to it) and the total mass
    must match the URDF's.
    """
    root, path, masses = doc.root, doc.path, doc.link_masses
    joint_of: dict[str, str | None] = {}  # link -> the joint it is attached to (None: the world)
    parent_of: dict[str, str] = {}
    for joint in root.findall("joint"):
        child = joint.find("child").get("link", "")
        parent_of[child] = joint.find("parent").get("link", "")
        if joint.get("type") in MOVABLE:
            joint_of[child] = joint.get("name", "")
    frames = {(f.name, f.type) for f in model.frames}
    for name in masses:
        if (name, pin.FrameType.BODY) not in frames:
            raise URDFError(path, _changed(f"link {name!r} is missing"), f"link '{name}'")
    for joint in root.findall("joint"):
        name = joint.get("name", "")
        present = (
            model.existJointName(name)
            if joint.get("type") in MOVABLE
            else (name, pin.FrameType.FIXED_JOINT) in frames
        )
        if not present:
            raise URDFError(path, _changed(f"joint {name!r} is missing"), f"joint '{name}'")
    expected = [0.0] * model.njoints
    for link, mass in masses.items():
        expected[_carrier(link, joint_of, parent_of, model)] += mass
    got = [float(inertia.mass) for inertia in model.inertias]
    for j in range(model.njoints):
        if not math.isclose(got[j], expected[j], rel_tol=MASS_RTOL, abs_tol=1e-12):
            what = f"joint {model.names[j]!r}" if j else "the base"
            raise URDFError(
                path, _changed(f"{what} carries {got[j]:g} kg, the URDF gives {expected[j]:g} kg")
            )
    if not math.isclose(sum(got), sum(masses.values()), rel_tol=MASS_RTOL, abs_tol=1e-12):
        raise URDFError(
            path, _changed(f"total mass {sum(got):g} kg, URDF {sum(masses.values()):g}")
        )


def _carrier(
    link: str, joint_of: dict[str, str | None], parent_of: dict[str, str], model: pin.Model
) -> int:
    """The model joint whose body holds ``link``: its nearest moving joint up the tree."""
    seen = 0
    while link not in joint_of and link in parent_of and seen <= len(parent_of):
        link, seen = parent_of[link], seen + 1
    name = joint_of.get(link)
    return 0 if name is None else int(model.getJointId(name))


def _changed(what: str) -> str:
    return (
        f"Pinocchio's model differs from the URDF ({what}); a name or element it treats "
        "specially is the likely cause: rename it"
    )


def read_regular(path: Path, limit: int, what: str = "file") -> bytes:
    """The bytes of ``path``, read only if it is a regular file of at most ``limit`` bytes.

    The file is opened without blocking (a FIFO opens at once and is refused), then checked on
    the open descriptor, so a file swapped after the check is not read either.

    Raises:
        URDFError: not a regular file, too large, or unreadable.
    """
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    except (OSError, ValueError) as err:
        reason = err.strerror if isinstance(err, OSError) and err.strerror else str(err)
        raise URDFError(path, f"cannot read the {what}: {reason}") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise URDFError(path, f"the {what} is not a regular file (a pipe, socket or device)")
        if info.st_size > limit:
            raise URDFError(
                path, f"the {what} has {info.st_size} bytes, more than the limit of {limit}"
            )
        chunks, size = [], 0
        while size <= limit:
            chunk = os.read(fd, min(1 << 20, limit + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
        if size > limit:
            raise URDFError(path, f"the {what} grew past the limit of {limit} bytes while read")
        return b"".join(chunks)
    except OSError as err:
        raise URDFError(path, f"cannot read the {what}: {err.strerror or err}") from None
    finally:
        os.close(fd)
