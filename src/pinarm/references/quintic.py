"""A quintic point-to-point move: zero velocity and acceleration at both ends."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from pinarm._validate import joint_array
from pinarm.errors import ConfigurationError
from pinarm.references.base import Reference, RefSample, common_size, frozen


class Quintic(Reference):
    """Move from ``start`` to ``goal`` in ``duration`` seconds along a quintic polynomial.

    With τ = (t − t0) / T clipped to [0, 1] and Δ = goal − start,

    .. math::

        q_d = q_{start} + \\Delta\\,(10 \\tau^3 - 15 \\tau^4 + 6 \\tau^5), \\quad
        \\dot q_d = \\frac{\\Delta}{T} (30 \\tau^2 - 60 \\tau^3 + 30 \\tau^4), \\quad
        \\ddot q_d = \\frac{\\Delta}{T^2} (60 \\tau - 180 \\tau^2 + 120 \\tau^3),

    the unique quintic with zero velocity and acceleration at both ends. Before ``t0`` the
    reference holds ``start``, after ``t0 + duration`` it holds ``goal``.

    Args:
        start: the initial pose, shape (n,) [rad or m].
        goal: the final pose, shape (n,) [rad or m].
        duration: T [s], > 0.
        t0: when the move begins [s].
    """

    def __init__(
        self, start: npt.ArrayLike, goal: npt.ArrayLike, duration: float, t0: float = 0.0
    ) -> None:
        q0 = joint_array(start, "start")
        q1 = joint_array(goal, "goal")
        self.n = common_size({"start": q0, "goal": q1})
        if not (math.isfinite(duration) and duration > 0):
            raise ConfigurationError(f"duration: must be a finite time > 0 s, got {duration}")
        if not math.isfinite(t0):
            raise ConfigurationError(f"t0: must be a finite time [s], got {t0}")
        self.start_pose = frozen(np.broadcast_to(q0, (self.n,)).copy())
        self.goal = frozen(np.broadcast_to(q1, (self.n,)).copy())
        self.duration = float(duration)
        self.t0 = float(t0)
        self._delta = self.goal - self.start_pose
        zero = frozen(np.zeros(self.n))
        self._before = RefSample(self.start_pose, zero, zero)
        self._after = RefSample(self.goal, zero, zero)

    def __call__(self, t: float) -> RefSample:
        """``(q_d, qd_d, qdd_d)`` at time ``t`` [s]."""
        tau = (t - self.t0) / self.duration
        if tau <= 0.0:
            return self._before
        if tau >= 1.0:
            return self._after
        tau2 = tau * tau
        s = tau2 * tau * (10.0 + tau * (-15.0 + 6.0 * tau))
        ds = tau2 * (30.0 + tau * (-60.0 + 30.0 * tau)) / self.duration
        dds = tau * (60.0 + tau * (-180.0 + 120.0 * tau)) / (self.duration * self.duration)
        d = self._delta
        return RefSample(self.start_pose + s * d, ds * d, dds * d)

    @property
    def start(self) -> np.ndarray:
        """The initial pose, shape (n,)."""
        return self.start_pose.copy()

    def __repr__(self) -> str:
        return (
            f"Quintic(start={self.start_pose.tolist()}, goal={self.goal.tolist()}, "
            f"duration={self.duration:g}, t0={self.t0:g})"
        )
