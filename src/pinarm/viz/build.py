"""Assemble a recording: arms, reference markers, end-effector paths, camera and animation tracks."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import meshcat
import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
from meshcat.animation import Animation
from meshcat.commands import SetAnimation

from pinarm.arm import Arm
from pinarm.viz.camera import FIELD_OF_VIEW_DEG, frame_points
from pinarm.viz.html import LegendEntry
from pinarm.viz.panel import Signals, panel_data
from pinarm.viz.recorder import Recorder
from pinarm.viz.recording import Recording
from pinarm.viz.sampling import frame_times, interpolate
from pinarm.viz.scene import ArmScene, hex_color

REFERENCE_COLOR = (0.17, 0.63, 0.17)
PATH_COLOR = (0.84, 0.15, 0.16)
BACKGROUND = ([0.98, 0.98, 0.98], [0.80, 0.83, 0.87])
MESHCAT_GRID_CELL = 0.5
"""The cell of meshcat's floor grid [m] (``THREE.GridHelper(20, 40)``), scaled to the arms' size."""
VIEW_ASPECT = 1.2
"""The width/height the camera frames for when the plot panel takes the right third of a 16:9
window (a notebook's 480 px iframe gives about 1.4)."""


def grid_cell(points: np.ndarray, camera_distance: float | None = None) -> float:
    """A round grid cell for a scene of these points [m]: the largest 1, 2 or 5 · 10^k up to a
    fifth of the scene's extent. For a floor grid, also small enough that the grid's 20-cell
    half-width stays within 80 % of the camera's distance: lines that pass under and behind the
    camera are not drawn (meshcat's 20 m grid showed UR5 only a far strip of floor)."""
    extent = float(np.ptp(points, axis=0).max()) or 1.0
    raw = extent / 5
    if camera_distance is not None:
        raw = min(raw, 0.8 * camera_distance / 20)
    base = 10.0 ** np.floor(np.log10(raw))
    return float(max(base * m for m in (1, 2, 5, 10) if base * m <= raw * (1 + 1e-9)))


@dataclass(frozen=True)
class Run:
    """One arm along one trajectory, checked.

    Attributes:
        arm: the arm.
        t: sample times, shape (N,) [s].
        q: configurations, shape (N, nq).
        q_ref: reference configurations, shape (N, nq), or ``None``.
        label: the name shown in the legend.
        tint: RGB in [0, 1] blended into the arm's colors, or ``None``.
        signals: the signals the plot panel shows, or ``None``.
    """

    arm: Arm
    t: np.ndarray
    q: np.ndarray
    q_ref: np.ndarray | None
    label: str
    tint: tuple[float, float, float] | None
    signals: Signals | None = None


def build(runs: Sequence[Run], *, fps: float, speed: float, title: str) -> Recording:
    """Record ``runs`` side by side (offset along x) on one display clock."""
    t0 = min(float(r.t[0]) for r in runs)
    t1 = max(float(r.t[-1]) for r in runs)
    times = frame_times(t0, t1, fps, speed)
    recorder = Recorder()
    root = meshcat.Visualizer(window=recorder)
    animation = Animation(default_framerate=fps)
    layouts = [_layout(r, times) for r in runs]
    width = max(float(np.ptp(pts[:, 0])) for _, _, _, pts in layouts)
    spacing = 1.25 * width + 0.2
    cloud = []
    legend = []
    for i, (run, (frames, ee, ref, pts)) in enumerate(zip(runs, layouts, strict=True)):
        offset = np.array([spacing * (i - (len(runs) - 1) / 2), 0.0, 0.0])
        cloud.append(pts + offset)
        node = root[f"run{i}"]
        node.set_transform(translation(offset))
        color = run.tint if run.tint is not None else PATH_COLOR
        scene = ArmScene(run.arm, node, tint=run.tint)
        _animate_arm(scene, frames, root, node, animation)
        line(node["ee_path"], ee, color)
        if ref is not None:
            line(node["reference/path"], ref, REFERENCE_COLOR, opacity=0.7)
            radius = 0.03 * max(float(np.ptp(pts, axis=0).max()), 0.5)
            node["reference/marker"].set_object(
                mg.Sphere(radius),
                mg.MeshLambertMaterial(
                    color=hex_color(REFERENCE_COLOR), opacity=0.6, transparent=True
                ),
            )
            for k, p in enumerate(ref):
                with animation.at_frame(root, k) as frame:
                    frame[_relative(node["reference/marker"], root)].set_transform(translation(p))
            node["reference/marker"].set_transform(translation(ref[0]))
        own = () if run.tint is not None else _own_colors(scene)
        legend.append(LegendEntry(run.label, color, scene.skipped, own_colors=own))
    panel = _panel(runs)
    behind = 0.3 * spacing if len(runs) > 1 else 0.3
    stage(root, np.vstack(cloud), panel=panel is not None, behind=behind, axes=len(runs) == 1)
    root.window.send(SetAnimation(animation, play=False, repetitions=1))
    return Recording(
        commands=tuple(recorder.commands()),
        fps=fps,
        speed=speed,
        t0=t0,
        t1=t1,
        frames=len(times),
        title=title,
        legend=tuple(legend),
        reference_color=REFERENCE_COLOR if any(r.q_ref is not None for r in runs) else None,
        panel=panel,
    )


def stage(
    root: meshcat.Visualizer, points: np.ndarray, *, panel: bool, behind: float, axes: bool
) -> None:
    """Camera, floor grid, axes and background for a scene that must keep ``points`` in view
    (world, [m]): the scene is shifted to the framed box's center (see :mod:`.camera`).

    Args:
        root: the scene's root.
        points: every point to keep in view, shape (M, 3) [m].
        panel: whether the plot panel takes the right third of the window.
        behind: how far behind the arms a planar scene's upright grid stands [m].
        axes: whether to show the world axes (hidden when they are no arm's base).
    """
    framing = frame_points(points, aspect=VIEW_ASPECT if panel else 16 / 9)
    shift = translation(-framing.center)
    root.set_transform(shift)
    floor = None if framing.planar else float(np.linalg.norm(framing.eye))
    scale = np.diag([*[grid_cell(points, floor) / MESHCAT_GRID_CELL] * 3, 1.0])
    grid = root["/Grid"]
    if framing.planar:
        grid.set_transform(shift @ translation([0.0, behind, 0.0]) @ _rotation_x(np.pi / 2) @ scale)
    else:
        grid.set_transform(shift @ scale)
    root["/Axes"].set_transform(shift)
    if not axes:
        root["/Axes"].set_property("visible", False)
    camera = root["/Cameras/default/rotated/<object>"]
    camera.set_property("fov", FIELD_OF_VIEW_DEG)
    camera.set_property("position", framing.camera_position())
    root["/Background"].set_property("top_color", BACKGROUND[0])
    root["/Background"].set_property("bottom_color", BACKGROUND[1])


def _panel(runs: Sequence[Run]) -> dict[str, Any] | None:
    signals = [r.signals for r in runs]
    if any(s is None for s in signals):
        return None
    colors = [r.tint if r.tint is not None else PATH_COLOR for r in runs]
    return panel_data([s for s in signals if s is not None], colors if len(runs) > 1 else None)


def _layout(
    run: Run, times: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, np.ndarray]:
    """Frames, end-effector path, reference path and every point to keep in view."""
    model = run.arm.model
    frames = interpolate(model, run.t, run.q, times)
    ee = np.array([run.arm.end_effector_position(q) for q in frames])
    ref = None
    if run.q_ref is not None:
        q_ref = interpolate(model, run.t, run.q_ref, times)
        ref = np.array([run.arm.end_effector_position(q) for q in q_ref])
    data = model.createData()
    joints: list[np.ndarray] = []
    for q in frames[:: max(1, len(frames) // 50)]:
        pin.forwardKinematics(model, data, q)
        joints.extend(np.array(m.translation) for m in data.oMi)
    pts = np.vstack([ee, *([] if ref is None else [ref]), np.array(joints)])
    return frames, ee, ref, pts


def _animate_arm(
    scene: ArmScene,
    frames: np.ndarray,
    root: meshcat.Visualizer,
    node: meshcat.Visualizer,
    animation: Animation,
) -> None:
    first = scene.placements(frames[0])
    for path, placement in zip(scene.nodes, first, strict=True):
        root[path].set_transform(placement)
    targets = [_relative(root[scene.nodes[j]], root) for j in scene.moving]
    for k, q in enumerate(frames):
        placements = scene.placements(q)
        with animation.at_frame(root, k) as frame:
            for j, target in zip(scene.moving, targets, strict=True):
                frame[target].set_transform(placements[j])


def _own_colors(scene: ArmScene) -> tuple[tuple[float, float, float], ...]:
    """The distinct colors of an arm's visuals, in model order (at most four), for its swatch."""
    colors: list[tuple[float, float, float]] = []
    for color in scene.colors:
        r, g, b = (round(float(c), 3) for c in color)
        if (r, g, b) not in colors:
            colors.append((r, g, b))
    return tuple(colors[:4])


def _relative(vis: meshcat.Visualizer, root: meshcat.Visualizer) -> str:
    """``vis``'s path relative to ``root`` (meshcat's animation paths are relative to it)."""
    entries = vis.path.entries[len(root.path.entries) :]
    return "/".join(entries)


def line(
    vis: meshcat.Visualizer, points: np.ndarray, rgb: Sequence[float], opacity: float = 1.0
) -> None:
    geometry = mg.PointsGeometry(np.asarray(points, dtype=np.float32).T)
    material = mg.LineBasicMaterial(
        color=hex_color(rgb), linewidth=2, opacity=opacity, transparent=opacity < 1.0
    )
    vis.set_object(mg.Line(geometry, material))


def translation(p: Sequence[float] | np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = np.asarray(p, dtype=float)
    return T


def _rotation_x(angle: float) -> np.ndarray:
    T = np.eye(4)
    c, s = np.cos(angle), np.sin(angle)
    T[1:3, 1:3] = [[c, -s], [s, c]]
    return T
