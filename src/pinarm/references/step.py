"""A step reference: hold a target pose from a given time on (the paper's regulation task)."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from pinarm._validate import joint_array
from pinarm.errors import ConfigurationError
from pinarm.references.base import Reference, RefSample, common_size, frozen


class Step(Reference):
    """Hold ``initial`` before ``t0`` and ``target`` from ``t0`` on.

    .. math::

        q_d(t) = \\begin{cases} q_{initial} & t < t_0 \\\\ q_{target} & t \\ge t_0 \\end{cases},
        \\qquad \\dot q_d = \\ddot q_d = 0.

    The derivatives are zero everywhere (the impulse at ``t0`` is not represented), as in a
    regulation task: the controller sees a jump in the position error only.

    Args:
        target: the pose to hold from ``t0`` on, shape (n,) [rad or m].
        t0: the time of the step [s].
        initial: the pose held before ``t0``, shape (n,); default zeros (the neutral pose).
            It is also the reference's :attr:`start`, where :func:`pinarm.simulate` starts the
            arm by default.
    """

    def __init__(
        self, target: npt.ArrayLike, t0: float = 0.0, *, initial: npt.ArrayLike | None = None
    ) -> None:
        tgt = joint_array(target, "target")
        ini = joint_array(0.0 if initial is None else initial, "initial")
        self.n = common_size({"target": tgt, "initial": ini})
        if not math.isfinite(t0):
            raise ConfigurationError(f"t0: must be a finite time [s], got {t0}")
        self.t0 = float(t0)
        self.target = frozen(np.broadcast_to(tgt, (self.n,)).copy())
        self.initial = frozen(np.broadcast_to(ini, (self.n,)).copy())
        zero = frozen(np.zeros(self.n))
        self._after = RefSample(self.target, zero, zero)
        self._before = RefSample(self.initial, zero, zero)

    def __call__(self, t: float) -> RefSample:
        """``(q_d, 0, 0)`` at time ``t`` [s]."""
        return self._after if t >= self.t0 else self._before

    @property
    def start(self) -> np.ndarray:
        """The pose held before the step, shape (n,)."""
        return self.initial.copy()

    def __repr__(self) -> str:
        return (
            f"Step(target={self.target.tolist()}, t0={self.t0:g}, initial={self.initial.tolist()})"
        )
