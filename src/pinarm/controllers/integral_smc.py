"""Integral sliding mode control: a sliding surface with ∫e, no steady offset under a constant
disturbance, and no reaching phase."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from pinarm.arm import Arm
from pinarm.controllers.sliding_mode import LAM, PHI, K, SlidingMode
from pinarm.controllers.spec import GainSpec
from pinarm.references.base import RefSample


class IntegralSMC(SlidingMode):
    """Sliding mode with an integral sliding surface, on top of computed torque.

    .. math::

        e = q - q_d, \\quad \\sigma = \\sigma_0 + \\int_0^t e\\,dt, \\quad
        s = \\dot e + \\Lambda e + K_i \\sigma,

        \\tau = \\hat M(q) \\big(\\ddot q_d - \\Lambda \\dot e - K_i e - K \\varphi(s)\\big)
                + \\hat h(q, \\dot q),

    element-wise, with :math:`\\hat M`, :math:`\\hat h` of ``model_arm`` in one RNEA call and the
    switching functions φ of :class:`~pinarm.SlidingMode` (``"sign"``, ``"sat"``, ``"tanh"``,
    with the boundary layer Φ). The closed loop is :math:`\\dot s = -K \\varphi(s) + \\delta`,
    δ the acceleration the model gets wrong.

    **No reaching phase** (Utkin & Shi 1996, "Integral sliding mode in systems operating under
    uncertainty conditions", Proc. 35th IEEE CDC): with ``start_on_surface`` (the default) the
    integral starts at :math:`\\sigma_0 = -(\\dot e_0 + \\Lambda e_0)/K_i` on the first call after
    :meth:`reset`, so s = 0 from the start, and while it stays there the error obeys the linear
    :math:`\\ddot e + \\Lambda \\dot e + K_i e = 0` (critically damped for Λ = 2 √K_i), whatever
    the step. Without it σ_0 = 0 and s starts at ė_0 + Λ e_0, as in :class:`~pinarm.SlidingMode`.

    **Gain conditions** (Utkin, Guldner & Shi, "Sliding Mode Control in Electro-Mechanical
    Systems", 2nd ed., CRC Press 2009): Λ > 0 and K_i > 0 make the surface dynamics stable;
    :math:`K > \\sup |\\delta_i|` keeps s = 0 with ``"sign"`` (ideal sliding), and with a boundary
    layer keeps :math:`|s_i| \\le \\Phi_i \\sup|\\delta_i| / K` once inside it.

    **No steady offset.** A constant δ leaves s at :math:`s_\\infty = \\Phi \\delta / K` inside the
    layer (``"sat"``), where :class:`~pinarm.SlidingMode` keeps the error
    :math:`e_\\infty = \\Phi\\delta/(K\\Lambda)`; here s is constant only if e → 0, and the integral
    absorbs it, :math:`\\sigma_\\infty = \\Phi\\delta/(K K_i)`.

    **Discretisation.** The integral advances by the trapezoidal rule over the time between calls,
    :math:`\\sigma_k = \\sigma_{k-1} + (e_{k-1} + e_k)(t_k - t_{k-1})/2`, with σ_0 on the first
    call after :meth:`reset` (on a sampled loop this follows the continuous closed loop about 20
    times more closely than backward rectangles; both are first order in the period, through the
    torque's zero-order hold).

    **Anti-windup** (conditional integration, as :class:`~pinarm.PID`'s): when :meth:`bind` gave
    a torque limit, joint i's integral is held at its previous value for a step in which its
    tentative torque exceeds the limit and the integration would push |s_i| further out
    (:math:`|\\tau_i| > \\tau_{max,i}` and :math:`s_i\\, \\Delta\\sigma_i > 0`), so the integral
    does not wind up while the actuators cannot follow.

    After every call, :attr:`s` holds the sliding variable [rad/s] and :attr:`integral` σ [rad·s].

    Args:
        model_arm: the arm model the controller believes.
        lam: Λ, scalar or per joint [1/s], > 0.
        ki: K_i, the integral's weight in s [1/s²], > 0.
        k: K, the switching gain [rad/s²], ≥ 0.
        phi: Φ, the boundary layer's width [rad/s], > 0 (not used by ``"sign"``).
        switching: ``"sign"``, ``"sat"`` or ``"tanh"``.
        start_on_surface: start the integral where s = 0 (above), or at zero.
        anti_windup: hold the integral while the torque limit clamps (above).

    Examples:
        On the first call the integral puts s on the surface, so the switching term is zero and
        the torque is the computed-torque PD's with K_p = K_i, K_d = Λ:

        >>> import numpy as np, pinarm
        >>> arm = pinarm.load_arm()
        >>> ismc = pinarm.IntegralSMC(arm, lam=10.0, ki=25.0, k=10.0, phi=0.05)
        >>> ref = pinarm.RefSample(q=np.array([0.5, -0.2]), v=np.zeros(2), a=np.zeros(2))
        >>> tau = ismc(0.0, np.zeros(2), np.zeros(2), ref)
        >>> ismc.s[0].tolist(), ismc.integral[0].tolist()
        ([0.0, 0.0], [0.2, -0.08])
        >>> ctc = pinarm.ComputedTorquePD(arm, kp=25.0, kd=10.0)
        >>> np.allclose(tau, ctc(0.0, np.zeros(2), np.zeros(2), ref))
        True
    """

    GAINS = (
        LAM,
        GainSpec("ki", True, positive=True, unit="1/s²", label="integral weight K_i"),
        K,
        PHI,
    )
    ROWS = True
    STATE = ("integral", "_e_last")

    def __init__(
        self,
        model_arm: Arm,
        lam: npt.ArrayLike,
        ki: npt.ArrayLike,
        k: npt.ArrayLike,
        phi: npt.ArrayLike,
        switching: str = "sat",
        *,
        start_on_surface: bool = True,
        anti_windup: bool = True,
    ) -> None:
        super().__init__(model_arm, lam, k, phi, switching)
        self.ki = self.GAINS[1].nominal(ki, model_arm.nv)
        self.start_on_surface = bool(start_on_surface)
        self.anti_windup = bool(anti_windup)
        self.name = f"integral SMC ({switching})"
        self.integral = np.zeros((1, model_arm.nv))
        self._e_last = np.zeros((1, model_arm.nv))
        self._t_last: float | None = None

    def reset(self) -> None:
        """Forget the integral of every row and the last call; the next call starts σ at σ_0."""
        super().reset()
        self.integral = np.zeros((self.rows, self.model_arm.nv))
        self._e_last = np.zeros((self.rows, self.model_arm.nv))
        self._t_last = None

    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        """τ = M̂ (q̈_d − Λ ė − K_i e − K φ(s)) + ĥ on rows; :attr:`s`, :attr:`integral` kept."""
        e = self.error(q, ref.q)
        ed = v - ref.v
        g = self.row_gains
        lam, ki = g["lam"], g["ki"]
        held = self.integral
        if self._t_last is None:
            held = -(ed + lam * e) / ki if self.start_on_surface else np.zeros_like(e)
            new = held
        else:
            new = held + 0.5 * (e + self._e_last) * (t - self._t_last)
        self._e_last = e
        self._t_last = t
        tau = self._torque(q, v, ref, e, ed, new)
        limit = self.torque_limit
        if limit is not None and self.anti_windup:
            s = self.s
            assert s is not None
            wind = (np.abs(tau) > limit) & (s * (new - held) > 0.0)
            if wind.any():
                new = np.where(wind, held, new)
                tau = self._torque(q, v, ref, e, ed, new)
        self.integral = new
        return tau

    def _torque(
        self, q: np.ndarray, v: np.ndarray, ref: RefSample, e: np.ndarray, ed: np.ndarray,
        integral: np.ndarray,
    ) -> np.ndarray:  # fmt: skip
        """τ for the integral ``integral``; :attr:`s` is set."""
        g = self.row_gains
        lam, ki = g["lam"], g["ki"]
        s = ed + lam * e + ki * integral
        self.s = s
        a = ref.a - lam * ed - ki * e - g["k"] * self._phi_fn(s)
        return self._rnea(q, v, a)

    def __repr__(self) -> str:
        return (
            f"IntegralSMC(model_arm={self.model_arm.name!r}, lam={self.lam.tolist()}, "
            f"ki={self.ki.tolist()}, k={self.k.tolist()}, phi={self.phi.tolist()}, "
            f"switching={self.switching!r}, start_on_surface={self.start_on_surface}, "
            f"anti_windup={self.anti_windup})"
        )
