"""``pinarm animate``: the default experiment and a comparison, written as pages."""

from __future__ import annotations

import io
import re
from pathlib import Path

import pytest

from pinarm.cli import main
from viz_support import by_type, page_commands, tracks


def test_animate_defaults_to_the_paper_arm_pick_and_place_with_smc(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """With no options but --out: the paper's arm, pick-and-place, SMC, one animated run."""
    out = tmp_path / "anim.html"
    assert main(["animate", "--out", str(out)]) == 0
    page = out.read_text()
    assert "<title>two_link: SMC (sat), pick-place</title>" in page
    clips = tracks(page_commands(page))
    assert {p.split("/")[2] for p in clips} == {"run0"}
    assert "wrote" in capsys.readouterr().out


def test_animate_compare_shows_each_controller_side_by_side(tmp_path: Path) -> None:
    """--compare pid,smc: two runs, offset along x, labelled with the controllers' names."""
    out = tmp_path / "cmp.html"
    assert main(["animate", "--compare", "pid,smc", "--duration", "2", "--out", str(out)]) == 0
    page = out.read_text()
    cmds = page_commands(page)
    offsets = [
        c["matrix"][12]
        for c in by_type(cmds, "set_transform")
        if c["path"] in ("/meshcat/run0", "/meshcat/run1")
    ]
    assert len(offsets) == 2 and offsets[0] < 0 < offsets[1]
    assert (
        "PID" in page.split('id="pinarm-legend"')[1]
        and "SMC" in page.split('id="pinarm-legend"')[1]
    )


def test_animate_rejects_unknown_controllers(capsys: pytest.CaptureFixture[str]) -> None:
    """--compare with an unknown controller is one error line and exit status 2."""
    assert main(["animate", "--compare", "pid,foo"]) == 2
    assert "--compare: expected controllers from pid, smc, ctc, none" in capsys.readouterr().err


def test_animate_live_serves_until_enter(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """--live prints a 127.0.0.1 URL and stops when stdin ends."""
    monkeypatch.setattr("sys.stdin", io.StringIO("\n"))
    assert main(["animate", "--duration", "1", "--live", "--out", str(tmp_path / "a.html")]) == 0
    assert "live viewer: http://127.0.0.1:" in capsys.readouterr().out


def _hex(rgb: tuple[float, float, float]) -> int:
    r, g, b = (round(255 * c) for c in rgb)
    return (r << 16) | (g << 8) | b


def test_animate_compare_uses_the_study_figures_colors(tmp_path: Path) -> None:
    """--compare pid,smc,ctc: each run's path, legend swatch and tint are matplotlib's color of
    that controller in the study's figures (pinarm.style, which figures read too), and the
    open-loop run is a gray."""
    from matplotlib.colors import to_rgb

    from pinarm.style import CONTROLLER_STYLES

    out = tmp_path / "cmp.html"
    argv = ["animate", "--compare", "pid,smc,ctc,none", "--duration", "0.5", "--out", str(out)]
    assert main(argv) in (0, 1)
    page = out.read_text()
    objects = {c["path"]: c["object"] for c in by_type(page_commands(page), "set_object")}
    legend = page.split('id="pinarm-legend"')[1]
    for i, kind in enumerate(["pid", "smc", "ctc", None]):
        color = objects[f"/meshcat/run{i}/ee_path"]["materials"][0]["color"]
        r, g, b = (color >> 16) & 255, (color >> 8) & 255, color & 255
        if kind is None:
            assert max(r, g, b) - min(r, g, b) < 20  # a neutral
            continue
        want = to_rgb(CONTROLLER_STYLES[kind].color)
        assert color == _hex(want)
        assert f"background:rgb({r},{g},{b})" in legend


def test_animate_single_run_legend_shows_the_arm_in_its_own_colors(tmp_path: Path) -> None:
    """A single run shows the arm in its own colors: its swatch is made of exactly the colors of
    the arm's visuals (from the URDF), and the path's color has a row of its own."""
    import pinarm

    out = tmp_path / "one.html"
    assert main(["animate", "--duration", "0.5", "--out", str(out)]) in (0, 1)
    page = out.read_text()
    objects = {c["path"]: c["object"] for c in by_type(page_commands(page), "set_object")}
    color = objects["/meshcat/run0/ee_path"]["materials"][0]["color"]
    path_rgb = f"rgb({(color >> 16) & 255},{(color >> 8) & 255},{color & 255})"
    legend = page.split('<div id="pinarm-legend">')[1].split("</div>\n<script")[0]
    (arm_row,) = [r for r in legend.splitlines() if r.endswith("two_link: SMC (sat)</div>")]
    shown = set(re.findall(r"rgb\(\d+,\d+,\d+\)", arm_row))
    visuals = pinarm.load_arm().visual_model.geometryObjects
    urdf = {"rgb({},{},{})".format(*(round(255 * c) for c in g.meshColor[:3])) for g in visuals}
    assert shown == urdf and path_rgb not in shown
    assert (
        f'<div><span class="swatch line" style="background:{path_rgb}"></span>'
        "end-effector path</div>" in legend
    )


@pytest.mark.parametrize("name", ["page.txt", "passwd", "page.html.bak"])
def test_animate_out_must_be_an_html_file_name(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], name: str
) -> None:
    """--out without a .html/.htm suffix is one error line, exit status 2, and writes nothing."""
    out = tmp_path / name
    assert main(["animate", "--duration", "0.2", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--out: expected a .html file name" in err
    assert not out.exists()


def test_animate_refuses_to_overwrite_a_file_pinarm_did_not_write(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """An existing foreign .html is kept byte for byte (exit 2, one line) unless --force; a page
    pinarm wrote is overwritten without --force."""
    foreign = tmp_path / "notes.html"
    foreign.write_text("<html><body>my notes</body></html>")
    assert main(["animate", "--duration", "0.2", "--out", str(foreign)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not a page pinarm wrote" in err and "--force" in err
    assert foreign.read_text() == "<html><body>my notes</body></html>"
    assert main(["animate", "--duration", "0.2", "--out", str(foreign), "--force"]) == 0
    assert "my notes" not in foreign.read_text()
    foreign.write_text(foreign.read_text().replace("</body>", "<!-- old --></body>"))
    assert main(["animate", "--duration", "0.2", "--out", str(foreign)]) == 0
    assert "<!-- old -->" not in foreign.read_text()


@pytest.mark.parametrize("kind", ["folder", "proc"])
def test_animate_unwritable_out_is_one_error_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], kind: str
) -> None:
    """--out naming a folder, or a file where none can be created (/proc), is one error line
    with exit status 2, not an internal error."""
    if kind == "folder":
        out = tmp_path / "d.html"
        out.mkdir()
    else:
        out = Path("/proc/pinarm-test/x.html")
        if not Path("/proc/self").exists():
            pytest.skip("no /proc")
    assert main(["animate", "--duration", "0.2", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("pinarm animate: error: --out:")
    assert "internal" not in err.lower()
