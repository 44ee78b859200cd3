"""The result of a recording: meshcat commands that a static page or a live server plays."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pinarm.viz.command import Command
from pinarm.viz.html import LegendEntry, iframe, page


@dataclass(frozen=True)
class Recording:
    """An animation of one or more arms, as meshcat commands.

    Attributes:
        commands: the scene and the animation, in the order a viewer must apply them.
        fps: display rate [frames/s].
        speed: simulated seconds per displayed second.
        t0: simulation time of the first frame [s].
        t1: simulation time of the last frame [s].
        frames: number of display frames.
        title: the page's title (text).
        legend: one entry per arm.
        reference_color: the color of the reference marker and path, or ``None`` without one.
        panel: the plot panel's data (see :mod:`pinarm.viz.panel`), or ``None`` for no panel.
        player: more of the page's player data: a batch page's ghosts, rollout list and the
            lines drawn up to now (``"paths"``, replacing one per legend entry); see
            :mod:`pinarm.viz.batch`.
    """

    commands: tuple[Command, ...]
    fps: float
    speed: float
    t0: float
    t1: float
    frames: int
    title: str
    legend: tuple[LegendEntry, ...]
    reference_color: tuple[float, float, float] | None = None
    panel: dict[str, Any] | None = field(default=None, repr=False, compare=False)
    player: dict[str, Any] | None = field(default=None, repr=False, compare=False)

    @property
    def duration(self) -> float:
        """How long the animation plays at its speed [s]."""
        return (self.frames - 1) / self.fps

    def html(self, nonce: str | None = None) -> str:
        """The self-contained page: meshcat's viewer inline, the commands embedded, no URL
        (``nonce``: its scripts' nonce, for a page inside another page; default a fresh one)."""
        return page(
            self.commands,
            title=self.title,
            legend=self.legend,
            reference=self.reference_color,
            player={
                "clock": {
                    "t0": self.t0,
                    "t1": self.t1,
                    "fps": self.fps,
                    "speed": self.speed,
                    "frames": self.frames,
                },
                "paths": [
                    ["meshcat", f"run{i}", "ee_path", "<object>"] for i in range(len(self.legend))
                ],
                "panel": self.panel,
                **(self.player or {}),
            },
            nonce=nonce,
        )

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write :meth:`html` to ``path`` (UTF-8), creating its folder, and return the path.

        Like ``Path.write_text``, this replaces whatever file is at ``path`` and raises
        ``OSError`` when it cannot write there; ``pinarm animate --out`` is the guarded way (it
        writes only ``.html`` files and overwrites only pages pinarm wrote, unless ``--force``).
        """
        out = Path(path)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(self.html(), encoding="utf-8")
        return out

    def save_video(
        self,
        path: str | os.PathLike[str],
        fps: float = 30.0,
        size: tuple[int, int] = (1280, 720),
        *,
        panel: bool = True,
    ) -> Path:
        """Film the page in headless Chromium and write ``path`` (.mp4, .webm or .gif); see
        :func:`pinarm.viz.video.save_video` (needs ``pip install 'pinarm[video]'`` and chromium)."""
        from pinarm.viz.video import save_video

        return save_video(self, path, fps=fps, size=size, panel=panel)

    def __repr__(self) -> str:
        arms = ", ".join(entry.label for entry in self.legend)
        size = sum(len(c.data) for c in self.commands)
        return (
            f"<Recording {self.title!r}: {len(self.legend)} arm(s) [{arms}], "
            f"{self.duration:.2f} s at {self.fps:g} fps ({self.frames} frames), "
            f"{size / 1e6:.2f} MB of commands>"
        )

    def _repr_html_(self) -> str:
        return iframe(self.html())

    def _repr_mimebundle_(self, include: Any = None, exclude: Any = None) -> dict[str, str]:
        """What Jupyter shows for a bare ``rec``: the page once, in an iframe's ``srcdoc`` (JupyterLab,
        classic Notebook and VS Code all draw it), and one line of text, not the commands."""
        return inline(self, iframe(self.html()))


def inline(recording: Recording, element: str) -> dict[str, str]:
    """A display bundle: ``element`` (an iframe holding the page) as HTML, the recording's
    one-line ``repr`` as text."""
    return {"text/html": element, "text/plain": repr(recording)}
