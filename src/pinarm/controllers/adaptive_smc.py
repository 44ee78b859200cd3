"""Adaptive-gain sliding mode control: the switching gain grows until s is inside a band, and
shrinks while it is."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from pinarm.arm import Arm
from pinarm.controllers.sliding_mode import LAM, PHI, SlidingMode
from pinarm.controllers.spec import GainSpec
from pinarm.references.base import RefSample


class AdaptiveSMC(SlidingMode):
    """:class:`~pinarm.SlidingMode` whose switching gain K adapts, with no bound on the
    uncertainty needed in advance (Plestan, Shtessel, Brégeault & Poznyak 2010, "New
    methodologies for adaptive sliding mode control", Int. J. Control 83(9)):

    .. math::

        \\dot K_i = \\gamma_i\\, |s_i| \\operatorname{sign}(|s_i| - \\varepsilon_i),
        \\qquad K_i \\ge K_{min,i},

    so K grows while s is outside the band |s| ≤ ε and shrinks inside it, and stays as small as
    the actual disturbance allows. The torque is the SMC's,
    :math:`\\tau = \\hat M(\\ddot q_d - \\Lambda \\dot e - K \\varphi(s)) + \\hat h`.

    **Gain conditions** (Plestan et al. 2010): for a bounded acceleration error
    |δ_i| ≤ δ̄_i (unknown) and γ_i > 0, K stays bounded and s reaches the band
    :math:`|s_i| \\le \\varepsilon_i` in finite time (the paper's real sliding band is somewhat
    wider, as K needs time to come down). With a boundary layer (``"sat"``, ε < Φ) and a constant
    δ, the equilibrium is K = |δ| Φ / ε: there |s| = δ Φ / K = ε and K̇ = 0. Inside the band K
    falls at the rate γ|s|, so without a disturbance (s → 0) it stops falling where s has
    decayed, above zero.

    **Discretisation.** K advances at the calls, with the held |s| of the last call (as
    :class:`~pinarm.SuperTwistingSMC`'s w): :math:`K_k = \\max(K_{k-1} + \\gamma |s_{k-1}|
    \\operatorname{sign}(|s_{k-1}| - \\varepsilon)(t_k - t_{k-1}),\\ K_{min})`. :meth:`reset`
    restores K to ``k0``.

    After every call, :attr:`s` holds the sliding variable [rad/s] and :attr:`k` the gain
    [rad/s²], one row per rollout.

    Args:
        model_arm: the arm model the controller believes.
        lam: Λ, scalar or per joint [1/s], > 0.
        gamma: γ, the adaptation rate [rad/s³ per rad/s], > 0.
        eps: ε, the band K adapts s into [rad/s], > 0.
        phi: Φ, the boundary layer's width [rad/s], > 0 (not used by ``"sign"``).
        k0: K's initial value [rad/s²], ≥ 0.
        switching: ``"sign"``, ``"sat"`` or ``"tanh"``.
        k_min: the floor of K [rad/s²], ≥ 0.
    """

    GAINS = (
        LAM,
        GainSpec("gamma", True, positive=True, unit="rad/s³ per rad/s", label="adaptation rate γ"),
        GainSpec("eps", True, positive=True, unit="rad/s", label="adaptation band ε"),
        PHI,
        GainSpec("k0", True, unit="rad/s²", label="initial switching gain K_0"),
        GainSpec("k_min", True, unit="rad/s²", label="switching gain floor K_min"),
    )
    ROWS = True
    STATE = ("k", "_s_last")

    def __init__(
        self,
        model_arm: Arm,
        lam: npt.ArrayLike,
        gamma: npt.ArrayLike,
        eps: npt.ArrayLike,
        phi: npt.ArrayLike,
        k0: npt.ArrayLike = 0.0,
        switching: str = "sat",
        *,
        k_min: npt.ArrayLike = 0.0,
    ) -> None:
        specs = dict(zip((s.name for s in self.GAINS), self.GAINS, strict=True))
        super().__init__(model_arm, lam, specs["k0"].nominal(k0, model_arm.nv), phi, switching)
        n = model_arm.nv
        self.gamma = specs["gamma"].nominal(gamma, n)
        self.eps = specs["eps"].nominal(eps, n)
        self.k_min = specs["k_min"].nominal(k_min, n)
        self.k0 = np.maximum(self.k, self.k_min)
        self.k = self.k0[None].copy()
        self.name = f"adaptive SMC ({switching})"
        self._s_last: np.ndarray | None = None
        self._t_last: float | None = None

    def derive(self) -> None:
        """SlidingMode's, and K_0 floored at K_min on every row."""
        super().derive()
        g = self.row_gains
        self._k0 = np.maximum(g["k0"], g["k_min"])

    def reset(self) -> None:
        """K back to ``k0`` on every row; forget the last call."""
        super().reset()
        self.k = self._k0.copy()
        self._s_last = None
        self._t_last = None

    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        """Adapt K over the time since the last call, then the SMC's τ, on rows."""
        s_last = self._s_last
        if s_last is not None and self._t_last is not None:
            g = self.row_gains
            size = np.abs(s_last)
            k = self.k + g["gamma"] * size * np.sign(size - g["eps"]) * (t - self._t_last)
            self.k = np.maximum(k, g["k_min"])
        self._t_last = t
        tau = self._law(q, v, ref, self.k)
        self._s_last = self.s
        return tau

    def __repr__(self) -> str:
        return (
            f"AdaptiveSMC(model_arm={self.model_arm.name!r}, lam={self.lam.tolist()}, "
            f"gamma={self.gamma.tolist()}, eps={self.eps.tolist()}, phi={self.phi.tolist()}, "
            f"k0={self.k0.tolist()}, switching={self.switching!r}, k_min={self.k_min.tolist()})"
        )
