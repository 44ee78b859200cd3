"""The gains a sweep may vary, by controller class, and a controller rebuilt with other gains."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import numpy.typing as npt

from pinarm.controllers.base import Controller
from pinarm.controllers.computed_torque import ComputedTorquePD
from pinarm.controllers.pid import PID
from pinarm.controllers.sliding_mode import SlidingMode

GAINS: dict[type, tuple[str, ...]] = {
    PID: ("kp", "ki", "kd"),
    SlidingMode: ("lam", "k", "phi"),
    ComputedTorquePD: ("kp", "kd"),
}
"""The gains a sweep may vary, by controller class (named as the constructors' arguments)."""


def gain_names(controller: Controller) -> tuple[str, ...]:
    """The gains of ``controller`` a sweep may vary (none for other controllers)."""
    return next((names for cls, names in GAINS.items() if isinstance(controller, cls)), ())


def nominal_gains(controller: Controller, nv: int) -> dict[str, np.ndarray]:
    """The controller's gains per joint, shape (nv,) each, by name."""
    out = {}
    for name in gain_names(controller):
        value = getattr(controller, name, None)
        if value is None and isinstance(controller, PID):  # built without a size: the raw gains
            value = controller._raw[name]
        out[name] = np.broadcast_to(np.asarray(value, dtype=float), (nv,)).copy()
    return out


def with_gains(controller: Controller, gains: Mapping[str, npt.ArrayLike]) -> Controller:
    """A new controller of the same kind and options as ``controller``, with ``gains`` changed."""
    if not gains:
        return controller
    if isinstance(controller, PID):
        g = {**controller._raw, **gains}
        return PID(
            g["kp"], g["ki"], g["kd"], controller.derivative, anti_windup=controller.anti_windup
        )
    if isinstance(controller, SlidingMode):
        g = {"lam": controller.lam, "k": controller.k, "phi": controller.phi, **gains}
        return SlidingMode(controller.model_arm, g["lam"], g["k"], g["phi"], controller.switching)
    if isinstance(controller, ComputedTorquePD):
        g = {"kp": controller.kp, "kd": controller.kd, **gains}
        return ComputedTorquePD(controller.model_arm, g["kp"], g["kd"])
    return controller
