"""A recording as a video file (.mp4, .webm, .gif): the page itself, filmed by headless Chromium.

Every frame is a screenshot of the recording's own page (:meth:`Recording.html`) in headless
Chromium (through playwright), paused at the frame's display time; the frames go to the ffmpeg
binary that the ``imageio-ffmpeg`` wheel ships. So the video shows exactly what the page shows:
the arms, their paths, the legend and the clock. Both are optional: ``pip install
'pinarm[video]'`` installs playwright and imageio-ffmpeg, and the browser is the system's
``chromium`` (Debian/Ubuntu: ``apt-get install chromium``).

A video of a recording that plays for D seconds at ``fps`` frames per second has
``round(D · fps) + 1`` frames, at display times 0, 1/fps, …, so its first frame is the page's first
and its last frame the page's last; players show each frame for 1/fps, so the file lasts
(round(D · fps) + 1)/fps seconds.
"""

from __future__ import annotations

import io
import os
import shutil
import tempfile
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from pinarm.errors import ConfigurationError, MissingDependencyError


class Filmable(Protocol):
    """What :func:`save_video` films: a :class:`~pinarm.viz.Recording` (its page and duration)."""

    @property
    def duration(self) -> float: ...

    def html(self) -> str: ...


INSTALL = "pip install 'pinarm[video]'"
"""How to install what video export needs from PyPI (playwright and imageio-ffmpeg)."""

BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
"""The executables looked for on ``PATH``, in this order (Debian's ``chromium`` first)."""

CHROMIUM_ARGS = (
    "--no-sandbox",
    "--disable-gpu",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
)
"""Chromium's flags: software WebGL (no GPU needed) and no network of its own."""

_GIF_FILTER = "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=bayer"
FORMATS: dict[str, dict[str, Any]] = {
    ".mp4": {
        "codec": "libx264",
        "pix_fmt_out": "yuv420p",
        "output_params": ["-crf", "20", "-movflags", "+faststart"],
    },
    ".webm": {
        "codec": "libvpx-vp9",
        "pix_fmt_out": "yuv420p",
        "output_params": ["-crf", "32", "-b:v", "0", "-row-mt", "1"],
    },
    ".gif": {
        "codec": "gif",
        "pix_fmt_out": "pal8",
        "output_params": ["-vf", _GIF_FILTER, "-loop", "0"],
    },
}
"""How each file type is encoded: H.264 in MP4, VP9 in WebM, a GIF with its own palette."""

_SEEK = """(t) => {
  const p = window.pinarm;
  if (p && typeof p.seek === "function") return p.seek(p.t0 + p.speed * t);
  viewer.animator.pause();
  viewer.animator.seek(t);
  return new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
}"""
"""Show display time t [s] (simulation time t0 + speed · t, through the page's
``window.pinarm.seek``) and resolve once that frame has been drawn."""

_CAPTURE = """(panel) => {
  const p = window.pinarm;
  if (p && typeof p.pause === "function") p.pause();
  if (viewer.gui) viewer.gui.domElement.style.display = "none";
  for (const el of document.querySelectorAll(".hint")) el.style.display = "none";
  const clock = document.getElementById("pinarm-clock");
  const legend = document.getElementById("pinarm-legend");
  if (clock && legend && !legend.contains(clock)) {  // the clock stays when the controls go
    const row = document.createElement("div");
    row.appendChild(clock);
    legend.insertBefore(row, legend.children[1] || null);
  }
  if (p && typeof p.layout === "function") return p.layout({controls: false, panel: panel});
  return null;
}"""
"""Hide what only a person with a mouse needs (the playback controls, meshcat's menu); the 3-D
view, the legend, the clock (moved into the legend) and the plot panel stay."""


MAX_FRAMES = 18_000
"""The most frames a video may have (10 min at 30 fps; filming takes about 0.1 s a frame)."""


def frame_times(duration: float, fps: float) -> np.ndarray:
    """The display times [s] a video of a ``duration`` [s] recording shows at ``fps``."""
    n = round(duration * fps) + 1
    return np.arange(n) / fps


