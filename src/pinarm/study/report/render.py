"""The report's blocks rendered: GitHub-flavoured Markdown (``report.md``) and one self-contained
HTML file (``report.html``) that embeds every figure as a base64 ``data:`` URI, so the one file can
be mailed or opened offline; the animations are separate pages next to it, linked by relative file
names."""

from __future__ import annotations

import base64
import html
import re

from pinarm.study.report.blocks import (
    AnimationBlock,
    Block,
    Bullets,
    Heading,
    Paragraph,
    TableBlock,
)
from pinarm.study.report.table import Column, Table, format_value

WIDE = 6
"""A table with more columns than this (after the row name) whose columns are all per-joint pairs
is shown one row per run and joint ("long" form), so that it fits a page."""


def _header(c: Column, label: str | None = None) -> str:
    text = c.label if label is None else label
    return f"{text} [{c.unit}]" if c.unit else text


def _per_joint(table: Table) -> list[tuple[Column, Column, str]] | None:  # (θ1, θ2, label)
    """The columns as (joint 1, joint 2, label without the joint) pairs, or ``None`` when they
    are not all per-joint pairs (see :func:`~pinarm.study.report.table.per_joint`)."""
    cols = table.columns
    if len(cols) % 2:
        return None
    pairs = []
    for a, b in zip(cols[::2], cols[1::2], strict=True):
        base = a.key.removesuffix("_1")
        if not (a.key == f"{base}_1" and b.key == f"{base}_2" and a.label.endswith(" θ1")):
            return None
        pairs.append((a, b, a.label.removesuffix(" θ1")))
    return pairs


def _table_rows(table: Table) -> tuple[list[str], list[list[str]], int]:
    """The header, the body's cells, and how many body rows each row name spans (1, or 2 in
    the long form: one row per joint, the name on the first)."""
    pairs = _per_joint(table) if len(table.columns) > WIDE else None
    if pairs is None:
        header = [""] + [_header(c) for c in table.columns]
        body = [
            [str(row[0])]
            + [format_value(v, c.unit) for c, v in zip(table.columns, row[1:], strict=True)]
            for row in table.rows
        ]
        return header, body, 1
    header = ["", "joint"] + [_header(a, label) for a, _, label in pairs]
    index = {c.key: i for i, c in enumerate(table.columns)}
    body = []
    joints: tuple[list[Column], list[Column]] = ([a for a, _, _ in pairs], [b for _, b, _ in pairs])
    for row in table.rows:
        for j, cols in enumerate(joints):
            cells = [format_value(row[1 + index[c.key]], c.unit) for c in cols]
            body.append([str(row[0]) if j == 0 else "", f"θ{j + 1}", *cells])
    return header, body, 2


def to_markdown(blocks: list[Block]) -> str:
    """The report as GitHub-flavoured Markdown; figures link to the PNGs next to it."""
    lines: list[str] = []
    for b in blocks:
        if isinstance(b, Heading):
            lines += ["#" * b.level + " " + b.text, ""]
        elif isinstance(b, Paragraph):
            lines += [b.text, ""]
        elif isinstance(b, Bullets):
            lines += [f"- {item}" for item in b.items] + [""]
        elif isinstance(b, TableBlock):
            header, body, _ = _table_rows(b.table)
            lines += [f"**{b.table.title}**", ""]
            lines += ["| " + " | ".join(map(_cell, header)) + " |", "|" + "---|" * len(header)]
            lines += ["| " + " | ".join(map(_cell, row)) + " |" for row in body]
            lines += [""] + ([f"*{b.table.note}*", ""] if b.table.note else [])
        elif isinstance(b, AnimationBlock):
            a = b.animation
            lines += [f"▶ Animation: [{_link_text(a.title)}]({a.name}) — {a.caption}", ""]
        else:
            f = b.figure
            lines += [f"![{f.title}]({f.name})", "", f"*{f.title}.* {f.caption}", ""]
    return "\n".join(lines)


