"""The pages in a real browser: headless Chromium (Debian's), driven by playwright, from file://."""

from __future__ import annotations

import io
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import pytest

import pinarm
import pinarm.viz as viz
from pinarm.viz.html import iframe
from pinarm.viz.scene import node_name
from pinarm.viz.video import CHROMIUM_ARGS, wait_until
from viz_support import HOSTILE, SPHERE, chain_urdf, write_stl

CHROMIUM = Path("/usr/bin/chromium")
ARGS = [*CHROMIUM_ARGS, "--disable-quic"]
SIZE = {"width": 960, "height": 600}

sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed")
pytestmark = pytest.mark.skipif(
    not CHROMIUM.exists(), reason="no /usr/bin/chromium (apt-get install chromium); CI installs it"
)

# Pose of a scene node relative to a run's root node, and the pixel a point of that run projects to.
READ = """([run, nodes, point]) => {
  const T = MeshCat.THREE;
  viewer.scene.updateMatrixWorld(true);
  const root = viewer.scene_tree.find(run).object;
  const inv = new T.Matrix4().copy(root.matrixWorld).invert();
  const poses = nodes.map(p => new T.Matrix4().multiplyMatrices(inv, viewer.scene_tree.find(p).object.matrixWorld).elements);
  const v = new T.Vector3(...point).applyMatrix4(root.matrixWorld).project(viewer.camera);
  const c = viewer.renderer.domElement;
  return {poses, pixel: [(v.x + 1) / 2 * c.clientWidth, (1 - v.y) / 2 * c.clientHeight]};
}"""
FRAME = "() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))"


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS, headless=True)
        yield b
        b.close()


@pytest.fixture
def page(browser: Any) -> Iterator[Any]:
    pg = browser.new_page(viewport=SIZE)
    pg.events = {"dialog": [], "error": []}
    pg.on("dialog", lambda d: (pg.events["dialog"].append(d.message), d.dismiss()))
    pg.on("pageerror", lambda e: pg.events["error"].append(str(e)))
    yield pg
    pg.close()


def open_page(page: Any, path: Path) -> None:
    page.goto(path.as_uri())
    wait_until(page, "window.pinarm && window.pinarm.ready", 60)
    page.evaluate(
        "() => { viewer.gui.close(); document.getElementById('pinarm-legend').style.display = 'none'; }"
    )


def seek(page: Any, time: float) -> np.ndarray:
    """Seek to a display time [s] through the page's contract, wait for a drawn frame; return the
    screenshot (RGB)."""
    from PIL import Image

    page.evaluate(f"() => window.pinarm.seek(window.pinarm.t0 + window.pinarm.speed * {time})")
    page.evaluate(FRAME)
    return np.asarray(Image.open(io.BytesIO(page.screenshot())).convert("RGB")).astype(int)


def split(path: str) -> list[str]:
    return [s for s in path.split("/") if s]


def column_major(elements: list[float]) -> np.ndarray:
    return np.array(elements).reshape(4, 4).T


def is_orange(rgb: np.ndarray) -> bool:
    """The end-effector sphere's orange (0.95, 0.55, 0.15), lit: not the red path, blue links or
    gray background."""
    r, g, b = rgb
    return bool(r > 150 and 70 < g < r - 30 and b < g - 40)


def test_paper_arm_plays_moves_and_matches_forward_kinematics(page: Any, tmp_path: Path) -> None:
    """Seeked to two times: the canvas is drawn, the arm moved, every visual's world pose equals
    Pinocchio's (float32), and the end-effector sphere is drawn where FK projects."""
    arm = pinarm.load_arm(gravity=9.8)
    t = np.arange(0, 61) / 30.0
    q = np.stack([0.9 * np.sin(1.5 * t), 1.3 * np.sin(2.0 * t) + 0.2], axis=1)
    rec = viz.record(arm, t, q, reference=False)
    open_page(page, rec.save(tmp_path / "paper.html"))
    data, gdata = arm.model.createData(), arm.visual_model.createData()
    geoms = arm.visual_model.geometryObjects
    nodes = [split("/meshcat/run0/arm/visuals/" + node_name(g.name)) for g in geoms]
    shots, pixels = [], []
    for k in (6, 45):
        shot = seek(page, k / 30.0)
        ee = arm.end_effector_position(q[k])
        got = page.evaluate(READ, [["meshcat", "run0"], nodes, ee.tolist()])
        pin.forwardKinematics(arm.model, data, q[k])
        pin.updateGeometryPlacements(arm.model, data, arm.visual_model, gdata)
        for elements, placement in zip(got["poses"], gdata.oMg, strict=True):
            np.testing.assert_allclose(column_major(elements), placement.homogeneous, atol=1e-5)
        u, v = (round(c) for c in got["pixel"])
        assert is_orange(shot[v, u]), f"no end-effector sphere at pixel {(u, v)}: {shot[v, u]}"
        shots.append(shot)
        pixels.append((u, v))
    assert all(len(np.unique(s.reshape(-1, 3), axis=0)) > 200 for s in shots)
    assert np.abs(shots[0] - shots[1]).sum(axis=2).astype(bool).mean() > 0.01
    (u0, v0), (u1, v1) = pixels
    assert np.hypot(u1 - u0, v1 - v0) > 40 and not is_orange(shots[1][v0, u0])
    assert page.events == {"dialog": [], "error": []}


