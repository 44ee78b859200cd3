"""Figures of one run: the angles and their reference, the error and the torque, one panel per joint.

The run is drawn in its controller's color in the study's figures (:mod:`pinarm.style`), the
reference as a black dotted line, as in the report.

``pinarm simulate`` writes them as ``tracking.png``, ``error.png`` and ``torque.png``. matplotlib is
imported when a figure is drawn, not with this module.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from pinarm.simulation.result import SimulationResult

FIGURES = ("tracking", "error", "torque")
"""The figures :func:`write_plots` writes, as ``<name>.png``."""


def write_plots(result: SimulationResult, out: Path, title: str) -> list[Path]:
    """Write tracking.png (q and q_ref), error.png (e) and torque.png (τ), one panel per joint.

    Each panel's axis is labelled in its joint's units: rad and N·m for a revolute or continuous
    joint, m and N for a prismatic one (``result.position_units``, ``result.effort_units``).

    Args:
        result: the run.
        out: an existing folder to write the figures to.
        title: the title above each figure's first panel.

    Returns:
        The paths written, in the order of :data:`FIGURES`.
    """
    from matplotlib.figure import Figure

    from pinarm.controllers.factory import kind_of
    from pinarm.style import CONTROLLER_STYLES, PALETTE

    kind = kind_of(result.controller)
    color = CONTROLLER_STYLES[kind].color if kind else PALETTE["blue"]
    looks: dict[str, dict[str, Any]] = {
        "q": {"color": color},
        "q_ref": {"color": PALETTE["black"], "ls": ":", "lw": 1.6},
        "e": {"color": color},
        "τ": {"color": color},
    }
    nv = result.e.shape[1]
    position = result.position_units or ("rad",) * nv
    effort = result.effort_units or ("N·m",) * nv
    panels = {
        "tracking": (lambda j: f"q [{position[j]}]", [(result.q, "q"), (result.q_ref, "q_ref")]),
        "error": (lambda j: f"e = q − q_ref [{position[j]}]", [(result.e, "e")]),
        "torque": (lambda j: f"τ [{effort[j]}]", [(result.tau, "τ")]),
    }
    paths = []
    for name in FIGURES:
        ylabel, curves = panels[name]
        fig = Figure(figsize=(8, 1.0 + 1.6 * nv), layout="constrained")
        axes = fig.subplots(nv, 1, sharex=True, squeeze=False)[:, 0]
        for j, ax in enumerate(axes):
            for data, label in curves:
                ax.plot(result.t, data[:, j], label=label, **{"lw": 1.2, **looks[label]})
            ax.set_ylabel(
                f"{result.joint_names[j] if j < len(result.joint_names) else j}\n{ylabel(j)}",
                fontsize=8,
            )
            ax.grid(alpha=0.3)
        axes[0].set_title(title)
        if len(curves) > 1:
            axes[0].legend(fontsize=8)
        axes[-1].set_xlabel("t [s]")
        path = out / f"{name}.png"
        fig.savefig(path, dpi=110)
        paths.append(path)
    return paths
