"""Computed-torque sliding mode control (the paper's section III.B, eqs. 24–30)."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from pinarm.controllers.base import ModelBasedController, broadcast, gains
from pinarm.errors import ConfigurationError

if TYPE_CHECKING:
    from pinarm.arm import Arm

SWITCHING = ("sign", "sat", "tanh")


class SlidingMode(ModelBasedController):
    """Sliding mode control on top of computed torque.

    .. math::

        e = q - q_d, \\quad s = \\dot e + \\Lambda e, \\quad
        \\tau = \\hat M(q) \\big(\\ddot q_d - \\Lambda \\dot e - K \\varphi(s)\\big)
                + \\hat h(q, \\dot q),

    with :math:`\\hat M` and :math:`\\hat h` of ``model_arm``, evaluated in one call as Pinocchio's
    RNEA, ``rnea(q, q̇, a) = M̂(q) a + ĥ(q, q̇)``. With an exact model the closed loop is
    :math:`\\dot s = -K \\varphi(s)`: s reaches the boundary layer |s_i| ≤ Φ_i in finite time
    (at rate K_i), and on the sliding surface e decays like :math:`e^{-\\Lambda t}`.

    Switching functions φ, element-wise:

    - ``"sign"``: sign(s) (the paper's eq. 28; chatters).
    - ``"sat"``: s/Φ inside the boundary layer |s| ≤ Φ, sign(s) outside (eq. 30 in its
      standard form; the paper's printed definition is garbled).
    - ``"tanh"``: tanh(s/Φ).

    After every call, :attr:`s` holds the sliding variable [rad/s].

    Args:
        model_arm: the arm model the controller believes (e.g. the nominal arm while the plant
            carries a payload).
        lam: Λ, the sliding surface's slope, scalar or per joint [1/s], > 0.
        k: K, the switching gain [rad/s²], ≥ 0.
        phi: Φ, the boundary layer's width [rad/s], > 0 (not used by ``"sign"``).
        switching: ``"sign"``, ``"sat"`` or ``"tanh"``.
    """

    def __init__(
        self,
        model_arm: Arm,
        lam: npt.ArrayLike,
        k: npt.ArrayLike,
        phi: npt.ArrayLike,
        switching: str = "sat",
    ) -> None:
        if switching not in SWITCHING:
            raise ConfigurationError(
                f"switching: expected one of {', '.join(map(repr, SWITCHING))}, got {switching!r}"
            )
        super().__init__(model_arm)
        n = model_arm.nv
        self.lam = broadcast(gains(lam, "lam", positive=True), n, "lam")
        self.k = broadcast(gains(k, "k"), n, "k")
        self.phi = broadcast(gains(phi, "phi", positive=True), n, "phi")
        self.switching = switching
        self.name = f"SMC ({switching})"
        self._inv_phi = 1.0 / self.phi
        self._phi_fn: Callable[[np.ndarray], np.ndarray] = getattr(self, f"_{switching}")
        self._finish_init()

    def _sign(self, s: np.ndarray) -> np.ndarray:
        return np.sign(s)

    def _sat(self, s: np.ndarray) -> np.ndarray:
        x = s * self._inv_phi
        np.minimum(x, 1.0, out=x)
        return np.maximum(x, -1.0, out=x)

    def _tanh(self, s: np.ndarray) -> np.ndarray:
        x = s * self._inv_phi
        return np.tanh(x, out=x)

    def compute(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        q_d: np.ndarray,
        qd_d: np.ndarray,
        qdd_d: np.ndarray,
    ) -> np.ndarray:
        """τ = M̂ (q̈_d − Λ ė − K φ(s)) + ĥ (fast path, no checks)."""
        e = q - q_d if self._model is None else self.error(q, q_d)
        ed = v - qd_d
        lam = self.lam
        s = ed + lam * e
        self.s = s
        a = qdd_d - lam * ed - self.k * self._phi_fn(s)
        return pin.rnea(self._pin_model, self._pin_data, q, v, a)

    def __repr__(self) -> str:
        return (
            f"SlidingMode(model_arm={self.model_arm.name!r}, lam={self.lam.tolist()}, "
            f"k={self.k.tolist()}, phi={self.phi.tolist()}, switching={self.switching!r})"
        )
