"""``sweep.html``: one self-contained page of a sweep that you can explore.

- the summary per controller, counting every rollout (:mod:`pinarm.sweep.summary`): finished,
  settled, and medians and 95th percentiles that say how many never settled;
- a histogram per metric and a scatter plot of any column against any, drawn by the page's own
  script (``explore.js``; no image, no library, no network), the controllers in their colors;
  hover shows a rollout's parameters and metrics; dragging across a histogram filters the table
  (double-click clears); +inf (never settled) has a bar of its own;
- the embedded rollouts (best, median and worst of each controller by the headline metric, more
  with ``--record N``, and for a gain search its Pareto front) as one
  :func:`pinarm.viz.batch.record_groups` view; clicking one in the scatter plot or the table
  plays it there;
- the table of every rollout and the config.

The page carries a Content-Security-Policy that forbids every request; the embedded view is a
``srcdoc`` iframe sharing the page's script nonce (it inherits the policy). Every text from the
config or the table (labels, parameter names) is put in as text, never as markup.

The PNGs :func:`write_figures` writes beside it are for reports; the page does not use them.
"""

from __future__ import annotations

import html
import json
import math
import secrets
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from pinarm.style import CONTROLLER_STYLES
from pinarm.sweep.metrics import METRICS
from pinarm.sweep.pareto import pareto_mask
from pinarm.sweep.record import primary_metric
from pinarm.sweep.summary import GroupSummary, describe, label, summary_table

if TYPE_CHECKING:
    from pinarm.sweep.result import SweepResult
    from pinarm.viz.recording import Recording

_SCRIPT = Path(__file__).with_name("explore.js")

CSS = """
body { font-family: system-ui, sans-serif; max-width: 76em; margin: 2em auto; padding: 0 1em;
       line-height: 1.45; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.85em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: right; }
td:first-child, th:first-child { text-align: left; } th { background: #eee; }
th[title] { text-decoration: underline dotted; cursor: help; }
#sweep-hists { display: grid; grid-template-columns: repeat(auto-fill, minmax(17em, 1fr)); gap: 0.6em 1.2em; }
.hist canvas { cursor: crosshair; touch-action: none; }
.hist-title { font-size: 0.85em; } .hist-note { font-size: 0.75em; color: #666; min-height: 1em; }
#sweep-scatter canvas { cursor: pointer; }
#sweep-tip { position: fixed; display: none; background: rgba(255,255,255,0.96); border: 1px solid #999;
  padding: 4px 8px; font-size: 12px; pointer-events: none; max-width: 300px; z-index: 5; }
#sweep-table-box { max-height: 28em; overflow: auto; }
#sweep-table th { position: sticky; top: 0; }
tr.playable { cursor: pointer; } tr.playable td:first-child::before { content: "\\25b6  "; color: #777; }
.swatch { display: inline-block; width: 0.9em; height: 0.9em; margin-right: 0.35em; vertical-align: -0.1em; }
iframe { width: 100%; height: 560px; border: 1px solid #ddd; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; font-size: 0.85em; }
"""

_CSP = (
    "default-src 'none'; script-src 'nonce-{nonce}'; style-src 'unsafe-inline'; "
    "img-src data: blob:; worker-src blob:"
)


def color(kind: str) -> str:
    """A controller kind's color (:data:`pinarm.style.CONTROLLER_STYLES`), gray for others."""
    style = CONTROLLER_STYLES.get(kind)
    return style.color if style else "#555555"


def rgb(kind: str) -> tuple[float, float, float]:
    """:func:`color` as RGB in [0, 1]."""
    h = color(kind).lstrip("#")
    r, g, b = (int(h[i : i + 2], 16) / 255 for i in (0, 2, 4))
    return (r, g, b)


