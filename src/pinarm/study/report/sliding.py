"""The sliding mode's own pictures: s(t) inside its boundary layer, and the phase portrait (e, ė)
with the sliding line ė = −Λe and the layer |ė + Λe| ≤ Φ, per joint, for the SMC runs of
experiments B (pick-and-place steps) and C (sinusoidal tracking).

With e = q − q_d the SMC's sliding variable is s = ė + Λe: the controller drives s into the layer
|s| ≤ Φ (reaching phase) and holds it there, where e decays along ė ≈ −Λe (sliding phase).
"""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from pinarm.simulation import SimulationResult
from pinarm.study.runner import StudyResults
from pinarm.style import CONTROLLER_STYLES, PALETTE

SMC = CONTROLLER_STYLES["smc"].color
LAYER = {"color": SMC, "alpha": 0.15, "linewidth": 0}
LINE = {"color": PALETTE["black"], "linewidth": 1.0}


def _runs(r: StudyResults) -> list[tuple[str, SimulationResult]]:
    """The SMC runs to show, with a short title each."""
    return [
        ("B. pick-and-place steps", r.regulation.runs["smc"]),
        ("C. sinusoidal tracking", r.tracking.runs["smc"]),
    ]


def _gains(r: StudyResults) -> tuple[np.ndarray, np.ndarray]:
    smc = r.gains.smc
    return np.asarray(smc["lam"], dtype=float), np.asarray(smc["phi"], dtype=float)


def _decorate(ax: Axes, xlabel: str, ylabel: str, title: str) -> None:
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="best")


def fig_sliding_variable(r: StudyResults) -> Figure:
    """s(t) per joint (rows) and run (columns), the boundary layer ±Φ shaded; a symmetric-log
    axis shows both the reaching phase (|s| ≫ Φ) and the sliding phase (|s| < Φ)."""
    lam, phi = _gains(r)
    runs = _runs(r)
    fig = Figure(figsize=(10, 6), layout="constrained")
    axes = fig.subplots(2, len(runs), sharex="col", squeeze=False)
    for col, (title, run) in enumerate(runs):
        if run.s is None:
            continue
        for j in range(2):
            ax = axes[j, col]
            ax.axhspan(
                -phi[j], phi[j], **LAYER, label=f"boundary layer |s| ≤ Φ = {phi[j]:.3g} rad/s"
            )
            ax.plot(run.t, run.s[:, j], color=SMC, linewidth=1.0, label=f"s{j + 1}(t)")
            ax.axhline(0.0, **LINE)
            ax.set_yscale("symlog", linthresh=float(phi[j]))
            _decorate(
                ax,
                "time [s]" if j else "",
                f"s{j + 1} = ė{j + 1} + Λ{j + 1} e{j + 1} [rad/s]",
                f"{title}, joint {j + 1} (Λ = {lam[j]:.3g} 1/s)",
            )
    fig.suptitle("SMC sliding variable s(t): reaching the boundary layer, then staying in it")
    return fig


JUMP = 0.02
"""A change of e in one sample larger than this [rad] is a step of the reference, not motion."""


def _broken(e: np.ndarray, de: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """e and ė with a NaN before each jump of the reference, so that no line joins the end of
    one move to the start of the next."""
    jumps = np.flatnonzero(np.abs(np.diff(e)) > JUMP) + 1
    return np.insert(e, jumps, np.nan), np.insert(de, jumps, np.nan)


def fig_phase_portrait(r: StudyResults) -> Figure:
    """ė against e per joint (columns) and run (rows): the trajectory, where each move starts,
    the sliding line ė = −Λe and the boundary layer −Λe − Φ ≤ ė ≤ −Λe + Φ."""
    lam, phi = _gains(r)
    runs = _runs(r)
    fig = Figure(figsize=(10, 4.2 * len(runs)), layout="constrained")
    axes = fig.subplots(len(runs), 2, squeeze=False)
    for row, (title, run) in enumerate(runs):
        for j in range(2):
            ax = axes[row, j]
            e, de = _broken(run.e[:, j], run.v[:, j] - run.v_ref[:, j])
            lo, hi = float(np.nanmin(e)), float(np.nanmax(e))
            pad = 0.1 * max(hi - lo, 1e-3)
            x = np.linspace(lo - pad, hi + pad, 50)
            ax.fill_between(
                x,
                -lam[j] * x - phi[j],
                -lam[j] * x + phi[j],
                **LAYER,
                label=f"boundary layer |ė + Λe| ≤ Φ = {phi[j]:.3g} rad/s",
            )
            ax.plot(
                x,
                -lam[j] * x,
                **LINE,
                linestyle="--",
                label=f"sliding line ė = −Λe, Λ = {lam[j]:.3g} 1/s",
            )
            ax.plot(e, de, color=SMC, linewidth=1.0, label="trajectory (e, ė)")
            starts = np.flatnonzero(np.isnan(np.r_[np.nan, e[:-1]]) & ~np.isnan(e))
            ax.plot(e[starts], de[starts], "o", color=SMC, markersize=5, label="start of a move")
            ax.set_xlim(x[0], x[-1])
            bottom, top = float(np.nanmin(de)), float(np.nanmax(de))
            margin = 0.1 * max(top - bottom, 1e-3) + phi[j]
            ax.set_ylim(bottom - margin, top + margin)
            ax.xaxis.set_major_locator(MaxNLocator(6))
            _decorate(
                ax,
                f"e{j + 1} = θ{j + 1} − θ{j + 1},d [rad]",
                f"ė{j + 1} [rad/s]",
                f"{title}, joint {j + 1}",
            )
    fig.suptitle("SMC phase portraits: the error reaches the sliding line and slides along it to 0")
    return fig
