"""The metrics of one run as a JSON-ready dict (``pinarm simulate``'s ``metrics.json``).

The run is read by its fields, not its type: any object with the arrays of a
:class:`~pinarm.simulation.SimulationResult` (``t``, ``e``, ``tau``, ``q_ref``) and its ``dt``,
``success``, ``message`` and ``joint_names`` will do, so the metrics need neither the simulator
nor the references.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
import numpy.typing as npt

from pinarm.metrics.jsonable import to_jsonable
from pinarm.metrics.step import step_info
from pinarm.metrics.torque import chattering_index, peak_torque, rms_torque
from pinarm.metrics.tracking import tracking_metrics

CHATTERING_CUTOFF = 10.0
"""The chattering index's cutoff [Hz], lowered to 0.4 / dt for a coarse run."""


class Run(Protocol):
    """What the metrics read of a run (a :class:`~pinarm.simulation.SimulationResult` has it)."""

    @property
    def t(self) -> np.ndarray: ...  # sample times, shape (N,) [s]
    @property
    def e(self) -> np.ndarray: ...  # e = q ⊖ q_ref, shape (N, nv) [rad]
    @property
    def tau(self) -> np.ndarray: ...  # applied torque, shape (N, nv) [N·m]
    @property
    def q_ref(self) -> np.ndarray: ...  # desired angles, shape (N, nv) [rad]
    @property
    def dt(self) -> float: ...  # the sampling step [s]
    @property
    def success(self) -> bool: ...
    @property
    def message(self) -> str: ...
    @property
    def joint_names(self) -> tuple[str, ...]: ...


def experiment_metrics(
    result: Run,
    transient: float,
    *,
    start: npt.ArrayLike | None = None,
    step_target: npt.ArrayLike | None = None,
) -> dict[str, Any]:
    """Tracking and torque metrics of a run, JSON-ready (NaN as ``None``).

    Args:
        result: the run.
        transient: tracking metrics are also given for ``t > transient`` [s] when the run is
            longer.
        start: the angles the run started from [rad], shape (nv,); with ``step_target``.
        step_target: for a step response, its target [rad], shape (nv,): adds ``step_info`` per
            joint (``None`` for a joint that does not move).

    Returns:
        ``success``, ``message``, ``joints``, ``tracking``, ``torque`` (``peak``, ``rms`` and,
        with 4 samples or more, ``chattering``), ``units``, and ``tracking_after_transient`` and
        ``step_info`` when they apply.
    """
    t, e, tau = result.t, result.e, result.tau
    enough = t.size >= 2  # a run that failed on its first steps has no metrics, only a message
    out: dict[str, Any] = {
        "success": result.success,
        "message": result.message,
        "joints": list(result.joint_names),
        "tracking": tracking_metrics(t, e).as_dict() if enough else None,
        "torque": {
            "peak": peak_torque(t, tau).tolist() if enough else None,
            "rms": rms_torque(t, tau).tolist() if enough else None,
        },
        "units": _units(result, e.shape[1]),
    }
    if enough and t[-1] > transient:
        out["tracking_after_transient"] = tracking_metrics(t, e, after=transient).as_dict()
    if t.size >= 4 and result.dt > 0:
        cutoff = min(CHATTERING_CUTOFF, 0.4 / result.dt)
        out["torque"]["chattering"] = chattering_index(t, tau, cutoff=cutoff).as_dict()
    if step_target is not None and enough:
        target = np.asarray(step_target, dtype=float)
        y0 = np.zeros_like(target) if start is None else np.asarray(start, dtype=float)
        angles = result.q_ref + e
        # step_info of a 1-D response is one StepInfo; a joint that does not move has none
        out["step_info"] = [
            None if target[j] == y0[j] else step_info(t, angles[:, j], y0[j], target[j])
            for j in range(e.shape[1])
        ]
    jsonable: dict[str, Any] = to_jsonable(out)
    return jsonable


def _units(result: Run, nv: int) -> dict[str, Any]:
    """The units of the metrics: ``error`` and ``torque`` the joints' common unit (``"rad or m"``
    when they differ), and ``joints`` each joint's position, velocity and effort unit."""
    position = tuple(getattr(result, "position_units", ())) or ("rad",) * nv
    velocity = tuple(getattr(result, "velocity_units", ())) or ("rad/s",) * nv
    effort = tuple(getattr(result, "effort_units", ())) or ("N·m",) * nv
    ascii_effort = [u.replace("·", "*") for u in effort]
    return {
        "error": " or ".join(dict.fromkeys(position)),
        "torque": " or ".join(dict.fromkeys(ascii_effort)),
        "time": "s",
        "overshoot": "%",
        "joints": {"position": list(position), "velocity": list(velocity), "effort": ascii_effort},
    }
