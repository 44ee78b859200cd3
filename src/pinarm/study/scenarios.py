"""The pieces the experiments are built from: controllers from the config, references, disturbances."""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

import pinarm
from pinarm.arm import Arm
from pinarm.references.base import Reference, RefSample
from pinarm.study.config import StudyConfig

LABELS = {"pid": "PID", "smc": "SMC", "ctc": "CTC-PD", "none": "zero torque"}
"""How each controller is named in tables and legends."""


def label(kind: str, switching: str | None = None) -> str:
    """A controller's display name, e.g. ``"SMC (sat)"``."""
    return f"{LABELS[kind]} ({switching})" if switching else LABELS[kind]


def make_controller(
    kind: str, config: StudyConfig, model_arm: Arm, *, switching: str | None = None
) -> Any:
    """A fresh controller of the study.

    Args:
        kind: ``"pid"``, ``"smc"``, ``"ctc"`` or ``"none"``.
        config: the gains.
        model_arm: the arm the model-based controllers believe in (the nominal arm).
        switching: the SMC's switching function; default ``config.smc.switching``.
    """
    if kind == "pid":
        p = config.pid
        return pinarm.PID(p.kp, p.ki, p.kd, derivative=p.derivative)
    if kind == "smc":
        c = config.smc
        return pinarm.SlidingMode(model_arm, c.lam, c.k, c.phi, switching=switching or c.switching)
    if kind == "ctc":
        return pinarm.ComputedTorquePD(model_arm, config.ctc.kp, config.ctc.kd)
    if kind == "none":
        return pinarm.ZeroTorque()
    raise ValueError(f"unknown controller kind {kind!r}")


class StepSequence(Reference):
    """Piecewise-constant targets: ``targets[k]`` from ``times[k]`` on, a chain of
    :class:`pinarm.Step` each starting where the previous one ends.

    Args:
        initial: the pose before the first step (the reference's :attr:`start`) [rad].
        times: the switching times, increasing [s].
        targets: one joint configuration per time [rad].
    """

    def __init__(
        self, initial: npt.ArrayLike, times: Sequence[float], targets: Sequence[npt.ArrayLike]
    ) -> None:
        self.times = [float(t) for t in times]
        before = [initial, *targets[:-1]]
        self._steps = [
            pinarm.Step(x, t0=t, initial=b)
            for t, x, b in zip(self.times, targets, before, strict=True)
        ]
        self.n = self._steps[0].n

    def __call__(self, t: float) -> RefSample:
        """The reference at time ``t`` [s]: (q_d [rad], q̇_d [rad/s], q̈_d [rad/s²])."""
        return self._steps[max(bisect_right(self.times, t) - 1, 0)](t)


class StepDisturbance:
    """An external joint torque that switches on at ``t0`` and stays.

    Args:
        torque: the torque from ``t0`` on, one per joint [N·m].
        t0: the switching time [s].
    """

    def __init__(self, torque: npt.ArrayLike, t0: float) -> None:
        self.torque = np.array(torque, dtype=float)
        self.t0 = float(t0)
        self._zero = np.zeros_like(self.torque)

    def __call__(self, t: float) -> np.ndarray:
        """The disturbance torque at time ``t`` [s] (not to be modified by the caller) [N·m]."""
        return self.torque if t >= self.t0 else self._zero


def sim_options(config: StudyConfig) -> dict[str, Any]:
    """The simulator's keyword arguments shared by experiments A, B, C and E."""
    s = config.simulation
    return {"dt": s.dt, "integrator": s.integrator, "control_dt": s.control_dt}
