"""The pieces the experiments are built from: controllers' gains, references, disturbances."""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from pinarm.references import Step
from pinarm.references.base import Reference, RefSample
from pinarm.study.config import StudyConfig
from pinarm.study.design import StudyGains


def controller_gains(
    kind: str, config: StudyConfig, gains: StudyGains, switching: str | None = None
) -> dict[str, Any]:
    """The keyword arguments of :func:`pinarm.controllers.factory.make_controller` for one of the
    study's controllers: the gains a run uses, and the config's PID derivative and SMC switching.

    Args:
        kind: ``"pid"``, ``"smc"``, ``"ctc"`` or ``"none"``.
        config: the settings (``pid.derivative``, ``smc.switching``).
        gains: the gains the run uses (:attr:`pinarm.study.StudyResults.gains`).
        switching: the SMC's switching function; default ``config.smc.switching``.
    """
    kwargs: dict[str, Any] = dict(gains.of(kind))
    if kind == "pid":
        kwargs["derivative"] = config.pid.derivative
    elif kind == "smc":
        kwargs["switching"] = switching or config.smc.switching
    return kwargs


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
            Step(x, t0=t, initial=b) for t, x, b in zip(self.times, targets, before, strict=True)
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
