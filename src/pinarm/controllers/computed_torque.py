"""Computed torque with PD feedback: the textbook model-based baseline."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm.controllers.base import ModelBasedController, broadcast, gains

if TYPE_CHECKING:
    from pinarm.arm import Arm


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

    def __init__(self, model_arm: Arm, kp: npt.ArrayLike, kd: npt.ArrayLike) -> None:
        super().__init__(model_arm)
        self.kp = broadcast(gains(kp, "kp"), model_arm.nv, "kp")
        self.kd = broadcast(gains(kd, "kd"), model_arm.nv, "kd")
        self._finish_init()

    def compute(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        q_d: np.ndarray,
        qd_d: np.ndarray,
        qdd_d: np.ndarray,
    ) -> np.ndarray:
        """τ = M̂ (q̈_d − K_d ė − K_p e) + ĥ (fast path, no checks)."""
        e = q - q_d if self._model is None else self.error(q, q_d)
        a = qdd_d - self.kd * (v - qd_d) - self.kp * e
        return pin.rnea(self._pin_model, self._pin_data, q, v, a)

    def __repr__(self) -> str:
        return (
            f"ComputedTorquePD(model_arm={self.model_arm.name!r}, kp={self.kp.tolist()}, "
            f"kd={self.kd.tolist()})"
        )
