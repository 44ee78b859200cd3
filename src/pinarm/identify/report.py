""":meth:`Identification.report <pinarm.identify.Identification.report>`: one self-contained
``report.html`` (figures embedded as base64 PNG): measured against predicted torque per joint,
the residuals, and the base parameters with their σ bars."""

from __future__ import annotations

import base64
import html
import io
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from pinarm.arm import Arm
from pinarm.errors import ConfigurationError


class Identification(Protocol):
    """What the report reads of :class:`pinarm.identify.Identification`."""

    @property
    def arm(self) -> Arm: ...
    @property
    def base_parameters(self) -> Any: ...
    @property
    def parameters(self) -> Any: ...
    @property
    def friction(self) -> Any: ...
    @property
    def method(self) -> str: ...
    @property
    def samples(self) -> int: ...
    @property
    def condition_number(self) -> float: ...
    @property
    def preprocessing(self) -> tuple[str, ...]: ...
    @property
    def residual_rms(self) -> np.ndarray: ...
    @property
    def relative_rms(self) -> np.ndarray: ...
    def fitted(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]: ...


def _png(fig: Any) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90, bbox_inches="tight")
    return base64.b64encode(buf.getvalue()).decode("ascii")


def _figures(ident: Identification) -> list[tuple[str, str]]:
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    t, tau, pred = ident.fitted()
    arm = ident.arm
    nv = arm.nv
    out = []
    fig, axes = plt.subplots(nv, 2, figsize=(11, 2.0 * nv), squeeze=False, sharex=True)
    for j in range(nv):
        unit = arm.effort_units[j]
        ax = axes[j, 0]
        ax.plot(t, tau[:, j], color="#1f77b4", lw=1.0, label="measured")
        ax.plot(t, pred[:, j], color="#ff7f0e", lw=1.0, ls="--", label="predicted")
        ax.set_ylabel(f"{arm.joint_names[j]}\n[{unit}]", fontsize=8)
        axes[j, 1].plot(t, tau[:, j] - pred[:, j], color="#7f7f7f", lw=0.8)
        axes[j, 1].set_ylabel(f"residual [{unit}]", fontsize=8)
    axes[0, 0].legend(fontsize=8, loc="upper right")
    axes[-1, 0].set_xlabel("t [s]")
    axes[-1, 1].set_xlabel("t [s]")
    out.append(("Measured and predicted torque per joint, and the residual", _png(fig)))
    plt.close(fig)
    base = ident.base_parameters
    shown = base[base["excited"]]
    fig, ax = plt.subplots(figsize=(11, max(3.0, 0.22 * len(shown))))
    y = np.arange(len(shown))
    rel = shown["relative_sigma"].to_numpy(dtype=float)
    ax.barh(y, np.minimum(rel, 100.0), color="#2ca02c")
    ax.set_yticks(y, [n if len(n) < 60 else n[:57] + "…" for n in shown["name"]], fontsize=7)
    ax.set_xlabel("relative σ [%] (bars cut at 100 %)")
    ax.invert_yaxis()
    left = len(base) - len(shown)
    title = "Base parameters: relative standard error (3σ ≈ the 99.7 % interval)"
    if left:
        title += f"; {left} not excited, left out (kept at the prior)"
    out.append((title, _png(fig)))
    plt.close(fig)
    return out


def _table(frame: Any) -> str:
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in frame.columns)
    rows = []
    for _, row in frame.iterrows():
        cells = []
        for value in row:
            text = f"{value:.6g}" if isinstance(value, (float, np.floating)) else str(value)
            cells.append(f"<td>{html.escape(text)}</td>")
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return f"<table><tr>{head}</tr>{''.join(rows)}</table>"


def write_report(ident: Identification, folder: Path) -> Path:
    """Write ``folder/report.html`` (created if needed) and return its path."""
    if folder.exists() and not folder.is_dir():
        raise ConfigurationError(f"report: {folder} is a file, not a folder; give a folder")
    figures = _figures(ident)
    arm = ident.arm
    rms = ", ".join(
        f"{n}: {r:.3g} {u} ({100 * p:.2f} %)"
        for n, r, u, p in zip(
            arm.joint_names, ident.residual_rms, arm.effort_units, ident.relative_rms, strict=True
        )
    )
    parts = [
        f"<h1>Identification of {html.escape(arm.name)}</h1>",
        f"<p>{html.escape(ident.method)}; {ident.samples} samples; condition number of the "
        f"weighted base regressor {ident.condition_number:.4g}.</p>",
        "<h2>Preprocessing</h2><ul>"
        + "".join(f"<li>{html.escape(step)}</li>" for step in ident.preprocessing)
        + "</ul>",
        f"<p>Residual RMS (relative to the measured torque's RMS): {html.escape(rms)}.</p>",
    ]
    for caption, data in figures:
        parts.append(
            f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>"
        )
    parts += ["<h2>Base parameters</h2>", _table(ident.base_parameters)]
    parts += ["<h2>Friction</h2>", _table(ident.friction)]
    if ident.parameters is not None:
        parts += ["<h2>Link parameters (physically consistent)</h2>", _table(ident.parameters)]
    page = (
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>pinarm identify</title><style>"
        "body{font-family:sans-serif;max-width:1100px;margin:auto}table{border-collapse:collapse;"
        "font-size:12px}td,th{border:1px solid #ccc;padding:2px 6px}img{max-width:100%}"
        "</style></head><body>" + "".join(parts) + "</body></html>"
    )
    folder.mkdir(parents=True, exist_ok=True)
    out = folder / "report.html"
    tmp = folder / ".report.html.part"
    tmp.write_text(page, encoding="utf-8")
    tmp.replace(out)
    return out
