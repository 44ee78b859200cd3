"""An arm's visual geometry in a meshcat scene: loaded by Pinocchio's ``MeshcatVisualizer``.

A mesh file with materials that trimesh reads (Collada, OBJ, glTF) is sent split by color as the
file holds it (see :mod:`pinarm.viz.meshfile`: the same triangles and vertices as Pinocchio's,
with coal's index offset fixed), each part in its material's color; any other mesh is sent as the
triangles Pinocchio loaded (see ``_Loader.loadMeshFromFile``). Each visual gets two scene nodes:
``.../visuals/<name>`` carries the rigid placement ``oMg`` that
``pinocchio.updateGeometryPlacements`` computes (the node the animation moves), and its child
``.../visuals/<name>/geometry`` holds the mesh or primitive (or one child ``material<k>`` per
color) with the URDF's mesh scale as a fixed transform. Pinocchio's own ``updatePlacements`` bakes the scale into the placement it sends; a
quaternion taken from that scaled matrix is wrong, so the two are kept apart here.

Geometry names come from the URDF and are data: a ``/`` is replaced by a look-alike (see
:func:`node_name`) so that every visual is exactly one scene node, whatever its name.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from pinarm.arm import Arm
from pinarm.viz.meshfile import parts

if TYPE_CHECKING:
    import meshcat

GEOMETRY_CHILD = "geometry"
MATERIAL_CHILD = "material"
"""A mesh file split by color has one child of the geometry node per color: material0, …"""
TINT_WEIGHT = 0.8
"""The share of a tint in a tinted visual's color."""
DIVISION_SLASH = "\u2215"


def node_name(name: str) -> str:
    """A URDF name as one meshcat path segment that reads like the name.

    A ``/`` becomes the look-alike ``∕`` (U+2215) and a real ``∕`` and ``%`` are percent-encoded,
    so the encoding is injective: distinct names never share a node, and meshcat's scene tree
    shows the name as text. A name that would be empty or meshcat's reserved ``<object>`` (or the
    ``geometry`` child) is hex-encoded between ``%`` signs.
    """
    out = name.replace("%", "%25").replace(DIVISION_SLASH, "%E2%88%95").replace("/", DIVISION_SLASH)
    if out in ("", "<object>", GEOMETRY_CHILD):
        out = "%" + out.encode().hex() + "%"
    return out


def _loader_class() -> type:
    import coal
    import meshcat.geometry as mg
    from pinocchio.visualize import MeshcatVisualizer
    from pinocchio.visualize.meshcat_visualizer import loadMesh as load_mesh

    class _Loader(MeshcatVisualizer):
        """Pinocchio's loader with encoded node names and the scale on a fixed child node."""

        def getViewerNodeName(
            self, geometry_object: pin.GeometryObject, geometry_type: pin.GeometryType
        ) -> str:
            group = (
                self.viewerVisualGroupName
                if geometry_type == pin.GeometryType.VISUAL
                else self.viewerCollisionGroupName
            )
            return f"{group}/{node_name(geometry_object.name)}/{GEOMETRY_CHILD}"

        def loadViewerGeometryObject(
            self,
            geometry_object: pin.GeometryObject,
            geometry_type: pin.GeometryType,
            color: Any = None,
        ) -> None:
            node = self.viewer[self.getViewerNodeName(geometry_object, geometry_type)]
            split = None
            if isinstance(geometry_object.geometry, coal.BVHModelBase):
                split = parts(geometry_object.meshPath, np.asarray(geometry_object.meshScale))
            if split is not None:
                for k, part in enumerate(split):
                    rgba = self.part_color(geometry_object, part.rgba)
                    node[f"{MATERIAL_CHILD}{k}"].set_object(
                        mg.TriangularMeshGeometry(part.vertices, part.faces), _material(rgba)
                    )
                    self.colors.append(tuple(float(c) for c in rgba[:3]))
                self.prescaled.add(geometry_object.name)
            else:
                with warnings.catch_warnings(record=True) as caught:
                    warnings.simplefilter("always")
                    super().loadViewerGeometryObject(geometry_object, geometry_type, color)
                self.skipped.extend(str(w.message) for w in caught)
                self.colors.append(tuple(float(c) for c in geometry_object.meshColor[:3]))
            scale = np.asarray(geometry_object.meshScale, dtype=float).reshape(3)
            if geometry_object.name in self.prescaled:
                scale = np.ones(3)
            node.set_transform(np.diag([*scale, 1.0]))

        def part_color(
            self, geometry_object: pin.GeometryObject, rgba: tuple[float, ...]
        ) -> np.ndarray:
            """A part's color: the file's, blended with the tint, or the URDF's when it has one."""
            if self.tint is not None:
                out = np.array(rgba, dtype=float)
                out[:3] = (1 - TINT_WEIGHT) * out[:3] + TINT_WEIGHT * self.tint
                return out
            if geometry_object.overrideMaterial:
                return np.asarray(geometry_object.meshColor, dtype=float)
            return np.array(rgba, dtype=float)

        def loadMeshFromFile(self, geometry_object: pin.GeometryObject) -> Any:
            """Every mesh is sent as Pinocchio's triangles (already scaled), never as its file.

            meshcat 0.3.2's viewer merges a ``.dae`` file's nodes into one geometry with one
            material slot per node; a node whose mesh has several materials gets its material
            *array* in one slot, which three.js cannot draw, so those triangles vanish (UR5's
            grey tubes and black rings). Triangles are what Pinocchio computes with, one color
            each (the URDF's, or the tint), and smaller than the file's text.
            """
            if isinstance(geometry_object.geometry, coal.BVHModelBase):
                self.prescaled.add(geometry_object.name)
                return load_mesh(geometry_object.geometry)
            return super().loadMeshFromFile(geometry_object)

        def updatePlacements(self, geometry_type: pin.GeometryType) -> None:
            """Placements are written by :class:`ArmScene`, unscaled."""

    return _Loader


