"""Recordings: poses equal Pinocchio's, the time base, the reference, size, names and the page."""

from __future__ import annotations

import html.parser
import re
import subprocess
import sys
from importlib import metadata
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest
from pinocchio.visualize.meshcat_visualizer import applyScalingOnHomegeneousTransform

import pinarm
import pinarm.viz as viz
from pinarm.errors import ConfigurationError, PinarmError, ShapeError
from pinarm.viz.html import MESHCAT_VERSION
from pinarm.viz.scene import node_name
from viz_support import (
    HOSTILE,
    SPHERE,
    assert_self_contained,
    by_type,
    chain_urdf,
    page_commands,
    pose,
    recorded_commands,
    tracks,
    transform,
    write_stl,
)

VISUALS = "/meshcat/run0/arm/visuals/"


@pytest.fixture(scope="module")
def arm() -> pinarm.Arm:
    return pinarm.load_arm(gravity=9.8)


def swing(t: np.ndarray) -> np.ndarray:
    return np.stack([0.8 * np.sin(0.6 * t), 1.2 * np.sin(0.9 * t) + 0.3], axis=1)


def oMg(arm: pinarm.Arm, q: np.ndarray) -> list[np.ndarray]:
    data = arm.model.createData()
    gdata = arm.visual_model.createData()
    pin.forwardKinematics(arm.model, data, q)
    pin.updateGeometryPlacements(arm.model, data, arm.visual_model, gdata)
    return [np.array(m.homogeneous) for m in gdata.oMg]


def test_every_name_in_viz_all_exists() -> None:
    """Every name in ``pinarm.viz.__all__`` exists, and the list is sorted."""
    for name in viz.__all__:
        assert hasattr(viz, name), name
    assert list(viz.__all__) == sorted(viz.__all__)


def test_animated_poses_equal_pinocchio_geometry_placements(arm: pinarm.Arm) -> None:
    """Every visual's recorded pose at every frame equals updateGeometryPlacements (≤ 1e-6)."""
    t = np.arange(0, 61) / 30.0
    q = swing(t)
    cmds = page_commands(viz.record(arm, t, q).html())
    clips = tracks(cmds)
    geoms = arm.visual_model.geometryObjects
    moving = [i for i, g in enumerate(geoms) if g.parentJoint != 0]
    assert {VISUALS + node_name(geoms[i].name) for i in moving} == set(clips) - {
        "/meshcat/run0/reference/marker"
    }
    for k in (0, 17, 60):
        expected = oMg(arm, q[k])
        for i in moving:
            got = pose(clips[VISUALS + node_name(geoms[i].name)], k)
            np.testing.assert_allclose(got, expected[i], atol=1e-6)
    for i, g in enumerate(geoms):
        if g.parentJoint == 0:
            np.testing.assert_allclose(
                transform(cmds, VISUALS + node_name(g.name)), expected[i], atol=1e-9
            )


def test_scaled_mesh_sits_where_pinocchio_puts_it(tmp_path: Path) -> None:
    """A mesh with scale != 1: the sent vertices under node pose × fixed child are the STL file's
    corners under oMg · diag(scale), and the node's rotation is unscaled."""
    stl = write_stl(tmp_path / "tet.stl")
    corners = np.array([[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.1]])  # write_stl's
    visual = (
        '<visual><origin xyz="0.3 0.1 -0.05" rpy="0.4 0.2 0.1"/>'
        f'<geometry><mesh filename="{stl}" scale="2 0.5 3"/></geometry></visual>'
    )
    urdf = tmp_path / "scaled.urdf"
    urdf.write_text(chain_urdf(["link1", "link2"], visual, axis="0.3 -1 0.2"))
    arm = pinarm.load_arm(urdf)
    t = np.array([0.0, 1.0])
    q = np.array([[0.3, -0.5], [1.4, 0.9]])
    cmds = page_commands(viz.record(arm, t, q).html())
    clips = tracks(cmds)
    expected = oMg(arm, q[-1])
    for i, g in enumerate(arm.visual_model.geometryObjects):
        assert np.allclose(g.meshScale, [2, 0.5, 3])
        node = VISUALS + node_name(g.name)
        T = pose(clips[node], 30)
        np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-9)
        S = transform(cmds, node + "/geometry")
        (obj,) = [c for c in by_type(cmds, "set_object") if c["path"] == node + "/geometry"]
        position = obj["object"]["geometries"][0]["data"]["attributes"]["position"]
        sent = np.frombuffer(position["array"].data, dtype=np.float32).reshape(-1, 3)
        drawn = (T @ S @ np.c_[sent, np.ones(len(sent))].T).T[:, :3]
        pinocchio_matrix = applyScalingOnHomegeneousTransform(expected[i], g.meshScale)
        want = (pinocchio_matrix @ np.c_[corners, np.ones(4)].T).T[:, :3]
        assert len(drawn) == 4
        for p in want:
            assert np.linalg.norm(drawn - p, axis=1).min() < 1e-6


