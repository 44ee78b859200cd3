"""record_batch: ghosts that move as Pinocchio says, meshes stored once, honest envelopes."""

from __future__ import annotations

import base64
import json
import struct
import zlib
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import pytest

import pinarm
from pinarm.errors import ConfigurationError
from pinarm.viz import record_batch
from pinarm.viz.batch import STEEL
from pinarm.viz.envelope import CURVE_BUCKETS
from pinarm.viz.panel import BUCKETS
from viz_support import HOSTILE, page_payload, page_player, write_stl

REST = np.array([-np.pi / 2, 0.0])
PICK = np.array([-0.6, 1.2])


def floats(ext: Any) -> np.ndarray:
    return np.frombuffer(ext.data, "<f4").astype(float)


@pytest.fixture(scope="module")
def arm() -> pinarm.Arm:
    return pinarm.load_arm(gravity=9.8)


@pytest.fixture(scope="module")
def batch(arm: pinarm.Arm) -> tuple[Any, list[pinarm.Arm]]:
    """Five SMC rollouts under payloads 0–1 kg, sampled at 300 Hz (a frame every 10 samples)."""
    plants = [arm.with_payload(m) for m in np.linspace(0.0, 1.0, 5)]
    q0 = np.tile(REST, (5, 1)) + np.linspace(-0.1, 0.1, 5)[:, None]
    smc = pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2)
    step = pinarm.Step(PICK, initial=REST)
    result = pinarm.simulate_batch(
        arm, smc, step, 1.0, q0=q0, plants=plants, keep="all", dt=1 / 300, num_threads=1
    )
    return result, plants