def test_clock_shows_the_simulation_time_on_screen(page: Any, tmp_path: Path) -> None:
    """Seeked to a display time, the legend's clock reads t0 + speed · that time [s]."""
    arm = pinarm.load_arm()
    t = np.linspace(1.5, 5.5, 41)
    rec = viz.record(arm, t, np.stack([np.sin(t), np.cos(t)], axis=1), fps=40, speed=2.0)
    open_page(page, rec.save(tmp_path / "clock.html"))
    for shown in (0.25, 1.5):
        seek(page, shown)
        assert page.inner_text("#pinarm-clock") == f"t = {1.5 + 2.0 * shown:.2f} s"
    seek(page, 0.0)
    assert page.inner_text("#pinarm-clock") == "t = 1.50 s"
    assert page.events == {"dialog": [], "error": []}


def test_scaled_mesh_world_matrix_in_the_browser(page: Any, tmp_path: Path) -> None:
    """A mesh with scale (2, 0.5, 3): three.js draws its 4 triangles with the bounding box of the
    STL file's corners under oMg · diag(scale)."""
    stl = write_stl(tmp_path / "tet.stl")
    visual = (
        '<visual><origin xyz="0.3 0.1 -0.05" rpy="0.4 0.2 0.1"/>'
        f'<geometry><mesh filename="{stl}" scale="2 0.5 3"/></geometry></visual>'
    )
    urdf = tmp_path / "scaled.urdf"
    urdf.write_text(chain_urdf(["link1"], visual, axis="0.3 -1 0.2"))
    arm = pinarm.load_arm(urdf)
    q = np.array([[0.2], [1.1]])
    open_page(page, viz.record(arm, [0.0, 1.0], q).save(tmp_path / "scaled.html"))
    seek(page, 1.0)
    (g,) = arm.visual_model.geometryObjects
    node = split(f"/meshcat/run0/arm/visuals/{node_name(g.name)}")
    ((count, low, high),) = page.evaluate(DRAWN, [["meshcat", "run0"], [node]])
    data, gdata = arm.model.createData(), arm.visual_model.createData()
    pin.forwardKinematics(arm.model, data, q[1])
    pin.updateGeometryPlacements(arm.model, data, arm.visual_model, gdata)
    expected = gdata.oMg[0].homogeneous @ np.diag([2.0, 0.5, 3.0, 1.0])
    corners = np.array(
        [[0, 0, 0, 1], [0.1, 0, 0, 1], [0, 0.1, 0, 1], [0, 0, 0.1, 1]]
    )  # write_stl's
    want = (expected @ corners.T).T[:, :3]
    assert count == 4
    np.testing.assert_allclose(low, want.min(axis=0), atol=1e-5)
    np.testing.assert_allclose(high, want.max(axis=0), atol=1e-5)


def test_hostile_names_run_nothing_and_show_as_text(page: Any, tmp_path: Path) -> None:
    """A link, label and title named like a script tag raise no dialog and run no script."""
    urdf = tmp_path / "hostile.urdf"
    urdf.write_text(chain_urdf([HOSTILE, "a/b"], SPHERE))
    arm = pinarm.load_arm(urdf)
    rec = viz.record(arm, [0.0, 1.0], np.zeros((2, 2)), label=HOSTILE, title=HOSTILE)
    open_page(page, rec.save(tmp_path / "hostile.html"))
    page.wait_for_timeout(300)
    assert page.evaluate("() => window.__pwned") is None
    assert page.title() == HOSTILE
    text = page.evaluate("() => document.body.textContent")
    assert f"{HOSTILE}_0".replace("/", "\u2215") in text and HOSTILE in page.inner_text(
        "#pinarm-legend"
    )
    assert page.events == {"dialog": [], "error": []}


