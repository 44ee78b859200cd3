"""Batch pages and sweep.html in headless Chromium: ghosts play, clicks highlight, brushing
filters, offline with no request, dialog or console error, hostile text shown as text."""

from __future__ import annotations

import io
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import pinarm
import test_viz_browser as base
from pinarm.viz import record_batch
from pinarm.viz.video import wait_until
from test_viz_browser import FRAME
from viz_support import HOSTILE

browser = base.browser  # Debian's Chromium; skipped without it or playwright

REST = np.array([-np.pi / 2, 0.0])
PICK = np.array([-0.6, 1.2])
LOCAL = ("file:", "data:", "blob:", "about:")

# every ghost's first moving visual, in world coordinates
GHOST_POSES = """() => {
  viewer.scene.updateMatrixWorld(true);
  const out = [];
  for (let g = 0; g < window.pinarm.ghosts; g++) {
    const root = viewer.scene_tree.find(["meshcat", "ghost" + g, "arm", "visuals"]).object;
    const moving = root.children.map(c => c.matrixWorld.elements.slice(12, 15));
    out.push(moving.flat());
  }
  return out;
}"""
OPACITY = """() => {
  const out = [];
  for (let g = 0; g < window.pinarm.ghosts; g++) {
    const ops = [];
    viewer.scene_tree.find(["meshcat", "ghost" + g, "arm"]).object.traverse(o => {
      if (o.material) [].concat(o.material).forEach(m => ops.push(m.opacity));
    });
    out.push(Math.max(...ops));
  }
  return out;
}"""


@pytest.fixture
def page(browser: Any) -> Iterator[Any]:
    """A page that records dialogs, script errors, console errors and every network request."""
    pg = browser.new_page(viewport={"width": 1100, "height": 700})
    pg.events = {"dialog": [], "error": [], "request": []}
    pg.on("dialog", lambda d: (pg.events["dialog"].append(d.message), d.dismiss()))
    pg.on("pageerror", lambda e: pg.events["error"].append(str(e)))
    pg.on("console", lambda m: m.type == "error" and pg.events["error"].append(m.text))
    pg.on("request", lambda r: r.url.startswith(LOCAL) or pg.events["request"].append(r.url))
    yield pg
    pg.close()


def clean(page: Any) -> None:
    assert page.events == {"dialog": [], "error": [], "request": []}, page.events
    assert page.evaluate("() => window.__pwned") is None


@pytest.fixture(scope="module")
def batch_page(tmp_path_factory: pytest.TempPathFactory) -> Path:
    arm = pinarm.load_arm(gravity=9.8)
    plants = [arm.with_payload(m) for m in np.linspace(0.0, 1.0, 5)]
    q0 = np.tile(REST, (5, 1)) + np.linspace(-0.3, 0.3, 5)[:, None]
    smc = pinarm.SlidingMode(arm, lam=5.0, k=20.0, phi=0.2)
    result = pinarm.simulate_batch(
        arm, smc, pinarm.Step(PICK, initial=REST), 2.0, q0=q0, plants=plants, keep="all"
    )
    rows = {
        i: {HOSTILE: f"<img src=x onerror=alert({i})>", "payload [kg]": i / 4} for i in range(5)
    }
    rec = record_batch(arm, result, plants=plants, rows=rows, label=HOSTILE)
    return rec.save(tmp_path_factory.mktemp("batch") / "batch.html")


def open_batch(page: Any, path: Path) -> None:
    page.goto(path.as_uri())
    wait_until(page, "window.pinarm && (window.pinarm.ready || window.pinarm.error)", 60)
    assert page.evaluate("window.pinarm.error") is None
    page.evaluate("() => window.pinarm.pause()")


def panel_shot(page: Any) -> np.ndarray:
    from PIL import Image

    page.evaluate(FRAME)
    png = page.locator(".pinarm-plot canvas").first.screenshot()
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)


