"""Independent-joint PID, exactly the paper's eqs. 15–16, with integral anti-windup."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from pinarm._validate import broadcast, shared_size
from pinarm.controllers.interface import Controller
from pinarm.controllers.spec import GainSpec
from pinarm.errors import ConfigurationError
from pinarm.references.base import RefSample


class PID(Controller):
    """Model-free PID on every joint, independently (the paper's eqs. 15–16).

    .. math::

        \\tau_i = K_{p,i} (q_{d,i} - q_i) - K_{d,i} \\dot q_i
                 + K_{i,i} \\int (q_{d,i} - q_i)\\, dt

    With ``derivative="error"`` the damping term is :math:`K_{d,i} (\\dot q_{d,i} - \\dot q_i)`
    instead (derivative of the error rather than of the measurement).

    The integral advances by backward rectangles over the time between successive calls:
    :math:`I_k = I_{k-1} + (q_d - q)_k (t_k - t_{k-1})`, with a zero step on the first call
    after :meth:`reset`, so it works at any control rate.

    Anti-windup (conditional integration, "clamping"): when :meth:`bind` gave a torque limit
    and the tentative torque of joint i exceeds it with the error pushing further the same way
    (:math:`|\\tau_i| > \\tau_{max,i}` and :math:`e_i \\tau_i > 0`), joint i's integral is held
    at its previous value for that step. The simulator then clips τ to the limit. Without a
    limit (or with ``anti_windup=False``) the integral always runs.

    Args:
        kp: proportional gain, scalar or per joint [N·m/rad], ≥ 0.
        ki: integral gain [N·m/(rad·s)], ≥ 0.
        kd: derivative gain [N·m·s/rad], ≥ 0.
        derivative: ``"measurement"`` (the paper's −K_d q̇) or ``"error"`` (K_d (q̇_d − q̇)).
        anti_windup: hold the integral while the torque limit clamps (see above).

    Examples:
        At rest 0.5 rad short of the target on joint 1, moving at 0.1 rad/s: τ = Kp e − Kd q̇
        (the integral starts at zero).

        >>> import numpy as np, pinarm
        >>> pid = pinarm.PID(kp=[50.0, 30.0], ki=[5.0, 3.0], kd=[10.0, 5.0])
        >>> ref = pinarm.RefSample(q=np.array([0.5, -0.2]), v=np.zeros(2), a=np.zeros(2))
        >>> pid(0.0, np.zeros(2), np.array([0.1, 0.0]), ref)
        array([24., -6.])

        Three rollouts at once, each with its own K_p (one value per rollout):

        >>> pid.bind(pinarm.load_arm(), rows=3, gains={"kp": [0.0, 50.0, 100.0]})
        >>> pid.compute(0.0, np.zeros((3, 2)), np.tile([0.1, 0.0], (3, 1)), ref)
        array([[ -1.,   0.],
               [ 24., -10.],
               [ 49., -20.]])
    """

    name = "PID"
    GAINS = (
        GainSpec("kp", True, unit="N·m/rad", label="proportional gain"),
        GainSpec("ki", True, unit="N·m/(rad·s)", label="integral gain"),
        GainSpec("kd", True, unit="N·m·s/rad", label="derivative gain"),
    )
    ROWS = True
    STATE = ("integral",)

    def __init__(
        self,
        kp: npt.ArrayLike,
        ki: npt.ArrayLike,
        kd: npt.ArrayLike,
        derivative: str = "measurement",
        *,
        anti_windup: bool = True,
    ) -> None:
        if derivative not in ("measurement", "error"):
            raise ConfigurationError(
                f"derivative: expected 'measurement' or 'error', got {derivative!r}"
            )
        self._raw = {
            spec.name: spec.parse(x) for spec, x in zip(self.GAINS, (kp, ki, kd), strict=True)
        }
        n = shared_size(self._raw, agree="per-joint gains must agree")
        super().__init__(None, n)
        self.derivative = derivative
        self.anti_windup = bool(anti_windup)
        self._on_error = derivative == "error"
        self.integral: np.ndarray | None = None
        self._t_last: float | None = None
        # the nominal gains: as given until the size is known (scalars), then per joint
        self.kp, self.ki, self.kd = self._raw["kp"], self._raw["ki"], self._raw["kd"]
        if n is not None:
            self.setup(n)

    def setup(self, nv: int) -> None:
        """Broadcast the nominal gains to ``nv`` joints."""
        self.kp = broadcast(self._raw["kp"], nv, "kp")
        self.ki = broadcast(self._raw["ki"], nv, "ki")
        self.kd = broadcast(self._raw["kd"], nv, "kd")

    def _set_nominal(self, name: str, value: np.ndarray, size: int | None) -> None:
        self._raw = {**self._raw, name: value}
        setattr(self, name, value)

    def reset(self) -> None:
        """Zero the integral of every row and forget the last call's time."""
        super().reset()
        self.integral = None if self.nv is None else np.zeros((self.rows, self.nv))
        self._t_last = None

    def compute(self, t: float, q: np.ndarray, v: np.ndarray, ref: RefSample) -> np.ndarray:
        """τ = Kp e − Kd q̇ + Ki ∫e dt with e = q_d − q, on rows (rows, nv)."""
        g = self.row_gains
        e = ref.q - q if self._chart is None else -self.error(q, ref.q)
        dt = 0.0 if self._t_last is None else t - self._t_last
        self._t_last = t
        integral = self.integral
        assert integral is not None
        new = integral + e * dt
        rate = ref.v - v if self._on_error else -v
        ki = g["ki"]
        tau_pd = g["kp"] * e + g["kd"] * rate
        tau = tau_pd + ki * new
        limit = self.torque_limit
        if limit is not None and self.anti_windup:
            wind = (np.abs(tau) > limit) & (e * tau > 0.0)
            if wind.any():
                new = np.where(wind, integral, new)
                tau = tau_pd + ki * new
        self.integral = new
        return tau

    def __repr__(self) -> str:
        return (
            f"PID(kp={self._raw['kp'].tolist()}, ki={self._raw['ki'].tolist()}, "
            f"kd={self._raw['kd'].tolist()}, derivative={self.derivative!r})"
        )
