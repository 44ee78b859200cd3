"""The zero-torque controller: the paper's uncompensated system (Fig. 2)."""

from __future__ import annotations

import numpy as np

from pinarm.controllers.base import Controller


class ZeroTorque(Controller):
    """τ = 0: the arm falls under gravity (the paper's uncompensated system, Fig. 2)."""

    name = "zero torque"

    def __init__(self) -> None:
        super().__init__()
        self._zero = np.zeros(0)

    def _setup(self, nv: int) -> None:
        self._zero = np.zeros(nv)

    def compute(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        q_d: np.ndarray,
        qd_d: np.ndarray,
        qdd_d: np.ndarray,
    ) -> np.ndarray:
        """Zeros of shape (nv,)."""
        return self._zero

    def __repr__(self) -> str:
        return "ZeroTorque()"
