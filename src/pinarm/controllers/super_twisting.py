"""Super-twisting sliding mode control: a continuous torque with finite-time convergence of s and ṡ."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from pinarm.arm import Arm
from pinarm.controllers.model_based import ModelBasedController
from pinarm.controllers.sliding_mode import LAM
from pinarm.controllers.spec import GainSpec
from pinarm.references.base import RefSample


class SuperTwistingSMC(ModelBasedController):
    """Second-order (super-twisting) sliding mode on top of computed torque.

    .. math::

        e = q - q_d, \\quad s = \\dot e + \\Lambda e, \\quad
        u = -k_1 |s|^{1/2} \\operatorname{sign}(s) + w, \\quad \\dot w = -k_2 \\operatorname{sign}(s),

        \\tau = \\hat M(q) \\big(\\ddot q_d - \\Lambda \\dot e + u\\big) + \\hat h(q, \\dot q),

    element-wise, with :math:`\\hat M` and :math:`\\hat h` of ``model_arm`` in one RNEA call (as
    :class:`~pinarm.SlidingMode`). The torque is continuous in s: the discontinuity sits in
    :math:`\\dot w`, and is integrated once before it reaches τ, so there is no boundary layer.

    The closed loop is :math:`\\dot s = u + \\delta(t)`, where δ is the acceleration the model
    gets wrong (payload, friction, a disturbance torque through :math:`M^{-1}`). With
    :math:`z = w + \\delta` it is the super-twisting algorithm
    :math:`\\dot s = -k_1 |s|^{1/2}\\operatorname{sign}(s) + z,\\ \\dot z = -k_2 \\operatorname{sign}(s)
    + \\dot\\delta`.

    **Gain conditions.** If :math:`|\\dot\\delta_i| \\le L_i`, s_i and ṡ_i reach zero in finite
    time and stay there when (Levant 1993, "Sliding order and sliding accuracy in sliding mode
    control", Int. J. Control 58(6); the sufficient condition as in Levant 1998, "Robust exact
    differentiation via sliding mode technique", Automatica 34(3))

    .. math:: k_{1} > 0, \\qquad k_{2} > L, \\qquad k_1^2 \\ge 4 L \\frac{k_2 + L}{k_2 - L}.

    The condition is conservative: Levant (2003, Int. J. Control 76(9)) recommends
    :math:`k_1 = 1.5 \\sqrt L,\\ k_2 = 1.1 L` from simulations. For
    :math:`\\delta \\equiv 0` any :math:`k_1, k_2 > 0` converge in finite time, and Moreno &
    Osorio (2012, "Strict Lyapunov functions for the super-twisting algorithm", IEEE TAC 57(4))
    bound the time: with :math:`\\zeta = (|s|^{1/2}\\operatorname{sign} s,\\ z)`,
    :math:`A = \\begin{psmallmatrix} -k_1/2 & 1/2 \\\\ -k_2 & 0 \\end{psmallmatrix}` and any
    :math:`P = P^T > 0` with :math:`A^T P + P A = -Q`, :math:`Q > 0`, the Lyapunov function
    :math:`V = \\zeta^T P \\zeta` gives :math:`T \\le 2 V(0)^{1/2} \\lambda_{max}(P)^{1/2} /
    \\lambda_{min}(Q)`.

    **Discretisation.** The controller runs at its calls (every control period in
    :func:`pinarm.simulate`), and the plant holds τ between them, so sign(s) is held too: the
    integral state is advanced exactly for the held sign,
    :math:`w_k = w_{k-1} - k_2 \\operatorname{sign}(s_{k-1}) (t_k - t_{k-1})`, before τ_k is
    computed (explicit Euler; the sign of the current call enters at the next). :meth:`reset` sets
    w = 0 and forgets the last call, whose step is then zero. Sampled with period T, the
    super-twisting loop keeps |s| = O(T²) and |ṡ| = O(T) (Levant 1993), instead of reaching
    zero.

    After every call, :attr:`s` holds the sliding variable [rad/s] and :attr:`w` the integral
    state [rad/s²].

    Args:
        model_arm: the arm model the controller believes.
        lam: Λ, the sliding surface's slope, scalar or per joint [1/s], > 0.
        k1: the gain of the square-root term [(rad/s)^½ / s], > 0.
        k2: the integral (twisting) gain [rad/s³], > 0.

    Examples:
        The first call after :meth:`reset` has w = 0, so u = −k1 |s|^½ sign(s); at the target
        the torque is the model's gravity torque.

        >>> import numpy as np, pinarm
        >>> arm = pinarm.load_arm()
        >>> sta = pinarm.SuperTwistingSMC(arm, lam=5.0, k1=6.0, k2=20.0)
        >>> ref = pinarm.RefSample(q=np.array([0.5, -0.2]), v=np.zeros(2), a=np.zeros(2))
        >>> _ = sta(0.0, np.zeros(2), np.zeros(2), ref)
        >>> sta.s[0].round(3).tolist(), sta.w[0].tolist()
        ([-2.5, 1.0], [0.0, 0.0])
        >>> _ = sta(0.01, np.zeros(2), np.zeros(2), ref)  # w moved by -k2 sign(s) 0.01 s
        >>> sta.w[0].round(3).tolist()
        [0.2, -0.2]
    """

    GAINS = (
        LAM,
        GainSpec("k1", True, positive=True, unit="(rad/s)^½/s", label="square-root gain k1"),
        GainSpec("k2", True, positive=True, unit="rad/s³", label="twisting gain k2"),
    )
    ROWS = True
    STATE = ("w", "_sign")

    def __init__(
        self, model_arm: Arm, lam: npt.ArrayLike, k1: npt.ArrayLike, k2: npt.ArrayLike
    ) -> None:
        super().__init__(model_arm)
        n = model_arm.nv
        self.lam, self.k1, self.k2 = (
            spec.nominal(x, n) for spec, x in zip(self.GAINS, (lam, k1, k2), strict=True)
        )
        self.name = "super-twisting SMC"
        self.w = np.zeros((1, n))
        self._sign = np.zeros((1, n))
        self._t_last: float | None = None

    def reset(self) -> None:
        """w = 0 on every row, and forget the last call (its time and sign(s))."""
        super().reset()
        self.w = np.zeros((self.rows, self.model_arm.nv))
        self._sign = np.zeros((self.rows, self.model_arm.nv))
        self._t_last = None

    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        """τ = M̂ (q̈_d − Λ ė − k1 |s|^½ sign(s) + w) + ĥ on rows; :attr:`s`, :attr:`w` kept."""
        g = self.row_gains
        lam = g["lam"]
        if self._t_last is not None:
            self.w = self.w - g["k2"] * self._sign * (t - self._t_last)
        self._t_last = t
        e = self.error(q, ref.q)
        ed = v - ref.v
        s = ed + lam * e
        self.s = s
        sign = np.sign(s)
        self._sign = sign
        a = ref.a - lam * ed - g["k1"] * np.sqrt(np.abs(s)) * sign + self.w
        return self._rnea(q, v, a)

    def __repr__(self) -> str:
        return (
            f"SuperTwistingSMC(model_arm={self.model_arm.name!r}, lam={self.lam.tolist()}, "
            f"k1={self.k1.tolist()}, k2={self.k2.tolist()})"
        )
