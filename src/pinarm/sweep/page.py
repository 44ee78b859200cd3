"""``sweep.html``: one self-contained page of a sweep — summary, figures (embedded PNGs) and the
best and worst rollouts as animations (``pinarm.viz`` pages inlined in ``srcdoc`` iframes)."""

from __future__ import annotations

import base64
import html
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pinarm.style import CONTROLLER_STYLES
from pinarm.sweep.metrics import METRICS
from pinarm.sweep.pareto import pareto_mask

CSS = """
body { font-family: system-ui, sans-serif; max-width: 64em; margin: 2em auto; padding: 0 1em;
       line-height: 1.5; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: right; }
td:first-child, th:first-child { text-align: left; } th { background: #eee; }
figure { margin: 1em 0 2em; } figure img { max-width: 100%; border: 1px solid #ddd; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; font-size: 0.85em; }
"""

PRIMARY = ("settling_time", "tracking_rms", "peak_torque")
"""The metric a sweep's scatter plots and best / worst rollouts use: the first one present."""


def primary_metric(columns: Sequence[str]) -> str:
    """The first of :data:`PRIMARY` among ``columns`` (the sweep's headline metric)."""
    return next((m for m in PRIMARY if m in columns), "peak_torque")


def _color(kind: str) -> str:
    style = CONTROLLER_STYLES.get(kind)
    return style.color if style else "#555555"


def _figure(ncols: int, nrows: int = 1) -> Any:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4.2 * ncols, 3.2 * nrows), layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False)
    return fig, axes.ravel()


def write_figures(table: Any, params: Sequence[str], folder: Path) -> list[tuple[str, Path]]:
    """Distributions, success rate, parameter scatter and a Pareto plot, as PNGs in ``folder``.

    Args:
        table: the sweep's DataFrame with a ``controller`` column.
        params: the parameter columns.
        folder: where to write.

    Returns:
        (caption, path) of each PNG.
    """
    out: list[tuple[str, Path]] = []
    groups = list(dict.fromkeys(table["controller"]))
    metrics = [m for m in METRICS if m in table.columns and m != "success"]
    primary = primary_metric(metrics)
    fig, axes = _figure(min(len(metrics), 4), (len(metrics) + 3) // 4)
    for ax, name in zip(axes, metrics, strict=False):
        every = table[name].to_numpy(dtype=float)
        every = every[np.isfinite(every)]
        if every.size:
            lo, hi = float(every.min()), float(every.max())
            span = max(hi - lo, 1e-3 * max(abs(hi), 1.0))
            bins = np.linspace(lo - 0.05 * span, hi + 0.05 * span, 31)
            for g in groups:
                values = table.loc[table["controller"] == g, name].to_numpy(dtype=float)
                ax.hist(values[np.isfinite(values)], bins=bins, alpha=0.55, color=_color(g))
        ax.set_xlabel(f"{name} [{METRICS[name]}]" if METRICS[name] else name)
        ax.set_ylabel("rollouts")
        ax.ticklabel_format(axis="x", useOffset=False)
    for ax in axes[len(metrics) :]:
        ax.set_visible(False)
    _legend(fig, groups)
    out.append(
        (
            "Distributions of the metrics over the rollouts (NaN left out)",
            _save(fig, folder, "distributions.png"),
        )
    )
    fig, (ax,) = _figure(1)
    rates = [float(table.loc[table["controller"] == g, "success"].mean()) for g in groups]
    ax.bar(groups, [100 * r for r in rates], color=[_color(g) for g in groups])
    ax.set_ylabel("success [%]")
    ax.set_ylim(0, 105)
    out.append(
        (
            "Share of rollouts that reached the end without blowing up",
            _save(fig, folder, "success.png"),
        )
    )
    shown = [p for p in params if p in table.columns and table[p].nunique() > 1][:4]
    if shown:
        fig, axes = _figure(len(shown))
        for ax, p in zip(axes, shown, strict=True):
            for g in groups:
                part = table[table["controller"] == g]
                ax.scatter(part[p], part[primary], s=8, alpha=0.6, color=_color(g), label=g)
            ax.set_xlabel(p)
            ax.set_ylabel(f"{primary} [{METRICS[primary]}]")
        _legend(fig, groups)
        out.append((f"{primary} against each varied parameter", _save(fig, folder, "scatter.png")))
    second = next((m for m in ("peak_torque", "chattering") if m in metrics and m != primary), None)
    if second is not None:
        fig, (ax,) = _figure(1)
        for g in groups:
            part = table[table["controller"] == g]
            xy = part[[primary, second]].to_numpy(dtype=float)
            front = pareto_mask(xy)
            ax.scatter(xy[:, 0], xy[:, 1], s=8, alpha=0.35, color=_color(g), label=g)
            order = np.argsort(xy[front, 0])
            ax.plot(xy[front, 0][order], xy[front, 1][order], "o-", color=_color(g), ms=4)
        ax.set_xlabel(f"{primary} [{METRICS[primary]}]")
        ax.set_ylabel(f"{second} [{METRICS[second]}]")
        ax.legend(fontsize="small")
        out.append(
            (
                f"Pareto front of {primary} and {second} (both minimised), per controller",
                _save(fig, folder, "pareto.png"),
            )
        )
    return out


def _legend(fig: Any, groups: Sequence[str]) -> None:
    from matplotlib.patches import Patch

    handles = [Patch(color=_color(g), alpha=0.7, label=g) for g in groups]
    fig.legend(handles=handles, loc="outside upper center", ncols=len(groups), fontsize="small")


def _save(fig: Any, folder: Path, name: str) -> Path:
    path = folder / name
    fig.savefig(path, dpi=110)
    return path


def summary_rows(table: Any) -> list[list[str]]:
    """Per controller: rollouts, success rate and the median / 95th percentile of the metrics."""
    metrics = [m for m in METRICS if m in table.columns and m != "success"]
    rows = []
    for g in dict.fromkeys(table["controller"]):
        part = table[table["controller"] == g]
        row = [str(g), str(len(part)), f"{100 * part['success'].mean():.1f} %"]
        for m in metrics:
            v = part[m].to_numpy(dtype=float)
            v = v[np.isfinite(v)]
            row.append(f"{np.median(v):.3g} / {np.percentile(v, 95):.3g}" if v.size else "—")
        rows.append(row)
    return rows


def page(
    title: str,
    lines: Sequence[str],
    table: Any,
    figures: Sequence[tuple[str, Path]],
    animations: Sequence[tuple[str, str]],
    config_text: str,
) -> str:
    """The whole ``sweep.html``: text lines, the summary table, figures, animations, the config."""
    from pinarm.viz.html import iframe

    metrics = [m for m in METRICS if m in table.columns and m != "success"]
    head = ["controller", "rollouts", "success"] + [f"{m} median / p95" for m in metrics]
    rows = "".join(
        "<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>"
        for r in summary_rows(table)
    )
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title><style>{CSS}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
        *(f"<p>{html.escape(line)}</p>" for line in lines),
        "<table><thead><tr>"
        + "".join(f"<th>{html.escape(h)}</th>" for h in head)
        + "</tr></thead>",
        f"<tbody>{rows}</tbody></table>",
    ]
    for caption, path in figures:
        data = base64.b64encode(path.read_bytes()).decode("ascii")
        parts.append(
            f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>"
        )
    for caption, page_html in animations:
        parts += [f"<h2>{html.escape(caption)}</h2>", iframe(page_html)]
    parts += ["<h2>The config</h2>", f"<pre>{html.escape(config_text)}</pre>", "</body></html>"]
    return "\n".join(parts) + "\n"
