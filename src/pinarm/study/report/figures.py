"""The study's figures: one PNG each, drawn with matplotlib's Agg canvas (no display needed).

Colors and line styles come from :mod:`pinarm.style`: by controller kind, and in experiment D by
switching function; legends read :meth:`StudyResults.label`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from pinarm.simulation import SimulationResult
from pinarm.study.report.sliding import fig_phase_portrait, fig_sliding_variable
from pinarm.study.runner import StudyResults
from pinarm.style import CONTROLLER_STYLES, SWITCHING_STYLES

DPI = 110


@dataclass(frozen=True)
class FigureFile:
    """A written figure: ``name`` is the PNG's file name, ``caption`` a sentence for the report."""

    name: str
    title: str
    caption: str
    path: Path


def _line(r: StudyResults, kind: str) -> dict[str, Any]:
    """A controller's legend label and line style, by kind."""
    return {"label": r.label(kind), **CONTROLLER_STYLES[kind].kwargs()}


def _switching(name: str) -> dict[str, Any]:
    """An SMC switching function's legend label and line style (experiment D)."""
    return {"label": name, **SWITCHING_STYLES[name].kwargs()}


def _finish(ax: Axes, xlabel: str, ylabel: str, title: str = "", legend: bool = True) -> None:
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    if legend:
        ax.legend(fontsize=8, loc="best")


def fig_uncompensated(r: StudyResults) -> Figure:
    a = r.uncompensated
    t, q = a.run.t, a.run.q
    fig = Figure(figsize=(8, 7.5), layout="constrained")
    ax1, ax2, ax3 = fig.subplots(3, 1, sharex=True)
    ax1.plot(t, q[:, 0], label="θ1")
    ax1.plot(t, q[:, 1], label="θ2")
    _finish(ax1, "", "joint angle [rad]", "joint angles")
    ax2.plot(t, a.kinetic, color="tab:orange", label="kinetic T")
    ax2.plot(t, a.energy - a.kinetic, color="tab:green", label="potential V")
    ax2.plot(t, a.energy, color="k", label="total E = T + V")
    _finish(ax2, "", "energy [J]", "total energy (V = 0 at the base height)")
    ax3.plot(t, 1e6 * (a.energy - a.energy[0]), color="tab:purple", label="E(t) − E(0)")
    _finish(ax3, "time [s]", "energy drift [µJ]", "energy drift of the integrator")
    fig.suptitle(
        "A. Uncompensated arm (τ = 0) released at rest from q0 = "
        f"{list(r.config.uncompensated.q0)} rad (paper's Fig. 2)"
    )
    return fig


def _error(run: SimulationResult, joint: int) -> np.ndarray:
    """The joint's tracking error e = q − q_d [rad]: the simulator's :attr:`SimulationResult.e`."""
    return np.asarray(run.e[:, joint])


def _regulation_error(r: StudyResults, joint: int, paper: str) -> Figure:
    reg = r.regulation
    fig = Figure(figsize=(8, 4.5), layout="constrained")
    ax = fig.subplots()
    for kind, run in reg.runs.items():
        ax.plot(run.t, _error(run, joint), **_line(r, kind))
    for move in reg.moves[1:]:
        ax.axvline(move.t0, color="k", linewidth=0.8, linestyle=":")
    ax.axhline(0.0, color="k", linewidth=0.5)
    _finish(ax, "time [s]", f"tracking error e{joint + 1} = θ{joint + 1} − θ{joint + 1},d [rad]")
    names = " → ".join(["rest", *[m.name.split(" → ")[1] for m in reg.moves]])
    fig.suptitle(f"B. Joint {joint + 1} tracking error, steps {names} (paper's {paper})")
    return fig