def _cell(value: Any) -> Any:
    """A table value for the page's JSON: a number to 5 significant digits, ``"inf"`` for +inf,
    ``null`` for NaN or nothing, a boolean as 1 / 0, anything else as text."""
    if value is None:
        return None
    if isinstance(value, bool | np.bool_):
        return int(bool(value))
    if isinstance(value, int | np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        v = float(value)
        if math.isnan(v) or v == -math.inf:
            return None
        if v == math.inf:
            return "inf"
        return float(f"{v:.5g}")
    return str(value)


def explorer_data(
    parts: Sequence[tuple[str, str, SweepResult]],
    embedded: Sequence[tuple[int, int]],
    fronts: Sequence[Mapping[str, Any]] = (),
) -> dict[str, Any]:
    """What the page's script reads: the controllers, the columns (with label and meaning), one
    row per rollout ``[controller, rollout, values…]`` and the embedded rollouts.

    Args:
        parts: (label, kind, :class:`~pinarm.sweep.SweepResult`) per controller.
        embedded: (controller, rollout) of every ghost of the embedded view, in order.
        fronts: Pareto fronts to draw: ``{"group", "x", "y", "rows"}`` (rows: positions in the
            page's rows).
    """
    params: list[str] = []
    metrics: list[str] = []
    for _, _, r in parts:
        params += [p for p in r.params if p != "plant" and p not in params]
        metrics += [m for m in r.metric_names if "[" not in m and m not in metrics]
    if "success" in metrics:
        metrics = [m for m in metrics if m != "success"] + ["success"]
    keys = params + metrics
    columns = [
        {"key": k, "label": label(k), "about": describe(k),
         "kind": "metric" if k in METRICS and k != "success" else "param",
         "empty": "never rose to the target, or failed" if k == "overshoot" else "failed"}
        for k in keys
    ]  # fmt: skip
    rows = []
    for gi, (_, _, r) in enumerate(parts):
        cols = r.columns
        for i in range(len(r)):
            rows.append(
                [
                    gi,
                    int(cols["index"][i]),
                    *[_cell(cols[k][i]) if k in cols else None for k in keys],
                ]
            )
    groups = [{"name": name, "color": color(kind)} for name, kind, _ in parts]
    varied = [p for p in params if len({row[2 + keys.index(p)] for row in rows}) > 1]
    primary = primary_metric(metrics)
    return {
        "groups": groups, "columns": columns, "rows": rows,
        "embedded": [list(e) for e in embedded], "fronts": list(fronts),
        "x": varied[0] if varied else keys[0], "y": primary if primary in keys else keys[-1],
    }  # fmt: skip


def pareto_fronts(
    parts: Sequence[tuple[str, str, SweepResult]], x: str, y: str, searched: Sequence[bool]
) -> list[dict[str, Any]]:
    """The Pareto front of ``x`` and ``y`` (both minimised) of each searched controller, as
    positions in the page's rows, and the rollout indices on it."""
    out = []
    start = 0
    for gi, (_, _, r) in enumerate(parts):
        if searched[gi] and x in r.columns and y in r.columns:
            xy = np.column_stack([np.asarray(r.columns[m], dtype=float) for m in (x, y)])
            ok = np.isfinite(xy).all(axis=1)
            mask = np.zeros(len(r), dtype=bool)
            if ok.any():
                mask[ok] = pareto_mask(xy[ok])
            positions = np.flatnonzero(mask)
            out.append({"group": gi, "x": x, "y": y, "rows": [start + int(i) for i in positions],
                        "rollouts": [int(r.columns["index"][i]) for i in positions]})  # fmt: skip
        start += len(r)
    return out


def page(
    title: str,
    lines: Sequence[str],
    summaries: Sequence[GroupSummary],
    data: Mapping[str, Any],
    view: Recording | None,
    config_text: str,
) -> str:
    """The whole ``sweep.html``.

    Args:
        title: the page's title (text).
        lines: paragraphs of text.
        summaries: the per-controller summaries.
        data: :func:`explorer_data`.
        view: the embedded rollouts' :class:`~pinarm.viz.Recording`, or ``None``.
        config_text: the config, shown as text.
    """
    nonce = secrets.token_urlsafe(16)
    head, table_rows = summary_table(summaries)
    about = {f"{label(m)}: median, p95": describe(m) for m in METRICS}
    heading = "".join(
        f'<th title="{html.escape(about[h])}">{html.escape(h)}</th>'
        if h in about
        else f"<th>{html.escape(h)}</th>"
        for h in head
    )
    swatches = {g["name"]: g["color"] for g in data["groups"]}
    body_rows = "".join(
        "<tr>"
        + "".join(
            (f'<td><span class="swatch" style="background:{swatches.get(r[0], "#555")}"></span>'
             f"{html.escape(c)}</td>") if k == 0 else f"<td>{html.escape(c)}</td>"
            for k, c in enumerate(r)
        )
        + "</tr>"
        for r in table_rows
    )  # fmt: skip
    cols = data["columns"]
    table_head = "".join(
        f'<th title="{html.escape(c["about"])}">{html.escape(c["label"])}</th>' for c in cols
    )
    payload = json.dumps(data, separators=(",", ":"), allow_nan=False)
    payload = payload.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f'<meta http-equiv="Content-Security-Policy" content="{_CSP.format(nonce=nonce)}">',
        f"<title>{html.escape(title)}</title><style>{CSS}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
        *(f"<p>{html.escape(line)}</p>" for line in lines),
        "<h2>Summary</h2>",
        "<p>Per controller: how many rollouts finished (reached the end without blowing up), how "
        "many settled within the band by the end, and each metric's median and 95th percentile "
        "(the worst joint of each rollout). A rollout that never settled counts as +inf in the "
        "settling time (shown as “&gt; T s”, T the time the run could show); overshoot is "
        "undefined for one that never rose to its target. Hover a heading for its meaning.</p>",
        f'<table id="sweep-summary"><thead><tr>{heading}</tr></thead>'
        f"<tbody>{body_rows}</tbody></table>",
        "<h2>Explore</h2>",
        "<p>Drag across a histogram to keep only the rollouts in that range (the table below and "
        "the scatter plot follow; double-click to clear). Hover a point for its rollout; a point "
        "with a black ring is embedded in the view below: click it (or its row) to play it.</p>",
        '<div id="sweep-hists"></div>',
        '<p><label>x <select id="sweep-x"></select></label> '
        '<label>y <select id="sweep-y"></select></label></p>',
        '<div id="sweep-scatter"></div>',
    ]
    if view is not None:
        parts += [
            "<h2>Embedded rollouts</h2>",
            "<p>Every embedded rollout as a ghost, the highlighted one opaque; the plots show the "
            "median and 5–95 % band of e, τ and s over the highlighted one's controller, with its "
            "own curves on top. Click a row of the view's list to highlight another.</p>",
            f'<iframe id="sweep-view" sandbox="allow-scripts" title="embedded rollouts" '
            f'srcdoc="{html.escape(view.html(nonce=nonce), quote=True)}"></iframe>',
        ]
    parts += [
        "<h2>Every rollout</h2>",
        '<p id="sweep-count"></p>',
        '<div id="sweep-table-box"><table id="sweep-table"><thead><tr><th>controller</th>'
        f'<th>rollout</th>{table_head}</tr></thead><tbody id="sweep-rows"></tbody></table></div>',
        "<h2>The config</h2>",
        f"<pre>{html.escape(config_text)}</pre>",
        '<div id="sweep-tip"></div>',
        f'<script type="application/json" id="pinarm-sweep-data">{payload}</script>',
        f'<script nonce="{nonce}">{_SCRIPT.read_text(encoding="utf-8")}</script>',
        "</body></html>",
    ]
    return "\n".join(parts) + "\n"