def _html_row(row: list[str], span: int, i: int) -> str:
    """A body row; in the long form the run's name spans its joints' rows."""
    if span == 1:
        return "<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>"
    first = f'<td rowspan="{span}">{html.escape(row[0])}</td>' if i % span == 0 else ""
    cls = ' class="group"' if i % span == 0 else ""
    joint = f'<td class="joint">{html.escape(row[1])}</td>'
    rest = "".join(f"<td>{html.escape(c)}</td>" for c in row[2:])
    return f"<tr{cls}>{first}{joint}{rest}</tr>"


def _cell(text: str) -> str:
    """A Markdown table cell: a literal ``|`` (as in |τ|) must be escaped."""
    return text.replace("|", "\\|")


def _link_text(text: str) -> str:
    """Markdown link text: brackets and backslashes escaped."""
    return re.sub(r"([\\\[\]])", r"\\\1", text)


def _inline(text: str) -> str:
    """Markdown's inline code, bold and italics as HTML, everything else escaped."""
    out = html.escape(text, quote=False)
    out = re.sub(r"`([^`]+)`", r"<code>\1</code>", out)
    out = re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", out)
    return re.sub(r"(?<![\w*])\*([^*\s][^*]*)\*(?![\w*])", r"<em>\1</em>", out)


CSS = """
body { font-family: system-ui, sans-serif; max-width: 60em; margin: 2em auto; padding: 0 1em;
       line-height: 1.5; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: right; }
td:first-child, th:first-child { text-align: left; }
th { background: #eee; } td[rowspan] { vertical-align: top; text-align: left; }
tr.group td { border-top: 2px solid #999; } td.joint { text-align: left; }
caption { caption-side: top; font-weight: bold; text-align: left; padding-bottom: 0.3em; }
figure { margin: 1em 0 2em; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #444; } code { background: #f3f3f3; padding: 0 0.2em; }
.note { font-size: 0.85em; color: #555; margin-top: -1em; }
.animation { background: #f3f6fa; border-left: 3px solid #1f77b4; padding: 0.3em 0.6em; }
"""


def to_html(blocks: list[Block]) -> str:
    """The report as one HTML file with the figures embedded as base64 PNG data URIs."""
    title = next((b.text for b in blocks if isinstance(b, Heading)), "pinarm compare")
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title><style>{CSS}</style></head><body>",
    ]
    for b in blocks:
        if isinstance(b, Heading):
            parts.append(f"<h{b.level}>{_inline(b.text)}</h{b.level}>")
        elif isinstance(b, Paragraph):
            parts.append(f"<p>{_inline(b.text)}</p>")
        elif isinstance(b, Bullets):
            items = "".join(f"<li>{_inline(i)}</li>" for i in b.items)
            parts.append(f"<ul>{items}</ul>")
        elif isinstance(b, TableBlock):
            header, body, span = _table_rows(b.table)
            head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
            rows = "".join(_html_row(row, span, i) for i, row in enumerate(body))
            parts.append(
                f"<table><caption>{html.escape(b.table.title)}</caption>"
                f"<thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>"
            )
            if b.table.note:
                parts.append(f'<p class="note">{_inline(b.table.note)}</p>')
        elif isinstance(b, AnimationBlock):
            a = b.animation
            parts.append(
                f'<p class="animation">▶ Animation: <a href="{html.escape(a.name)}">'
                f"{html.escape(a.title)}</a> — {_inline(a.caption)}</p>"
            )
        else:
            f = b.figure
            data = base64.b64encode(f.path.read_bytes()).decode("ascii")
            parts.append(
                f'<figure><img alt="{html.escape(f.title)}" src="data:image/png;base64,{data}">'
                f"<figcaption><strong>{html.escape(f.title)}.</strong> {_inline(f.caption)}"
                "</figcaption></figure>"
            )
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"