def fig_regulation_torque(r: StudyResults) -> Figure:
    reg = r.regulation
    fig = Figure(figsize=(8, 6), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    for j, ax in enumerate(axes):
        for kind, run in reg.runs.items():
            ax.plot(run.t, run.tau[:, j], **_line(r, kind))
        _finish(ax, "time [s]" if j else "", f"τ{j + 1} [N·m]", f"joint {j + 1} torque")
    fig.suptitle("B. Control torques during the pick-and-place steps")
    return fig


def _tracking(r: StudyResults, joint: int, paper: str) -> Figure:
    c = r.tracking
    fig = Figure(figsize=(8, 6), layout="constrained")
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    first = next(iter(c.runs.values()))
    ax1.plot(
        first.t, first.q_ref[:, joint], color="k", linestyle=":", linewidth=2, label="reference"
    )
    for kind, run in c.runs.items():
        ax1.plot(run.t, run.q[:, joint], **_line(r, kind))
        ax2.plot(run.t, _error(run, joint), **_line(r, kind))
    ax2.axvline(r.config.tracking.transient, color="k", linewidth=0.8, linestyle=":")
    _finish(ax1, "", f"θ{joint + 1} [rad]", "joint angle and reference")
    _finish(
        ax2,
        "time [s]",
        f"error e{joint + 1} = θ{joint + 1} − θ{joint + 1},d [rad]",
        "tracking error (dotted line: end of the transient)",
    )
    fig.suptitle(f"C. Sinusoidal tracking, joint {joint + 1} (paper's {paper})")
    return fig


def fig_chattering_torque(r: StudyResults) -> Figure:
    d = r.chattering
    c = r.config.chattering
    fig = Figure(figsize=(10, 6), layout="constrained")
    axes = fig.subplots(2, 2, sharex="col")
    zoom = (c.window_start, min(c.window_start + 0.05, c.duration))
    for j in range(2):
        for name, run in d.runs.items():
            m = (run.t >= zoom[0]) & (run.t <= zoom[1])
            axes[j, 0].plot(run.t, run.tau[:, j], linewidth=0.8, **_switching(name))
            axes[j, 1].plot(run.t[m], run.tau[m, j], linewidth=1.0, **_switching(name))
        _finish(axes[j, 0], "time [s]" if j else "", f"τ{j + 1} [N·m]", f"joint {j + 1}, whole run")
        _finish(
            axes[j, 1],
            "time [s]" if j else "",
            f"τ{j + 1} [N·m]",
            f"joint {j + 1}, zoom {zoom[0]:g}–{zoom[1]:g} s (sliding phase)",
        )
    fig.suptitle(
        f"D. SMC torque with sign, sat and tanh switching, rest → pick, controller "
        f"sampled every {1e3 * c.control_dt:g} ms"
    )
    return fig


def fig_chattering_index(r: StudyResults) -> Figure:
    d = r.chattering
    names = list(d.runs)
    x = np.arange(len(names))
    fig = Figure(figsize=(9, 4), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    for j, shift in ((0, -0.2), (1, 0.2)):
        bars = ax1.bar(x + shift, [d.variation[n][j] for n in names], 0.4, label=f"joint {j + 1}")
        ax1.bar_label(bars, fmt="%.2g", fontsize=7)
        bars = ax2.bar(x + shift, [d.hf_share[n][j] for n in names], 0.4, label=f"joint {j + 1}")
        ax2.bar_label(bars, fmt="%.2g", fontsize=7)
    ax1.set_yscale("log")
    cutoff = r.config.chattering.cutoff
    for ax in (ax1, ax2):
        ax.set_xticks(x, names)
    _finish(ax1, "switching function", "total variation of τ per second [N·m/s]", "TV(τ)/s (log)")
    _finish(ax2, "switching function", "share of torque power [-]", f"power above {cutoff:g} Hz")
    fig.suptitle("D. Chattering index in the sliding phase")
    return fig


def fig_robustness(r: StudyResults) -> Figure:
    e = r.robustness
    c = r.config.robustness
    fig = Figure(figsize=(8, 6), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    for j, ax in enumerate(axes):
        for kind, run in e.runs.items():
            ax.plot(run.t, _error(run, j), **_line(r, kind))
        ax.axvline(c.disturbance_time, color="k", linewidth=0.8, linestyle=":")
        ax.axhline(0.0, color="k", linewidth=0.5)
        ax.set_ylim(-0.15, 0.15)
        _finish(
            ax,
            "time [s]" if j else "",
            f"error e{j + 1} = θ{j + 1} − θ{j + 1},d [rad]",
            f"joint {j + 1} (zoomed to ±0.15 rad; dotted: disturbance on)",
        )
    fig.suptitle(
        f"E1. Rest → pick with an unknown {c.payload:g} kg payload and a step "
        f"disturbance {list(c.disturbance)} N·m"
    )
    return fig


def fig_fairness(r: StudyResults) -> Figure:
    f = r.fairness
    lim = r.gains.torque_limit
    fig = Figure(figsize=(10, 6), layout="constrained")
    axes = fig.subplots(2, 2, sharex=True)
    for j in range(2):
        for kind, run in f.runs.items():
            axes[j, 0].plot(run.t, _error(run, j), **_line(r, kind))
            axes[j, 1].plot(run.t, run.tau[:, j], **_line(r, kind))
        for sign in (-1, 1):
            axes[j, 1].axhline(sign * lim[j], color="k", linewidth=0.8, linestyle=":")
        _finish(
            axes[j, 0],
            "time [s]" if j else "",
            f"error e{j + 1} = θ{j + 1} − θ{j + 1},d [rad]",
            f"joint {j + 1} tracking error",
        )
        _finish(
            axes[j, 1],
            "time [s]" if j else "",
            f"τ{j + 1} [N·m]",
            f"joint {j + 1} torque (dotted: ±{lim[j]:.3g} N·m limit)",
        )
    fig.suptitle("E2. Rest → pick with every controller under the same torque limit")
    return fig


FIGURES: tuple[tuple[str, str, str, Callable[[StudyResults], Figure]], ...] = (
    (
        "fig2_uncompensated.png",
        "Fig. 2 — uncompensated arm",
        "Joint angles and total energy of the arm without control.",
        fig_uncompensated,
    ),
    (
        "fig3_5_error_joint1.png",
        "Figs. 3 and 5 — joint 1 tracking error",
        "Joint 1 error e = q − q_d through both steps.",
        lambda r: _regulation_error(r, 0, "Figs. 3 and 5"),
    ),
    (
        "fig4_6_error_joint2.png",
        "Figs. 4 and 6 — joint 2 tracking error",
        "Joint 2 error e = q − q_d through both steps.",
        lambda r: _regulation_error(r, 1, "Figs. 4 and 6"),
    ),
    (
        "figB_torque.png",
        "Control torques of experiment B",
        "The torques that produce the responses above.",
        fig_regulation_torque,
    ),
    (
        "fig7_sine_joint1.png",
        "Fig. 7 — sinusoidal tracking, joint 1",
        "Joint 1 following the sinusoid, and its error e = q − q_d.",
        lambda r: _tracking(r, 0, "Fig. 7"),
    ),
    (
        "fig8_sine_joint2.png",
        "Fig. 8 — sinusoidal tracking, joint 2",
        "Joint 2 following the sinusoid, and its error e = q − q_d.",
        lambda r: _tracking(r, 1, "Fig. 8"),
    ),
    (
        "figS_sliding_variable.png",
        "The SMC's sliding variable s(t)",
        "s = ė + Λe per joint in B and C, with the boundary layer |s| ≤ Φ shaded.",
        fig_sliding_variable,
    ),
    (
        "figS_phase_portrait.png",
        "The SMC's phase portraits (e, ė)",
        "Each joint's error and its rate in B and C, with the sliding line ė = −Λe (dashed) and "
        "the boundary layer |ė + Λe| ≤ Φ (shaded).",
        fig_phase_portrait,
    ),
    (
        "figD_chattering_torque.png",
        "SMC torque: sign vs sat vs tanh",
        "Torque of each switching function, whole run and zoomed.",
        fig_chattering_torque,
    ),
    (
        "figD_chattering_index.png",
        "Chattering index",
        "Total variation per second and high-frequency power share.",
        fig_chattering_index,
    ),
    (
        "figE1_robustness.png",
        "Robustness: unknown payload and disturbance",
        "Errors e = q − q_d with a payload the controllers do not know.",
        fig_robustness,
    ),
    (
        "figE2_fairness.png",
        "Fairness: a common torque limit",
        "Errors e = q − q_d and torques under the same limit.",
        fig_fairness,
    ),
)
"""(file name, title, caption, drawing function) of every figure, in report order."""


def write_figures(results: StudyResults, out: Path) -> list[FigureFile]:
    """Draw every figure of :data:`FIGURES` into the folder ``out``."""
    written = []
    for name, title, caption, draw in FIGURES:
        fig = draw(results)
        path = out / name
        fig.savefig(path, dpi=DPI)
        written.append(FigureFile(name, title, caption, path))
    return written
