"""Computed-torque sliding mode control (the paper's section III.B, eqs. 24–30)."""

from __future__ import annotations

from collections.abc import Callable
from typing import ClassVar

import numpy as np
import numpy.typing as npt

from pinarm.arm import Arm
from pinarm.controllers.model_based import ModelBasedController
from pinarm.controllers.spec import GainSpec
from pinarm.errors import ConfigurationError
from pinarm.references.base import RefSample

SWITCHING = ("sign", "sat", "tanh")

LAM = GainSpec("lam", True, positive=True, unit="1/s", label="sliding surface slope Λ")
K = GainSpec("k", True, unit="rad/s²", label="switching gain K")
PHI = GainSpec("phi", True, positive=True, unit="rad/s", label="boundary layer width Φ")
"""The sliding-mode gains the SMC family shares."""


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

    Examples:
        On the paper's arm at rest at q = 0, with the target (0.5, −0.2) rad: the sliding
        variable is s = Λ e, and at the target the torque is the model's gravity torque.

        >>> import numpy as np, pinarm
        >>> arm = pinarm.load_arm()
        >>> smc = pinarm.SlidingMode(arm, lam=5.0, k=10.0, phi=0.05)
        >>> ref = pinarm.RefSample(q=np.array([0.5, -0.2]), v=np.zeros(2), a=np.zeros(2))
        >>> smc(0.0, np.zeros(2), np.zeros(2), ref).round(2), smc.s[0].round(3)
        (array([27.73,  7.92]), array([-2.5,  1. ]))
        >>> np.allclose(smc(0.0, ref.q, np.zeros(2), ref), arm.gravity(ref.q))
        True
    """

    GAINS: ClassVar[tuple[GainSpec, ...]] = (LAM, K, PHI)
    ROWS = True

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
        self.lam = LAM.nominal(lam, n)
        self.k = K.nominal(k, n)
        self.phi = PHI.nominal(phi, n)
        self.switching = switching
        self.name = f"SMC ({switching})"
        self._inv_phi = 1.0 / self.phi
        self._phi_fn: Callable[[np.ndarray], np.ndarray] = getattr(self, f"_{switching}")

    def derive(self) -> None:
        """1/Φ of every row (and φ bound to this object: a copy's own)."""
        self._inv_phi = 1.0 / self.row_gains["phi"]
        self._phi_fn = getattr(self, f"_{self.switching}")

    def _sign(self, s: np.ndarray) -> np.ndarray:
        return np.sign(s)

    def _sat(self, s: np.ndarray) -> np.ndarray:
        x = s * self._inv_phi
        np.minimum(x, 1.0, out=x)
        return np.maximum(x, -1.0, out=x)

    def _tanh(self, s: np.ndarray) -> np.ndarray:
        x = s * self._inv_phi
        return np.tanh(x, out=x)

    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        """τ = M̂ (q̈_d − Λ ė − K φ(s)) + ĥ on rows; :attr:`s` keeps the sliding variable."""
        g = self.row_gains
        e = self.error(q, ref.q)
        ed = v - ref.v
        lam = g["lam"]
        s = ed + lam * e
        self.s = s
        a = ref.a - lam * ed - g["k"] * self._phi_fn(s)
        return self._rnea(q, v, a)

    def _law(self, q: np.ndarray, v: np.ndarray, ref: RefSample, k: np.ndarray) -> np.ndarray:
        """τ = M̂ (q̈_d − Λ ė − K φ(s)) + ĥ for the switching gain ``k`` (rows, nv)."""
        e = self.error(q, ref.q)
        ed = v - ref.v
        lam = self.row_gains["lam"]
        s = ed + lam * e
        self.s = s
        a = ref.a - lam * ed - k * self._phi_fn(s)
        return self._rnea(q, v, a)

    def __repr__(self) -> str:
        return (
            f"SlidingMode(model_arm={self.model_arm.name!r}, lam={self.lam.tolist()}, "
            f"k={self.k.tolist()}, phi={self.phi.tolist()}, switching={self.switching!r})"
        )
