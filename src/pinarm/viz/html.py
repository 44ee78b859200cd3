"""One self-contained HTML page: meshcat's viewer inline, the scene as embedded commands.

The page needs no network and no server: meshcat 0.3.2's viewer bundle (``main.min.js``) and the
scene are embedded deflated and base64-encoded (an alphabet that cannot close a script; see
:mod:`pinarm.viz.packing`), inflated by the browser's ``DecompressionStream``; the viewer runs as a
script carrying the page's nonce, and a Content-Security-Policy forbids every fetch, socket and
other script. Text from the caller (title, labels) is HTML-escaped; no name from a URDF reaches
markup. Below or beside the 3-D view: play/pause, a time slider, speed, loop and whole-path
controls, and a plot panel of the recorded signals whose cursor follows the animation.

The page's script contract (for video export and tests), ``window.pinarm``:

- ``ready``: ``true`` once the scene is built, its textures decoded and a first frame drawn
  (``<body data-pinarm="ready">`` too); ``error``: the message if the page could not start.
- ``t0``, ``t1`` [s]: the simulation times of the first and last frame; ``fps``, ``speed``,
  ``frames``, ``duration`` (display seconds at the recorded speed).
- ``seek(t)``: pause and show simulation time ``t`` [s] (clamped to [t0, t1]): arm, paths, clock,
  slider and plot cursors; returns a Promise that resolves once that frame has been drawn.
- ``time()``, ``play()``, ``pause()``, ``playing()``, ``setRate(r)`` (0.25–2), ``setLoop(on)``,
  ``setWholePath(on)``; ``layout({controls, panel, legend})`` shows or hides those parts (the
  3-D view resizes) and returns a Promise like ``seek``.

:func:`iframe` holds a page for a notebook cell.
"""

from __future__ import annotations

import html
import re
import secrets
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import metadata
from pathlib import Path
from typing import Any

from pinarm.errors import PinarmError
from pinarm.viz.command import Command
from pinarm.viz.packing import deflate64, pack

MESHCAT_VERSION = "0.3.2"
GENERATOR = '<meta name="generator" content="pinarm, meshcat viewer 0.3.2">'
"""The marker every page carries in its head, by which :func:`is_pinarm_page` knows it."""


@dataclass(frozen=True)
class LegendEntry:
    """One arm of a recording, as the page's legend names it.

    Attributes:
        label: the run's name (shown as text, never as markup).
        color: the RGB color of its end-effector path (and of its tint), in [0, 1].
        skipped: warnings for visuals that could not be shown.
        own_colors: for an arm drawn in its own colors (not tinted), those colors (RGB in
            [0, 1], at most four), which its swatch shows as bands, and ``color`` gets a row of
            its own as the path's; empty for a tinted arm, drawn in ``color``.
    """

    label: str
    color: tuple[float, float, float]
    skipped: list[str] = field(default_factory=list)
    own_colors: tuple[tuple[float, float, float], ...] = ()


def is_pinarm_page(path: Path) -> bool:
    """Whether the file ``path`` is a page pinarm wrote (its first 4 kB hold :data:`GENERATOR`)."""
    try:
        with path.open("rb") as f:
            head = f.read(4096)
    except OSError:
        return False
    return GENERATOR.encode() in head


def viewer_path() -> Path:
    """The installed meshcat viewer bundle, ``meshcat/viewer/dist/main.min.js``."""
    import meshcat

    return Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"


@lru_cache(maxsize=1)
def viewer_script() -> str:
    """meshcat's viewer bundle, checked to be version 0.3.2's (the one pinarm's commands fit)."""
    version = metadata.version("meshcat")
    if version != MESHCAT_VERSION:
        raise PinarmError(
            f"pinarm's viewer pages embed meshcat {MESHCAT_VERSION}'s viewer, but meshcat "
            f"{version} is installed: pip install meshcat=={MESHCAT_VERSION}"
        )
    script = viewer_path().read_text(encoding="utf-8")
    if "</script" in script.lower():
        raise PinarmError(f"{viewer_path()} contains '</script' and cannot be inlined")
    return script