def test_frames_follow_the_time_base_with_a_speed_factor(arm: pinarm.Arm) -> None:
    """Frames are fps apart in display time and show t0 + speed·k/fps of the simulation."""
    t = np.sort(np.random.default_rng(3).uniform(0.5, 4.5, 97))
    t[0], t[-1] = 0.5, 4.5
    a, b = np.array([0.2, -0.4]), np.array([0.3, 0.25])
    q = a + np.outer(t, b)
    rec = viz.record(arm, t, q, fps=48, speed=2.0)
    assert rec.duration == pytest.approx((4.5 - 0.5) / 2.0)
    assert rec.frames == 4 * 48 / 2 + 1
    clips = tracks(recorded_commands(rec))
    clip = clips[VISUALS + node_name("link2_1")]
    assert clip["fps"] == 48
    assert [k for k, _ in clip[".position"]] == list(range(rec.frames))
    for k in (0, 13, 50, rec.frames - 1):
        t_sim = 0.5 + 2.0 * k / 48
        tip = arm.frame_position(a + b * t_sim, "link2")
        link2 = pose(clip, k) @ np.linalg.inv(
            arm.visual_model.geometryObjects[5].placement.homogeneous
        )
        np.testing.assert_allclose(link2[:3, 3], tip, atol=1e-9)


def test_continuous_joint_is_interpolated_on_the_circle(tmp_path: Path) -> None:
    """A continuous joint (nq = 2, nv = 1) at a quarter of the way from 0 to 120° is at 30°."""
    urdf = tmp_path / "wheel.urdf"
    urdf.write_text(chain_urdf(["wheel"], SPHERE, kind="continuous", axis="0 0 1"))
    arm = pinarm.load_arm(urdf)
    assert (arm.nq, arm.nv) == (2, 1)
    c, s = np.cos(np.deg2rad(120)), np.sin(np.deg2rad(120))
    rec = viz.record(arm, [0.0, 0.4], [[1.0, 0.0], [c, s]])
    clip = tracks(recorded_commands(rec))[VISUALS + node_name("wheel_0")]
    R = pose(clip, 3)[:3, :3]
    assert np.degrees(np.arctan2(R[1, 0], R[0, 0])) == pytest.approx(30.0, abs=1e-6)


def test_reference_marker_and_paths_follow_forward_kinematics(arm: pinarm.Arm) -> None:
    """The marker sits at the desired end-effector position; the lines trace both paths."""
    t = np.arange(0, 31) / 30.0
    q, q_ref = swing(t), swing(t + 0.5)
    result = SimpleNamespace(t=t, q=q, q_ref=q_ref, controller="smc")
    rec = viz.record(arm, result)
    assert rec.legend[0].label == "two_link: smc"
    cmds = page_commands(rec.html())
    marker = tracks(cmds)["/meshcat/run0/reference/marker"]
    for k in (0, 9, 30):
        np.testing.assert_allclose(
            pose(marker, k)[:3, 3], arm.end_effector_position(q_ref[k]), atol=1e-9
        )
    lines = {
        c["path"]: c["object"] for c in by_type(cmds, "set_object") if "Line" in str(c["object"])
    }
    for path, qs in (("/meshcat/run0/ee_path", q), ("/meshcat/run0/reference/path", q_ref)):
        geometry = lines[path]["geometries"][0]["data"]["attributes"]["position"]
        xyz = np.frombuffer(geometry["array"].data, dtype=np.float32).reshape(-1, 3)
        np.testing.assert_allclose(xyz, [arm.end_effector_position(x) for x in qs], atol=1e-6)
    no_ref = page_commands(viz.record(arm, result, reference=False).html())
    assert not [c for c in no_ref if "reference" in c["path"]]


def test_comparison_colors_tint_each_run(arm: pinarm.Arm) -> None:
    """Given colors become each run's legend color, path color and the dominant share of its
    visuals' colors; a wrong number of colors is refused."""
    t = np.linspace(0, 1, 11)
    run = SimpleNamespace(t=t, q=swing(t))
    colors = [(0.8, 0.1, 0.1), (0.1, 0.2, 0.9)]
    rec = viz.record_comparison([(arm, run, "a"), (arm, run, "b")], colors=colors)
    assert [e.color for e in rec.legend] == colors
    cmds = page_commands(rec.html())
    objects = {c["path"]: c["object"] for c in by_type(cmds, "set_object")}
    for i, rgb in enumerate(colors):
        hex_rgb = int("".join(f"{round(255 * c):02x}" for c in rgb), 16)
        assert objects[f"/meshcat/run{i}/ee_path"]["materials"][0]["color"] == hex_rgb
        for g in arm.visual_model.geometryObjects:
            node = f"/meshcat/run{i}/arm/visuals/{node_name(g.name)}/geometry"
            got = objects[node]["materials"][0]["color"]
            shown = np.array([(got >> 16) & 255, (got >> 8) & 255, got & 255]) / 255
            np.testing.assert_allclose(
                shown, 0.2 * g.meshColor[:3] + 0.8 * np.array(rgb), atol=1 / 255
            )
    with pytest.raises(ShapeError, match=r"colors: expected shape \(2, 3\), got \(1, 3\)"):
        viz.record_comparison([(arm, run, "a"), (arm, run, "b")], colors=colors[:1])


