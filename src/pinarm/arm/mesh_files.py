"""Mesh files that exist but cannot be loaded: dropped from a URDF with a one-line warning.

:func:`drop_unloadable_meshes` runs when an arm is loaded and looks at each mesh file cheaply (its
suffix, size and, for STL, its header), so that even commands that never load geometry (``pinarm
info``) report a corrupt mesh. :func:`drop_meshes_coal_rejects` runs only after Pinocchio failed
to load the geometry: it loads each mesh with coal's loader (the one Pinocchio uses) and drops
those that fail, so that one bad file costs its visual, not the whole geometry.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from pinarm.arm.meshes import drop_geometry
from pinarm.errors import MeshLoadWarning

MESH_SUFFIXES = frozenset(
    ".stl .dae .obj .ply .3ds .fbx .gltf .glb .off .x .blend .ase .lwo .lws .ms3d .ac .dxf .3mf "
    ".amf .irrmesh .smd .md2 .md3 .md5mesh .mdl .nff .raw .ter .hmp .ogex .b3d .q3o .q3s .cob "
    ".csm .xgl .zgl .ndo .iqm .bvh".split()
)
"""Suffixes of formats that assimp (Pinocchio's mesh reader, through coal) can read."""


def mesh_problem(path: Path) -> str | None:
    """Why the mesh file ``path`` cannot be loaded, from a cheap look at it, or ``None``."""
    suffix = path.suffix.lower()
    if suffix not in MESH_SUFFIXES:
        return "not a mesh file (its name has no mesh format's suffix, such as .stl or .dae)"
    try:
        size = path.stat().st_size
        with path.open("rb") as f:
            head = f.read(84)
    except OSError as err:
        return f"cannot be read: {err.strerror or err}"
    if size == 0:
        return "the file is empty"
    if suffix == ".stl" and not head.lstrip().lower().startswith(b"solid"):
        triangles = int.from_bytes(head[80:84], "little") if len(head) == 84 else -1
        if size != 84 + 50 * triangles:
            return f"not an STL file ({size} bytes: neither ASCII nor binary STL)"
    return None


def drop_unloadable_meshes(doc: Any) -> None:
    """Remove each ``<visual>``/``<collision>`` whose mesh :func:`mesh_problem` rejects, warning.

    Args:
        doc: a :class:`~pinarm.arm.urdf.URDFDocument` whose mesh names are resolved file paths
            (modified in place).
    """
    for mesh in list(doc.root.iter("mesh")):
        problem = mesh_problem(Path(mesh.get("filename") or ""))
        if problem is not None:
            _drop(doc.path, mesh, problem)


def drop_meshes_coal_rejects(root: Any, path: str, element: str) -> bool:
    """Remove each ``<element>`` (``"visual"`` or ``"collision"``) under ``root`` whose mesh
    coal's loader fails on, warning; return whether any was removed."""
    import coal

    loader = coal.MeshLoader()
    dropped = False
    for mesh in list(root.iter("mesh")):
        geometry = mesh.getparent()
        owner = geometry.getparent() if geometry is not None else None
        if owner is None or owner.tag != element:
            continue
        scale = np.array([float(s) for s in (mesh.get("scale") or "1 1 1").split()])
        try:
            loader.load(mesh.get("filename") or "", scale)
        except (RuntimeError, ValueError) as err:
            _drop(path, mesh, _reason(str(err)))
            dropped = True
    return dropped


def _reason(message: str) -> str:
    """The lines of coal's multi-line message that say what is wrong, as one line."""
    lines = [s.strip() for s in message.splitlines() if s.strip()]
    start = next((i for i, s in enumerate(lines) if s.startswith("message:")), 0)
    kept = [s.removeprefix("message:").strip() for s in lines[start:] if not s.startswith("Hint")]
    return "; ".join(s for s in kept if s) or "coal could not load it"


def _drop(path: str, mesh: Any, problem: str) -> None:
    drop_geometry(
        path,
        mesh,
        f"cannot be loaded: {problem}; the model loads, this geometry is skipped.",
        MeshLoadWarning,
        stacklevel=5,
    )
