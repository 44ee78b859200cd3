"""``record_batch``: many rollouts in one page — ghosted arms, envelopes, a rollout list.

The shown rollouts' arms are drawn together, one translucent ghost each and one highlighted
opaque; one play/pause/slider/speed drives them all. Each mesh is stored once: the arm's scene is
built once per group and every ghost's commands are copies of it (the payload's buffer keeps one
copy of every array met twice, see :mod:`pinarm.viz.packing`), and the ghosts are moved by the
page's script from one table of poses (a row per display frame, 16 bits per value, differences
down the rows) instead of one animation track per visual. The plot panel shows, per joint, the
median and the 5–95 % band of e, τ and s over every rollout of the highlighted one's group, with
the highlighted rollout's curve on top; the rollout list (parameters and metrics, as text) picks
the highlighted one. A plant with a payload (:meth:`pinarm.Arm.with_payload`) gets the payload
drawn as what it is: a steel ball of its mass at its frame.

How the page grows (paper's arm, 10 s at 30 frames/s): the viewer (≈ 0.3 MB) once; the meshes
once per group; per ghost 7 numbers per moving visual per frame (less after deflate: smooth
motion) and its curves, e, τ and s per joint, at 2 · :data:`CURVE_BUCKETS` points each — so
linear in rollouts × frames for the poses and in rollouts alone for the curves.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import meshcat
import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
import umsgpack
from scipy.spatial.transform import Rotation

from pinarm.arm import Arm
from pinarm.errors import ConfigurationError
from pinarm.style import RUN_TINTS
from pinarm.viz.build import REFERENCE_COLOR, line, stage, translation
from pinarm.viz.envelope import batch_panel
from pinarm.viz.group import Group, Rollout, rollout_table, rollouts_of
from pinarm.viz.html import LegendEntry
from pinarm.viz.packing import Quantised
from pinarm.viz.recorder import Recorder
from pinarm.viz.recording import Recording
from pinarm.viz.sampling import check_rate, frame_times
from pinarm.viz.scene import ArmScene, hex_color

if TYPE_CHECKING:
    from pinarm.simulation.result import BatchResult

GHOST_OPACITY = 0.22
"""The opacity of a ghost that is not highlighted (the highlighted one is opaque)."""
STEEL = 7850.0
"""The density a payload ball is drawn with [kg/m³]: 1 kg is a ball of 3.1 cm radius."""
PAYLOAD_COLOR = (0.35, 0.35, 0.38)


def record_batch(
    arm: Arm,
    batch_result: BatchResult,
    *,
    rollouts: Sequence[int] | None = None,
    highlight: int | None = None,
    max_rollouts: int = 64,
    plants: Sequence[Arm] | None = None,
    rows: Mapping[int, Mapping[str, Any]] | None = None,
    fps: float = 30.0,
    speed: float = 1.0,
    title: str | None = None,
    label: str | None = None,
) -> Recording:
    """One page of many rollouts: ghosted arms, envelopes of e, τ, s and a clickable list.

    Args:
        arm: the arm the rollouts ran on (its visual geometry; every rollout's kinematics).
        batch_result: a :class:`~pinarm.simulation.BatchResult` (``pinarm.simulate_batch``).
        rollouts: the rollout numbers to draw as ghosts (``batch_result.indices``); default up to
            ``max_rollouts`` of the kept ones, evenly spread.
        highlight: the rollout drawn opaque first (default the first shown); the page's list
            and ``window.pinarm.highlight(k)`` change it.
        max_rollouts: the most ghosts a page may hold.
        plants: the plant of every rollout (one per rollout of the batch), as given to
            ``simulate_batch``: a payload is drawn as a ball of its mass at its frame.
        rows: what the list shows of a rollout, by rollout number: column → value (e.g. a
            sweep's parameters and metrics); default its outcome.
        fps, speed: the display rate [frames/s] (30–60) and simulated seconds per displayed one.
        title: the page title (default ``"pinarm: <arm>, N rollouts"``).
        label: the group's name (default the batch's controller).

    Returns:
        The :class:`~pinarm.viz.Recording`; ``.save("batch.html")`` writes the page.
    """
    if not isinstance(arm, Arm):
        raise ConfigurationError(
            f"arm: expected a pinarm.Arm (see pinarm.load_arm), got {type(arm).__name__}"
        )
    every = rollouts_of(batch_result)
    if not every:
        raise ConfigurationError("batch_result: keeps no trajectory (simulate_batch keep=...)")
    numbers = [r.index for r in every]
    if rollouts is None:
        count = min(len(every), _limit(max_rollouts))
        shown = sorted({int(i) for i in np.linspace(0, len(every) - 1, count).round()})
    else:
        wanted = [int(i) for i in rollouts]
        missing = [i for i in wanted if i not in numbers]
        if missing:
            raise ConfigurationError(
                f"rollouts: {missing[:5]} not kept in this batch (kept: {_some(numbers)}); pass "
                "keep= to simulate_batch"
            )
        if len(wanted) > _limit(max_rollouts):
            raise ConfigurationError(
                f"rollouts: {len(wanted)} given, more than max_rollouts={max_rollouts}; pick "
                "fewer or raise max_rollouts"
            )
        shown = [numbers.index(i) for i in dict.fromkeys(wanted)]
    if plants is not None and len(plants) != len(batch_result.success):
        raise ConfigurationError(
            f"plants: expected one arm per rollout ({len(batch_result.success)}), got {len(plants)}"
        )
    first = shown[0] if highlight is None else _position(numbers, highlight, "highlight")
    if first not in shown:
        shown = [first, *shown][: _limit(max_rollouts)]
    table = [dict(rows[r.index]) if rows and r.index in rows else _outcome(r) for r in every]
    group = Group(
        label or str(getattr(batch_result, "controller", "") or "rollouts"), RUN_TINTS[0],
        every, shown, None if plants is None else [plants[r.index] for r in every], table,
    )  # fmt: skip
    name = title or f"pinarm: {arm.name}, {len(every)} rollouts"
    return record_groups(arm, [group], highlight=(0, first), fps=fps, speed=speed, title=name)


def _limit(max_rollouts: int) -> int:
    n = int(max_rollouts)
    if n < 1:
        raise ConfigurationError(f"max_rollouts: expected at least 1, got {max_rollouts!r}")
    return n


def _some(numbers: Sequence[int]) -> str:
    return ", ".join(map(str, numbers[:8])) + (
        f" … and {len(numbers) - 8} more" if len(numbers) > 8 else ""
    )


def _position(numbers: Sequence[int], k: int, what: str) -> int:
    if int(k) not in numbers:
        raise ConfigurationError(
            f"{what}: rollout {k} is not kept in this batch (kept: {_some(numbers)})"
        )
    return list(numbers).index(int(k))


def _outcome(r: Rollout) -> dict[str, Any]:
    return {"finished": r.success, "|e| at the end": float(np.abs(r.e[r.n_valid - 1]).max())}


def record_groups(
    arm: Arm,
    groups: Sequence[Group],
    *,
    highlight: tuple[int, int] = (0, 0),
    fps: float = 30.0,
    speed: float = 1.0,
    title: str = "pinarm",
) -> Recording:
    """The page of :func:`record_batch` for several groups (a sweep's controllers) at once.

    Args:
        arm: the arm every rollout ran on.
        groups: the groups, each with its shown rollouts.
        highlight: (group, position in its rollouts) of the rollout drawn opaque first.
        fps, speed, title: as for :func:`record_batch`.
    """
    fps, speed = check_rate(fps, speed)
    t0 = min(float(r.t[0]) for g in groups for r in g.rollouts)
    t1 = max(float(r.t[-1]) for g in groups for r in g.rollouts)
    times = frame_times(t0, t1, fps, speed)
    recorder = Recorder()
    root = meshcat.Visualizer(window=recorder)
    data = arm.model.createData()
    nodes: list[list[str]] = []
    poses: list[np.ndarray] = []
    ghosts: list[dict[str, Any]] = []
    cloud: list[np.ndarray] = []
    legend = []
    for gi, group in enumerate(groups):
        proto = ArmScene(arm, root["proto"], tint=group.color)
        copies = [c for c in recorder.commands() if c.path.startswith("/meshcat/proto/")]
        root["proto"].delete()
        for pos in group.shown:
            r = group.rollouts[pos]
            name = f"ghost{len(ghosts)}"
            for c in copies:
                recorder.send(_Copy(c.data, "/meshcat/proto/", f"/meshcat/{name}/"))
            frames = _frames(arm, r, times)
            placements = [proto.placements(q) for q in frames]
            for j, path in enumerate(proto.nodes):
                mine = path.replace("/meshcat/proto/", f"/meshcat/{name}/", 1)
                if j in proto.moving:
                    nodes.append(_segments(mine))
                    poses.append(_poses(np.array([p[j] for p in placements])))
                else:
                    root[mine].set_transform(placements[0][j])
            ee = np.array([arm.end_effector_position(q) for q in frames])
            line(root[name]["ee_path"], ee, group.color)
            ref = np.array([arm.end_effector_position(q) for q in _frames(arm, r, times, True)])
            line(root[name]["reference/path"], ref, REFERENCE_COLOR, opacity=0.7)
            marker = root[name]["reference/marker"]
            marker.set_object(mg.Sphere(0.025), mg.MeshLambertMaterial(
                color=hex_color(REFERENCE_COLOR), opacity=0.6, transparent=True))  # fmt: skip
            nodes.append(_segments(marker.path.lower()))
            poses.append(_poses(np.array([translation(p) for p in ref])))
            plant = group.plants[pos] if group.plants is not None else None
            for frame_name, mass in _payloads(plant):
                ball = root[name][f"payload {frame_name}"]
                radius = float(np.cbrt(3 * mass / (4 * np.pi * STEEL)))
                ball.set_object(mg.Sphere(radius), mg.MeshLambertMaterial(
                    color=hex_color(PAYLOAD_COLOR)))  # fmt: skip
                fid = arm.model.getFrameId(frame_name)
                oMf = []
                for q in frames:
                    pin.framesForwardKinematics(arm.model, data, q)
                    oMf.append(np.array(data.oMf[fid].homogeneous))
                nodes.append(_segments(ball.path.lower()))
                poses.append(_poses(np.array(oMf)))
            cloud += [ee, ref, _joint_points(arm, data, frames)]
            ghosts.append({"group": gi, "rollout": r.index, "position": pos,
                           "until": float(r.t[max(r.n_valid - 1, 0)])})  # fmt: skip
        legend.append(LegendEntry(f"{group.label}: {len(group.shown)} of {len(group.rollouts)} "
                                  "rollouts shown", group.color, proto.skipped))  # fmt: skip
    stage(root, np.vstack(cloud), panel=True, behind=0.3, axes=True)
    ghost_of = _ghost_index(groups, highlight)
    player = {
        "paths": [["meshcat", f"ghost{g}", "ee_path", "<object>"] for g in range(len(ghosts))],
        "ghosts": {
            "roots": [["meshcat", f"ghost{g}"] for g in range(len(ghosts))],
            "nodes": nodes, "poses": Quantised(np.hstack(poses)), "opacity": GHOST_OPACITY,
            "list": ghosts, "highlight": ghost_of,
            "only": [[["meshcat", f"ghost{g}", p] for p in ("ee_path", "reference")]
                     for g in range(len(ghosts))],
        },
        "table": rollout_table(groups),
    }  # fmt: skip
    return Recording(
        commands=tuple(recorder.commands()), fps=fps, speed=speed, t0=t0, t1=t1,
        frames=len(times), title=title, legend=tuple(legend), reference_color=REFERENCE_COLOR,
        panel=batch_panel(arm, groups, ghosts, t0, t1), player=player,
    )  # fmt: skip


class _Copy:
    """A recorded command again, at another path (what ``Recorder.send`` takes)."""

    def __init__(self, data: bytes, old: str, new: str) -> None:
        self.data, self.old, self.new = data, old, new

    def lower(self) -> dict[str, Any]:
        lowered: dict[str, Any] = umsgpack.unpackb(self.data)
        lowered["path"] = str(lowered["path"]).replace(self.old, self.new, 1)
        return lowered


def _segments(path: str) -> list[str]:
    return [p for p in path.split("/") if p]


def _poses(T: np.ndarray) -> np.ndarray:
    """(F, 4, 4) placements → (F, 7): x, y, z and three.js's quaternion (x, y, z, w), its sign
    kept continuous from frame to frame (so the 16-bit differences stay small)."""
    quat = Rotation.from_matrix(T[:, :3, :3]).as_quat()
    flip = np.cumprod(np.where(np.sum(quat[1:] * quat[:-1], axis=1) < 0, -1.0, 1.0))
    quat[1:] *= flip[:, None]
    return np.column_stack([T[:, :3, 3], quat])


def _frames(arm: Arm, r: Rollout, times: np.ndarray, reference: bool = False) -> np.ndarray:
    """The configurations (F, nq) at the display ``times``: joint coordinates interpolated
    linearly between samples (held after the last valid one), then made configurations."""
    n = max(r.n_valid, 1)
    q = (r.q_ref if reference else r.q)[:n]
    t = r.t[:n]
    rows = np.column_stack([np.interp(times, t, q[:, j]) for j in range(q.shape[1])])
    return np.array([arm.configuration(row) for row in rows]).reshape(len(times), arm.nq)


def _payloads(plant: Arm | None) -> list[tuple[str, float]]:
    """The payloads a plant carries, as (frame, mass [kg]) from its ``link_masses``."""
    if plant is None:
        return []
    prefix = "payload at "
    return [(k[len(prefix) :], float(m)) for k, m in plant.link_masses.items()
            if k.startswith(prefix) and m > 0]  # fmt: skip


def _joint_points(arm: Arm, data: pin.Data, frames: np.ndarray) -> np.ndarray:
    out: list[np.ndarray] = []
    for q in frames[:: max(1, len(frames) // 20)]:
        pin.forwardKinematics(arm.model, data, q)
        out.extend(np.array(m.translation) for m in data.oMi)
    return np.array(out)


def _ghost_index(groups: Sequence[Group], highlight: tuple[int, int]) -> int:
    g = 0
    for gi, group in enumerate(groups):
        for pos in group.shown:
            if (gi, pos) == tuple(highlight):
                return g
            g += 1
    return 0
