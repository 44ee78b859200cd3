"""Default gains that scale with the arm, from one closed-loop bandwidth ω [rad/s].

Used by ``pinarm simulate`` when no gains are given; every value can be overridden.

- Computed torque PD and SMC act in acceleration space (M̂ multiplies the feedback), so their
  gains do not depend on the arm's size:

  - CTC-PD: K_p = ω², K_d = 2ω — every joint's error is a critically damped second-order system
    with natural frequency ω.
  - SMC: Λ = ω (the error decays like e^(−ωt) on the surface); K = ω² · 1 rad, so that an error
    of about 1 rad (s₀ = Λ e₀ ≈ ω rad/s) reaches the layer in about 1/ω s; Φ = K / (5Λ), so that
    inside the layer s decays at K/Φ = 5Λ, five times faster than e on the surface.

- The PID has no model: it is tuned joint by joint, as a typical independent-joint PID would be,
  on the largest effective inertia the joint sees, m_i = max M_ii(q) over the neutral pose and
  32 random poses within the joint limits (seed 0) — tuning on the worst case keeps every joint
  damped as the arm moves: K_p = m_i ω², K_d = 2 m_i ω
  (critical damping of m_i s² + K_d s + K_p), K_i = K_p ω / 10 (the integral's zero a decade
  below ω; the loop m s³ + K_d s² + K_p s + K_i is stable for K_i < K_d K_p / m = 2 m ω³, here
  K_i = m ω³ / 10).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pinarm.arm import Arm
from pinarm.controllers.base import Controller
from pinarm.controllers.computed_torque import ComputedTorquePD
from pinarm.controllers.pid import PID
from pinarm.controllers.sliding_mode import SlidingMode
from pinarm.controllers.zero import ZeroTorque
from pinarm.errors import ConfigurationError

KINDS = ("pid", "smc", "ctc", "none")

DEFAULT_BANDWIDTH = 5.0
"""ω [rad/s] when none is given."""


def default_gains(arm: Arm, kind: str, bandwidth: float = DEFAULT_BANDWIDTH) -> dict[str, Any]:
    """The default gains of a controller kind for ``arm`` (see the module docstring).

    Args:
        arm: the arm the gains are for (the PID reads its mass matrix).
        kind: ``"pid"``, ``"smc"``, ``"ctc"`` or ``"none"``.
        bandwidth: ω [rad/s], > 0.

    Returns:
        The keyword arguments of the controller: scalars, or per-joint lists for the PID.
    """
    w = float(bandwidth)
    if not (np.isfinite(w) and w > 0):
        raise ConfigurationError(f"bandwidth: must be a finite ω > 0 rad/s, got {bandwidth}")
    if kind == "ctc":
        return {"kp": w * w, "kd": 2.0 * w}
    if kind == "smc":
        k = w * w
        return {"lam": w, "k": k, "phi": k / (5.0 * w)}
    if kind == "pid":
        m = _largest_inertia(arm)
        kp = m * w * w
        return {"kp": kp.tolist(), "ki": (kp * w / 10.0).tolist(), "kd": (2.0 * m * w).tolist()}
    if kind == "none":
        return {}
    raise ConfigurationError(f"controller: expected one of {', '.join(KINDS)}, got {kind!r}")


def _largest_inertia(arm: Arm, samples: int = 32) -> np.ndarray:
    """max over poses of the diagonal of M(q), shape (nv,) [kg·m² or kg]."""
    rng = np.random.default_rng(0)
    poses = [arm.neutral()] + [arm.random_configuration(rng) for _ in range(samples)]
    return np.max([np.diag(arm.mass_matrix(q)) for q in poses], axis=0)


def make_controller(kind: str, model_arm: Arm, **gains: Any) -> Controller:
    """Build a controller of ``kind`` with the given gains (``model_arm`` for SMC and CTC)."""
    if kind == "pid":
        return PID(**gains)
    if kind == "smc":
        return SlidingMode(model_arm, **gains)
    if kind == "ctc":
        return ComputedTorquePD(model_arm, **gains)
    if kind == "none":
        return ZeroTorque()
    raise ConfigurationError(f"controller: expected one of {', '.join(KINDS)}, got {kind!r}")