def test_ten_seconds_of_the_paper_arm_stay_under_two_megabytes(
    arm: pinarm.Arm, tmp_path: Path
) -> None:
    """A 10 s recording of the paper's arm at 60 fps, comparison of two runs, is under 2 MB."""
    t = np.linspace(0, 10, 10001)
    one = SimpleNamespace(t=t, q=swing(t), q_ref=swing(t + 0.1))
    two = SimpleNamespace(t=t, q=swing(t) + 0.05, q_ref=swing(t + 0.1))
    single = viz.record(arm, one).save(tmp_path / "one.html")
    both = viz.record_comparison([(arm, one, "PID"), (arm, two, "SMC")], fps=60).save(
        tmp_path / "two.html"
    )
    assert single.stat().st_size < 2_000_000
    assert both.stat().st_size < 2_000_000


def test_page_embeds_meshcat_0_3_2_viewer_and_fetches_nothing(arm: pinarm.Arm) -> None:
    """The inlined script is meshcat 0.3.2's installed bundle; nothing else names a URL."""
    assert metadata.version("meshcat") == MESHCAT_VERSION == "0.3.2"
    page = viz.record(arm, [0.0, 1.0], [[0.0, 0.0], [1.0, 1.0]]).html()
    assert_self_contained(page)


def test_ur5_meshes_are_split_by_material_with_pinocchios_triangles_and_vertices() -> None:
    """UR5 (.dae, several materials per file): each visual's node holds one mesh per color; the
    parts together have Pinocchio's triangle count and exactly Pinocchio's vertex positions
    (assimp and pycollada read the same file), in the files' colors; no collision geometry."""
    from scipy.spatial import cKDTree

    ur5 = pinarm.load_arm("ur5")
    cmds = page_commands(viz.record(ur5, [0.0, 0.1], np.zeros((2, 6))).html())
    objects = [c for c in by_type(cmds, "set_object") if c["path"].startswith(VISUALS)]
    colors = set()
    for g in ur5.visual_model.geometryObjects:
        prefix = VISUALS + node_name(g.name) + "/geometry/material"
        parts = [c for c in objects if c["path"].startswith(prefix)]
        assert parts, g.name
        triangles, points = 0, []
        for c in parts:
            data = c["object"]["geometries"][0]["data"]
            xyz = np.frombuffer(data["attributes"]["position"]["array"].data, "<f4").reshape(-1, 3)
            faces = np.frombuffer(data["index"]["array"].data, "<u4").reshape(-1, 3)
            assert faces.max() < len(xyz) and len(np.unique(faces)) == len(xyz)
            triangles += len(faces)
            points.append(xyz)
            colors.add(c["object"]["materials"][0]["color"])
        assert triangles == g.geometry.num_tris, g.name
        ours, theirs = np.vstack(points), np.asarray(g.geometry.vertices())
        for a, b in ((ours, theirs), (theirs, ours)):
            assert cKDTree(b).query(a)[0].max() < 1e-5, g.name  # 16-bit quantised: ≤ 4 µm
    assert len(colors) >= 4  # UR5's grays, black and blue
    assert len(objects) == sum(1 for c in objects if "/geometry/material" in c["path"])
    assert not [c for c in cmds if "collision" in c["path"] and c["type"] != "set_property"]


def test_urdf_names_are_data_not_markup_or_paths(tmp_path: Path) -> None:
    """Hostile and slashed link names: one node each, their decoded names intact, no raw markup."""
    names = [HOSTILE, "a/b", "a//b", "a", "/", "%2F", "\u2215", "%25"]
    urdf = tmp_path / "names.urdf"
    urdf.write_text(chain_urdf(names, SPHERE))
    arm = pinarm.load_arm(urdf)
    rec = viz.record(arm, [0.0, 1.0], np.zeros((2, len(names))), label=HOSTILE, title=HOSTILE)
    page = rec.html()
    assert "<script>window.__pwned" not in page
    assert page.count("&lt;/script&gt;&lt;script&gt;window.__pwned") == 3
    cmds = page_commands(page)
    paths = [c["path"] for c in by_type(cmds, "set_object") if c["path"].startswith(VISUALS)]
    segments = [p[len(VISUALS) :].split("/") for p in paths]
    assert all(len(s) == 2 and s[1] == "geometry" for s in segments)
    decoded = {
        s[0].replace("\u2215", "/").replace("%E2%88%95", "\u2215").replace("%25", "%")
        for s in segments
    }
    assert decoded == {f"{n}_0" for n in names}


