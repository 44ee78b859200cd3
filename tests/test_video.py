"""Video export: frames filmed from the page in headless Chromium, encoded by imageio-ffmpeg."""

from __future__ import annotations

import shutil
import sys
from itertools import pairwise
from pathlib import Path

import numpy as np
import pytest

import pinarm
import pinarm.viz as viz
from pinarm.errors import ConfigurationError, MissingDependencyError
from pinarm.viz.video import frame_times

SIZE = (320, 240)
FPS = 10.0

needs_browser = pytest.mark.skipif(
    shutil.which("chromium") is None, reason="no chromium on PATH (apt-get install chromium)"
)


@pytest.fixture(scope="module")
def moving() -> viz.Recording:
    """One second of the paper's arm swinging up from hanging to a pick pose under a PID."""
    arm = pinarm.load_arm()
    step = pinarm.Step([0.8, 0.4], initial=[-1.5708, 0.0])
    pid = pinarm.PID(kp=100.0, ki=0.0, kd=20.0)
    result = pinarm.simulate(arm, pid, step, duration=1.0, q0=step.initial)
    return viz.record(arm, result)


def read_frames(path: Path) -> list[np.ndarray]:
    """Decode every frame of a video back to RGB arrays (height, width, 3)."""
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    width, height = meta["size"]
    return [np.frombuffer(f, np.uint8).reshape(height, width, 3).astype(int) for f in reader]


def test_frame_times_start_at_zero_and_end_at_the_last_frame() -> None:
    """A 1 s recording at 10 fps is filmed at 0, 0.1, …, 1.0 s: 11 frames, first and last
    included."""
    np.testing.assert_allclose(frame_times(1.0, 10.0), np.arange(11) / 10.0)
    assert frame_times(0.0, 30.0).tolist() == [0.0]


@needs_browser
@pytest.mark.parametrize("suffix", [".mp4", ".webm", ".gif"])
def test_video_has_the_frame_count_and_duration_and_the_arm_moves(
    moving: viz.Recording, tmp_path: Path, suffix: str
) -> None:
    """round(D·fps) + 1 frames of the requested size, lasting that many 1/fps; the lower half
    (where the hanging arm starts and no legend is) differs between the first and last frames,
    and from each frame to the next while the arm swings up."""
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    pytest.importorskip("playwright")
    path = moving.save_video(tmp_path / f"sub/run{suffix}", fps=FPS, size=SIZE, panel=False)
    assert path == tmp_path / f"sub/run{suffix}" and path.stat().st_size > 1000
    n = round(moving.duration * FPS) + 1
    count, secs = imageio_ffmpeg.count_frames_and_secs(str(path))
    assert count == n == 11
    assert secs == pytest.approx(n / FPS, abs=0.5 / FPS)
    frames = read_frames(path)
    assert len(frames) == n and frames[0].shape == (SIZE[1], SIZE[0], 3)
    lower = slice(SIZE[1] // 2, None)
    moved = np.abs(frames[0][lower] - frames[-1][lower]).max(axis=2) > 60
    assert moved.sum() > 30  # the arm's pixels: it hangs down at t = 0 and points up at t = 1 s
    steps = [np.abs(a - b).max(axis=2) > 60 for a, b in pairwise(frames[:5])]
    assert all(step.sum() > 10 for step in steps)  # each frame is a new pose while it swings up


@needs_browser
def test_a_still_arm_films_the_same_scene_in_every_frame(tmp_path: Path) -> None:
    """An arm that does not move gives frames that differ only where the clock's text changes."""
    pytest.importorskip("imageio_ffmpeg")
    pytest.importorskip("playwright")
    arm = pinarm.load_arm()
    t = np.linspace(0.0, 0.5, 6)
    rec = viz.record(arm, t, np.tile([0.3, -0.6], (t.size, 1)))
    frames = read_frames(rec.save_video(tmp_path / "still.mp4", fps=FPS, size=SIZE, panel=False))
    assert len(frames) == 6
    lower = slice(SIZE[1] // 2, None)
    for frame in frames[1:]:
        changed = np.abs(frame[lower] - frames[0][lower]).max(axis=2) > 60  # H.264 noise is less
        assert changed.sum() == 0


@needs_browser
def test_the_plot_panel_is_filmed_beside_the_arm(moving: viz.Recording, tmp_path: Path) -> None:
    """With the panel (the default) the right part of a frame is the plots, whose cursor moves
    from frame to frame; without it the frame is the 3-D view alone, another picture."""
    pytest.importorskip("imageio_ffmpeg")
    pytest.importorskip("playwright")
    size = (640, 360)
    with_panel = read_frames(moving.save_video(tmp_path / "p.mp4", fps=FPS, size=size))
    alone = read_frames(moving.save_video(tmp_path / "a.mp4", fps=FPS, size=size, panel=False))
    right = (slice(None), slice(int(0.75 * size[0]), None))  # the plots (the arm is left of them)
    assert np.abs(with_panel[0] - alone[0]).max(axis=2).mean() > 5
    moved = np.abs(with_panel[0][right] - with_panel[5][right]).max(axis=2) > 60
    assert moved.sum() > 20  # the cursor


def test_unknown_suffix_and_bad_size_are_configuration_errors(moving: viz.Recording) -> None:
    """A .avi name, an odd width or a zero fps are refused before any browser starts."""
    with pytest.raises(ConfigurationError, match=r"path: expected a \.mp4, \.webm, \.gif"):
        moving.save_video("run.avi")
    with pytest.raises(ConfigurationError, match="size: expected even whole numbers"):
        moving.save_video("run.mp4", size=(321, 240))
    with pytest.raises(ConfigurationError, match="fps: expected frames per second"):
        moving.save_video("run.mp4", fps=0)


def test_missing_chromium_names_what_to_install(
    moving: viz.Recording, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Without a browser on PATH the error says to install chromium, and nothing is written."""
    pytest.importorskip("playwright")
    monkeypatch.setattr(shutil, "which", lambda name: None)
    with pytest.raises(MissingDependencyError, match="apt-get install chromium") as info:
        moving.save_video(tmp_path / "run.mp4")
    assert "video export needs the Chromium browser" in str(info.value)
    assert not (tmp_path / "run.mp4").exists()


@pytest.mark.parametrize(
    ("module", "named"),
    [("imageio_ffmpeg", "the encoder imageio-ffmpeg"), ("playwright.sync_api", "playwright")],
)
def test_missing_python_package_names_the_extra(
    moving: viz.Recording,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    module: str,
    named: str,
) -> None:
    """Without imageio-ffmpeg or playwright the error names pip install 'pinarm[video]'."""
    monkeypatch.setitem(sys.modules, module, None)  # makes `import module` raise ImportError
    with pytest.raises(MissingDependencyError) as info:
        moving.save_video(tmp_path / "run.gif")
    assert str(info.value) == (
        f"video export needs {named}, which is not installed: pip install 'pinarm[video]'"
    )