def page(
    commands: Sequence[Command],
    *,
    title: str = "pinarm",
    legend: Sequence[LegendEntry] = (),
    reference: Sequence[float] | None = None,
    player: dict[str, Any] | None = None,
    nonce: str | None = None,
) -> str:
    """The page that plays ``commands`` in meshcat's viewer.

    Args:
        commands: meshcat commands in the order to apply them (animation last).
        title: the page's title, as text.
        legend: entries with ``label`` and ``color`` (RGB in [0, 1]) shown top left, as text.
        reference: the reference marker's color, to explain it in the legend, or ``None``.
        player: the animation's clock ``{"clock": {"t0", "t1", "fps", "speed", "frames"}}``, the
            scene paths of the lines drawn up to the current time (``"paths"``) and the plot
            panel's data (``"panel"``, see :mod:`pinarm.viz.panel`); ``None`` shows the scene
            with no controls.
        nonce: the scripts' nonce (default a fresh random one); a page held in another page's
            ``srcdoc`` iframe takes the outer page's, whose Content-Security-Policy it inherits.
    """
    nonce = nonce or secrets.token_urlsafe(16)
    script = _fill(
        _PLAYER.read_text(encoding="utf-8"),
        VIEWER=viewer_payload(),
        PAYLOAD=pack(commands, {"player": player}),
        GHOSTS=_GHOSTS.read_text(encoding="utf-8"),
    )
    has_panel = bool(player and player.get("panel"))
    return _fill(
        _TEMPLATE,
        NONCE=nonce,
        GENERATOR=GENERATOR,
        TITLE=html.escape(title),
        CLASS="" if has_panel else "no-panel",
        CONTROLS=_CONTROLS if player else "",
        LEGEND=_legend(title, legend, reference),
        SCRIPT=script,
    )


def _fill(template: str, **values: str) -> str:
    """``template`` with each ``%%NAME%%`` replaced by ``values[NAME]``, in one pass (so text that
    is put in is never searched again)."""
    return re.sub(r"%%([A-Z]+)%%", lambda m: values[m.group(1)], template)


@lru_cache(maxsize=1)
def viewer_payload() -> str:
    """meshcat's viewer bundle deflated and base64-encoded: 853 kB of script in 290 kB of page."""
    return deflate64(viewer_script().encode("utf-8"))


def iframe(page: str, *, height: int = 480) -> str:
    """An ``<iframe>`` element that holds ``page`` in its ``srcdoc`` attribute, HTML-escaped."""
    return (
        f'<iframe srcdoc="{html.escape(page, quote=True)}" '
        f'style="width: 100%; height: {int(height)}px; border: none" '
        'sandbox="allow-scripts" title="pinarm animation"></iframe>'
    )


def _legend(title: str, entries: Sequence[LegendEntry], reference: Sequence[float] | None) -> str:
    rows = [f'<div class="pinarm-title">{html.escape(title)}</div>']
    for entry in entries:
        look = _bands(entry.own_colors) if entry.own_colors else _css(entry.color)
        swatch = f'<span class="swatch" style="background:{look}"></span>'
        rows.append(f"<div>{swatch}{html.escape(entry.label)}</div>")
        if entry.own_colors:  # the arm is in its own colors: say what the path's color is
            swatch = f'<span class="swatch line" style="background:{_css(entry.color)}"></span>'
            rows.append(f"<div>{swatch}end-effector path</div>")
    if reference is not None:
        swatch = f'<span class="swatch dot" style="background:{_css(reference)}"></span>'
        rows.append(f"<div>{swatch}reference (desired end-effector position)</div>")
    return "\n".join(rows)


def _bands(colors: Sequence[Sequence[float]]) -> str:
    """A CSS gradient of equal, hard-edged bands, one per color."""
    n = len(colors)
    stops = [f"{_css(c)} {100 * i / n:.0f}% {100 * (i + 1) / n:.0f}%" for i, c in enumerate(colors)]
    return f"linear-gradient(90deg, {', '.join(stops)})"


def _css(rgb: Sequence[float]) -> str:
    r, g, b = (max(0, min(255, round(255 * float(c)))) for c in rgb)
    return f"rgb({r},{g},{b})"


_PLAYER = Path(__file__).with_name("player.js")
_GHOSTS = Path(__file__).with_name("ghosts.js")

_CONTROLS = """<div id="pinarm-controls" class="pinarm-ui">
<button id="pinarm-play" type="button" aria-label="play" title="play / pause (space)">&#9654;</button>
<input id="pinarm-slider" type="range" min="0" max="1" step="any" value="0" aria-label="time">
<span id="pinarm-clock">t = 0.00 s</span>
<label title="playback speed">speed <select id="pinarm-rate">
<option value="0.25">0.25&times;</option><option value="0.5">0.5&times;</option>
<option value="1" selected>1&times;</option><option value="2">2&times;</option></select></label>
<label><input id="pinarm-loop" type="checkbox"> loop</label>
<label title="draw the end-effector path for the whole run, not only up to now">
<input id="pinarm-whole" type="checkbox"> whole path</label>
</div>"""