class ArmScene:
    """An arm's visuals loaded under one meshcat path, and their placements for a configuration.

    Args:
        arm: the arm; only its visual model is shown (no collision geometry).
        viewer: a ``meshcat.Visualizer`` (on a :class:`~pinarm.viz.recorder.Recorder` or a server)
            at the path under which the arm goes.
        tint: an RGB color in [0, 1] that replaces 80 % of every visual's color (so the arm reads
            as its legend's color while its parts stay distinct), or ``None``.

    Attributes:
        nodes: the scene path of every visual, in the visual model's order.
        skipped: warnings for visuals that could not be shown.
        colors: the RGB colors the visuals are drawn in, in model order (a split mesh's parts
            each), in [0, 1].
    """

    def __init__(
        self, arm: Arm, viewer: meshcat.Visualizer, *, tint: Sequence[float] | None = None
    ) -> None:
        self.arm = arm
        self.model = arm.model
        self.data = arm.model.createData()
        self.visual_model = _tinted(arm.visual_model, tint)
        self.visual_data = self.visual_model.createData()
        loader = _loader_class()(self.model, None, self.visual_model, data=self.data)
        loader.skipped = []
        loader.prescaled = set()
        loader.colors = []
        loader.tint = None if tint is None else np.clip(np.asarray(tint, dtype=float)[:3], 0, 1)
        loader.initViewer(viewer=viewer)
        loader.loadViewerModel(rootNodeName="arm")
        self.skipped: list[str] = list(loader.skipped)
        self.colors: list[tuple[float, float, float]] = list(loader.colors)
        group = viewer[loader.viewerVisualGroupName]
        self.nodes: list[str] = [
            group[node_name(g.name)].path.lower() for g in self.visual_model.geometryObjects
        ]
        self.moving: list[int] = [
            i for i, g in enumerate(self.visual_model.geometryObjects) if g.parentJoint != 0
        ]

    def placements(self, q: np.ndarray) -> list[np.ndarray]:
        """Every visual's placement ``oMg`` in the arm's base frame at ``q``, as 4×4 matrices.

        Computed by ``forwardKinematics`` and ``updateGeometryPlacements``, with no mesh scale.
        """
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateGeometryPlacements(self.model, self.data, self.visual_model, self.visual_data)
        return [np.array(m.homogeneous) for m in self.visual_data.oMg]


def hex_color(rgb: Sequence[float] | np.ndarray) -> int:
    """An RGB color in [0, 1] as meshcat's 0xRRGGBB integer."""
    r, g, b = (round(255 * float(np.clip(c, 0.0, 1.0))) for c in rgb)
    return (r << 16) | (g << 8) | b


def _material(rgba: np.ndarray) -> Any:
    """A Phong material of a color (RGBA in [0, 1]), as Pinocchio's loader makes them."""
    import meshcat.geometry as mg

    material = mg.MeshPhongMaterial(color=hex_color(rgba[:3]))
    if float(rgba[3]) < 1.0:
        material.transparent = True
        material.opacity = float(rgba[3])
    return material


def _tinted(visual_model: pin.GeometryModel, tint: Sequence[float] | None) -> pin.GeometryModel:
    if tint is None:
        return visual_model
    color = np.clip(np.asarray(tint, dtype=float).reshape(3), 0.0, 1.0)
    out = visual_model.copy()
    for g in out.geometryObjects:
        rgba = np.array(g.meshColor, dtype=float)
        rgba[:3] = (1 - TINT_WEIGHT) * rgba[:3] + TINT_WEIGHT * color
        g.meshColor = rgba
        g.overrideMaterial = True
    return out