def test_jupyter_srcdoc_iframe_plays(page: Any, tmp_path: Path) -> None:
    """The iframe that show() displays runs the viewer from its srcdoc, sandboxed, no server."""
    arm = pinarm.load_arm()
    rec = viz.record(arm, [0.0, 1.0], [[0.0, 0.0], [1.0, 0.5]], title=f"{HOSTILE}\"'&")
    host = tmp_path / "notebook.html"
    host.write_text(f"<!DOCTYPE html><html><body>{iframe(rec.html())}</body></html>")
    page.goto(host.as_uri())
    wait_until(page, "window.frames.length === 1", 30)
    frame = page.frames[1]
    wait_until(frame, "window.pinarm && window.pinarm.ready", 60)
    assert frame.evaluate("() => viewer.animator.actions.length") > 0
    assert page.events == {"dialog": [], "error": []}


def test_live_viewer_page_receives_the_scene(page: Any) -> None:
    """A browser on the live viewer's 127.0.0.1 URL gets the arm and its animation."""
    arm = pinarm.load_arm()
    t = np.linspace(0, 1, 11)
    rec = viz.record(arm, t, np.stack([t, t], axis=1))
    with viz.live(rec) as viewer:
        page.goto(viewer.url)
        wait_until(page, "viewer.animator.actions.length > 0", 30)
        path = split("/meshcat/run0/arm/visuals/" + node_name("link2_1") + "/geometry/<object>")
        assert page.evaluate("(p) => viewer.scene_tree.find(p).object.type", path) == "Mesh"


# Per visual node: the triangles three.js can draw (a group whose material slot holds a Material)
# in the run's root frame, as [count, min corner, max corner].
DRAWN = """([run, nodes]) => {
  const T = MeshCat.THREE;
  viewer.scene.updateMatrixWorld(true);
  const inv = new T.Matrix4().copy(viewer.scene_tree.find(run).object.matrixWorld).invert();
  return nodes.map(path => {
    let count = 0;
    const box = new T.Box3();
    viewer.scene_tree.find(path).object.traverse(o => {
      if (!o.isMesh) return;
      const g = o.geometry, pos = g.attributes.position;
      const M = new T.Matrix4().multiplyMatrices(inv, o.matrixWorld);
      const n = g.index ? g.index.count : pos.count;
      const groups = g.groups.length ? g.groups : [{start: 0, count: n, materialIndex: 0}];
      for (const grp of groups) {
        const m = Array.isArray(o.material) ? o.material[grp.materialIndex] : o.material;
        if (!(m && m.isMaterial && m.visible)) continue;
        for (let i = grp.start; i < Math.min(grp.start + grp.count, n); i++) {
          const v = new T.Vector3().fromBufferAttribute(pos, g.index ? g.index.getX(i) : i);
          box.expandByPoint(v.applyMatrix4(M));
        }
        count += Math.min(grp.count, n - grp.start) / 3;
      }
    });
    return [count, box.min.toArray(), box.max.toArray()];
  });
}"""


def test_ur5_draws_every_triangle_pinocchio_loaded_where_pinocchio_puts_it(
    page: Any, tmp_path: Path
) -> None:
    """UR5 (multi-material .dae meshes): each visual draws as many triangles as Pinocchio loaded,
    with a material, and their bounding box equals that of Pinocchio's vertices under oMg
    (1e-3 m). (All the vertices: coal's loader reuses the first mesh's vertices for the later
    meshes of a Collada node, so its triangles miss some; the page draws the file's triangles.)"""
    arm = pinarm.load_arm("ur5")
    q = np.array([0.3, -1.0, 1.2, -0.5, 0.8, 0.2])
    rec = viz.record(arm, [0.0, 1.0], np.stack([q, q]), reference=False)
    open_page(page, rec.save(tmp_path / "ur5.html"))
    seek(page, 0.0)
    geoms = arm.visual_model.geometryObjects
    nodes = [split("/meshcat/run0/arm/visuals/" + node_name(g.name)) for g in geoms]
    drawn = page.evaluate(DRAWN, [["meshcat", "run0"], nodes])
    data, gdata = arm.model.createData(), arm.visual_model.createData()
    pin.forwardKinematics(arm.model, data, q)
    pin.updateGeometryPlacements(arm.model, data, arm.visual_model, gdata)
    for g, placement, (count, low, high) in zip(geoms, gdata.oMg, drawn, strict=True):
        mesh = g.geometry
        vertices = np.asarray(mesh.vertices()) @ placement.rotation.T + placement.translation
        assert count == mesh.num_tris, g.name
        np.testing.assert_allclose(low, vertices.min(axis=0), atol=1e-3, err_msg=g.name)
        np.testing.assert_allclose(high, vertices.max(axis=0), atol=1e-3, err_msg=g.name)
    assert page.events == {"dialog": [], "error": []}