_TEMPLATE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="default-src 'none'; script-src 'nonce-%%NONCE%%'; style-src 'unsafe-inline'; img-src data: blob:; worker-src blob:">
%%GENERATOR%%
<title>%%TITLE%%</title>
<style>
html, body { margin: 0; height: 100%; overflow: hidden; font: 13px/1.4 sans-serif; color: #222; }
body { display: grid; grid-template-columns: minmax(0, 1fr) clamp(220px, 30vw, 420px);
  grid-template-rows: minmax(0, 1fr) auto; }
body.no-panel { grid-template-columns: minmax(0, 1fr); }
body.no-panel #pinarm-panel { display: none; }
#pinarm-view { position: relative; grid-column: 1; grid-row: 1; min-height: 0; overflow: hidden; }
#meshcat-pane { width: 100%; height: 100%; overflow: hidden; }
#pinarm-panel { grid-column: 2; grid-row: 1 / span 2; display: flex; flex-direction: column;
  min-height: 0; overflow: hidden; border-left: 1px solid #ddd; background: #fff; padding: 4px 6px; }
.pinarm-plot { flex: 1 1 0; min-height: 60px; display: flex; flex-direction: column; }
.pinarm-plot canvas { flex: 1 1 0; min-height: 0; width: 100%; cursor: col-resize; touch-action: none; }
.pinarm-plot-title { font-size: 11px; color: #444; }
.pinarm-key { font-size: 11px; color: #444; display: flex; flex-wrap: wrap; gap: 2px 10px; }
.pinarm-key canvas { vertical-align: middle; margin-right: 3px; }
#pinarm-rollouts { flex: 0 1 auto; max-height: 34%; overflow: auto; font-size: 11px; margin-top: 4px; }
#pinarm-rollouts table { border-collapse: collapse; width: 100%; }
#pinarm-rollouts th { position: sticky; top: 0; background: #f2f2f2; text-align: left; }
#pinarm-rollouts td, #pinarm-rollouts th { padding: 1px 4px; border-bottom: 1px solid #eee; white-space: nowrap; }
#pinarm-rollouts tr[data-ghost] { cursor: pointer; }
#pinarm-rollouts tr.on { background: #ffe9a8; }
#pinarm-controls { grid-column: 1; grid-row: 2; display: flex; flex-wrap: wrap; align-items: center;
  gap: 4px 10px; padding: 4px 8px; background: #f2f2f2; border-top: 1px solid #ddd; }
#pinarm-controls label { white-space: nowrap; }
body.no-panel #pinarm-controls { grid-column: 1; }
#pinarm-slider { flex: 1 1 auto; min-width: 60px; }
#pinarm-play { width: 34px; }
#pinarm-clock { font-variant-numeric: tabular-nums; min-width: 6.5em; }
#pinarm-legend { position: absolute; left: 8px; top: 8px; padding: 6px 10px;
  background: rgba(255,255,255,0.85); border-radius: 4px; pointer-events: none;
  max-width: min(34em, max(14em, calc(100% - 260px))); }
#pinarm-legend .pinarm-title { font-weight: bold; }
#pinarm-legend .swatch { display: inline-block; width: 14px; height: 10px; margin-right: 6px; }
#pinarm-legend .line { height: 3px; vertical-align: middle; }
#pinarm-legend .dot { border-radius: 50%; width: 10px; }
@media (max-aspect-ratio: 1/1) {
  body { grid-template-columns: minmax(0, 1fr); grid-template-rows: minmax(0, 3fr) auto minmax(0, 2fr); }
  #pinarm-panel { grid-column: 1; grid-row: 3; border-left: none; border-top: 1px solid #ddd; }
}
@media (max-width: 559px) and (min-aspect-ratio: 1/1), (max-height: 299px) {
  body { grid-template-columns: minmax(0, 1fr); grid-template-rows: minmax(0, 1fr) auto; }
  #pinarm-panel { display: none; }  /* no room for plots: the 3-D view only */
}
</style>
</head>
<body class="%%CLASS%%">
<div id="pinarm-view">
<div id="meshcat-pane"></div>
<div id="pinarm-legend">
%%LEGEND%%
</div>
</div>
<div id="pinarm-panel" class="pinarm-ui"></div>
%%CONTROLS%%
<script nonce="%%NONCE%%" id="pinarm-player">
%%SCRIPT%%
</script>
</body>
</html>
"""