def test_every_ghost_moves_as_pinocchio_places_its_visuals(arm: pinarm.Arm, batch: Any) -> None:
    """At every frame each ghost's visual nodes hold Pinocchio's placement oMg of its own
    rollout (16-bit poses: within 1e-4 m and 1e-4 in the rotation matrix)."""
    result, plants = batch
    rec = record_batch(arm, result, plants=plants)
    ghosts = page_player(rec.html())["ghosts"]
    nodes = ghosts["nodes"]
    poses = floats(ghosts["poses"]).reshape(rec.frames, len(nodes) * 7)
    data, gdata = arm.model.createData(), arm.visual_model.createData()
    names = {g.name: i for i, g in enumerate(arm.visual_model.geometryObjects)}
    checked = 0
    for k in range(0, rec.frames, 7):
        for g in range(5):
            pin.forwardKinematics(arm.model, data, result.q[g, 10 * k])
            pin.updateGeometryPlacements(arm.model, data, arm.visual_model, gdata)
            for n, path in enumerate(nodes):
                if path[1] != f"ghost{g}" or path[2:4] != ["arm", "visuals"]:
                    continue
                want = gdata.oMg[names[path[4]]]
                x, y, z, *quat = poses[k, 7 * n : 7 * n + 7]
                np.testing.assert_allclose([x, y, z], want.translation, atol=1e-4)
                w = pin.Quaternion(quat[3], *quat[:3]).normalized().matrix()
                np.testing.assert_allclose(w, want.rotation, atol=1e-4)
                checked += 1
    assert checked >= 5 * 4 * (rec.frames // 7)  # every ghost's moving links


def test_a_payload_is_a_steel_ball_of_its_mass_at_the_tool(arm: pinarm.Arm, batch: Any) -> None:
    """Rollout 4 carries 1 kg: its ghost has a ball of radius (3 m / 4πρ)^(1/3) that follows
    the end-effector frame; rollout 0 (no payload) has none."""
    result, plants = batch
    rec = record_batch(arm, result, plants=plants)
    page = rec.html()
    ghosts = page_player(page)["ghosts"]
    balls = [i for i, p in enumerate(ghosts["nodes"]) if p[2].startswith("payload")]
    assert [ghosts["nodes"][i][1] for i in balls] == ["ghost1", "ghost2", "ghost3", "ghost4"]
    from viz_support import page_commands

    spheres = {
        c["path"]: c["object"]["geometries"][0]["radius"]
        for c in page_commands(page)
        if c["type"] == "set_object" and "payload" in c["path"]
    }
    radius = spheres[f"/meshcat/ghost4/payload {arm.ee_frame}"]
    assert radius == pytest.approx(np.cbrt(3 * 1.0 / (4 * np.pi * STEEL)))
    poses = floats(ghosts["poses"]).reshape(rec.frames, -1)
    data = arm.model.createData()
    fid = arm.model.getFrameId(arm.ee_frame)
    for k in (0, 15, rec.frames - 1):
        pin.framesForwardKinematics(arm.model, data, result.q[4, 10 * k])
        np.testing.assert_allclose(poses[k, 7 * balls[-1] : 7 * balls[-1] + 3],
                                   data.oMf[fid].translation, atol=1e-4)  # fmt: skip


def test_each_mesh_is_stored_once_for_every_ghost(tmp_path: Path) -> None:
    """An STL arm with six ghosts: every ghost's mesh arrays point at the same bytes of the
    payload's buffer, so six ghosts cost the mesh once."""
    write_stl(tmp_path / "tet.stl")
    visual = '<visual><geometry><mesh filename="tet.stl" scale="2 2 2"/></geometry></visual>'
    from viz_support import chain_urdf

    (tmp_path / "arm.urdf").write_text(chain_urdf(["j1", "j2"], visual), encoding="utf-8")
    arm = pinarm.load_arm(tmp_path / "arm.urdf")
    result = pinarm.simulate_batch(
        arm, pinarm.PID(kp=20.0, ki=0.0, kd=4.0), pinarm.Step([0.3, 0.2]), 0.3,
        q0=np.linspace(0, 0.5, 6)[:, None] * np.ones((6, 2)), keep="all",
    )  # fmt: skip
    raw = zlib.decompress(base64.b64decode(page_payload(record_batch(arm, result).html())))
    (n,) = struct.unpack_from("<I", raw)
    doc = json.loads(raw[4 : 4 + n])
    refs: dict[str, set[int]] = {}
    for c in doc["commands"]:
        if c["type"] == "set_object" and c["path"].startswith("/meshcat/ghost"):
            for geometry in c["object"].get("geometries", []):
                if "data" in geometry and "index" in geometry["data"]:
                    ghost = c["path"].split("/")[2]
                    offset = geometry["data"]["attributes"]["position"]["array"]["@"][1]
                    refs.setdefault(ghost, set()).add(offset)
    assert len(refs) == 6 and all(r == refs["ghost0"] for r in refs.values())
    assert len(refs["ghost0"]) == 1  # both links show tet.stl: 12 visuals, one stored mesh


def test_bands_are_the_percentiles_of_the_rollouts_bucket_extremes(
    arm: pinarm.Arm, batch: Any
) -> None:
    """The 5–95 % band of each signal and joint is numpy's percentile, over the rollouts, of each
    rollout's minimum (maximum) over the bucket; the median is that of the middle sample; the
    highlighted curve is the rollout's own min/max per bucket."""
    result, plants = batch
    panel = page_player(record_batch(arm, result, plants=plants).html())["panel"]
    n = result.t.size
    edges = np.linspace(0, n, min(n, BUCKETS) + 1).astype(int)
    e = np.asarray(result.e)
    lo = np.percentile(np.minimum.reduceat(e, edges[:-1], axis=1), 5, axis=0)
    hi = np.percentile(np.maximum.reduceat(e, edges[:-1], axis=1), 95, axis=0)
    mid = np.percentile(e[:, (edges[:-1] + edges[1:] - 1) // 2], 50, axis=0)
    plot = next(p for p in panel["plots"] if p["title"] == "joint error e")
    assert plot["unit"] == "rad"
    for j, band in enumerate(plot["bands"]):
        np.testing.assert_allclose(floats(band["lo"]), lo[:, j], rtol=1e-5, atol=1e-6)
        np.testing.assert_allclose(floats(band["hi"]), hi[:, j], rtol=1e-5, atol=1e-6)
        np.testing.assert_allclose(floats(band["mid"]), mid[:, j], rtol=1e-5, atol=1e-6)
        assert (floats(band["lo"]) <= floats(band["mid"]) + 1e-6).all()
    curves = floats(plot["curves"]).reshape(-1, 5 * 2)
    if n > 2 * CURVE_BUCKETS:  # the curve keeps each bucket's extremes of the rollout itself
        assert curves.shape[0] == 2 * CURVE_BUCKETS
    np.testing.assert_allclose(curves[:, ::2].max(axis=0), e[:, :, 0].max(axis=1), atol=1e-4)
    np.testing.assert_allclose(curves[:, ::2].min(axis=0), e[:, :, 0].min(axis=1), atol=1e-4)


def test_the_list_shows_rows_as_text_and_highlight_picks_the_opaque_one(
    arm: pinarm.Arm, batch: Any
) -> None:
    """Given rows become the list's columns, values as text (a hostile name too); the
    highlighted rollout is the given one."""
    result = batch[0]
    rows = {i: {HOSTILE: f"<b>{i}</b>", "payload [kg]": float(i) / 4} for i in range(5)}
    rec = record_batch(arm, result, rollouts=[0, 2, 4], highlight=2, rows=rows, label=HOSTILE)
    player = page_player(rec.html())
    table = player["table"]
    assert table["columns"] == ["group", "rollout", HOSTILE, "payload [kg]"]
    assert table["rows"][1] == [HOSTILE, "2", "<b>2</b>", "0.5"]
    assert player["ghosts"]["highlight"] == 1 and len(player["ghosts"]["roots"]) == 3
    markup = rec.html().split("<script", 1)[0]
    assert HOSTILE not in markup and "<b>" not in markup  # text in the payload, not in markup


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"rollouts": [7]}, "rollouts: [7] not kept"),
        ({"rollouts": [0, 1, 2], "max_rollouts": 2}, "more than max_rollouts=2"),
        ({"max_rollouts": 0}, "max_rollouts: expected at least 1"),
        ({"highlight": 9}, "highlight: rollout 9 is not kept"),
        ({"plants": []}, "plants: expected one arm per rollout (5), got 0"),
    ],
)
def test_bad_arguments_are_one_clear_line(
    arm: pinarm.Arm, batch: Any, kwargs: dict[str, Any], words: str
) -> None:
    """Each wrong argument is a ConfigurationError naming it and what is expected."""
    with pytest.raises(ConfigurationError) as err:
        record_batch(arm, batch[0], **kwargs)
    assert words in str(err.value) and "\n" not in str(err.value)


