"""Mesh files in a URDF: paths resolved, and meshes that are missing or cannot be loaded dropped.

:func:`resolve_meshes` rewrites ``package://`` and relative names to absolute paths and drops the
geometry whose file is not found. :func:`drop_unloadable_meshes` then looks at each mesh file
cheaply (its suffix, size and, for STL, its header), so that even commands that never load geometry
(``pinarm info``) report a corrupt mesh. :func:`drop_meshes_coal_rejects` runs only after Pinocchio
failed to load the geometry: it loads each mesh with coal's loader (the one Pinocchio uses) and
drops those that fail, so that one bad file costs its visual, not the whole geometry. Each dropped
``<visual>`` or ``<collision>`` is reported by a one-line warning (:func:`drop_geometry`).
"""

from __future__ import annotations

import os
import re
import stat
import warnings
from collections.abc import Sequence
from functools import partial
from pathlib import Path
from typing import Any
from urllib.parse import unquote, urlparse

import numpy as np
from lxml import etree

from pinarm.arm.guard import limits, quietly, read_regular
from pinarm.arm.packages import PackageMap
from pinarm.arm.urdf import URDFDocument
from pinarm.errors import MeshLoadWarning, MeshNotFoundWarning, URDFError, listing

MESH_SUFFIXES = frozenset(
    ".stl .dae .obj .ply .3ds .fbx .gltf .glb .off .x .blend .ase .lwo .lws .ms3d .ac .dxf .3mf "
    ".amf .irrmesh .smd .md2 .md3 .md5mesh .mdl .nff .raw .ter .hmp .ogex .b3d .q3o .q3s .cob "
    ".csm .xgl .zgl .ndo .iqm .bvh".split()
)
"""Suffixes of formats that assimp (Pinocchio's mesh reader, through coal) can read."""


def resolve_meshes(
    doc: URDFDocument, search_dirs: Sequence[Path], packages: PackageMap | None = None
) -> list[Path]:
    """Rewrite every ``<mesh filename>`` to an absolute path; drop geometry whose mesh is missing.

    ``package://PKG/REST`` resolves to ``REST`` in the folder of package PKG
    (:class:`~pinarm.arm.packages.PackageMap`), or else to ``D/PKG/REST`` (or ``D/REST`` when
    ``D`` is named ``PKG``) for each search folder ``D``; a relative name resolves against the URDF's folder, then its
    parents and the search folders. A mesh that cannot be found is reported by a
    :class:`MeshNotFoundWarning` naming the file and the folders searched, and its ``<visual>`` or
    ``<collision>`` is removed, so the model still loads for dynamics.

    Args:
        doc: the parsed URDF (modified in place).
        search_dirs: folders to search, in order.
        packages: where packages are (default: looked for under ``search_dirs``).

    Returns:
        The folders searched, for messages.
    """
    dirs = [Path(d) for d in search_dirs]
    packages = packages if packages is not None else PackageMap(None, roots=dirs)
    for mesh in list(doc.root.iter("mesh")):
        filename = mesh.get("filename") or ""
        found = quietly(partial(_find_mesh, packages=packages), filename, dirs)
        if found is not None:
            mesh.set("filename", str(found))
            continue
        drop_geometry(
            doc.path,
            mesh,
            f"not found (searched {listing(_searched(dirs, packages), 4) or 'nowhere'}); the model "
            "loads for dynamics, this geometry is skipped. Pass package_dirs=[...] with the "
            "folder that holds it.",
            MeshNotFoundWarning,
        )
    return dirs


_NON_FINITE = re.compile(rb"(?i)(?<![\w.])[-+]?(nan|inf(inity)?)(?![\w.])")
"""A NaN or infinity written as text (an ASCII STL's or OBJ's vertex)."""


def mesh_problem(path: Path) -> str | None:
    """Why the mesh file ``path`` cannot be loaded, from a cheap look at it, or ``None``: not a
    mesh format, not a regular file, empty, larger than ``limits.max_mesh_bytes``, a binary STL
    declaring more than ``limits.max_mesh_triangles`` or not the size it declares, or an STL or
    OBJ with a non-finite vertex."""
    suffix = path.suffix.lower()
    if suffix not in MESH_SUFFIXES:
        return "not a mesh file (its name has no mesh format's suffix, such as .stl or .dae)"
    try:
        info = os.stat(path)
    except OSError as err:
        return f"cannot be read: {err.strerror or err}"
    if not stat.S_ISREG(info.st_mode):
        return "is not a regular file (a pipe, socket or device)"
    size = info.st_size
    if size == 0:
        return "the file is empty"
    if size > limits.max_mesh_bytes:
        return (
            f"has {size} bytes, more than the limit of {limits.max_mesh_bytes} "
            "(pinarm.arm.limits.max_mesh_bytes)"
        )
    if suffix not in (".stl", ".obj"):
        return None
    try:
        data = read_regular(path, limits.max_mesh_bytes, "mesh file")
    except URDFError as err:
        return err.problem
    if suffix == ".stl" and not data[:84].lstrip().lower().startswith(b"solid"):
        triangles = int.from_bytes(data[80:84], "little") if len(data) >= 84 else -1
        if triangles > limits.max_mesh_triangles:
            return (
                f"declares {triangles} triangles, more than the limit of "
                f"{limits.max_mesh_triangles} (pinarm.arm.limits.max_mesh_triangles)"
            )
        if size != 84 + 50 * triangles:
            return f"not an STL file ({size} bytes: neither ASCII nor binary STL)"
        records = np.frombuffer(data, dtype=_STL_RECORD, count=triangles, offset=84)
        if not np.isfinite(records["vertices"]).all():
            return "has a vertex that is not a finite number (NaN or infinity)"
        return None
    if _NON_FINITE.search(data):
        return "has a vertex that is not a finite number (NaN or infinity)"
    return None


