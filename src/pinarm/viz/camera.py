"""A camera that frames the arm, set through meshcat 0.3.2's own scene properties.

meshcat's viewer orbits the camera around the world origin and holds it at
``/Cameras/default/rotated/<object>``, whose ``position`` property is in three.js's y-up
coordinates: a world point (x, y, z) is (x, z, −y) there. So the scene is shifted to put the
framed box's center at the origin, the field of view is narrowed from meshcat's 75° to 45° (less
wide-angle distortion), and the camera is placed at a distance that fits the box.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FIELD_OF_VIEW_DEG = 45.0
FIELD_OF_VIEW = np.deg2rad(FIELD_OF_VIEW_DEG)
SIDE_VIEW = np.array([0.0, -1.0, 0.0])
OBLIQUE_VIEW = np.array([1.0, -1.3, 0.7]) / np.linalg.norm([1.0, -1.3, 0.7])


@dataclass(frozen=True)
class Framing:
    """Where the camera looks from.

    Attributes:
        center: the framed box's center in the world, moved to the viewer's origin [m].
        eye: the camera position relative to ``center``, world coordinates [m].
        planar: whether everything moves in the x–z plane (then the camera looks along +y).
    """

    center: np.ndarray
    eye: np.ndarray
    planar: bool

    def camera_position(self) -> list[float]:
        """The ``position`` property of meshcat's camera (three.js coordinates)."""
        x, y, z = (float(v) for v in self.eye)
        return [x, z, -y]


def frame_points(points: np.ndarray, *, aspect: float = 16 / 9, margin: float = 1.1) -> Framing:
    """A camera for a cloud of points that must stay in view, shape (M, 3) [m].

    Points that all lie in one plane y = const get a side view looking along +y (x to the right,
    z up), like the paper's figures; otherwise a three-quarter view from +x, −y, +z. The camera
    is as close as it can be with every corner of the points' box (grown by 12 % of its extent,
    for the links' own size) inside the view of width/height ``aspect``, then ``margin`` farther.
    """
    lo = points.min(axis=0)
    hi = points.max(axis=0)
    center = 0.5 * (lo + hi)
    extent = float(np.max(hi - lo)) or 1.0
    half = 0.5 * (hi - lo) + 0.12 * extent  # room for the links' and the base's own size
    planar = bool(hi[1] - lo[1] <= 1e-6 * extent)
    direction = SIDE_VIEW if planar else OBLIQUE_VIEW
    right = np.cross(-direction, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, -direction)
    tan = np.tan(FIELD_OF_VIEW / 2)
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
    need = corners @ direction + np.maximum(
        np.abs(corners @ right) / (tan * aspect), np.abs(corners @ up) / tan
    )
    distance = float(need.max())
    return Framing(center=center, eye=direction * distance * margin, planar=planar)