def test_play_moves_every_ghost(page: Any, batch_page: Path) -> None:
    """Pressing play moves every ghost's links (each one its own rollout), on one clock."""
    open_batch(page, batch_page)
    assert page.evaluate("window.pinarm.ghosts") == 5
    page.evaluate("() => window.pinarm.seek(0.1)")
    before = np.array(page.evaluate(GHOST_POSES))
    shown = page.evaluate(
        """() => new Promise(done => {
      const play = document.getElementById('pinarm-play');
      play.click();
      setTimeout(() => { play.click(); done([pinarm.time(), pinarm.playing()]); }, 400);
    })"""
    )
    assert shown[0] > 0.3 and shown[1] is False
    after = np.array(page.evaluate(GHOST_POSES))
    moved = np.abs(after - before).max(axis=1)
    assert (moved > 1e-3).all(), moved
    assert len({tuple(np.round(p, 4)) for p in after}) == 5  # five different rollouts
    clean(page)


def test_clicking_a_rollout_changes_the_highlighted_arm_and_plot(
    page: Any, batch_page: Path
) -> None:
    """A click on a list row makes that ghost the opaque one (the others translucent) and
    redraws the plots with its curve."""
    open_batch(page, batch_page)
    page.evaluate("() => window.pinarm.seek(1.0)")
    assert page.evaluate("window.pinarm.highlighted()") == 0
    assert page.evaluate(OPACITY)[0] == 1.0 and max(page.evaluate(OPACITY)[1:]) < 0.5
    plot = panel_shot(page)
    page.click('#pinarm-rollouts tr[data-ghost="4"]')
    page.evaluate(FRAME)
    assert page.evaluate("window.pinarm.highlighted()") == 4
    opacity = page.evaluate(OPACITY)
    assert opacity[4] == 1.0 and max(opacity[:4]) < 0.5
    assert page.locator("#pinarm-rollouts tr.on").get_attribute("data-ghost") == "4"
    assert np.abs(panel_shot(page) - plot).sum(axis=2).astype(bool).mean() > 0.002
    clean(page)


def test_hostile_labels_and_values_are_shown_as_text(page: Any, batch_page: Path) -> None:
    """A group label and list values that are markup appear as their text; nothing runs."""
    open_batch(page, batch_page)
    cells = page.evaluate(
        "() => [...document.querySelectorAll('#pinarm-rollouts th, #pinarm-rollouts td')]"
        ".map(c => c.textContent)"
    )
    assert HOSTILE in cells and "<img src=x onerror=alert(3)>" in cells
    assert page.evaluate("() => document.querySelectorAll('#pinarm-rollouts img').length") == 0
    legend = page.evaluate("() => document.getElementById('pinarm-legend').textContent")
    assert HOSTILE in legend
    clean(page)


SMALL = """
[task]
reference = "step"
start = [-1.5708, 0.0]
target = [-0.6, 1.2]
duration = 1.0
[controllers]
kinds = ["pid", "smc"]
[space.params]
payload = [0.0, 0.3, 0.6, 0.9, 1.2, 1.5]
"""