def save_video(
    recording: Filmable,
    path: str | os.PathLike[str],
    *,
    fps: float = 30.0,
    size: Sequence[int] = (1280, 720),
    progress: Callable[[int, int], None] | None = None,
    panel: bool = True,
) -> Path:
    """Film ``recording``'s page in headless Chromium and encode the frames to ``path``.

    Args:
        recording: what to film.
        path: the video to write, ``.mp4`` (H.264), ``.webm`` (VP9) or ``.gif``; its folder is
            created, a file there is replaced.
        fps: frames per second of the video (independent of the recording's).
        size: (width, height) of the video [pixels], even numbers from 64 to 3840.
        progress: called with (frames done, frames in all) after each frame.
        panel: show the page's plot panel (its cursor follows the time) beside the 3-D view;
            ``False`` films the 3-D view alone, across the whole frame.

    Returns:
        The path written.

    Raises:
        ConfigurationError: an unknown file type, a bad ``fps`` or ``size``, ``path`` a folder
            or in a folder that cannot be written, more than :data:`MAX_FRAMES` frames (all
            checked before filming), or Chromium could not start.
        MissingDependencyError: playwright, imageio-ffmpeg or Chromium is not installed.
    """
    out = Path(path)
    if out.is_dir():
        raise ConfigurationError(
            f"path: {out} is a folder; give a video file name such as {out / 'video.mp4'}"
        )
    style = FORMATS.get(out.suffix.lower())
    if style is None:
        raise ConfigurationError(
            f"path: expected a {', '.join(FORMATS)} file name for a video, got {str(out)!r}"
        )
    width, height = _check_size(size)
    fps = float(fps)
    if not np.isfinite(fps) or not 1.0 <= fps <= 120.0:
        raise ConfigurationError(f"fps: expected frames per second in [1, 120], got {fps:g}")
    frames = round(recording.duration * fps) + 1
    if frames > MAX_FRAMES:
        raise ConfigurationError(
            f"the video would have {frames} frames ({recording.duration:g} s at {fps:g} fps), "
            f"more than {MAX_FRAMES} (pinarm.viz.video.MAX_FRAMES, about "
            f"{MAX_FRAMES * 0.1 / 60:.0f} min of filming); record faster (speed=) or use a lower fps"
        )
    writable_folder(out.parent)
    write_frames, launch = require()
    times = frame_times(recording.duration, fps)
    with tempfile.TemporaryDirectory(prefix="pinarm-video-") as folder:
        page_path = Path(folder) / "page.html"
        page_path.write_text(recording.html(), encoding="utf-8")
        partial = Path(folder) / f"video{out.suffix.lower()}"
        writer = write_frames(
            str(partial),
            (width, height),
            fps=fps,
            quality=None,
            macro_block_size=1,
            ffmpeg_log_level="error",
            **style,
        )
        writer.send(None)
        try:
            for k, frame in enumerate(_film(launch, page_path, times, width, height, panel)):
                writer.send(frame.tobytes())
                if progress is not None:
                    progress(k + 1, len(times))
        finally:
            writer.close()
        shutil.move(str(partial), out)
    return out


def require() -> tuple[Callable[..., Any], Callable[[int, int], Any]]:
    """What video export needs: imageio-ffmpeg's ``write_frames`` and a launcher of Chromium
    pages; raises :class:`MissingDependencyError` naming what to install when one is missing
    (so a command can check before it simulates)."""
    return _encoder(), _launcher()


def writable_folder(folder: Path) -> None:
    """Create ``folder`` and check it can be written, before any filming."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise ConfigurationError(
            f"path: cannot create the folder {folder} ({err.strerror or err}); give a writable one"
        ) from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ConfigurationError(f"path: cannot write to the folder {folder}; give a writable one")


def check_browser(launch: Callable[[int, int], Any]) -> None:
    """Open and close a blank page in Chromium: a browser that cannot start is one
    :class:`ConfigurationError` before any work, not an error after simulating."""
    with launch(64, 64) as page:
        page.evaluate("1")


def is_video_file(path: Path) -> bool:
    """Whether ``path`` is a file of the video type its suffix names (by its first bytes), as
    :func:`save_video` writes them: MP4's ``ftyp`` box, WebM's EBML header, GIF's signature."""
    try:
        with path.open("rb") as f:
            head = f.read(12)
    except OSError:
        return False
    suffix = path.suffix.lower()
    if suffix == ".mp4":
        return head[4:8] == b"ftyp"
    if suffix == ".webm":
        return head.startswith(b"\x1a\x45\xdf\xa3")
    return suffix == ".gif" and head[:6] in (b"GIF87a", b"GIF89a")