class _Iframe(html.parser.HTMLParser):
    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag == "iframe":
            self.srcdoc = dict(attrs)["srcdoc"]


def test_jupyter_iframe_srcdoc_is_the_page_escaped(
    arm: pinarm.Arm, monkeypatch: pytest.MonkeyPatch
) -> None:
    """show() displays an iframe whose srcdoc attribute parses back to exactly the page."""
    rec = viz.record(arm, [0.0, 1.0], [[0.0, 0.0], [1.0, 1.0]], title=f'"{HOSTILE}&amp;')
    shown = []
    monkeypatch.setattr("IPython.display.display", shown.append)
    monkeypatch.setattr("pinarm.viz.jupyter.in_kernel", lambda: True)
    assert viz.show(rec) is None
    (obj,) = shown
    parser = _Iframe()
    parser.feed(obj.data)
    nonce = re.compile(r"nonce-?[A-Za-z0-9_-]+|nonce=\"[A-Za-z0-9_-]+")
    assert nonce.sub("N", parser.srcdoc) == nonce.sub("N", rec.html())
    assert rec._repr_html_().startswith("<iframe srcdoc=")


def test_camera_looks_at_the_paper_arm_plane(arm: pinarm.Arm) -> None:
    """For the planar arm the camera looks along +y at the center of what moves."""
    t = np.linspace(0, 2, 61)
    cmds = page_commands(viz.record(arm, t, swing(t)).html())
    (cam,) = [c for c in cmds if c["type"] == "set_property" and c["property"] == "position"]
    x, y, z = cam["value"]
    assert cam["path"] == "/Cameras/default/rotated/<object>"
    assert x == pytest.approx(0.0, abs=1e-12) and y == pytest.approx(0.0, abs=1e-12) and z > 1.0
    shift = transform(cmds, "/meshcat")[:3, 3]
    ee = np.array([arm.end_effector_position(q) for q in swing(t)])
    assert np.all(ee.min(axis=0)[[0, 2]] <= -shift[[0, 2]]) and np.all(
        -shift[[0, 2]] <= ee.max(axis=0)[[0, 2]]
    )


def test_bad_inputs_raise_clear_errors(arm: pinarm.Arm) -> None:
    """Out-of-range fps, wrong shapes and unordered times are refused with the reason."""
    t = np.linspace(0, 1, 5)
    q = np.zeros((5, 2))
    with pytest.raises(ConfigurationError, match="fps: expected a display rate from 30 to 60"):
        viz.record(arm, t, q, fps=10)
    with pytest.raises(ConfigurationError, match="speed"):
        viz.record(arm, t, q, speed=0)
    with pytest.raises(ShapeError, match=r"q: expected shape \(5, 2\), got \(5, 3\)"):
        viz.record(arm, t, np.zeros((5, 3)))
    with pytest.raises(ConfigurationError, match="strictly increasing"):
        viz.record(arm, t[::-1], q)
    with pytest.raises(ConfigurationError, match="q: required"):
        viz.record(arm, t)


def test_show_outside_a_kernel_says_to_save(arm: pinarm.Arm) -> None:
    """In a plain Python process (no Jupyter kernel), show() raises a PinarmError that points to
    rec.save, and displays nothing."""
    rec = viz.record(arm, [0.0, 1.0], [[0.0, 0.0], [1.0, 1.0]])
    with pytest.raises(PinarmError, match=r"no Jupyter kernel.*rec\.save\('run\.html'\)"):
        viz.show(rec)


def test_show_in_a_terminal_ipython_says_to_save(arm: pinarm.Arm) -> None:
    """In a terminal IPython shell (it has no kernel to display HTML), show() raises the same
    PinarmError instead of printing '<IPython.core.display.HTML object>'."""
    code = (
        "import pinarm, pinarm.viz as viz\n"
        "rec = viz.record(pinarm.load_arm(), [0.0, 1.0], [[0.0, 0.0], [1.0, 1.0]])\n"
        "try:\n    viz.show(rec)\nexcept pinarm.PinarmError as e:\n    print('RAISED', e)\n"
    )
    done = subprocess.run(
        [sys.executable, "-m", "IPython", "--quick", "--no-banner", "--colors=NoColor", "-c", code],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert "RAISED pinarm.viz.show: no Jupyter kernel" in done.stdout, done.stdout + done.stderr
    assert "IPython.core.display.HTML object" not in done.stdout