_STL_RECORD = np.dtype([("normal", "<f4", (3,)), ("vertices", "<f4", (3, 3)), ("attribute", "<u2")])
"""One triangle of a binary STL (50 bytes)."""


def drop_unloadable_meshes(doc: URDFDocument) -> None:
    """Remove each ``<visual>``/``<collision>`` whose mesh :func:`mesh_problem` rejects, warning.

    Args:
        doc: the parsed URDF, its mesh names resolved file paths (modified in place).
    """
    for mesh in list(doc.root.iter("mesh")):
        problem = mesh_problem(Path(mesh.get("filename") or ""))
        if problem is not None:
            _drop_unloadable(doc.path, mesh, problem)


def drop_non_finite(geometry: Any, path: str) -> Any:
    """Remove from a built ``pin.GeometryModel`` each mesh whose vertices are not all finite
    (a format :func:`mesh_problem` does not read), warning; returns the model."""
    import coal

    for obj in list(geometry.geometryObjects):
        geom = obj.geometry
        if isinstance(geom, coal.BVHModelBase) and geom.num_vertices:
            if not np.isfinite(np.asarray(geom.vertices(), dtype=float)).all():
                warnings.warn(
                    f"{path}: {obj.name}: mesh {obj.meshPath!r} has a vertex that is not a finite "
                    "number (NaN or infinity); this geometry is skipped",
                    MeshLoadWarning,
                    stacklevel=4,
                )
                geometry.removeGeometryObject(obj.name)
    return geometry


def drop_meshes_coal_rejects(root: etree._Element, path: str, element: str) -> bool:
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
            _drop_unloadable(path, mesh, _reason(str(err)))
            dropped = True
    return dropped


def drop_geometry(
    path: str, mesh: etree._Element, problem: str, category: type[Warning], stacklevel: int = 4
) -> None:
    """Warn that a ``<mesh>`` is unusable (naming the file, the link and ``problem``) and remove
    its ``<visual>`` or ``<collision>`` element from the document."""
    geometry = mesh.getparent()
    element = geometry.getparent() if geometry is not None else None
    owner = element.getparent() if element is not None else None
    link = owner.get("name") if owner is not None else "?"
    kind = f"{element.tag} " if element is not None else ""
    warnings.warn(
        f"{path}: link '{link}': {kind}mesh {mesh.get('filename')!r} {problem}",
        category,
        stacklevel=stacklevel,
    )
    if element is not None and owner is not None:
        owner.remove(element)


def _searched(dirs: Sequence[Path], packages: PackageMap) -> list[Path]:
    return list(dict.fromkeys([*packages.searched, *dirs]))


def _find_mesh(filename: str, dirs: Sequence[Path], packages: PackageMap) -> Path | None:
    if not filename:
        return None
    if filename.startswith("package://"):
        return packages.resolve(filename)
    if filename.startswith("file://"):
        candidate = Path(unquote(urlparse(filename).path))
        return candidate.resolve() if candidate.is_file() else None
    if "://" in filename:
        return None
    candidate = Path(filename)
    if candidate.is_absolute():
        return candidate if candidate.is_file() else None
    for d in dirs:
        if (d / candidate).is_file():
            return (d / candidate).resolve()
    return None


def _reason(message: str) -> str:
    """The lines of coal's multi-line message that say what is wrong, as one line."""
    lines = [s.strip() for s in message.splitlines() if s.strip()]
    start = next((i for i, s in enumerate(lines) if s.startswith("message:")), 0)
    kept = [s.removeprefix("message:").strip() for s in lines[start:] if not s.startswith("Hint")]
    return "; ".join(s for s in kept if s) or "coal could not load it"


def _drop_unloadable(path: str, mesh: etree._Element, problem: str) -> None:
    drop_geometry(
        path,
        mesh,
        f"cannot be loaded: {problem}; the model loads, this geometry is skipped.",
        MeshLoadWarning,
        stacklevel=5,
    )
