"""The page's own controls and plot panel in headless Chromium: what a user clicks and sees."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

import pinarm
import pinarm.viz as viz
import test_viz_browser as base
from pinarm.viz.video import wait_until
from test_viz_browser import FRAME, seek

browser = base.browser  # the fixtures: Debian's Chromium, one page per test
page = base.page

PATH_LINE = "['meshcat', 'run0', 'ee_path', '<object>']"


@pytest.fixture(scope="module")
def smc_page(tmp_path_factory: pytest.TempPathFactory) -> Path:
    arm = pinarm.load_arm(gravity=9.8)
    smc = pinarm.SlidingMode(arm, lam=5.0, k=10.0, phi=0.05)
    result = pinarm.simulate(arm, smc, pinarm.Step([0.6, -0.4]), 3.0)
    return viz.record(arm, result).save(tmp_path_factory.mktemp("player") / "smc.html")


def ready(page: Any, path: Path) -> None:
    page.goto(path.as_uri())
    wait_until(page, "window.pinarm && (window.pinarm.ready || window.pinarm.error)", 30)
    assert page.evaluate("window.pinarm.error") is None


def cursor_x(page: Any, plot: int) -> float:
    """Where the dark cursor line is drawn in a plot's canvas [CSS px from the canvas' left]."""
    return float(
        page.evaluate(
            """(i) => {
      const c = document.querySelectorAll('#pinarm-panel .pinarm-plot canvas')[i];
      const g = c.getContext('2d'), d = g.getImageData(0, 0, c.width, c.height).data;
      const y = Math.round(c.height / 2), dpr = c.width / c.clientWidth;
      let best = -1, dark = 255 * 3;
      for (let x = 0; x < c.width; x++) {
        const k = 4 * (y * c.width + x), v = d[k] + d[k + 1] + d[k + 2];
        if (d[k + 3] > 200 && v < dark) { dark = v; best = x; }
      }
      return best / dpr;
    }""",
            plot,
        )
    )


def test_panel_plots_e_tau_s_and_its_cursor_follows_the_time(page: Any, smc_page: Path) -> None:
    """Three plots (e, τ, s) are drawn; after a seek the cursor of each stands at that time."""
    ready(page, smc_page)
    titles = page.eval_on_selector_all(".pinarm-plot-title", "els => els.map(e => e.textContent)")
    assert titles == [
        "joint error e [rad]",
        "torque \u03c4 [N\u00b7m]",
        "sliding variable s [rad/s]",
    ]
    width = page.evaluate("document.querySelector('.pinarm-plot canvas').clientWidth")
    for t in (0.75, 2.25):
        page.evaluate(f"window.pinarm.seek({t})")
        expected = 44 + t / 3.0 * (width - 44 - 8)  # the plots' margins (player.js)
        for i in range(3):
            assert cursor_x(page, i) == pytest.approx(expected, abs=1.5)
    assert page.events == {"dialog": [], "error": []}


def test_clicking_and_dragging_in_a_plot_seeks_the_animation(page: Any, smc_page: Path) -> None:
    """A click at a plot's x shows that time (clock, slider, arm); a drag follows the pointer."""
    ready(page, smc_page)
    box = page.eval_on_selector(
        ".pinarm-plot canvas",
        "c => { const r = c.getBoundingClientRect(); return [r.x, r.y, r.width, r.height]; }",
    )
    x0, y0, w, h = box
    per_px = 3.0 / (w - 52)
    page.mouse.click(x0 + 44 + (w - 52) * 0.5, y0 + h / 2)
    assert page.evaluate("window.pinarm.time()") == pytest.approx(1.5, abs=1.5 * per_px)
    assert page.evaluate("window.pinarm.playing()") is False
    assert page.inner_text("#pinarm-clock") == f"t = {page.evaluate('window.pinarm.time()'):.2f} s"
    action = page.evaluate("viewer.animator.actions[0].time")
    assert action == pytest.approx(page.evaluate("window.pinarm.time()"), abs=1e-9)
    page.mouse.move(x0 + 44 + (w - 52) * 0.2, y0 + h / 2)
    page.mouse.down()
    page.mouse.move(x0 + 44 + (w - 52) * 0.8, y0 + h / 2, steps=5)
    page.mouse.up()
    assert page.evaluate("window.pinarm.time()") == pytest.approx(2.4, abs=1.5 * per_px)
    slider = float(page.eval_on_selector("#pinarm-slider", "s => s.value"))
    assert slider == pytest.approx(page.evaluate("window.pinarm.time()"), abs=1 / 30)  # its step


