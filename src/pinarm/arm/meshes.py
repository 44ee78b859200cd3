"""Mesh paths in a URDF: ``package://`` and relative names resolved to files, missing ones dropped."""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any
from urllib.parse import unquote, urlparse

from pinarm.errors import MeshNotFoundWarning

if TYPE_CHECKING:
    from pinarm.arm.urdf import URDFDocument


def resolve_meshes(doc: URDFDocument, search_dirs: Sequence[Path]) -> list[Path]:
    """Rewrite every ``<mesh filename>`` to an absolute path; drop geometry whose mesh is missing.

    ``package://PKG/REST`` resolves to ``D/PKG/REST`` (or ``D/REST`` when ``D`` is named ``PKG``)
    for each search folder ``D``; a relative name resolves against the URDF's folder, then its
    parents and the search folders. A mesh that cannot be found is reported by a
    :class:`MeshNotFoundWarning` naming the file and the folders searched, and its ``<visual>`` or
    ``<collision>`` is removed, so the model still loads for dynamics.

    Args:
        doc: the parsed URDF (modified in place).
        search_dirs: folders to search, in order.

    Returns:
        The folders searched, for messages.
    """
    dirs = [Path(d) for d in search_dirs]
    for mesh in list(doc.root.iter("mesh")):
        filename = mesh.get("filename") or ""
        found = _find_mesh(filename, dirs)
        if found is not None:
            mesh.set("filename", str(found))
            continue
        drop_geometry(
            doc.path,
            mesh,
            f"not found (searched {', '.join(str(d) for d in dirs) or 'nowhere'}); the model "
            "loads for dynamics, this geometry is skipped. Pass package_dirs=[...] with the "
            "folder that holds it.",
            MeshNotFoundWarning,
        )
    return dirs


def drop_geometry(
    path: str, mesh: Any, problem: str, category: type[Warning], stacklevel: int = 4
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


def _find_mesh(filename: str, dirs: Sequence[Path]) -> Path | None:
    if not filename:
        return None
    if filename.startswith("package://"):
        rest = filename[len("package://") :]
        package, _, sub = rest.partition("/")
        for d in dirs:
            for candidate in (d / package / sub, d / sub if d.name == package else None):
                if candidate is not None and candidate.is_file():
                    return candidate.resolve()
        return None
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
