"""Computed torque with PD feedback: the textbook model-based baseline."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from pinarm.arm import Arm
from pinarm.controllers.model_based import ModelBasedController
from pinarm.controllers.spec import GainSpec
from pinarm.references.base import RefSample


class ComputedTorquePD(ModelBasedController):
    """Feedback linearization with a PD outer loop.

    .. math::

        e = q - q_d, \\quad
        \\tau = \\hat M(q) (\\ddot q_d - K_d \\dot e - K_p e) + \\hat h(q, \\dot q),

    evaluated as one RNEA call on ``model_arm``. With an exact model every joint's error obeys
    :math:`\\ddot e + K_d \\dot e + K_p e = 0` (critically damped for K_d = 2 √K_p).

    Args:
        model_arm: the arm model the controller believes.
        kp: K_p, scalar or per joint [1/s²], ≥ 0.
        kd: K_d [1/s], ≥ 0.
    """

    name = "CTC-PD"
    GAINS = (
        GainSpec("kp", True, unit="1/s²", label="proportional gain K_p"),
        GainSpec("kd", True, unit="1/s", label="derivative gain K_d"),
    )
    ROWS = True

    def __init__(self, model_arm: Arm, kp: npt.ArrayLike, kd: npt.ArrayLike) -> None:
        super().__init__(model_arm)
        self.kp = self.GAINS[0].nominal(kp, model_arm.nv)
        self.kd = self.GAINS[1].nominal(kd, model_arm.nv)

    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        """τ = M̂ (q̈_d − K_d ė − K_p e) + ĥ on rows."""
        g = self.row_gains
        a = ref.a - g["kd"] * (v - ref.v) - g["kp"] * self.error(q, ref.q)
        return self._rnea(q, v, a)

    def __repr__(self) -> str:
        return (
            f"ComputedTorquePD(model_arm={self.model_arm.name!r}, kp={self.kp.tolist()}, "
            f"kd={self.kd.tolist()})"
        )