def parse_size(text: str) -> tuple[int, int]:
    """``"1280x720"`` as (1280, 720), checked like ``size`` of :func:`save_video`."""
    parts = text.lower().replace("×", "x").split("x")
    try:
        size = tuple(int(p) for p in parts)
    except ValueError:
        size = ()
    if len(size) != 2:
        raise ConfigurationError(
            f"size: expected WIDTHxHEIGHT in pixels, e.g. 1280x720, got {text!r}"
        )
    return _check_size(size)


def _check_size(size: Sequence[int]) -> tuple[int, int]:
    try:
        width, height = (int(x) for x in size)
    except (TypeError, ValueError):
        raise ConfigurationError(
            f"size: expected (width, height) in pixels, got {size!r}"
        ) from None
    if (width, height) != tuple(size) or not all(
        64 <= x <= 3840 and x % 2 == 0 for x in (width, height)
    ):
        raise ConfigurationError(
            f"size: expected even whole numbers of pixels from 64 to 3840, got {tuple(size)}"
        )
    return width, height


def _encoder() -> Callable[..., Any]:
    """imageio-ffmpeg's ``write_frames``, or an error saying how to install it."""
    try:
        import imageio_ffmpeg
    except ImportError:
        raise MissingDependencyError(
            "video export", "the encoder imageio-ffmpeg", INSTALL
        ) from None
    try:
        imageio_ffmpeg.get_ffmpeg_exe()
    except RuntimeError as err:
        raise MissingDependencyError(
            "video export", f"an ffmpeg binary ({err})", f"{INSTALL} (a wheel with its binary)"
        ) from None
    write: Callable[..., Any] = imageio_ffmpeg.write_frames
    return write


def chromium_path() -> str:
    """The Chromium executable on ``PATH`` (:data:`BROWSERS`), or an error saying how to
    install one."""
    for name in BROWSERS:
        found = shutil.which(name)
        if found:
            return found
    raise MissingDependencyError(
        "video export",
        "the Chromium browser",
        "apt-get install chromium (or put chromium on PATH)",
    )


def _launcher() -> Callable[[int, int], Any]:
    """A function that opens a page of (width, height) CSS pixels in headless Chromium (a context
    manager), or an error saying what to install."""
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        raise MissingDependencyError("video export", "playwright", INSTALL) from None
    executable = chromium_path()

    @contextmanager
    def open_page(width: int, height: int) -> Iterator[Any]:
        with sync_playwright() as p:
            try:
                browser = p.chromium.launch(
                    executable_path=executable, args=list(CHROMIUM_ARGS), headless=True
                )
            except Exception as err:  # playwright's Error: the browser did not start
                first = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
                raise ConfigurationError(
                    f"Chromium ({executable}) could not start: {first[:200]}; check that it runs "
                    f"({executable} --headless --version)"
                ) from None
            try:
                yield browser.new_page(viewport={"width": width, "height": height})
            finally:
                browser.close()

    return open_page


def wait_until(page: Any, expression: str, timeout: float) -> Any:
    """Poll the JavaScript ``expression`` on ``page`` until it is truthy; its value.

    Playwright's ``wait_for_function`` evaluates its predicate string with ``eval`` inside the
    page, which the recording's Content Security Policy (no ``'unsafe-eval'``) refuses whenever
    the predicate is not already true on the first try; ``page.evaluate`` is not subject to it.

    Raises:
        TimeoutError: ``expression`` still falsy after ``timeout`` [s].
    """
    import time

    end = time.monotonic() + timeout
    while True:
        value = page.evaluate(expression)
        if value:
            return value
        if time.monotonic() > end:
            raise TimeoutError(f"{expression!r} still false after {timeout:g} s")
        time.sleep(0.05)


def _film(
    launch: Callable[[int, int], Any],
    page_path: Path,
    times: np.ndarray,
    width: int,
    height: int,
    panel: bool,
) -> Iterator[np.ndarray]:
    """Open the page, wait until it is ready, and yield an RGB frame (height, width, 3) per time."""
    from PIL import Image

    with launch(width, height) as page:
        page.goto(page_path.as_uri())
        wait_until(page, "window.pinarm && (window.pinarm.ready || window.pinarm.error)", 120.0)
        error = page.evaluate("window.pinarm.error")
        if error:
            raise ConfigurationError(f"the page could not start in Chromium: {error}")
        page.evaluate(_CAPTURE, bool(panel))
        for t in times:
            page.evaluate(_SEEK, float(t))
            shot = Image.open(io.BytesIO(page.screenshot(type="png"))).convert("RGB")
            if shot.size != (width, height):
                shot = shot.resize((width, height))
            yield np.asarray(shot, dtype=np.uint8)
