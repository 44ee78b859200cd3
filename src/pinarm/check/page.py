"""The check's HTML page: the arm in 3-D with every link's centre of mass and equivalent inertia
box beside its geometry, the links with findings highlighted.

Built from the viewer code of :mod:`pinarm.viz` (the arm's visuals by
:class:`~pinarm.viz.scene.ArmScene`, the camera, meshcat's viewer inlined by
:func:`~pinarm.viz.html.page`): one self-contained file that works offline, like the recording
pages. The equivalent inertia box of a link is the uniform box with its mass and principal moments
(sides √(6 (I₂ + I₃ − I₁) / m), …), placed at its centre of mass along its principal axes; green
for a link without findings, orange with a warning, red with a failure. The legend lists the
flagged links.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pinocchio as pin

from pinarm.arm import Arm
from pinarm.check.result import CheckReport, Status
from pinarm.check.source import read_facts
from pinarm.viz.camera import FIELD_OF_VIEW_DEG, frame_points
from pinarm.viz.html import LegendEntry, page
from pinarm.viz.recorder import Recorder
from pinarm.viz.scene import ArmScene, hex_color

COLORS: dict[Status, tuple[float, float, float]] = {
    "pass": (0.17, 0.63, 0.17),
    "warn": (1.0, 0.6, 0.0),
    "fail": (0.84, 0.1, 0.1),
}
MAX_LEGEND = 12
"""The most flagged links the legend names (the rest are counted)."""


def link_status(report: CheckReport) -> dict[str, Status]:
    """The worst status of the findings about each element."""
    order = ("pass", "warn", "fail")
    worst: dict[str, Status] = {}
    for c in report.checks:
        if c.element is not None and order.index(c.status) > order.index(
            worst.get(c.element, "pass")
        ):
            worst[c.element] = c.status
    return worst


def box_sides(mass: float, moments: np.ndarray) -> np.ndarray:
    """The sides of the uniform box of ``mass`` [kg] with principal moments ``moments`` [kg·m²]
    (I₁ = m (b² + c²) / 12, …), each ≥ 0 [m]."""
    total = float(np.sum(moments))
    return np.sqrt(np.maximum(6.0 * (total - 2.0 * moments) / mass, 0.0))


def write_page(arm: Arm, report: CheckReport, path: str | os.PathLike[str]) -> Path:
    """Write the page for ``report`` on ``arm`` to ``path`` and return the path."""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(check_page(arm, report), encoding="utf-8")
    return out


def check_page(arm: Arm, report: CheckReport) -> str:
    """The page's HTML."""
    import meshcat
    import meshcat.geometry as mg

    from pinarm.viz import _quiet  # noqa: F401  (first: imports meshcat quietly)

    recorder = Recorder()
    root = meshcat.Visualizer(window=recorder)
    q = arm.neutral()
    scene = ArmScene(arm, root["arm"])
    for node, placement in zip(scene.nodes, scene.placements(q), strict=True):
        root[node].set_transform(placement)
    status = link_status(report)
    facts = read_facts(arm)
    pin.forwardKinematics(arm.model, arm.data, q)
    pin.updateFramePlacements(arm.model, arm.data)
    points = [np.array(m.translation) for m in arm.data.oMi]
    sizes = []
    for lk in facts.links.values() if facts is not None else []:
        if lk.mass <= 0 or (lk.name, pin.FrameType.BODY) not in _bodies(arm):
            continue
        placement = arm.data.oMf[arm.frame_id(lk.name)]
        R = np.asarray(placement.rotation)
        com = R @ lk.com + np.asarray(placement.translation)
        moments, axes = np.linalg.eigh(lk.inertia)
        sides = box_sides(lk.mass, moments)
        color = COLORS[status.get(lk.name, "pass")]
        node = root["check"][lk.name.replace("/", "\u2215")]
        T = np.eye(4)
        T[:3, :3] = R @ axes * np.where(np.linalg.det(axes) < 0, -1, 1)
        T[:3, 3] = com
        node.set_transform(T)
        if sides.max() > 0:
            node["box"].set_object(
                mg.Box(np.maximum(sides, 1e-4).tolist()),
                mg.MeshLambertMaterial(color=hex_color(color), opacity=0.45, transparent=True),
            )
        points.append(com)
        sizes.append(float(sides.max()))
    scale = max(float(np.ptp(np.array(points), axis=0).max()), 0.2)
    for lk in facts.links.values() if facts is not None else []:
        if lk.mass > 0 and (lk.name, pin.FrameType.BODY) in _bodies(arm):
            color = COLORS[status.get(lk.name, "pass")]
            node = root["check"][lk.name.replace("/", "\u2215")]
            node["com"].set_object(
                mg.Sphere(0.015 * scale), mg.MeshLambertMaterial(color=hex_color(color))
            )
    framing = frame_points(np.array(points), margin=1.5)
    shift = np.eye(4)
    shift[:3, 3] = -framing.center
    root.set_transform(shift)
    root["/Grid"].set_property("visible", False)
    root["/Axes"].set_transform(shift)
    camera = root["/Cameras/default/rotated/<object>"]
    camera.set_property("fov", FIELD_OF_VIEW_DEG)
    camera.set_property("position", framing.camera_position())
    legend = [
        LegendEntry(f"{report.arm}: {report.verdict}", COLORS[report.verdict]),
        LegendEntry("dot: centre of mass; box: equivalent inertia box", COLORS["pass"]),
    ]
    flagged = [(n, s) for n, s in status.items() if s != "pass"]
    for name, s in flagged[:MAX_LEGEND]:
        checks = sorted(
            {c.check for c in report.checks if c.element == name and c.status != "pass"}
        )
        legend.append(LegendEntry(f"{s.upper()} {name}: {', '.join(checks)}", COLORS[s]))
    if len(flagged) > MAX_LEGEND:
        legend.append(LegendEntry(f"… and {len(flagged) - MAX_LEGEND} more", COLORS["warn"]))
    return page(recorder.commands(), title=f"pinarm check: {report.arm}", legend=legend)


def _bodies(arm: Arm) -> set[tuple[str, pin.FrameType]]:
    return {(f.name, f.type) for f in arm.model.frames}
