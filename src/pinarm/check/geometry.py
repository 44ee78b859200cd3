"""What a link's geometry says about its mass: volume, centroid, inertia and extent.

Each link's ``<collision>`` shapes are read (its ``<visual>`` shapes when it has no collision),
primitives and meshes with their ``scale`` and ``<origin>``, into a :class:`Solid`: the uniform
body of unit density [kg/m³] that fills them. A mesh that is not closed is replaced by its convex
hull (a link's shell usually is close to its hull); a mesh that cannot be read leaves the link
without a solid, and the checks that need one say so. Meshes are read with trimesh, once per file
and scale.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import pinocchio as pin
from lxml import etree


@dataclass(frozen=True)
class Solid:
    """A uniform body of density 1 kg/m³ filling a link's shapes, in the link frame.

    Attributes:
        volume: [m³].
        centroid: its centre, shape (3,) [m].
        inertia: about ``centroid``, shape (3, 3), per unit density [m⁵] (kg·m² per kg/m³).
        lower, upper: the corners of the box that holds every shape, shape (3,) each [m].
        kinds: what it was built from (``"mesh"``, ``"box"``, …), one per shape.
        meshes: the mesh files and their scales it holds.
    """

    volume: float
    centroid: np.ndarray
    inertia: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    kinds: tuple[str, ...]
    meshes: tuple[tuple[str, tuple[float, float, float]], ...]

    @property
    def size(self) -> float:
        """The diagonal of its bounding box [m]."""
        return float(np.linalg.norm(self.upper - self.lower))

    def inertia_at_mass(self, mass: float) -> np.ndarray:
        """The inertia about the centroid of this shape at total ``mass`` [kg·m²]."""
        return self.inertia * (mass / self.volume) if self.volume > 0 else self.inertia * 0.0


@dataclass(frozen=True)
class _Part:
    volume: float
    centroid: np.ndarray
    inertia: np.ndarray
    points: np.ndarray


def placement(element: etree._Element | None) -> tuple[np.ndarray, np.ndarray]:
    """The rotation (3, 3) and translation (3,) of an ``<origin xyz rpy>`` (identity if absent)."""
    if element is None:
        return np.eye(3), np.zeros(3)
    xyz = _floats(element.get("xyz"), 3)
    rpy = _floats(element.get("rpy"), 3)
    return np.asarray(pin.rpy.rpyToMatrix(*rpy)), xyz


def _floats(text: str | None, n: int) -> np.ndarray:
    try:
        values = [float(x) for x in (text or "").split()]
    except ValueError:
        values = []
    return np.array(values if len(values) == n else [0.0] * n, dtype=float)


def link_solid(
    link: etree._Element, tags: tuple[str, ...] = ("collision", "visual")
) -> Solid | None:
    """The solid of a link's collision shapes (or visual ones when it has none; ``tags`` says
    which, in order), or ``None`` when it has no shape that can be measured."""
    for tag in tags:
        shapes = link.findall(tag)
        parts, kinds, meshes = [], [], []
        for shape in shapes:
            geometry = shape.find("geometry")
            if geometry is None or len(geometry) == 0:
                continue
            made = _shape(geometry[0])
            if made is None:
                continue
            part, kind, mesh = made
            R, p = placement(shape.find("origin"))
            parts.append(
                _Part(
                    part.volume,
                    R @ part.centroid + p,
                    R @ part.inertia @ R.T,
                    part.points @ R.T + p,
                )
            )
            kinds.append(kind)
            if mesh is not None:
                meshes.append(mesh)
        if parts:
            return _combine(parts, kinds, meshes)
    return None


def _combine(
    parts: list[_Part], kinds: list[str], meshes: list[tuple[str, tuple[float, float, float]]]
) -> Solid | None:
    volume = sum(p.volume for p in parts)
    points = np.vstack([p.points for p in parts])
    if not volume > 0 or not np.isfinite(points).all():
        return None
    centroid = sum(p.volume * p.centroid for p in parts) / volume
    inertia = np.zeros((3, 3))
    for p in parts:
        d = p.centroid - centroid
        inertia += p.inertia + p.volume * (float(d @ d) * np.eye(3) - np.outer(d, d))
    return Solid(
        float(volume),
        np.asarray(centroid, dtype=float),
        inertia,
        points.min(axis=0),
        points.max(axis=0),
        tuple(kinds),
        tuple(meshes),
    )


def _shape(
    element: etree._Element,
) -> tuple[_Part, str, tuple[str, tuple[float, float, float]] | None] | None:
    tag = element.tag
    if tag == "box":
        x, y, z = np.abs(_floats(element.get("size"), 3))
        v = x * y * z
        inertia = v / 12 * np.diag([y * y + z * z, x * x + z * z, x * x + y * y])
        half = np.array([x, y, z]) / 2
        return _Part(v, np.zeros(3), inertia, corners(-half, half)), "box", None
    if tag in ("cylinder", "capsule"):
        r, length = _number(element, "radius"), _number(element, "length")
        v = math.pi * r * r * length
        side = v * (3 * r * r + length * length) / 12
        inertia = np.diag([side, side, v * r * r / 2])
        half = np.array([r, r, length / 2])
        return _Part(v, np.zeros(3), inertia, corners(-half, half)), tag, None
    if tag == "sphere":
        r = _number(element, "radius")
        v = 4 / 3 * math.pi * r**3
        half = np.full(3, r)
        return (
            _Part(v, np.zeros(3), np.eye(3) * v * 0.4 * r * r, corners(-half, half)),
            "sphere",
            None,
        )
    if tag == "mesh":
        filename = element.get("filename") or ""
        scale = _floats(element.get("scale"), 3) if element.get("scale") else np.ones(3)
        key = (filename, (float(scale[0]), float(scale[1]), float(scale[2])))
        part = mesh_part(*key)
        return (part, "mesh", key) if part is not None else None
    return None


def corners(lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """The 8 corners of the box from ``lower`` to ``upper``, shape (8, 3)."""
    return np.array([[(lower, upper)[k >> i & 1][i] for i in range(3)] for k in range(8)])


def _number(element: etree._Element, name: str) -> float:
    try:
        value = abs(float(element.get(name) or "nan"))
    except ValueError:
        return 0.0
    return value if math.isfinite(value) else 0.0


MAX_MESH_BYTES = 64 * 2**20
"""Mesh files larger than this [bytes] are not measured (the checks needing them say so)."""


@lru_cache(maxsize=256)
def mesh_part(filename: str, scale: tuple[float, float, float]) -> _Part | None:
    """The solid of a mesh file at ``scale`` (its convex hull if it is not closed), or ``None``
    when the file cannot be read or encloses no volume."""
    path = Path(filename)
    try:
        if not path.is_file() or path.stat().st_size > MAX_MESH_BYTES:
            return None
        import trimesh

        mesh = trimesh.load(str(path), force="mesh", process=True, skip_materials=True)
        if not isinstance(mesh, trimesh.Trimesh) or len(mesh.vertices) < 4:
            return None
        mesh.apply_scale(np.asarray(scale, dtype=float))
        if not (mesh.is_watertight and mesh.is_volume and mesh.volume > 0):
            mesh = mesh.convex_hull
        volume = float(mesh.volume)
        if not (volume > 0 and math.isfinite(volume)):
            return None
        # trimesh's moment_inertia is at density 1 about the centre of mass, in the mesh frame
        return _Part(
            volume,
            np.asarray(mesh.center_mass, dtype=float),
            np.asarray(mesh.moment_inertia, dtype=float),
            corners(*np.asarray(mesh.bounds, dtype=float)),
        )
    except Exception:  # an unreadable or hostile mesh: the link is left unmeasured
        return None
