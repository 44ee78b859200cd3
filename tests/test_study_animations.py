"""`pinarm compare`'s animation pages: written, linked from the report, self-contained, and showing
the arm where forward kinematics of the simulated runs puts it."""

from __future__ import annotations

import dataclasses
import html
import html.parser
import re

import numpy as np
import pinocchio as pin
import pytest
from matplotlib.colors import to_rgb

from pinarm.study import ANIMATIONS, write_outputs
from pinarm.study.config import OutputSettings
from pinarm.viz.scene import node_name
from viz_support import assert_self_contained, page_commands, pose, tracks


class _Links(html.parser.HTMLParser):
    """The report's links: (href, text) in document order."""

    def __init__(self) -> None:
        super().__init__()
        self.links: list[tuple[str, str]] = []
        self._href: str | None = None

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag == "a":
            self._href = dict(attrs)["href"]
            self.links.append((str(self._href), ""))

    def handle_data(self, data: str) -> None:
        if self._href is not None:
            href, text = self.links[-1]
            self.links[-1] = (href, text + data)

    def handle_endtag(self, tag: str) -> None:
        if tag == "a":
            self._href = None


def _page_title(page: str) -> str:
    return html.unescape(re.search(r"<title>(.*?)</title>", page, re.S).group(1))


def _legend(page: str) -> list[str]:
    """The legend's run labels, top to bottom (the rows with a rectangular swatch)."""
    rows = re.findall(r'<span class="swatch" style="[^"]*"></span>([^<]*)</div>', page)
    return [html.unescape(r) for r in rows]


def test_compare_writes_every_animation_page(short_run):
    """A run writes each page of ANIMATIONS next to the report, each a full HTML page."""
    _, out = short_run
    for name in ANIMATIONS:
        text = (out / name).read_text(encoding="utf-8")
        assert text.startswith("<!DOCTYPE html>") and text.rstrip().endswith("</html>")


def test_report_links_each_page_by_its_title(short_run):
    """report.html links every page written, by a relative href, with the page's title as the
    link text; report.md links the same files."""
    _, out = short_run
    parser = _Links()
    parser.feed((out / "report.html").read_text(encoding="utf-8"))
    assert [href for href, _ in parser.links] == list(ANIMATIONS)
    for href, text in parser.links:
        assert (out / href).is_file()
        assert text == _page_title((out / href).read_text(encoding="utf-8"))
    md = (out / "report.md").read_text(encoding="utf-8")
    assert re.findall(r"\]\((animation_[^)]*)\)", md) == list(ANIMATIONS)


@pytest.mark.parametrize("name", ANIMATIONS)
def test_each_page_is_self_contained(short_run, name):
    """Every page inlines meshcat's viewer and fetches nothing: no URL, socket or source."""
    _, out = short_run
    assert_self_contained((out / name).read_text(encoding="utf-8"))


def test_pages_label_their_runs(short_run):
    """A shows the one uncontrolled arm; B, C and E1 show PID then the SMC; E1 names the payload."""
    results, out = short_run
    smc = results.label("smc")
    payload = f"+{results.config.robustness.payload:g} kg"
    legends = {name: _legend((out / name).read_text(encoding="utf-8")) for name in ANIMATIONS}
    assert legends[ANIMATIONS[0]] == ["zero torque"]
    assert legends[ANIMATIONS[1]] == legends[ANIMATIONS[2]] == ["PID", smc]
    assert legends[ANIMATIONS[3]] == [f"PID, plant {payload}", f"{smc}, plant {payload}"]


def test_comparison_pages_use_the_figures_colors(short_run):
    """B, C and E1 draw the PID red and the SMC blue, like the report's figures (matplotlib's
    tab:red and tab:blue), in the legend and the end-effector paths."""
    _, out = short_run
    expected = [to_rgb("tab:red"), to_rgb("tab:blue")]
    for name in ANIMATIONS[1:]:
        page = (out / name).read_text(encoding="utf-8")
        swatches = re.findall(r'class="swatch" style="background:rgb\((\d+),(\d+),(\d+)\)"', page)
        np.testing.assert_allclose(np.array(swatches, dtype=float) / 255, expected, atol=1 / 255)
        objects = {c["path"]: c["object"] for c in page_commands(page) if c["type"] == "set_object"}
        for i, rgb in enumerate(expected):
            got = objects[f"/meshcat/run{i}/ee_path"]["materials"][0]["color"]
            shown = np.array([(got >> 16) & 255, (got >> 8) & 255, got & 255]) / 255
            np.testing.assert_allclose(shown, rgb, atol=1 / 255)


def test_b_page_poses_match_forward_kinematics_of_both_runs(short_run):
    """In the B page, each run's visuals at two frames sit where Pinocchio's forward kinematics
    of that run's simulated q puts them (≤ 1e-6), and its reference marker at FK of its q_ref."""
    results, out = short_run
    cmds = page_commands((out / "animation_B_pid_vs_smc.html").read_text(encoding="utf-8"))
    clips = tracks(cmds)
    fps = results.config.output.fps
    arm = results.arm
    data, gdata = arm.model.createData(), arm.visual_model.createData()
    second_move = results.regulation.moves[1].t0
    for i, kind in enumerate(("pid", "smc")):
        run = results.regulation.runs[kind]
        for k in (round(0.5 * fps), round((second_move + 0.5) * fps)):  # in each move
            n = int(np.argmin(np.abs(run.t - k / fps)))
            assert run.t[n] == pytest.approx(k / fps, abs=1e-9)  # a frame on a sample
            pin.forwardKinematics(arm.model, data, run.q[n])
            pin.updateGeometryPlacements(arm.model, data, arm.visual_model, gdata)
            for g, placement in zip(arm.visual_model.geometryObjects, gdata.oMg, strict=True):
                if g.parentJoint == 0:
                    continue
                clip = clips[f"/meshcat/run{i}/arm/visuals/{node_name(g.name)}"]
                np.testing.assert_allclose(pose(clip, k), placement.homogeneous, atol=1e-6)
            marker = pose(clips[f"/meshcat/run{i}/reference/marker"], k)[:3, 3]
            np.testing.assert_allclose(marker, arm.end_effector_position(run.q_ref[n]), atol=1e-9)


def test_no_animations_writes_no_pages_and_no_links(short_run, tmp_path):
    """With [output] animations = false no page is written (a stale one is removed) and the
    report links to none."""
    results, _ = short_run
    off = dataclasses.replace(
        results, config=dataclasses.replace(results.config, output=OutputSettings(animations=False))
    )
    (tmp_path / ANIMATIONS[1]).write_text("an earlier run's page")
    paths = write_outputs(off, tmp_path)
    assert not set(paths) & set(ANIMATIONS)
    assert not list(tmp_path.glob("animation*"))
    assert "href=" not in (tmp_path / "report.html").read_text(encoding="utf-8")
    assert "animation" not in (tmp_path / "report.md").read_text(encoding="utf-8")