@pytest.fixture(scope="module")
def sweep_page(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from pinarm.cli import main

    folder = tmp_path_factory.mktemp("sweep")
    (folder / "sweep.toml").write_text(SMALL, encoding="utf-8")
    out = folder / "out"
    args = ["sweep", "--config", str(folder / "sweep.toml"), "--out", str(out), "--threads", "1"]
    assert main([*args, "--record", "2"]) == 0
    return out


def open_sweep(page: Any, out: Path) -> Any:
    page.goto((out / "sweep.html").as_uri())
    wait_until(page, "window.pinarmSweep && window.pinarmSweep.ready", 30)
    page.locator("#sweep-view").scroll_into_view_if_needed()  # Chromium draws no hidden iframe
    frame = next(f for f in page.frames if f != page.main_frame)
    wait_until(frame, "window.pinarm && (window.pinarm.ready || window.pinarm.error)", 60)
    assert frame.evaluate("window.pinarm.error") is None
    return frame


def test_brushing_a_histogram_filters_the_table(page: Any, sweep_page: Path) -> None:
    """Dragging across the peak-torque histogram keeps exactly the table's rows whose peak
    torque lies in the brushed range (counted from results.parquet); a double-click clears."""
    import pandas as pd

    open_sweep(page, sweep_page)
    table = pd.read_parquet(sweep_page / "results.parquet")
    canvas = page.locator('canvas[data-key="rms_torque"]')
    canvas.scroll_into_view_if_needed()
    box = canvas.bounding_box()
    y = box["y"] + box["height"] / 2
    page.mouse.move(box["x"] - 20, y)  # off the canvas first: the next move is a real move
    page.mouse.move(box["x"] + 0.5 * box["width"], y, steps=3)  # hover: the bar's range, counts
    tip = wait_until(page, "document.getElementById('sweep-tip').textContent", 10)
    assert "RMS torque [N·m]:" in tip and "PID:" in tip and "rollouts" in tip
    page.mouse.move(box["x"] + 0.3 * box["width"], y)
    page.mouse.down()
    page.mouse.move(box["x"] + 0.6 * box["width"], y, steps=5)
    page.mouse.up()
    lo, hi = page.evaluate("window.pinarmSweep.filters()")["rms_torque"]
    values = table["rms_torque"].to_numpy(dtype=float)
    want = int(((values >= lo) & (values <= hi)).sum())
    assert 0 < want < len(table)  # the brush splits the rollouts
    assert page.evaluate("window.pinarmSweep.shown()") == want
    visible = page.evaluate(
        "() => [...document.querySelectorAll('#sweep-rows tr')].filter(r => r.style.display !== 'none').length"
    )
    assert visible == want
    canvas.dblclick()
    assert page.evaluate("window.pinarmSweep.shown()") == len(table) == 12
    clean(page)


def test_clicking_an_embedded_point_plays_that_rollout(page: Any, sweep_page: Path) -> None:
    """A ringed point of the scatter plot is an embedded rollout: clicking it highlights and
    plays its ghost in the view; hovering any point shows its parameters."""
    frame = open_sweep(page, sweep_page)
    canvas = page.locator("#sweep-scatter canvas")
    canvas.scroll_into_view_if_needed()
    points = page.evaluate("window.pinarmSweep.points()")
    embedded = [p for p in points if p["ghost"] >= 0]
    assert len(embedded) == 4  # two per controller (--record 2)

    def room(p: dict[str, Any]) -> float:  # distance to the nearest other point [px]
        return min(np.hypot(p["x"] - q["x"], p["y"] - q["y"]) for q in points if q is not p)

    target = max((p for p in embedded if p["ghost"] > 0), key=room)  # 0 is lit already
    assert room(target) > 8 and target["ghost"] > 0  # hover and click hit this one alone
    at = {"x": target["x"], "y": target["y"]}
    canvas.hover(position=at)
    wait_until(page, "document.getElementById('sweep-tip').textContent !== ''", 5)
    tip = page.evaluate("() => document.getElementById('sweep-tip').textContent")
    assert f"rollout {target['rollout']}" in tip and "payload" in tip
    canvas.click(position=at)
    wait_until(frame, f"window.pinarm.highlighted() === {target['ghost']}", 10)
    assert frame.evaluate(f"window.pinarm.rollout({target['ghost']})") == target["rollout"]
    clean(page)


def test_a_sweep_page_shows_hostile_names_as_text(page: Any, tmp_path: Path) -> None:
    """Controller labels, parameter names, the title and the config that are markup are shown
    as their text, and nothing in them runs."""
    from pinarm.sweep import SweepResult
    from pinarm.sweep.page import explorer_data
    from pinarm.sweep.page import page as sweep_html
    from pinarm.sweep.summary import summarize

    columns = {
        "index": np.arange(3), HOSTILE: np.array([0.1, 0.2, 0.3]),
        "settling_time": np.array([1.0, np.inf, 2.0]), "success": np.ones(3, bool),
    }  # fmt: skip
    result = SweepResult(columns, (HOSTILE,), ("settling_time", "success"))
    data = explorer_data([(HOSTILE, "pid", result)], [])
    text = sweep_html(HOSTILE, [HOSTILE], [summarize(columns, group=HOSTILE)], data, None, HOSTILE)
    (tmp_path / "sweep.html").write_text(text, encoding="utf-8")
    page.goto((tmp_path / "sweep.html").as_uri())
    wait_until(page, "window.pinarmSweep && window.pinarmSweep.ready", 30)
    assert page.evaluate("() => document.querySelector('h1').textContent") == HOSTILE
    heads = page.evaluate("() => [...document.querySelectorAll('th')].map(t => t.textContent)")
    assert HOSTILE in heads
    assert page.evaluate("() => document.querySelector('pre').textContent") == HOSTILE
    clean(page)