def test_not_a_batch_result_is_refused(arm: pinarm.Arm) -> None:
    """A SimulationResult (or anything without the batch's arrays) is named in one line."""
    run = pinarm.simulate(arm, pinarm.ZeroTorque(), None, duration=0.1)
    with pytest.raises(ConfigurationError, match="expected a pinarm BatchResult"):
        record_batch(arm, run)
    with pytest.raises(ConfigurationError, match=r"expected a pinarm\.Arm"):
        record_batch("two_link", run)  # type: ignore[arg-type]


def test_a_failed_rollout_holds_its_last_pose_and_its_curve_stops(arm: pinarm.Arm) -> None:
    """A rollout that blows up is drawn up to its last valid sample: its ghost holds that pose,
    and the page is told when its curve ends."""
    pid = pinarm.PID(kp=[1e6, 1e6], ki=0.0, kd=0.0)
    result = pinarm.simulate_batch(
        arm, pid, pinarm.Step(PICK, initial=REST), 1.0, q0=np.tile(REST, (2, 1)), keep="all",
        gains={"kp": np.array([[1e6, 1e6], [100.0, 100.0]])},
    )  # fmt: skip
    assert not result.success[0] and result.success[1]
    rec = record_batch(arm, result)
    player = page_player(rec.html())
    until = player["panel"]["until"]
    assert until[0] == pytest.approx(result.t[result.n_valid[0] - 1]) and until[1] == 1.0
    nodes = player["ghosts"]["nodes"]
    poses = floats(player["ghosts"]["poses"]).reshape(rec.frames, len(nodes), 7)
    assert np.isfinite(poses).all()
    mine = [i for i, path in enumerate(nodes) if path[1] == "ghost0"]
    after = rec.t0 + np.arange(rec.frames) / rec.fps > until[0] + 1e-9
    assert after.sum() > 10 and np.ptp(poses[after][:, mine], axis=0).max() < 1e-6


def test_a_batch_page_is_not_sent_to_the_live_viewer(arm: pinarm.Arm, batch: Any) -> None:
    """meshcat's live viewer would show the ghosts frozen (their script moves them): refused in
    one line before any server starts."""
    from pinarm.errors import PinarmError
    from pinarm.viz import live

    rec = record_batch(arm, batch[0], rollouts=[0, 1])
    with pytest.raises(PinarmError, match="live viewer does not run") as err:
        live(rec)
    assert "\n" not in str(err.value)
