"""Video export refuses what it cannot do before it films (or, in pinarm animate, before it
simulates): a folder as the file, an output folder that cannot be made, a film of hours, a
Chromium that does not start."""

from __future__ import annotations

from pathlib import Path

import pytest

import pinarm
from pinarm.errors import ConfigurationError
from pinarm.viz import video


class _Long:
    """A recording of ``duration`` seconds whose page is never needed."""

    def __init__(self, duration: float) -> None:
        self.duration = duration

    def html(self) -> str:  # pragma: no cover - never filmed
        raise AssertionError("filmed")


def test_a_folder_is_not_a_video_file(tmp_path: Path) -> None:
    """save_video onto an existing folder (even named x.mp4) is refused; nothing is written."""
    folder = tmp_path / "x.mp4"
    folder.mkdir()
    with pytest.raises(ConfigurationError, match="is a folder"):
        video.save_video(_Long(1.0), folder)
    assert list(folder.iterdir()) == []


def test_an_output_folder_that_cannot_be_made_is_refused_first(tmp_path: Path) -> None:
    """A file where the folder should be: one line, before any browser or filming."""
    (tmp_path / "file").write_text("x")
    with pytest.raises(ConfigurationError, match="cannot create the folder"):
        video.save_video(_Long(1.0), tmp_path / "file" / "v.mp4")


def test_a_film_of_hours_is_refused(tmp_path: Path) -> None:
    """More than MAX_FRAMES frames: refused with the count, the limit and what to change."""
    with pytest.raises(ConfigurationError, match="MAX_FRAMES") as err:
        video.save_video(_Long(3600.0), tmp_path / "v.mp4", fps=30)
    assert "108001 frames" in str(err.value)


def test_a_chromium_that_cannot_start_is_one_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A browser that exits at once: pinarm animate --out x.mp4 fails with one line naming
    Chromium before it simulates (it ended in an internal error after simulating)."""
    pytest.importorskip("playwright")
    pytest.importorskip("imageio_ffmpeg")
    fake = tmp_path / "chromium"
    fake.write_text("#!/bin/sh\nexit 1\n")
    fake.chmod(0o755)
    monkeypatch.setattr(video, "chromium_path", lambda: str(fake))
    simulated = []
    import pinarm.cli.animate as animate

    original = animate.simulate_runs
    monkeypatch.setattr(animate, "simulate_runs", lambda a: simulated.append(1) or original(a))
    from pinarm.cli import main

    code = main(["animate", "--out", str(tmp_path / "v.mp4"), "--duration", "0.1"])
    assert code == 2 and not simulated
    with pytest.raises(ConfigurationError, match="could not start"):
        video.check_browser(video.require()[1])
    assert pinarm.PinarmError
