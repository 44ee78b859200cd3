"""A mesh file's triangles split by material, so Collada parts keep their colors.

Pinocchio (coal's assimp loader) merges a mesh file into one triangle set with no colors, and for
a Collada node that holds several meshes (one per material, as UR5's do) it does not offset the
triangle indices of the second and later meshes: their triangles reuse the first mesh's vertices
(UR5's base: triangles reach vertices 0–935 of 1051; the black ring's 159 vertices are never
used). So a file that trimesh can read (``.dae`` with pycollada, ``.obj``, ``.glb``/``.gltf``) is
sent as trimesh reads it: its nodes' transforms and the URDF's mesh scale applied, degenerate
triangles dropped (as assimp drops them, which makes the count equal Pinocchio's), identical
vertices (position and normal) merged, and one part per color. Other files, or when trimesh cannot
read one, keep Pinocchio's triangles in one color.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

FORMATS = (".dae", ".obj", ".glb", ".gltf")


@dataclass(frozen=True)
class Part:
    """The triangles of one color.

    Attributes:
        vertices: shape (V, 3) [m], scaled.
        faces: vertex indices, shape (F, 3).
        rgba: the material's color in [0, 1].
    """

    vertices: np.ndarray
    faces: np.ndarray
    rgba: tuple[float, float, float, float]


def parts(path: str, scale: np.ndarray) -> list[Part] | None:
    """The file's triangles by color, or ``None`` when it is not a format with materials or
    trimesh cannot read it."""
    if Path(path).suffix.lower() not in FORMATS:
        return None
    try:
        import trimesh

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            scene: Any = trimesh.load(path, force="scene", process=False)
    except Exception:  # any reader failure: fall back to Pinocchio's triangles
        return None
    by_color: dict[tuple[float, float, float, float], list[tuple[np.ndarray, np.ndarray]]] = {}
    for node in scene.graph.nodes_geometry:
        transform, name = scene.graph[node]
        geom = scene.geometry[name]
        if not hasattr(geom, "faces") or len(geom.faces) == 0:
            continue
        points = trimesh.transform_points(np.asarray(geom.vertices, float), transform) * scale
        normals = np.asarray(geom.vertex_normals, float) @ np.asarray(transform)[:3, :3].T
        verts, faces = _weld(points, normals, np.asarray(geom.faces, dtype=np.int64))
        by_color.setdefault(_color(geom), []).append((verts, faces))
    if not by_color:
        return None
    out = []
    for rgba, pieces in by_color.items():
        offsets = np.cumsum([0] + [len(v) for v, _ in pieces[:-1]])
        vertices = np.vstack([v for v, _ in pieces])
        faces = np.vstack([f + o for (_, f), o in zip(pieces, offsets, strict=True)])
        out.append(Part(vertices=vertices, faces=faces, rgba=rgba))
    return out


def _weld(points: np.ndarray, normals: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, ...]:
    """Merge vertices with equal position and normal (to 1e-9 of the extent), drop the triangles
    that have two equal positions, and keep only the vertices the rest use."""
    extent = float(np.ptp(points, axis=0).max()) or 1.0
    pos = np.rint(points / (extent * 1e-9)).astype(np.int64)
    degenerate = (
        np.all(pos[faces[:, 0]] == pos[faces[:, 1]], axis=1)
        | np.all(pos[faces[:, 1]] == pos[faces[:, 2]], axis=1)
        | np.all(pos[faces[:, 0]] == pos[faces[:, 2]], axis=1)
    )
    faces = faces[~degenerate]
    key = np.hstack([pos, np.rint(normals * 1e6).astype(np.int64)])
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    faces = inverse.reshape(-1)[faces]
    used, faces = np.unique(faces, return_inverse=True)
    return points[first[used]], faces.reshape(-1, 3)


def _color(geom: object) -> tuple[float, float, float, float]:
    visual = getattr(geom, "visual", None)
    material = getattr(visual, "material", None)
    main = getattr(material, "main_color", None)
    if main is None:
        return (0.9, 0.9, 0.9, 1.0)
    r, g, b, a = (float(c) / 255.0 for c in np.asarray(main).reshape(-1)[:4])
    return (round(r, 4), round(g, 4), round(b, 4), round(a, 4))
