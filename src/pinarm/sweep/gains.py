"""The gains a sweep may vary: those :func:`pinarm.simulate_batch` takes per rollout."""

from __future__ import annotations

import numpy as np

from pinarm.controllers.base import Controller
from pinarm.simulation.batch_laws import GAIN_NAMES, with_gains

__all__ = ["gain_names", "nominal_gains", "with_gains"]


def gain_names(controller: Controller) -> tuple[str, ...]:
    """The gains of ``controller`` a sweep may vary (none for other controllers)."""
    return next((names for cls, names in GAIN_NAMES.items() if isinstance(controller, cls)), ())


def nominal_gains(controller: Controller, nv: int) -> dict[str, np.ndarray]:
    """The gains of a bound controller, shape (nv,) each, by name."""
    return {
        name: np.broadcast_to(np.asarray(getattr(controller, name), dtype=float), (nv,)).copy()
        for name in gain_names(controller)
    }