def test_play_pause_speed_loop_and_the_slider(page: Any, smc_page: Path) -> None:
    """The button plays and pauses; at 2× speed 0.5 s of wall time shows about 1 s; the
    slider seeks; with loop the clock wraps past the end instead of stopping there."""
    ready(page, smc_page)
    assert page.evaluate("document.body.dataset.pinarm") == "ready"
    page.evaluate("window.pinarm.seek(0)")
    assert page.evaluate("window.pinarm.playing()") is False
    toggled = page.evaluate(
        """() => { const b = document.getElementById('pinarm-play'); b.click();
      const on = pinarm.playing(); b.click(); return [on, pinarm.playing()]; }"""
    )
    assert toggled == [True, False]
    page.select_option("#pinarm-rate", "2")
    shown, wall = page.evaluate(
        """() => new Promise(done => {
      const play = document.getElementById('pinarm-play'), start = performance.now();
      play.click();
      setTimeout(() => { play.click(); done([pinarm.time(), (performance.now() - start) / 1000]); }, 500);
    })"""
    )
    assert wall >= 0.5 and shown == pytest.approx(min(2 * wall, 3.0), abs=0.1)  # 3 s: the end
    page.eval_on_selector(
        "#pinarm-slider", "s => { s.value = '2.5'; s.dispatchEvent(new Event('input')); }"
    )
    assert page.evaluate("window.pinarm.time()") == pytest.approx(2.5)
    page.check("#pinarm-loop")
    page.evaluate("window.pinarm.seek(2.8)")
    page.click("#pinarm-play")
    page.wait_for_timeout(400)
    assert page.evaluate("window.pinarm.playing()") is True
    assert page.evaluate("window.pinarm.time()") < 2.8


def test_path_is_drawn_up_to_now_or_whole(page: Any, smc_page: Path) -> None:
    """The end-effector path shows the frames up to the current one; 'whole path' shows all."""
    ready(page, smc_page)
    count = f"viewer.scene_tree.find({PATH_LINE}).object.geometry.drawRange.count"
    page.evaluate("window.pinarm.seek(1.0)")
    assert page.evaluate(count) == 31  # frames 0…30 at 30 fps
    page.check("#pinarm-whole")
    wait_until(page, f"{count} > 1e9", 10)
    total = page.evaluate(
        f"viewer.scene_tree.find({PATH_LINE}).object.geometry.attributes.position.count"
    )
    assert total == page.evaluate("window.pinarm.frames")


def test_layout_hides_the_panel_and_the_view_takes_the_room(page: Any, smc_page: Path) -> None:
    """layout({panel: false, controls: false}) (for a bare video frame): the 3-D canvas fills the
    window; the panel comes back with layout({panel: true})."""
    ready(page, smc_page)
    before = page.evaluate("viewer.renderer.domElement.clientWidth")
    page.evaluate("window.pinarm.layout({panel: false, controls: false, legend: false})")
    size = page.evaluate(
        "[viewer.renderer.domElement.clientWidth, viewer.renderer.domElement.clientHeight]"
    )
    assert size == [960, 600] and before < 960
    page.evaluate("window.pinarm.layout({panel: true, controls: true})")
    assert page.evaluate("viewer.renderer.domElement.clientWidth") == before


def test_ur5_is_drawn_in_its_files_colors(page: Any, tmp_path: Path) -> None:
    """UR5's caps are the .dae's blue-gray (80, 111, 131) material: a bluish lit pixel shows up
    (Pinocchio's triangles alone would be one gray)."""
    ur5 = pinarm.load_arm("ur5")
    q = np.array([0.3, -1.0, 1.2, -0.5, 0.8, 0.2])
    rec = viz.record(ur5, [0.0, 1.0], np.stack([q, q]), reference=False)
    ready(page, rec.save(tmp_path / "ur5.html"))
    page.evaluate("window.pinarm.layout({panel: false, legend: false})")
    shot = seek(page, 0.0)
    r, g, b = shot[..., 0], shot[..., 1], shot[..., 2]
    bluish = (b > r + 25) & (g > r + 10) & (b < 230)
    assert bluish.sum() > 200
    page.evaluate(FRAME)
    assert page.events == {"dialog": [], "error": []}


def test_a_small_window_shows_the_3d_view_without_the_panel(page: Any, smc_page: Path) -> None:
    """Below 560 × 300 px (a thumbnail, a small video) the plots make way for the 3-D view;
    a tall window puts them below it."""
    page.set_viewport_size({"width": 320, "height": 240})
    ready(page, smc_page)
    assert page.eval_on_selector("#pinarm-panel", "p => getComputedStyle(p).display") == "none"
    assert page.evaluate("viewer.renderer.domElement.clientWidth") == 320
    page.set_viewport_size({"width": 420, "height": 800})
    page.evaluate(FRAME)
    box = page.eval_on_selector("#pinarm-panel", "p => p.getBoundingClientRect().toJSON()")
    view = page.eval_on_selector("#pinarm-view", "p => p.getBoundingClientRect().toJSON()")
    assert box["width"] > 400 and box["top"] >= view["bottom"]
