"""A sinusoidal reference per joint (the paper's tracking task, Figs. 7–8)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from pinarm._validate import joint_array
from pinarm.errors import ConfigurationError
from pinarm.references.base import Reference, RefSample, common_size


class Sinusoid(Reference):
    """``q_d(t) = offset + amplitude · sin(2π f t + phase)``, joint by joint.

    .. math::

        q_d = o + A \\sin(\\omega t + \\varphi), \\quad
        \\dot q_d = A \\omega \\cos(\\omega t + \\varphi), \\quad
        \\ddot q_d = -A \\omega^2 \\sin(\\omega t + \\varphi), \\qquad \\omega = 2 \\pi f.

    Every parameter is a scalar or a per-joint array; scalars broadcast.

    Args:
        amplitude: A [rad or m].
        frequency: f [Hz], ≥ 0.
        offset: o [rad or m].
        phase: φ [rad].
        n: the number of joints when every parameter is a scalar (default 1).
    """

    def __init__(
        self,
        amplitude: npt.ArrayLike,
        frequency: npt.ArrayLike,
        offset: npt.ArrayLike = 0.0,
        phase: npt.ArrayLike = 0.0,
        *,
        n: int | None = None,
    ) -> None:
        params = {
            "amplitude": joint_array(amplitude, "amplitude"),
            "frequency": joint_array(frequency, "frequency"),
            "offset": joint_array(offset, "offset"),
            "phase": joint_array(phase, "phase"),
        }
        self.n = common_size(params, n)
        full = {k: np.broadcast_to(v, (self.n,)).copy() for k, v in params.items()}
        if (full["frequency"] < 0).any():
            raise ConfigurationError(
                f"frequency: every entry must be >= 0 Hz, got {full['frequency'].tolist()}"
            )
        self.amplitude = full["amplitude"]
        self.frequency = full["frequency"]
        self.offset = full["offset"]
        self.phase = full["phase"]
        self._omega = 2.0 * np.pi * self.frequency
        self._a_omega = self.amplitude * self._omega
        self._a_omega2 = -self._a_omega * self._omega

    def __call__(self, t: float) -> RefSample:
        """``(q_d, qd_d, qdd_d)`` at time ``t`` [s]."""
        arg = self._omega * t + self.phase
        sin = np.sin(arg)
        return RefSample(
            self.offset + self.amplitude * sin, self._a_omega * np.cos(arg), self._a_omega2 * sin
        )

    def __repr__(self) -> str:
        return (
            f"Sinusoid(amplitude={self.amplitude.tolist()}, frequency={self.frequency.tolist()}, "
            f"offset={self.offset.tolist()}, phase={self.phase.tolist()})"
        )