def _figure(ncols: int, nrows: int = 1) -> Any:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4.2 * ncols, 3.2 * nrows), layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False)
    return fig, axes.ravel()


def write_figures(
    table: Any, params: Sequence[str], folder: Path, summaries: Sequence[GroupSummary] = ()
) -> list[tuple[str, Path]]:
    """Distributions, finished / settled counts, parameter scatter, Pareto plot, as PNGs.

    Args:
        table: the sweep's DataFrame with a ``controller`` column.
        params: the parameter columns.
        folder: where to write.
        summaries: the per-controller summaries (for the finished / settled chart).

    Returns:
        (caption, path) of each PNG.
    """
    out: list[tuple[str, Path]] = []
    groups = list(dict.fromkeys(table["controller"]))
    metrics = [m for m in METRICS if m in table.columns and m != "success"]
    primary = primary_metric(metrics)
    fig, axes = _figure(min(len(metrics), 4) or 1, max(1, (len(metrics) + 3) // 4))
    for ax, name in zip(axes, metrics, strict=False):
        every = table[name].to_numpy(dtype=float)
        every = every[np.isfinite(every)]
        if every.size:
            lo, hi = float(every.min()), float(every.max())
            span = max(hi - lo, 1e-3 * max(abs(hi), 1.0))
            bins = np.linspace(lo - 0.05 * span, hi + 0.05 * span, 31)
            for g in groups:
                values = table.loc[table["controller"] == g, name].to_numpy(dtype=float)
                ax.hist(values[np.isfinite(values)], bins=bins, alpha=0.55, color=color(g))
        left = int((~np.isfinite(table[name].to_numpy(dtype=float))).sum())
        ax.set_xlabel(
            label(name) + (f"\n({left} never settled / undefined, not drawn)" if left else "")
        )
        ax.set_ylabel("rollouts")
        ax.ticklabel_format(axis="x", useOffset=False)
    for ax in axes[len(metrics) :]:
        ax.set_visible(False)
    _legend(fig, groups)
    out.append(
        ("Distributions of the metrics (finite values)", _save(fig, folder, "distributions.png"))
    )
    if summaries:
        fig, (ax,) = _figure(1)
        x = np.arange(len(summaries))
        ax.bar(x - 0.2, [s.finished for s in summaries], 0.4, color="#999", label="finished")
        settled = [s.settled or 0 for s in summaries]
        ax.bar(
            x + 0.2,
            settled,
            0.4,
            color=[color(g) for g in groups][: len(summaries)],
            label="settled",
        )
        ax.set_xticks(x, [s.group for s in summaries])
        ax.set_ylabel("rollouts")
        ax.legend(fontsize="small")
        out.append(
            (
                "Rollouts that finished, and that settled within the band",
                _save(fig, folder, "success.png"),
            )
        )
    shown = [p for p in params if p in table.columns and table[p].nunique() > 1][:4]
    if shown:
        fig, axes = _figure(len(shown))
        for ax, p in zip(axes, shown, strict=True):
            for g in groups:
                part = table[table["controller"] == g]
                ax.scatter(part[p], part[primary], s=8, alpha=0.6, color=color(g), label=g)
            ax.set_xlabel(p)
            ax.set_ylabel(label(primary))
        _legend(fig, groups)
        out.append((f"{primary} against each varied parameter", _save(fig, folder, "scatter.png")))
    second = next((m for m in ("peak_torque", "chattering") if m in metrics and m != primary), None)
    if second is not None:
        fig, (ax,) = _figure(1)
        for g in groups:
            part = table[table["controller"] == g]
            xy = part[[primary, second]].to_numpy(dtype=float)
            xy = xy[np.isfinite(xy).all(axis=1)]
            ax.scatter(xy[:, 0], xy[:, 1], s=8, alpha=0.35, color=color(g), label=g)
            if len(xy):
                front = pareto_mask(xy)
                order = np.argsort(xy[front, 0])
                ax.plot(xy[front, 0][order], xy[front, 1][order], "o-", color=color(g), ms=4)
        ax.set_xlabel(label(primary))
        ax.set_ylabel(label(second))
        ax.legend(fontsize="small")
        out.append(
            (f"Pareto front of {primary} and {second} (both minimised), per controller",
             _save(fig, folder, "pareto.png"))
        )  # fmt: skip
    return out


def _legend(fig: Any, groups: Sequence[str]) -> None:
    from matplotlib.patches import Patch

    handles = [Patch(color=color(g), alpha=0.7, label=g) for g in groups]
    fig.legend(handles=handles, loc="outside upper center", ncols=len(groups), fontsize="small")


def _save(fig: Any, folder: Path, name: str) -> Path:
    path = folder / name
    fig.savefig(path, dpi=110)
    return path
