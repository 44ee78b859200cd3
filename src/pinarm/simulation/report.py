"""The report of one run: its metrics as a JSON-ready dict, and plots per joint (PNG files)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from pinarm.references import Reference, Step
from pinarm.simulation.result import SimulationResult


def experiment_metrics(
    result: SimulationResult, reference: Reference, start: np.ndarray, transient: float
) -> dict[str, Any]:
    """Tracking and torque metrics of a run (and step_info per joint for a step), JSON-ready."""
    from pinarm import metrics as m

    t, e, tau = result.t, result.e, result.tau
    enough = t.size >= 2  # a run that failed on its first steps has no metrics, only a message
    out: dict[str, Any] = {
        "success": result.success,
        "message": result.message,
        "joints": list(result.joint_names),
        "tracking": m.tracking_metrics(t, e).as_dict() if enough else None,
        "torque": {
            "peak": m.peak_torque(t, tau).tolist() if enough else None,
            "rms": m.rms_torque(t, tau).tolist() if enough else None,
        },
        "units": {
            "error": "rad (m for prismatic)",
            "torque": "N*m (N)",
            "time": "s",
            "overshoot": "%",
        },
    }
    if enough and t[-1] > transient:
        out["tracking_after_transient"] = m.tracking_metrics(t, e, after=transient).as_dict()
    if t.size >= 4 and result.dt > 0:
        cutoff = min(10.0, 0.4 / result.dt)
        out["torque"]["chattering"] = m.chattering_index(t, tau, cutoff=cutoff).as_dict()
    if isinstance(reference, Step) and t.size >= 2:
        angles = result.q_ref + e
        # step_info of a 1-D response is one StepInfo; a joint that does not move has none
        out["step_info"] = [
            None
            if reference.target[j] == start[j]
            else m.step_info(t, angles[:, j], start[j], reference.target[j])
            for j in range(e.shape[1])
        ]
    jsonable: dict[str, Any] = m.to_jsonable(out)
    return jsonable


def write_plots(result: SimulationResult, out: Path, title: str) -> list[Path]:
    """tracking.png (q and q_ref), error.png (e) and torque.png (τ), one panel per joint."""
    from matplotlib.figure import Figure

    angles = result.q_ref + result.e  # the measured angles, also for continuous joints
    panels = {
        "tracking": ("q [rad]", [(angles, "q"), (result.q_ref, "q_ref")]),
        "error": ("e = q − q_ref [rad]", [(result.e, "e")]),
        "torque": ("τ [N·m]", [(result.tau, "τ")]),
    }
    nv = result.e.shape[1]
    paths = []
    for name, (ylabel, curves) in panels.items():
        fig = Figure(figsize=(8, 1.0 + 1.6 * nv), layout="constrained")
        axes = fig.subplots(nv, 1, sharex=True, squeeze=False)[:, 0]
        for j, ax in enumerate(axes):
            for data, label in curves:
                ax.plot(
                    result.t, data[:, j], label=label, lw=1.2, ls="--" if label == "q_ref" else "-"
                )
            ax.set_ylabel(
                f"{result.joint_names[j] if j < len(result.joint_names) else j}\n{ylabel}",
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


def print_summary(result: SimulationResult, metrics: dict[str, Any], out: Path) -> None:
    """The console summary: the outcome, then RMS e, max |e| and peak |τ| per joint."""
    status = "ok" if result.success else "FAILED"
    print(f"{result.controller}: {status} — {result.message}")
    track, torque = metrics["tracking"] or {}, metrics["torque"]
    names = metrics["joints"]
    w = max(5, *(len(n) for n in names)) if names else 5
    print(f"  {'joint':<{w}} {'RMS e [rad]':>12} {'max |e| [rad]':>14} {'peak |τ| [N·m]':>15}")
    for j, name in enumerate(names):
        row = [track.get(key, [None] * len(names))[j] for key in ("rms", "max")]
        row.append((torque["peak"] or [None] * len(names))[j])
        cells = ["-" if x is None else f"{x:.4g}" for x in row]
        print(f"  {name:<{w}} {cells[0]:>12} {cells[1]:>14} {cells[2]:>15}")
    print(f"  wrote {out}/metrics.json, tracking.png, error.png, torque.png")
