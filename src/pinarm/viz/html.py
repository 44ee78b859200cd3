"""One self-contained HTML page: meshcat's viewer inline, the scene as embedded commands.

The page needs no network and no server: meshcat 0.3.2's viewer bundle (``main.min.js``) is
inlined, each command is its msgpack encoding in base64 (an alphabet that cannot close a script),
and a Content-Security-Policy forbids every fetch, socket and script other than the page's own
two. Text from the caller (title, labels) is HTML-escaped; no name from a URDF reaches markup.
The animation starts once the scene is built, its textures are decoded and a first frame has been
drawn, so a long mesh upload does not eat the first seconds. :func:`iframe` holds a page for a
notebook cell.
"""

from __future__ import annotations

import base64
import html
import secrets
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import metadata
from pathlib import Path

from pinarm.errors import PinarmError
from pinarm.viz.command import Command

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
    clock: tuple[float, float] | None = None,
) -> str:
    """The page that plays ``commands`` in meshcat's viewer.

    Args:
        commands: meshcat commands in the order to apply them (animation last).
        title: the page's title, as text.
        legend: entries with ``label`` and ``color`` (RGB in [0, 1]) shown top left, as text.
        reference: the reference marker's color, to explain it in the legend, or ``None``.
        clock: ``(t0, speed)``: the legend shows the simulation time t0 + speed · (display
            time) [s] of the frame on screen; ``None`` shows no clock.
    """
    nonce = secrets.token_urlsafe(16)
    blobs = ",\n".join(f'"{base64.b64encode(c.data).decode("ascii")}"' for c in commands)
    return _TEMPLATE.format(
        nonce=nonce,
        generator=GENERATOR,
        title=html.escape(title),
        legend=_legend(title, legend, reference, clock),
        viewer=viewer_script(),
        commands=blobs,
    )


def iframe(page: str, *, height: int = 480) -> str:
    """An ``<iframe>`` element that holds ``page`` in its ``srcdoc`` attribute, HTML-escaped."""
    return (
        f'<iframe srcdoc="{html.escape(page, quote=True)}" '
        f'style="width: 100%; height: {int(height)}px; border: none" '
        'sandbox="allow-scripts" title="pinarm animation"></iframe>'
    )


def _legend(
    title: str,
    entries: Sequence[LegendEntry],
    reference: Sequence[float] | None,
    clock: tuple[float, float] | None,
) -> str:
    rows = [f'<div class="pinarm-title">{html.escape(title)}</div>']
    if clock is not None:
        t0, speed = (float(x) for x in clock)
        rows.append(
            f'<div id="pinarm-clock" data-t0="{t0!r}" data-speed="{speed!r}">t = {t0:.2f} s</div>'
        )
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
    rows.append('<div class="hint">Open Controls → Animations: play, pause, drag time</div>')
    return "\n".join(rows)


def _bands(colors: Sequence[Sequence[float]]) -> str:
    """A CSS gradient of equal, hard-edged bands, one per color."""
    n = len(colors)
    stops = [f"{_css(c)} {100 * i / n:.0f}% {100 * (i + 1) / n:.0f}%" for i, c in enumerate(colors)]
    return f"linear-gradient(90deg, {', '.join(stops)})"


def _css(rgb: Sequence[float]) -> str:
    r, g, b = (max(0, min(255, round(255 * float(c)))) for c in rgb)
    return f"rgb({r},{g},{b})"


_TEMPLATE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="default-src 'none'; script-src 'nonce-{nonce}'; style-src 'unsafe-inline'; img-src data: blob:; worker-src blob:">
{generator}
<title>{title}</title>
<style>
body {{ margin: 0; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
#pinarm-legend {{ position: absolute; left: 8px; top: 8px; padding: 6px 10px; font: 13px/1.5 sans-serif;
  background: rgba(255,255,255,0.85); border-radius: 4px; color: #222; pointer-events: none;
  max-width: min(34em, calc(100vw - 260px)); }}
#pinarm-clock {{ font-variant-numeric: tabular-nums; }}
#pinarm-legend .pinarm-title {{ font-weight: bold; }}
#pinarm-legend .swatch {{ display: inline-block; width: 14px; height: 10px; margin-right: 6px; }}
#pinarm-legend .line {{ height: 3px; vertical-align: middle; }}
#pinarm-legend .dot {{ border-radius: 50%; width: 10px; }}
#pinarm-legend .hint {{ color: #666; font-size: 11px; }}
</style>
</head>
<body>
<div id="meshcat-pane"></div>
<div id="pinarm-legend">
{legend}
</div>
<script nonce="{nonce}" id="meshcat-viewer">
{viewer}
</script>
<script nonce="{nonce}" id="pinarm-player">
(function () {{
  "use strict";
  var pending = 0;
  var load = MeshCat.THREE.ImageLoader.prototype.load;
  MeshCat.THREE.ImageLoader.prototype.load = function (url, onLoad, onProgress, onError) {{
    pending += 1;
    var done = function () {{ pending -= 1; }};
    return load.call(this, url,
      function (x) {{ done(); if (onLoad) onLoad(x); }}, onProgress,
      function (e) {{ done(); if (onError) onError(e); }});
  }};
  var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
  window.viewer = viewer;
  var commands = [
{commands}
  ];
  for (var i = 0; i < commands.length; i++) {{
    var text = atob(commands[i]);
    var bytes = new Uint8Array(text.length);
    for (var j = 0; j < text.length; j++) bytes[j] = text.charCodeAt(j);
    viewer.handle_command_bytearray(bytes);
  }}
  if (viewer.gui.__folders["Scene"]) viewer.gui.__folders["Scene"].close();
  var started = Date.now();
  window.pinarm = {{ready: false}};
  function start() {{
    if (pending > 0 && Date.now() - started < 20000) {{ setTimeout(start, 50); return; }}
    requestAnimationFrame(function () {{
      viewer.set_dirty();
      requestAnimationFrame(function () {{
        viewer.animator.play();
        window.pinarm.ready = true;
        document.body.setAttribute("data-pinarm", "playing");
      }});
    }});
  }}
  var clock = document.getElementById("pinarm-clock");
  function tick() {{
    var actions = viewer.animator.actions;
    if (clock && actions.length > 0) {{
      var a = actions[0];
      var shown = Math.max(0, Math.min(a.time, a.getClip().duration));
      var t = Number(clock.dataset.t0) + Number(clock.dataset.speed) * shown;
      clock.textContent = "t = " + t.toFixed(2) + " s";
    }}
    requestAnimationFrame(tick);
  }}
  if (clock) requestAnimationFrame(tick);
  if (document.readyState === "complete") start(); else window.addEventListener("load", start);
}})();
</script>
</body>
</html>
"""
