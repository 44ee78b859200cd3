"""The zero-torque controller: the paper's uncompensated system (Fig. 2)."""

from __future__ import annotations

import numpy as np

from pinarm.controllers.interface import Controller
from pinarm.references.base import RefSample


class ZeroTorque(Controller):
    """τ = 0: the arm falls under gravity (the paper's uncompensated system, Fig. 2)."""

    name = "zero torque"
    ROWS = True

    def __init__(self) -> None:
        super().__init__()
        self._zero = np.zeros((1, 0))

    def derive(self) -> None:
        """Allocate the zeros, (rows, nv)."""
        self._zero = np.zeros((self.rows, self.nv or 0))

    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        """Zeros of shape (rows, nv)."""
        return self._zero

    def __repr__(self) -> str:
        return "ZeroTorque()"
